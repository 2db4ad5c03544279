//! `railsim optimise --method time --track FILE`: a user's record file and a
//! line, checked independently of the optimiser — the objective at the
//! optimum recomputed by `railsim run` on the FMU (a scenario file, parsed
//! and run as a user's would be), and no small change of the free parameter
//! that improves it. Short tracks keep the FMU runs cheap.

mod common;

use std::path::Path;
use std::process::Command;

fn railsim(args: &[&str]) -> std::process::Output {
    let r = Command::new(env!("CARGO_BIN_EXE_railsim")).args(args).env("RAILSIM_FMU", common::fmu()).output().expect("railsim runs");
    assert!(r.status.success(), "{args:?}: {}", String::from_utf8_lossy(&r.stderr));
    r
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

/// Runs the default vehicle with `csy` on `track` through `railsim run` and
/// returns its summary and its CSV.
fn run_with_csy(dir: &Path, name: &str, track: serde_json::Value, csy: f64) -> (serde_json::Value, String) {
    let scenario = serde_json::json!({
        "name": name, "speed": 31, "parameters": { "csy": csy }, "track": track,
        "step": 0.001, "rearDelay": "harness", "inputDerivatives": true,
    });
    let file = dir.join(format!("{name}.json"));
    std::fs::write(&file, scenario.to_string()).unwrap();
    let out = dir.join(format!("run-{name}"));
    railsim(&["run", file.to_str().unwrap(), "--no-plots", "--out", out.to_str().unwrap()]);
    (json(&out.join(format!("{name}.summary.json"))), std::fs::read_to_string(out.join(format!("{name}.csv"))).unwrap())
}

#[test]
fn an_optimum_on_a_record_file_is_what_railsim_run_gives_and_cannot_be_improved_nearby() {
    let dir = tempfile::tempdir().unwrap();
    let record = dir.path().join("my-track.csv");
    railsim(&["track", "--spectrum", "erri-high", "--seed", "3", "--length", "300", "--out", record.to_str().unwrap()]);
    let out = dir.path().join("opt");
    let r = railsim(&["optimise", "--method", "time", "--track", record.to_str().unwrap(), "--layouts", "1", "--out", out.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&r.stdout).contains("my-track.csv"), "{}", String::from_utf8_lossy(&r.stdout));
    let t = json(&out.join("table.json"));
    let (j5, csy) = (t["rows"][0]["j5"].as_f64().unwrap(), t["rows"][0]["parameters"]["csy"].as_f64().unwrap());
    assert!(j5 < t["baseline"]["j5"].as_f64().unwrap(), "{t}");

    let track = serde_json::json!({ "type": "straight", "record": record });
    let at = |name: &str, c: f64| run_with_csy(dir.path(), name, track.clone(), c).0["results"]["J5"].as_f64().unwrap();
    let recomputed = at("optimum", csy);
    assert!((recomputed / j5 - 1.0).abs() <= 1e-4, "railsim run: {recomputed} vs optimise: {j5}");
    for (name, factor) in [("below", 0.98), ("above", 1.02)] {
        let nearby = at(name, csy * factor);
        assert!(nearby >= j5 * (1.0 - 1e-4), "csy × {factor}: {nearby} improves on the optimum {j5}");
    }
}

/// A line with a curve (the wear number's objective: max |Tγ| of the run)
/// at a speed of one's own; the optimum's value is the largest |Tγ| in the
/// CSV of `railsim run`.
#[test]
fn an_optimum_on_a_line_is_what_railsim_run_gives() {
    let dir = tempfile::tempdir().unwrap();
    let track = serde_json::json!({ "type": "line",
        "geometry": [ {"straight": 40}, {"transition": 40, "radius": 600, "cant": "100 mm"}, {"curve": 120, "radius": 600, "cant": "100 mm"}, {"transition": 40}, {"straight": 40} ],
        "irregularity": { "spectrum": "erri-high", "seed": 5, "fadeIn": 40 } });
    let line = dir.path().join("my-line.json");
    std::fs::write(&line, serde_json::json!({ "name": "my-line", "track": track }).to_string()).unwrap();
    let out = dir.path().join("opt");
    railsim(&["optimise", "--method", "time", "--track", line.to_str().unwrap(), "--objective", "tgamma", "--layouts", "1", "--out", out.to_str().unwrap()]);
    let t = json(&out.join("table.json"));
    let (tg, csy) = (t["rows"][0]["tgamma"].as_f64().unwrap(), t["rows"][0]["parameters"]["csy"].as_f64().unwrap());
    assert!(tg <= t["baseline"]["tgamma"].as_f64().unwrap(), "{t}");

    let (_, csv) = run_with_csy(dir.path(), "line-optimum", track, csy);
    let mut lines = csv.lines();
    let column = lines.next().unwrap().split(',').position(|h| h == "Tgamma").expect("a Tgamma column");
    let max = lines.map(|l| l.split(',').nth(column).unwrap().parse::<f64>().unwrap().abs()).fold(0.0, f64::max);
    assert!((max / tg - 1.0).abs() <= 1e-4, "railsim run: max |Tγ| {max} vs optimise: {tg}");
}

/// The stand-in's record written as a user's CSV file gives the stand-in's
/// time-domain J5 to the bit (the optimiser is deterministic in its
/// objective, so the optima agree too: the ignored test below runs both).
#[test]
fn a_stand_in_written_as_a_record_file_has_the_stand_ins_objective() {
    use railsim::study::TimeDomain;
    use railsim::track::{StandIn, TrackRecord};
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("track110.csv");
    railsim(&["track", "--standin", "track110", "--out", file.to_str().unwrap()]);
    let fmu = railsim::fmi::Fmu::open(common::fmu()).unwrap();
    let stand_in = StandIn::named("track110").unwrap();
    let straight = |record: TrackRecord, source: &str| railsim::run::Track::Straight { record: std::sync::Arc::new(record), start: 0.0, source: source.into() };
    let own = TimeDomain { fmu: fmu.clone(), track: straight(TrackRecord::read_csv(&file).unwrap(), "file"), distance: None };
    let reference = TimeDomain { fmu, track: straight(stand_in.record().unwrap(), "stand-in"), distance: Some(stand_in.synthesis.length) };
    let p = railvehicle::Parameters::default().with(railvehicle::Param::Csy, 1.2e4).unwrap();
    let (a, b) = (own.measures(&p).unwrap(), reference.measures(&p).unwrap());
    assert_eq!(a, b);
    assert_eq!(own.j5(&p).unwrap(), a.j5);
    assert!((a.j5 / 0.127 - 1.0).abs() < 0.01, "{a:?}");
}

/// The same optimisation on the stand-in and on its record file (about a
/// minute in debug: `cargo test --release -p railsim --test study_track_file -- --ignored`).
#[test]
#[ignore]
fn the_optimum_on_a_stand_ins_record_file_is_the_stand_ins() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("track110.csv");
    railsim(&["track", "--standin", "track110", "--out", file.to_str().unwrap()]);
    let table = |track: &str, out: &str| {
        let out = dir.path().join(out);
        railsim(&["optimise", "--method", "time", "--track", track, "--layouts", "1", "--out", out.to_str().unwrap()]);
        json(&out.join("table.json"))
    };
    let (a, b) = (table(file.to_str().unwrap(), "file"), table("track110", "standin"));
    for (x, y) in [(&a["rows"][0]["j5"], &b["rows"][0]["j5"]), (&a["rows"][0]["parameters"]["csy"], &b["rows"][0]["parameters"]["csy"]), (&a["baseline"]["j5"], &b["baseline"]["j5"])] {
        let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
        assert!((x / y - 1.0).abs() <= 1e-4, "{x} vs {y}");
    }
}
