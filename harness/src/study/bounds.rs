//! Parameter bounds of an optimisation from a JSON file (`railsim optimise
//! --bounds FILE`), replacing the default search ranges:
//!
//! ```json
//! { "csy": { "min": 5e3, "max": 5e4 }, "ksy": { "min": 1e5, "max": "inf" }, "bsyp": { "max": 2e4 } }
//! ```
//!
//! Each key is a free parameter of the optimised layouts. Dampers (`csy`,
//! `csx`) take a finite `min > 0` and `max`; the parallel inerter (`bsyp`)
//! starts at 0 (no inerter; `min`, if given, must be 0) and takes a finite
//! `max`; series elements (`ksy`, `bsy`, `ksx`) take a finite `min > 0` and
//! `max` `"inf"` (rigid) or a finite value. An omitted end keeps the default.

use railvehicle::Param;
use serde_json::Value;

use super::space::{Dimension, Scale};

/// The replaced ranges, one per named parameter.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bounds(pub Vec<Dimension>);

/// The parameters a bounds file may name.
pub const BOUNDABLE: [Param; 6] = [Param::Ksy, Param::Csy, Param::Bsy, Param::Bsyp, Param::Ksx, Param::Csx];

fn names() -> String {
    BOUNDABLE.iter().map(|p| p.name()).collect::<Vec<_>>().join(", ")
}

/// A number, or `"inf"` where `inf_allowed`.
fn end(v: &Value, at: &str, inf_allowed: bool) -> Result<f64, String> {
    match v {
        Value::Number(n) => n.as_f64().filter(|x| x.is_finite()).ok_or_else(|| format!("at {at}: {n} is not a finite number")),
        Value::String(s) if inf_allowed && s.eq_ignore_ascii_case("inf") => Ok(f64::INFINITY),
        other => Err(format!("at {at}: {other} is not allowed; allowed is a number{}", if inf_allowed { " or \"inf\" (rigid)" } else { "" })),
    }
}

impl Bounds {
    /// Parses a bounds file's text; errors name the JSON path and the allowed values.
    pub fn parse(text: &str) -> Result<Bounds, String> {
        let doc: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
        let Value::Object(map) = doc else { return Err("the top level must be an object of parameter names".into()) };
        let mut dims = Vec::new();
        for (key, v) in &map {
            let param = BOUNDABLE
                .iter()
                .copied()
                .find(|p| p.name() == key)
                .ok_or_else(|| format!("at {key}: not an optimisable parameter; allowed are {}", names()))?;
            let Value::Object(range) = v else { return Err(format!("at {key}: must be an object with \"min\" and/or \"max\"")) };
            if let Some(other) = range.keys().find(|k| *k != "min" && *k != "max") {
                return Err(format!("at {key}.{other}: unknown key; allowed are min, max"));
            }
            let default = Scale::default_for(param).expect("every boundable parameter has a default range");
            let get = |k: &str, inf: bool| range.get(k).map(|v| end(v, &format!("{key}.{k}"), inf)).transpose();
            let scale = match default {
                Scale::Log { lo, hi } => {
                    let (lo, hi) = (get("min", false)?.unwrap_or(lo), get("max", false)?.unwrap_or(hi));
                    if !(lo > 0.0 && lo < hi) {
                        return Err(format!("at {key}: min {lo}, max {hi}: allowed is 0 < min < max"));
                    }
                    Scale::Log { lo, hi }
                }
                Scale::ZeroToMax { max, decades } => {
                    if let Some(m) = get("min", false)?.filter(|m| *m != 0.0) {
                        return Err(format!("at {key}.min: {m}: an inerter's range starts at 0 (none); allowed is 0 or no min"));
                    }
                    let max = get("max", false)?.unwrap_or(max);
                    if max <= 0.0 {
                        return Err(format!("at {key}.max: {max}: allowed is a value > 0"));
                    }
                    Scale::ZeroToMax { max, decades }
                }
                Scale::MinToRigid { min, decades } => {
                    let min = get("min", false)?.unwrap_or(min);
                    let max = get("max", true)?.unwrap_or(f64::INFINITY);
                    if !(min > 0.0 && min < max) {
                        return Err(format!("at {key}: min {min}, max {max}: allowed is 0 < min < max (max \"inf\": up to rigid)"));
                    }
                    if max.is_finite() {
                        Scale::Log { lo: min, hi: max }
                    } else {
                        Scale::MinToRigid { min, decades }
                    }
                }
            };
            dims.push(Dimension { param, scale });
        }
        Ok(Bounds(dims))
    }

    /// `dims` with the ranges of the bounded parameters replaced.
    pub fn apply(&self, dims: &[Dimension]) -> Vec<Dimension> {
        dims.iter().map(|d| self.0.iter().find(|b| b.param == d.param).copied().unwrap_or(*d)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_replace_the_defaults_and_keep_the_rigid_end() {
        let b = Bounds::parse(r#"{"csy": {"min": 5e3, "max": 5e4}, "ksy": {"min": 1e5}, "bsy": {"min": 10, "max": 1e4}, "bsyp": {"max": 2e4}}"#).unwrap();
        let find = |p| b.0.iter().find(|d| d.param == p).unwrap().scale;
        assert_eq!(find(Param::Csy), Scale::Log { lo: 5e3, hi: 5e4 });
        assert!(matches!(find(Param::Ksy), Scale::MinToRigid { min, .. } if min == 1e5));
        assert_eq!(find(Param::Ksy).value(1.0), f64::INFINITY);
        assert_eq!(find(Param::Bsy), Scale::Log { lo: 10.0, hi: 1e4 });
        assert_eq!(find(Param::Bsyp).value(0.0), 0.0);
    }

    #[test]
    fn errors_name_the_key_and_the_allowed_values() {
        for (text, says) in [
            (r#"{"Ky": {"max": 1}}"#, "at Ky: not an optimisable parameter; allowed are ksy, csy"),
            (r#"{"csy": {"min": 5e4, "max": 5e3}}"#, "at csy: min"),
            (r#"{"csy": {"lo": 1}}"#, "at csy.lo: unknown key"),
            (r#"{"csy": {"max": "inf"}}"#, "at csy.max"),
            (r#"{"bsyp": {"min": 5}}"#, "at bsyp.min"),
            (r#"{"ksy": 3}"#, "at ksy: must be an object"),
            (r#"[1]"#, "top level"),
            (r#"{"#, "not JSON"),
        ] {
            let e = Bounds::parse(text).unwrap_err();
            assert!(e.contains(says), "{text}: {e}");
        }
    }
}
