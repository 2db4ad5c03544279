//! Parameters from Python keywords, checked by the model crate's `Param`
//! table (names, ranges, defaults: the one source the FMU reads too).

use model_description::{variables, Binding, Causality, Type};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use railvehicle::{Param, Parameters};

use crate::errors;

/// Table 1 with `changes` applied; an unknown name or a value out of range is
/// a `ParameterError` naming the parameter and its allowed values.
pub fn from_kwargs(base: Parameters, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Parameters> {
    let mut p = base;
    let Some(changes) = changes else { return Ok(p) };
    for (key, value) in changes.iter() {
        let name: String = key.extract().map_err(|_| errors::parameter(format!("parameter names are strings, not {}", key.repr().map_or("?".into(), |r| r.to_string()))))?;
        let number = if value.is_instance_of::<PyBool>() { None } else { value.extract::<f64>().ok() };
        let Some(number) = number else {
            let shown = value.repr().map_or("?".into(), |r| r.to_string());
            let range = Param::from_name(&name).map_or(String::new(), |p| format!(" ({})", p.info().range));
            return Err(errors::parameter(format!("parameter {name} = {shown} is not a number: give a float or an int{range}")));
        };
        p.set_by_name(&name, number).map_err(errors::parameter)?;
    }
    Ok(p)
}

/// Every parameter as a dict `{name: {unit, default, range, description}}`,
/// in the FMU's order (`range` is the model crate's wording of the allowed values).
#[pyfunction]
pub fn parameters(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let all = PyDict::new(py);
    for p in Param::ALL {
        let info = p.info();
        let d = PyDict::new(py);
        d.set_item("unit", info.unit)?;
        d.set_item("default", info.default)?;
        d.set_item("range", info.range.to_string())?;
        d.set_item("description", info.description)?;
        all.set_item(info.name, d)?;
    }
    Ok(all)
}

/// The FMU's Real outputs in the variable table's order (`railsim run`'s default columns).
#[pyfunction]
pub fn output_names() -> Vec<String> {
    variables().iter().filter(|v| v.causality == Causality::Output && v.ty == Type::Real).map(|v| v.name.clone()).collect()
}

/// The FMU's Real inputs in the model's input order.
#[pyfunction]
pub fn input_names() -> Vec<String> {
    let mut inputs: Vec<(usize, String)> = variables().iter().filter_map(|v| if let Binding::Input(i) = v.binding { Some((i, v.name.clone())) } else { None }).collect();
    inputs.sort();
    inputs.into_iter().map(|(_, n)| n).collect()
}
