//! The variable table as the export shell's (`fmi2-export`) description: the
//! same rows, value references and GUID. The FMU dispatches on it and the
//! shell's generic writer makes `modelDescription.xml` and the documentation
//! from it.

use fmi2_export::{Causality, Description, Range, Table, Type, Variable};

use crate::variables::{Binding, Variable as Row};

/// The model's range as the FMU declares it: a series element as
/// `0 ..= RIGID` (importers refuse an infinite value).
fn range(r: railvehicle::Range) -> Range {
    match r {
        railvehicle::Range::AtLeast(lo) => Range::AtLeast(lo),
        railvehicle::Range::NonNegative => Range::NonNegative,
        railvehicle::Range::NonNegativeOrInfinite => Range::Closed(0.0, railvehicle::RIGID),
        railvehicle::Range::Finite => Range::Finite,
        railvehicle::Range::Closed(lo, hi) => Range::Closed(lo, hi),
        railvehicle::Range::Integer(lo, hi) => Range::Integer(lo, hi),
    }
}

fn row(v: Row) -> Variable<Binding> {
    let causality = match v.causality {
        crate::Causality::Parameter => Causality::Parameter,
        crate::Causality::CalculatedParameter => Causality::CalculatedParameter,
        crate::Causality::Input => Causality::Input,
        crate::Causality::Output => Causality::Output,
        crate::Causality::Local => Causality::Local,
    };
    let ty = match v.ty {
        crate::Type::Real => Type::Real,
        crate::Type::Integer => Type::Integer,
        crate::Type::Boolean => Type::Boolean,
    };
    Variable {
        range: v.range().map(range),
        name: v.name,
        value_reference: v.value_reference,
        causality,
        ty,
        unit: v.unit,
        display_unit: v.display_unit,
        description: v.description,
        start: v.start,
        text_start: None,
        // A derivative follows its state in the table.
        derivative_of: matches!(v.binding, Binding::Derivative(_)).then(|| v.value_reference - 1),
        nominal: match v.binding {
            Binding::State(k) => Some(railvehicle::continuous::SLOTS[k].nominal),
            _ => None,
        },
        binding: v.binding,
    }
}

/// A fresh description (the shell builds it per load, frees it with the last instance).
pub fn describe() -> Description<Binding> {
    let rows = crate::build_table();
    let guid = crate::guid_of(&rows);
    let variables: Vec<_> = rows.into_iter().map(row).collect();
    // The shell hands the model its inputs in table order: Input(j) must be the j-th input.
    debug_assert!(variables.iter().filter(|v| v.causality == Causality::Input).enumerate().all(|(k, v)| v.binding == Binding::Input(k)));
    debug_assert!(variables.iter().all(|v| match (v.binding, v.derivative_of) {
        (Binding::Derivative(k), Some(s)) => variables[s as usize].binding == Binding::State(k),
        (Binding::Derivative(_), None) => false,
        _ => true,
    }));
    Description {
        model_identifier: crate::MODEL_IDENTIFIER,
        description: "Two-axle, six-degree-of-freedom lateral railway vehicle with inerter-based primary suspensions (Ly1-Ly6, Lx1/Lx2 Hall-Bush), linear Kalker creep, wear number T-gamma and running RMS carbody acceleration".into(),
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: (crate::DEFAULT_STOP_TIME, crate::DEFAULT_STEP_SIZE),
        can_interpolate_inputs: true,
        state_magic: *b"TARVSTAT",
        // 2: the inputs include the co-simulation ports (14 inputs, 31 parameters).
        state_version: 2,
        // Display units: `(unit, display name, factor)` with `display = factor · value`.
        display_units: vec![("m/s", "km/h", 3.6)],
        guid: Some(guid),
        variables,
    }
}

/// `ModelStructure`'s output dependencies in value references (inputs and states).
pub fn dependencies() -> Vec<(u32, Vec<u32>)> {
    crate::dependencies::output_dependencies().into_iter().map(|(v, deps)| (v.value_reference, deps)).collect()
}

/// `ModelStructure`'s state-derivative dependencies in value references.
pub fn derivative_dependencies() -> Vec<(u32, Vec<u32>)> {
    crate::dependencies::derivative_dependencies().into_iter().map(|(v, deps)| (v.value_reference, deps)).collect()
}

/// What the vehicle offers besides Co-Simulation: Model Exchange and exact
/// directional derivatives; no output derivatives (maxOutputDerivativeOrder = 0).
pub fn capabilities() -> fmi2_export::xml::Capabilities {
    fmi2_export::xml::Capabilities { max_output_derivative_order: 0, model_exchange: true, directional_derivatives: true, derivative_dependencies: derivative_dependencies() }
}

/// The whole `modelDescription.xml`.
pub fn model_description_xml() -> String {
    fmi2_export::xml::model_description_xml_with(&Table::new(describe()), &dependencies(), &capabilities())
}

/// The whole `documentation/index.html`.
pub fn index_html() -> String {
    fmi2_export::documentation::index_html(&Table::new(describe()), &crate::documentation::body())
}
