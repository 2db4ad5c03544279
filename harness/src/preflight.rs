//! A scenario checked against the FMU's modelDescription before any instance
//! exists: every parameter a settable parameter of the right type within its
//! `min`/`max`, the speed within `V`'s range, the outputs, inputs and options
//! ones the FMU has. The modelDescription is the one source of the ranges; a
//! refusal here is bad input (exit 2) and the FMU never sees the value.

use crate::fmi::{Causality, Fmu, ScalarType, ScalarVariable, VariableKind};
use crate::run::{RearDelay, Scenario, Track, Value};
use crate::session::RunError;

/// Every mistake in `scenario` that the modelDescription can tell, the first one found.
pub fn check(scenario: &Scenario, fmu: &Fmu) -> Result<(), RunError> {
    let bad = |path: &str, message: String| RunError::BadInput(format!("at {path}: {message}"));
    let vehicle = scenario.track.is_some() || scenario.speed.is_some();
    if let Some(v) = scenario.speed {
        let var = fmu.variable("V").map_err(|_| bad("speed", format!("the FMU {} has no speed parameter V", fmu.model_name())))?;
        check_value(var, Value::Number(v)).map_err(|m| bad("speed", m))?;
    }
    for (name, v) in &scenario.parameters {
        let path = format!("parameters.{name}");
        let var = fmu.variable(name).map_err(|e| bad(&path, e.to_string()))?;
        settable(var).map_err(|m| bad(&path, m))?;
        check_value(var, *v).map_err(|m| bad(&path, m))?;
    }
    if let Some(names) = &scenario.outputs {
        for (i, name) in names.iter().enumerate() {
            let path = format!("outputs[{i}]");
            let var = fmu.variable(name).map_err(|e| bad(&path, e.to_string()))?;
            if var.scalar_type() != ScalarType::Real {
                return Err(bad(&path, format!("'{name}' is {}, and only Real variables are recorded", article(var.scalar_type()))));
            }
        }
    }
    for (name, _) in &scenario.inputs {
        let path = format!("inputs.{name}");
        let var = fmu.variable(name).map_err(|e| bad(&path, e.to_string()))?;
        if var.causality != Causality::Input || var.scalar_type() != ScalarType::Real {
            return Err(bad(&path, format!("'{name}' is not a Real input of the FMU (it is {} {})", article(var.scalar_type()), causality_words(var.causality))));
        }
    }
    if vehicle && scenario.rear_delay == RearDelay::Fmu && fmu.variable("delayRearInputs").is_err() {
        return Err(bad("rearDelay", format!("\"fmu\" needs the FMU's Boolean parameter delayRearInputs, which {} does not have; use \"harness\"", fmu.model_name())));
    }
    let driven: &[&str] = match scenario.track {
        None => &[],
        Some(Track::Straight { .. }) => &["track1.y"],
        Some(_) => &["track1.y", "track1.curvature", "track1.cant"],
    };
    for name in driven {
        fmu.variable(name).map_err(|e| bad("track", format!("the FMU cannot be driven by a track: {e}")))?;
    }
    if let Some(dt) = scenario.written.output_interval {
        crate::run::every(dt, step(scenario, fmu)).map_err(|m| bad("outputInterval", m))?;
    }
    for (i, name) in scenario.written.plot.iter().flatten().enumerate() {
        if !HARNESS_COLUMNS.contains(&name.as_str()) {
            let var = fmu.variable(name).map_err(|e| bad(&format!("plot[{i}]"), e.to_string()))?;
            if var.scalar_type() != ScalarType::Real {
                return Err(bad(&format!("plot[{i}]"), format!("'{name}' is {}, and only Real signals are plotted", article(var.scalar_type()))));
            }
        }
        if let Some(outputs) = &scenario.outputs {
            if !HARNESS_COLUMNS.contains(&name.as_str()) && !outputs.contains(name) {
                return Err(bad(&format!("plot[{i}]"), format!("'{name}' is not recorded: add it to \"outputs\"")));
            }
        }
    }
    if scenario.input_derivatives == Some(true) && !fmu.description().co_simulation.can_interpolate_inputs {
        return Err(bad("inputDerivatives", "true is not allowed: the FMU cannot interpolate inputs (canInterpolateInputs = false)".into()));
    }
    Ok(())
}

/// Columns the harness adds to a vehicle run's recording (plottable by name).
const HARNESS_COLUMNS: [&str; 5] = ["distance", "comfort.Cy", "track1.y", "track1.curvature", "track1.cant"];

/// The communication step of a run: the scenario's, else the FMU's DefaultExperiment stepSize, else 1 ms.
pub fn step(scenario: &Scenario, fmu: &Fmu) -> f64 {
    scenario.step.or(fmu.description().default_experiment.step_size).unwrap_or(1e-3)
}

/// Only parameters are set from a scenario; anything else said in words.
fn settable(var: &ScalarVariable) -> Result<(), String> {
    let name = &var.name;
    match var.causality {
        Causality::Parameter if var.variability != crate::fmi::Variability::Constant => Ok(()),
        Causality::Parameter => Err(format!("'{name}' is a constant of the FMU and cannot be set")),
        Causality::CalculatedParameter => Err(format!("'{name}' is calculated by the FMU from the other parameters and cannot be set; `railsim info` lists the parameters")),
        Causality::Input => Err(format!("'{name}' is an input of the FMU, not a parameter: drive it under \"inputs\" as [[t, value], …]")),
        other => Err(format!("'{name}' is {} of the FMU, not a parameter, and cannot be set", causality_words(other))),
    }
}

/// `v` fits the variable's type and lies within its `min`/`max` (inclusive, as FMI 2.0 reads them).
pub fn check_value(var: &ScalarVariable, v: Value) -> Result<(), String> {
    let name = &var.name;
    let (lo, hi, unit): (Option<f64>, Option<f64>, &str) = match (&var.kind, v) {
        (VariableKind::Real(r), Value::Number(x)) => {
            if x.is_nan() {
                return Err("NaN is not allowed".into());
            }
            // "1" is dimensionless: nothing to print after the number.
            (r.min, r.max, r.unit.as_deref().filter(|u| *u != "1").unwrap_or(""))
        }
        (VariableKind::Integer(i) | VariableKind::Enumeration(i), Value::Number(x)) => {
            if x.fract() != 0.0 || !x.is_finite() || x.abs() > i32::MAX as f64 {
                return Err(format!("{v} is not allowed: '{name}' is an Integer: give a whole number{}", range_words(i.min.map(f64::from), i.max.map(f64::from), "")));
            }
            (i.min.map(f64::from), i.max.map(f64::from), "")
        }
        (VariableKind::Boolean { .. }, Value::Bool(_)) => return Ok(()),
        (VariableKind::Boolean { .. }, Value::Number(_)) => return Err(format!("{v} is not allowed: '{name}' is a Boolean: give true or false")),
        (VariableKind::Real(_) | VariableKind::Integer(_) | VariableKind::Enumeration(_), Value::Bool(_)) => {
            return Err(format!("{v} is not allowed: '{name}' is {}: give a number", article(var.scalar_type())));
        }
        (VariableKind::String { .. }, _) => return Err(format!("'{name}' is a String, which scenarios cannot set")),
    };
    let Value::Number(x) = v else { unreachable!("Booleans returned above") };
    // +inf (a study's rigid series element) is sent as the declared max (session::fmi_value).
    let x = if x == f64::INFINITY { hi.unwrap_or(x) } else { x };
    let below = lo.is_some_and(|lo| x < lo);
    let above = hi.is_some_and(|hi| x > hi);
    if below || above {
        let shown = if unit.is_empty() { format!("{v}") } else { format!("{v} {unit}") };
        return Err(format!("{shown} is not allowed: the FMU allows '{name}'{}", range_words(lo, hi, unit)));
    }
    Ok(())
}

/// ` from 1 to 6`, ` ≥ 0 N/m`, ` from 0 to 1e30 N/m`, ` ≤ 3`, or nothing.
fn range_words(lo: Option<f64>, hi: Option<f64>, unit: &str) -> String {
    let u = if unit.is_empty() { String::new() } else { format!(" {unit}") };
    // Huge bounds (a rigid element's 1e30) in exponent form, not thirty-one digits.
    let n = |v: f64| if v.abs() >= 1e15 { format!("{v:e}") } else { format!("{v}") };
    match (lo, hi) {
        (Some(lo), Some(hi)) => format!(" from {} to {}{u}", n(lo), n(hi)),
        (Some(lo), None) => format!(" ≥ {}{u}", n(lo)),
        (None, Some(hi)) => format!(" ≤ {}{u}", n(hi)),
        (None, None) => String::new(),
    }
}

fn article(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "a Real",
        ScalarType::Integer => "an Integer",
        ScalarType::Boolean => "a Boolean",
        ScalarType::String => "a String",
        ScalarType::Enumeration => "an Enumeration",
    }
}

fn causality_words(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "a parameter",
        Causality::CalculatedParameter => "a calculated parameter",
        Causality::Input => "an input",
        Causality::Output => "an output",
        Causality::Local => "a local variable",
        Causality::Independent => "the independent variable (time)",
    }
}

/// A warning when `speed` is at or above the FMU's calculated `criticalSpeed`
/// (read in initialisation mode, before the first step), with the FMU's
/// `maxRealEigenvalue` at `speed` to tell a vehicle that hunts at this speed
/// from one that is stable again above an unstable window; nothing for FMUs
/// without a critical speed.
pub fn above_critical_speed(instance: &mut crate::fmi::Instance, speed: f64) -> Option<String> {
    let real = |instance: &mut crate::fmi::Instance, name: &str| match instance.get_value(name) {
        Ok(crate::fmi::Value::Real(v)) => Some(v),
        _ => None,
    };
    let critical = real(instance, "criticalSpeed")?;
    critical_speed_warning(speed, critical, real(instance, "maxRealEigenvalue"))
}

/// The warning for a run at `speed` [m/s] at or above the vehicle's first
/// `critical` speed (none below it, nor when `critical` is the search's ceiling:
/// stable up to at least that speed). `growth`: the largest real part of the
/// eigenvalues at `speed` [1/s], if known: a vehicle that is stable at `speed`
/// despite an unstable window below it gets a note, not "expect hunting".
pub fn critical_speed_warning(speed: f64, critical: f64, growth: Option<f64>) -> Option<String> {
    use railvehicle::stability::{INSTABILITY_THRESHOLD, SEARCH_MAX_SPEED};
    let searched = critical.is_finite() && critical < SEARCH_MAX_SPEED;
    if !searched || speed < critical {
        return None;
    }
    Some(match growth {
        Some(g) if g <= INSTABILITY_THRESHOLD => format!(
            "the speed {speed} m/s is above the first critical speed {critical:.2} m/s, but the vehicle is stable again at {speed} m/s: \
             it is unstable in a window below this speed (`railsim analyse` lists its stable windows)"
        ),
        _ => format!("the speed {speed} m/s is above the critical speed {critical:.2} m/s: expect hunting, and results that do not settle"),
    })
}

#[cfg(test)]
mod tests {
    use super::critical_speed_warning;
    use railvehicle::stability::{critical_speed, max_real_eigenvalue};
    use railvehicle::{Param, Parameters, Vehicle};

    fn at(speed: f64) -> (f64, f64) {
        let p = Parameters::default().with(Param::V, speed).unwrap();
        (critical_speed(&p).unwrap().value(), max_real_eigenvalue(&Vehicle::new(&p)).unwrap())
    }

    #[test]
    fn hunting_is_warned_only_where_the_vehicle_is_unstable() {
        // The default vehicle: first crossing 51.07 m/s, unstable above it.
        let (critical, growth) = at(60.0);
        assert!((critical - 51.07).abs() < 0.01 && growth > 0.0);
        let w = critical_speed_warning(60.0, critical, Some(growth)).unwrap();
        assert!(w.contains("expect hunting") && w.contains("51.07"), "{w}");
        let (_, growth) = at(31.0);
        assert_eq!(critical_speed_warning(31.0, critical, Some(growth)), None);
        // Above the first crossing but stable again (an unstable window below): a note, not hunting.
        let w = critical_speed_warning(31.0, 6.3, Some(-0.5)).unwrap();
        assert!(w.contains("stable again at 31 m/s") && !w.contains("hunting"), "{w}");
        // The search's ceiling means "stable up to at least 150 m/s": nothing to say.
        assert_eq!(critical_speed_warning(160.0, railvehicle::stability::SEARCH_MAX_SPEED, None), None);
        // Growth unknown (an FMU without maxRealEigenvalue): the first crossing decides.
        assert!(critical_speed_warning(60.0, critical, None).unwrap().contains("hunting"));
    }
}
