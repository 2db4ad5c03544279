//! A running vehicle: state, time and the running comfort integral, advanced
//! exactly step by step.

use std::fmt;

use crate::inputs::{Inputs, INPUT_NAMES};
use crate::outputs::Outputs;
use crate::params::Parameters;
use crate::stepping::{DiscretisationCache, StepTooLong};
use crate::vehicle::Vehicle;

/// Why a step was refused (nothing changed).
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// `h` is not a positive finite number.
    StepSize(f64),
    /// An input or input slope is NaN or infinite; `index` is into [`INPUT_NAMES`].
    Input { index: usize, value: f64, slope: bool },
    /// The step would leave finite numbers (an unstable vehicle over a long
    /// step, or a step too long to represent); the state is unchanged.
    Overflow(f64),
    /// `h` spans more than `2^MAX_HALVINGS` of the vehicle's fastest time
    /// scale: only vehicles tens of decades from physical get there.
    TooLong(StepTooLong),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            StepError::StepSize(h) => write!(f, "step size h = {h} is not allowed: it must be positive and finite"),
            StepError::Overflow(h) => write!(f, "a step of h = {h} s would overflow the state (the vehicle grows without bound over it): take shorter steps"),
            StepError::TooLong(e) => e.fmt(f),
            StepError::Input { index, value, slope } => write!(
                f,
                "input {}{} = {value} is not allowed: it must be finite",
                INPUT_NAMES[index],
                if slope { " slope" } else { "" }
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// A state with its time and comfort integral: everything that evolves.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatorState {
    pub x: Vec<f64>,
    pub time: f64,
    /// `∫ a_y² dt` since the start [m²/s³].
    pub ay_squared_integral: f64,
}

/// The vehicle, started from rest, advanced exactly.
#[derive(Debug, Clone)]
pub struct Simulator {
    vehicle: Vehicle,
    state: SimulatorState,
    cache: DiscretisationCache,
}

impl Simulator {
    pub fn new(params: &Parameters) -> Simulator {
        Simulator::from_vehicle(Vehicle::new(params))
    }

    pub fn from_vehicle(vehicle: Vehicle) -> Simulator {
        let x = vec![0.0; vehicle.n_states()];
        Simulator { vehicle, state: SimulatorState { x, time: 0.0, ay_squared_integral: 0.0 }, cache: DiscretisationCache::default() }
    }

    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }
    pub fn state(&self) -> &SimulatorState {
        &self.state
    }
    pub fn time(&self) -> f64 {
        self.state.time
    }

    /// Replaces the evolving state; `x` must have the vehicle's state count and be finite.
    pub fn restore(&mut self, state: SimulatorState) -> Result<(), String> {
        if state.x.len() != self.vehicle.n_states() {
            return Err(format!("state has {} entries, the vehicle has {} states", state.x.len(), self.vehicle.n_states()));
        }
        if !state.x.iter().all(|v| v.is_finite()) || !state.time.is_finite() || !(state.ay_squared_integral >= 0.0) {
            return Err("state contains a non-finite value".into());
        }
        self.state = state;
        Ok(())
    }

    /// Back to rest at `t = 0`.
    pub fn reset(&mut self) {
        self.state.x.iter_mut().for_each(|v| *v = 0.0);
        self.state.time = 0.0;
        self.state.ay_squared_integral = 0.0;
    }

    /// Advances by `h` with the inputs `u` held, or, with `slope`, linear:
    /// `u(t0 + τ) = u + τ · slope`.
    pub fn step(&mut self, h: f64, u: &Inputs, slope: Option<&Inputs>) -> Result<(), StepError> {
        if !(h > 0.0 && h.is_finite()) {
            return Err(StepError::StepSize(h));
        }
        check_finite(u, false)?;
        if let Some(s) = slope {
            check_finite(s, true)?;
        }
        let ua = u.as_array();
        let sa = slope.map(|s| s.as_array());
        // Either way refused, the state untouched, when the new total would not be finite.
        let running = self.state.ay_squared_integral;
        // Without ports the step is exactly the paper's vehicle's, bit for bit.
        let total = if u.ports.is_zero() && slope.is_none_or(|s| s.ports.is_zero()) {
            let d = self.cache.get(&self.vehicle, h).map_err(StepError::TooLong)?;
            d.advance_adding(&mut self.state.x, &ua, sa.as_ref(), running)
        } else {
            let (d, ports) = self.cache.get_with_ports(&self.vehicle, h).map_err(StepError::TooLong)?;
            let pa = u.ports.as_array();
            let ps = slope.map(|s| s.ports.as_array());
            d.advance_with_ports(ports, &mut self.state.x, &ua, sa.as_ref(), &pa, ps.as_ref(), running)
        }
        .ok_or(StepError::Overflow(h))?;
        self.state.ay_squared_integral = total;
        self.state.time += h;
        Ok(())
    }

    pub fn outputs(&self, u: &Inputs) -> Outputs {
        self.vehicle.outputs(&self.state.x, u)
    }

    /// [`Simulator::outputs`]`(u).to_array()`, written into `out`.
    pub fn outputs_into(&self, u: &Inputs, out: &mut [f64; Outputs::LEN]) {
        self.vehicle.outputs_into(&self.state.x, u, out);
    }

    /// RMS carbody lateral acceleration since the start, `sqrt(∫a_y² dt / t)` (0 at `t = 0`).
    pub fn ay_rms(&self) -> f64 {
        if self.state.time > 0.0 {
            (self.state.ay_squared_integral / self.state.time).sqrt()
        } else {
            0.0
        }
    }
}

/// The first non-finite input, by its index into [`INPUT_NAMES`].
fn check_finite(u: &Inputs, slope: bool) -> Result<(), StepError> {
    // The common case without building the full vector: `v · 0` is ±0 for a
    // finite `v` and NaN otherwise, so the sum is zero exactly when all are finite.
    let (track, ports) = (u.as_array(), u.ports.as_array());
    if track.iter().chain(&ports).fold(0.0, |sum, v| sum + v * 0.0) == 0.0 {
        return Ok(());
    }
    let v = u.to_vector();
    let index = v.iter().position(|v| !v.is_finite()).expect("a non-finite input");
    Err(StepError::Input { index, value: v[index], slope })
}
