//! The FMI 3.0 state machine (standard 3.0, sections 3.2 Model Exchange and
//! 4.2 Co-Simulation) over the states the reused instance keeps
//! ([`fmi2_export::State`]): FMI 3.0's Step Mode is the instance's
//! `StepComplete`, the other states carry their names over. Event-free: no
//! Configuration, Reconfiguration, Clock Activation or Intermediate Update Mode.

use fmi2_export::State;

/// FMI 3.0's name of a state, for messages.
pub fn name(state: State) -> &'static str {
    match state {
        State::Instantiated => "Instantiated",
        State::InitializationMode => "Initialization Mode",
        State::StepComplete => "Step Mode",
        State::EventMode => "Event Mode",
        State::ContinuousTimeMode => "Continuous-Time Mode",
        State::Terminated => "Terminated",
        State::Error => "Error",
        State::Fatal => "Fatal",
    }
}

fn bit(state: State) -> u16 {
    1 << state.code()
}

/// The FMI 3.0 functions that take an instance, grouped by where they may be called.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValue,
    SetValue,
    FmuState,
    /// `fmi3GetDirectionalDerivative`, `fmi3GetAdjointDerivative`.
    Derivatives,
    /// Functions this FMU never offers (clocks, configuration, …): refused in every state with their reason.
    Unsupported,
    // Co-Simulation.
    DoStep,
    GetOutputDerivatives,
    // Model Exchange.
    EnterEventMode,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStates,
    GetDerivatives,
    GetNominals,
    /// `fmi3GetNumberOfContinuousStates`, `fmi3GetNumberOfEventIndicators`, `fmi3GetEventIndicators`.
    Structure,
}

impl Function {
    fn allowed(self) -> u16 {
        use State::*;
        let me = bit(EventMode) | bit(ContinuousTimeMode);
        let running = bit(StepComplete) | me;
        let any = bit(Instantiated) | bit(InitializationMode) | running | bit(Terminated) | bit(Error);
        match self {
            Function::SetDebugLogging | Function::Reset | Function::FmuState | Function::Unsupported => any,
            Function::EnterInitializationMode => bit(Instantiated),
            Function::ExitInitializationMode => bit(InitializationMode),
            Function::Terminate => running,
            Function::GetValue | Function::Derivatives => bit(InitializationMode) | running | bit(Terminated) | bit(Error),
            // Parameters only before initialisation (checked per variable), inputs at any time.
            Function::SetValue => bit(Instantiated) | bit(InitializationMode) | running,
            Function::DoStep => bit(StepComplete),
            Function::GetOutputDerivatives => bit(StepComplete) | bit(Terminated) | bit(Error),
            Function::EnterEventMode => me,
            Function::SetTime => me,
            Function::UpdateDiscreteStates | Function::EnterContinuousTimeMode => bit(EventMode),
            Function::CompletedIntegratorStep | Function::SetContinuousStates => bit(ContinuousTimeMode),
            Function::GetContinuousStates => bit(InitializationMode) | me | bit(Terminated) | bit(Error),
            Function::GetDerivatives => me | bit(Terminated) | bit(Error),
            Function::GetNominals | Function::Structure => bit(Instantiated) | bit(InitializationMode) | me | bit(Terminated) | bit(Error),
        }
    }

    pub fn allowed_in(self, state: State) -> bool {
        self.allowed() & bit(state) != 0
    }
}

#[cfg(test)]
mod tests {
    use super::{Function as F, State as S};

    const ALL: [S; 8] = [S::Instantiated, S::InitializationMode, S::StepComplete, S::Terminated, S::Error, S::Fatal, S::EventMode, S::ContinuousTimeMode];

    fn only(f: F, states: &[S]) -> bool {
        ALL.iter().all(|&s| f.allowed_in(s) == states.contains(&s))
    }

    /// Rows of the standard's tables (FMI 3.0, 3.2 and 4.2) for an event-free FMU.
    #[test]
    fn calls_are_allowed_where_the_fmi3_state_machine_allows_them() {
        assert!(only(F::DoStep, &[S::StepComplete]), "fmi3DoStep in Step Mode only");
        assert!(only(F::EnterInitializationMode, &[S::Instantiated]));
        assert!(only(F::ExitInitializationMode, &[S::InitializationMode]));
        assert!(only(F::UpdateDiscreteStates, &[S::EventMode]));
        assert!(only(F::EnterContinuousTimeMode, &[S::EventMode]));
        assert!(only(F::SetContinuousStates, &[S::ContinuousTimeMode]));
        assert!(only(F::CompletedIntegratorStep, &[S::ContinuousTimeMode]));
        assert!(only(F::Terminate, &[S::StepComplete, S::EventMode, S::ContinuousTimeMode]));
        assert!(!F::GetValue.allowed_in(S::Instantiated) && F::GetValue.allowed_in(S::Terminated));
        assert!(!F::SetValue.allowed_in(S::Terminated) && F::SetValue.allowed_in(S::StepComplete));
        // After fmi3Fatal only fmi3FreeInstance (which takes no guard).
        assert!([F::Reset, F::FmuState, F::GetValue, F::SetDebugLogging, F::Unsupported].iter().all(|f| !f.allowed_in(S::Fatal)));
    }

    #[test]
    fn states_carry_fmi3_names() {
        assert_eq!(super::name(S::StepComplete), "Step Mode");
        assert_eq!(super::name(S::ContinuousTimeMode), "Continuous-Time Mode");
    }
}
