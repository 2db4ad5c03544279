//! The host's own model of the FMI 2.0 Co-Simulation state machine (standard,
//! section 4.2.4, table of allowed calls), written from the standard, not
//! from the FMU, and the oracles for which calls must succeed.

use model_description::{by_value_reference, Causality, Type};

/// An instance's state as the host tracks it. The FMU has no asynchronous
/// steps, so stepInProgress / stepFailed / stepCanceled never occur.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum St {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
}

impl St {
    /// From the code stored in serialised states (`fmi2-export/src/state.rs`).
    pub fn from_code(code: u8) -> Option<St> {
        [St::Instantiated, St::Initialization, St::StepComplete, St::Terminated, St::Error].get(usize::from(code)).copied()
    }

    /// Values (fmi2Get*) can be read.
    pub fn readable(self) -> bool {
        matches!(self, St::Initialization | St::StepComplete | St::Terminated | St::Error)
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
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    GetDirectionalDerivative,
    DoStep,
    CancelStep,
    GetStatus,
}

impl F {
    /// Whether the standard allows the call in `s` (without it the FMU must refuse).
    pub fn allowed_in(self, s: St) -> bool {
        use St::*;
        match self {
            F::SetDebugLogging | F::Reset | F::FmuState => true,
            F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
            F::ExitInitializationMode => s == Initialization,
            F::Terminate | F::DoStep => s == StepComplete,
            F::Get | F::GetDirectionalDerivative => s.readable(),
            F::Set | F::SetRealInputDerivatives => matches!(s, Instantiated | Initialization | StepComplete),
            F::GetRealOutputDerivatives => matches!(s, StepComplete | Terminated | Error),
            // Only in stepInProgress, which this FMU never enters.
            F::CancelStep => false,
            // stepComplete is not among the states of fmi2GetStatus in 2.0's table, but a
            // synchronous FMU may answer it; only "refused elsewhere" is checked.
            F::GetStatus => matches!(s, StepComplete | Terminated),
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
            F::Get | F::Set | F::FmuState | F::GetStatus => typed,
        }
    }
}

/// Whether setting `value` on `vr` through the setter for `ty` in state `s`
/// is valid: a known variable of that type that may be set in `s` (inputs in
/// instantiated, initialization and stepComplete; parameters before the end
/// of initialisation; never outputs or calculated parameters), with a value
/// in the variable's range (inputs: finite).
pub fn settable(vr: u32, ty: Type, value: f64, s: St) -> bool {
    let Some(v) = by_value_reference(vr) else { return false };
    if v.ty != ty {
        return false;
    }
    match v.causality {
        Causality::Input => value.is_finite() && matches!(s, St::Instantiated | St::Initialization | St::StepComplete),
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
