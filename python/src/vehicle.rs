//! `railvehicle.Vehicle`: one checked parameter set and its assembled model.

use model_description::{variables, Binding, Causality};
use numpy::{Complex64, PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railsim::analysis::statespace::StateSpace;
use railsim::study::objective::SpectralJ5;
use railsim::track::{Spectrum, StandIn, TrackSpectrum, Waveband};
use railvehicle::curving::steady_state;
use railvehicle::stability::{critical_speed, eigenvalues, max_real_eigenvalue};
use railvehicle::{Inputs, Param, Parameters, Track, Vehicle};

use crate::{errors, params};

/// The two-axle vehicle with the FMU's parameter names, e.g.
/// `Vehicle(lateralLayout=6, ksy=1.2e5, bsy=180, V=31)`; unset ones are Table 1's.
#[pyclass(name = "Vehicle", module = "railvehicle", frozen)]
pub struct PyVehicle {
    params: Parameters,
    vehicle: Vehicle,
}

impl PyVehicle {
    fn build(params: Parameters) -> PyResult<PyVehicle> {
        let vehicle = Vehicle::try_new(&params).map_err(|e| errors::model(format!("these parameters give no usable model: {e}")))?;
        Ok(PyVehicle { params, vehicle })
    }
}

/// A matrix as a C-ordered NumPy array.
fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = m.row_iter().map(|r| r.iter().copied().collect()).collect();
    PyArray2::from_vec2(py, &rows).expect("rows of one length")
}

/// The spectrum of `track`: a stand-in's (`track110`, `track160`) or a named
/// spectrum (`paper`, `erri-low`, `erri-high`, `fra1`…`fra6`) over `band` [m].
fn spectrum_of(track: &str, band: Option<(f64, f64)>) -> PyResult<TrackSpectrum> {
    if let Some(s) = StandIn::named(track) {
        if band.is_some() {
            return Err(errors::parameter(format!("track {track}: a stand-in has its own band; give band only with a spectrum name")));
        }
        return Ok(s.spectrum);
    }
    let spectrum: Spectrum = track.parse().map_err(|e| {
        errors::parameter(format!("track {track}: {e}; allowed are the stand-ins {} or a spectrum name (paper, erri-low, erri-high, fra1 … fra6)", StandIn::names().join(", ")))
    })?;
    let band = match band {
        Some((lo, hi)) => Waveband::new(lo, hi).map_err(|e| errors::parameter(format!("band ({lo}, {hi}): {e}")))?,
        None => Waveband::EN13848,
    };
    Ok(TrackSpectrum::new(spectrum, band))
}

#[pymethods]
impl PyVehicle {
    #[new]
    #[pyo3(signature = (**params))]
    fn new(params: Option<&Bound<'_, PyDict>>) -> PyResult<PyVehicle> {
        PyVehicle::build(params::from_kwargs(Parameters::default(), params)?)
    }

    /// A new vehicle with these parameters changed, the others kept.
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<PyVehicle> {
        PyVehicle::build(params::from_kwargs(self.params.clone(), changes)?)
    }

    /// Every parameter by its FMU name (layouts as floats, rigid elements as inf).
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for p in Param::ALL {
            d.set_item(p.name(), self.params.get(p))?;
        }
        Ok(d)
    }

    /// `railvehicle.Vehicle(**v.params)` again: for pickling (Dask ships vehicles by value).
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyDict>,))> {
        let rebuild = py.import("railvehicle")?.getattr("_vehicle_from_params")?;
        Ok((rebuild, (self.params(py)?,)))
    }

    /// Eigenvalues of A [1/s], complex, in the model crate's order.
    fn eigenvalues<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<Complex64>>> {
        let e = py.detach(|| eigenvalues(&self.vehicle)).map_err(errors::model)?;
        let v: Vec<Complex64> = e.iter().map(|c| Complex64::new(c.re, c.im)).collect();
        Ok(v.to_pyarray(py))
    }

    /// The largest real part of the eigenvalues [1/s] (the FMU's `maxRealEigenvalue`).
    fn max_real_eigenvalue(&self, py: Python<'_>) -> PyResult<f64> {
        py.detach(|| max_real_eigenvalue(&self.vehicle)).map_err(errors::model)
    }

    /// The lowest speed [m/s] in 0.5–150 m/s at which the vehicle turns unstable
    /// (the FMU's `criticalSpeed`): 0.5 if unstable there already, inf if stable throughout.
    fn critical_speed(&self, py: Python<'_>) -> PyResult<f64> {
        py.detach(|| critical_speed(&self.params)).map(|c| c.value()).map_err(errors::model)
    }

    /// `ẋ = A x + B u`, `y = C x + D u` as NumPy arrays with the names and
    /// units of states, inputs (the FMU's) and the FMU's linear outputs.
    fn state_space<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let ss = StateSpace::of(&self.vehicle).map_err(errors::model)?;
        let d = PyDict::new(py);
        d.set_item("A", matrix(py, &ss.a))?;
        d.set_item("B", matrix(py, &ss.b))?;
        d.set_item("C", matrix(py, &ss.c))?;
        d.set_item("D", matrix(py, &ss.d))?;
        d.set_item("state_names", ss.state_names)?;
        d.set_item("state_units", ss.state_units)?;
        d.set_item("input_names", ss.input_names)?;
        d.set_item("input_units", ss.input_units)?;
        d.set_item("output_names", ss.output_names)?;
        d.set_item("output_units", ss.output_units)?;
        Ok(d)
    }

    /// Spectral J5 [m/s²]: the steady RMS carbody lateral acceleration on the
    /// track's spectrum at the vehicle's speed (railsim optimise's objective).
    #[pyo3(signature = (track = "track110", band = None))]
    fn j5(&self, py: Python<'_>, track: &str, band: Option<(f64, f64)>) -> PyResult<f64> {
        let spectrum = spectrum_of(track, band)?;
        let p = &self.params;
        py.detach(|| SpectralJ5::new(spectrum).j5(p)).map_err(errors::model)
    }

    /// The steady state in a curve of `radius` [m] and `cant` [rad] (both
    /// wheelsets in it): every FMU output but the running RMS, by name.
    #[pyo3(signature = (radius, cant = 0.0))]
    fn steady_curve<'py>(&self, py: Python<'py>, radius: f64, cant: f64) -> PyResult<Bound<'py, PyDict>> {
        if !(radius.is_finite() && radius != 0.0) {
            return Err(errors::parameter(format!("radius = {radius} m is not allowed: give a finite, non-zero radius (negative turns the other way)")));
        }
        if !cant.is_finite() {
            return Err(errors::parameter(format!("cant = {cant} rad is not allowed: it must be finite")));
        }
        let u = Inputs::uniform(Track { y: 0.0, curvature: 1.0 / radius, cant });
        let x = steady_state(&self.vehicle, &u).map_err(errors::model)?;
        let o = self.vehicle.outputs(&x, &u);
        let d = PyDict::new(py);
        for v in variables().iter().filter(|v| v.causality == Causality::Output) {
            if let Binding::Output(q) = v.binding {
                if let Some(value) = q.eval(&o) {
                    d.set_item(&v.name, value)?;
                }
            }
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let changed: Vec<String> = Param::ALL
            .iter()
            .filter(|p| self.params.get(**p) != p.info().default)
            .map(|p| format!("{}={}", p.name(), self.params.get(*p)))
            .collect();
        format!("Vehicle({})", changed.join(", "))
    }
}
