//! Parameter validation: every refused value names the parameter, its value
//! and the allowed range, and leaves the parameters unchanged; the
//! simulator's own argument checks.

mod common;

use common::*;
use railvehicle::params::SetByNameError;
use railvehicle::{Inputs, Param, ParameterError, Parameters, Range, Simulator, SimulatorState, StepError};

/// Whether `msg` contains `word` delimited by non-identifier characters.
fn has_word(msg: &str, word: &str) -> bool {
    msg.match_indices(word).any(|(i, _)| {
        let before = msg[..i].chars().next_back();
        let after = msg[i + word.len()..].chars().next();
        let ident = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
        !ident(before) && !ident(after)
    })
}

/// Sets `p = value` on the default parameters, expects a refusal with range
/// `range`, a message naming the parameter, value and range, and no change.
fn refused(p: Param, value: f64, range: Range) -> ParameterError {
    let mut params = Parameters::default();
    let before = params.clone();
    let err = params.set(p, value).expect_err(&format!("{p} = {value} must be refused"));
    assert_eq!(params, before, "a refused {p} = {value} must leave the parameters unchanged");
    assert_eq!(err.param, p);
    assert!(err.value.to_bits() == value.to_bits() || (value.is_nan() && err.value.is_nan()), "{p}: the error carries the value");
    assert_eq!(err.range, range, "{p}: allowed range");
    assert_eq!(err.range, p.info().range);
    let msg = err.to_string();
    assert!(has_word(&msg, p.name()), "'{msg}' must name the parameter {}", p.name());
    assert!(msg.contains(&format!("{value}")), "'{msg}' must show the value {value}");
    assert!(msg.contains(&range.to_string()), "'{msg}' must state the allowed range '{range}'");
    // The builder and the by-name setter refuse it the same way.
    assert_eq!(Parameters::default().with(p, value).unwrap_err().to_string(), msg);
    let mut by_name = Parameters::default();
    match by_name.set_by_name(p.name(), value) {
        Err(SetByNameError::OutOfRange(e)) => assert_eq!(e.to_string(), msg),
        other => panic!("set_by_name({}, {value}) gave {other:?}", p.name()),
    }
    assert_eq!(by_name, before);
    err
}

fn accepted(p: Param, value: f64) {
    let mut params = Parameters::default();
    params.set(p, value).unwrap_or_else(|e| panic!("{p} = {value} must be accepted: {e}"));
    assert!(params.get(p).to_bits() == value.to_bits(), "{p} reads back");
}

fn check_class(params: &[Param], bad: &[f64], good: &[f64], range: Range) {
    for &p in params {
        for &v in bad {
            refused(p, v, range);
        }
        for &v in good {
            accepted(p, v);
        }
    }
}

/// The range texts state the bounds, all inclusive as FMI 2.0 reads min and max.
#[test]
fn range_texts_state_the_bounds() {
    let least = Range::AtLeast(1e-3).to_string();
    assert!(least.contains("0.001 <="), "{least}");
    assert!(Range::NonNegative.to_string().contains("0 <="));
    assert!(Range::NonNegativeOrInfinite.to_string().contains("1e30"));
    let nu = Range::Closed(0.0, 0.5).to_string();
    assert!(nu.contains("0.0 <=") && nu.contains("<= 0.5"), "{nu}");
    let ly = Range::Integer(1, 6).to_string();
    assert!(ly.contains('1') && ly.contains('6') && ly.contains("integer"), "{ly}");
}

/// A quantity that must be positive accepts its smallest value `lo` and refuses
/// the next double below it, 0 and negatives.
fn check_at_least(params: &[Param], lo: f64, good: &[f64]) {
    let below = f64::from_bits(lo.to_bits() - 1);
    check_class(params, &[below, 0.0, -1.0], &[&[lo][..], good].concat(), Range::AtLeast(lo));
}

/// Masses must be positive: at least 1 kg (0 makes the mass matrix singular).
#[test]
fn masses_below_one_kilogram_are_refused() {
    check_at_least(&[Param::Mw, Param::Mv], 1.0, &[1.25e3]);
}

/// Yaw inertias: at least 1 kg.m2.
#[test]
fn inertias_below_one_are_refused() {
    check_at_least(&[Param::Iw, Param::Iv], 1.0, &[5.58e5]);
}

/// Lengths lx, lwx, lwy, r0, carbodyHalfLength: at least 1 mm.
#[test]
fn lengths_below_a_millimetre_are_refused() {
    check_at_least(&[Param::Lx, Param::Lwx, Param::Lwy, Param::R0, Param::CarbodyHalfLength], 1e-3, &[0.45, 4.5]);
}

/// The speed: at least 0.1 m/s (the creep terms divide by V).
#[test]
fn speeds_below_a_tenth_are_refused() {
    check_at_least(&[Param::V], 0.1, &[1.0, 150.0]);
}

/// Young's modulus at least 1e6 Pa and the normal force at least 1 N (the contact patch).
#[test]
fn contact_patch_data_below_their_minimum_are_refused() {
    check_at_least(&[Param::E], 1e6, &[2e11]);
    check_at_least(&[Param::N], 1.0, &[7.971e4]);
}

/// Damping must not be negative (zero is allowed: no damper).
#[test]
fn negative_damping_is_refused() {
    check_class(&[Param::Csy, Param::Csx], &[-1.0, -1.51e4], &[0.0, 1.51e4], Range::NonNegative);
}

/// Inertance must not be negative: bsyp (finite) and bsy (+∞ allowed, rigid).
#[test]
fn negative_inertance_is_refused() {
    check_class(&[Param::Bsyp], &[-1.0, -1e3], &[0.0, 1e3], Range::NonNegative);
    check_class(&[Param::Bsy], &[-1.0, -1e3], &[0.0, 1e3, f64::INFINITY], Range::NonNegativeOrInfinite);
}

/// Stiffness must not be negative: Ky, Kx (finite) and ksy, ksx (+∞ allowed).
#[test]
fn negative_stiffness_is_refused() {
    check_class(&[Param::Ky, Param::Kx], &[-1.0, -1e6], &[0.0, 1e6], Range::NonNegative);
    check_class(&[Param::Ksy, Param::Ksx], &[-1.0, -1e6], &[0.0, 1e6, f64::INFINITY], Range::NonNegativeOrInfinite);
}

/// The creep factor must not be negative (0 = no creep, 0.5 = half creep).
#[test]
fn negative_creep_factor_is_refused() {
    check_class(&[Param::CreepFactor], &[-0.5, -1e-9], &[0.0, 0.5, 1.0, 2.0], Range::NonNegative);
}

/// Conicity, cone angle, Kalker coefficients and g must not be negative; Ac may have either sign.
#[test]
fn negative_contact_coefficients_are_refused() {
    check_class(&[Param::Lambda, Param::Lambda0, Param::C11, Param::C22, Param::C23, Param::G], &[-0.1], &[0.0, 0.2], Range::NonNegative);
    check_class(&[Param::Ac], &[f64::INFINITY, f64::NEG_INFINITY], &[-50.7, 0.0, 50.7], Range::Finite);
}

/// Poisson's ratio is in [0, 0.5], both ends included (0.5: incompressible, the
/// Hertz patch needs only 1 - nu^2 > 0).
#[test]
fn poissons_ratio_outside_0_to_half_is_refused() {
    let range = Range::Closed(0.0, 0.5);
    let e = refused(Param::Nu, f64::from_bits(0.5f64.to_bits() + 1), range);
    assert!(e.to_string().contains("0.5"));
    refused(Param::Nu, -1e-300, range);
    refused(Param::Nu, 0.7, range);
    accepted(Param::Nu, 0.0);
    accepted(Param::Nu, 0.5);
}

/// Layouts are integers in range: lateral 0, 7, 1.5 and longitudinal 0, 3, 1.5 are refused.
#[test]
fn layout_out_of_range_is_refused() {
    for v in [0.0, 7.0, 1.5, -1.0] {
        refused(Param::LateralLayout, v, Range::Integer(1, 6));
    }
    for v in [0.0, 3.0, 1.5] {
        refused(Param::LongitudinalLayout, v, Range::Integer(1, 2));
    }
    for i in 1..=6 {
        let mut p = Parameters::default();
        p.set(Param::LateralLayout, i as f64).unwrap();
        assert_eq!(p.lateral_layout().index(), i);
    }
    for i in 1..=2 {
        let mut p = Parameters::default();
        p.set(Param::LongitudinalLayout, i as f64).unwrap();
        assert_eq!(p.longitudinal_layout().index(), i);
    }
}

/// NaN is refused for every parameter, with the parameter's name and range.
#[test]
fn nan_is_refused_everywhere() {
    for p in Param::ALL {
        let e = refused(p, f64::NAN, p.info().range);
        assert!(e.to_string().contains("NaN"));
    }
}

/// +∞ is accepted only for the series elements ksy, bsy, ksx (rigid); −∞ is refused everywhere.
#[test]
fn infinity_only_for_series_elements() {
    let rigid = [Param::Ksy, Param::Bsy, Param::Ksx];
    for p in Param::ALL {
        if rigid.contains(&p) {
            accepted(p, f64::INFINITY);
            assert!(p.info().range.allows_infinity());
        } else {
            refused(p, f64::INFINITY, p.info().range);
            assert!(!p.info().range.allows_infinity());
        }
        refused(p, f64::NEG_INFINITY, p.info().range);
    }
}

/// A refused set leaves every parameter unchanged, even after earlier accepted changes.
#[test]
fn refused_set_leaves_parameters_unchanged() {
    let mut p = with(params(Ly6, Lx2), &[(Param::Kx, 2e6), (Param::V, 25.0)]);
    let before = p.clone();
    for (k, v) in [(Param::Mw, 0.0), (Param::Nu, 0.7), (Param::LateralLayout, 7.0), (Param::Csy, f64::NAN), (Param::Ksy, -1.0), (Param::V, f64::INFINITY)] {
        assert!(p.set(k, v).is_err());
        assert_eq!(p, before, "after refusing {k} = {v}");
    }
    assert_eq!(p.lateral_layout(), Ly6);
    assert_eq!(p.get(Param::Kx), 2e6);
}

/// Names round-trip, are unique, and an unknown name is refused with the list of known ones.
#[test]
fn parameter_names_and_unknown_names() {
    let mut names: Vec<&str> = Param::ALL.iter().map(|p| p.name()).collect();
    for p in Param::ALL {
        assert_eq!(Param::from_name(p.name()), Some(p));
        assert!(p.info().range.contains(p.info().default), "{p}'s default is in its range");
    }
    names.sort();
    names.dedup();
    assert_eq!(names.len(), Param::ALL.len(), "names are unique");
    let mut p = Parameters::default();
    let e = p.set_by_name("kappa", 1.0).unwrap_err();
    assert_eq!(e, SetByNameError::Unknown("kappa".into()));
    let msg = e.to_string();
    assert!(msg.contains("kappa") && msg.contains("csy") && msg.contains("creepFactor"), "{msg}");
    assert_eq!(p, Parameters::default());
    p.set_by_name("csy", 2e4).unwrap();
    assert_eq!(p.get(Param::Csy), 2e4);
}

/// The simulator refuses a non-positive or non-finite step and non-finite inputs, naming them, and changes nothing.
#[test]
fn simulator_refuses_bad_steps_and_inputs() {
    let p = params(Ly6, Lx2);
    let mut sim = Simulator::new(&p);
    start_at(&mut sim, Hand::new(&p).initial_state());
    let before = sim.state().clone();
    let u = Inputs::default();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = sim.step(h, &u, None).unwrap_err();
        assert!(matches!(e, StepError::StepSize(_)));
        assert!(e.to_string().contains(&format!("{h}")), "{e}");
        assert_eq!(sim.state(), &before);
    }
    let mut bad = [0.0; 6];
    bad[4] = f64::NAN;
    let e = sim.step(1e-3, &Inputs::from_array(bad), None).unwrap_err();
    assert_eq!(e.to_string().contains("curvature2"), true, "{e}");
    assert!(matches!(e, StepError::Input { index: 4, slope: false, .. }));
    bad[4] = 0.0;
    bad[0] = f64::INFINITY;
    let e = sim.step(1e-3, &u, Some(&Inputs::from_array(bad))).unwrap_err();
    assert!(matches!(e, StepError::Input { index: 0, slope: true, .. }), "{e:?}");
    assert!(e.to_string().contains("yt1") && e.to_string().contains("slope"), "{e}");
    assert_eq!(sim.state(), &before);
}

/// Simulator::restore refuses a state of the wrong size or with non-finite entries, and keeps the old one.
#[test]
fn simulator_refuses_bad_states() {
    let p = params(Ly5, Lx1);
    let mut sim = Simulator::new(&p);
    let before = sim.state().clone();
    let n = sim.vehicle().n_states();
    assert!(sim.restore(SimulatorState { x: vec![0.0; n + 1], time: 0.0, ay_squared_integral: 0.0 }).is_err());
    let mut x = vec![0.0; n];
    x[3] = f64::NAN;
    assert!(sim.restore(SimulatorState { x, time: 0.0, ay_squared_integral: 0.0 }).is_err());
    assert!(sim.restore(SimulatorState { x: vec![0.0; n], time: f64::INFINITY, ay_squared_integral: 0.0 }).is_err());
    assert!(sim.restore(SimulatorState { x: vec![0.0; n], time: 0.0, ay_squared_integral: -1.0 }).is_err());
    assert_eq!(sim.state(), &before);
}

/// A step of more than 2^100 of the vehicle's fastest time scale is refused at
/// once, naming h and the ratio, with nothing changed. For the default vehicle
/// (balanced ‖F‖₁ ≈ 852 /s) the bound is near 1.5e27 s: 1e27 s is taken.
#[test]
fn steps_beyond_the_exact_discretisations_span_are_refused() {
    let mut sim = Simulator::new(&params(Ly6, Lx2));
    let before = sim.state().clone();
    let u = Inputs::default();
    let e = sim.step(1e30, &u, None).unwrap_err();
    match e {
        StepError::TooLong(railvehicle::stepping::StepTooLong { h, scale }) => {
            assert_eq!(h, 1e30);
            assert!(scale.is_finite() && scale > 2f64.powi(100), "{scale:e}");
        }
        other => panic!("expected TooLong, got {other:?}"),
    }
    let text = e.to_string();
    assert!(text.contains("h = 1e30 s") && text.contains("2^100") && text.contains("take shorter steps"), "{text}");
    assert_eq!(sim.state(), &before);
    if let Err(e) = sim.step(1e27, &u, None) {
        panic!("{e}")
    }
    assert_eq!(sim.state().time, 1e27);
}
