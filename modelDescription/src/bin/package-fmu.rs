//! Packages `TwoAxleRailVehicle.fmu`: the generated `modelDescription.xml` and
//! documentation, and the built shared library under `binaries/<platform>/`
//! (the one its header names), merged with `--binaries DIR|FMU` built elsewhere.
//!
//! `package-fmu --binary target/release/libTwoAxleRailVehicle.so [--binaries win/TwoAxleRailVehicle.fmu] --out target/fmu/TwoAxleRailVehicle.fmu`

use std::process::ExitCode;

use model_description::{index_html, model_description_xml, MODEL_IDENTIFIER};

fn main() -> ExitCode {
    fmi2_export::package::main_with(MODEL_IDENTIFIER, model_description_xml, index_html)
}
