//! The vehicle behind the FMI calls, as a model of the export shell: the shell
//! checks causality, state, ranges and finite inputs, keeps time and inputs
//! ([`Signals`]); this keeps the vehicle, its exact stepping, the rear-input
//! delay line and the calculated parameters. Every method checks completely
//! before it changes anything, so a refused call leaves the instance as it was.

use fmi2_export::{CallError, Causality, Interface, Model, Reader, Signals, State, Step, Success, Type, Variable, Writer};
use model_description::{Binding, Calculated};
use railvehicle::stability::{critical_speed, max_real_eigenvalue, NoEigenvalues, INSTABILITY_THRESHOLD};
use railvehicle::{Inputs, Outputs, Parameters, Ports, Simulator, SimulatorState, Vehicle, NP, NU, N_INPUTS};

use crate::delay::{DelayLine, Segment};
use crate::snapshot::Saved;
use railvehicle::continuous::{ContinuousVehicle, SlotMap, N_SLOTS};

/// A list of value references with each one's place in the outputs' array
/// ([`Reads::ELSEWHERE`]: asked of [`VehicleInstance::value`]).
#[derive(Default)]
struct Reads {
    /// The shell's number of the list (`Model::get_many`).
    list: Option<u64>,
    places: Vec<u16>,
    any_output: bool,
    /// Every one in the array: the values are copied from it, nothing else asked.
    only_outputs: bool,
}

impl Reads {
    const ELSEWHERE: u16 = u16::MAX;

    /// Made for `vrs`, list number `list`, unless it is the list of last time.
    fn update(&mut self, list: u64, vrs: &[u32], slots: &[Option<u16>]) {
        if self.list != Some(list) {
            self.list = Some(list);
            self.places.clear();
            self.places.extend(vrs.iter().map(|&vr| slots.get(vr as usize).copied().flatten().unwrap_or(Reads::ELSEWHERE)));
            self.any_output = self.places.iter().any(|&k| k != Reads::ELSEWHERE);
            self.only_outputs = self.places.iter().all(|&k| k != Reads::ELSEWHERE);
        }
    }
}

pub struct VehicleInstance {
    pub(crate) params: Parameters,
    pub(crate) delay_rear: bool,
    pub(crate) sim: Simulator,
    pub(crate) history: DelayLine,
    /// The outputs for the inputs and time the shell last handed over, as an
    /// array (`Outputs::to_array`) with `carbody.ayRms` after them ([`AY_RMS`]),
    /// read by value reference through `slots`; valid while `fresh`.
    flat: [f64; FLAT],
    fresh: bool,
    /// The state and running RMS passed the cheap bound of [`Self::first_non_finite`]
    /// since the simulator last changed: a set of inputs alone then bounds only
    /// the inputs (the state's part stands). Cleared with `fresh`.
    state_bounded: bool,
    /// For each value reference of an output, its place in `flat`.
    slots: Vec<Option<u16>>,
    /// The places of the last list of references read together (a master reads the same every step).
    reads: Reads,
    /// Largest real eigenvalue part and critical speed, computed when asked.
    stability: Option<f64>,
    critical: Option<Result<f64, NoEigenvalues>>,
    /// The Real inputs and outputs (binding, value reference), which must stay finite.
    signals: Vec<(Binding, u32)>,
    /// Model Exchange: the master's solver integrates, and delays the rear inputs.
    interface: Interface,
    /// The state before the step in progress, kept in one buffer (no allocation per step).
    undo: SimulatorState,
}

/// The outputs' array: [`Outputs::to_array`], then the running RMS (kept by
/// the simulator), padded to a power of two: a place masked with `FLAT - 1`
/// is then in bounds for the compiler too, and the copy of every step has no checks.
const FLAT: usize = (Outputs::LEN + 1).next_power_of_two();
const AY_RMS: usize = Outputs::LEN;

/// The shell's inputs (table order) as the model's input vector:
/// `[yt1, κ1, θ1, yt2, κ2, θ2]`, then the ports (`Inputs::to_vector`).
fn vector(u: &[f64]) -> [f64; N_INPUTS] {
    *as_vector(u)
}

/// [`vector`] without the copy.
fn as_vector(u: &[f64]) -> &[f64; N_INPUTS] {
    u.try_into().expect("the table has the model's inputs, in its order")
}

impl VehicleInstance {
    /// After the simulator changed: outputs and the state's bound are to be worked out again.
    pub(crate) fn invalidate(&mut self) {
        self.fresh = false;
        self.state_bounded = false;
    }

    /// After the parameters changed under it (a restored FMU state of another vehicle).
    pub(crate) fn forget_stability(&mut self) {
        self.stability = None;
        self.critical = None;
    }

    /// Cached: parameter sets compute it (and refuse a vehicle without eigenvalues).
    pub(crate) fn max_real_eigenvalue(&mut self) -> Result<f64, NoEigenvalues> {
        if let Some(m) = self.stability {
            return Ok(m);
        }
        let m = max_real_eigenvalue(self.sim.vehicle())?;
        self.stability = Some(m);
        Ok(m)
    }

    fn critical_speed(&mut self) -> Result<f64, NoEigenvalues> {
        let params = &self.params;
        // None in the search range reads as its ceiling, not +inf (importers
        // refuse non-finite values): `V < criticalSpeed` still reads "stable".
        let finite = |c: railvehicle::stability::CriticalSpeed| match c {
            railvehicle::stability::CriticalSpeed::NoneBelow { max_speed } => max_speed,
            c => c.value(),
        };
        *self.critical.get_or_insert_with(|| critical_speed(params).map(finite))
    }

    /// The first input or output that is not finite with these signals. The
    /// FMU never reports success with one.
    pub(crate) fn first_non_finite_signal(&mut self, signals: &Signals) -> Option<(String, f64)> {
        self.first_non_finite(&signals.inputs, signals.time)
    }

    /// Only inputs changed (`signals` holds them): no vehicle to rebuild, but
    /// the outputs must stay finite; `changes` lists them for the refusal.
    fn inputs_changed<'a>(&mut self, signals: &Signals, changes: impl FnOnce() -> Vec<(&'a str, f64)>) -> Result<(), CallError> {
        // The simulator is as it was: the outputs change, the state's bound stands.
        self.fresh = false;
        let inputs_bounded = self.state_bounded && self.surely_finite_with(&[], &signals.inputs, signals.time);
        if inputs_bounded {
            return Ok(());
        }
        if let Some((name, value)) = self.first_non_finite_signal(signals) {
            // The outputs computed for the refused inputs are not the instance's.
            self.fresh = false;
            let set: Vec<String> = changes().iter().map(|(v, value)| format!("{v} = {value:e}")).collect();
            return Err(format!("{} would make {name} = {value}: values this large are beyond what the model can represent (nothing was set)", set.join(", ")));
        }
        Ok(())
    }

    /// Moves the simulator to `state` (`Err` if the simulator refuses it),
    /// unless that makes an input or output non-finite: then the state before
    /// stays and the signal is named.
    fn move_to(&mut self, state: SimulatorState, signals: &Signals) -> Result<Option<(String, f64)>, String> {
        let before = self.sim.state().clone();
        self.sim.restore(state)?;
        self.invalidate();
        let non_finite = self.first_non_finite_signal(signals);
        if non_finite.is_some() {
            self.sim.restore(before).expect("the state before the call");
            self.invalidate();
        }
        Ok(non_finite)
    }

    /// [`Self::first_non_finite_signal`] for the inputs `inputs` at `time`.
    fn first_non_finite(&mut self, inputs: &[f64], time: f64) -> Option<(String, f64)> {
        // The usual answer without computing the outputs: state and inputs
        // of ordinary size (the outputs wait for a get, computed once).
        // Bounds on state and inputs together: passing them bounds the state's part too.
        if self.sim.ay_rms().is_finite() && self.surely_finite_with(&self.sim.state().x, inputs, time) {
            self.state_bounded = true;
            return None;
        }
        self.first_non_finite_computed(inputs, time)
    }

    /// The model's cheap bound for state `x` (empty: its part stands) and the
    /// shell's `inputs` at `time` as the model sees them; without the delay
    /// they are the model's input vector already.
    fn surely_finite_with(&self, x: &[f64], inputs: &[f64], time: f64) -> bool {
        let vehicle = self.sim.vehicle();
        if self.delay_rear {
            vehicle.outputs_surely_finite(x, &self.effective_inputs(inputs, time))
        } else {
            vehicle.outputs_surely_finite_vector(x, as_vector(inputs))
        }
    }

    /// [`Self::first_non_finite`] when the bounds do not decide: from the outputs themselves.
    #[cold]
    fn first_non_finite_computed(&mut self, inputs: &[f64], time: f64) -> Option<(String, f64)> {
        // Next cheapest: a finite sum of every output and input means each is finite.
        let sum = self.outputs(inputs, time).iter().sum::<f64>() + inputs.iter().sum::<f64>();
        if sum.is_finite() {
            return None;
        }
        let (vr, value) = (0..self.signals.len())
            .map(|k| {
                let (binding, vr) = self.signals[k];
                (vr, self.value(vr, binding, "", inputs, time).unwrap_or(f64::NAN))
            })
            .find(|(_, value)| !value.is_finite())?;
        // Rare: the names are looked up in a table built for the message (no static).
        Some((model_description::build_table()[vr as usize].name.clone(), value))
    }

    /// The value of variable `vr`, bound to `binding`.
    fn value(&mut self, vr: u32, binding: Binding, name: &str, inputs: &[f64], time: f64) -> Result<f64, CallError> {
        let calculated = |r: Result<f64, NoEigenvalues>| r.map_err(|e| format!("{name} cannot be computed: {e}"));
        Ok(match binding {
            Binding::Input(j) => inputs[j],
            // Rigid (+inf inside the model) reads as RIGID: importers refuse non-finite values.
            Binding::Parameter(p) => railvehicle::finite_encoding(self.params.get(p)),
            Binding::DelayRearInputs => f64::from(u8::from(self.delay_rear)),
            Binding::Calculated(c) => {
                let d = self.sim.vehicle().derived();
                match c {
                    Calculated::F11 => d.f11,
                    Calculated::F22 => d.f22,
                    Calculated::F23 => d.f23,
                    Calculated::Epsilon => d.epsilon,
                    Calculated::Td => d.delay,
                    Calculated::MaxRealEigenvalue => calculated(self.max_real_eigenvalue())?,
                    Calculated::CriticalSpeed => calculated(self.critical_speed())?,
                }
            }
            Binding::Output(_) => match self.slots.get(vr as usize).copied().flatten() {
                Some(k) => self.outputs(inputs, time)[usize::from(k)],
                None => return Err(format!("{name} has no place among the outputs")),
            },
            Binding::State(k) => self.full_state()[k],
            Binding::Derivative(k) => self.full_derivatives(inputs, time)[k],
        })
    }

    /// The model state on the full vector of Model Exchange (`railvehicle::continuous`).
    fn full_state(&self) -> [f64; N_SLOTS] {
        let state = self.sim.state();
        SlotMap::new(self.sim.vehicle()).gather(&state.x, state.ay_squared_integral)
    }

    fn full_derivatives(&self, inputs: &[f64], time: f64) -> [f64; N_SLOTS] {
        let slots = SlotMap::new(self.sim.vehicle());
        let state = self.sim.state();
        let cv = ContinuousVehicle { vehicle: self.sim.vehicle(), slots: &slots };
        cv.derivatives(&slots.gather(&state.x, state.ay_squared_integral), &self.effective_inputs(inputs, time))
    }

    /// A direction of the inputs as the model sees it: with the FMU's delay
    /// the rear inputs are the recorded history (fixed now), or, before
    /// anything was recorded, the front inputs themselves.
    fn effective_direction(&self, du: [f64; N_INPUTS]) -> Inputs {
        let mut d = du;
        if self.delay_rear {
            let rear = if self.history.segments().next().is_none() { [du[0], du[1], du[2]] } else { [0.0; 3] };
            d[3..NU].copy_from_slice(&rear);
        }
        Inputs::from_vector(d)
    }

    /// The exact directional derivative of `unknowns` along the seeds of
    /// `knowns` (inputs and states), from the model's matrices.
    fn directional(&mut self, unknowns: &[&Variable<Binding>], knowns: &[(&Variable<Binding>, f64)], signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        let mut du = [0.0; N_INPUTS];
        let mut dfull = [0.0; N_SLOTS];
        for (v, seed) in knowns {
            match v.binding {
                Binding::Input(j) => du[j] += seed,
                Binding::State(k) => dfull[k] += seed,
                _ => return Err(format!("variable {} is not an input or a state", v.name)),
            }
        }
        let slots = SlotMap::new(self.sim.vehicle());
        let cv = ContinuousVehicle { vehicle: self.sim.vehicle(), slots: &slots };
        let state = self.sim.state();
        let full = slots.gather(&state.x, state.ay_squared_integral);
        let (u, du) = (self.effective_inputs(&signals.inputs, signals.time), self.effective_direction(du));
        let (dx, d_integral) = slots.scatter(&dfull);
        let along = cv.outputs_along(&state.x, &u, &dx, &du);
        let derivatives = cv.derivatives_along(&full, &u, &dfull, &du);
        let rms = self.sim.ay_rms();
        for (o, v) in out.iter_mut().zip(unknowns) {
            *o = match v.binding {
                // ayRms = sqrt(I / t): dI / (2 t ayRms); at I = 0 (no motion yet) its one-sided slope is infinite, read as 0.
                Binding::Output(q) => q.eval(&along).unwrap_or(if rms > 0.0 { d_integral / (2.0 * state.time * rms) } else { 0.0 }),
                Binding::Derivative(k) => derivatives[k],
                _ => return Err(format!("variable {} is not an output or a state derivative", v.name)),
            };
        }
        Ok(())
    }

    /// The inputs the model sees now: the rear track from the delay line when
    /// the FMU delays (the ports are never delayed).
    fn effective_inputs(&self, inputs: &[f64], time: f64) -> Inputs {
        let mut u = vector(inputs);
        if self.delay_rear {
            let rear = self.delayed_front(&u, time);
            u[3..NU].copy_from_slice(&rear);
        }
        Inputs::from_vector(u)
    }

    fn delayed_front(&self, u: &[f64; N_INPUTS], t: f64) -> [f64; 3] {
        let td = self.sim.vehicle().derived().delay;
        if self.history.segments().next().is_none() {
            // Nothing recorded yet: the track as it is now extends backwards.
            [u[0], u[1], u[2]]
        } else {
            self.history.delayed(t, td)
        }
    }

    /// Computed once for the inputs and time the shell hands over (until they change).
    fn outputs(&mut self, inputs: &[f64], time: f64) -> &[f64; FLAT] {
        if !self.fresh {
            let u = self.effective_inputs(inputs, time);
            // FLAT > Outputs::LEN (const), so the chunk is always there.
            if let Some(head) = self.flat.first_chunk_mut() {
                self.sim.outputs_into(&u, head);
            }
            self.flat[AY_RMS] = self.sim.ay_rms();
            self.fresh = true;
        }
        &self.flat
    }

    /// The step itself; on an error the caller puts everything back.
    fn advance(&mut self, step: &Step) -> Result<(), CallError> {
        let (t0, h) = (step.t0, step.h);
        let slopes = step.slopes.map(vector);
        if self.delay_rear {
            self.step_with_delay(t0, h, vector(step.inputs), slopes)?;
        } else {
            let u = Inputs::from_vector(vector(step.inputs));
            let s = slopes.map(Inputs::from_vector);
            self.sim.step(h, &u, s.as_ref()).map_err(|e| e.to_string())?;
        }
        self.invalidate();
        // The wear number is quadratic in the state: it overflows long before
        // the state does (an unstable vehicle, an astronomical input).
        match self.first_non_finite(step.inputs_end, t0 + h) {
            Some((name, value)) => Err(format!(
                "the step from t = {t0} s to {} s would make {name} = {value}: the vehicle's motion grows beyond what the outputs can represent (an unstable vehicle, or inputs or a state far too large); the state is unchanged",
                t0 + h
            )),
            None => Ok(()),
        }
    }

    /// A step whose rear inputs come from the delay line, split at its segment boundaries.
    fn step_with_delay(&mut self, t0: f64, h: f64, inputs: [f64; N_INPUTS], slopes: Option<[f64; N_INPUTS]>) -> Result<(), CallError> {
        let td = self.sim.vehicle().derived().delay;
        let front_slope = slopes.map(|s| [s[0], s[1], s[2]]).unwrap_or([0.0; 3]);
        let front = Segment { start: t0, value: [inputs[0], inputs[1], inputs[2]], slope: front_slope };
        if self.history.segments().next().is_none() {
            // Before the first recorded input the track is as it was at the start
            // (a segment that starts before any time the delay will look at).
            self.history.push(Segment { start: t0 - td - 1.0, value: front.value, slope: [0.0; 3] });
        }
        self.history.push(front);
        let t1 = t0 + h;
        let mut cuts = self.history.breakpoints(t0, t1, td, 1e-9 * h);
        cuts.push(t1);
        let linear = slopes.is_some() || self.history.segments().any(|s| s.slope != [0.0; 3]);
        // The ports, linear over the whole step like the front track.
        let mut port_value = [0.0; NP];
        port_value.copy_from_slice(&inputs[NU..]);
        let mut port_slope = [0.0; NP];
        if let Some(s) = &slopes {
            port_slope.copy_from_slice(&s[NU..]);
        }
        let mut t = t0;
        for &cut in &cuts {
            let sub = cut - t;
            let rear = self.history.segment_at(0.5 * (t + cut) - td);
            let f = front.at(t);
            let r = rear.at(t - td);
            let dt = t - t0;
            let ports = if dt == 0.0 { port_value } else { std::array::from_fn(|k| port_value[k] + dt * port_slope[k]) };
            let u = Inputs { ports: Ports::from_array(ports), ..Inputs::from_array([f[0], f[1], f[2], r[0], r[1], r[2]]) };
            let s = [front.slope[0], front.slope[1], front.slope[2], rear.slope[0], rear.slope[1], rear.slope[2]];
            let slope = linear.then(|| Inputs { ports: Ports::from_array(port_slope), ..Inputs::from_array(s) });
            self.sim.step(sub, &u, slope.as_ref()).map_err(|e| e.to_string())?;
            t = cut;
        }
        self.history.forget_before(t1 - td);
        Ok(())
    }
}

impl Model for VehicleInstance {
    type Binding = Binding;
    type Saved = Saved;

    fn describe() -> fmi2_export::Description<Binding> {
        model_description::shell::describe()
    }

    fn new(variables: &[Variable<Binding>]) -> VehicleInstance {
        let params = Parameters::default();
        let signals = variables
            .iter()
            .filter(|v| v.ty == Type::Real && matches!(v.causality, Causality::Input | Causality::Output))
            .map(|v| (v.binding, v.value_reference))
            .collect();
        let sim = Simulator::new(&params);
        let undo = sim.state().clone();
        // Where each output is in the array form: the output read from outputs
        // numbered by their place; the one they do not hold is the running RMS.
        let numbered = Outputs::from_array(std::array::from_fn(|k| k as f64));
        let mut slots = vec![None; variables.len()];
        for v in variables {
            if let Binding::Output(q) = v.binding {
                slots[v.value_reference as usize] = Some(q.eval(&numbered).map_or(AY_RMS, |k| k as usize) as u16);
            }
        }
        VehicleInstance { sim, params, delay_rear: false, history: DelayLine::default(), flat: [0.0; FLAT], fresh: false, state_bounded: false, slots, reads: Reads::default(), stability: None, critical: None, signals, interface: Interface::CoSimulation, undo }
    }

    fn get(&mut self, v: &Variable<Binding>, signals: &Signals) -> Result<f64, CallError> {
        // The master's every step: an output once the outputs are computed.
        if let (Some(Some(k)), true) = (self.slots.get(v.value_reference as usize), self.fresh) {
            return Ok(self.flat[usize::from(*k)]);
        }
        self.value(v.value_reference, v.binding, &v.name, &signals.inputs, signals.time)
    }

    /// The outputs from their array, computed once for the call.
    fn get_many(&mut self, variables: &[Variable<Binding>], vrs: &[u32], list: u64, signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        self.reads.update(list, vrs, &self.slots);
        if self.reads.any_output {
            self.outputs(&signals.inputs, signals.time);
        }
        if self.reads.only_outputs {
            // The master's every step: a copy from the array, nothing to refuse.
            for (o, &k) in out.iter_mut().zip(&self.reads.places) {
                *o = self.flat[usize::from(k) & (FLAT - 1)];
            }
            return Ok(());
        }
        let reads = std::mem::take(&mut self.reads);
        let mut outcome = Ok(());
        for ((&vr, &k), o) in vrs.iter().zip(&reads.places).zip(out.iter_mut()) {
            if k != Reads::ELSEWHERE {
                *o = self.flat[usize::from(k)];
                continue;
            }
            let v = &variables[vr as usize];
            if v.causality != Causality::Input {
                match self.value(vr, v.binding, &v.name, &signals.inputs, signals.time) {
                    Ok(value) => *o = value,
                    Err(e) => {
                        outcome = Err(e);
                        break;
                    }
                }
            }
        }
        self.reads = reads;
        outcome
    }

    /// Parameters are checked together: each may be in range while the set
    /// gives no usable model (extreme masses, say).
    fn set(&mut self, changes: &[(&Variable<Binding>, f64)], signals: &Signals) -> Result<(), CallError> {
        if changes.iter().all(|(v, _)| matches!(v.binding, Binding::Input(_))) {
            return self.inputs_changed(signals, || changes.iter().map(|(v, value)| (v.name.as_str(), *value)).collect());
        }
        let mut params = self.params.clone();
        let mut params_changed = false;
        for (v, value) in changes {
            if let Binding::Parameter(p) = v.binding {
                params.set(p, *value).expect("range checked by the shell");
                params_changed = true;
            }
        }
        let vehicle = if params_changed {
            let names: Vec<&str> = changes.iter().filter(|(v, _)| matches!(v.binding, Binding::Parameter(_))).map(|(v, _)| v.name.as_str()).collect();
            let unusable = |e: &dyn std::fmt::Display| format!("variables {} give no usable model: {e}", names.join(", "));
            let vehicle = Vehicle::try_new(&params).map_err(|e| unusable(&e))?;
            // Its stability is asked for at initialisation: a vehicle without
            // eigenvalues is refused now, with the values that made it.
            let growth = max_real_eigenvalue(&vehicle).map_err(|e| unusable(&e))?;
            Some((vehicle, growth))
        } else {
            None
        };
        if self.interface == Interface::ModelExchange && changes.iter().any(|(v, value)| v.binding == Binding::DelayRearInputs && *value != 0.0) {
            return Err("delayRearInputs = true is not available in Model Exchange: there the master delays the rear inputs itself \
(track2.* = track1.* delayed by Td = 2 lwx / V, e.g. Simulink's Transport Delay block); Co-Simulation has the FMU's own delay"
                .into());
        }
        let undo_delay = self.delay_rear;
        for (v, value) in changes {
            if v.binding == Binding::DelayRearInputs {
                self.delay_rear = *value != 0.0;
            }
        }
        let replaced = vehicle.map(|(vehicle, growth)| {
            let params = std::mem::replace(&mut self.params, params);
            let sim = std::mem::replace(&mut self.sim, Simulator::from_vehicle(vehicle));
            (params, sim, self.stability.replace(growth), self.critical.take())
        });
        self.invalidate();
        // Outputs feel the inputs at once: a finite but astronomical track
        // offset overflows the quadratic wear number.
        if let Some((name, value)) = self.first_non_finite_signal(signals) {
            self.delay_rear = undo_delay;
            if let Some((params, sim, stability, critical)) = replaced {
                (self.params, self.sim, self.stability, self.critical) = (params, sim, stability, critical);
            }
            self.invalidate();
            let set: Vec<String> = changes.iter().map(|(v, value)| format!("{} = {value:e}", v.name)).collect();
            return Err(format!("{} would make {name} = {value}: values this large are beyond what the model can represent (nothing was set)", set.join(", ")));
        }
        Ok(())
    }

    /// The master's call of every step, without a list of changes. The shell
    /// calls it with inputs only (its input slots, the variables of causality
    /// input, are those bound to `Binding::Input`: tested below), so there is
    /// nothing to sort out.
    fn set_inputs(&mut self, variables: &[Variable<Binding>], vrs: &[u32], values: &[f64], signals: &Signals) -> Result<(), CallError> {
        debug_assert!(vrs.iter().all(|&vr| matches!(variables[vr as usize].binding, Binding::Input(_))));
        self.inputs_changed(signals, || vrs.iter().zip(values).map(|(&vr, &value)| (variables[vr as usize].name.as_str(), value)).collect())
    }

    /// Starts the run from rest; warns if the vehicle is unstable at `V`.
    fn exit_initialization(&mut self, _signals: &Signals) -> Result<Success, CallError> {
        let growth = self.max_real_eigenvalue().map_err(|e| e.to_string())?;
        self.sim.reset();
        self.history.clear();
        self.invalidate();
        if growth > INSTABILITY_THRESHOLD {
            let critical = match self.critical_speed() {
                Ok(v) => format!("{v} m/s"),
                Err(e) => format!("unknown ({e})"),
            };
            Ok(Success::Warning(format!(
                "the vehicle is unstable at V = {} m/s: largest real eigenvalue {growth:.6e} 1/s; critical speed {critical}. Simulating on.",
                self.params.speed(),
            )))
        } else {
            Ok(Success::Ok)
        }
    }

    /// Advances exactly; a refused step changes nothing.
    fn do_step(&mut self, step: &Step) -> Result<(), CallError> {
        let before = self.sim.state();
        self.undo.x.clone_from(&before.x);
        (self.undo.time, self.undo.ay_squared_integral) = (before.time, before.ay_squared_integral);
        // The delay line changes only when the FMU delays (empty otherwise: no copy).
        let history = self.delay_rear.then(|| self.history.clone());
        if let Err(e) = self.advance(step) {
            self.sim.restore(self.undo.clone()).expect("the state before the step");
            if let Some(history) = history {
                self.history = history;
            }
            self.invalidate();
            return Err(e);
        }
        Ok(())
    }

    fn capture(&self) -> Saved {
        Saved::capture(self)
    }

    fn restore(&mut self, saved: &Saved) {
        saved.restore(self);
    }

    fn encode(saved: &Saved, signals: &Signals, w: &mut Writer) {
        saved.encode(signals, w);
    }

    fn decode(r: &mut Reader, state: State, _n_inputs: usize) -> Result<(Saved, Signals), String> {
        Saved::decode(r, state)
    }

    fn output_dependencies(_variables: &[Variable<Binding>]) -> Vec<(u32, Vec<u32>)> {
        model_description::shell::dependencies()
    }

    fn documentation() -> String {
        model_description::documentation::body()
    }

    fn model_exchange() -> bool {
        true
    }

    fn set_interface(&mut self, interface: Interface) {
        self.interface = interface;
    }

    fn continuous_states(&mut self, _signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        out.copy_from_slice(&self.full_state());
        Ok(())
    }

    /// Slots the layout lacks are ignored; the integral behind `carbody.ayRms`
    /// is kept at 0 or above (a solver's round-off may dip it below). States
    /// whose outputs would not be finite are refused, nothing changed, as
    /// inputs are (`fmi2SetReal`).
    fn set_continuous_states(&mut self, x: &[f64], signals: &Signals) -> Result<(), CallError> {
        let full: [f64; N_SLOTS] = x.try_into().map_err(|_| format!("{} states given, {N_SLOTS} expected", x.len()))?;
        let (x, integral) = SlotMap::new(self.sim.vehicle()).scatter(&full);
        let state = SimulatorState { x, time: signals.time - signals.start_time, ay_squared_integral: integral.max(0.0) };
        if let Some((name, value)) = self.move_to(state, signals)? {
            return Err(format!("these states would make {name} = {value}: values this large are beyond what the model can represent (nothing was set)"));
        }
        Ok(())
    }

    fn derivatives(&mut self, signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        out.copy_from_slice(&self.full_derivatives(&signals.inputs, signals.time));
        Ok(())
    }

    /// The running RMS divides by the time since the start: a time too far
    /// from it for a double, or so close that the RMS overflows, is refused.
    fn set_time(&mut self, signals: &Signals) -> Result<(), CallError> {
        let mut state = self.sim.state().clone();
        state.time = signals.time - signals.start_time;
        let (t, start) = (signals.time, signals.start_time);
        let beyond = |what: String| format!("time = {t:e} {what}: beyond what the model can represent (the time is unchanged)");
        match self.move_to(state, signals) {
            Ok(None) => Ok(()),
            Ok(Some((name, value))) => Err(beyond(format!("would make {name} = {value}"))),
            Err(_) => Err(beyond(format!("is {:e} s from startTime = {start:e}", t - start))),
        }
    }

    fn derivative_dependencies(_variables: &[Variable<Binding>]) -> Vec<(u32, Vec<u32>)> {
        model_description::shell::derivative_dependencies()
    }

    fn provides_directional_derivative() -> bool {
        true
    }

    fn directional_derivative(&mut self, unknowns: &[&Variable<Binding>], knowns: &[(&Variable<Binding>, f64)], signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        self.directional(unknowns, knowns, signals, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `Model::set_inputs` relies on: the shell's inputs (causality
    /// input) are exactly the variables the model binds to its inputs.
    #[test]
    fn the_inputs_by_causality_are_the_inputs_by_binding() {
        let variables = model_description::shell::describe().variables;
        let inputs = variables.iter().filter(|v| v.causality == Causality::Input).count();
        assert!(inputs >= N_INPUTS, "{inputs} inputs");
        for v in &variables {
            assert_eq!(v.causality == Causality::Input, matches!(v.binding, Binding::Input(_)), "{}", v.name);
        }
    }
}
