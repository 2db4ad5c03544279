//! One component in the loop: its connected inputs and its outputs, by base type, and the
//! calls that set the inputs for a step (held, extrapolated or interpolated) and read the
//! outputs into the master's slots.

use crate::fmi::{FmiError, Instance, ScalarType, Selection};

/// Inputs of one base type of one component.
pub(super) struct Inputs {
    pub(super) selection: Selection,
    pub(super) sources: Vec<usize>,
    /// Whether the source has already stepped when this component steps (Gauss–Seidel).
    pub(super) fresh: Vec<bool>,
    pub(super) values: Vec<f64>,
}

/// Outputs of one base type of one component.
pub(super) struct Outputs {
    pub(super) selection: Selection,
    pub(super) slots: Vec<usize>,
}

pub(super) struct Node {
    pub(super) name: String,
    pub(super) instance: Instance,
    pub(super) inputs: [Inputs; 3],
    pub(super) outputs: [Outputs; 3],
    /// Give the Real inputs derivatives (extrapolation, for FMUs that can interpolate).
    pub(super) derivatives: bool,
    pub(super) orders: Vec<i32>,
    pub(super) slopes: Vec<f64>,
    pub(super) reals: Vec<f64>,
    pub(super) ints: Vec<i32>,
    pub(super) bools: Vec<bool>,
}

const TYPES: [ScalarType; 3] = [ScalarType::Real, ScalarType::Integer, ScalarType::Boolean];

pub(super) fn type_slot(t: ScalarType) -> usize {
    match t.base() {
        ScalarType::Real => 0,
        ScalarType::Integer => 1,
        _ => 2,
    }
}

impl Node {
    /// Sets the inputs for the step from `t` (slot values `now`, `next`, `prev`).
    pub(super) fn set_inputs(&mut self, now: &[f64], next: &[f64], prev: &[f64], h: f64, first: bool, zoh_fresh_from_next: bool) -> Result<(), FmiError> {
        for (g, t) in self.inputs.iter_mut().zip(TYPES) {
            if g.sources.is_empty() {
                continue;
            }
            for i in 0..g.sources.len() {
                let s = g.sources[i];
                g.values[i] = if g.fresh[i] && zoh_fresh_from_next { next[s] } else { now[s] };
            }
            match t {
                ScalarType::Real => {
                    self.instance.set_real(&g.selection, &g.values)?;
                    if self.derivatives {
                        for i in 0..g.sources.len() {
                            let s = g.sources[i];
                            self.slopes[i] = if g.fresh[i] { (next[s] - now[s]) / h } else if first { 0.0 } else { (now[s] - prev[s]) / h };
                        }
                        self.instance.set_real_input_derivatives(&g.selection, &self.orders, &self.slopes)?;
                    }
                }
                ScalarType::Integer => {
                    self.ints.clear();
                    self.ints.extend(g.values.iter().map(|&v| v as i32));
                    self.instance.set_integer(&g.selection, &self.ints)?;
                }
                _ => {
                    self.bools.clear();
                    self.bools.extend(g.values.iter().map(|&v| v != 0.0));
                    self.instance.set_boolean(&g.selection, &self.bools)?;
                }
            }
        }
        Ok(())
    }

    /// Sets the inputs, held, from the slots' values (in Initialization Mode: no derivatives).
    pub(super) fn set_initial_inputs(&mut self, slots: &[f64]) -> Result<(), FmiError> {
        let derivatives = std::mem::replace(&mut self.derivatives, false);
        let set = self.set_inputs(slots, slots, slots, 1.0, true, true);
        self.derivatives = derivatives;
        set
    }

    /// Reads the outputs into their slots.
    pub(super) fn get_outputs(&mut self, slots: &mut [f64]) -> Result<(), FmiError> {
        for (g, t) in self.outputs.iter().zip(TYPES) {
            if g.slots.is_empty() {
                continue;
            }
            match t {
                ScalarType::Real => {
                    self.reals.resize(g.slots.len(), 0.0);
                    self.instance.get_real(&g.selection, &mut self.reals)?;
                    for (&s, &v) in g.slots.iter().zip(&self.reals) {
                        slots[s] = v;
                    }
                }
                ScalarType::Integer => {
                    self.ints.resize(g.slots.len(), 0);
                    self.instance.get_integer(&g.selection, &mut self.ints)?;
                    for (&s, &v) in g.slots.iter().zip(&self.ints) {
                        slots[s] = f64::from(v);
                    }
                }
                _ => {
                    self.bools.resize(g.slots.len(), false);
                    self.instance.get_boolean(&g.selection, &mut self.bools)?;
                    for (&s, &v) in g.slots.iter().zip(&self.bools) {
                        slots[s] = f64::from(u8::from(v));
                    }
                }
            }
        }
        Ok(())
    }
}
