//! Which parameter bounds an optimum sits on: each end of each free
//! parameter's search range (from `--bounds FILE` or the defaults of
//! [`super::space::Scale::default_for`]) within a small relative distance of
//! the optimal value. `0` (no inerter) and `∞` (a rigid series element) are
//! physical ends, reported as such: they bind only when reached exactly.

use std::fmt;

use railvehicle::Param;

use super::space::{Dimension, Scale};

/// A bound binds when the value is within this fraction of it: the search
/// projects onto the box, so an optimum on a bound is on it to round-off,
/// and one inside its range stays at least a final mesh step (≈ 1e-3 of the
/// log range, several 1e-3 relative) away.
pub const BOUND_TOLERANCE: f64 = 1e-3;

/// Which end of a range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    Min,
    Max,
}

impl End {
    pub fn name(self) -> &'static str {
        match self {
            End::Min => "min",
            End::Max => "max",
        }
    }
}

/// One binding bound of an optimum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BindingBound {
    pub param: Param,
    pub end: End,
    /// The bound's value (`0` or `+∞` for the physical ends).
    pub bound: f64,
    /// `0` of an inerter or `∞` of a series element: a limit of the physics, not of the search.
    pub physical: bool,
}

impl fmt::Display for BindingBound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = super::table::format_value(self.bound);
        let what = match (self.physical, self.bound == 0.0) {
            (true, true) => " (none)",
            (true, false) => " (rigid)",
            _ => "",
        };
        write!(f, "{} {} {v}{what}", self.param, self.end.name())
    }
}

impl BindingBound {
    /// `{"parameter", "end", "bound" ("inf" for rigid: JSON has no infinity), "physical"}`.
    pub fn to_json(&self) -> serde_json::Value {
        let bound = if self.bound.is_infinite() { serde_json::json!("inf") } else { serde_json::json!(self.bound) };
        serde_json::json!({ "parameter": self.param.name(), "end": self.end.name(), "bound": bound, "physical": self.physical })
    }
}

/// The ends of a range: `(end, value, physical)`.
fn ends(scale: Scale) -> [(End, f64, bool); 2] {
    match scale {
        Scale::Log { lo, hi } => [(End::Min, lo, false), (End::Max, hi, false)],
        Scale::ZeroToMax { max, .. } => [(End::Min, 0.0, true), (End::Max, max, false)],
        Scale::MinToRigid { min, .. } => [(End::Min, min, false), (End::Max, f64::INFINITY, true)],
    }
}

/// The bounds of `dims` that `values` (the optimum's, in the same order) sit on.
pub fn binding_bounds(dims: &[Dimension], values: &[(Param, f64)]) -> Vec<BindingBound> {
    let mut out = Vec::new();
    for (d, &(param, v)) in dims.iter().zip(values) {
        debug_assert_eq!(d.param, param);
        for (end, bound, physical) in ends(d.scale) {
            let on = if bound == 0.0 || bound.is_infinite() { v == bound } else { (v - bound).abs() <= BOUND_TOLERANCE * bound };
            if on {
                out.push(BindingBound { param, end, bound, physical });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_bounds_within_the_tolerance_bind() {
        let dims = [
            Dimension { param: Param::Csy, scale: Scale::Log { lo: 2e3, hi: 8e3 } },
            Dimension { param: Param::Ksy, scale: Scale::MinToRigid { min: 1e4, decades: 5.0 } },
            Dimension { param: Param::Bsyp, scale: Scale::ZeroToMax { max: 1e5, decades: 4.0 } },
        ];
        let b = binding_bounds(&dims, &[(Param::Csy, 8e3 * (1.0 - 5e-4)), (Param::Ksy, f64::INFINITY), (Param::Bsyp, 0.0)]);
        let shown: Vec<String> = b.iter().map(|b| b.to_string()).collect();
        assert_eq!(shown, ["csy max 8.00e3", "ksy max inf (rigid)", "bsyp min 0 (none)"]);
        assert!(!b[0].physical && b[1].physical && b[2].physical);
        assert!(binding_bounds(&dims, &[(Param::Csy, 8e3 * (1.0 - 2e-3)), (Param::Ksy, 1e9), (Param::Bsyp, 1.0)]).is_empty());
    }
}
