//! The variable table seen by a host: value references grouped by type and
//! causality, from the single source of truth (`model_description::variables`).

use std::sync::OnceLock;

use model_description::{variables, Binding, Causality, Type, Variable};

/// Value references of one instance's observable values.
#[derive(Debug)]
pub struct Table {
    /// Real inputs, parameters and outputs (not the calculated parameters:
    /// `criticalSpeed` costs an eigenvalue scan).
    pub reals: Vec<u32>,
    pub integers: Vec<u32>,
    pub booleans: Vec<u32>,
    pub outputs: Vec<u32>,
    pub inputs: Vec<u32>,
    /// The continuous states and their derivatives, in slot order.
    pub states: Vec<u32>,
    pub derivatives: Vec<u32>,
}

pub fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(|| {
        let pick = |f: &dyn Fn(&Variable) -> bool| variables().iter().filter(|v| f(v)).map(|v| v.value_reference).collect::<Vec<_>>();
        let slot = |b: Binding| match b {
            Binding::State(k) | Binding::Derivative(k) => k,
            _ => usize::MAX,
        };
        let slots = |f: &dyn Fn(Binding) -> bool| {
            let mut v: Vec<&Variable> = variables().iter().filter(|v| f(v.binding)).collect();
            v.sort_by_key(|v| slot(v.binding));
            v.iter().map(|v| v.value_reference).collect::<Vec<_>>()
        };
        Table {
            reals: pick(&|v| v.ty == Type::Real && v.causality != Causality::CalculatedParameter),
            integers: pick(&|v| v.ty == Type::Integer),
            booleans: pick(&|v| v.ty == Type::Boolean),
            outputs: pick(&|v| v.causality == Causality::Output),
            inputs: pick(&|v| v.causality == Causality::Input),
            states: slots(&|b| matches!(b, Binding::State(_))),
            derivatives: slots(&|b| matches!(b, Binding::Derivative(_))),
        }
    })
}

/// The value reference of `name`; panics for a name not in the table.
pub fn vr(name: &str) -> u32 {
    model_description::by_name(name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}
