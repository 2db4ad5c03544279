//! The measures of [`super::criterion::Measure`] from a time-domain FMU run
//! on any track railsim runs (a stand-in, a user's record file, a line):
//! the same `session::run` as `railsim run`, so an optimum's value is what
//! `railsim run` gives for its parameters.

use railvehicle::{Param, Parameters};

use super::criterion::Measure;
use crate::fmi::Fmu;
use crate::run::{RearDelay, Scenario, Stop, Track, Value};
use crate::session::{self, RunError};

/// The run's communication step [s] (the FMU's default).
pub const STEP: f64 = 1e-3;

/// What one run gives: J5 and the `W_d`-weighted RMS of `carbody.ay` over
/// the assessed stretch (a line: after its irregularity's fade-in; else the
/// whole run), and the largest |Tγ| of the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunMeasures {
    pub j5: f64,
    pub wd_rms: f64,
    pub max_abs_tgamma: f64,
}

impl RunMeasures {
    pub fn get(&self, m: Measure) -> f64 {
        match m {
            Measure::J5 => self.j5,
            Measure::En12299 => self.wd_rms,
            Measure::Tgamma => self.max_abs_tgamma,
        }
    }
}

/// A track and the FMU that runs on it.
#[derive(Clone)]
pub struct TimeDomain {
    pub fmu: Fmu,
    pub track: Track,
    /// Stop after this distance of front-wheelset travel [m]; `None`: the track's end.
    pub distance: Option<f64>,
}

impl TimeDomain {
    /// The scenario `railsim run` would run for the vehicle `p` (only the
    /// parameters that differ from Table 1 are set, `V` through the speed).
    pub fn scenario(&self, p: &Parameters, outputs: &[&str]) -> Scenario {
        let parameters = Param::ALL
            .iter()
            .filter(|&&q| q != Param::V && p.get(q) != Parameters::default().get(q))
            .map(|&q| (q.name().to_string(), Value::Number(p.get(q))))
            .collect();
        Scenario {
            name: format!("objective-{}", std::thread::current().name().unwrap_or("worker")),
            fmu: None,
            speed: Some(p.speed()),
            offset: 0.0,
            parameters,
            track: Some(self.track.clone()),
            inputs: Vec::new(),
            step: Some(STEP),
            stop: self.distance.map(Stop::Distance),
            outputs: Some(outputs.iter().map(|s| s.to_string()).collect()),
            rear_delay: RearDelay::Harness,
            input_derivatives: Some(true),
            assess: None,
            warnings: Vec::new(),
            written: Default::default(),
        }
    }

    /// J5 alone (records only the running RMS: the cheapest run).
    pub fn j5(&self, p: &Parameters) -> Result<f64, RunError> {
        if matches!(self.track, Track::Straight { .. }) {
            let o = session::run(&self.scenario(p, &["carbody.ayRms"]), &self.fmu, &mut |_, _| {})?;
            return o.recording.last("carbody.ayRms").ok_or_else(|| RunError::Fmu("no carbody.ayRms recorded".into()));
        }
        Ok(self.measures(p)?.j5)
    }

    /// Every measure of one run.
    pub fn measures(&self, p: &Parameters) -> Result<RunMeasures, RunError> {
        let o = session::run(&self.scenario(p, &["carbody.ay", "carbody.ayRms", "Tgamma"]), &self.fmu, &mut |_, _| {})?;
        let results = &o.summary["results"];
        let number = |key: &str| results[key].as_f64().ok_or_else(|| RunError::Fmu(format!("the run's summary has no {key}")));
        let tgamma = o.recording.column("Tgamma").ok_or_else(|| RunError::Fmu("no Tgamma recorded".into()))?;
        Ok(RunMeasures { j5: number("J5")?, wd_rms: number("ayWdRms")?, max_abs_tgamma: tgamma.iter().fold(0.0, |m: f64, t| m.max(t.abs())) })
    }
}
