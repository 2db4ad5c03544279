//! What a model provides to become an FMU: the [`Model`] trait. The model
//! knows nothing of FMI calls, pointers or the state machine; the shell hands
//! it checked values and the [`Signals`] (time and inputs) it keeps itself.

use crate::snapshot::{Reader, Writer};
use crate::state::State;
use crate::variable::{Description, Variable};

/// Why a call was refused; the text names the variable or argument, its value
/// and what is allowed.
pub type CallError = String;

/// A call that succeeded, possibly with a warning to log.
#[derive(Debug, Clone, PartialEq)]
pub enum Success {
    Ok,
    Warning(String),
}

/// What the shell keeps for every model: time and the Real inputs (in table
/// order), with the first derivatives the master gave for the next step.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    pub start_time: f64,
    pub time: f64,
    pub inputs: Vec<f64>,
    /// From `fmi2SetRealInputDerivatives`, for the next step only.
    pub slopes: Option<Vec<f64>>,
}

impl Signals {
    /// At time 0 with every input at its start value.
    pub fn start<B>(variables: &[Variable<B>]) -> Signals {
        let inputs = variables.iter().filter(|v| v.causality == crate::Causality::Input).map(|v| v.start.unwrap_or(0.0)).collect();
        Signals { start_time: 0.0, time: 0.0, inputs, slopes: None }
    }

    /// The default byte form: inputs, slopes (flag + values), start time, time.
    pub fn encode(&self, w: &mut Writer) {
        w.f64s(&self.inputs);
        match &self.slopes {
            Some(s) => {
                w.u8(1);
                w.f64s(s);
            }
            None => w.u8(0),
        }
        w.f64(self.start_time);
        w.f64(self.time);
    }

    /// Reads what [`Signals::encode`] wrote, for `n` inputs.
    pub fn decode(r: &mut Reader, n: usize) -> Result<Signals, String> {
        let inputs = r.f64_vec(n)?;
        let slopes = if r.bool()? { Some(r.f64_vec(n)?) } else { None };
        Ok(Signals { inputs, slopes, start_time: r.f64()?, time: r.f64()? })
    }

    /// Whether every number is finite (a restored state must be).
    pub fn is_finite(&self) -> bool {
        self.inputs.iter().chain(self.slopes.iter().flatten()).chain([&self.start_time, &self.time]).all(|v| v.is_finite())
    }
}

/// The changes [`Model::set`] takes for `vrs[i]` = `values[i]` (checked references).
pub fn changes<'a, B>(variables: &'a [Variable<B>], vrs: &[u32], values: &[f64]) -> Vec<(&'a Variable<B>, f64)> {
    vrs.iter().zip(values).map(|(&vr, &value)| (&variables[vr as usize], value)).collect()
}

/// One `fmi2DoStep` from `t0` to `t0 + h`: the inputs are
/// `inputs + (t − t0) · slopes` (FOH) or held (ZOH, `slopes = None`).
pub struct Step<'a> {
    pub t0: f64,
    pub h: f64,
    pub inputs: &'a [f64],
    pub slopes: Option<&'a [f64]>,
    /// The inputs at `t0 + h` (equal to `inputs` under ZOH).
    pub inputs_end: &'a [f64],
}

/// The interface an instance was made for (`fmuType` of `fmi2Instantiate`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    /// The interface as the standard names it, for messages.
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }
}

/// A model made an FMU by [`crate::export_fmu!`].
///
/// Contract: every method that returns `Err` leaves the model as it was, so
/// that a refused call changes nothing.
pub trait Model: Sized + Send + 'static {
    /// What each variable is bound to in the model.
    type Binding: Copy + std::fmt::Debug + PartialEq + Send + Sync + 'static;
    /// Everything an FMU state holds of the model.
    type Saved: Clone + Send + 'static;

    /// The FMU's description and variable table (built per load of the library).
    fn describe() -> Description<Self::Binding>;

    /// A new instance with every start value (also after `fmi2Reset`);
    /// `variables` is the table of [`Model::describe`], shared by the instances.
    fn new(variables: &[Variable<Self::Binding>]) -> Self;

    /// The value of a parameter, calculated parameter or output now (the
    /// shell answers for inputs).
    fn get(&mut self, variable: &Variable<Self::Binding>, signals: &Signals) -> Result<f64, CallError>;

    /// Several values in one call (`fmi2GetReal` of many references, known
    /// and of one type, checked by the shell): `out[i]` for `vrs[i]`, an index
    /// into `variables`. Inputs are left to the shell, which writes them
    /// afterwards. `list` numbers the list: the same number as in the
    /// previous call means the same `vrs` (a model may keep what it worked
    /// out for them). The default asks [`Model::get`] for each; a model that
    /// computes its outputs together reads them from that once.
    fn get_many(&mut self, variables: &[Variable<Self::Binding>], vrs: &[u32], _list: u64, signals: &Signals, out: &mut [f64]) -> Result<(), CallError> {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = &variables[vr as usize];
            if v.causality != crate::Causality::Input {
                *o = self.get(v, signals)?;
            }
        }
        Ok(())
    }

    /// Takes parameters and inputs that passed the shell's checks (causality,
    /// state, range, finite inputs), all together; `signals` holds the inputs
    /// as they will be if this succeeds.
    fn set(&mut self, changes: &[(&Variable<Self::Binding>, f64)], signals: &Signals) -> Result<(), CallError>;

    /// [`Model::set`] when every change is an input (`vrs[i]` takes
    /// `values[i]`, all checked), the master's call of every step; `signals`
    /// holds them already. Same contract and messages; the default lists the
    /// changes for [`Model::set`], a model may answer without that list.
    fn set_inputs(&mut self, variables: &[Variable<Self::Binding>], vrs: &[u32], values: &[f64], signals: &Signals) -> Result<(), CallError> {
        self.set(&changes(variables, vrs, values), signals)
    }

    /// The value of a String parameter (only called for String variables;
    /// the default serves models that have none).
    fn get_string(&mut self, variable: &Variable<Self::Binding>) -> Result<String, CallError> {
        Err(format!("variable {} has no String value", variable.name))
    }

    /// Takes String parameters that passed the shell's checks (type,
    /// causality, state), all together.
    fn set_strings(&mut self, changes: &[(&Variable<Self::Binding>, &str)]) -> Result<(), CallError> {
        match changes.first() {
            None => Ok(()),
            Some((v, _)) => Err(format!("variable {} cannot take a String", v.name)),
        }
    }

    /// `maxOutputDerivativeOrder`: the highest time derivative of the outputs
    /// the model gives through `fmi2GetRealOutputDerivatives`; default none.
    fn max_output_derivative_order() -> u32 {
        0
    }

    /// The `order`-th time derivative (1 ≤ order ≤ the maximum, checked by
    /// the shell) of `variable`, an output, now.
    fn output_derivative(&mut self, variable: &Variable<Self::Binding>, _order: u32, _signals: &Signals) -> Result<f64, CallError> {
        Err(format!("variable {} has no derivative (maxOutputDerivativeOrder = 0)", variable.name))
    }

    /// The FMU's `resources/` folder, from `fmuResourceLocation` at
    /// instantiation (and again after `fmi2Reset`); default: not needed.
    fn set_resource_folder(&mut self, _folder: &std::path::Path) {}

    /// `fmi2ExitInitializationMode`: the run starts at `signals.start_time`.
    fn exit_initialization(&mut self, signals: &Signals) -> Result<Success, CallError>;

    /// `fmi2DoStep`; afterwards the shell moves the inputs to `step.inputs_end`.
    fn do_step(&mut self, step: &Step) -> Result<(), CallError>;

    /// The model's part of an FMU state.
    fn capture(&self) -> Self::Saved;
    fn restore(&mut self, saved: &Self::Saved);

    /// The byte form of a state after the shell's header (GUID, state code).
    /// The model writes the signals where its format wants them, usually with
    /// [`Signals::encode`].
    fn encode(saved: &Self::Saved, signals: &Signals, w: &mut Writer);

    /// Reads what [`Model::encode`] wrote for a state in FMI state `state`,
    /// refusing anything a restore could not use; `n_inputs` inputs.
    fn decode(r: &mut Reader, state: State, n_inputs: usize) -> Result<(Self::Saved, Signals), String>;

    /// For `ModelStructure`: each output's value reference with the value
    /// references of the inputs it depends on directly. Default: every input.
    fn output_dependencies(variables: &[Variable<Self::Binding>]) -> Vec<(u32, Vec<u32>)> {
        let inputs: Vec<u32> = variables.iter().filter(|v| v.causality == crate::Causality::Input).map(|v| v.value_reference).collect();
        variables.iter().filter(|v| v.causality == crate::Causality::Output).map(|v| (v.value_reference, inputs.clone())).collect()
    }

    /// The body of `documentation/index.html` (HTML); the shell adds the variable list.
    fn documentation() -> String;

    // Model Exchange, optional: a model that gives it declares its continuous
    // states in the table ([`crate::TableBuilder::state`]) and implements these.

    /// Whether the FMU offers Model Exchange (`<ModelExchange>` beside `<CoSimulation>`).
    fn model_exchange() -> bool {
        false
    }

    /// The interface of this instance, told after `fmi2Instantiate` and `fmi2Reset`.
    fn set_interface(&mut self, _interface: Interface) {}

    /// The continuous states, in the order of the table's derivatives.
    fn continuous_states(&mut self, _signals: &Signals, _out: &mut [f64]) -> Result<(), CallError> {
        Err("this FMU has no continuous states (Co-Simulation only)".into())
    }

    /// Takes the master's continuous states (finite, checked by the shell).
    fn set_continuous_states(&mut self, _x: &[f64], _signals: &Signals) -> Result<(), CallError> {
        Err("this FMU has no continuous states (Co-Simulation only)".into())
    }

    /// The state derivatives now.
    fn derivatives(&mut self, _signals: &Signals, _out: &mut [f64]) -> Result<(), CallError> {
        Err("this FMU has no continuous states (Co-Simulation only)".into())
    }

    /// The master moved time on (`fmi2SetTime`; `signals.time` is the new
    /// time); `Err` when the model cannot be at that time (nothing changed).
    fn set_time(&mut self, _signals: &Signals) -> Result<(), CallError> {
        Ok(())
    }

    /// For `ModelStructure`: each state derivative's value reference with
    /// the states and inputs it depends on. Default: none (no Model Exchange).
    fn derivative_dependencies(_variables: &[Variable<Self::Binding>]) -> Vec<(u32, Vec<u32>)> {
        Vec::new()
    }

    /// `providesDirectionalDerivative`: whether [`Model::directional_derivative`] is given.
    fn provides_directional_derivative() -> bool {
        false
    }

    /// `fmi2GetDirectionalDerivative`: `out[i]` = Σ_j ∂unknowns[i]/∂knowns[j] · seed_j,
    /// now; unknowns are outputs or state derivatives, knowns inputs or
    /// states (checked by the shell against the interface).
    fn directional_derivative(&mut self, _unknowns: &[&Variable<Self::Binding>], _knowns: &[(&Variable<Self::Binding>, f64)], _signals: &Signals, _out: &mut [f64]) -> Result<(), CallError> {
        Err("directional derivatives are not provided (providesDirectionalDerivative = false)".into())
    }
}
