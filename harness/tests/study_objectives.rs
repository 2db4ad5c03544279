//! The objectives of `railsim optimise --objective` against independent
//! expectations: the spectral EN 12299 comfort against a long time-domain
//! run filtered with the discrete `W_d`, and against its narrow-band limit
//! with `W_d` written out from ISO 2631-1 here; the Tγ objective against the
//! model crate's steady curving; a weighted sum of weight 1/0 against the
//! single objective; binding bounds; bad input.

use std::f64::consts::PI;
use std::process::Command;

use railsim::comfort::WdFilter;
use railsim::study::{Measure, SpectralJ5, SpectralMeasures};
use railsim::track::{Plan, Spectrum, StandIn, TrackSpectrum, Waveband};
use railvehicle::curving::steady_state;
use railvehicle::{Inputs, Param, Parameters, Simulator, Track, Vehicle};

/// `|W_d(j2πf)|` from ISO 2631-1:1997 Annex A (high-pass 0.4 Hz, low-pass
/// 100 Hz, both Butterworth; transition f3 = f4 = 2 Hz, Q4 = 0.63), in real
/// arithmetic: the squared magnitude of each factor.
fn wd_iso(f: f64) -> f64 {
    let second_order = |num: [f64; 3], w: f64, q: f64| {
        // |num(jω)|² / |(jω)² + jω w/q + w²|² with ω = 2πf, num = n2 s² + n1 s + n0.
        let o = 2.0 * PI * f;
        let (nr, ni) = (num[0] - num[2] * o * o, num[1] * o);
        let (dr, di) = (w * w - o * o, o * w / q);
        (nr * nr + ni * ni) / (dr * dr + di * di)
    };
    let (w1, w2, w3, w4) = (2.0 * PI * 0.4, 2.0 * PI * 100.0, 2.0 * PI * 2.0, 2.0 * PI * 2.0);
    let q = std::f64::consts::FRAC_1_SQRT_2;
    let high = second_order([0.0, 0.0, 1.0], w1, q);
    let low = second_order([w2 * w2, 0.0, 0.0], w2, q);
    // (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²) = (ω4²/ω3)(s + ω3)/(s² + s ω4/Q4 + ω4²).
    let transition = second_order([w4 * w4, w4 * w4 / w3, 0.0], w4, 0.63);
    (high * low * transition).sqrt()
}

/// A band narrow enough that `|W_d|` is constant on it to 1e-3: the weighted
/// RMS is `|W_d(f0)|` times J5 (a weighted mean of `|W_d|²` over the band).
#[test]
fn spectral_comfort_in_a_narrow_band_is_wd_times_j5() {
    let p = Parameters::default();
    for wavelength in [40.0, 10.0, 4.0] {
        let band = Waveband::new(wavelength * 0.9999, wavelength * 1.0001).unwrap();
        let j = SpectralJ5::new(TrackSpectrum::new("paper".parse::<Spectrum>().unwrap(), band));
        let (j5, wd) = (j.j5(&p).unwrap(), j.wd_rms(&p).unwrap());
        let (f_lo, f_hi) = (p.speed() / (wavelength * 1.0001), p.speed() / (wavelength * 0.9999));
        let (g_lo, g_hi) = (wd_iso(f_lo).min(wd_iso(f_hi)), wd_iso(f_lo).max(wd_iso(f_hi)));
        let ratio = wd / j5;
        println!("λ = {wavelength} m ({:.3} Hz): Wd RMS / J5 = {ratio:.6}, |Wd| on the band {g_lo:.6} … {g_hi:.6}", p.speed() / wavelength);
        assert!(g_hi / g_lo - 1.0 < 1e-3);
        assert!(ratio >= g_lo * (1.0 - 1e-6) && ratio <= g_hi * (1.0 + 1e-6), "λ {wavelength}: {ratio} not in [{g_lo}, {g_hi}]");
    }
}

/// A run of the model on the periodic stand-in record, two periods from
/// rest, `carbody.ay` sampled every step and filtered with the discrete
/// `W_d` (exact for linearly interpolated samples): the RMS over the second
/// period is the steady `W_d`-weighted RMS up to the record's linear
/// interpolation (≈ −0.2 % on J5, see study_spectral_time.rs) and the
/// filter's own transient (decayed after a period of 161 s).
#[test]
fn spectral_comfort_equals_the_wd_rms_of_a_long_run() {
    let stand_in = StandIn::named("track110").unwrap();
    let plan = Plan::new(&stand_in.spectrum, &stand_in.synthesis).unwrap();
    let record = plan.evaluate();
    let p = Parameters::default();
    let v = p.speed();
    let lwx2 = 2.0 * p.get(Param::Lwx);
    let h = plan.spacing / v / 2.0;
    let period = 2 * (plan.points - 1);
    let mut sim = Simulator::from_vehicle(Vehicle::new(&p));
    let track = |t: f64| {
        let x = v * t;
        let u = |y: f64| Track { y, curvature: 0.0, cant: 0.0 };
        Inputs { track: [u(record.lateral_at_wrapped(x)), u(record.lateral_at_wrapped(x - lwx2))], ..Default::default() }
    };
    let mut ay = vec![sim.outputs(&track(0.0)).carbody.ay];
    for k in 0..2 * period {
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        let (u0, u1) = (track(t0).as_array(), track(t1).as_array());
        let slope = Inputs::from_array(std::array::from_fn(|i| (u1[i] - u0[i]) / h));
        sim.step(h, &Inputs::from_array(u0), Some(&slope)).unwrap();
        ay.push(sim.outputs(&track(t1)).carbody.ay);
    }
    let weighted = WdFilter::new(1.0 / h).unwrap().apply(&ay);
    let steady = &weighted[period + 1..];
    let time_domain = (steady.iter().map(|w| w * w).sum::<f64>() / steady.len() as f64).sqrt();
    let spectral = SpectralJ5::new(stand_in.spectrum).wd_rms(&p).unwrap();
    let j5 = SpectralJ5::new(stand_in.spectrum).j5(&p).unwrap();
    println!("track110, default vehicle: Wd RMS time domain {time_domain:.6}, spectral {spectral:.6} (J5 {j5:.6})");
    assert!((spectral / time_domain - 1.0).abs() < 5e-3, "spectral {spectral} vs time domain {time_domain}");
    // The weighting matters: it is not J5 again.
    assert!(spectral < 0.95 * j5, "{spectral} vs J5 {j5}");
}

/// The Tγ measure is the model crate's steady curving solution (3.221 N at
/// Kx = 1e6 N/m in the paper's curve, the paper's 3.2 N), and screens
/// unstable vehicles (NaN) like the other measures.
#[test]
fn the_tgamma_measure_is_the_steady_curving_wear_number() {
    let p = Parameters::default();
    let vehicle = Vehicle::new(&p);
    let u = Inputs::uniform(Track { y: 0.0, curvature: 1.0 / 1000.0, cant: PI / 30.0 });
    let expected = vehicle.outputs(&steady_state(&vehicle, &u).unwrap(), &u).tgamma;
    let m = SpectralMeasures { j5: SpectralJ5::new(StandIn::named("track110").unwrap().spectrum), curve: (1000.0, PI / 30.0) };
    let got = m.measure(&p, Measure::Tgamma);
    assert_eq!(got, expected);
    assert!((got - 3.221).abs() < 5e-4, "{got}");
    let fast = p.with(Param::V, 80.0).unwrap();
    assert!(m.measure(&fast, Measure::Tgamma).is_nan(), "80 m/s is above the critical speed");
}

fn optimise(args: &[&str], out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railsim")).arg("optimise").args(args).args(["--quick", "--out", out.to_str().unwrap()]).output().expect("railsim runs")
}

fn json(path: std::path::PathBuf) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

#[test]
fn the_tgamma_objective_through_the_cli_is_the_steady_wear_number() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("tg");
    let r = optimise(&["--objective", "tgamma", "--layouts", "1"], &out);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let t = json(out.join("table.json"));
    let baseline = t["baseline"]["tgamma"].as_f64().unwrap();
    let p = Parameters::default();
    let vehicle = Vehicle::new(&p);
    let u = Inputs::uniform(Track { y: 0.0, curvature: 1e-3, cant: PI / 30.0 });
    let expected = vehicle.outputs(&steady_state(&vehicle, &u).unwrap(), &u).tgamma;
    assert!((baseline / expected - 1.0).abs() < 1e-12, "{baseline} vs {expected}");
    // Steady curving sees the lateral suspension only through the force it carries: the optimum cannot beat it.
    let row = t["rows"][0]["tgamma"].as_f64().unwrap();
    assert!((row / baseline - 1.0).abs() < 1e-9, "{row} vs {baseline}");
    assert!(String::from_utf8_lossy(&r.stdout).contains("Optimised tgamma"));
}

/// `1*j5+0*tgamma` is J5 divided by the baseline's J5: the same optimum,
/// its value times the baseline's J5 the single objective's value.
#[test]
fn a_weighted_sum_with_weights_one_and_zero_is_the_single_objective() {
    let dir = tempfile::tempdir().unwrap();
    let (single, sum) = (dir.path().join("single"), dir.path().join("sum"));
    for (objective, out) in [("j5", &single), ("1*j5+0*tgamma", &sum)] {
        let r = optimise(&["--objective", objective, "--layouts", "2"], out);
        assert!(r.status.success(), "{objective}: {}", String::from_utf8_lossy(&r.stderr));
    }
    let (a, b) = (json(single.join("table.json")), json(sum.join("table.json")));
    let j5_base = a["baseline"]["j5"].as_f64().unwrap();
    assert_eq!(b["objective"]["normalisedBy"]["j5"].as_f64().unwrap(), j5_base);
    for p in ["csy", "bsyp"] {
        let (x, y) = (a["rows"][0]["parameters"][p].as_f64().unwrap(), b["rows"][0]["parameters"][p].as_f64().unwrap());
        assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{p}: {x} vs {y}");
    }
    let (x, y) = (a["rows"][0]["j5"].as_f64().unwrap(), b["rows"][0]["objective"].as_f64().unwrap());
    assert!((y * j5_base / x - 1.0).abs() < 1e-12, "{y} × {j5_base} vs {x}");
    let text = std::fs::read_to_string(sum.join("table.txt")).unwrap();
    assert!(text.contains("each term divided by the baseline vehicle's value (j5 = "), "{text}");
}

/// A tight `--bounds` range that the optimum leaves on its upper end is
/// reported as binding (table, CSV, constraints.json); the default ranges
/// around Ly1's interior optimum are not.
#[test]
fn binding_bounds_are_reported_when_an_optimum_sits_on_one_and_not_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let bounds = dir.path().join("bounds.json");
    std::fs::write(&bounds, r#"{"csy": {"min": 2e3, "max": 8e3}}"#).unwrap();
    let (tight, free) = (dir.path().join("tight"), dir.path().join("free"));
    let r = optimise(&["--layouts", "1", "--bounds", bounds.to_str().unwrap()], &tight);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert!(stdout.contains("bounds binding: csy max 8.00e3"), "{stdout}");
    let t = json(tight.join("table.json"));
    assert_eq!(t["rows"][0]["binding_bounds"], serde_json::json!([{ "parameter": "csy", "end": "max", "bound": 8e3, "physical": false }]));
    let c = json(tight.join("constraints.json"));
    assert_eq!(c["optima"][0]["bounds"][0]["fromFile"], true, "{c}");
    let csv = std::fs::read_to_string(tight.join("table.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",binding_bounds") && csv.lines().nth(1).unwrap().ends_with(','), "{csv}");
    assert!(csv.lines().nth(2).unwrap().ends_with(",csy max 8.00e3"), "{csv}");

    let r = optimise(&["--layouts", "1"], &free);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let t = json(free.join("table.json"));
    let csy = t["rows"][0]["parameters"]["csy"].as_f64().unwrap();
    assert!(csy > 1e2 * 1.01 && csy < 1e6 * 0.99, "Ly1's optimum is inside the default range: {csy}");
    assert_eq!(t["rows"][0]["binding_bounds"], serde_json::json!([]));
    assert!(String::from_utf8_lossy(&r.stdout).contains("no bound binds"));
}

#[test]
fn bad_objectives_and_tracks_exit_2_naming_what_is_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let csv = file("rec.csv", "distance [m],lateral [mm]\n0,0\n0.25,1\n0.5,2\n");
    let bad_csv = file("bad.csv", "distance [m],lateral [mm]\n0,0\n0.25,x\n");
    let bad_json = file("bad.json", "{ \"type\": \"line\",\n  \"geometry\": [ {\"curve\": 100, \"radius\": 0} ] }");
    let syntax = file("syntax.json", "{ \"type\": \"line\",\n  \"geometry\": [ }");
    let txt = file("track.txt", "x");
    let out = dir.path().join("out");
    for (args, says) in [
        (vec!["--objective", "j6"], vec!["--objective j6", "allowed are j5, en12299, tgamma"]),
        (vec!["--objective", "0.5*j5+x*tgamma"], vec!["term \"x*tgamma\"", "allowed are j5, en12299, tgamma"]),
        (vec!["--track", "track999"], vec!["--track track999", "allowed are a stand-in (track110, track160)"]),
        (vec!["--track", &txt], vec!["track.txt", "not a .csv or .json"]),
        (vec!["--track", &csv], vec!["rec.csv", "allowed with it is --method time"]),
        (vec!["--track", &bad_csv, "--method", "time"], vec!["bad.csv", "line 3"]),
        (vec!["--track", &bad_json, "--method", "time"], vec!["bad.json", "geometry[0]"]),
        (vec!["--track", &syntax, "--method", "time"], vec!["syntax.json", "line 2"]),
        (vec!["--radius", "0", "--objective", "tgamma"], vec!["--radius 0", "allowed"]),
        (vec!["--cant", "2", "--objective", "tgamma"], vec!["--cant 2", "allowed"]),
    ] {
        let r = optimise(&[&args[..], &["--layouts", "1"]].concat(), &out);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
        for s in says {
            assert!(stderr.contains(s), "{args:?}: {stderr} lacks {s}");
        }
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}
