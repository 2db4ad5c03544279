#![allow(non_snake_case)] // the crate is named after the FMU's modelIdentifier
//! `TwoAxleRailVehicle`, FMI 3.0 edition: the vehicle model of the FMI 2.0
//! FMU (`two-axle-fmu`'s [`VehicleInstance`], with its variable table
//! `model_description::shell::describe`) on the FMI 3.0 shell (`fmi3-export`).
//! Nothing model-specific is here: both editions step the same code.

pub use TwoAxleRailVehicle::VehicleInstance;

fmi3_export::export_fmu3!(TwoAxleRailVehicle::VehicleInstance);
