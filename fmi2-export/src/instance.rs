//! One FMU instance: the model behind the FMI calls, with no FFI in sight.
//! Every method checks its arguments completely before it changes anything,
//! so a refused call leaves the instance as it was.

use crate::model::{CallError, Interface, Model, Signals, Step, Success};
use crate::snapshot::Snapshot;
use crate::state::State;
use crate::table::{SharedTable, TableCache};
use crate::variable::{Causality, Type, Variable};

pub struct Instance<M: Model> {
    pub name: String,
    pub state: State,
    pub signals: Signals,
    pub model: M,
    /// Co-Simulation unless instantiated for Model Exchange.
    pub interface: Interface,
    table: SharedTable<M::Binding>,
    /// The `resources/` folder from `fmuResourceLocation`, if the host gave a usable one.
    resources: Option<std::path::PathBuf>,
    /// Buffers the hot calls reuse, so that a step allocates nothing: the
    /// inputs before a set (put back if the model refuses), the inputs at the
    /// end of a step, the input derivatives of the step before.
    spare: Spare,
}

#[derive(Default)]
struct Spare {
    inputs_before: Vec<f64>,
    inputs_end: Vec<f64>,
    slopes: Vec<f64>,
    /// The references of the last `get` that passed the checks: a master
    /// reads the same list every step.
    checked_get: CheckedList,
}

/// A list of references that passed the checks of one type.
#[derive(Default)]
struct CheckedList {
    ty: Option<Type>,
    vrs: Vec<u32>,
    has_inputs: bool,
    /// Changes with the list: the model's [`Model::get_many`] knows its list by it.
    number: u64,
}

/// Relative tolerance for `currentCommunicationPoint` against the FMU's time.
const TIME_TOLERANCE: f64 = 1e-9;

impl<M: Model> Instance<M> {
    pub fn new(name: String, cache: &'static TableCache<M::Binding>) -> Instance<M> {
        let table = SharedTable::acquire(cache, M::describe);
        let shared = table.get();
        let signals = Signals::start(shared.variables());
        let model = M::new(shared.variables());
        drop(shared);
        Instance { name, state: State::Instantiated, signals, model, interface: Interface::CoSimulation, table, resources: None, spare: Spare::default() }
    }

    /// The interface of `fmuType`, told to the model (now and after every reset).
    pub fn set_interface(&mut self, interface: Interface) {
        self.interface = interface;
        self.model.set_interface(interface);
    }

    /// Tells the model (now and after every reset) where its resources are.
    pub fn set_resource_folder(&mut self, folder: std::path::PathBuf) {
        self.model.set_resource_folder(&folder);
        self.resources = Some(folder);
    }

    /// The variable table, for one call (another edition's shell checks against it).
    pub fn table(&self) -> std::sync::Arc<crate::table::Table<M::Binding>> {
        self.table.get()
    }

    /// `modelIdentifier`.
    pub fn identifier(&self) -> &'static str {
        self.table.get().description.model_identifier
    }

    pub fn guid(&self) -> String {
        self.table.get().guid.clone()
    }

    /// Back to the instantiated state with every start value.
    pub fn reset(&mut self) {
        let table = self.table.get();
        self.state = State::Instantiated;
        self.signals = Signals::start(table.variables());
        self.model = M::new(table.variables());
        self.model.set_interface(self.interface);
        if let Some(folder) = &self.resources {
            self.model.set_resource_folder(folder);
        }
    }

    pub fn time(&self) -> f64 {
        self.signals.time
    }

    pub fn setup_experiment(&mut self, start_time: f64) -> Result<(), CallError> {
        if !start_time.is_finite() {
            return Err(format!("startTime = {start_time} is not allowed: it must be finite"));
        }
        self.signals.start_time = start_time;
        self.signals.time = start_time;
        Ok(())
    }

    pub fn enter_initialization(&mut self) {
        self.state = State::InitializationMode;
    }

    pub fn exit_initialization(&mut self) -> Result<Success, CallError> {
        let mut signals = self.signals.clone();
        signals.time = signals.start_time;
        let outcome = self.model.exit_initialization(&signals)?;
        self.signals = signals;
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        Ok(outcome)
    }

    /// Whether `v` may take `value` now.
    fn check_set(&self, v: &Variable<M::Binding>, value: f64) -> Result<(), CallError> {
        match v.causality {
            Causality::Output | Causality::CalculatedParameter => {
                Err(format!("variable {} is a{} {}: it cannot be set", v.name, if v.causality == Causality::Output { "n" } else { "" }, v.causality.as_str()))
            }
            Causality::Parameter => {
                if !matches!(self.state, State::Instantiated | State::InitializationMode) {
                    return Err(format!("variable {} is a fixed parameter: it cannot be set after initialisation (state {})", v.name, self.state));
                }
                match v.range {
                    Some(range) if !range.contains(value) => Err(format!("variable {} = {value:?} is out of range: allowed is {range}", v.name)),
                    _ => Ok(()),
                }
            }
            Causality::Local => Err(format!(
                "variable {} is a local (a continuous state or its derivative): it cannot be set; the states are set with fmi2SetContinuousStates",
                v.name
            )),
            Causality::Input => {
                if !value.is_finite() {
                    return Err(format!("variable {} = {value:?} is not allowed: inputs must be finite", v.name));
                }
                Ok(())
            }
        }
    }

    /// Sets values of one type, all or none.
    pub fn set(&mut self, ty: Type, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        // The master's every step: finite inputs only, checked in one pass
        // with nothing allocated. Anything else (or a refusal, for its
        // message) takes the general path, which checks from the start.
        let table = self.table.borrow();
        let inputs_only = ty == Type::Real && vrs.iter().zip(values).fold(true, |ok, (&vr, &value)| ok & (table.input_slot_of(vr).is_some() & value.is_finite()));
        if inputs_only {
            return self.write_inputs(vrs, values, |model, variables, signals| model.set_inputs(variables, vrs, values, signals));
        }
        self.set_any(ty, vrs, values)
    }

    /// [`Instance::set`] of anything: every value checked, then the model told of them all.
    #[cold]
    fn set_any(&mut self, ty: Type, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        let table = self.table.get();
        let mut changes = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = table.variable(vr, ty)?;
            self.check_set(v, value)?;
            changes.push((v, value));
        }
        self.write_inputs(vrs, values, |model, _, signals| model.set(&changes, signals))
    }

    /// Writes the inputs among `vrs` (checked) into the signals, then `tell`s
    /// the model; puts them back if it refuses.
    fn write_inputs(&mut self, vrs: &[u32], values: &[f64], tell: impl FnOnce(&mut M, &[Variable<M::Binding>], &Signals) -> Result<(), CallError>) -> Result<(), CallError> {
        let table = self.table.borrow();
        self.spare.inputs_before.clone_from(&self.signals.inputs);
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Some(slot) = table.input_slot_of(vr) {
                self.signals.inputs[slot] = value;
            }
        }
        if let Err(e) = tell(&mut self.model, table.variables(), &self.signals) {
            std::mem::swap(&mut self.signals.inputs, &mut self.spare.inputs_before);
            return Err(e);
        }
        Ok(())
    }

    /// Sets String parameters, all or none.
    pub fn set_strings(&mut self, vrs: &[u32], values: &[&str]) -> Result<(), CallError> {
        let table = self.table.get();
        let mut changes = Vec::with_capacity(vrs.len());
        for (&vr, &value) in vrs.iter().zip(values) {
            let v = table.variable(vr, Type::String)?;
            // A String is never a number: the range and finiteness checks do not apply.
            match v.causality {
                Causality::Parameter if !matches!(self.state, State::Instantiated | State::InitializationMode) => {
                    return Err(format!("variable {} is a fixed parameter: it cannot be set after initialisation (state {})", v.name, self.state));
                }
                Causality::Parameter => {}
                other => return Err(format!("variable {} is a{} {}: it cannot be set", v.name, if other == Causality::Input || other == Causality::Output { "n" } else { "" }, other.as_str())),
            }
            changes.push((v, value));
        }
        self.model.set_strings(&changes)
    }

    /// Gets String values; every reference is checked before any value is produced.
    pub fn get_strings(&mut self, vrs: &[u32]) -> Result<Vec<String>, CallError> {
        let table = self.table.get();
        for &vr in vrs {
            table.variable(vr, Type::String)?;
        }
        vrs.iter().map(|&vr| self.model.get_string(table.variable(vr, Type::String)?)).collect()
    }

    /// Whether `vrs` of type `ty` is the list the last [`Instance::get`]
    /// checked and found good (another edition's shell skips its own checks then).
    pub fn is_checked_get(&self, ty: Type, vrs: &[u32]) -> bool {
        self.spare.checked_get.ty == Some(ty) && self.spare.checked_get.vrs.as_slice() == vrs
    }

    /// Gets values of one type; every reference is checked before any value is written.
    pub fn get(&mut self, ty: Type, vrs: &[u32], values: &mut [f64]) -> Result<(), CallError> {
        let table = self.table.borrow();
        let variables = table.variables();
        if !self.is_checked_get(ty, vrs) {
            let checked = &mut self.spare.checked_get;
            if !table.all_of_type(vrs, ty) {
                for &vr in vrs {
                    table.variable(vr, ty)?;
                }
            }
            checked.has_inputs = vrs.iter().any(|&vr| table.input_slot_of(vr).is_some());
            checked.ty = Some(ty);
            checked.vrs.clear();
            checked.vrs.extend_from_slice(vrs);
            checked.number += 1;
        }
        // The model's values in one call, then the inputs the shell keeps.
        let checked = &self.spare.checked_get;
        self.model.get_many(variables, vrs, checked.number, &self.signals, values)?;
        if checked.has_inputs {
            for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
                if let Some(slot) = table.input_slot(&variables[vr as usize]) {
                    *out = self.signals.inputs[slot];
                }
            }
        }
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: first derivatives of inputs for the next step.
    pub fn set_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &[f64]) -> Result<(), CallError> {
        let table = self.table.borrow();
        if !table.description.can_interpolate_inputs {
            return Err("input derivatives are not supported (canInterpolateInputs = false)".into());
        }
        // Checked completely first (one pass, no early exit: the usual call
        // passes), then written in place; a refusal is named by the loop below.
        let valid = vrs.iter().zip(orders).zip(values).fold(true, |ok, ((&vr, &order), &value)| ok & (table.input_slot_of(vr).is_some() & (order == 1) & value.is_finite()));
        if !valid {
            for ((&vr, &order), &value) in vrs.iter().zip(orders).zip(values) {
                let v = table.variable(vr, Type::Real)?;
                if table.input_slot(v).is_none() {
                    return Err(format!("variable {} is not an input: only inputs take derivatives", v.name));
                };
                if order != 1 {
                    return Err(format!("derivative order {order} for {} is not supported: only order 1 (maxInputDerivativeOrder)", v.name));
                }
                if !value.is_finite() {
                    return Err(format!("derivative of {} = {value} is not allowed: it must be finite", v.name));
                }
            }
        }
        // The first call of a step takes the spare buffer (sized once: the
        // resize is a no-op after the first step) and zeroes it.
        let n = table.n_inputs();
        let spare = &mut self.spare.slopes;
        let slopes = self.signals.slopes.get_or_insert_with(|| {
            let mut zeros = std::mem::take(spare);
            zeros.resize(n, 0.0);
            zeros.fill(0.0);
            zeros
        });
        for (&vr, &value) in vrs.iter().zip(values) {
            if let Some(slot) = table.input_slot_of(vr) {
                slopes[slot] = value;
            }
        }
        Ok(())
    }

    /// `fmi2GetRealOutputDerivatives`: every reference and order is checked
    /// before any value is written.
    pub fn get_output_derivatives(&mut self, vrs: &[u32], orders: &[i32], values: &mut [f64]) -> Result<(), CallError> {
        let table = self.table.get();
        let max = M::max_output_derivative_order();
        for (&vr, &order) in vrs.iter().zip(orders) {
            let v = table.variable(vr, Type::Real)?;
            if v.causality != Causality::Output {
                return Err(format!("variable {} is not an output: only outputs have derivatives", v.name));
            }
            if order < 1 || i64::from(order) > i64::from(max) {
                return Err(format!("derivative order {order} for {} is not supported: orders 1 to {max} (maxOutputDerivativeOrder)", v.name));
            }
        }
        for ((&vr, &order), out) in vrs.iter().zip(orders).zip(values.iter_mut()) {
            let v = table.variable(vr, Type::Real)?;
            *out = self.model.output_derivative(v, order as u32, &self.signals)?;
        }
        Ok(())
    }

    /// `fmi2DoStep`: advances from `current` to `current + h`.
    pub fn do_step(&mut self, current: f64, h: f64) -> Result<(), CallError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("communicationStepSize = {h} is not allowed: it must be positive and finite"));
        }
        let time = self.signals.time;
        let tol = TIME_TOLERANCE * time.abs().max(h).max(1.0);
        if !current.is_finite() || (current - time).abs() > tol {
            return Err(format!("currentCommunicationPoint = {current} is not the FMU's time {time}: it must equal the end of the previous step"));
        }
        // The inputs at the end, in the spare buffer (sized once), swapped in on success.
        let inputs = &self.signals.inputs;
        let inputs_end = &mut self.spare.inputs_end;
        inputs_end.resize(inputs.len(), 0.0);
        match &self.signals.slopes {
            Some(slopes) => inputs_end.iter_mut().zip(inputs.iter().zip(slopes)).for_each(|(end, (u, s))| *end = u + h * s),
            None => inputs_end.copy_from_slice(inputs),
        }
        // One pass without an early exit (it vectorises); the name only on a refusal.
        if !inputs_end.iter().fold(true, |ok, u| ok & u.is_finite()) {
            let i = inputs_end.iter().position(|u| !u.is_finite()).unwrap_or(0);
            let table = self.table.get();
            let name = table.variables().iter().filter(|v| v.causality == Causality::Input).nth(i).map_or("?", |v| v.name.as_str());
            return Err(format!("the step of {h} s would take input {name} beyond the finite numbers along its derivative; the state is unchanged"));
        }
        // Continue from the master's time, so that its clock and ours never drift apart.
        let step = Step { t0: current, h, inputs: &self.signals.inputs, slopes: self.signals.slopes.as_deref(), inputs_end: &self.spare.inputs_end };
        self.model.do_step(&step)?;
        std::mem::swap(&mut self.signals.inputs, &mut self.spare.inputs_end);
        if let Some(slopes) = self.signals.slopes.take() {
            self.spare.slopes = slopes;
        }
        self.signals.time = current + h;
        Ok(())
    }

    /// Model Exchange: `nx` must be the number of continuous states.
    fn check_state_count(&self, n: usize, what: &str) -> Result<(), CallError> {
        let nx = self.table.get().states().len();
        if n != nx {
            return Err(format!("{what} = {n} is not allowed: this FMU has {nx} continuous states (numberOfContinuousStates)"));
        }
        Ok(())
    }

    pub fn enter_event_mode(&mut self) {
        self.state = State::EventMode;
    }

    pub fn enter_continuous_time_mode(&mut self) {
        self.state = State::ContinuousTimeMode;
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, time: f64) -> Result<(), CallError> {
        if !time.is_finite() {
            return Err(format!("time = {time} is not allowed: it must be finite"));
        }
        let before = std::mem::replace(&mut self.signals.time, time);
        if let Err(e) = self.model.set_time(&self.signals) {
            self.signals.time = before;
            return Err(e);
        }
        Ok(())
    }

    /// `fmi2SetContinuousStates`: all finite, all or none.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), CallError> {
        self.check_state_count(x.len(), "nx")?;
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let table = self.table.get();
            let name = &table.variables()[table.states()[i].0 as usize].name;
            return Err(format!("x[{i}] ({name}) = {v} is not allowed: states must be finite"));
        }
        self.model.set_continuous_states(x, &self.signals)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Result<(), CallError> {
        self.check_state_count(out.len(), "nx")?;
        self.model.continuous_states(&self.signals, out)
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Result<(), CallError> {
        self.check_state_count(out.len(), "nx")?;
        self.model.derivatives(&self.signals, out)
    }

    /// `fmi2GetNominalsOfContinuousStates`, from the table.
    pub fn get_nominals(&self, out: &mut [f64]) -> Result<(), CallError> {
        self.check_state_count(out.len(), "nx")?;
        let table = self.table.get();
        for (o, &(s, _)) in out.iter_mut().zip(table.states()) {
            *o = table.variables()[s as usize].nominal.unwrap_or(1.0);
        }
        Ok(())
    }

    /// `fmi2GetDirectionalDerivative`: unknowns are outputs (and, in Model
    /// Exchange, state derivatives), knowns inputs (and states); all checked
    /// before anything is written.
    pub fn directional_derivative(&mut self, unknowns: &[u32], knowns: &[u32], seeds: &[f64], out: &mut [f64]) -> Result<(), CallError> {
        if !M::provides_directional_derivative() {
            return Err("directional derivatives are not provided (providesDirectionalDerivative = false)".into());
        }
        let table = self.table.get();
        let me = self.interface == Interface::ModelExchange;
        let mut u = Vec::with_capacity(unknowns.len());
        for &vr in unknowns {
            let v = table.variable(vr, Type::Real)?;
            let derivative = table.derivative_index(v).is_some();
            if !(v.causality == Causality::Output || (me && derivative)) {
                let allowed = if me { "outputs and state derivatives" } else { "outputs (state derivatives in Model Exchange)" };
                return Err(format!("vUnknown_ref: variable {} is not an unknown of a directional derivative: only {allowed}", v.name));
            }
            u.push(v);
        }
        let mut k = Vec::with_capacity(knowns.len());
        for (&vr, &seed) in knowns.iter().zip(seeds) {
            let v = table.variable(vr, Type::Real)?;
            let state = table.state_index(v).is_some();
            if !(v.causality == Causality::Input || (me && state)) {
                let allowed = if me { "inputs and continuous states" } else { "inputs (states in Model Exchange)" };
                return Err(format!("vKnown_ref: variable {} is not a known of a directional derivative: only {allowed}", v.name));
            }
            if !seed.is_finite() {
                return Err(format!("dvKnown for {} = {seed} is not allowed: it must be finite", v.name));
            }
            k.push((v, seed));
        }
        self.model.directional_derivative(&u, &k, &self.signals, out)
    }

    pub fn capture(&self) -> Snapshot<M> {
        Snapshot { state: self.state, signals: self.signals.clone(), saved: self.model.capture() }
    }

    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.state = s.state;
        self.signals = s.signals.clone();
        self.model.restore(&s.saved);
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        s.serialize(&self.table.get())
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Snapshot<M>, String> {
        Snapshot::deserialize(bytes, &self.table.get())
    }
}
