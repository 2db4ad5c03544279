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
