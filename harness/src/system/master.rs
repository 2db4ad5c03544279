//! The fixed-step master: instantiation, parameters and initialisation of every component,
//! then the communication loop, Jacobi or Gauss–Seidel, with zero-order hold of the
//! exchanged signals or first-order extrapolation (as input derivatives) where the FMU can
//! interpolate its inputs.
//!
//! Signals live in "slots", one per component output (and one per constant: a system input,
//! an unconnected input read once after initialisation). At each step the master holds the
//! slots at the step's start (`now`), at the start of the previous step (`prev`), and fills
//! those at its end (`next`).
//!
//! - Jacobi: every component gets its inputs from `now`, steps, writes its outputs to `next`.
//! - Gauss–Seidel: components step in the graph's order; an input whose source has already
//!   stepped gets the source's new value (from `next`), others the value from `now`.
//! - Extrapolation: an input from `now` ramps at the slope of its last two values,
//!   `(now − prev)/h` (0 on the first step); a Gauss–Seidel input from an already-stepped
//!   source starts at `now` and ramps to `next` (linear interpolation over the step).

use std::time::{Duration, Instant};

use crate::fmi::Value;
use crate::run::Recording;

use super::error::SystemError;
use super::graph;
use super::node::{type_slot, Inputs, Node, Outputs};
use super::settings::{Algorithm, Settings};
use super::ssd::Kind;
use super::wiring::{Sink, Source, Wiring};

/// At most 8 GB of recorded values.
const MAX_RECORDED_VALUES: f64 = 1e9;

/// A finished (or failed) run.
pub struct Outcome {
    pub recording: Recording,
    /// The order the components stepped in.
    pub order: Vec<String>,
    /// Remarks for the summary (e.g. components run without extrapolation).
    pub notes: Vec<String>,
    pub loop_time: Duration,
}

/// A system instantiated and initialised, ready to run.
pub struct Running {
    settings: Settings,
    steps: usize,
    nodes: Vec<Node>,
    order: Vec<usize>,
    /// Initial values of every slot (outputs at the start, constants).
    slots: Vec<f64>,
    /// The slot of each recorded column.
    columns: Vec<usize>,
    names: Vec<String>,
    units: Vec<String>,
    notes: Vec<String>,
}

/// Checks the settings against the system (an algebraic loop under Gauss–Seidel), then
/// instantiates, parameterises and initialises every component.
pub fn prepare(w: &Wiring, settings: &Settings) -> Result<Running, SystemError> {
    let steps = settings.steps()?;
    let width: usize = w.parts.iter().map(|p| p.ports.len()).sum::<usize>() + w.system_ports.len();
    // Everything is recorded in memory: refuse runs that cannot fit rather than abort.
    let values = (steps as f64 + 1.0) * (width as f64 + 1.0);
    if values > MAX_RECORDED_VALUES {
        return Err(SystemError::Settings(format!(
            "{steps} steps of {} columns would record {:.1} GB (the limit is {:.0} GB): use a longer --step or an earlier --stop",
            width,
            values * 8e-9,
            MAX_RECORDED_VALUES * 8e-9
        )));
    }
    let order: Vec<usize> = match settings.algorithm {
        Algorithm::Jacobi => (0..w.parts.len()).collect(),
        Algorithm::GaussSeidel => {
            if let Some((cycle, closing)) = graph::algebraic_loop(w) {
                return Err(SystemError::at(&closing, format!("algebraic loop through direct feedthrough: {cycle}; gauss-seidel cannot order it (run it with --algorithm jacobi, which delays every connection by one step)")));
            }
            graph::gauss_seidel_order(w)
        }
    };
    let position: Vec<usize> = {
        let mut p = vec![0; order.len()];
        for (i, &c) in order.iter().enumerate() {
            p[c] = i;
        }
        p
    };
    // Slots: every output port, then constants.
    let mut slots: Vec<f64> = Vec::new();
    let mut output_slot: Vec<Vec<Option<usize>>> = Vec::new();
    for part in &w.parts {
        output_slot.push(part.ports.iter().map(|p| (p.kind == Kind::Output).then(|| { slots.push(0.0); slots.len() - 1 })).collect());
    }
    let system_slot: Vec<usize> = w.system_ports.iter().map(|s| { slots.push(s.value); slots.len() - 1 }).collect();
    let source_slot = |s: Source| match s {
        Source::Port { part, port } => output_slot[part][port].expect("sources are outputs"),
        Source::System(i) => system_slot[i],
    };
    let fed_by = |sink: Sink| w.links.iter().find(|l| l.sink == sink).map(|l| l.source);

    let mut nodes = Vec::new();
    let mut unconnected: Vec<(usize, usize, usize)> = Vec::new(); // (node, port, slot)
    let mut notes = Vec::new();
    for (pi, part) in w.parts.iter().enumerate() {
        let fmu = &part.fmu;
        let mut instance = fmu.instantiate(&part.name).map_err(|e| SystemError::from_fmi(None, Some(&part.at), e))?;
        instance.setup_experiment(None, settings.start, Some(settings.stop)).map_err(|e| SystemError::from_fmi(None, Some(&part.at), e))?;
        for (name, value, at) in &part.parameters {
            instance.set_value(name, value).map_err(|e| SystemError::from_fmi(None, Some(at), e))?;
        }
        instance.enter_initialization_mode().map_err(|e| SystemError::from_fmi(None, Some(&part.at), e))?;
        let mut in_names: [Vec<&str>; 3] = Default::default();
        let mut in_sources: [Vec<usize>; 3] = Default::default();
        let mut in_fresh: [Vec<bool>; 3] = Default::default();
        let mut out_names: [Vec<&str>; 3] = Default::default();
        let mut out_slots: [Vec<usize>; 3] = Default::default();
        for (qi, port) in part.ports.iter().enumerate() {
            let k = type_slot(port.scalar_type);
            if port.kind == Kind::Output {
                out_names[k].push(&port.name);
                out_slots[k].push(output_slot[pi][qi].expect("an output"));
            } else if let Some(source) = fed_by(Sink::Port { part: pi, port: qi }) {
                in_names[k].push(&port.name);
                in_sources[k].push(source_slot(source));
                let fresh = match source {
                    Source::Port { part: sp, .. } => settings.algorithm == Algorithm::GaussSeidel && position[sp] < position[pi],
                    Source::System(_) => false,
                };
                in_fresh[k].push(fresh);
            } else {
                slots.push(0.0);
                unconnected.push((pi, qi, slots.len() - 1));
            }
        }
        let select = |names: &[&str]| fmu.select(names).map_err(|e| SystemError::from_fmi(None, Some(&part.at), e));
        let mut inputs = Vec::new();
        let mut outputs = Vec::new();
        for k in 0..3 {
            let n = in_sources[k].len();
            inputs.push(Inputs { selection: select(&in_names[k])?, sources: std::mem::take(&mut in_sources[k]), fresh: std::mem::take(&mut in_fresh[k]), values: vec![0.0; n] });
            outputs.push(Outputs { selection: select(&out_names[k])?, slots: std::mem::take(&mut out_slots[k]) });
        }
        let real_inputs = inputs[0].sources.len();
        let can = fmu.description().co_simulation.can_interpolate_inputs;
        if settings.extrapolate && real_inputs > 0 && !can {
            notes.push(format!("{}: no extrapolation (the FMU does not declare canInterpolateInputs); its inputs are held", part.name));
        }
        let [i0, i1, i2]: [Inputs; 3] = inputs.try_into().unwrap_or_else(|_| unreachable!());
        let [o0, o1, o2]: [Outputs; 3] = outputs.try_into().unwrap_or_else(|_| unreachable!());
        nodes.push(Node {
            name: part.name.clone(),
            instance,
            inputs: [i0, i1, i2],
            outputs: [o0, o1, o2],
            derivatives: settings.extrapolate && can && real_inputs > 0,
            orders: vec![1; real_inputs],
            slopes: vec![0.0; real_inputs],
            reals: Vec::new(),
            ints: Vec::new(),
            bools: Vec::new(),
        });
    }
    // FMI 2.0 (4.2.4): in Initialization Mode the master sets the inputs and gets the
    // outputs until they agree, so that an FMU starts from its connected inputs (an output
    // that feeds through, an actuator lag starting in equilibrium) as it would from a
    // standalone master's. One sweep in the connection graph's order does it for every
    // system without an algebraic loop, whatever the algorithm of the steps.
    let at_start = |e| SystemError::from_fmi(Some(settings.start), None, e);
    for &c in &graph::gauss_seidel_order(w) {
        nodes[c].set_initial_inputs(&slots).map_err(at_start)?;
        nodes[c].get_outputs(&mut slots).map_err(at_start)?;
    }
    for node in &mut nodes {
        node.instance.exit_initialization_mode().map_err(|e| SystemError::from_fmi(None, None, e))?;
    }
    for node in &mut nodes {
        node.get_outputs(&mut slots).map_err(at_start)?;
    }
    for &(pi, qi, slot) in &unconnected {
        let name = &w.parts[pi].ports[qi].name;
        slots[slot] = match nodes[pi].instance.get_value(name).map_err(|e| SystemError::from_fmi(Some(settings.start), None, e))? {
            Value::Real(v) => v,
            Value::Integer(i) => f64::from(i),
            Value::Boolean(b) => f64::from(u8::from(b)),
            Value::String(_) => 0.0,
        };
    }
    // Columns: each component's connectors in SSD order, then the system's.
    let (mut columns, mut names, mut units) = (Vec::new(), Vec::new(), Vec::new());
    for (pi, part) in w.parts.iter().enumerate() {
        for (qi, port) in part.ports.iter().enumerate() {
            let slot = match output_slot[pi][qi] {
                Some(s) => s,
                None => match fed_by(Sink::Port { part: pi, port: qi }) {
                    Some(source) => source_slot(source),
                    None => unconnected.iter().find(|u| u.0 == pi && u.1 == qi).expect("an unconnected input").2,
                },
            };
            columns.push(slot);
            names.push(format!("{}.{}", part.name, port.name));
            units.push(port.unit.as_ref().map(|u| u.name.clone()).unwrap_or_default());
        }
    }
    for (i, s) in w.system_ports.iter().enumerate() {
        let slot = match s.kind {
            Kind::Output => fed_by(Sink::System(i)).map(source_slot).unwrap_or(system_slot[i]),
            _ => system_slot[i],
        };
        columns.push(slot);
        names.push(s.name.clone());
        units.push(s.unit.as_ref().map(|u| u.name.clone()).unwrap_or_default());
    }
    Ok(Running { settings: *settings, steps, nodes, order, slots, columns, names, units, notes })
}

impl Running {
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Runs the loop; `progress(done, total)` now and then. On a failure the rows recorded so
    /// far come back with the error.
    pub fn execute(mut self, progress: &mut dyn FnMut(usize, usize)) -> Result<Outcome, (SystemError, Outcome)> {
        let s = self.settings;
        // Reserve a bounded amount up front; the recording grows as the run goes.
        let mut rec = Recording::new(self.names.clone(), self.units.clone(), (self.steps + 1).min(1 << 20));
        let mut row = vec![0.0; self.columns.len()];
        let record = |rec: &mut Recording, row: &mut Vec<f64>, t: f64, slots: &[f64], columns: &[usize]| {
            for (r, &c) in row.iter_mut().zip(columns) {
                *r = slots[c];
            }
            rec.push(t, row);
        };
        let mut now = std::mem::take(&mut self.slots);
        let mut prev = now.clone();
        let mut next = now.clone();
        record(&mut rec, &mut row, s.start, &now, &self.columns);
        let fresh_from_next = !s.extrapolate;
        let began = Instant::now();
        let report_every = (self.steps / 200).max(1);
        let mut failure = None;
        'steps: for k in 0..self.steps {
            let (t, t1) = (s.time(k), s.time(k + 1));
            // The step itself, as railsim run and fmpy pass it: t1 - t differs from it by
            // rounding, and an FMU that caches its exact step by h would step differently.
            let h = s.step;
            next.copy_from_slice(&now);
            for &c in &self.order {
                let node = &mut self.nodes[c];
                let stepped = node
                    .set_inputs(&now, &next, &prev, h, k == 0, fresh_from_next || !node.derivatives)
                    .and_then(|()| node.instance.do_step(t, h, true))
                    .and_then(|()| node.get_outputs(&mut next));
                if let Err(e) = stepped {
                    failure = Some(SystemError::from_fmi(Some(t), None, e));
                    break 'steps;
                }
            }
            std::mem::swap(&mut prev, &mut now);
            std::mem::swap(&mut now, &mut next);
            record(&mut rec, &mut row, t1, &now, &self.columns);
            if (k + 1) % report_every == 0 {
                progress(k + 1, self.steps);
            }
        }
        progress(rec.len() - 1, self.steps);
        let outcome = Outcome {
            recording: rec,
            order: self.order.iter().map(|&c| self.nodes[c].name.clone()).collect(),
            notes: std::mem::take(&mut self.notes),
            loop_time: began.elapsed(),
        };
        for node in &mut self.nodes {
            // Dropping an instance terminates it; an explicit call reports nothing new.
            let _ = node.instance.terminate();
        }
        match failure {
            None => Ok(outcome),
            Some(e) => Err((e, outcome)),
        }
    }
}
