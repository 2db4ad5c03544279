//! The vehicle's part of an FMU state (parameters, the delay switch, the
//! model state with its running RMS, the delay history) and its byte form.
//!
//! After the shell's header (magic `TARVSTAT`, version 2 since the ports, length, the GUID,
//! the state code) the payload holds, little-endian: every parameter
//! (`Param::ALL` order), the delay flag, the shell's signals (inputs, the
//! slope flag and slopes, start time, time: [`Signals::encode`]), the number
//! of model states and the states, the simulator's time and `∫ay² dt`, and
//! the delay segments (start, values, slopes); the shell adds a checksum.

use fmi2_export::{Reader, Signals, State, Writer};
use railvehicle::{Param, Parameters, Simulator, SimulatorState, N_INPUTS};

use crate::delay::{DelayLine, Segment};
use crate::instance::VehicleInstance;

/// A saved vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    params: Parameters,
    delay_rear: bool,
    sim: SimulatorState,
    history: Vec<Segment>,
}

impl Saved {
    pub fn capture(i: &VehicleInstance) -> Saved {
        Saved { params: i.params.clone(), delay_rear: i.delay_rear, sim: i.sim.state().clone(), history: i.history.segments().copied().collect() }
    }

    pub fn restore(&self, i: &mut VehicleInstance) {
        i.params = self.params.clone();
        i.delay_rear = self.delay_rear;
        if i.sim.vehicle().params() != &self.params {
            i.sim = Simulator::new(&self.params);
            i.forget_stability();
        }
        i.sim.restore(self.sim.clone()).expect("a snapshot holds a state of its own vehicle");
        i.history = DelayLine::from_segments(self.history.clone());
        i.invalidate();
    }

    pub fn encode(&self, signals: &Signals, p: &mut Writer) {
        for param in Param::ALL {
            p.f64(self.params.get(param));
        }
        p.bool(self.delay_rear);
        signals.encode(p);
        p.u64(self.sim.x.len() as u64);
        p.f64s(&self.sim.x);
        p.f64(self.sim.time);
        p.f64(self.sim.ay_squared_integral);
        p.u64(self.history.len() as u64);
        for s in &self.history {
            p.f64(s.start);
            p.f64s(&s.value);
            p.f64s(&s.slope);
        }
    }

    pub fn decode(r: &mut Reader, state: State) -> Result<(Saved, Signals), String> {
        let mut params = Parameters::default();
        for param in Param::ALL {
            params.set(param, r.f64()?).map_err(|e| format!("serialised state: {e}"))?;
        }
        let delay_rear = r.bool()?;
        let signals = Signals::decode(r, N_INPUTS)?;
        let n = r.u64()? as usize;
        let expected = railvehicle::Vehicle::try_new(&params).map_err(|e| format!("serialised state: its parameters give no usable model: {e}"))?.n_states();
        if n != expected {
            return Err(format!("serialised state has {n} model states, its parameters give {expected}"));
        }
        let x = (0..n).map(|_| r.f64()).collect::<Result<Vec<_>, _>>()?;
        let sim = SimulatorState { x, time: r.f64()?, ay_squared_integral: r.f64()? };
        let segments = r.u64()? as usize;
        if segments > r.remaining() / 56 {
            return Err("serialised state announces more delay segments than it holds".into());
        }
        let mut history = Vec::with_capacity(segments);
        for _ in 0..segments {
            history.push(Segment { start: r.f64()?, value: r.f64_array::<3>()?, slope: r.f64_array::<3>()? });
        }
        r.finish()?;
        let finite = signals.is_finite()
            && sim.x.iter().chain(history.iter().flat_map(|s| s.value.iter().chain(&s.slope))).all(|v| v.is_finite())
            && sim.time.is_finite()
            && history.iter().all(|s| s.start.is_finite())
            && sim.ay_squared_integral.is_finite()
            && sim.ay_squared_integral >= 0.0;
        if !finite {
            return Err("serialised state holds a non-finite value".into());
        }
        let saved = Saved { params, delay_rear, sim, history };
        saved.check_outputs(state, &signals)?;
        Ok((saved, signals))
    }

    /// Refuses a state whose values are each finite but whose outputs are
    /// not (an astronomical track offset, say): restoring it would give the
    /// host fmi2OK with infinite numbers.
    fn check_outputs(&self, state: State, signals: &Signals) -> Result<(), String> {
        if !matches!(state, State::InitializationMode | State::StepComplete | State::EventMode | State::ContinuousTimeMode | State::Terminated | State::Error) {
            return Ok(());
        }
        let mut probe = <VehicleInstance as fmi2_export::Model>::new(&model_description::shell::describe().variables);
        self.restore(&mut probe);
        probe.max_real_eigenvalue().map_err(|e| format!("serialised state: its parameters give no usable model: {e}"))?;
        match probe.first_non_finite_signal(signals) {
            Some((name, v)) => Err(format!("serialised state: {name} would be {v}: its inputs or states are beyond what the model can represent")),
            None => Ok(()),
        }
    }
}
