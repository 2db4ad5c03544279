//! Numerical fault tests through the exported C API: extreme step sizes,
//! extreme speeds in every suspension layout, parameters at the edges of
//! their ranges. Whatever the host asks, the FMU either refuses with a
//! reason or returns finite outputs, and warns when the vehicle is unstable.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

mod faults_support;

use faults_support::*;
use fmi_sys::fmi2::fmi2Status;
use railvehicle::stability::INSTABILITY_THRESHOLD;

/// Largest relative difference, against the larger magnitude of the pair (or `floor`).
fn rel_diff(a: &[f64], b: &[f64], floor: f64) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(floor)).fold(0.0, f64::max)
}

/// A stable vehicle in a steady curve with an offset track.
fn steady_curve() -> Fmu {
    let f = fmu();
    assert_eq!(f.initialize(), OK, "the default vehicle is expected to be stable at its default speed");
    assert_eq!(f.set_real(&["track1.y", "track1.curvature", "track2.y", "track2.curvature"], &[1e-3, 1e-3, 1e-3, 1e-3]), OK);
    f
}

/// One step of 1e6 s equals two of 5e5 s (exact discretisation), and is the
/// steady state: a further step changes nothing.
#[test]
fn a_huge_step_is_exact_and_finite() {
    let one = steady_curve();
    let two = steady_curve();
    assert_eq!(one.step(0.0, 1e6), OK);
    assert_eq!(two.step(0.0, 5e5), OK);
    assert_eq!(two.step(5e5, 5e5), OK);
    assert_outputs_finite(&one, "after a step of 1e6 s");
    let (a, b) = (one.get(&outputs()).unwrap(), two.get(&outputs()).unwrap());
    let d = rel_diff(&a, &b, 1e-9);
    assert!(d < 1e-9, "1 x 1e6 s and 2 x 5e5 s differ by {d:e} (relative)");
    assert_eq!(one.time(), 1e6);
    assert_eq!(one.step(1e6, 1.0), OK);
    // Velocities and ay are round-off (1e-14) at the steady state: compare against 1e-6 at least.
    // The running RMS still moves by (1 s / 1e6 s) of its start-up transient.
    let d = rel_diff(&a, &one.get(&outputs()).unwrap(), 1e-6);
    assert!(d < 1e-6, "not at the steady state after 1e6 s: a further second changes outputs by {d:e}");
    assert!(one.real("Tgamma") > 0.0, "no wear in a steady curve");
}

/// A step of 1e-12 s after a dynamic start moves the outputs by (almost)
/// nothing, equals two steps of 5e-13 s, and advances the time exactly.
#[test]
fn a_tiny_step_is_exact_and_finite() {
    let runs: Vec<Fmu> = (0..2).map(|_| steady_curve()).collect();
    for f in &runs {
        for k in 0..200 {
            let t = f64::from(k) * 1e-3;
            assert_eq!(f.set_real(&["track1.y"], &[1e-3 * (t * 20.0).sin()]), OK);
            assert_eq!(f.step(t, 1e-3), OK);
        }
    }
    let t = runs[0].time();
    let before = runs[0].get(&outputs()).unwrap();
    assert_eq!(runs[0].step(t, 1e-12), OK);
    assert_eq!(runs[1].step(t, 5e-13), OK);
    assert_eq!(runs[1].step(t + 5e-13, 5e-13), OK);
    assert_eq!(runs[0].time(), t + 1e-12);
    assert_outputs_finite(&runs[0], "after a step of 1e-12 s");
    let after = runs[0].get(&outputs()).unwrap();
    let split = runs[1].get(&outputs()).unwrap();
    // Outputs scale from 1e-6 (creepages) to 1e4 N: compare against 1e-6 at least.
    let moved = rel_diff(&before, &after, 1e-6);
    assert!(moved < 1e-6, "a step of 1e-12 s moved the outputs by {moved:e}");
    let d = rel_diff(&after, &split, 1e-6);
    assert!(d < 1e-10, "1 x 1e-12 s and 2 x 5e-13 s differ by {d:e}");
}

/// Layout-specific elements, finite so every layout is really different (Table 3 of the paper).
fn with_layout(f: &Fmu, lateral: i32, longitudinal: i32) {
    assert_eq!(f.set_integer("lateralLayout", lateral), OK);
    assert_eq!(f.set_integer("longitudinalLayout", longitudinal), OK);
    assert_eq!(f.set_real(&["ksy", "csy", "bsy", "bsyp", "ksx"], &[2.92e5, 5.03e4, 6.42e3, 1.03e3, 1e7]), OK);
}

/// Runs 300 steps of 1 ms through a curve entry with an irregularity; panics on non-finite outputs.
fn run_through_curve(f: &Fmu, context: &str) {
    let t0 = f.time();
    for k in 0..300 {
        let t = t0 + f64::from(k) * 1e-3;
        let kappa = 1e-3 * (f64::from(k) / 300.0);
        assert_eq!(f.set_real(&["track1.y", "track1.curvature", "track2.y", "track2.curvature"], &[2e-3 * (t * 9.0).sin(), kappa, 2e-3 * (t * 9.0 - 1.0).sin(), kappa]), OK, "{context}");
        assert_eq!(f.step(t, 1e-3), OK, "{context}: step {k}");
    }
    assert_outputs_finite(f, context);
}

/// `fmi2ExitInitializationMode` warns exactly when the vehicle is unstable, and says so.
fn assert_warns_iff_unstable(f: &Fmu, status: fmi2Status, context: &str) {
    let growth = f.real("maxRealEigenvalue");
    assert!(growth.is_finite(), "{context}: maxRealEigenvalue = {growth}");
    let unstable = growth > INSTABILITY_THRESHOLD;
    assert_eq!(status == WARNING, unstable, "{context}: status {status} with largest real eigenvalue {growth:e}");
    assert!(status == OK || status == WARNING, "{context}: exit returned {status}");
    if unstable {
        assert!(f.journal.has(WARNING, "unstable") && f.journal.has(WARNING, "critical speed"), "{context}: {:?}", f.journal.take());
    }
}

#[test]
fn one_and_thirty_five_metres_per_second_in_every_layout() {
    let mut warnings = 0;
    for lateral in 1..=6 {
        for longitudinal in 1..=2 {
            for v in [1.0, 35.0] {
                let context = format!("Ly{lateral} Lx{longitudinal} at {v} m/s");
                let f = fmu();
                with_layout(&f, lateral, longitudinal);
                assert_eq!(f.set_real(&["V"], &[v]), OK, "{context}");
                let status = f.initialize();
                assert_warns_iff_unstable(&f, status, &context);
                warnings += usize::from(status == WARNING);
                run_through_curve(&f, &context);
            }
        }
    }
    eprintln!("{warnings} of 24 runs were unstable (warned)");
}

/// Values at the very edge of each parameter's range, in every layout:
/// accepted, and the run stays finite.
#[test]
fn parameters_at_the_edges_of_their_ranges() {
    let edges: &[(&str, f64)] = &[
        ("csy", 0.0),
        ("bsyp", 0.0),
        ("bsy", 0.0),
        ("ksy", 0.0),
        ("ksy", railvehicle::RIGID),
        ("bsy", railvehicle::RIGID),
        ("ksx", 0.0),
        ("ksx", railvehicle::RIGID),
        ("csx", 0.0),
        ("Kx", 0.0),
        ("Ky", 0.0),
        ("nu", 0.5),
        ("nu", 0.0),
        ("creepFactor", 0.0),
        ("lambda", 0.0),
        ("lambda0", 0.0),
        ("Ac", 0.0),
        ("Ac", -50.7),
        ("g", 0.0),
        ("C11", 0.0),
        ("C22", 0.0),
        ("C23", 0.0),
        ("V", 0.1),
    ];
    let mut failures = Vec::new();
    for &(name, value) in edges {
        for lateral in 1..=6 {
            for longitudinal in 1..=2 {
                let context = format!("{name} = {value} in Ly{lateral} Lx{longitudinal}");
                let outcome = std::panic::catch_unwind(|| {
                    let f = fmu();
                    with_layout(&f, lateral, longitudinal);
                    assert_eq!(f.set_real(&[name], &[value]), OK, "{context}: refused: {:?}", f.journal.take());
                    let status = f.initialize();
                    assert_warns_iff_unstable(&f, status, &context);
                    let critical = f.real("criticalSpeed");
                    assert!(!critical.is_nan(), "{context}: criticalSpeed is NaN");
                    run_through_curve(&f, &context);
                });
                if let Err(e) = outcome {
                    failures.push(e.downcast_ref::<String>().cloned().unwrap_or(context));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} edge cases failed:\n{}", failures.len(), failures.join("\n"));
}

/// Just past each edge: refused with the variable, its value and what is allowed.
#[test]
fn values_just_outside_the_ranges_are_refused_with_a_reason() {
    let outside: &[(&str, f64)] = &[
        ("nu", 0.500_000_000_000_000_1),
        ("nu", -5e-324),
        ("creepFactor", -5e-324),
        ("csy", -1e-300),
        ("V", 0.0),
        ("V", f64::INFINITY),
        ("V", f64::NAN),
        ("Ky", f64::INFINITY),
        ("csy", f64::INFINITY),
        ("ksy", f64::NEG_INFINITY),
        ("ksy", f64::INFINITY),
        ("bsy", 1.000_000_000_000_000_2e30),
        ("V", 0.099_999_999_999_999_99),
        ("ksy", f64::NAN),
        ("mw", 0.0),
        ("Ac", f64::INFINITY),
    ];
    for &(name, value) in outside {
        let f = fmu();
        assert_eq!(f.set_real(&[name], &[value]), ERROR, "{name} = {value} was accepted");
        assert!(f.journal.has(ERROR, &format!("{name} = {value:?}")) && f.journal.has(ERROR, "allowed"), "{name} = {value}: {:?}", f.journal.take());
    }
    for (name, value) in [("lateralLayout", 0), ("lateralLayout", 7), ("longitudinalLayout", 3), ("longitudinalLayout", -1)] {
        let f = fmu();
        assert_eq!(f.set_integer(name, value), ERROR, "{name} = {value} was accepted");
        assert_eq!(f.reset(), OK);
        assert_eq!(f.initialize(), OK, "fmi2Reset did not recover from the refused {name}");
    }
}

/// Every bound the table declares (the XML's min and max, inclusive in FMI)
/// is accepted, and the next double outside it is refused; every start value
/// and every value read back before and after a step is finite (importers
/// refuse +-inf: OMSimulator's "getReal returned +-inf").
#[test]
fn declared_bounds_are_accepted_and_just_outside_refused() {
    let table = model_description::shell::describe().variables;
    let mut checked = 0;
    for v in table.iter().filter(|v| v.causality == fmi2_export::Causality::Parameter && v.ty == fmi2_export::Type::Real) {
        let (lo, hi) = v.range.expect("every Real parameter declares a range").bounds();
        for (bound, outside) in [lo.map(|b| (b, next_toward(b, f64::NEG_INFINITY))), hi.map(|b| (b, next_toward(b, f64::INFINITY)))].into_iter().flatten() {
            let f = fmu();
            assert_eq!(f.set_real(&[v.name.as_str()], &[bound]), OK, "{} = {bound:?}, its bound, refused: {:?}", v.name, f.journal.take());
            assert_eq!((f.setup(0.0), f.enter()), (OK, OK), "{} = {bound:?}: {:?}", v.name, f.journal.take());
            assert_eq!(f.real(&v.name).to_bits(), bound.to_bits(), "{} reads back", v.name);
            let f = fmu();
            assert_eq!(f.set_real(&[v.name.as_str()], &[outside]), ERROR, "{} = {outside:?}, just outside {bound:?}, accepted", v.name);
            checked += 1;
        }
    }
    assert!(checked >= 31, "only {checked} bounds checked");
}

/// The adjacent double from `x` toward `to`.
fn next_toward(x: f64, to: f64) -> f64 {
    let up = to > x;
    if x == 0.0 {
        return if up { f64::from_bits(1) } else { -f64::from_bits(1) };
    }
    f64::from_bits(if (x > 0.0) == up { x.to_bits() + 1 } else { x.to_bits() - 1 })
}

/// No start value and no value read in any mode is +-inf or NaN; rigid reads as RIGID.
#[test]
fn no_start_value_or_value_read_is_non_finite() {
    for v in model_description::variables() {
        if let Some(start) = v.start {
            assert!(start.is_finite(), "{} starts at {start}", v.name);
        }
    }
    let all: Vec<u32> = model_description::variables().iter().filter(|v| v.ty == model_description::Type::Real).map(|v| v.value_reference).collect();
    let f = fmu();
    let finite = |when: &str| {
        let values = f.get(&all).unwrap_or_else(|s| panic!("{when}: fmi2GetReal {s}"));
        assert!(values.iter().all(|x| x.is_finite()), "{when}: {values:?}");
    };
    assert_eq!(f.setup(0.0), OK);
    assert_eq!(f.enter(), OK);
    finite("initialisation mode");
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(0.0, 1e-3), OK);
    finite("after a step");
    assert_eq!(f.real("ksy"), railvehicle::RIGID, "rigid reads as RIGID");
}

/// An unstable vehicle grows without bound: a host that asks for 1e6 s in
/// one step must get either a refusal or finite numbers, never fmi2OK with
/// infinite or NaN outputs (issue 6: outputs are finite whenever fmi2OK).
/// Found by the fault tests (fixed in 046b102: the step fails and the state is kept).
#[test]
fn a_huge_step_of_an_unstable_vehicle_is_refused_or_finite() {
    let f = fmu();
    assert_eq!(f.set_real(&["V"], &[60.0]), OK);
    assert_eq!(f.initialize(), WARNING, "expected unstable at 60 m/s");
    assert_eq!(f.set_real(&["track1.y"], &[1e-3]), OK);
    match f.step(0.0, 1e6) {
        ERROR => assert!(f.journal.has(ERROR, "fmi2DoStep"), "refused without a reason"),
        OK => assert_outputs_finite(&f, "fmi2OK after 1e6 s of an unstable vehicle"),
        s => panic!("status {s}"),
    }
}

/// A step so large that `h ‖A‖` overflows must not hang the host: it is
/// refused, or done in bounded time.
/// Found by the fault tests (fixed in 046b102: the halving count overflowed).
#[test]
fn a_step_of_the_largest_double_returns() {
    let f = fmu();
    assert_eq!(f.initialize(), OK);
    let (tx, rx) = std::sync::mpsc::channel();
    let c = f.c as usize;
    std::thread::spawn(move || {
        let status = TwoAxleRailVehicle::fmi2DoStep(c as fmi_sys::fmi2::fmi2Component, 0.0, f64::MAX, 1);
        let _ = tx.send(status);
    });
    match rx.recv_timeout(std::time::Duration::from_secs(20)) {
        Ok(ERROR) => {}
        Ok(OK) => assert_outputs_finite(&f, "fmi2OK after a step of f64::MAX"),
        Ok(s) => panic!("status {s}"),
        Err(_) => {
            // The instance is in use by the stuck thread: leak it rather than free it under it.
            std::mem::forget(f);
            panic!("fmi2DoStep(0, f64::MAX) did not return within 20 s");
        }
    }
}


/// Every in-range parameter value must give a usable vehicle or a refusal,
/// never a panic (fmi2Fatal). Found by the fuzz target `deserialize_state`
/// (fixed in 046b102: subnormal or huge masses failed the Cholesky factorisation).
#[test]
fn in_range_masses_do_not_make_the_instance_unusable() {
    let mut fatal = Vec::new();
    let cases: [&[(&str, f64)]; 3] = [
        // Subnormal masses and inertias, as the fuzzer had them.
        &[("mw", 4.41e-321), ("Iw", 8.087e-320), ("mv", 8.087e-320), ("Iv", 1.1e-75)],
        &[("mw", 5e-324), ("Iw", 5e-324), ("mv", 5e-324), ("Iv", 5e-324)],
        &[("mw", 1e300), ("Iw", 1e300), ("mv", 1e300), ("Iv", 1e300), ("lx", 1e300)],
    ];
    for case in cases {
        let f = fmu();
        let names: Vec<&str> = case.iter().map(|c| c.0).collect();
        let values: Vec<f64> = case.iter().map(|c| c.1).collect();
        let status = f.set_real(&names, &values);
        if status == fmi_sys::fmi2::fmi2Status_fmi2Fatal {
            fatal.push(format!("{case:?}"));
        } else {
            assert!(status == OK || status == ERROR, "{case:?}: status {status}");
        }
    }
    assert!(fatal.is_empty(), "fmi2SetReal returned fmi2Fatal (a panic in the model) for {fatal:?}");
}

/// A finite but astronomical track offset overflows the quadratic wear
/// number: the set is refused with the input named, and nothing changes.
/// Found by the fuzz target `call_sequence` (known bug KB1,
/// `fuzz/regressions/call_sequence/kb1-astronomical-input`: `track1.y =
/// -6.4e290` m gave fmi2OK and `Tgamma = inf`).
#[test]
fn an_astronomical_input_is_refused_and_changes_nothing() {
    for value in [-6.4e290, 1e200, f64::MAX] {
        let f = fmu();
        assert_eq!(f.initialize(), OK);
        let before = f.get(&outputs()).expect("outputs readable");
        assert_eq!(f.set_real(&["track1.y"], &[value]), ERROR, "track1.y = {value:e} accepted");
        assert!(f.journal.has(ERROR, "track1.y"), "refused without naming the input: {:?}", f.journal.take());
        assert_eq!(f.get(&outputs()).expect("outputs readable in the error state"), before, "a refused set changed the outputs");
        assert_eq!(f.real("track1.y"), 0.0, "a refused set changed the input");
    }
}

/// A large offset whose outputs are still representable is a valid input
/// of the linear model (1e100 m: Tγ ~ 1e206 N), and stepping it stays finite.
#[test]
fn a_large_but_representable_input_is_accepted() {
    let f = fmu();
    assert_eq!(f.initialize(), OK);
    assert_eq!(f.set_real(&["track1.y", "track2.y"], &[1e100, 1e100]), OK);
    assert_outputs_finite(&f, "after track.y = 1e100");
    assert_eq!(f.step(0.0, 1e-3), OK);
    assert_outputs_finite(&f, "one step after track.y = 1e100");
}

/// An unstable vehicle stepped on grows until its outputs cannot be
/// represented: every step that succeeds has finite outputs, and the one
/// that would overflow them is refused with the state left as it was.
/// Found by the fuzz target `deserialize_state` in CI (a restored state whose
/// next step overflowed `Tgamma` to -inf with fmi2OK).
#[test]
fn an_unstable_vehicle_stops_before_its_outputs_overflow() {
    let f = fmu();
    assert_eq!(f.set_real(&["V"], &[60.0]), OK);
    assert_eq!(f.initialize(), WARNING, "expected unstable at 60 m/s");
    assert_eq!(f.set_real(&["track1.y", "track2.y"], &[1e-3, 1e-3]), OK);
    let h = 5.0;
    for k in 0..2000 {
        let before = f.get(&outputs()).expect("outputs readable");
        let t = f.time();
        match f.step(t, h) {
            OK => assert_outputs_finite(&f, &format!("step {k} of an unstable vehicle")),
            ERROR => {
                assert!(k > 0, "the first step from rest was refused");
                assert!(f.journal.has(ERROR, "fmi2DoStep"), "refused without a reason");
                assert_eq!(f.get(&outputs()).expect("outputs readable in the error state"), before, "a refused step changed the outputs");
                return;
            }
            s => panic!("status {s}"),
        }
    }
    panic!("2000 steps of {h} s of an unstable vehicle never overflowed");
}

/// An in-range but extreme parameter value puts the vehicle's modes tens of
/// decades apart. Before balancing, the QR iteration for the eigenvalues did
/// not converge at `fmi2ExitInitializationMode` (a panic, so fmi2Fatal),
/// found by the fuzz target `call_sequence` (`E = 1.77e161` Pa,
/// `fuzz/regressions/call_sequence/schur-without-convergence-at-extreme-E`).
/// Now each value is refused with its name, or the instance initialises and
/// reports its stability and critical speed (or names why not).
#[test]
fn extreme_in_range_parameters_give_a_stability_or_a_reason() {
    let cases: [(&str, f64); 8] =
        [("E", 1.7662796727387424e161), ("E", 1e300), ("E", 1e6), ("ksy", 9.9e29), ("csy", 1e250), ("bsy", 9.9e29), ("mw", 1.0), ("V", 0.1)];
    for (name, value) in cases {
        let f = fmu();
        match f.set_real(&[name], &[value]) {
            ERROR => {
                assert!(f.journal.has(ERROR, name) && f.journal.has(ERROR, "no usable model"), "{name} = {value:e} refused without its name and reason: {:?}", f.journal.take());
                continue;
            }
            OK => {}
            s => panic!("{name} = {value:e}: fmi2SetReal returned {s}"),
        }
        let status = f.initialize();
        assert!(status == OK || status == WARNING, "{name} = {value:e}: fmi2ExitInitializationMode returned {status}: {:?}", f.journal.take());
        for calculated in ["maxRealEigenvalue", "criticalSpeed"] {
            match f.get(&[vr(calculated)]) {
                Ok(v) => assert!(!v[0].is_nan(), "{name} = {value:e}: {calculated} is NaN"),
                Err(ERROR) => assert!(f.journal.has(ERROR, "cannot be computed"), "{name} = {value:e}: {calculated} refused without a reason"),
                Err(s) => panic!("{name} = {value:e}: fmi2GetReal({calculated}) returned {s}"),
            }
        }
    }
}

/// `criticalSpeed` is finite and reads right in `V < criticalSpeed`: a
/// vehicle stable throughout the search (a small conicity, λ = 0.03, stable
/// past 150 m/s in the Python reference model too) reads the search's
/// ceiling, 150 m/s, not 0 ("unstable at every speed"); the default vehicle
/// its crossing, 51.07 m/s.
#[test]
fn critical_speed_without_a_crossing_is_the_search_ceiling() {
    let f = fmu();
    assert_eq!(f.set_real(&["lambda"], &[0.03]), OK, "{:?}", f.journal.take());
    assert_eq!(f.initialize(), OK, "stable at 31 m/s: {:?}", f.journal.take());
    assert_eq!(f.real("criticalSpeed"), railvehicle::stability::SEARCH_MAX_SPEED);
    assert_eq!(f.real("criticalSpeed"), 150.0);
    let f = fmu();
    assert_eq!(f.initialize(), OK);
    let vc = f.real("criticalSpeed");
    assert!((vc - 51.07).abs() < 0.01, "default vehicle: {vc}");
}
