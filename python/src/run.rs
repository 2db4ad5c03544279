//! `railvehicle.run`: a `railsim run` scenario on the model crate, without an
//! FMU. The scenario is railsim's (`Scenario::parse`), the track's signals
//! and the stop are railsim's (`session::track_drive`, `stop_time`,
//! `communication_steps`) and so is the communication loop (`Plan::execute`);
//! [`ModelSlave`] does what the FMU's `fmi2DoStep` does with the same numbers
//! (the shell's end-of-step inputs `u + h·u̇`, `Simulator::step`, the
//! table's output bindings). With the harness delaying the rear wheelset (the
//! default) the outputs are railsim's bit for bit.

use std::path::Path;

use model_description::{by_name, variables, Binding, Causality, OutputQuantity, Type, DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME};
use numpy::ToPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railsim::run::{Plan, RearDelay, Recording, Scenario, Signal, Slave, Table, Track, Value};
use railsim::session::{communication_steps, stop_time, track_drive, Drive, RunError};
use railsim::preflight::critical_speed_warning;
use railvehicle::stability::{critical_speed, max_real_eigenvalue};
use railvehicle::{Inputs, Parameters, Simulator, Vehicle, N_INPUTS};

use crate::errors;

/// The model behind the communication loop, as the FMU's shell and model step it.
struct ModelSlave {
    sim: Simulator,
    /// The model's input slot of each driven input, in the plan's order.
    slots: Vec<usize>,
    u: [f64; N_INPUTS],
    slopes: Option<[f64; N_INPUTS]>,
    /// Each recorded output's binding; `None` is the running RMS.
    outputs: Vec<(String, Option<OutputQuantity>)>,
}

impl Slave for ModelSlave {
    fn set_inputs(&mut self, values: &[f64]) -> Result<(), String> {
        for (&slot, &v) in self.slots.iter().zip(values) {
            self.u[slot] = v;
        }
        Ok(())
    }
    fn set_input_derivatives(&mut self, values: &[f64]) -> Result<(), String> {
        // As the shell: inputs without a derivative this step have slope 0.
        let mut s = self.slopes.unwrap_or([0.0; N_INPUTS]);
        for (&slot, &v) in self.slots.iter().zip(values) {
            s[slot] = v;
        }
        self.slopes = Some(s);
        Ok(())
    }
    fn do_step(&mut self, _current: f64, h: f64) -> Result<(), String> {
        let end: [f64; N_INPUTS] = match &self.slopes {
            Some(s) => std::array::from_fn(|i| self.u[i] + h * s[i]),
            None => self.u,
        };
        let slope = self.slopes.map(Inputs::from_vector);
        self.sim.step(h, &Inputs::from_vector(self.u), slope.as_ref()).map_err(|e| e.to_string())?;
        self.u = end;
        self.slopes = None;
        Ok(())
    }
    fn get_outputs(&mut self, values: &mut [f64]) -> Result<(), String> {
        let o = self.sim.outputs(&Inputs::from_vector(self.u));
        for ((name, q), v) in self.outputs.iter().zip(values.iter_mut()) {
            *v = q.and_then(|q| q.eval(&o)).unwrap_or_else(|| self.sim.ay_rms());
            if !v.is_finite() {
                return Err(format!("{name} = {v}: the vehicle's motion grows beyond what the outputs can represent (an unstable vehicle, or inputs far too large)"));
            }
        }
        Ok(())
    }
}

/// Why a run failed: bad input (railsim's exit 2) or the model (exit 1).
fn failure(e: RunError) -> PyErr {
    match e {
        RunError::BadInput(m) => errors::scenario(m),
        RunError::Fmu(m) => errors::model(m),
    }
}

/// The vehicle of the scenario: Table 1, its speed, its parameters.
fn parameters(scenario: &Scenario) -> Result<Parameters, RunError> {
    let mut p = Parameters::default();
    let mut set: Vec<(String, Value)> = scenario.speed.map(|v| ("V".to_string(), Value::Number(v))).into_iter().collect();
    set.extend(scenario.parameters.iter().cloned());
    for (name, v) in set {
        let bad = |m: String| RunError::BadInput(format!("at parameters.{name}: {m}"));
        match v {
            Value::Number(x) => p.set_by_name(&name, x).map_err(|e| bad(e.to_string()))?,
            // The FMU's own delay line is not part of the model crate.
            Value::Bool(false) if name == "delayRearInputs" => {}
            Value::Bool(true) if name == "delayRearInputs" => return Err(bad("the FMU-free package has no FMU delay line: leave the rear inputs to the harness (\"rearDelay\": \"harness\", the default)".into())),
            Value::Bool(b) => return Err(bad(format!("{b} is not allowed: the vehicle's parameters are numbers"))),
        }
    }
    Ok(p)
}

/// The scenario's time tables on the FMU's Real inputs.
fn add_tables(scenario: &Scenario, d: &mut Drive) -> Result<(), RunError> {
    for (name, table) in &scenario.inputs {
        if d.inputs.iter().any(|n| n == name) {
            return Err(RunError::BadInput(format!("inputs.{name}: this input is already driven by the track")));
        }
        match by_name(name) {
            Some(v) if matches!(v.binding, Binding::Input(_)) => {}
            _ => return Err(RunError::BadInput(format!("inputs.{name}: the variable is not a Real input of the FMU; its inputs are {}", crate::params::input_names().join(", ")))),
        }
        d.inputs.push(name.clone());
        d.signals.push(Box::new(Table { points: table.clone(), delay: 0.0 }) as Box<dyn Signal>);
    }
    Ok(())
}

/// What a run gives: the recording, the front wheelset's distance along the
/// track at each recorded time (a vehicle run), and what railsim would warn about.
pub struct Simulated {
    pub recording: Recording,
    pub distance: Option<Vec<f64>>,
    pub warnings: Vec<String>,
}

/// Runs `scenario` on the model crate.
pub fn simulate(scenario: &Scenario) -> Result<Simulated, RunError> {
    if scenario.rear_delay == RearDelay::Fmu {
        return Err(RunError::BadInput("rearDelay: \"fmu\" needs the FMU's delay line; the FMU-free package delays in the harness (\"harness\", the default)".into()));
    }
    let params = parameters(scenario)?;
    let is_vehicle_run = scenario.track.is_some() || scenario.speed.is_some();
    let vehicle = Vehicle::try_new(&params).map_err(|e| RunError::BadInput(format!("parameters: these values give no usable model: {e}")))?;
    let growth = max_real_eigenvalue(&vehicle).map_err(|e| RunError::BadInput(format!("parameters: these values give no usable model: {e}")))?;
    let mut warnings = scenario.warnings.clone();
    if let (true, Ok(critical)) = (is_vehicle_run, critical_speed(&params)) {
        warnings.extend(critical_speed_warning(params.speed(), critical.value(), Some(growth)));
    }
    let (speed, delay) = if is_vehicle_run { (params.speed(), vehicle.derived().delay) } else { (0.0, 0.0) };
    let rear_offset = 2.0 * params.get(railvehicle::Param::Lwx);
    let mut drive = match &scenario.track {
        Some(track) => track_drive(track, speed, scenario.offset, delay, rear_offset, true),
        None => Drive { inputs: Vec::new(), signals: Vec::new(), curve_window: None, default_stop: None, passage: None },
    };
    add_tables(scenario, &mut drive)?;
    let step = scenario.step.unwrap_or(DEFAULT_STEP_SIZE);
    let stop = stop_time(scenario, speed, drive.default_stop, Some(DEFAULT_STOP_TIME))?;
    let steps = communication_steps(scenario, drive.passage.as_deref(), speed, step, stop)?;

    let names: Vec<String> = match &scenario.outputs {
        Some(names) => names.clone(),
        None => crate::params::output_names(),
    };
    let mut outputs = Vec::with_capacity(names.len());
    let mut units = Vec::with_capacity(names.len());
    for name in &names {
        match by_name(name) {
            Some(v) if v.causality == Causality::Output && v.ty == Type::Real => {
                let q = if let Binding::Output(q) = v.binding { Some(q) } else { None };
                outputs.push((name.clone(), q.filter(|q| *q != OutputQuantity::CarbodyAyRms)));
                units.push(v.unit.to_string());
            }
            _ => {
                let known: Vec<&str> = variables().iter().filter(|v| v.causality == Causality::Output).map(|v| v.name.as_str()).collect();
                return Err(RunError::BadInput(format!("outputs: '{name}' is not an output of the vehicle; its outputs are {}", known.join(", "))));
            }
        }
    }
    let slots = drive
        .inputs
        .iter()
        .map(|n| match by_name(n).map(|v| v.binding) {
            Some(Binding::Input(j)) => Ok(j),
            _ => Err(RunError::Fmu(format!("{n} is not an input of the vehicle's variable table (a build of mismatched crates)"))),
        })
        .collect::<Result<Vec<usize>, RunError>>()?;
    let derivatives = scenario.input_derivatives.unwrap_or(true);
    let passage = drive.passage.clone();
    let plan = Plan { start: 0.0, step, steps, inputs: drive.signals, derivatives, names, units };
    let mut slave = ModelSlave { sim: Simulator::from_vehicle(vehicle), slots, u: [0.0; N_INPUTS], slopes: None, outputs };
    let u0: Vec<f64> = plan.inputs.iter().map(|s| s.value(0.0)).collect();
    slave.set_inputs(&u0).map_err(RunError::Fmu)?;
    let rec = plan.execute(&mut slave, &mut |_| {}).map_err(|e| RunError::Fmu(e.to_string()))?;
    // railsim's distance column, so the two agree to the bit.
    let distance = is_vehicle_run.then(|| {
        railsim::session::front_distances(passage.as_deref(), speed, scenario.offset, &rec.time)
    });
    if let Some(Track::Line { line, .. }) = &scenario.track {
        warnings.extend(line.geometry().warnings(speed));
    }
    Ok(Simulated { recording: rec, distance, warnings })
}

/// Runs the scenario JSON `text` (relative paths from `file`'s folder):
/// `{"time": …, "distance": …, output: …}` as NumPy arrays, and the
/// warnings railsim would print.
#[pyfunction]
#[pyo3(signature = (text, file = "<scenario>"))]
pub fn run_json<'py>(py: Python<'py>, text: &str, file: &str) -> PyResult<(Bound<'py, PyDict>, Vec<String>)> {
    let path = Path::new(file);
    let run = py.detach(|| {
        let scenario = Scenario::parse(text, path).map_err(|e| RunError::BadInput(e.to_string()))?;
        // Named by its file, as railsim names it.
        simulate(&scenario).map_err(|e| match e {
            RunError::BadInput(m) => RunError::BadInput(format!("{file}: {m}")),
            other => other,
        })
    }).map_err(failure)?;
    let d = PyDict::new(py);
    let rec = &run.recording;
    d.set_item("time", rec.time.to_pyarray(py))?;
    if let Some(x) = &run.distance {
        d.set_item("distance", x.to_pyarray(py))?;
    }
    let width = rec.width();
    for (j, name) in rec.names.iter().enumerate() {
        let column: Vec<f64> = rec.data.iter().skip(j).step_by(width).copied().collect();
        d.set_item(name, column.to_pyarray(py))?;
    }
    Ok((d, run.warnings))
}
