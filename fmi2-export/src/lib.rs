//! `fmi2-export`: one FMI 2.0 export shell (Co-Simulation, optionally Model
//! Exchange) for every FMU of the
//! workspace, the way the Reference FMUs pair one generic `fmi2Functions.c`
//! with each model's `model.c`/`config.h`.
//!
//! An FMU is a type implementing [`Model`] (the physics, its variable table
//! from [`Model::describe`], its saved state) plus one line in its cdylib:
//! `fmi2_export::export_fmu!(MyModel);`. The shell does everything else: the
//! state machine (one guard per function), value-reference dispatch, range
//! and causality checks, logging by category with messages sent after the
//! call, sticky errors, no panic across the C boundary, FMU states (copied,
//! and serialised with a version and a checksum), the FOH input derivatives
//! of `fmi2SetRealInputDerivatives`, String parameters (`fmi2SetString`,
//! `fmi2GetString`), output derivatives for models that give them
//! ([`Model::max_output_derivative_order`]), the `resources/` folder from
//! `fmuResourceLocation`, optional Model Exchange (continuous states,
//! derivatives, no events: [`Model::model_exchange`]) and directional
//! derivatives ([`Model::directional_derivative`]), and the generated `modelDescription.xml`,
//! documentation and `.fmu` package ([`package::main`]).

pub mod documentation;
mod export;
pub mod ffi;
pub mod instance;
pub mod logger;
pub mod model;
pub mod package;
pub mod platform;
mod resource;
pub mod slot;
pub mod snapshot;
pub mod state;
pub mod table;
pub mod variable;
pub mod xml;

pub use fmi_sys;
pub use model::{CallError, Interface, Model, Signals, Step, Success};
pub use snapshot::{Reader, Writer};
pub use state::State;
pub use table::{guid_of, Table, TableCache};
pub use variable::{Causality, Description, Range, TableBuilder, Type, Variable, LOG_CATEGORIES};
