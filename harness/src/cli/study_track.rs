//! The track of `railsim optimise --track`: a stand-in's name, or any track
//! file `railsim run` reads — a record CSV (straight; with curvature, radius
//! or cant columns a whole line), a track object or a scenario JSON (its
//! `"track"`: straight, line). Read with the scenario code, so its errors
//! name the file, the JSON path or CSV line, and the allowed values.

use std::path::Path;

use crate::run::{Scenario, Track};
use crate::track::{StandIn, TrackSpec, STAND_INS};

use super::Failure;

/// What `--track` named.
pub enum OptimiseTrack {
    StandIn(&'static StandIn),
    /// A track from a file, and the file as given.
    File { track: Track, file: String },
}

/// The columns of a record CSV that make it a whole line.
const LINE_COLUMNS: [&str; 3] = ["curvature", "radius", "cant"];

fn allowed() -> String {
    let names: Vec<&str> = STAND_INS.iter().map(|s| s.name).collect();
    format!("allowed are a stand-in ({}), a record CSV (distance, lateral; curvature/radius/cant columns make it a line) or a JSON track object or scenario with \"track\" (straight or line)", names.join(", "))
}

/// Resolves `--track ARG`.
pub fn resolve(arg: &str) -> Result<OptimiseTrack, Failure> {
    if let Some(s) = StandIn::named(arg) {
        return Ok(OptimiseTrack::StandIn(s));
    }
    let path = Path::new(arg);
    if !path.exists() {
        return Err(Failure::bad_input(format!("--track {arg}: neither a stand-in nor an existing file; {}", allowed())));
    }
    let bad = |m: String| Failure::bad_input(format!("--track {m}"));
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let track = match extension.as_deref() {
        Some("csv") => record_track(path).map_err(bad)?,
        Some("json") => json_track(path).map_err(bad)?,
        _ => return Err(bad(format!("{arg}: not a .csv or .json file; {}", allowed()))),
    };
    if let Track::Curve { .. } = track {
        return Err(bad(format!("{arg}: a \"curve\" track is in time, not in metres; give it as a \"line\" (examples/lines/fig6-curve.json); {}", allowed())));
    }
    Ok(OptimiseTrack::File { track, file: arg.to_string() })
}

/// A record CSV: a straight track, or a line when it has line columns.
fn record_track(path: &Path) -> Result<Track, String> {
    let shown = path.display();
    let (_, unused) = crate::track::TrackRecord::read_csv_reporting(path).map_err(|e| e.to_string())?;
    let is_line = unused.iter().any(|c| LINE_COLUMNS.iter().any(|l| c.to_ascii_lowercase().starts_with(l)));
    let kind = if is_line { "line" } else { "straight" };
    let spec: TrackSpec = serde_json::from_value(serde_json::json!({ "type": kind, "record": path })).map_err(|e| format!("{shown}: {e}"))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    spec.resolve(dir).map(|r| r.track).map_err(|e| format!("{shown}: {e}"))
}

/// A track object, or a scenario's `"track"`.
fn json_track(path: &Path) -> Result<Track, String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{shown}: cannot read it: {e}"))?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{shown}: at line {}, column {}: JSON syntax error: {e}", e.line(), e.column()))?;
    if value.get("track").is_some() {
        let scenario = Scenario::parse(&text, path).map_err(|e| e.to_string())?;
        return scenario.track.ok_or_else(|| format!("{shown}: at track: no track"));
    }
    let spec = TrackSpec::parse(&text).map_err(|e| format!("{shown}: {e}"))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    spec.resolve(dir).map(|r| r.track).map_err(|e| format!("{shown}: {e}"))
}
