//! Export only the FMI 3.0 functions from the shared library: no Rust or
//! dependency symbol (the FMI 2.0 edition's functions included) leaks into
//! the host's namespace.

fn main() {
    let script = std::path::Path::new(&std::env::var("CARGO_MANIFEST_DIR").unwrap()).join("exports.map");
    println!("cargo:rerun-if-changed={}", script.display());
    println!("cargo:rustc-link-arg-cdylib=-Wl,--version-script={}", script.display());
}
