//! Packaging the FMI 3.0 edition: `modelDescription.xml`, the built library
//! as `binaries/<arch>-<sys>/<modelIdentifier>.<ext>` (the platform its header
//! names) and the documentation, in the same reproducible zip as the FMI 2.0
//! edition ([`fmi2_export::package::write_archive`]).

use std::fs;
use std::path::Path;
use std::process::ExitCode;

use fmi2_export::documentation::index_html_for;
use fmi2_export::package::{packaging_args, write_archive};
use fmi2_export::xml::Capabilities;
use fmi2_export::{Model, Table};

use crate::platform::Platform;
use crate::xml::model_description_xml;

/// The FMI 3.0 `modelDescription.xml` of `M`.
pub fn xml_of<M: Model>() -> String {
    let table = Table::new(M::describe());
    let capabilities = Capabilities {
        max_output_derivative_order: M::max_output_derivative_order(),
        model_exchange: M::model_exchange(),
        directional_derivatives: M::provides_directional_derivative(),
        derivative_dependencies: M::derivative_dependencies(table.variables()),
    };
    model_description_xml(&table, &M::output_dependencies(table.variables()), &capabilities)
}

/// The FMI 3.0 edition's `documentation/index.html` of `M`.
pub fn documentation_of<M: Model>() -> String {
    index_html_for(&Table::new(M::describe()), &M::documentation(), "FMI 3.0")
}

/// Writes the FMI 3.0 FMU of `M` with `binary` (the built cdylib) to `out`.
pub fn package<M: Model>(binary: &Path, out: &Path) -> Result<String, String> {
    let id = M::describe().model_identifier;
    let bytes = fs::read(binary).map_err(|e| format!("cannot read the FMU binary {}: {e}", binary.display()))?;
    let platform = Platform::of_library(&bytes).map_err(|e| format!("{}: {e}", binary.display()))?;
    let (xml, html) = (xml_of::<M>(), documentation_of::<M>());
    let entries: Vec<(String, &[u8])> = vec![
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{}/{id}.{}", platform.folder(), platform.extension()), &bytes),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    write_archive(&entries, out)?;
    Ok(platform.folder())
}

/// `package --binary PATH_TO_LIBRARY --out PATH.fmu`, or `--xml` to print the model description.
pub fn main<M: Model>() -> ExitCode {
    let usage = || {
        eprintln!("usage: package --binary PATH_TO_LIBRARY --out PATH.fmu | package --xml");
        eprintln!("  --binary  the FMI 3.0 library built here (.so, .dll or .dylib): binaries/<arch>-<sys>/");
        ExitCode::from(2)
    };
    let (binary, _, out) = match packaging_args(false, xml_of::<M>, usage) {
        Ok(args) => args,
        Err(exit) => return exit,
    };
    match package::<M>(&binary, &out) {
        Ok(folder) => {
            println!("wrote {} ({folder})", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package: {e}");
            ExitCode::from(2)
        }
    }
}
