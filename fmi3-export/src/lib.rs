//! `fmi3-export`: the FMI 3.0 edition of the workspace's export shell. A model
//! made an FMI 2.0 FMU by `fmi2_export` (a [`Model`] implementation and its
//! variable table) becomes an FMI 3.0 FMU (Co-Simulation and, if the model
//! offers it, Model Exchange) with one line in another cdylib:
//! `fmi3_export::export_fmu3!(MyModel);`.
//!
//! What is reused, not repeated: the model, the table, the instance behind the
//! calls ([`fmi2_export::instance::Instance`]: checks, ranges, stepping, FMU
//! states and their serialisation), the GUID (here the instantiation token),
//! the units and log categories. What is FMI 3.0's own: the state machine
//! ([`state`]), the C functions ([`ffi`], exported by [`export_fmu3!`]), the
//! log-message callback ([`logger`]), `modelDescription.xml` ([`xml`]), the
//! platform folders ([`platform`]) and the package ([`package`]).
//!
//! Event-free (`hasEventMode = false`): Co-Simulation goes from
//! initialisation straight to Step Mode; steps hold the inputs (ZOH), FMI 3.0
//! having no input derivatives. The independent variable `time` takes the
//! value reference after the table's last ([`time_value_reference`]).

mod export;
pub mod ffi;
pub mod logger;
pub mod package;
pub mod platform;
pub mod state;
pub mod types;
pub mod xml;

pub use fmi2_export;
pub use fmi2_export::{Interface, Model};
pub use fmi_sys;

/// The value reference of the independent variable `time`: the first one after the table.
pub fn time_value_reference<B>(table: &fmi2_export::Table<B>) -> u32 {
    table.variables().len() as u32
}

#[cfg(test)]
mod tests {
    use fmi2_export::{Causality, Description, Range, Table, TableBuilder, Type};

    /// A small table of every kind of row: u (input), k, n, on, file (parameters
    /// of each type), x and der(x) (a state), y (an output); time is then 8.
    pub fn table() -> Table<()> {
        let mut b = TableBuilder::default();
        b.input("u", "m", "an input", ());
        b.parameter("k", "N/m", 2.5, Range::NonNegative, "a parameter", ());
        b.push("n", Causality::Parameter, Type::Integer, "", "a count", Some(1.0), Some(Range::Integer(0, 3)), ());
        b.push("on", Causality::Parameter, Type::Boolean, "", "a switch", Some(1.0), None, ());
        b.string_parameter("file", "a&b", "a name", ());
        b.state("x", "m", "m/s", 0.01, "a state", (), ());
        b.output("y", "s", "an output", ());
        Table::new(Description {
            model_identifier: "M",
            description: "test".into(),
            version: "0",
            default_experiment: (1.0, 0.1),
            can_interpolate_inputs: false,
            state_magic: *b"TESTTEST",
            state_version: 1,
            display_units: vec![],
            guid: None,
            variables: b.build(),
        })
    }
}
