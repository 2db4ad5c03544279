//! The communication loop, as Simulink's FMU block runs it: at each
//! communication point set the inputs (and their first derivatives over the
//! coming step, for first-order hold), `fmi2DoStep`, read the outputs.

use super::results::Recording;
use super::signal::Signal;

/// What the loop needs of an FMU instance (initialised, ready to step), with
/// the plan's inputs and outputs already selected, in the plan's order.
pub trait Slave {
    fn set_inputs(&mut self, values: &[f64]) -> Result<(), String>;
    fn set_input_derivatives(&mut self, values: &[f64]) -> Result<(), String>;
    fn do_step(&mut self, current: f64, h: f64) -> Result<(), String>;
    fn get_outputs(&mut self, values: &mut [f64]) -> Result<(), String>;
}

/// A fixed-step run.
pub struct Plan {
    pub start: f64,
    pub step: f64,
    pub steps: usize,
    /// The signal of each input, in the slave's input order.
    pub inputs: Vec<Box<dyn Signal>>,
    /// Give the FMU each input's chord slope over the step (first-order hold).
    pub derivatives: bool,
    /// Output names, in the slave's output order.
    pub names: Vec<String>,
    pub units: Vec<String>,
}

/// Failure of a call during the loop, with the time it happened.
#[derive(Debug, Clone, PartialEq)]
pub struct StepFailure {
    pub time: f64,
    pub message: String,
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "at t = {} s: {}", self.time, self.message)
    }
}

impl std::error::Error for StepFailure {}

impl Plan {
    /// The `k`-th communication point, computed (not accumulated) so it never drifts.
    pub fn time(&self, k: usize) -> f64 {
        self.start + k as f64 * self.step
    }

    /// Runs the loop; `progress` is told the number of steps done now and then.
    pub fn execute(&self, slave: &mut dyn Slave, progress: &mut dyn FnMut(usize)) -> Result<Recording, StepFailure> {
        let mut rec = Recording::new(self.names.clone(), self.units.clone(), self.steps + 1);
        // Each signal is evaluated once per communication point: the value at
        // the end of one step is the value at the start of the next.
        let mut values: Vec<f64> = self.inputs.iter().map(|s| s.value(self.start)).collect();
        let mut next = vec![0.0; self.inputs.len()];
        let mut slopes = vec![0.0; self.inputs.len()];
        let mut row = vec![0.0; self.names.len()];
        let fail = |time: f64| move |message: String| StepFailure { time, message };

        self.set_inputs(slave, 0, &mut values, &mut next, &mut slopes).map_err(fail(self.start))?;
        slave.get_outputs(&mut row).map_err(fail(self.start))?;
        rec.push(self.start, &row);
        let report_every = (self.steps / 200).max(1);
        let mut until_report = report_every;
        for k in 0..self.steps {
            let t = self.time(k);
            if k > 0 {
                self.set_inputs(slave, k, &mut values, &mut next, &mut slopes).map_err(fail(t))?;
            }
            slave.do_step(t, self.step).map_err(fail(t))?;
            let t1 = self.time(k + 1);
            slave.get_outputs(&mut row).map_err(fail(t1))?;
            rec.push(t1, &row);
            until_report -= 1;
            if until_report == 0 {
                progress(k + 1);
                until_report = report_every;
            }
        }
        progress(self.steps);
        Ok(rec)
    }

    /// Sets the inputs at point `k`; `values` holds them on entry (from the
    /// previous step's `next`), `next` receives those at `k + 1`.
    fn set_inputs(&self, slave: &mut dyn Slave, k: usize, values: &mut Vec<f64>, next: &mut Vec<f64>, slopes: &mut [f64]) -> Result<(), String> {
        if self.inputs.is_empty() {
            return Ok(());
        }
        if k > 0 {
            // `next` is written whole below: swapped, not copied.
            std::mem::swap(values, next);
        }
        let t = self.time(k);
        let t1 = self.time(k + 1);
        for (i, c) in self.inputs.iter().enumerate() {
            next[i] = c.value(t1);
            slopes[i] = (next[i] - values[i]) / (t1 - t);
        }
        slave.set_inputs(values)?;
        if self.derivatives {
            slave.set_input_derivatives(slopes)?;
        }
        Ok(())
    }
}
