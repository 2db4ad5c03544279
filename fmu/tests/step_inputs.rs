//! How a step uses its inputs (issue 12, item 7): the derivatives of
//! `fmi2SetRealInputDerivatives` apply to the next step only, the inputs
//! after an FOH step are its interpolated end values, and the FMU's own
//! rear-input delay finds the right segment of its history. Each is checked
//! against an independent run that gives the same signal explicitly.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

mod faults_support;

use faults_support::*;
use TwoAxleRailVehicle as ffi;

const H: f64 = 0.01;

impl Fmu {
    fn slopes(&self, names: &[&str], values: &[f64]) {
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        let orders = vec![1; names.len()];
        // SAFETY: the three arrays hold names.len() elements.
        let s = unsafe { ffi::fmi2SetRealInputDerivatives(self.c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), values.as_ptr()) };
        assert_eq!(s, OK, "{:?}", self.journal.take());
    }

    fn motion(&self) -> Vec<f64> {
        let names = ["wheelset1.y", "wheelset1.yaw", "wheelset2.y", "wheelset2.yaw", "carbody.y", "carbody.yaw", "carbody.vy", "wheelset2.vy"];
        names.iter().map(|n| self.real(n)).collect()
    }
}

fn started() -> Fmu {
    let f = fmu();
    assert_eq!(f.initialize(), OK);
    f
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0_f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

/// After an FOH step the next step without new derivatives holds the inputs
/// (ZOH): it equals a run that sets the derivatives to 0, and differs from
/// one that repeats them.
#[test]
fn input_derivatives_apply_to_the_next_step_only() {
    let run = |second_slope: Option<f64>| {
        let f = started();
        assert_eq!(f.set_real(&["track1.y"], &[0.0]), OK);
        f.slopes(&["track1.y"], &[0.1]);
        assert_eq!(f.step(0.0, H), OK);
        if let Some(s) = second_slope {
            f.slopes(&["track1.y"], &[s]);
        }
        assert_eq!(f.step(H, H), OK);
        f.motion()
    };
    let (held, zero, repeated) = (run(None), run(Some(0.0)), run(Some(0.1)));
    assert!(max_rel(&held, &zero) < 1e-12, "{held:?} vs {zero:?}");
    assert!(max_rel(&held, &repeated) > 1e-3, "the repeated slope changes the second step: {held:?} vs {repeated:?}");
}

/// After an FOH step the inputs are `u + h·s`, read back and used by the next
/// (ZOH) step exactly as if the master had set them.
#[test]
fn an_foh_step_leaves_the_inputs_at_their_end_values() {
    let (u, s) = (1e-3, 0.1);
    let end = u + H * s;
    let run = |explicit: Option<f64>| {
        let f = started();
        assert_eq!(f.set_real(&["track1.y"], &[u]), OK);
        f.slopes(&["track1.y"], &[s]);
        assert_eq!(f.step(0.0, H), OK);
        assert_eq!(f.real("track1.y"), end, "the input after the step is its end value");
        if let Some(v) = explicit {
            assert_eq!(f.set_real(&["track1.y"], &[v]), OK);
        }
        assert_eq!(f.step(H, H), OK);
        f.motion()
    };
    let (extrapolated, explicit, start_value) = (run(None), run(Some(end)), run(Some(u)));
    assert_eq!(extrapolated, explicit);
    assert!(max_rel(&extrapolated, &start_value) > 1e-3, "the end value matters: {extrapolated:?} vs {start_value:?}");
}

/// The step of the delay test: `Td = 9/31 s` is 41.5 of them.
const HD: f64 = 0.007;

/// The front curvature: 0, a ramp from `t = 10 HD` to `30 HD`, then held.
fn kappa(t: f64) -> f64 {
    let (a, b) = (10.0 * HD, 30.0 * HD);
    1e-3 * ((t - a) / (b - a)).clamp(0.0, 1.0)
}

/// `delayRearInputs = true` with a delay `Td = 9/31 s` that is no multiple of
/// the step: each step is split where the delayed ramp's segments change,
/// and each sub-step takes the segment in force there. The reference gives
/// `track2.*` itself and steps exactly to the delayed kinks.
#[test]
fn the_fmus_delay_line_takes_the_right_segment() {
    let f = started();
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_boolean("delayRearInputs", true), OK);
    assert_eq!(f.initialize(), OK);
    let td = f.real("Td");
    assert!((td / HD).fract() > 0.1, "Td = {td} is not a multiple of h");
    let reference = started();
    let n = 120;
    let grid: Vec<f64> = (0..=n).map(|k| k as f64 * HD).collect();
    let mut times: Vec<f64> = grid.iter().copied().chain([10.0 * HD + td, 30.0 * HD + td]).collect();
    times.sort_by(f64::total_cmp);
    let (mut delayed, mut explicit) = (Vec::new(), Vec::new());
    for k in 0..n {
        let (t0, t1) = (grid[k], grid[k + 1]);
        assert_eq!(f.set_real(&["track1.curvature"], &[kappa(t0)]), OK);
        f.slopes(&["track1.curvature"], &[(kappa(t1) - kappa(t0)) / HD]);
        assert_eq!(f.step(t0, HD), OK, "{:?}", f.journal.take());
        delayed.push(f.motion());
    }
    for w in times.windows(2) {
        let (s0, s1) = (w[0], w[1]);
        let h = s1 - s0;
        assert_eq!(reference.set_real(&["track1.curvature", "track2.curvature"], &[kappa(s0), kappa(s0 - td)]), OK);
        reference.slopes(&["track1.curvature", "track2.curvature"], &[(kappa(s1) - kappa(s0)) / h, (kappa(s1 - td) - kappa(s0 - td)) / h]);
        assert_eq!(reference.step(s0, h), OK, "{:?}", reference.journal.take());
        if grid.iter().any(|&g| g == s1) {
            explicit.push(reference.motion());
        }
    }
    assert_eq!(delayed.len(), explicit.len());
    let (a, b): (Vec<f64>, Vec<f64>) = (delayed.concat(), explicit.concat());
    assert!(max_rel(&a, &b) < 1e-9, "delayed by the FMU vs given: {}", max_rel(&a, &b));
    assert!(delayed[n - 1][2].abs() > 1e-6, "the rear wheelset felt the curve");
}
