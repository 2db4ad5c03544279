//! Packaging: `<identifier>.fmu` with the generated `modelDescription.xml`,
//! the documentation and the built shared library under `binaries/linux64/`.
//! Each FMU crate's `package` binary is one line: [`main::<Model>()`](main).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use zip::write::SimpleFileOptions;

use crate::documentation::index_html;
use crate::model::Model;
use crate::table::Table;
use crate::xml::{model_description_xml_with, Capabilities};

/// The generated `modelDescription.xml` of `M`.
pub fn xml_of<M: Model>() -> String {
    let table = Table::new(M::describe());
    let deps = M::output_dependencies(table.variables());
    let capabilities = Capabilities {
        max_output_derivative_order: M::max_output_derivative_order(),
        model_exchange: M::model_exchange(),
        directional_derivatives: M::provides_directional_derivative(),
        derivative_dependencies: M::derivative_dependencies(table.variables()),
    };
    model_description_xml_with(&table, &deps, &capabilities)
}

/// The generated `documentation/index.html` of `M`.
pub fn documentation_of<M: Model>() -> String {
    index_html(&Table::new(M::describe()), &M::documentation())
}

/// Writes the FMU of `M` with `binary` (the built cdylib) to `out`.
pub fn package<M: Model>(binary: &Path, out: &Path) -> Result<(), String> {
    write_fmu(M::describe().model_identifier, &xml_of::<M>(), &documentation_of::<M>(), binary, out)
}

/// Writes `<id>.fmu` from its parts: the XML, the page and the built library.
pub fn write_fmu(id: &str, xml: &str, html: &str, binary: &Path, out: &Path) -> Result<(), String> {
    let so = fs::read(binary).map_err(|e| format!("cannot read the FMU binary {}: {e}", binary.display()))?;
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    // Write next to the target and rename, so a failed run never leaves a
    // half-written FMU that looks complete.
    let tmp = out.with_extension("fmu.partial");
    let file = fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    let entries: [(String, Vec<u8>); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes().to_vec()),
        (format!("binaries/linux64/{id}.so"), so),
        ("documentation/index.html".into(), html.as_bytes().to_vec()),
    ];
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(&data).map_err(|e| format!("zip: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    fs::rename(&tmp, out).map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), out.display()))
}

/// `package --binary PATH_TO_SO --out PATH.fmu`, or `--xml` to print the model description.
pub fn main<M: Model>() -> ExitCode {
    main_with(M::describe().model_identifier, xml_of::<M>, documentation_of::<M>)
}

/// [`main`] for an FMU whose XML and page are made by other code (the
/// vehicle's packager, which cannot link the FMU crate it describes).
pub fn main_with(id: &str, xml: fn() -> String, html: fn() -> String) -> ExitCode {
    let usage = || {
        eprintln!("usage: package --binary PATH_TO_SO --out PATH.fmu | package --xml");
        ExitCode::from(2)
    };
    let mut binary = None;
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--binary" => binary = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from),
            "--xml" => {
                print!("{}", xml());
                return ExitCode::SUCCESS;
            }
            "-h" | "--help" => {
                usage();
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("package: unknown argument '{other}'");
                return usage();
            }
        }
    }
    let (Some(binary), Some(out)) = (binary, out) else { return usage() };
    match write_fmu(id, &xml(), &html(), &binary, &out) {
        Ok(()) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package: {e}");
            ExitCode::FAILURE
        }
    }
}
