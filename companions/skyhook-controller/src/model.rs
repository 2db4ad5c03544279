//! `SkyhookController` as an FMU model: its variable table and the
//! [`fmi2_export::Model`] implementation around [`crate::physics`].

use fmi2_export::{CallError, Description, Model, Range, Reader, Signals, State, Step, Success, TableBuilder, Variable, Writer};

use crate::physics::{demand, lag_step, saturate, Params};

/// What each variable of the table is bound to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    /// `carbody.front.vy`, `carbody.rear.vy`: inputs, held by the shell.
    EndVelocity,
    Param(Param),
    /// `actuator1.force`, `actuator2.force`.
    Force(usize),
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Param {
    CSky,
    Lwx,
    CarbodyHalfLength,
    Tau,
    ForceLimit,
}

/// The parameters: name, unit, range, description (defaults from [`Params::default`]).
/// The actuator and sensor positions: the vehicle's `lwx` and
/// `carbodyHalfLength` (1 mm is their smallest accepted value; the rigid-body
/// velocity divides by the sensors' spacing).
const LENGTH: Range = Range::AtLeast(1e-3);

const PARAMETERS: [(Param, &str, &str, Range, &str); 5] = [
    (Param::CSky, "c_sky", "N.s/m", Range::NonNegative, "Skyhook damping per actuator: actuator i is asked for c_sky v(x_i)"),
    (Param::Lwx, "lwx", "m", LENGTH, "Actuator positions x = +lwx (actuator 1) and -lwx (actuator 2): half the wheelset spacing, as the vehicle's lwx"),
    (Param::CarbodyHalfLength, "carbodyHalfLength", "m", LENGTH, "Half the carbody length: where carbody.front.vy and carbody.rear.vy are measured (x = +/-carbodyHalfLength), as the vehicle's"),
    (Param::Tau, "tau", "s", Range::NonNegative, "First-order actuator lag time constant, tau dF/dt = demand - F; 0 = no lag (direct feedthrough)"),
    (Param::ForceLimit, "forceLimit", "N", Range::NonNegative, "Largest force magnitude each actuator delivers; 0 = no limit (the limit makes the controller non-linear)"),
];

impl Params {
    fn get(&self, p: Param) -> f64 {
        match p {
            Param::CSky => self.c_sky,
            Param::Lwx => self.lwx,
            Param::CarbodyHalfLength => self.carbody_half_length,
            Param::Tau => self.tau,
            Param::ForceLimit => self.force_limit,
        }
    }

    fn set(&mut self, p: Param, v: f64) {
        match p {
            Param::CSky => self.c_sky = v,
            Param::Lwx => self.lwx = v,
            Param::CarbodyHalfLength => self.carbody_half_length = v,
            Param::Tau => self.tau = v,
            Param::ForceLimit => self.force_limit = v,
        }
    }
}

/// One instance: parameters and the lag's state (the forces before the
/// limit), set at the end of initialisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Skyhook {
    pub params: Params,
    /// `None` until `fmi2ExitInitializationMode` (the forces follow the demand then).
    pub lag: Option<[f64; 2]>,
}

fn ends(signals: &Signals) -> [f64; 2] {
    [signals.inputs[0], signals.inputs[1]]
}

impl Skyhook {
    /// The delivered forces now.
    pub fn forces(&self, signals: &Signals) -> [f64; 2] {
        let raw = match self.lag {
            Some(lag) if self.params.tau > 0.0 => lag,
            _ => demand(&self.params, ends(signals)),
        };
        raw.map(|f| saturate(f, self.params.force_limit))
    }

    /// Refuses values whose forces (or lag state) leave the finite numbers.
    fn check_finite(&self, signals: &Signals, what: impl Fn() -> String) -> Result<(), CallError> {
        let forces = self.forces(signals);
        let state = self.lag.unwrap_or([0.0; 2]);
        match forces.iter().chain(&state).position(|f| !f.is_finite()) {
            None => Ok(()),
            Some(i) => Err(format!("{} would make actuator{}.force = {}: values this large are beyond what the model can represent", what(), i % 2 + 1, forces[i % 2])),
        }
    }
}

impl Model for Skyhook {
    type Binding = Binding;
    type Saved = Skyhook;

    fn describe() -> Description<Binding> {
        let mut b = TableBuilder::default();
        b.input("carbody.front.vy", "m/s", "Lateral velocity of the carbody's front end (x = +carbodyHalfLength): the vehicle's carbody.front.vy", Binding::EndVelocity);
        b.input("carbody.rear.vy", "m/s", "Lateral velocity of the carbody's rear end (x = -carbodyHalfLength): the vehicle's carbody.rear.vy", Binding::EndVelocity);
        let defaults = Params::default();
        for (p, name, unit, range, description) in PARAMETERS {
            b.parameter(name, unit, defaults.get(p), range, description, Binding::Param(p));
        }
        for i in 0..2 {
            let desc = format!(
                "Force of actuator {} (x = {}lwx), for the vehicle's actuator{}.force: +F on wheelset {}, -F on the carbody; c_sky v(x), lagged and limited",
                i + 1,
                if i == 0 { "+" } else { "-" },
                i + 1,
                i + 1
            );
            b.output(&format!("actuator{}.force", i + 1), "N", &desc, Binding::Force(i));
        }
        Description {
            model_identifier: "SkyhookController",
            description: "Skyhook damping of a carbody's lateral motion at two actuators, from its end velocities, with an optional first-order actuator lag (exact under ZOH and FOH) and a force limit".into(),
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (30.0, 0.001),
            can_interpolate_inputs: true,
            state_magic: *b"SKYHSTAT",
            state_version: 1,
            display_units: Vec::new(),
            guid: None,
            variables: b.build(),
        }
    }

    fn new(_variables: &[Variable<Binding>]) -> Skyhook {
        Skyhook { params: Params::default(), lag: None }
    }

    fn get(&mut self, v: &Variable<Binding>, signals: &Signals) -> Result<f64, CallError> {
        Ok(match v.binding {
            Binding::Param(p) => self.params.get(p),
            Binding::Force(i) => self.forces(signals)[i],
            Binding::EndVelocity => unreachable!("the shell answers for inputs"),
        })
    }

    fn set(&mut self, changes: &[(&Variable<Binding>, f64)], signals: &Signals) -> Result<(), CallError> {
        let mut next = self.clone();
        for (v, value) in changes {
            if let Binding::Param(p) = v.binding {
                next.params.set(p, *value);
            }
        }
        next.check_finite(signals, || changes.iter().map(|(v, x)| format!("{} = {x:e}", v.name)).collect::<Vec<_>>().join(", "))?;
        *self = next;
        Ok(())
    }

    /// The actuators start in equilibrium with their demand (no start-up transient).
    fn exit_initialization(&mut self, signals: &Signals) -> Result<Success, CallError> {
        self.lag = Some(demand(&self.params, ends(signals)));
        Ok(Success::Ok)
    }

    fn do_step(&mut self, step: &Step) -> Result<(), CallError> {
        if self.params.tau == 0.0 {
            return Ok(()); // no state: the forces follow the inputs
        }
        let d0 = demand(&self.params, [step.inputs[0], step.inputs[1]]);
        let s = step.slopes.map_or([0.0; 2], |s| demand(&self.params, [s[0], s[1]]));
        let lag = self.lag.unwrap_or(d0);
        let next = Skyhook { params: self.params, lag: Some([0, 1].map(|i| lag_step(lag[i], d0[i], s[i], step.h, self.params.tau))) };
        let end = Signals { inputs: step.inputs_end.to_vec(), slopes: None, start_time: 0.0, time: step.t0 + step.h };
        next.check_finite(&end, || format!("the step from t = {} s to {} s", step.t0, step.t0 + step.h))?;
        *self = next;
        Ok(())
    }

    fn capture(&self) -> Skyhook {
        self.clone()
    }

    fn restore(&mut self, saved: &Skyhook) {
        *self = saved.clone();
    }

    /// Parameters (table order), the lag flag and state, then the signals.
    fn encode(saved: &Skyhook, signals: &Signals, w: &mut Writer) {
        for (p, ..) in PARAMETERS {
            w.f64(saved.params.get(p));
        }
        w.bool(saved.lag.is_some());
        w.f64s(&saved.lag.unwrap_or([0.0; 2]));
        signals.encode(w);
    }

    fn decode(r: &mut Reader, _state: State, n_inputs: usize) -> Result<(Skyhook, Signals), String> {
        let mut params = Params::default();
        for (p, name, _, range, _) in PARAMETERS {
            let v = r.f64()?;
            if !range.contains(v) {
                return Err(format!("serialised state: {name} = {v} is out of range: allowed is {range}"));
            }
            params.set(p, v);
        }
        let has_lag = r.bool()?;
        let lag = r.f64_array::<2>()?;
        let signals = Signals::decode(r, n_inputs)?;
        r.finish()?;
        let model = Skyhook { params, lag: has_lag.then_some(lag) };
        if !lag.iter().all(|f| f.is_finite()) || !signals.is_finite() {
            return Err("serialised state holds a non-finite value".into());
        }
        model.check_finite(&signals, || "serialised state".into())?;
        Ok((model, signals))
    }

    fn documentation() -> String {
        include_str!("documentation.html").to_owned()
    }
}
