//! `railvehicle._railvehicle`: the model crate, railsim's scenarios and its
//! spectral J5 behind a thin PyO3 layer. Everything numerical is the Rust
//! crates' own code; this layer converts values and errors, and releases the
//! GIL around the long calls. The Python package (`python/railvehicle/`)
//! adds the scenario dict's JSON form and the studies.

mod errors;
mod params;
mod run;
mod vehicle;

use pyo3::prelude::*;

#[pymodule]
fn _railvehicle(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<vehicle::PyVehicle>()?;
    m.add_function(wrap_pyfunction!(params::parameters, m)?)?;
    m.add_function(wrap_pyfunction!(params::output_names, m)?)?;
    m.add_function(wrap_pyfunction!(params::input_names, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_json, m)?)?;
    m.add("DEFAULT_STEP_SIZE", model_description::DEFAULT_STEP_SIZE)?;
    Ok(())
}
