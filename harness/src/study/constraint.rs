//! The stability constraint of a study: a vehicle optimised at one speed must
//! also run at every other speed of its service, with its least damped mode
//! damped at least `min_damping` (issue 13: the paper's Ly6/Lx2 optima are
//! stable at 31 m/s but unstable near 6 m/s).
//!
//! The speeds are a grid from `from` to `to` (both included) at most `step`
//! apart; the constraint is imposed as a penalty ranked by the damping ratio
//! missing (`search::PENALTY`), so a search that starts infeasible (5 % from
//! 5 m/s is, for the default vehicle) first finds a feasible vehicle.

use std::fmt;

use railvehicle::stability::eigenvalues;
use railvehicle::{Param, Parameters, Vehicle};

/// Eigenvalues this close to 0 [1/s] are the neutral states of a network
/// (a rigid series element's internal node): no mode, no damping ratio.
const NEUTRAL_EIGENVALUE: f64 = 1e-9;

/// Speed grid spacing [m/s] when none is given.
pub const DEFAULT_SPEED_STEP: f64 = 0.5;

/// Stable from `from` to `to` [m/s] with every mode's damping ratio ≥ `min_damping`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabilityConstraint {
    pub from: f64,
    pub to: f64,
    pub step: f64,
    pub min_damping: f64,
}

/// A constraint that cannot be imposed as given.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstraintError(pub String);

impl fmt::Display for ConstraintError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConstraintError {}

/// The least damped mode over the speed grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampingMargin {
    /// The smallest damping ratio found (negative: unstable).
    pub damping: f64,
    /// The speed [m/s] at which it occurs.
    pub speed: f64,
}

impl StabilityConstraint {
    /// Checks the range and the limit: `0 < from ≤ to`, finite, `0 < step`,
    /// `0 ≤ min_damping < 1`.
    pub fn new(from: f64, to: f64, step: f64, min_damping: f64) -> Result<Self, ConstraintError> {
        if !(from.is_finite() && to.is_finite() && from > 0.0 && from <= to) {
            return Err(ConstraintError(format!("speed range {from}:{to}: allowed is FROM:TO with 0 < FROM <= TO, finite [m/s]")));
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(ConstraintError(format!("speed step {step}: allowed is a finite step > 0 [m/s]")));
        }
        if !(0.0..1.0).contains(&min_damping) {
            return Err(ConstraintError(format!("minimum damping ratio {min_damping}: allowed is 0 <= ratio < 1 (0.05 = 5 %)")));
        }
        Ok(StabilityConstraint { from, to, step, min_damping })
    }

    /// The grid speeds: `from`, `to` and evenly between them, at most `step` apart.
    pub fn speeds(&self) -> Vec<f64> {
        let n = ((self.to - self.from) / self.step).ceil().max(0.0) as usize;
        if n == 0 {
            return vec![self.from];
        }
        (0..=n).map(|i| self.from + (self.to - self.from) * i as f64 / n as f64).collect()
    }

    /// The least damped mode of `p` over the grid; `None` if an eigenvalue
    /// problem has no solution (counted as infeasible).
    pub fn margin(&self, p: &Parameters) -> Option<DampingMargin> {
        let mut worst = DampingMargin { damping: f64::INFINITY, speed: self.from };
        for v in self.speeds() {
            let d = least_damping_ratio(&p.clone().with(Param::V, v).ok()?)?;
            if d < worst.damping {
                worst = DampingMargin { damping: d, speed: v };
            }
        }
        Some(worst)
    }

    /// Whether `p` meets the constraint.
    pub fn holds(&self, p: &Parameters) -> bool {
        self.margin(p).is_some_and(|m| m.damping >= self.min_damping)
    }

    /// Whether the constraint is active at an optimum: its least damping
    /// ratio sits on the limit (within `tolerance` in damping ratio).
    pub fn binds(&self, p: &Parameters, tolerance: f64) -> bool {
        self.margin(p).is_some_and(|m| m.damping - self.min_damping <= tolerance)
    }
}

/// The smallest damping ratio `ζ = −Re λ / |λ|` of the vehicle's modes
/// (1 for a decaying real eigenvalue, negative for a growing one).
pub fn least_damping_ratio(p: &Parameters) -> Option<f64> {
    let lambdas = eigenvalues(&Vehicle::new(p)).ok()?;
    Some(
        lambdas
            .iter()
            .filter(|l| l.norm() > NEUTRAL_EIGENVALUE)
            .map(|l| -l.re / l.norm())
            .fold(f64::INFINITY, f64::min),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_includes_both_ends_and_keeps_within_the_step() {
        let c = StabilityConstraint::new(5.0, 45.0, 0.7, 0.05).unwrap();
        let s = c.speeds();
        assert_eq!((s[0], *s.last().unwrap()), (5.0, 45.0));
        assert!(s.windows(2).all(|w| w[1] - w[0] <= 0.7 + 1e-12));
        assert_eq!(StabilityConstraint::new(31.0, 31.0, 1.0, 0.0).unwrap().speeds(), vec![31.0]);
    }

    #[test]
    fn bad_ranges_and_limits_are_refused_by_name() {
        assert!(StabilityConstraint::new(45.0, 5.0, 0.5, 0.05).unwrap_err().0.contains("speed range"));
        assert!(StabilityConstraint::new(0.0, 5.0, 0.5, 0.05).is_err());
        assert!(StabilityConstraint::new(5.0, f64::INFINITY, 0.5, 0.05).is_err());
        assert!(StabilityConstraint::new(5.0, 45.0, 0.0, 0.05).unwrap_err().0.contains("step"));
        assert!(StabilityConstraint::new(5.0, 45.0, 0.5, 1.0).unwrap_err().0.contains("damping"));
        assert!(StabilityConstraint::new(5.0, 45.0, 0.5, -0.01).is_err());
    }

    #[test]
    fn the_default_vehicle_loses_stability_at_its_critical_speed() {
        // The default vehicle's first crossing is at 51.07 m/s (issue 13).
        let p = Parameters::default();
        let below = StabilityConstraint::new(40.0, 50.5, 0.5, 0.0).unwrap();
        let across = StabilityConstraint::new(40.0, 52.0, 0.5, 0.0).unwrap();
        assert!(below.holds(&p));
        let m = across.margin(&p).unwrap();
        assert!(m.damping < 0.0 && m.speed > 51.0, "{m:?}");
        assert!(!across.holds(&p));
    }
}
