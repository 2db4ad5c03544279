//! Whether a run's vehicle is stable at its speed, and its critical speed:
//! computed with the model crate from the parameters the run set, for every
//! run summary and the one warning railsim prints about an unstable vehicle.

use serde_json::{json, Value as Json};

use railvehicle::stability::{critical_speed, max_real_eigenvalue, CriticalSpeed, INSTABILITY_THRESHOLD, SEARCH_MAX_SPEED};
use railvehicle::{Param, Parameters, Vehicle};

use crate::run::Value;

/// The stability of one vehicle at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    pub speed: f64,
    pub max_real_eigenvalue: f64,
    pub critical_speed: CriticalSpeed,
}

impl Verdict {
    pub fn of(params: &Parameters) -> Result<Verdict, String> {
        let vehicle = Vehicle::try_new(params).map_err(|e| e.to_string())?;
        Ok(Verdict {
            speed: params.speed(),
            max_real_eigenvalue: max_real_eigenvalue(&vehicle).map_err(|e| e.to_string())?,
            critical_speed: critical_speed(params).map_err(|e| e.to_string())?,
        })
    }

    /// The vehicle of a run of the vehicle FMU: Table 1 with the run's settings
    /// (`V` and every vehicle parameter; the FMU's own switches such as
    /// `delayRearInputs` do not change the vehicle).
    pub fn of_settings(settings: &[(String, Value)]) -> Result<Verdict, String> {
        let mut p = Parameters::default();
        for (name, v) in settings {
            if let (Some(param), Value::Number(x)) = (Param::from_name(name), v) {
                p.set(param, *x).map_err(|e| e.to_string())?;
            }
        }
        Verdict::of(&p)
    }

    pub fn is_stable(&self) -> bool {
        self.max_real_eigenvalue <= INSTABILITY_THRESHOLD
    }

    /// `stable`, `maxRealEigenvalue` [1/s], `criticalSpeed` [m/s] (`null`: stable up to 150 m/s).
    pub fn insert_into(&self, summary: &mut Json) {
        if let Some(m) = summary.as_object_mut() {
            m.insert("stable".into(), json!(self.is_stable()));
            m.insert("maxRealEigenvalue".into(), json!(self.max_real_eigenvalue));
            let vc = self.critical_speed.value();
            m.insert("criticalSpeed".into(), if vc.is_finite() { json!(vc) } else { Json::Null });
            if !self.is_stable() {
                m.insert("stabilityWarning".into(), json!(self.describe()));
            }
        }
    }

    /// The warning for a run at or above the critical speed, as
    /// [`crate::preflight::above_critical_speed`] words it from an FMU's
    /// `criticalSpeed` and `maxRealEigenvalue`.
    pub fn critical_speed_warning(&self) -> Option<String> {
        crate::preflight::critical_speed_warning(self.speed, self.critical_speed.value(), Some(self.max_real_eigenvalue))
    }

    /// One sentence with readable numbers, e.g. for stderr.
    pub fn describe(&self) -> String {
        let critical = match self.critical_speed {
            CriticalSpeed::At(v) => format!("critical speed {v:.2} m/s"),
            CriticalSpeed::BelowSearch { min_speed } => format!("unstable from {min_speed} m/s on"),
            CriticalSpeed::NoneBelow { .. } => format!("no critical speed up to {SEARCH_MAX_SPEED} m/s"),
        };
        let state = if self.is_stable() { "stable" } else { "unstable" };
        format!("the vehicle is {state} at V = {} m/s (largest real part of an eigenvalue {} 1/s; {critical})", self.speed, readable(self.max_real_eigenvalue))
    }
}

/// Four significant digits, positional where that reads well.
pub fn readable(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || !(1e-3..1e6).contains(&a) {
        format!("{x:.3e}")
    } else {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_readably() {
        assert_eq!(readable(9.003722e-2), "0.09004");
        assert_eq!(readable(-1.5754), "-1.575");
        assert_eq!(readable(1234.5678), "1235");
        assert_eq!(readable(3.2e-9), "3.200e-9");
    }

    /// Ly4 with Table 3's values at 40 m/s is past its critical speed (39.49 m/s).
    #[test]
    fn settings_make_the_vehicle() {
        let n = |x: f64| Value::Number(x);
        let set = [("V".to_string(), n(40.0)), ("lateralLayout".into(), n(4.0)), ("ksy".into(), n(4.28e5)), ("csy".into(), n(4.2e4)), ("bsyp".into(), n(1.13e3)), ("delayRearInputs".into(), Value::Bool(true))];
        let v = Verdict::of_settings(&set).unwrap();
        assert!(!v.is_stable());
        let CriticalSpeed::At(vc) = v.critical_speed else { panic!("{v:?}") };
        assert!((vc - 39.49).abs() < 0.01, "{vc}");
        assert!(v.describe().contains("unstable at V = 40 m/s") && v.describe().contains("critical speed 39.49 m/s"), "{}", v.describe());
        let mut summary = json!({});
        v.insert_into(&mut summary);
        assert_eq!(summary["stable"], json!(false));
        assert_eq!(summary["criticalSpeed"].as_f64(), Some(vc));
        assert!(Verdict::of_settings(&[("ksy".into(), n(-1.0))]).unwrap_err().contains("ksy"));
    }
}
