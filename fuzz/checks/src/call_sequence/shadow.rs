//! The host's own model of the FMI 2.0 state machines, Co-Simulation
//! (standard, section 4.2.4) and Model Exchange (section 3.2.3), each from the
//! standard's table of allowed calls, not from the FMU, and the oracles for
//! which calls must succeed.

use model_description::{by_value_reference, Causality, Type};

/// An instance's state as the host tracks it. The FMU has no asynchronous
/// steps, so stepInProgress / stepFailed / stepCanceled never occur;
/// `StepComplete` is Co-Simulation's, `EventMode` and `ContinuousTime` Model Exchange's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum St {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
    EventMode,
    ContinuousTime,
}

impl St {
    /// From the code stored in serialised states (`fmi2-export/src/state.rs`;
    /// 5 is fmi2Fatal, which no state is taken in).
    pub fn from_code(code: u8) -> Option<St> {
        use St::*;
        [Some(Instantiated), Some(Initialization), Some(StepComplete), Some(Terminated), Some(Error), None, Some(EventMode), Some(ContinuousTime)].get(usize::from(code)).copied().flatten()
    }

    /// Values (fmi2Get*) can be read.
    pub fn readable(self) -> bool {
        self != St::Instantiated
    }

    /// The interface whose state machine has this state (`None`: both).
    pub fn model_exchange(self) -> Option<bool> {
        match self {
            St::StepComplete => Some(false),
            St::EventMode | St::ContinuousTime => Some(true),
            _ => None,
        }
    }
}

/// The FMI functions that take an instance, as the standard groups them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    // Co-Simulation only.
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    // Model Exchange only.
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominals,
}

impl F {
    /// Whether the standard allows the call in `s` on an instance of the
    /// interface `me` (Model Exchange or not); without it the FMU must refuse.
    /// A function of the other interface is in neither table: never allowed.
    pub fn allowed_in(self, s: St, me: bool) -> bool {
        use St::*;
        let running = if me { matches!(s, EventMode | ContinuousTime) } else { s == StepComplete };
        let after_init = running || matches!(s, Terminated | Error);
        match self {
            F::SetDebugLogging | F::Reset | F::FmuState => true,
            F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
            F::ExitInitializationMode => s == Initialization,
            F::Terminate => running,
            F::Get | F::GetDirectionalDerivative => s.readable(),
            F::Set => matches!(s, Instantiated | Initialization) || running,
            _ if !me => match self {
                F::SetRealInputDerivatives => matches!(s, Instantiated | Initialization | StepComplete),
                F::DoStep => s == StepComplete,
                F::GetRealOutputDerivatives => matches!(s, StepComplete | Terminated | Error),
                // Only in stepInProgress, which this FMU never enters.
                F::CancelStep => false,
                // stepComplete is not among the states of fmi2GetStatus in 2.0's table, but a
                // synchronous FMU may answer it; only "refused elsewhere" is checked.
                F::GetStatus => matches!(s, StepComplete | Terminated),
                _ => false,
            },
            // Model Exchange, FMI 2.0 section 3.2.3.
            F::EnterEventMode | F::SetTime => running,
            F::NewDiscreteStates | F::EnterContinuousTimeMode => s == EventMode,
            F::CompletedIntegratorStep | F::SetContinuousStates => s == ContinuousTime,
            F::GetEventIndicators | F::GetContinuousStates => s == Initialization || after_init,
            F::GetDerivatives => after_init,
            F::GetNominals => s == Instantiated || after_init,
            _ => false,
        }
    }

    /// The function's name as the FMU must log it.
    pub fn name(self, typed: &'static str) -> &'static str {
        match self {
            F::SetDebugLogging => "fmi2SetDebugLogging",
            F::SetupExperiment => "fmi2SetupExperiment",
            F::EnterInitializationMode => "fmi2EnterInitializationMode",
            F::ExitInitializationMode => "fmi2ExitInitializationMode",
            F::Terminate => "fmi2Terminate",
            F::Reset => "fmi2Reset",
            F::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            F::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            F::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            F::DoStep => "fmi2DoStep",
            F::CancelStep => "fmi2CancelStep",
            F::EnterEventMode => "fmi2EnterEventMode",
            F::NewDiscreteStates => "fmi2NewDiscreteStates",
            F::EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            F::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            F::SetTime => "fmi2SetTime",
            F::SetContinuousStates => "fmi2SetContinuousStates",
            F::GetEventIndicators => "fmi2GetEventIndicators",
            F::GetContinuousStates => "fmi2GetContinuousStates",
            F::GetDerivatives => "fmi2GetDerivatives",
            F::GetNominals => "fmi2GetNominalsOfContinuousStates",
            F::Get | F::Set | F::FmuState | F::GetStatus => typed,
        }
    }
}

/// Whether setting `value` on `vr` through the setter for `ty` in state `s`
/// is valid: a known variable of that type that may be set in `s` (inputs in
/// instantiated, initialization, stepComplete, event and continuous-time
/// mode; parameters before the end of initialisation; never outputs,
/// calculated parameters or locals, the states among them), with a value in
/// the variable's range (inputs: finite).
pub fn settable(vr: u32, ty: Type, value: f64, s: St) -> bool {
    let Some(v) = by_value_reference(vr) else { return false };
    if v.ty != ty {
        return false;
    }
    match v.causality {
        Causality::Input => value.is_finite() && matches!(s, St::Instantiated | St::Initialization | St::StepComplete | St::EventMode | St::ContinuousTime),
        Causality::Parameter => matches!(s, St::Instantiated | St::Initialization) && v.range().is_none_or(|r| declared(r, value)),
        Causality::Output | Causality::CalculatedParameter | Causality::Local => false,
    }
}

/// Whether the FMU accepts `value` for a parameter of the model's range `r`:
/// the model's range, except that a series element is declared `0 ..= RIGID`
/// (rigid is finite at the FMU; +inf, rigid inside the model, is refused).
fn declared(r: railvehicle::Range, value: f64) -> bool {
    r.contains(value) && (!r.allows_infinity() || value <= railvehicle::RIGID)
}

/// Whether `vr` is a known variable of type `ty`.
pub fn gettable(vr: u32, ty: Type) -> bool {
    by_value_reference(vr).is_some_and(|v| v.ty == ty)
}

/// Whether `vr` is a Real input (the only variables that take derivatives).
pub fn is_input(vr: u32) -> bool {
    by_value_reference(vr).is_some_and(|v| v.causality == Causality::Input)
}
