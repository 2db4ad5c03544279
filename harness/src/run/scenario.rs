//! Scenario files (JSON): what to run. Unknown keys and wrong types are
//! refused with the JSON path of the offending value; values are then checked
//! for meaning (a negative speed, a radius of zero …) with the same paths.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;

pub use crate::track::Track;
use crate::track::TrackSpec;

/// A scenario as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct ScenarioFile {
    name: Option<String>,
    /// The FMU to run; `--fmu` overrides it.
    fmu: Option<PathBuf>,
    /// Forward speed [m/s]; sets the FMU parameter `V`.
    speed: Option<f64>,
    /// How far behind the train's head this vehicle runs [m], TrackLine.fmu's `offset`:
    /// the front wheelset is at `track.start + speed t − offset`.
    offset: Option<f64>,
    #[serde(default)]
    parameters: BTreeMap<String, Value>,
    track: Option<TrackSpec>,
    /// Other inputs as time tables `[[t, value], …]`, by FMU variable name.
    #[serde(default)]
    inputs: BTreeMap<String, Vec<(f64, f64)>>,
    /// Communication step [s]; default the FMU's DefaultExperiment stepSize.
    step: Option<f64>,
    stop: Option<StopFile>,
    /// Outputs to record; default all.
    outputs: Option<Vec<String>>,
    rear_delay: Option<RearDelay>,
    /// First-order hold through fmi2SetRealInputDerivatives; default when the FMU can.
    input_derivatives: Option<bool>,
    /// The stretch J5 and the EN 12299 indices are taken over [m of front-wheelset distance].
    assess: Option<AssessFile>,
    /// Interval of the written rows [s], a multiple of the step; default every step.
    output_interval: Option<f64>,
    /// The signals of the run figure, one panel each; default the key ones.
    plot: Option<Vec<String>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct AssessFile {
    from: Option<f64>,
    to: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct StopFile {
    time: Option<f64>,
    distance: Option<f64>,
}

/// A parameter value: a number (Real or Integer), `"inf"` (a rigid series
/// element: JSON has no infinity) or a Boolean.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Bool(bool),
    Number(f64),
}

impl<'de> Deserialize<'de> for Value {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
        d.deserialize_any(ValueVisitor)
    }
}

/// What a parameter value may be, in the words the error messages use.
const VALUE_EXPECTED: &str = "a number, \"inf\" (rigid) or true/false";

struct ValueVisitor;

impl serde::de::Visitor<'_> for ValueVisitor {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(VALUE_EXPECTED)
    }
    fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
        Ok(Value::Bool(b))
    }
    fn visit_f64<E>(self, x: f64) -> Result<Value, E> {
        Ok(Value::Number(x))
    }
    fn visit_i64<E>(self, x: i64) -> Result<Value, E> {
        Ok(Value::Number(x as f64))
    }
    fn visit_u64<E>(self, x: u64) -> Result<Value, E> {
        Ok(Value::Number(x as f64))
    }
    fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<Value, E> {
        match s.trim().to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "+infinity" => Ok(Value::Number(f64::INFINITY)),
            "-inf" | "-infinity" => Ok(Value::Number(f64::NEG_INFINITY)),
            _ => Err(E::custom(format!("\"{s}\" is not allowed: give {VALUE_EXPECTED}"))),
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Value::Bool(b) => write!(f, "{b}"),
            Value::Number(x) if x.is_infinite() => f.write_str(if *x > 0.0 { "inf" } else { "-inf" }),
            Value::Number(x) => write!(f, "{x}"),
        }
    }
}

/// Who delays the front track into the rear wheelset's inputs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RearDelay {
    /// The harness feeds `track2.*` = the track exactly `2 lwx` behind the front wheelset
    /// (`track1.*` at `t − Td` for the paper's curve, Simulink's transport delay), as TrackLine.fmu does.
    Harness,
    /// The FMU's own `delayRearInputs`.
    Fmu,
}

/// The stretch of front-wheelset distance a run is assessed over [m];
/// `to: None` is the end of the run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assess {
    pub from: f64,
    pub to: Option<f64>,
}

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    Time(f64),
    Distance(f64),
}

/// A checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub name: String,
    pub fmu: Option<PathBuf>,
    pub speed: Option<f64>,
    /// How far behind the train's head the vehicle runs [m] (TrackLine.fmu's `offset`).
    pub offset: f64,
    pub parameters: Vec<(String, Value)>,
    pub track: Option<Track>,
    pub inputs: Vec<(String, Vec<(f64, f64)>)>,
    pub step: Option<f64>,
    pub stop: Option<Stop>,
    pub outputs: Option<Vec<String>>,
    pub rear_delay: RearDelay,
    pub input_derivatives: Option<bool>,
    /// Where J5 and the EN 12299 indices are taken; default the whole run
    /// (a line: after its irregularity's fade-in).
    pub assess: Option<Assess>,
    /// What looked doubtful in the file (unused record columns …); the run goes ahead.
    pub warnings: Vec<String>,
    /// What is written: the rows' interval and the figure's signals.
    pub written: Written,
}

/// What of a run is written, beyond what is computed: the summary always
/// uses every step; the CSV and the figure may thin out and choose.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Written {
    /// Interval of the CSV's and the figure's rows [s]; `None`: every step.
    pub output_interval: Option<f64>,
    /// Signals of the figure, one panel each; `None`: the key ones.
    pub plot: Option<Vec<String>>,
}

/// A scenario that could not be read, with the file and the JSON path.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError {
    pub file: String,
    /// JSON path such as `track.radius` (`.` for the document).
    pub path: String,
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: at {}: {}", self.file, self.path, self.message)
    }
}

impl std::error::Error for ScenarioError {}

impl Scenario {
    pub fn read(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError { file: path.display().to_string(), path: ".".into(), message: format!("cannot read: {e}") })?;
        Scenario::parse(&text, path)
    }

    /// Parses `text`; relative paths in it are taken from `path`'s folder.
    pub fn parse(text: &str, path: &Path) -> Result<Scenario, ScenarioError> {
        let file = path.display().to_string();
        let err = |p: &str, m: String| ScenarioError { file: file.clone(), path: p.into(), message: m };
        let de = &mut serde_json::Deserializer::from_str(text);
        let raw: ScenarioFile = serde_path_to_error::deserialize(de).map_err(|e| {
            let p = e.path().to_string();
            let inner = e.into_inner();
            if inner.is_syntax() || inner.is_eof() {
                // No JSON path yet: say where in the file, without serde's own suffix.
                let text = inner.to_string();
                let what = text.rfind(" at line ").map_or(text.as_str(), |i| &text[..i]);
                return err(&format!("line {}, column {}", inner.line(), inner.column()), format!("JSON syntax error: {what}"));
            }
            // The path says where; serde's " at line …" suffix would say it twice.
            let text = inner.to_string();
            err(&p, text.rfind(" at line ").map_or(text.clone(), |i| text[..i].to_string()))
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let resolve = |p: PathBuf| if p.is_absolute() { p } else { dir.join(p) };

        if let Some(v) = raw.speed {
            if !(v > 0.0 && v.is_finite()) {
                return Err(err("speed", format!("{v} m/s is not allowed: the speed must be positive and finite")));
            }
        }
        let offset = raw.offset.unwrap_or(0.0);
        if !offset.is_finite() {
            return Err(err("offset", format!("{offset} m is not allowed: the offset must be finite")));
        }
        if let Some(h) = raw.step {
            if !(h > 0.0 && h.is_finite()) {
                return Err(err("step", format!("{h} s is not allowed: the communication step must be positive and finite")));
            }
        }
        if let (Some(speed), Some(v)) = (raw.speed, raw.parameters.get("V")) {
            // Both set the FMU's V: two values would leave the run's speed to the order they are set in.
            if *v != Value::Number(speed) {
                return Err(err("parameters.V", format!("{v} m/s conflicts with \"speed\": {speed} m/s; give the speed once")));
            }
        }
        for (name, v) in &raw.parameters {
            if let Value::Number(x) = v {
                if x.is_nan() {
                    return Err(err(&format!("parameters.{name}"), "NaN is not allowed".into()));
                }
            }
        }
        let stop = match raw.stop {
            None => None,
            Some(StopFile { time: Some(t), distance: None }) if t > 0.0 && t.is_finite() => Some(Stop::Time(t)),
            Some(StopFile { time: None, distance: Some(d) }) if d > 0.0 && d.is_finite() => Some(Stop::Distance(d)),
            Some(_) => return Err(err("stop", "give exactly one of \"time\" [s] or \"distance\" [m], positive and finite".into())),
        };
        let mut inputs = Vec::new();
        for (name, table) in raw.inputs {
            let p = format!("inputs.{name}");
            if table.is_empty() {
                return Err(err(&p, "a table needs at least one [t, value] row".into()));
            }
            if let Some(k) = table.iter().position(|(t, v)| !t.is_finite() || !v.is_finite()) {
                return Err(err(&format!("{p}[{k}]"), "time and value must be finite".into()));
            }
            if let Some(k) = table.windows(2).position(|w| w[1].0 <= w[0].0) {
                return Err(err(&format!("{p}[{}]", k + 1), "times must increase strictly".into()));
            }
            inputs.push((name, table));
        }
        let mut warnings = Vec::new();
        let mut repeat = false;
        let track = match raw.track {
            None => None,
            Some(t) => {
                repeat = t.repeat.unwrap_or(false);
                let resolved = t.resolve(&dir).map_err(|e| err(&e.path_under("track"), e.message))?;
                warnings.extend(resolved.warnings);
                Some(resolved.track)
            }
        };
        if stop.is_some_and(|s| matches!(s, Stop::Distance(_))) && raw.speed.is_none() && track.is_none() {
            return Err(err("stop.distance", "a stop distance needs a speed".into()));
        }
        if let (Some(track), Some(stop), false) = (&track, stop, repeat) {
            // The speed as far as the file says (else the FMU's, checked when the run starts).
            let speed = raw.speed.or(match raw.parameters.get("V") {
                Some(Value::Number(v)) => Some(*v),
                _ => None,
            });
            check_length(track, offset, stop, speed).map_err(|(p, m)| err(p, m))?;
        }
        let assess = match raw.assess {
            None => None,
            Some(AssessFile { from, to }) => {
                let from = from.unwrap_or(0.0);
                if !(from.is_finite() && from >= 0.0) {
                    return Err(err("assess.from", format!("{from} m is not allowed: it must be finite and ≥ 0")));
                }
                if let Some(to) = to {
                    if !(to.is_finite() && to > from) {
                        return Err(err("assess.to", format!("{to} m is not allowed: it must be finite and beyond \"from\" ({from} m)")));
                    }
                }
                Some(Assess { from, to })
            }
        };
        if let Some(dt) = raw.output_interval {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(err("outputInterval", format!("{dt} s is not allowed: the output interval must be positive and finite")));
            }
            if let Some(h) = raw.step {
                crate::run::every(dt, h).map_err(|m| err("outputInterval", m))?;
            }
        }
        if let Some(names) = &raw.plot {
            if names.is_empty() {
                return Err(err("plot", "give at least one signal, or leave \"plot\" out for the key ones".into()));
            }
        }
        Ok(Scenario {
            written: Written { output_interval: raw.output_interval, plot: raw.plot },
            name: raw.name.unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "run".into())),
            fmu: raw.fmu.map(resolve),
            speed: raw.speed,
            offset,
            parameters: raw.parameters.into_iter().collect(),
            track,
            inputs,
            step: raw.step,
            stop,
            outputs: raw.outputs,
            rear_delay: raw.rear_delay.unwrap_or(RearDelay::Harness),
            input_derivatives: raw.input_derivatives,
            assess,
            warnings,
        })
    }
}

/// `stop` within the track's length (a line's, a straight record's), else
/// the path and the message naming both lengths.
fn check_length(track: &Track, offset: f64, stop: Stop, speed: Option<f64>) -> Result<(), (&'static str, String)> {
    let (end, start, what) = match track {
        Track::Line { line, start, .. } => (line.length(), *start - offset, "the line"),
        Track::Straight { record, start, .. } => (record.span().1, *start - offset, "the record"),
        Track::Curve { .. } => return Ok(()),
    };
    let (path, run) = match (stop, track) {
        (Stop::Distance(d), _) => ("stop.distance", d),
        (Stop::Time(t), Track::Line { .. }) => match speed {
            Some(v) => ("stop.time", v * t),
            None => return Ok(()),
        },
        (Stop::Time(_), _) => return Ok(()),
    };
    // A millimetre of slack for a distance computed from a time.
    if start + run > end + 1e-3 {
        return Err((path, format!(
            "the run goes {run} m from {start} m, to {} m, beyond the end of {what} at {end} m; stop earlier, or give \"repeat\": true in the track to repeat {what}",
            start + run
        )));
    }
    Ok(())
}
