//! The package's exceptions: bad input is a `ValueError`, a model that cannot
//! give an answer a `RuntimeError`; the messages are the Rust crates' own.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(railvehicle, ParameterError, PyValueError, "A parameter unknown or out of its allowed range (the message names both).");
create_exception!(railvehicle, ScenarioError, PyValueError, "A scenario that railsim would refuse, with the JSON path of the bad value.");
create_exception!(railvehicle, ModelError, PyRuntimeError, "The model cannot answer: no eigenvalues, an unstable vehicle for J5, a run that diverges.");

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    Ok(())
}

pub fn parameter(e: impl std::fmt::Display) -> PyErr {
    ParameterError::new_err(e.to_string())
}
pub fn scenario(e: impl std::fmt::Display) -> PyErr {
    ScenarioError::new_err(e.to_string())
}
pub fn model(e: impl std::fmt::Display) -> PyErr {
    ModelError::new_err(e.to_string())
}
