#![allow(non_snake_case)] // the crate is named after the FMU's modelIdentifier
//! `TwoAxleRailVehicle`: the FMI 2.0 Co-Simulation export of the vehicle
//! model, on the workspace's export shell (`fmi2-export`): [`instance`] is the
//! model behind the FMI calls (its variable table is
//! `model_description::shell::describe`), [`snapshot`] its FMU state's byte form; the shell does the C boundary, the state machine,
//! dispatch, logging and FMU states.

mod delay;
pub mod instance;
mod snapshot;

pub use instance::VehicleInstance;

#[cfg(feature = "fmi2-exports")]
fmi2_export::export_fmu!(crate::instance::VehicleInstance);
