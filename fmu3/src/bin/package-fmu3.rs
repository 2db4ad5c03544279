//! Packages `TwoAxleRailVehicle-fmi3.fmu`: the FMI 3.0 `modelDescription.xml`
//! and documentation generated from the vehicle's table, and the built FMI 3.0
//! library as `binaries/<arch>-<sys>/TwoAxleRailVehicle.so`.
//!
//! `package-fmu3 --binary target/release/libTwoAxleRailVehicleFmi3.so --out target/fmu/TwoAxleRailVehicle-fmi3.fmu`

use std::process::ExitCode;

fn main() -> ExitCode {
    fmi3_export::package::main::<TwoAxleRailVehicle::VehicleInstance>()
}
