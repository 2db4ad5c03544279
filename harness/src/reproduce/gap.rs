//! Why the time-domain J5 of a stand-in's record differs from the spectral
//! J5: measured, factor by factor, for the report (issue 13, item 5).
//!
//! The record is a periodic cosine sum (one line per `1/L`, each with its
//! bin's exact power) sampled every `Δx` and interpolated linearly, so
//! there is no statistical scatter; the differences are systematic:
//!
//! 1. **lines**: the spectrum as discrete lines instead of a continuous
//!    density, `J² = Σ a_j²/2 |H(2πV f_j)|²`;
//! 2. **interpolation**: linear interpolation between samples multiplies
//!    each line's power by `sinc⁴(π f_j Δx)`;
//! 3. **start from rest**: the run starts in equilibrium and averages over
//!    one period, transient included (exact stepping on the record's knots);
//! 4. **step and hold**: the FMU run's communication steps (1 ms, inputs
//!    and slopes set at each step) against the exact run of 3.
//!
//! The ratios multiply to the whole difference.

use std::f64::consts::PI;

use railvehicle::spectral::FrequencyResponse;
use railvehicle::{Inputs, Param, Parameters, Simulator, Track, Vehicle};
use serde::{Deserialize, Serialize};

use crate::study::SpectralJ5;
use crate::track::{Plan, StandIn};

/// J5 [m/s²] of one vehicle at each stage from the spectral value to the FMU's run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GapBreakdown {
    /// The continuous spectrum integrated against the frequency response.
    pub spectral: f64,
    /// The record's lines, exactly sampled.
    pub lines: f64,
    /// The lines with linear interpolation (a long run's steady value).
    pub interpolated: f64,
    /// An exact run from rest over one record length.
    pub from_rest: f64,
    /// The FMU's run (1 ms steps), when there was one.
    pub fmu: Option<f64>,
}

impl GapBreakdown {
    /// Measures stages 1–3 for `p` on `stand_in`; `fmu` is the FMU run's J5.
    pub fn measure(stand_in: &StandIn, p: &Parameters, fmu: Option<f64>) -> Result<GapBreakdown, String> {
        let plan = Plan::new(&stand_in.spectrum, &stand_in.synthesis).map_err(|e| e.to_string())?;
        let vehicle = Vehicle::new(p);
        let v = p.speed();
        let response = FrequencyResponse::carbody_acceleration(&vehicle).map_err(|e| e.to_string())?;
        let sinc = |x: f64| if x == 0.0 { 1.0 } else { x.sin() / x };
        let (mut lines, mut interpolated) = (0.0, 0.0);
        for l in &plan.lines {
            let power = 0.5 * l.amplitude.powi(2) * response.gain_squared(v * l.frequency);
            lines += power;
            interpolated += power * sinc(PI * l.frequency * plan.spacing).powi(4);
        }
        let spectral = SpectralJ5::new(stand_in.spectrum).j5(p).map_err(|e| e.to_string())?;
        Ok(GapBreakdown { spectral, lines: lines.sqrt(), interpolated: interpolated.sqrt(), from_rest: from_rest(&plan, &vehicle, p)?, fmu })
    }

    /// `(stage, change [%])` from each stage to the next, then the whole.
    pub fn steps(&self) -> Vec<(&'static str, f64)> {
        let pct = |a: f64, b: f64| 100.0 * (b / a - 1.0);
        let mut s = vec![
            ("spectrum as discrete lines", pct(self.spectral, self.lines)),
            ("linear interpolation of the 0.25 m samples", pct(self.lines, self.interpolated)),
            ("start from rest (one record length, transient included)", pct(self.interpolated, self.from_rest)),
        ];
        if let Some(f) = self.fmu {
            s.push(("step and hold (the FMU's 1 ms steps)", pct(self.from_rest, f)));
        }
        s.push(("whole", pct(self.spectral, self.fmu.unwrap_or(self.from_rest))));
        s
    }
}

/// J5 of an exact run from rest over one record length: two steps per
/// record interval, so that each step lies on one linear segment of the
/// record (front and rear: `2 l_wx` is a whole number of intervals) and the
/// first-order hold is exact.
fn from_rest(plan: &Plan, vehicle: &Vehicle, p: &Parameters) -> Result<f64, String> {
    let record = plan.evaluate();
    let v = p.speed();
    let lwx2 = 2.0 * p.get(Param::Lwx);
    let h = plan.spacing / v / 2.0;
    let steps = 2 * (plan.points - 1);
    let track = |t: f64| {
        let x = v * t;
        let u = |y: f64| Track { y, curvature: 0.0, cant: 0.0 };
        Inputs { track: [u(record.lateral_at_wrapped(x)), u(record.lateral_at_wrapped(x - lwx2))], ..Default::default() }
    };
    let mut sim = Simulator::from_vehicle(vehicle.clone());
    for k in 0..steps {
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        let (u0, u1) = (track(t0).as_array(), track(t1).as_array());
        let slope = Inputs::from_array(std::array::from_fn(|i| (u1[i] - u0[i]) / h));
        sim.step(h, &Inputs::from_array(u0), Some(&slope)).map_err(|e| e.to_string())?;
    }
    Ok((sim.state().ay_squared_integral / (steps as f64 * h)).sqrt())
}
