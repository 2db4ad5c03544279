//! Packaging: `<identifier>.fmu` with the generated `modelDescription.xml`,
//! the documentation and the built shared library under `binaries/<platform>/`
//! (`linux64`, `win64`, `darwin64` …: the platform it was built for), with
//! libraries built elsewhere merged in (`--binaries`). Each FMU crate's
//! `package` binary is one line: [`main::<Model>()`](main).

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use zip::write::SimpleFileOptions;

use crate::documentation::index_html;
use crate::model::Model;
use crate::platform::{self, Platform};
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

/// Writes `<id>.fmu` from its parts: the XML, the page and the built library (in the
/// platform folder its header names).
pub fn write_fmu(id: &str, xml: &str, html: &str, binary: &Path, out: &Path) -> Result<(), String> {
    let mut binaries = Binaries::default();
    binaries.add_library(binary)?;
    write_fmu_with(id, xml, html, &binaries, out)
}

/// The shared libraries of one FMU, by platform.
#[derive(Debug, Default)]
pub struct Binaries {
    /// (platform, library bytes, where it came from), one per platform.
    libraries: Vec<(Platform, Vec<u8>, String)>,
}

impl Binaries {
    /// The library built at `path`, in the folder of the platform it was built for.
    pub fn add_library(&mut self, path: &Path) -> Result<(), String> {
        let bytes = fs::read(path).map_err(|e| format!("cannot read the FMU binary {}: {e}", path.display()))?;
        let platform = Platform::of_library(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        self.add(platform, bytes, path.display().to_string())
    }

    /// Binaries built elsewhere: `source` is a folder laid out as an FMU's `binaries/`
    /// (`<platform>/<id>.<so|dll|dylib>`) or an `.fmu` whose `binaries/` are taken.
    pub fn merge(&mut self, id: &str, source: &Path) -> Result<(), String> {
        if source.is_dir() {
            let mut folders: Vec<PathBuf> = fs::read_dir(source).map_err(|e| format!("cannot read {}: {e}", source.display()))?.flatten().map(|e| e.path()).collect();
            folders.sort();
            for folder in folders {
                let name = folder.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                let platform = Platform::from_folder(&name).ok_or_else(|| format!("{}: '{name}' is not an FMI 2.0 platform folder ({})", folder.display(), platform::folder_list()))?;
                let file = folder.join(format!("{id}.{}", platform.extension()));
                let bytes = fs::read(&file).map_err(|e| format!("cannot read {}: {e} (a {platform} folder holds {id}.{})", file.display(), platform.extension()))?;
                self.add_checked(platform, bytes, file.display().to_string())?;
            }
            return Ok(());
        }
        let file = fs::File::open(source).map_err(|e| format!("cannot open {}: {e} (give a binaries folder or an .fmu)", source.display()))?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: not a folder and not an FMU (zip): {e}", source.display()))?;
        let mut found = false;
        for i in 0..zip.len() {
            let mut entry = zip.by_index(i).map_err(|e| format!("{}: {e}", source.display()))?;
            let name = entry.name().to_string();
            let Some(rest) = name.strip_prefix("binaries/") else { continue };
            let Some((folder, file)) = rest.split_once('/') else { continue };
            if file.is_empty() {
                continue; // the folder's own entry
            }
            let at = format!("{}: {name}", source.display());
            let platform = Platform::from_folder(folder).ok_or_else(|| format!("{at}: '{folder}' is not an FMI 2.0 platform folder ({})", platform::folder_list()))?;
            let want = format!("{id}.{}", platform.extension());
            if file != want {
                return Err(format!("{at}: expected binaries/{folder}/{want} (the model identifier is {id})"));
            }
            // A library of any real FMU fits in memory; a hostile size is refused before reading.
            const MAX: u64 = 1 << 30;
            if entry.size() > MAX {
                return Err(format!("{at}: {} bytes is more than a shared library's 1 GiB limit", entry.size()));
            }
            let mut bytes = Vec::with_capacity(entry.size() as usize);
            std::io::Read::read_to_end(&mut std::io::Read::take(&mut entry, MAX), &mut bytes).map_err(|e| format!("{at}: {e}"))?;
            self.add_checked(platform, bytes, at)?;
            found = true;
        }
        if !found {
            return Err(format!("{}: no binaries/<platform>/{id}.* in it", source.display()));
        }
        Ok(())
    }

    /// Adds a library found under a platform's folder, after checking its header agrees.
    fn add_checked(&mut self, platform: Platform, bytes: Vec<u8>, from: String) -> Result<(), String> {
        match Platform::of_library(&bytes) {
            Ok(p) if p == platform => self.add(platform, bytes, from),
            Ok(p) => Err(format!("{from}: a {p} library in the {platform} folder")),
            Err(e) => Err(format!("{from}: {e}")),
        }
    }

    fn add(&mut self, platform: Platform, bytes: Vec<u8>, from: String) -> Result<(), String> {
        if let Some((_, _, first)) = self.libraries.iter().find(|(p, _, _)| *p == platform) {
            return Err(format!("two binaries for {platform}: {first} and {from}"));
        }
        self.libraries.push((platform, bytes, from));
        self.libraries.sort_by_key(|(p, _, _)| *p);
        Ok(())
    }

    /// The platforms held, in folder order.
    pub fn platforms(&self) -> Vec<Platform> {
        self.libraries.iter().map(|(p, _, _)| *p).collect()
    }
}

/// Writes `<id>.fmu` with every platform's library. Byte-reproducible: fixed entry order
/// (`modelDescription.xml`, the binaries by platform, the documentation), timestamps
/// (1980-01-01, the zip format's first) and permissions, so that a repackaged FMU
/// equals the one inside an `.ssp`.
pub fn write_fmu_with(id: &str, xml: &str, html: &str, binaries: &Binaries, out: &Path) -> Result<(), String> {
    if binaries.libraries.is_empty() {
        return Err("no binary to package".into());
    }
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    for (platform, bytes, _) in &binaries.libraries {
        entries.push((format!("binaries/{}/{id}.{}", platform.folder(), platform.extension()), bytes));
    }
    entries.push(("documentation/index.html".into(), html.as_bytes()));
    write_archive(&entries, out)
}

/// Writes a zip of `entries` (name, bytes) in their order to `out`, byte-reproducibly:
/// fixed timestamps (1980-01-01, the zip format's first) and permissions (both editions' packages).
pub fn write_archive(entries: &[(String, &[u8])], out: &Path) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    // Write next to the target and rename, so a failed run never leaves a
    // half-written FMU that looks complete.
    let tmp = out.with_extension("fmu.partial");
    let file = fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644)
        .last_modified_time(zip::DateTime::default());
    for (name, data) in entries {
        zip.start_file(name.as_str(), opts).map_err(|e| format!("zip: {e}"))?;
        zip.write_all(data).map_err(|e| format!("zip: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    fs::rename(&tmp, out).map_err(|e| format!("cannot move {} to {}: {e}", tmp.display(), out.display()))
}

/// A packager's command line (both editions' packagers read it): the
/// library built here, the `--binaries` to merge (offered when `merging`)
/// and the FMU to write; or the exit after `--xml` (the model description
/// printed), `--help` or a mistake (the usage printed).
pub fn packaging_args(merging: bool, xml: impl Fn() -> String, usage: impl Fn() -> ExitCode) -> Result<(PathBuf, Vec<PathBuf>, PathBuf), ExitCode> {
    let (mut binary, mut merged, mut out) = (None, Vec::new(), None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--binary" => binary = args.next().map(PathBuf::from),
            "--binaries" if merging => match args.next() {
                Some(dir) => merged.push(PathBuf::from(dir)),
                None => return Err(usage()),
            },
            "--out" => out = args.next().map(PathBuf::from),
            "--xml" => {
                print!("{}", xml());
                return Err(ExitCode::SUCCESS);
            }
            "-h" | "--help" => {
                usage();
                return Err(ExitCode::SUCCESS);
            }
            other => {
                eprintln!("package: unknown argument '{other}'");
                return Err(usage());
            }
        }
    }
    match (binary, out) {
        (Some(binary), Some(out)) => Ok((binary, merged, out)),
        _ => Err(usage()),
    }
}

/// `package --binary PATH_TO_SO --out PATH.fmu`, or `--xml` to print the model description.
pub fn main<M: Model>() -> ExitCode {
    main_with(M::describe().model_identifier, xml_of::<M>, documentation_of::<M>)
}

/// [`main`] for an FMU whose XML and page are made by other code (the
/// vehicle's packager, which cannot link the FMU crate it describes).
pub fn main_with(id: &str, xml: fn() -> String, html: fn() -> String) -> ExitCode {
    let usage = || {
        eprintln!("usage: package --binary PATH_TO_LIBRARY [--binaries DIR|FMU]... --out PATH.fmu | package --xml");
        eprintln!("  --binary    the library built here (.so, .dll or .dylib): binaries/<its platform>/");
        eprintln!("  --binaries  libraries built elsewhere: a folder of <platform>/{id}.<so|dll|dylib> (an FMU's binaries/), or an .fmu");
        ExitCode::from(2)
    };
    let (binary, merged, out) = match packaging_args(true, xml, usage) {
        Ok(args) => args,
        Err(exit) => return exit,
    };
    let mut binaries = Binaries::default();
    let packaged = binaries
        .add_library(&binary)
        .and_then(|()| merged.iter().try_for_each(|m| binaries.merge(id, m)))
        .and_then(|()| write_fmu_with(id, &xml(), &html(), &binaries, &out));
    match packaged {
        Ok(()) => {
            let platforms: Vec<&str> = binaries.platforms().into_iter().map(Platform::folder).collect();
            println!("wrote {} ({})", out.display(), platforms.join(", "));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package: {e}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    /// A scratch folder of this test's own.
    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fmi2-export-package-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A minimal PE32+ image (a Windows x64 library, as far as its header goes).
    fn win64_library() -> Vec<u8> {
        let mut b = vec![0u8; 0x100];
        b[..2].copy_from_slice(b"MZ");
        b[0x3c..0x40].copy_from_slice(&0x80u32.to_le_bytes());
        b[0x80..0x84].copy_from_slice(b"PE\0\0");
        b[0x80 + 24..0x80 + 26].copy_from_slice(&[0x0b, 0x02]);
        b
    }

    fn entries(fmu: &Path) -> Vec<(String, zip::DateTime, Vec<u8>)> {
        let mut zip = zip::ZipArchive::new(fs::File::open(fmu).unwrap()).unwrap();
        (0..zip.len())
            .map(|i| {
                let mut e = zip.by_index(i).unwrap();
                let mut data = Vec::new();
                e.read_to_end(&mut data).unwrap();
                (e.name().to_string(), e.last_modified().unwrap(), data)
            })
            .collect()
    }

    #[test]
    fn the_host_library_goes_to_its_platform_and_others_merge_in_order() {
        let dir = scratch("merge");
        // The test executable has the build target's format: a stand-in for the cdylib.
        let host = std::env::current_exe().unwrap();
        let host_platform = Platform::of_library(&fs::read(&host).unwrap()).unwrap();
        let elsewhere = dir.join("elsewhere");
        fs::create_dir_all(elsewhere.join("win64")).unwrap();
        fs::write(elsewhere.join("win64/M.dll"), win64_library()).unwrap();
        let mut b = Binaries::default();
        b.add_library(&host).unwrap();
        if host_platform != Platform::Win64 {
            b.merge("M", &elsewhere).unwrap();
        }
        let out = dir.join("M.fmu");
        write_fmu_with("M", "<xml/>", "<html/>", &b, &out).unwrap();
        let names: Vec<String> = entries(&out).into_iter().map(|e| e.0).collect();
        let mut want = vec!["modelDescription.xml".to_string()];
        let mut libs = vec![format!("binaries/{}/M.{}", host_platform.folder(), host_platform.extension())];
        if host_platform != Platform::Win64 {
            libs.push("binaries/win64/M.dll".into());
        }
        libs.sort();
        want.extend(libs);
        want.push("documentation/index.html".into());
        assert_eq!(names, want);
        // The FMU's own binaries/ merge into another package, from the .fmu itself.
        let mut again = Binaries::default();
        again.merge("M", &out).unwrap();
        assert_eq!(again.platforms(), b.platforms());
    }

    #[test]
    fn packages_are_byte_reproducible() {
        let dir = scratch("reproducible");
        let host = std::env::current_exe().unwrap();
        let (a, b) = (dir.join("a.fmu"), dir.join("b.fmu"));
        write_fmu("M", "<xml/>", "<html/>", &host, &a).unwrap();
        // Another moment and another file time of the library: the same bytes.
        let copy = dir.join("lib-copy");
        fs::copy(&host, &copy).unwrap();
        write_fmu("M", "<xml/>", "<html/>", &copy, &b).unwrap();
        assert_eq!(fs::read(&a).unwrap(), fs::read(&b).unwrap());
        for (name, time, _) in entries(&a) {
            assert_eq!((time.year(), time.month(), time.day(), time.hour(), time.minute()), (1980, 1, 1, 0, 0), "{name}");
        }
    }

    #[test]
    fn bad_binaries_are_refused_by_name() {
        let dir = scratch("bad");
        let host = std::env::current_exe().unwrap();
        let mut b = Binaries::default();
        b.add_library(&host).unwrap();
        // the same platform twice
        let e = b.add_library(&host).unwrap_err();
        assert!(e.starts_with("two binaries for "), "{e}");
        // not a platform folder
        fs::create_dir_all(dir.join("one/win65")).unwrap();
        let e = Binaries::default().merge("M", &dir.join("one")).unwrap_err();
        assert!(e.contains("'win65' is not an FMI 2.0 platform folder") && e.contains("win64"), "{e}");
        // a library in the wrong folder
        fs::create_dir_all(dir.join("two/darwin64")).unwrap();
        fs::write(dir.join("two/darwin64/M.dylib"), win64_library()).unwrap();
        let e = Binaries::default().merge("M", &dir.join("two")).unwrap_err();
        assert!(e.contains("a win64 library in the darwin64 folder"), "{e}");
        // the wrong file name
        fs::create_dir_all(dir.join("three/win64")).unwrap();
        fs::write(dir.join("three/win64/Other.dll"), win64_library()).unwrap();
        let e = Binaries::default().merge("M", &dir.join("three")).unwrap_err();
        assert!(e.contains("M.dll"), "{e}");
        // not a library at all
        let script = dir.join("script.so");
        fs::write(&script, b"#!/bin/sh\n").unwrap();
        let e = Binaries::default().add_library(&script).unwrap_err();
        assert!(e.contains("script.so") && e.contains("not a shared library"), "{e}");
    }
}
