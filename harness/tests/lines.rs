//! Lines in metres (issue 10), end to end on the packaged FMU: the paper's
//! Fig. 6 curve written in metres is the time-defined curve, a mirrored line
//! is the mirror image, irregularity superposes on geometry (the model is
//! linear), the rear wheelset runs exactly 2 lwx behind, the fade-in starts
//! from zero and is left out of J5, a record with geometry columns is the
//! JSON line, and every refusal exits 2 with its path and writes nothing.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use railsim::run::{CurveShape, Scaled, Scenario, Signal, Track};
use railsim::track::line::TrackLine;
use railvehicle::{Inputs, Parameters, Simulator, Track as ModelTrack};

const CANT: f64 = std::f64::consts::PI / 30.0;

fn railsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_railsim")).args(args).output().expect("railsim runs")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("temp file");
    p
}

/// Runs the scenarios (file name, JSON) in one `railsim run`; returns the output folder.
fn run(dir: &Path, scenarios: &[(&str, String)]) -> PathBuf {
    let out = dir.join("out");
    let mut args = vec!["run".to_string(), "--no-plots".into(), "--fmu".into(), common::fmu().display().to_string(), "--out".into(), out.display().to_string()];
    for (name, json) in scenarios {
        args.push(write(dir, name, json).display().to_string());
    }
    let o = railsim(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "railsim failed: {}", String::from_utf8_lossy(&o.stderr));
    out
}

struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines();
        let header = lines.next().expect("a header").split(',').map(str::to_owned).collect();
        let rows = lines.map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
        Csv { header, rows }
    }
    fn col(&self, name: &str) -> Vec<f64> {
        let j = self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[j]).collect()
    }
}

fn summary(out: &Path, name: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join(format!("{name}.summary.json"))).unwrap()).unwrap()
}

/// The Fig. 6 curve in metres at 31 m/s: 1 s straight, 1 s ramps, 15 s of curve, then the default time curve's 3 s + Td.
fn fig6_line(name: &str, kx: f64, radius: f64) -> String {
    format!(
        r#"{{ "name": "{name}", "speed": 31, "parameters": {{ "Kx": {kx} }}, "step": 0.001,
            "track": {{ "type": "line", "geometry": [ {{"straight": 31}}, {{"transition": 31, "radius": {radius}, "cant": {CANT}}},
              {{"curve": 465, "radius": {radius}, "cant": {CANT}}}, {{"transition": 31}}, {{"straight": 102}} ] }} }}"#
    )
}

fn line_of(json: &str) -> std::sync::Arc<TrackLine> {
    match Scenario::parse(json, Path::new("test.json")).expect("a valid scenario").track {
        Some(Track::Line { line, .. }) => line,
        other => panic!("not a line: {other:?}"),
    }
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

#[test]
fn fig6_in_metres_gives_the_time_curve_s_inputs() {
    let line = line_of(&fig6_line("fig6", 1e6, 1000.0));
    let shape = CurveShape { entry: 1.0, ramp: 1.0, hold: 15.0 };
    let td = 2.0 * 4.5 / 31.0;
    let time_curve = |amplitude: f64, delay: f64| Scaled { shape, amplitude, delay };
    for k in 0..=21_290 {
        let t = k as f64 * 1e-3;
        for (offset, delay) in [(0.0, 0.0), (9.0, td)] {
            let p = line.at(31.0 * t - offset);
            assert!((p.curvature - time_curve(1e-3, delay).value(t)).abs() <= 1e-12 * 1e-3, "κ at t = {t}, offset {offset}");
            assert!((p.cant - time_curve(CANT, delay).value(t)).abs() <= 1e-12 * CANT, "θ at t = {t}, offset {offset}");
            assert_eq!(p.y, 0.0);
        }
    }
}

#[test]
fn fig6_in_metres_has_the_paper_s_steady_tgamma() {
    let dir = tempfile::tempdir().unwrap();
    let curve = |name: &str, kx: f64| format!(r#"{{ "name": "{name}", "speed": 31, "parameters": {{ "Kx": {kx} }}, "step": 0.001, "track": {{ "type": "curve", "radius": 1000, "cant": {CANT} }} }}"#);
    let out = run(dir.path(), &[("a.json", fig6_line("line1", 1e6, 1000.0)), ("b.json", fig6_line("line2", 2e6, 1000.0)), ("c.json", curve("time1", 1e6)), ("d.json", curve("time2", 2e6))]);
    for (line, time, paper) in [("line1", "time1", 3.221), ("line2", "time2", 13.028)] {
        let l = summary(&out, line)["results"]["steadyTgamma"].as_f64().unwrap();
        let t = summary(&out, time)["results"]["steadyTgamma"].as_f64().unwrap();
        assert!((l - paper).abs() < 5e-4, "{line}: {l} N, the demo's figure {paper} N");
        assert!((l / t - 1.0).abs() < 1e-9, "{line}: {l} N in metres, {t} N in seconds");
        let s = &summary(&out, line)["sections"];
        assert_eq!(s.as_array().unwrap().len(), 5);
        assert_eq!(s[2]["kind"], "curve");
        assert_eq!(s[2]["radius"], 1000.0);
        // 31²/1000 − 9.81 sin(π/30).
        let d = s[2]["cantDeficiency"].as_f64().unwrap();
        assert!((d - (0.961 - 9.81 * CANT.sin())).abs() < 1e-12, "{d}");
    }
}

#[test]
fn a_mirrored_line_is_the_mirror_image() {
    let dir = tempfile::tempdir().unwrap();
    let line = |name: &str, r: f64| {
        format!(
            r#"{{ "name": "{name}", "speed": 25, "step": 0.001, "parameters": {{ "lateralLayout": 6, "ksy": 2.92e5, "csy": 5.03e4, "bsy": 6.42e3, "bsyp": 1.03e3 }},
                "track": {{ "type": "line", "geometry": [ {{"straight": 20}}, {{"transition": 40, "radius": {r}, "cant": "120 mm"}},
                  {{"curve": 150, "radius": {r}, "cant": "120 mm"}}, {{"transition": 40}}, {{"curve": 60, "radius": {}, "cant": 0.05}}, {{"straight": 30}} ] }} }}"#,
            -2.0 * r
        )
    };
    let out = run(dir.path(), &[("a.json", line("right", 700.0)), ("b.json", line("left", -700.0))]);
    let (a, b) = (Csv::read(&out.join("right.csv")), Csv::read(&out.join("left.csv")));
    let tg = a.col("Tgamma");
    assert!(max_abs(&tg) > 1.0, "the curve wears: {}", max_abs(&tg));
    for (x, y) in tg.iter().zip(b.col("Tgamma")) {
        assert!((x - y).abs() <= 1e-12 * x.abs().max(1e-300), "Tγ {x} vs {y}");
    }
    for name in ["wheelset1.y", "wheelset2.yaw", "carbody.y", "carbody.yaw", "wheelset1.left.Fy", "wheelset2.right.Fy", "track1.curvature", "track1.cant"] {
        let (p, q) = (a.col(name), b.col(name));
        assert!(max_abs(&p) > 0.0, "{name} moves");
        let worst = p.iter().zip(&q).map(|(x, y)| (x + y).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-12 * max_abs(&p), "{name}: not opposite ({worst:e})");
    }
}

#[test]
fn irregularity_superposes_on_the_geometry() {
    let dir = tempfile::tempdir().unwrap();
    let irr = r#""irregularity": { "spectrum": "erri-high", "seed": 7, "band": [3, 200], "fadeIn": 50 }"#;
    let curves = r#"{"straight": 100}, {"transition": 62, "radius": 600, "cant": 0.1}, {"curve": 300, "radius": 600, "cant": 0.1}, {"transition": 62}, {"straight": 100}"#;
    let scenario = |name: &str, geometry: &str, irregularity: &str| {
        let sep = if irregularity.is_empty() { "" } else { "," };
        format!(r#"{{ "name": "{name}", "speed": 31, "step": 0.001, "outputs": ["wheelset1.y", "wheelset1.yaw", "carbody.ay"], "track": {{ "type": "line", "geometry": [ {geometry} ]{sep} {irregularity} }} }}"#)
    };
    let out = run(
        dir.path(),
        &[("a.json", scenario("both", curves, irr)), ("b.json", scenario("geometry", curves, "")), ("c.json", scenario("irregularity", r#"{"straight": 624}"#, irr))],
    );
    let (both, geometry, irregular) = (Csv::read(&out.join("both.csv")), Csv::read(&out.join("geometry.csv")), Csv::read(&out.join("irregularity.csv")));
    for name in ["wheelset1.y", "wheelset1.yaw", "carbody.ay"] {
        let (s, g, i) = (both.col(name), geometry.col(name), irregular.col(name));
        assert_eq!(s.len(), i.len());
        let scale = max_abs(&i);
        assert!(scale > 0.0);
        let worst = s.iter().zip(&g).zip(&i).map(|((s, g), i)| (s - g - i).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-9 * scale, "{name}: (line with irregularity) − (line) − (straight with irregularity) = {worst:e}, scale {scale:e}");
    }
}

/// Steps the model crate as the harness would on `line`: front at `V t`, rear at `V t − 2 lwx`, FOH chords.
fn direct_on_line(line: &TrackLine, v: f64, h: f64, steps: usize) -> Vec<(f64, f64)> {
    let mut p = Parameters::default();
    p.set_by_name("V", v).unwrap();
    let lwx = p.get(railvehicle::Param::Lwx);
    let mut sim = Simulator::new(&p);
    let at = |k: usize| {
        let x = v * (k as f64 * h);
        let (f, r) = (line.at(x), line.at(x - 2.0 * lwx));
        Inputs { track: [ModelTrack { y: f.y, curvature: f.curvature, cant: f.cant }, ModelTrack { y: r.y, curvature: r.curvature, cant: r.cant }], ..Default::default() }
    };
    let mut out = vec![];
    for k in 0..steps {
        let (u, u1) = (at(k), at(k + 1));
        let slope = Inputs::from_array(std::array::from_fn(|i| (u1.as_array()[i] - u.as_array()[i]) / ((k + 1) as f64 * h - k as f64 * h)));
        sim.step(h, &u, Some(&slope)).unwrap();
        let o = sim.outputs(&u1);
        out.push((o.wheelsets[1].motion.y, o.tgamma));
    }
    out
}

#[test]
fn the_rear_wheelset_runs_exactly_2_lwx_behind() {
    let dir = tempfile::tempdir().unwrap();
    let json = r#"{ "name": "rear", "speed": 20, "step": 0.002, "outputs": ["wheelset2.y", "Tgamma"],
        "track": { "type": "line", "geometry": [ {"straight": 15}, {"transition": 30, "radius": -500, "cant": 0.08}, {"curve": 80, "radius": -500, "cant": 0.08} ],
                   "irregularity": { "spectrum": "erri-low", "seed": 3, "fadeIn": 20 } } }"#;
    let out = run(dir.path(), &[("rear.json", json.to_string())]);
    let csv = Csv::read(&out.join("rear.csv"));
    let line = line_of(json);
    let (y2, tg) = (csv.col("wheelset2.y"), csv.col("Tgamma"));
    let want = direct_on_line(&line, 20.0, 0.002, y2.len() - 1);
    let (sy, st) = (max_abs(&y2), max_abs(&tg));
    for (k, (y, t)) in want.iter().enumerate() {
        assert!((y2[k + 1] - y).abs() <= 1e-10 * sy, "wheelset2.y at step {k}: {} vs {y}", y2[k + 1]);
        assert!((tg[k + 1] - t).abs() <= 1e-10 * st, "Tgamma at step {k}");
    }
    // The CSV's track columns are the front's inputs, at its distance.
    for (x, y) in csv.col("distance").iter().zip(csv.col("track1.y")) {
        assert_eq!(line.at(*x).y, y);
    }
}

/// `"offset"` (TrackLine.fmu's): the front wheelset at `start + V t − offset`, that very
/// expression, the inputs the line's at that distance, the default stop at the line's end.
#[test]
fn an_offset_runs_the_vehicle_behind_in_trackline_s_form() {
    let dir = tempfile::tempdir().unwrap();
    let json = r#"{ "name": "behind", "speed": 20, "offset": 14, "step": 0.002, "outputs": ["wheelset1.y"],
        "track": { "type": "line", "start": 40, "geometry": [ {"straight": 15}, {"transition": 30, "radius": -500, "cant": 0.08}, {"curve": 80, "radius": -500, "cant": 0.08} ] } }"#;
    let out = run(dir.path(), &[("behind.json", json.to_string())]);
    let csv = Csv::read(&out.join("behind.csv"));
    let line = line_of(json);
    let (distance, time) = (csv.col("distance"), csv.col("time"));
    for (x, t) in distance.iter().zip(&time) {
        assert_eq!(*x, 40.0 + 20.0 * t - 14.0, "t = {t}");
    }
    for (x, k) in distance.iter().zip(csv.col("track1.curvature")) {
        assert_eq!(line.at(*x).curvature, k);
    }
    // From 26 m to the last communication point on the 125 m line.
    let last = *distance.last().unwrap();
    assert!(last <= 125.0 && last > 125.0 - 20.0 * 0.002, "{last}");
    assert_eq!(summary(&out, "behind")["offset"], 14.0);
    // A stop beyond the end counts the offset too: 60 m from 50 m passes 100 m.
    let ahead = write(dir.path(), "ahead.json", r#"{ "speed": 20, "offset": -50, "track": { "type": "line", "geometry": [ {"straight": 100} ] }, "stop": {"time": 3} }"#);
    check_refusal(&ahead, "the run goes 60 m from 50 m");
}

#[test]
fn the_fade_in_starts_from_zero_and_j5_leaves_it_out() {
    let dir = tempfile::tempdir().unwrap();
    let json = r#"{ "name": "fade", "speed": 31, "step": 0.001, "outputs": ["carbody.ay"],
        "track": { "type": "line", "geometry": [ {"straight": 700} ], "irregularity": { "standin": "track110", "fadeIn": 150 } } }"#;
    let out = run(dir.path(), &[("fade.json", json.to_string())]);
    let csv = Csv::read(&out.join("fade.csv"));
    let (x, y, ay) = (csv.col("distance"), csv.col("track1.y"), csv.col("carbody.ay"));
    assert_eq!(y[0], 0.0);
    assert!((y[100] / line_of(json).irregularity().unwrap().record().lateral_at(x[100]) - x[100] / 150.0).abs() < 1e-12);
    let kept: Vec<f64> = x.iter().zip(&ay).filter(|(x, _)| **x >= 150.0).map(|(_, a)| *a).collect();
    let rms = |v: &[f64]| (v.iter().map(|a| a * a).sum::<f64>() / v.len() as f64).sqrt();
    let s = summary(&out, "fade");
    let j5 = s["results"]["J5"].as_f64().unwrap();
    assert!((j5 / rms(&kept) - 1.0).abs() < 1e-12, "J5 {j5} vs {}", rms(&kept));
    assert!((j5 / rms(&ay) - 1.0).abs() > 1e-3, "the fade-in changes J5: it is left out");
    assert_eq!(s["results"]["assessWindow"][0], 150.0);
    // The run stops at the end of the line.
    assert!((x[x.len() - 1] - 700.0).abs() <= 0.031, "{}", x[x.len() - 1]);
}

#[test]
fn a_record_with_geometry_columns_is_the_json_line() {
    let dir = tempfile::tempdir().unwrap();
    let lateral: String = (0..=2400).map(|k| format!("{},{}\n", k as f64 * 0.25, 2.0 * (k as f64 * 0.05).sin())).collect();
    write(dir.path(), "lateral.csv", &format!("distance [m],lateral [mm]\n{lateral}"));
    // Geometry rows at the section ends; blank radius = straight.
    write(
        dir.path(),
        "line.csv",
        "chainage [m],radius [m],cant [mm],gauge [mm]\n# a line with a curve to the left\n1000,,0,1435\n1100,,0,1435\n1162,-600,150,1435\n1500,-600,150,1435\n1562,inf,0,1435\n1600,,0,1435\n",
    );
    let json_line = line_of(&format!(
        r#"{{ "track": {{ "type": "line", "geometry": [ {{"straight": 100}}, {{"transition": 62, "radius": -600, "cant": "150 mm"}}, {{"curve": 338, "radius": -600, "cant": "150 mm"}}, {{"transition": 62}}, {{"straight": 38}} ],
            "irregularity": {{ "record": "{}", "fadeIn": 0 }} }} }}"#,
        dir.path().join("lateral.csv").display()
    ));
    let scenario = Scenario::parse(
        &format!(r#"{{ "track": {{ "type": "line", "record": "{}", "irregularity": {{ "record": "{}", "fadeIn": 0 }} }} }}"#, dir.path().join("line.csv").display(), dir.path().join("lateral.csv").display()),
        Path::new("t.json"),
    )
    .unwrap();
    assert!(scenario.warnings.iter().any(|w| w.contains("gauge [mm]")), "unused column named: {:?}", scenario.warnings);
    let Some(Track::Line { line: record_line, .. }) = scenario.track else { panic!("a line") };
    assert_eq!(record_line.length(), 600.0);
    assert_eq!(record_line.geometry().sections().len(), 5);
    // Through railsim: the same FMU inputs, the unused column named in summary.json.
    let run_of = |name: &str, track: &str| format!(r#"{{ "name": "{name}", "speed": 31, "step": 0.002, "outputs": ["Tgamma"], "track": {track} }}"#);
    let lateral_csv = dir.path().join("lateral.csv").display().to_string();
    let out = run(
        dir.path(),
        &[
            ("r.json", run_of("from-record", &format!(r#"{{ "type": "line", "record": "line.csv", "irregularity": {{ "record": "{lateral_csv}", "fadeIn": 0 }} }}"#))),
            ("j.json", run_of("from-json", &format!(r#"{{ "type": "line", "geometry": [ {{"straight": 100}}, {{"transition": 62, "radius": -600, "cant": "150 mm"}}, {{"curve": 338, "radius": -600, "cant": "150 mm"}}, {{"transition": 62}}, {{"straight": 38}} ], "irregularity": {{ "record": "{lateral_csv}", "fadeIn": 0 }} }}"#))),
        ],
    );
    let (r, j) = (Csv::read(&out.join("from-record.csv")), Csv::read(&out.join("from-json.csv")));
    for name in ["track1.y", "track1.curvature", "track1.cant", "Tgamma"] {
        let (a, b) = (r.col(name), j.col(name));
        let worst = a.iter().zip(&b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-12 * max_abs(&b).max(1e-300), "{name}: record and JSON line differ by {worst:e}");
    }
    let s = summary(&out, "from-record");
    assert!(s["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("columns not used: gauge [mm]")), "{}", s["warnings"]);
    let kinds: Vec<&str> = s["sections"].as_array().unwrap().iter().map(|x| x["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds, ["straight", "transition", "curve", "transition", "straight"]);
    for k in 0..=60_000 {
        let x = k as f64 * 0.01 - 10.0;
        let (a, b) = (json_line.at(x), record_line.at(x));
        assert!((a.curvature - b.curvature).abs() <= 1e-15 * 1.7e-3, "κ at {x}: {} vs {}", a.curvature, b.curvature);
        assert!((a.cant - b.cant).abs() <= 1e-15, "θ at {x}: {} vs {}", a.cant, b.cant);
        assert_eq!(a.y, b.y, "y at {x}");
    }
}

/// Every refusal: exit 2, the JSON path (or file and line) in the message, no output folder.
#[test]
fn bad_lines_are_refused_with_their_path_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "zero.csv", "distance [m],radius [m],cant [rad]\n0,,0\n10,0,0\n20,500,0.1\n");
    let cases = [
        (r#"{"straight": 100}, {"curve": 50, "radius": 0}"#, "", "track.geometry[1].radius"),
        (r#"{"straight": 0}"#, "", "track.geometry[0].straight"),
        (r#"{"straight": 100}, {"transition": 20}"#, "", "nothing to join"),
        (r#"{"curve": 50, "radius": 800, "cant": "150 cm"}"#, "", "unit 'cm'"),
        (r#"{"curve": 50, "radius": 800, "cant": 150}"#, "", "did you mean mm"),
        (r#"{"straight": 100}"#, r#", "stop": {"distance": 150}"#, "beyond the end of the line at 100 m"),
        (r#"{"straight": 100}"#, r#", "stop": {"time": 4}"#, "the run goes 120 m from 0 m"),
    ];
    for (geometry, extra, needle) in cases {
        let scenario = write(dir.path(), "bad.json", &format!(r#"{{ "speed": 30, "track": {{ "type": "line", "geometry": [ {geometry} ] }}{extra} }}"#));
        check_refusal(&scenario, needle);
    }
    let record = write(dir.path(), "bad.json", r#"{ "speed": 30, "track": { "type": "line", "record": "zero.csv" } }"#);
    check_refusal(&record, "zero.csv, line 3, column 2 ('radius [m]')");
    let straight = write(dir.path(), "bad.json", r#"{ "speed": 30, "track": { "type": "straight", "spectrum": "erri-low", "length": 1000 }, "stop": {"distance": 1200} }"#);
    check_refusal(&straight, "beyond the end of the record at 1000 m");
}

fn check_refusal(scenario: &Path, needle: &str) {
    let out = scenario.parent().unwrap().join("never");
    let o = railsim(&["run", "--fmu", &common::fmu().display().to_string(), "--out", &out.display().to_string(), &scenario.display().to_string()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
    assert!(err.contains(needle), "'{needle}' missing from: {err}");
    assert!(!out.exists(), "{needle}: the output folder was written");
}

#[test]
fn implausible_cant_is_a_warning_in_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let json = r#"{ "name": "fast", "speed": 45, "step": 0.002, "outputs": ["Tgamma"], "track": { "type": "line", "geometry": [ {"transition": 40, "radius": 500, "cant": 0.05}, {"curve": 100, "radius": 500, "cant": 0.05} ] } }"#;
    let out = dir.path().join("out");
    let o = railsim(&["run", "--no-plots", "--fmu", &common::fmu().display().to_string(), "--out", &out.display().to_string(), &write(dir.path(), "fast.json", json).display().to_string()]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cant deficiency 3.560 m/s²"), "{err}");
    let s = summary(&out, "fast");
    assert!(s["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("cant deficiency")));
}

#[test]
fn repeat_runs_a_record_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let rows: String = (0..=400).map(|k| format!("{},{}\n", k as f64 * 0.5, (k as f64 * 0.37).sin())).collect();
    write(dir.path(), "short.csv", &format!("distance [m],lateral [mm]\n{rows}"));
    let json = r#"{ "name": "loop", "speed": 20, "step": 0.005, "outputs": ["carbody.ay"], "stop": {"distance": 500},
        "track": { "type": "straight", "record": "short.csv", "repeat": true } }"#;
    let out = run(dir.path(), &[("loop.json", json.to_string())]);
    let csv = Csv::read(&out.join("loop.csv"));
    let (x, y) = (csv.col("distance"), csv.col("track1.y"));
    assert!((x[x.len() - 1] - 500.0).abs() < 1e-9);
    // 200 m of record: the track at 250 m is the track at 50 m.
    let at = |d: f64| y[x.iter().position(|v| (v - d).abs() < 1e-9).unwrap()];
    assert_eq!(at(250.0), at(50.0));
    assert!(at(50.0) != 0.0);
}

/// `"rearDelay": "fmu"`: the FMU delays the front inputs by Td itself; on a
/// line that is the harness's exact 2 lwx to the FMU's interpolation of its history.
#[test]
fn the_fmu_s_own_rear_delay_agrees_with_the_harness_s() {
    let dir = tempfile::tempdir().unwrap();
    let json = |name: &str, delay: &str| {
        format!(
            r#"{{ "name": "{name}", "speed": 31, "step": 0.001, "rearDelay": "{delay}", "outputs": ["wheelset2.y", "Tgamma"],
                "track": {{ "type": "line", "geometry": [ {{"straight": 40}}, {{"transition": 40, "radius": 900, "cant": 0.08}}, {{"curve": 200, "radius": 900, "cant": 0.08}} ],
                           "irregularity": {{ "spectrum": "erri-low", "seed": 4, "fadeIn": 30 }} }} }}"#
        )
    };
    let out = run(dir.path(), &[("f.json", json("fmu", "fmu")), ("h.json", json("harness", "harness"))]);
    let (f, h) = (Csv::read(&out.join("fmu.csv")), Csv::read(&out.join("harness.csv")));
    for name in ["wheelset2.y", "Tgamma"] {
        let (a, b) = (f.col(name), h.col(name));
        let worst = a.iter().zip(&b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / max_abs(&b);
        assert!(worst < 2e-3, "{name}: the FMU's delay and the harness's differ by {worst:e} (relative)");
    }
}
