//! The FMI 2.0 state machines, Co-Simulation (standard, section 4.2.4) and
//! Model Exchange (section 3.2.3): which function may be called in which
//! state. The two interfaces share the states up to initialisation and from
//! termination on; `StepComplete` is Co-Simulation's, `EventMode` and
//! `ContinuousTimeMode` are Model Exchange's, so one mask per function serves both.

use std::fmt;

use crate::model::Interface;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    /// A function returned `fmi2Error`: only diagnostics, state restore, reset and free remain.
    Error,
    /// A function returned `fmi2Fatal`: only free remains.
    Fatal,
    /// Model Exchange: after initialisation and at events (this FMU has none).
    EventMode,
    /// Model Exchange: the master's solver integrates the continuous states.
    ContinuousTimeMode,
}

impl State {
    #[inline]
    fn bit(self) -> u16 {
        1 << (self as u16)
    }

    /// Numeric code used in serialised states.
    pub fn code(self) -> u8 {
        self as u8
    }

    /// The interface whose state machine alone has this state (`None`: both have it).
    pub fn interface(self) -> Option<Interface> {
        match self {
            State::StepComplete => Some(Interface::CoSimulation),
            State::EventMode | State::ContinuousTimeMode => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    pub fn from_code(code: u8) -> Option<State> {
        [State::Instantiated, State::InitializationMode, State::StepComplete, State::Terminated, State::Error, State::Fatal, State::EventMode, State::ContinuousTimeMode]
            .into_iter()
            .find(|s| s.code() == code)
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "InitializationMode",
            State::StepComplete => "StepComplete",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "EventMode",
            State::ContinuousTimeMode => "ContinuousTimeMode",
        })
    }
}

/// The FMI functions that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    FreeInstance,
    GetValue,
    SetValue,
    FmuState,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetDirectionalDerivative,
    // Model Exchange only.
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStates,
    GetDerivatives,
    GetNominals,
}

impl Function {
    /// States in which the function may be called.
    #[inline]
    fn allowed(self) -> u16 {
        use State::*;
        let me = EventMode.bit() | ContinuousTimeMode.bit();
        let running = StepComplete.bit() | me;
        let any = Instantiated.bit() | InitializationMode.bit() | running | Terminated.bit() | Error.bit();
        match self {
            Function::SetDebugLogging | Function::Reset | Function::FmuState => any,
            Function::FreeInstance => any | Fatal.bit(),
            Function::SetupExperiment | Function::EnterInitializationMode => Instantiated.bit(),
            Function::ExitInitializationMode => InitializationMode.bit(),
            Function::Terminate => running,
            Function::DoStep => StepComplete.bit(),
            // Only in stepInProgress, which this FMU (never asynchronous) never enters.
            Function::CancelStep => 0,
            Function::GetValue | Function::GetDirectionalDerivative => InitializationMode.bit() | running | Terminated.bit() | Error.bit(),
            // Parameters only before initialisation (checked per variable), inputs at any time.
            Function::SetValue => Instantiated.bit() | InitializationMode.bit() | running,
            Function::SetRealInputDerivatives => Instantiated.bit() | InitializationMode.bit() | StepComplete.bit(),
            Function::GetRealOutputDerivatives => StepComplete.bit() | Terminated.bit() | Error.bit(),
            Function::GetStatus => StepComplete.bit() | Terminated.bit(),
            Function::EnterEventMode | Function::SetTime => me,
            Function::NewDiscreteStates | Function::EnterContinuousTimeMode => EventMode.bit(),
            Function::CompletedIntegratorStep | Function::SetContinuousStates => ContinuousTimeMode.bit(),
            Function::GetContinuousStates => InitializationMode.bit() | me | Terminated.bit() | Error.bit(),
            Function::GetDerivatives => me | Terminated.bit() | Error.bit(),
            Function::GetNominals => Instantiated.bit() | me | Terminated.bit() | Error.bit(),
        }
    }

    #[inline]
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed() & state.bit() != 0
    }

    /// Whether the function is in the table of `interface`: the states the
    /// two share (instantiated, terminated, error) would otherwise let
    /// `fmi2GetNominalsOfContinuousStates` into Co-Simulation or
    /// `fmi2SetRealInputDerivatives` into Model Exchange.
    #[inline]
    pub fn serves(self, interface: Interface) -> bool {
        use Function::*;
        match self {
            SetRealInputDerivatives | GetRealOutputDerivatives | DoStep | CancelStep | GetStatus => interface == Interface::CoSimulation,
            EnterEventMode | NewDiscreteStates | EnterContinuousTimeMode | CompletedIntegratorStep | SetTime | SetContinuousStates | GetContinuousStates | GetDerivatives | GetNominals => {
                interface == Interface::ModelExchange
            }
            _ => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{Function as F, State as S};

    /// The Model Exchange rows of the standard's table (FMI 2.0, 3.2.3) next
    /// to Co-Simulation's: one mask per function serves both.
    #[test]
    fn model_exchange_calls_are_allowed_where_the_standard_allows_them() {
        let only = |f: F, states: &[S]| {
            let all = [S::Instantiated, S::InitializationMode, S::StepComplete, S::Terminated, S::Error, S::Fatal, S::EventMode, S::ContinuousTimeMode];
            all.iter().all(|&s| f.allowed_in(s) == states.contains(&s))
        };
        assert!(only(F::SetContinuousStates, &[S::ContinuousTimeMode]));
        assert!(only(F::CompletedIntegratorStep, &[S::ContinuousTimeMode]));
        assert!(only(F::NewDiscreteStates, &[S::EventMode]));
        assert!(only(F::EnterContinuousTimeMode, &[S::EventMode]));
        assert!(only(F::SetTime, &[S::EventMode, S::ContinuousTimeMode]));
        assert!(only(F::EnterEventMode, &[S::EventMode, S::ContinuousTimeMode]));
        assert!(only(F::DoStep, &[S::StepComplete]), "no fmi2DoStep in Model Exchange");
        assert!(only(F::Terminate, &[S::StepComplete, S::EventMode, S::ContinuousTimeMode]));
        assert!(F::GetNominals.allowed_in(S::Instantiated) && !F::GetDerivatives.allowed_in(S::Instantiated));
        assert!(F::SetValue.allowed_in(S::ContinuousTimeMode) && F::GetValue.allowed_in(S::EventMode));
        assert!((0..8).all(|c| S::from_code(c).is_some_and(|s| s.code() == c)), "every state survives serialisation");
    }

    /// Each interface's functions only: the shared states admit no function of the other table.
    #[test]
    fn the_functions_of_one_interface_are_refused_by_the_other() {
        use crate::model::Interface::{CoSimulation as Cs, ModelExchange as Me};
        assert!(F::GetNominals.serves(Me) && !F::GetNominals.serves(Cs), "allowed in Instantiated, but Model Exchange only");
        assert!(F::SetRealInputDerivatives.serves(Cs) && !F::SetRealInputDerivatives.serves(Me));
        assert!(!F::GetRealOutputDerivatives.serves(Me) && !F::GetStatus.serves(Me) && !F::GetContinuousStates.serves(Cs));
        assert!(F::GetDirectionalDerivative.serves(Cs) && F::GetDirectionalDerivative.serves(Me) && F::FmuState.serves(Me));
        assert_eq!((S::EventMode.interface(), S::StepComplete.interface(), S::Terminated.interface()), (Some(Me), Some(Cs), None));
    }
}
