//! `TrackLine` as an FMU model: its variable table and the
//! [`fmi2_export::Model`] implementation around [`railtrack::Passage`].

use std::path::{Path, PathBuf};
use std::sync::Arc;

use fmi2_export::{CallError, Causality, Description, Model, Range, Reader, Signals, State, Step, Success, TableBuilder, Variable, Writer};
use railtrack::line::Component;
use railtrack::{Passage, Resolved, Track, Wheelset};
use railvehicle::Param;

use crate::clock::step_end;
use crate::source::{self, DEFAULT_TRACK};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binding {
    Speed,
    Offset,
    Lwx,
    Track,
    TrackFile,
    /// One input of one wheelset, as the vehicle's `track1.*` / `track2.*`.
    Out(Wheelset, Component),
    Distance,
}

/// A front or rear track output: the vehicle's input of the same name.
const OUTPUTS: [(&str, &str, Component, &str); 3] = [
    ("y", "m", Component::Lateral, "lateral track irregularity (alignment)"),
    ("curvature", "1/m", Component::Curvature, "track curvature 1/R, positive for a curve whose outside is +y"),
    ("cant", "rad", Component::Cant, "cant angle, positive raising the +y rail"),
];

/// How far the front wheelset may run past the end of a line [m] before a
/// step is refused: rounding in `start + V t`, not a real overrun.
const END_SLACK: f64 = 1e-6;

/// The ranges of `V` and `lwx`, as the vehicle declares them (smallest
/// accepted values: FMI 2.0 has no exclusive bound).
const SPEED: Range = Range::AtLeast(0.1);
const LWX: Range = Range::AtLeast(1e-3);

/// The parameters, as set.
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub speed: f64,
    pub offset: f64,
    pub lwx: f64,
    pub track: String,
    pub track_file: String,
}

impl Default for Params {
    /// The vehicle's own defaults, on the stand-in track110.
    fn default() -> Params {
        Params { speed: Param::V.info().default, offset: 0.0, lwx: Param::Lwx.info().default, track: DEFAULT_TRACK.into(), track_file: String::new() }
    }
}

/// What an FMU state holds: the parameters, the time, and the track as
/// resolved (shared, never changed).
#[derive(Debug, Clone)]
pub struct Saved {
    params: Params,
    time: Option<f64>,
    start_time: f64,
    track: Option<Arc<Resolved>>,
}

/// One instance.
#[derive(Debug, Clone)]
pub struct TrackLine {
    params: Params,
    resources: Option<PathBuf>,
    /// The resolved track of `params.track` / `params.track_file`; `None`:
    /// not resolved yet (the default is synthesised only when first used).
    track: Option<Arc<Resolved>>,
    /// The passage at the current parameters, made from `track` when needed.
    passage: Option<Arc<Passage>>,
    /// The time of the outputs once initialised (`None`: the start time).
    time: Option<f64>,
    /// The run's start time: the origin of the communication grid.
    start_time: f64,
}

impl TrackLine {
    /// The resolved track, resolving it now if needed.
    fn resolved(&mut self) -> Result<Arc<Resolved>, CallError> {
        if let Some(t) = &self.track {
            return Ok(Arc::clone(t));
        }
        let r = Arc::new(source::resolve(&self.params.track, &self.params.track_file, self.resources.as_deref())?);
        self.track = Some(Arc::clone(&r));
        Ok(r)
    }

    fn passage(&mut self) -> Result<Arc<Passage>, CallError> {
        if let Some(p) = &self.passage {
            return Ok(Arc::clone(p));
        }
        let r = self.resolved()?;
        let p = Arc::new(Passage::new(r.track.clone(), self.params.speed, self.params.offset, 2.0 * self.params.lwx));
        self.passage = Some(Arc::clone(&p));
        Ok(p)
    }

    /// The front wheelset within the line at time `t`, else why not.
    fn check_on_track(p: &Passage, t: f64) -> Result<(), CallError> {
        let Some(end) = p.end() else { return Ok(()) };
        let x = p.distance(t);
        if x > end + END_SLACK {
            return Err(format!(
                "at t = {t} s the front wheelset would be at {x} m, beyond the end of the line at {end} m (start + V t - offset): stop by t = {} s, or give \"repeat\": true in the track",
                (end - (x - p.speed * t)) / p.speed
            ));
        }
        Ok(())
    }

    fn time_now(&self, signals: &Signals) -> f64 {
        self.time.unwrap_or(signals.time)
    }
}

impl Model for TrackLine {
    type Binding = Binding;
    type Saved = Saved;

    fn describe() -> Description<Binding> {
        let mut b = TableBuilder::default();
        let d = Params::default();
        b.parameter("V", "m/s", d.speed, SPEED, "Forward speed of the vehicle (its own V)", Binding::Speed);
        b.parameter("offset", "m", d.offset, Range::Finite, "How far behind the train's head this vehicle's front wheelset runs: its distance is start + V t - offset", Binding::Offset);
        b.parameter("lwx", "m", d.lwx, LWX, "Half the vehicle's wheelset spacing (its own lwx): the rear wheelset runs exactly 2 lwx behind the front", Binding::Lwx);
        b.string_parameter(
            "track",
            DEFAULT_TRACK,
            "The track: a railsim scenario's \"track\" object as JSON (straight: standin, spectrum with seed/length/band, or record; curve; line with geometry and irregularity, or a line record); relative paths from the FMU's resources folder",
            Binding::Track,
        );
        b.string_parameter(
            "trackFile",
            "",
            "A file with the track instead of \"track\" when not empty: *.json a track object, any other file a line record (CSV); relative to the FMU's resources folder, or absolute",
            Binding::TrackFile,
        );
        for (wheelset, i) in [(Wheelset::Front, 1), (Wheelset::Rear, 2)] {
            let which = if i == 1 { "front wheelset" } else { "rear wheelset, 2 lwx behind the front" };
            for (name, unit, component, what) in OUTPUTS {
                b.output(&format!("track{i}.{name}"), unit, &format!("Under the {which}: {what}; for the vehicle's input track{i}.{name}"), Binding::Out(wheelset, component));
            }
        }
        b.output("distance", "m", "Distance of the front wheelset along the track: start + V t - offset", Binding::Distance);
        Description {
            model_identifier: "TrackLine",
            description: "The track as one vehicle of a train sees it: the track inputs of its two wheelsets at speed V".into(),
            version: env!("CARGO_PKG_VERSION"),
            default_experiment: (30.0, 0.001),
            // No inputs: nothing to interpolate, but the shell's capability stands.
            can_interpolate_inputs: true,
            state_magic: *b"TRKLSTAT",
            state_version: 1,
            display_units: Vec::new(),
            guid: None,
            variables: b.build(),
        }
    }

    fn new(_variables: &[Variable<Binding>]) -> TrackLine {
        TrackLine { params: Params::default(), resources: None, track: None, passage: None, time: None, start_time: 0.0 }
    }

    fn set_resource_folder(&mut self, folder: &Path) {
        self.resources = Some(folder.to_path_buf());
        self.track = None;
        self.passage = None;
    }

    fn get(&mut self, v: &Variable<Binding>, signals: &Signals) -> Result<f64, CallError> {
        Ok(match v.binding {
            Binding::Speed => self.params.speed,
            Binding::Offset => self.params.offset,
            Binding::Lwx => self.params.lwx,
            Binding::Out(w, c) => {
                let t = self.time_now(signals);
                self.passage()?.component(w, c, t)
            }
            Binding::Distance => {
                let t = self.time_now(signals);
                self.passage()?.distance(t)
            }
            Binding::Track | Binding::TrackFile => return Err(format!("variable {} is a String", v.name)),
        })
    }

    /// The exact slope of the track along the distance, times `V` (right-sided at a knot).
    fn max_output_derivative_order() -> u32 {
        1
    }

    fn output_derivative(&mut self, v: &Variable<Binding>, _order: u32, signals: &Signals) -> Result<f64, CallError> {
        let t = self.time_now(signals);
        Ok(match v.binding {
            Binding::Out(w, c) => self.passage()?.rate(w, c, t),
            Binding::Distance => self.params.speed,
            _ => return Err(format!("variable {} is not an output", v.name)),
        })
    }

    fn set(&mut self, changes: &[(&Variable<Binding>, f64)], _signals: &Signals) -> Result<(), CallError> {
        let mut params = self.params.clone();
        for (v, value) in changes {
            match v.binding {
                Binding::Speed => params.speed = *value,
                Binding::Offset => params.offset = *value,
                Binding::Lwx => params.lwx = *value,
                Binding::Track | Binding::TrackFile | Binding::Out(..) | Binding::Distance => {}
            }
        }
        if params != self.params {
            self.params = params;
            self.passage = None;
        }
        Ok(())
    }

    fn get_string(&mut self, v: &Variable<Binding>) -> Result<String, CallError> {
        match v.binding {
            Binding::Track => Ok(self.params.track.clone()),
            Binding::TrackFile => Ok(self.params.track_file.clone()),
            _ => Err(format!("variable {} is not a String", v.name)),
        }
    }

    /// Resolves the new track at once, so a bad one is refused when set
    /// (with its JSON path) and the instance keeps the old one.
    fn set_strings(&mut self, changes: &[(&Variable<Binding>, &str)]) -> Result<(), CallError> {
        let mut params = self.params.clone();
        for (v, value) in changes {
            match v.binding {
                Binding::Track => {
                    source::check_track(value)?;
                    params.track = (*value).to_owned();
                }
                Binding::TrackFile => params.track_file = (*value).to_owned(),
                _ => return Err(format!("variable {} is not a String", v.name)),
            }
        }
        if params.track == self.params.track && params.track_file == self.params.track_file {
            return Ok(());
        }
        let resolved = source::resolve(&params.track, &params.track_file, self.resources.as_deref())?;
        self.params = params;
        self.track = Some(Arc::new(resolved));
        self.passage = None;
        Ok(())
    }

    fn exit_initialization(&mut self, signals: &Signals) -> Result<Success, CallError> {
        let p = self.passage()?;
        Self::check_on_track(&p, signals.start_time)?;
        self.time = Some(signals.start_time);
        self.start_time = signals.start_time;
        let mut warnings = self.resolved()?.warnings.clone();
        if let Track::Line { line, .. } = &p.track {
            warnings.extend(line.geometry().warnings(p.speed));
        }
        Ok(if warnings.is_empty() { Success::Ok } else { Success::Warning(warnings.join("; ")) })
    }

    fn do_step(&mut self, step: &Step) -> Result<(), CallError> {
        let p = self.passage()?;
        let end = step_end(self.start_time, step.t0, step.h);
        Self::check_on_track(&p, end)?;
        self.time = Some(end);
        Ok(())
    }

    fn capture(&self) -> Saved {
        Saved { params: self.params.clone(), time: self.time, start_time: self.start_time, track: self.track.clone() }
    }

    fn restore(&mut self, saved: &Saved) {
        self.params = saved.params.clone();
        self.time = saved.time;
        self.start_time = saved.start_time;
        self.track = saved.track.clone();
        self.passage = None;
    }

    fn encode(saved: &Saved, signals: &Signals, w: &mut Writer) {
        let p = &saved.params;
        w.f64(p.speed);
        w.f64(p.offset);
        w.f64(p.lwx);
        w.bytes(p.track.as_bytes());
        w.bytes(p.track_file.as_bytes());
        match saved.time {
            Some(t) => {
                w.u8(1);
                w.f64(t);
            }
            None => w.u8(0),
        }
        w.f64(saved.start_time);
        signals.encode(w);
    }

    /// The track itself is resolved again from the parameters when first
    /// used (a state carries its description, not 5 km of samples).
    fn decode(r: &mut Reader, _state: State, n_inputs: usize) -> Result<(Saved, Signals), String> {
        let mut number = |name: &str, range: Range| -> Result<f64, String> {
            let v = r.f64()?;
            if range.contains(v) {
                Ok(v)
            } else {
                Err(format!("serialised state: {name} = {v} is out of range: allowed is {range}"))
            }
        };
        let speed = number("V", SPEED)?;
        let offset = number("offset", Range::Finite)?;
        let lwx = number("lwx", LWX)?;
        let text = |r: &mut Reader, name: &str| -> Result<String, String> { String::from_utf8(r.bytes()?.to_vec()).map_err(|_| format!("serialised state: {name} is not UTF-8")) };
        let track = text(r, "track")?;
        let track_file = text(r, "trackFile")?;
        source::check_track(&track).map_err(|e| format!("serialised state: {e}"))?;
        let time = if r.bool()? { Some(r.f64()?) } else { None };
        let start_time = r.f64()?;
        let signals = Signals::decode(r, n_inputs)?;
        r.finish()?;
        if !signals.is_finite() || time.is_some_and(|t| !t.is_finite()) || !start_time.is_finite() {
            return Err("serialised state holds a non-finite value".into());
        }
        Ok((Saved { params: Params { speed, offset, lwx, track, track_file }, time, start_time, track: None }, signals))
    }

    fn output_dependencies(variables: &[Variable<Binding>]) -> Vec<(u32, Vec<u32>)> {
        // No inputs: the outputs depend on time only.
        variables.iter().filter(|v| v.causality == Causality::Output).map(|v| (v.value_reference, Vec::new())).collect()
    }

    fn documentation() -> String {
        include_str!("documentation.html").to_owned()
    }
}

