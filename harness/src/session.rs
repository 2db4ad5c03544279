//! One scenario on one FMU: instantiate, set parameters, initialise, build the
//! input signals (the rear wheelset's delayed by the harness or the FMU), run
//! the communication loop, summarise.

use std::sync::Arc;
use std::time::{Duration, Instant};

use serde_json::json;

use crate::comfort;
use crate::fmi::{Causality, Fmu, FmiError, Instance, ScalarType, Selection, Value as FmiValue};
use crate::run::{assess, CurveShape, NewColumn, PassageSignal, Plan, RearDelay, Recording, Scenario, Signal, Slave, Stop, Table, Track, Value};
use crate::track::line::Component;
use crate::track::{Passage, Wheelset};

/// Why a run did not complete. Bad input maps to exit code 2, a failing FMU to 1.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    BadInput(String),
    Fmu(String),
}

impl RunError {
    pub fn exit_code(&self) -> u8 {
        match self {
            RunError::BadInput(_) => 2,
            RunError::Fmu(_) => 1,
        }
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::BadInput(m) | RunError::Fmu(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

/// An importer error: the FMU's own failure, or a request the importer refused.
fn classify(e: FmiError) -> RunError {
    if e.is_fmu_failure() {
        RunError::Fmu(e.to_string())
    } else {
        RunError::BadInput(e.to_string())
    }
}

/// A finished run.
pub struct Outcome {
    pub scenario: String,
    pub recording: Recording,
    pub summary: serde_json::Value,
    pub wall_time: Duration,
    /// The communication loop alone (no set-up, no summary).
    pub loop_time: Duration,
    /// The harness's own warnings (the scenario's, the line's plausibility), also in the summary.
    pub warnings: Vec<String>,
}

/// The FMU's vehicle inputs, front then rear.
const FRONT: [&str; 3] = ["track1.y", "track1.curvature", "track1.cant"];
const REAR: [&str; 3] = ["track2.y", "track2.curvature", "track2.cant"];

/// The instance, with the plan's inputs and outputs selected.
struct FmuSlave {
    instance: Instance,
    inputs: Selection,
    outputs: Selection,
    orders: Vec<i32>,
}

impl Slave for FmuSlave {
    fn set_inputs(&mut self, values: &[f64]) -> Result<(), String> {
        self.instance.set_real(&self.inputs, values).map_err(|e| e.to_string())
    }
    fn set_input_derivatives(&mut self, values: &[f64]) -> Result<(), String> {
        self.instance.set_real_input_derivatives(&self.inputs, &self.orders, values).map_err(|e| e.to_string())
    }
    fn do_step(&mut self, current: f64, h: f64) -> Result<(), String> {
        self.instance.do_step(current, h, true).map_err(|e| e.to_string())
    }
    fn get_outputs(&mut self, values: &mut [f64]) -> Result<(), String> {
        self.instance.get_real(&self.outputs, values).map_err(|e| e.to_string())
    }
}

/// A Real the FMU has, read in initialisation mode (a parameter or calculated parameter).
fn real(instance: &mut Instance, name: &str) -> Result<f64, RunError> {
    match instance.get_value(name).map_err(classify)? {
        FmiValue::Real(v) => Ok(v),
        other => Err(RunError::BadInput(format!("variable {name} is {:?}, not a Real", other.scalar_type()))),
    }
}

/// The scenario's value for a variable of the FMU's type.
fn fmi_value(fmu: &Fmu, name: &str, v: Value) -> Result<FmiValue, RunError> {
    let var = fmu.variable(name).map_err(classify)?;
    let bad = |what: &str| RunError::BadInput(format!("at parameters.{name}: {what}"));
    Ok(match (var.scalar_type().base(), v) {
        // +inf (a study's rigid series element) is the declared max: FMUs refuse
        // non-finite values, and the vehicle encodes rigid as its finite max.
        (ScalarType::Real, Value::Number(x)) if x == f64::INFINITY => FmiValue::Real(declared_max(var).unwrap_or(x)),
        (ScalarType::Real, Value::Number(x)) => FmiValue::Real(x),
        (ScalarType::Integer, Value::Number(x)) if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 => FmiValue::Integer(x as i32),
        (ScalarType::Integer, Value::Number(x)) => return Err(bad(&format!("{x} is not allowed: the variable is an Integer"))),
        (ScalarType::Boolean, Value::Bool(b)) => FmiValue::Boolean(b),
        (_, v) => return Err(bad(&crate::preflight::check_value(var, v).err().unwrap_or_else(|| format!("{v} cannot be set on this variable")))),
    })
}

/// A Real variable's declared `max`, if any.
fn declared_max(var: &crate::fmi::description::ScalarVariable) -> Option<f64> {
    match &var.kind {
        crate::fmi::description::VariableKind::Real(r) => r.max,
        _ => None,
    }
}

/// What the run drives, beyond the plan: for the summary.
pub struct Drive {
    /// The FMU's input names, in the order of `signals`.
    pub inputs: Vec<String>,
    pub signals: Vec<Box<dyn Signal>>,
    /// The steady part of the paper's curve [s], for the summary's steady values.
    pub curve_window: Option<(f64, f64)>,
    /// The track's own end [s], the run's stop when the scenario gives none.
    pub default_stop: Option<f64>,
    /// The vehicle on its track (the front wheelset's distance, its inputs).
    pub passage: Option<Arc<Passage>>,
}

/// The track's inputs as railsim feeds them (the front wheelset's, and the
/// rear's when the harness delays): one code for the FMU run and for the
/// FMU-free Python package. The front wheelset runs at `start + V t − offset`
/// as in TrackLine.fmu; `rear_offset`: how far the rear wheelset is behind
/// the front [m] (2 l_wx). The inputs come from [`crate::track::Passage`].
pub fn track_drive(track: &Track, speed: f64, offset: f64, delay: f64, rear_offset: f64, by_harness: bool) -> Drive {
    let mut d = Drive { inputs: Vec::new(), signals: Vec::new(), curve_window: None, default_stop: None, passage: None };
    let passage = Arc::new(Passage::new(track.clone(), speed, offset, rear_offset));
    // Which inputs the track drives: a straight record only the lateral ones.
    let components: &[(usize, Component)] = match track {
        Track::Curve { entry, ramp, hold, .. } => {
            let shape = CurveShape { entry: *entry, ramp: *ramp, hold: *hold };
            let (a, b) = shape.full_curve();
            // The steady part: the second half of the full curve, once the rear has entered it.
            d.curve_window = Some((a + delay + 0.5 * (b - a - delay).max(0.0), b));
            d.default_stop = Some(shape.end() + delay + 3.0);
            &[(1, Component::Curvature), (2, Component::Cant)]
        }
        Track::Line { line, .. } => {
            d.default_stop = Some((line.length() - passage.distance(0.0)) / speed);
            &[(0, Component::Lateral), (1, Component::Curvature), (2, Component::Cant)]
        }
        Track::Straight { record, .. } => {
            let (x0, x1) = record.span();
            d.default_stop = Some((x1 - x0) / speed);
            &[(0, Component::Lateral)]
        }
    };
    let mut add = |names: &[&str; 3], wheelset: Wheelset| {
        for &(i, component) in components {
            d.inputs.push(names[i].to_string());
            d.signals.push(Box::new(PassageSignal { passage: Arc::clone(&passage), wheelset, component }));
        }
    };
    add(&FRONT, Wheelset::Front);
    if by_harness {
        add(&REAR, Wheelset::Rear);
    }
    d.passage = Some(passage);
    d
}

fn drive(scenario: &Scenario, fmu: &Fmu, speed: f64, delay: f64, rear_offset: f64) -> Result<Drive, RunError> {
    let by_harness = scenario.rear_delay == RearDelay::Harness;
    let mut d = match &scenario.track {
        Some(track) => track_drive(track, speed, scenario.offset, delay, rear_offset, by_harness),
        None => Drive { inputs: Vec::new(), signals: Vec::new(), curve_window: None, default_stop: None, passage: None },
    };
    for (name, table) in &scenario.inputs {
        if d.inputs.iter().any(|n| n == name) {
            return Err(RunError::BadInput(format!("inputs.{name}: this input is already driven by the track")));
        }
        let var = fmu.variable(name).map_err(classify)?;
        if var.causality != Causality::Input || var.scalar_type() != ScalarType::Real {
            return Err(RunError::BadInput(format!("inputs.{name}: the variable is not a Real input of the FMU")));
        }
        d.inputs.push(name.clone());
        d.signals.push(Box::new(Table { points: table.clone(), delay: 0.0 }));
    }
    Ok(d)
}

/// The run's stop [s]: the scenario's, else the track's end, else `fallback` (the FMU's default).
pub fn stop_time(scenario: &Scenario, speed: f64, default_stop: Option<f64>, fallback: Option<f64>) -> Result<f64, RunError> {
    match scenario.stop {
        Some(Stop::Time(t)) => Ok(t),
        Some(Stop::Distance(x)) if speed > 0.0 => Ok(x / speed),
        Some(Stop::Distance(_)) => Err(RunError::BadInput("stop.distance needs a vehicle speed".into())),
        None => default_stop.or(fallback).ok_or_else(|| RunError::BadInput("the scenario has no stop and the FMU no DefaultExperiment stopTime".into())),
    }
}

/// The number of communication steps of `step` to `stop` [s]: on a line by
/// default the last point on the line, and never beyond its end unless it repeats.
pub fn communication_steps(scenario: &Scenario, passage: Option<&Passage>, speed: f64, step: f64, stop: f64) -> Result<usize, RunError> {
    let mut steps = (stop / step).round().max(1.0) as usize;
    if let (Some(Track::Line { line, .. }), Some(passage)) = (&scenario.track, passage) {
        // By default the run ends at the last communication point on the line.
        if scenario.stop.is_none() && steps > 1 && passage.distance(steps as f64 * step) > line.length() {
            steps -= 1;
        }
        let end = passage.distance(steps as f64 * step);
        if !line.repeats() && end > line.length() + 0.5 * speed * step + 1e-9 {
            return Err(RunError::BadInput(format!(
                "stop: the run would end at {end} m, beyond the end of the line at {} m; stop earlier, or give \"repeat\": true in the track",
                line.length()
            )));
        }
    }
    Ok(steps)
}

/// Runs `scenario` on `fmu`; `progress(done, total)` is told how far it is.
pub fn run(scenario: &Scenario, fmu: &Fmu, progress: &mut dyn FnMut(usize, usize)) -> Result<Outcome, RunError> {
    let began = Instant::now();
    let desc = fmu.description();
    let step = crate::preflight::step(scenario, fmu);
    let vehicle = scenario.track.is_some() || scenario.speed.is_some();

    crate::preflight::check(scenario, fmu)?;
    let mut instance = fmu.instantiate(&scenario.name).map_err(classify)?;
    let mut set = Vec::new();
    if let Some(v) = scenario.speed {
        set.push(("V".to_string(), Value::Number(v)));
    }
    set.extend(scenario.parameters.iter().cloned());
    if vehicle && scenario.rear_delay == RearDelay::Fmu {
        set.push(("delayRearInputs".into(), Value::Bool(true)));
    }
    for (name, v) in &set {
        let value = fmi_value(fmu, name, *v)?;
        // A value the FMU refuses before initialisation is the scenario's mistake.
        instance.set_value(name, &value).map_err(|e| RunError::BadInput(format!("at parameters.{name}: {e}")))?;
    }
    instance.setup_experiment(None, 0.0, None).map_err(classify)?;
    instance.enter_initialization_mode().map_err(classify)?;
    let (speed, delay) = if vehicle { (real(&mut instance, "V")?, real(&mut instance, "Td")?) } else { (0.0, 0.0) };
    // The rear wheelset is exactly 2 lwx behind (not V·Td, which rounds), as in TrackLine.fmu.
    let rear_offset = match fmu.variable("lwx") {
        Ok(_) if vehicle => 2.0 * real(&mut instance, "lwx")?,
        _ => speed * delay,
    };
    let mut warnings = scenario.warnings.clone();
    // Said now, before the run (a long run of an unstable vehicle is time lost), and kept in the summary.
    // The vehicle FMU's stability, once: from the model crate with the run's
    // settings (the summary's verdict), which is what the FMU's own
    // criticalSpeed computes; any other FMU is asked for its criticalSpeed.
    let verdict = (fmu.model_name() == model_description::MODEL_IDENTIFIER).then(|| crate::analysis::verdict::Verdict::of_settings(&set));
    let critical = match &verdict {
        _ if !vehicle => None,
        Some(Ok(v)) => v.critical_speed_warning(),
        _ => crate::preflight::above_critical_speed(&mut instance, speed),
    };
    if let Some(w) = &critical {
        log::warn!(target: &scenario.name, "{w}");
    }
    if let Some(Track::Line { line, .. }) = &scenario.track {
        warnings.extend(line.geometry().warnings(speed));
    }
    let drive = drive(scenario, fmu, speed, delay, rear_offset)?;
    let stop = stop_time(scenario, speed, drive.default_stop, desc.default_experiment.stop_time)?;
    let steps = communication_steps(scenario, drive.passage.as_deref(), speed, step, stop)?;

    let output_names: Vec<String> = match &scenario.outputs {
        Some(names) => names.clone(),
        None => desc.variables.iter().filter(|v| v.causality == Causality::Output && v.scalar_type() == ScalarType::Real).map(|v| v.name.clone()).collect(),
    };
    let outputs = fmu.select(&output_names).map_err(classify)?;
    let units = output_names.iter().map(|n| fmu.variable(n).ok().and_then(|v| v.unit()).unwrap_or("").to_string()).collect();
    let inputs = fmu.select(&drive.inputs).map_err(classify)?;
    let derivatives = scenario.input_derivatives.unwrap_or(desc.co_simulation.can_interpolate_inputs);
    if derivatives && !desc.co_simulation.can_interpolate_inputs {
        return Err(RunError::BadInput("inputDerivatives: the FMU cannot interpolate inputs (canInterpolateInputs = false)".into()));
    }
    let plan = Plan { start: 0.0, step, steps, inputs: drive.signals, derivatives, names: output_names, units };

    // Inputs at t = 0 before leaving initialisation, so the start is consistent.
    let mut slave = FmuSlave { instance, orders: vec![1; drive.inputs.len()], inputs, outputs };
    let u0: Vec<f64> = plan.inputs.iter().map(|s| s.value(0.0)).collect();
    slave.set_inputs(&u0).map_err(RunError::Fmu)?;
    slave.instance.exit_initialization_mode().map_err(classify)?;
    let loop_began = Instant::now();
    let rated = plan.names.iter().any(|n| n == "carbody.ay");
    let recording = std::thread::scope(|s| {
        // Sperling's FFT has the record's length already: planned on another core meanwhile.
        if rated {
            s.spawn(|| comfort::plan_sperling(steps + 1));
        }
        plan.execute(&mut slave, &mut |done| progress(done, steps))
    })
    .map_err(|e| RunError::Fmu(e.to_string()))?;
    let loop_time = loop_began.elapsed();
    slave.instance.terminate().map_err(classify)?;
    let fmu_warnings: Vec<String> = slave.instance.log_messages().iter().filter(|m| m.level == log::Level::Warn).map(|m| m.text.clone()).collect();
    let mut recording = recording;
    // Copied out once, for every figure of it below.
    let ay = recording.column("carbody.ay");
    let (assessed, sperling_wz, wall_time) = std::thread::scope(|s| {
        // Sperling's index takes an FFT of the whole record, the longest work
        // after the loop: on another core, beside the rest.
        let sperling = s.spawn(|| ay.as_deref().filter(|a| a.len() > 1).and_then(|a| comfort::sperling_wz(a, 1.0 / step, comfort::Direction::Lateral).ok()));
        let assessed = if vehicle && speed > 0.0 { Some(add_distance_columns(drive.passage.as_deref(), speed, scenario.offset, &mut recording, ay.as_deref(), step)) } else { None };
        let wall_time = began.elapsed();
        (assessed, sperling.join().unwrap_or_else(|p| std::panic::resume_unwind(p)), wall_time)
    });

    // Each warning once: the critical-speed one is also in the instance's log (it was logged under the run's name).
    let mut all_warnings: Vec<String> = Vec::new();
    for w in [fmu_warnings, critical.into_iter().collect(), warnings.clone()].concat() {
        if !all_warnings.contains(&w) {
            all_warnings.push(w);
        }
    }
    let figures = Figures { ay: ay.as_deref(), wd_weighted: assessed.as_ref().and_then(|a| a.weighted.as_deref()), sperling_wz };
    let mut summary = summarise(scenario, fmu, &recording, &set, step, stop, wall_time, drive.curve_window, derivatives, figures, &all_warnings);
    if let Some(extra) = assessed {
        extra.into_summary(scenario, &recording, ay.as_deref(), speed, rear_offset, &mut summary);
    }
    // Whether the results are a steady response at all: the vehicle's stability at its speed.
    match verdict {
        Some(Ok(v)) => v.insert_into(&mut summary),
        Some(Err(e)) => summary["stabilityError"] = json!(e),
        None => {}
    }
    Ok(Outcome { scenario: scenario.name.clone(), recording, summary, wall_time, loop_time, warnings })
}

/// What the distance columns left for the summary.
struct Assessed {
    distance: Vec<f64>,
    weighted: Option<Vec<f64>>,
    cy: Option<Vec<f64>>,
    sample_rate: f64,
}

/// The front wheelset's distance along the track at each of `times` [m]: on
/// the track's passage, else `V t − offset` (the CSV's `distance` column).
pub fn front_distances(passage: Option<&Passage>, speed: f64, offset: f64, times: &[f64]) -> Vec<f64> {
    times.iter().map(|&t| passage.map_or(speed * t - offset, |p| p.distance(t))).collect()
}

/// Adds `distance` (front wheelset [m]) first; the front inputs
/// `track1.y`, `track1.curvature`, `track1.cant` after it (a straight record: only
/// `track1.y`); and `comfort.Cy` (EN 12299 continuous comfort) when `carbody.ay` is recorded.
fn add_distance_columns(passage: Option<&Passage>, speed: f64, offset: f64, rec: &mut Recording, ay: Option<&[f64]>, step: f64) -> Assessed {
    // The passage's own numbers, so the columns are the inputs to the bit.
    let distance = front_distances(passage, speed, offset, &rec.time);
    let mut columns = vec![NewColumn::new(0, "distance", "m", distance.clone())];
    if let Some(passage) = passage {
        let components: &[(Component, &str, &str)] = match passage.track {
            Track::Curve { .. } => &[(Component::Curvature, "track1.curvature", "1/m"), (Component::Cant, "track1.cant", "rad")],
            Track::Straight { .. } => &[(Component::Lateral, "track1.y", "m")],
            Track::Line { .. } => &[(Component::Lateral, "track1.y", "m"), (Component::Curvature, "track1.curvature", "1/m"), (Component::Cant, "track1.cant", "rad")],
        };
        for &(c, name, unit) in components {
            if rec.index(name).is_none() {
                let v: Vec<f64> = rec.time.iter().map(|&t| passage.component(Wheelset::Front, c, t)).collect();
                columns.push(NewColumn::new(0, name, unit, v));
            }
        }
    }
    let sample_rate = 1.0 / step;
    let (mut weighted, mut cy) = (None, None);
    if let (Some(j), Some(ay)) = (rec.index("carbody.ay"), ay) {
        if let Ok((w, c)) = comfort::en12299::weighted_and_continuous(ay, sample_rate) {
            columns.push(NewColumn::new(j + 1, "comfort.Cy", "m/s2", c.clone()));
            (weighted, cy) = (Some(w), Some(c));
        }
    }
    rec.insert_columns(columns);
    Assessed { distance, weighted, cy, sample_rate }
}

impl Assessed {
    /// J5 and EN 12299 over the assessment window, and a line's sections.
    fn into_summary(self, scenario: &Scenario, rec: &Recording, ay: Option<&[f64]>, speed: f64, rear_offset: f64, summary: &mut serde_json::Value) {
        let line = match &scenario.track {
            Some(Track::Line { line, .. }) => Some(line),
            _ => None,
        };
        // Default: the whole run; on a line, after the irregularity's fade-in.
        let from = scenario.assess.map(|a| a.from).or_else(|| line.and_then(|l| l.irregularity()).map(|i| i.fade_in())).unwrap_or(0.0);
        let to = scenario.assess.and_then(|a| a.to).unwrap_or(f64::INFINITY);
        let results = &mut summary["results"];
        if let (Some(ay), Some(w), Some(cy)) = (ay, &self.weighted, &self.cy) {
            let (a, b) = assess::window(&self.distance, from, to);
            let over = assess::comfort_over(ay, w, cy, self.sample_rate, a, b);
            let assessed = scenario.assess.is_some() || line.is_some();
            if assessed {
                // J5 of the assessed stretch replaces the whole run's.
                results["J5"] = over["J5"].clone();
                results["ayWdRms"] = over["ayWdRms"].clone();
                results["assessWindow"] = serde_json::json!([from, to.min(self.distance.last().copied().unwrap_or(0.0))]);
            }
            results["en12299"] = over["en12299"].clone();
        }
        if let Some(line) = line {
            let sections = assess::sections(line, speed, rear_offset, rec, &self.distance, self.weighted.as_deref());
            let steady: Vec<&serde_json::Value> = sections.as_array().into_iter().flatten().filter_map(|s| s.get("steadyTgamma")).collect();
            if steady.len() == 1 {
                results["steadyTgamma"] = steady[0].clone();
            }
            summary["sections"] = sections;
        }
    }
}

/// Comfort figures of `carbody.ay` computed before [`summarise`].
struct Figures<'a> {
    /// `carbody.ay`, if recorded.
    ay: Option<&'a [f64]>,
    /// The series through EN 12299's Wd filter from rest, if already filtered.
    wd_weighted: Option<&'a [f64]>,
    /// Sperling's lateral `W_z` of the whole record, when it has one.
    sperling_wz: Option<f64>,
}

/// `summary.json` of one run: what ran, how long it took, the key results.
#[allow(clippy::too_many_arguments)]
fn summarise(
    scenario: &Scenario,
    fmu: &Fmu,
    rec: &Recording,
    set: &[(String, Value)],
    step: f64,
    stop: f64,
    wall: Duration,
    curve_window: Option<(f64, f64)>,
    derivatives: bool,
    figures: Figures,
    warnings: &[String],
) -> serde_json::Value {
    let params: serde_json::Map<String, serde_json::Value> = set
        .iter()
        .map(|(k, v)| (k.clone(), match v {
            Value::Bool(b) => json!(b),
            Value::Number(x) if x.is_finite() => json!(x),
            Value::Number(x) => json!(x.to_string()),
        }))
        .collect();
    let mut results = serde_json::Map::new();
    if let Some(ay) = figures.ay {
        let dt = step;
        results.insert("J5".into(), json!(rec.last("carbody.ayRms").unwrap_or_else(|| rms(ay))));
        if ay.len() > 1 {
            results.insert("ayRmsSampled".into(), json!(rms(&ay[1..])));
            // The same filter from rest either way (comfort::wd_rms), so the same bits.
            let wd = figures.wd_weighted.map_or_else(|| comfort::wd_rms(ay, 1.0 / dt), |w| Ok(rms(w)));
            if let Ok(wd) = wd {
                results.insert("ayWdRms".into(), json!(wd));
            }
            if let Some(wz) = figures.sperling_wz {
                results.insert("sperlingWz".into(), json!(wz));
            }
        }
    }
    if let (Some((a, b)), Some(tg)) = (curve_window, rec.column("Tgamma")) {
        let window: Vec<f64> = rec.time.iter().zip(&tg).filter(|(t, _)| **t >= a && **t <= b).map(|(_, v)| *v).collect();
        if !window.is_empty() {
            results.insert("steadyTgamma".into(), json!(window.iter().sum::<f64>() / window.len() as f64));
            results.insert("steadyWindow".into(), json!([a, b]));
        }
    }
    let source = match &scenario.track {
        Some(Track::Straight { source, .. }) => json!({ "type": "straight", "source": source }),
        Some(Track::Curve { radius, cant, entry, ramp, hold }) => json!({ "type": "curve", "radius": radius, "cant": cant, "entry": entry, "ramp": ramp, "hold": hold }),
        Some(Track::Line { line, start, source }) => json!({ "type": "line", "source": source, "length": line.length(), "start": start, "repeat": line.repeats() }),
        None => json!(null),
    };
    json!({
        "scenario": scenario.name,
        "fmu": { "path": fmu.source().display().to_string(), "modelName": fmu.model_name(), "guid": fmu.description().guid },
        "parameters": params,
        "track": source,
        "offset": scenario.offset,
        "rearDelay": match scenario.rear_delay { RearDelay::Harness => "harness", RearDelay::Fmu => "fmu" },
        "inputDerivatives": derivatives,
        "step": step,
        "stopTime": stop,
        "steps": rec.len().saturating_sub(1),
        "wallTimeSeconds": wall.as_secs_f64(),
        "realTimeFactor": stop / wall.as_secs_f64().max(1e-12),
        "results": results,
        "warnings": warnings,
    })
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len().max(1) as f64).sqrt()
}
