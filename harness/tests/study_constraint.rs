//! The stability constraint of `railsim optimise`: a constrained optimum
//! meets its constraint, checked here with the model's own eigenvalues on a
//! finer grid than the optimiser's; the constraint changes the answer (the
//! unconstrained optimum breaks it); a track spectrum of one's own; bad
//! options exit 2 with nothing written.

use std::process::Command;

use railsim::study::{optimise, OptimiseOptions, Screen, SearchOptions, SearchSpace, SpectralJ5, StabilityConstraint};
use railsim::track::{Spectrum, StandIn, TrackSpectrum, Waveband};
use railvehicle::stability::eigenvalues;
use railvehicle::LateralLayout::Ly2;
use railvehicle::LongitudinalLayout::{Lx1, Lx2};
use railvehicle::{Param, Parameters, Vehicle};

/// The smallest damping ratio over speeds `from..=to` every 0.1 m/s, from
/// the eigenvalues directly (modes of |λ| > 1e-6 only).
fn least_damping(p: &Parameters, from: f64, to: f64) -> f64 {
    let n = ((to - from) / 0.1).round() as usize;
    (0..=n)
        .map(|i| {
            let v = from + (to - from) * i as f64 / n as f64;
            let lambdas = eigenvalues(&Vehicle::new(&p.clone().with(Param::V, v).unwrap())).unwrap();
            lambdas.iter().filter(|l| l.norm() > 1e-6).map(|l| -l.re / l.norm()).fold(f64::INFINITY, f64::min)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_stability_constrained_optimum_meets_its_constraint() {
    let j5 = SpectralJ5::new(StandIn::named("track110").unwrap().spectrum);
    let space = SearchSpace::for_layouts(&Parameters::default(), Ly2, Lx1).unwrap();
    let free = OptimiseOptions { search: SearchOptions::quick(), screen: Screen::ByObjective, ..OptimiseOptions::default() };
    let limit = StabilityConstraint::new(5.0, 45.0, 0.5, 0.02).unwrap();
    let bound = OptimiseOptions { stability: Some(limit), ..free.clone() };
    let cost = |p: &Parameters| j5.cost(p);
    let unconstrained = optimise(&space, &cost, &free).unwrap();
    let constrained = optimise(&space, &cost, &bound).unwrap();
    // The constraint matters: the free optimum breaks it, so it costs J5.
    assert!(least_damping(&unconstrained.params, 5.0, 45.0) < 0.02, "{unconstrained:?}");
    assert!(constrained.j5 > unconstrained.j5);
    // Met on a grid five times finer than the optimiser's (between its
    // points the ratio may dip by a little: 5e-4 allowed).
    let d = least_damping(&constrained.params, 5.0, 45.0);
    assert!(d >= 0.02 - 5e-4, "least damping ratio {d} of {constrained:?}");
    // And it binds: the optimum sits on the barrier.
    assert!(limit.binds(&constrained.params, 2e-3));
    // The reported J5 is the objective's, independent of the constraint.
    assert_eq!(constrained.j5, j5.j5(&constrained.params).unwrap());
}

/// 5 % from 5 to 45 m/s with Ly2/Lx2 (with Ly2/Lx1 the quick search finds
/// no vehicle that meets it; the longitudinal network helps): the default
/// vehicle (the search's first start) breaks it, so the search must first find a feasible vehicle; the optimum
/// then meets the constraint on a finer grid, checked with the eigenvalues.
#[test]
fn a_search_that_starts_infeasible_finds_a_feasible_optimum() {
    let j5 = SpectralJ5::new(StandIn::named("track110").unwrap().spectrum);
    let space = SearchSpace::for_layouts(&Parameters::default(), Ly2, Lx2).unwrap();
    assert!(least_damping(space.base(), 5.0, 45.0) < 0.05, "the default vehicle should break the constraint");
    // A 1 m/s grid and four starts keep it quick; the check is on 0.1 m/s.
    let limit = StabilityConstraint::new(5.0, 45.0, 1.0, 0.05).unwrap();
    let search = SearchOptions { explore_starts: 4, ..SearchOptions::quick() };
    let options = OptimiseOptions { search, screen: Screen::ByObjective, stability: Some(limit), ..OptimiseOptions::default() };
    let m = optimise(&space, &|p: &Parameters| j5.cost(p), &options).unwrap();
    let d = least_damping(&m.params, 5.0, 45.0);
    assert!(d >= 0.05 - 1e-3, "least damping ratio {d} of {m:?}");
    assert!(m.rejected > 0 && m.j5 == j5.j5(&m.params).unwrap(), "{m:?}");
}

#[test]
fn bad_constraint_options_exit_2_with_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (args, says) in [
        (&["--min-damping", "0.05"][..], "--min-damping"),
        (&["--stable-speeds", "45:5"][..], "--stable-speeds"),
        (&["--stable-speeds", "5:45:0"][..], "--stable-speeds"),
        (&["--stable-speeds", "5"][..], "--stable-speeds"),
        (&["--stable-speeds", "five:45"][..], "--stable-speeds"),
        (&["--stable-speeds", "5:45", "--min-damping", "1.2"][..], "--min-damping"),
        (&["--spectrum", "erri-medium"][..], "--spectrum"),
        (&["--spectrum", "paper", "--band", "200-3"][..], "--band"),
        (&["--spectrum", "paper", "--method", "time"][..], "--method"),
        (&["--max-tgamma", "0"][..], "--max-tgamma"),
    ] {
        let r = Command::new(env!("CARGO_BIN_EXE_railsim"))
            .arg("optimise")
            .args(args)
            .args(["--layouts", "2", "--quick", "--out", out.to_str().unwrap()])
            .output()
            .expect("railsim runs");
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
}

#[test]
fn optimise_takes_a_spectrum_and_band_of_ones_own() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let r = Command::new(env!("CARGO_BIN_EXE_railsim"))
        .args(["optimise", "--spectrum", "fra5", "--band", "5-120", "--speed", "25", "--layouts", "2", "--quick"])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .expect("railsim runs");
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("table.json")).unwrap()).unwrap();
    // The baseline is the default vehicle at 25 m/s on FRA class 5 in 5–120 m.
    let track = TrackSpectrum::new(Spectrum::fra(5).unwrap(), Waveband::new(5.0, 120.0).unwrap());
    let expected = SpectralJ5::new(track).j5(&Parameters::default().with(Param::V, 25.0).unwrap()).unwrap();
    let got = table["baseline"]["j5"].as_f64().unwrap();
    assert!((got / expected - 1.0).abs() < 1e-12, "{got} vs {expected}");
    let row_j5 = table["rows"][0]["j5"].as_f64().unwrap();
    assert!(row_j5 < got, "the optimum {row_j5} is no better than the baseline {got}");
}

#[test]
fn a_tgamma_limit_is_met_and_reported_as_binding_when_active() {
    let dir = tempfile::tempdir().unwrap();
    let run = |limit: &str, out: &std::path::Path| {
        Command::new(env!("CARGO_BIN_EXE_railsim"))
            .args(["optimise", "--layouts", "1", "--longitudinal", "2", "--quick", "--max-tgamma", limit])
            .args(["--out", out.to_str().unwrap()])
            .output()
            .expect("railsim runs")
    };
    // The paper's curve at Kx = 1e6 N/m: Tγ = 3.2 N (paper), 3.221 N here.
    let out = dir.path().join("tight");
    let r = run("3.222", &out);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let c: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("constraints.json")).unwrap()).unwrap();
    let t = &c["optima"][0]["tgamma"];
    assert!(t["value"].as_f64().unwrap() <= 3.222 && t["binds"] == true, "{c}");
    // Below what Kx allows nothing is feasible: a run failure, not a bad option.
    let r = run("3.0", &dir.path().join("infeasible"));
    assert_eq!(r.status.code(), Some(1), "{}", String::from_utf8_lossy(&r.stderr));
}

/// `--bounds FILE`: the optimum stays inside the file's range (here it
/// binds: Ly1's best csy, about 1.5e4, lies above it); bad files exit 2
/// naming the file, the key and the allowed names, with nothing written.
#[test]
fn bounds_from_a_file_are_kept_and_bad_ones_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let run = |bounds: &std::path::Path, out: &std::path::Path, layouts: &str| {
        Command::new(env!("CARGO_BIN_EXE_railsim"))
            .args(["optimise", "--layouts", layouts, "--quick", "--bounds", bounds.to_str().unwrap(), "--out", out.to_str().unwrap()])
            .output()
            .expect("railsim runs")
    };
    let out = dir.path().join("ok");
    let r = run(&file("ok.json", r#"{"csy": {"min": 2e3, "max": 8e3}}"#), &out, "1");
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let table: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("table.json")).unwrap()).unwrap();
    let csy = table["rows"][0]["parameters"]["csy"].as_f64().unwrap();
    assert!((2e3..=8e3 * (1.0 + 1e-12)).contains(&csy), "csy {csy}");
    assert!((csy / 8e3 - 1.0).abs() < 1e-9, "the upper bound should bind: csy {csy}");
    assert_eq!(table["rows"][0]["at_range_end"][0], "csy");

    for (name, text, layouts, says) in [
        ("ky.json", r#"{"Ky": {"max": 1e6}}"#, "1", "at Ky: not an optimisable parameter; allowed are ksy, csy, bsy, bsyp, ksx, csx"),
        ("ksy.json", r#"{"ksy": {"min": 1e5}}"#, "1,2", "at ksy: not a free parameter of the layouts optimised; allowed are bsyp, csy"),
        ("order.json", r#"{"csy": {"min": 5e4, "max": 5e3}}"#, "1", "at csy: min"),
        ("text.json", "csy = 1", "1", "not JSON"),
    ] {
        let out = dir.path().join(format!("out-{name}"));
        let path = file(name, text);
        let r = run(&path, &out, layouts);
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(says) && stderr.contains(name), "{name}: {stderr}");
        assert!(!out.exists(), "{name} wrote {}", out.display());
    }
}
