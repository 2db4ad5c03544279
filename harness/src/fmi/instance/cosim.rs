//! The Co-Simulation functions: input and output derivatives, steps, statuses, and the
//! directional derivative.

use std::ptr;

use fmi_sys::fmi2::*;

use super::{FmiResult, Instance};
use crate::fmi::binding::read_string;
use crate::fmi::description::{Causality, ScalarType};
use crate::fmi::error::FmiError;
use crate::fmi::fmu::Selection;
use crate::fmi::rules;
use crate::fmi::status::{Phase, Status};

/// The kinds of `fmi2Get…Status`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
}

impl StatusKind {
    fn raw(self) -> fmi2StatusKind {
        match self {
            StatusKind::DoStepStatus => fmi2StatusKind_fmi2DoStepStatus,
            StatusKind::PendingStatus => fmi2StatusKind_fmi2PendingStatus,
            StatusKind::LastSuccessfulTime => fmi2StatusKind_fmi2LastSuccessfulTime,
            StatusKind::Terminated => fmi2StatusKind_fmi2Terminated,
        }
    }
}

impl Instance {
    /// Checks that every selected variable has `causality`.
    fn expect_causality(
        &self,
        selection: &Selection,
        function: &'static str,
        causality: Causality,
    ) -> FmiResult<()> {
        if selection.causality == Some(causality) {
            return Ok(());
        }
        for &index in &selection.indices {
            let variable = &self.shared.description.variables[index];
            if variable.causality != causality {
                return Err(FmiError::InvalidArgument {
                    function,
                    message: format!(
                        "'{}' is a {}, not a Real {causality}",
                        variable.name, variable.causality
                    ),
                });
            }
        }
        Ok(())
    }

    /// `fmi2SetRealInputDerivatives`: the `orders[i]`-th time derivative of input `i`
    /// (needs `canInterpolateInputs`).
    pub fn set_real_input_derivatives(
        &mut self,
        selection: &Selection,
        orders: &[i32],
        values: &[f64],
    ) -> FmiResult<()> {
        const F: &str = "fmi2SetRealInputDerivatives";
        self.capability(
            F,
            "canInterpolateInputs=\"true\"",
            self.shared.description.co_simulation.can_interpolate_inputs,
        )?;
        self.check_selection(selection, F, ScalarType::Real, values.len())?;
        if orders.len() != values.len() {
            return Err(FmiError::LengthMismatch {
                function: F,
                expected: values.len(),
                found: orders.len(),
            });
        }
        self.expect_causality(selection, F, Causality::Input)?;
        if let Some(order) = orders.iter().find(|&&o| o < 1) {
            return Err(FmiError::InvalidArgument {
                function: F,
                message: format!("derivative order {order} must be at least 1"),
            });
        }
        self.guard(F, rules::SET_INPUT_DERIVATIVES)?;
        if values.is_empty() {
            return Ok(());
        }
        let mark = self.mark();
        // SAFETY: live component; `refs`, `orders` and `values` all hold `len` elements.
        let raw = unsafe {
            (self.functions().fmi2SetRealInputDerivatives)(
                self.c(),
                selection.refs.as_ptr(),
                values.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.finish(F, mark, raw)
    }

    /// `fmi2GetRealOutputDerivatives` (orders up to `maxOutputDerivativeOrder`).
    pub fn get_real_output_derivatives(
        &mut self,
        selection: &Selection,
        orders: &[i32],
        out: &mut [f64],
    ) -> FmiResult<()> {
        const F: &str = "fmi2GetRealOutputDerivatives";
        let max = self
            .shared
            .description
            .co_simulation
            .max_output_derivative_order;
        self.capability(F, "maxOutputDerivativeOrder >= 1", max >= 1)?;
        self.check_selection(selection, F, ScalarType::Real, out.len())?;
        if orders.len() != out.len() {
            return Err(FmiError::LengthMismatch {
                function: F,
                expected: out.len(),
                found: orders.len(),
            });
        }
        self.expect_causality(selection, F, Causality::Output)?;
        if let Some(order) = orders.iter().find(|&&o| o < 1 || o as u32 > max) {
            return Err(FmiError::InvalidArgument {
                function: F,
                message: format!("derivative order {order} is not in 1..={max}"),
            });
        }
        self.guard(F, rules::GET_OUTPUT_DERIVATIVES)?;
        if out.is_empty() {
            return Ok(());
        }
        let mark = self.mark();
        // SAFETY: live component; `refs`, `orders` and `out` all hold `len` elements.
        let raw = unsafe {
            (self.functions().fmi2GetRealOutputDerivatives)(
                self.c(),
                selection.refs.as_ptr(),
                out.len(),
                orders.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        self.finish(F, mark, raw)
    }

    /// `fmi2DoStep` from `current_time` over `step_size` (> 0). `fmi2Discard` leaves the
    /// instance in [`Phase::StepFailed`] (see [`Self::get_real_status`] for how far it got).
    pub fn do_step(
        &mut self,
        current_time: f64,
        step_size: f64,
        no_set_fmu_state_prior: bool,
    ) -> FmiResult<()> {
        const F: &str = "fmi2DoStep";
        self.guard(F, rules::DO_STEP)?;
        Self::finite(F, "currentCommunicationPoint", current_time)?;
        if !(step_size.is_finite() && step_size > 0.0) {
            return Err(FmiError::InvalidArgument {
                function: F,
                message: format!("communicationStepSize {step_size} must be positive and finite"),
            });
        }
        if !self
            .shared
            .description
            .co_simulation
            .can_handle_variable_communication_step_size
        {
            if let Some(last) = self
                .last_step_size
                .filter(|&last| (step_size - last).abs() > 1e-9 * last)
            {
                return Err(FmiError::InvalidArgument {
                    function: F,
                    message: format!("step {step_size} after {last}: the FMU declares canHandleVariableCommunicationStepSize=\"false\""),
                });
            }
        }
        let mark = self.mark();
        // SAFETY: live component; scalar arguments only.
        let raw = unsafe {
            (self.functions().fmi2DoStep)(
                self.c(),
                current_time,
                step_size,
                fmi2Boolean::from(no_set_fmu_state_prior),
            )
        };
        match Status::from_raw(raw) {
            Status::Discard => self.phase = Phase::StepFailed,
            Status::Pending => self.phase = Phase::StepInProgress,
            _ => self.last_step_size = Some(step_size),
        }
        self.finish(F, mark, raw)
    }

    /// `fmi2CancelStep` of a pending asynchronous step.
    pub fn cancel_step(&mut self) -> FmiResult<()> {
        const F: &str = "fmi2CancelStep";
        self.guard(F, rules::CANCEL_STEP)?;
        let mark = self.mark();
        // SAFETY: live component.
        let raw = unsafe { (self.functions().fmi2CancelStep)(self.c()) };
        self.finish(F, mark, raw)?;
        self.phase = Phase::StepCanceled;
        Ok(())
    }

    /// `fmi2GetStatus`.
    pub fn get_status(&mut self, kind: StatusKind) -> FmiResult<Status> {
        const F: &str = "fmi2GetStatus";
        self.guard(F, rules::STATUS)?;
        let mut value: fmi2Status = fmi2Status_fmi2OK;
        let mark = self.mark();
        // SAFETY: live component; `value` is a valid out-pointer.
        let raw = unsafe { (self.functions().fmi2GetStatus)(self.c(), kind.raw(), &mut value) };
        self.finish(F, mark, raw)?;
        Ok(Status::from_raw(value))
    }

    /// `fmi2GetRealStatus`, e.g. [`StatusKind::LastSuccessfulTime`] after a discarded step.
    pub fn get_real_status(&mut self, kind: StatusKind) -> FmiResult<f64> {
        const F: &str = "fmi2GetRealStatus";
        self.guard(F, rules::STATUS)?;
        let mut value = 0.0;
        let mark = self.mark();
        // SAFETY: live component; `value` is a valid out-pointer.
        let raw = unsafe { (self.functions().fmi2GetRealStatus)(self.c(), kind.raw(), &mut value) };
        self.finish(F, mark, raw)?;
        Ok(value)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&mut self, kind: StatusKind) -> FmiResult<i32> {
        const F: &str = "fmi2GetIntegerStatus";
        self.guard(F, rules::STATUS)?;
        let mut value = 0;
        let mark = self.mark();
        // SAFETY: live component; `value` is a valid out-pointer.
        let raw =
            unsafe { (self.functions().fmi2GetIntegerStatus)(self.c(), kind.raw(), &mut value) };
        self.finish(F, mark, raw)?;
        Ok(value)
    }

    /// `fmi2GetBooleanStatus`, e.g. [`StatusKind::Terminated`].
    pub fn get_boolean_status(&mut self, kind: StatusKind) -> FmiResult<bool> {
        const F: &str = "fmi2GetBooleanStatus";
        self.guard(F, rules::STATUS)?;
        let mut value: fmi2Boolean = 0;
        let mark = self.mark();
        // SAFETY: live component; `value` is a valid out-pointer.
        let raw =
            unsafe { (self.functions().fmi2GetBooleanStatus)(self.c(), kind.raw(), &mut value) };
        self.finish(F, mark, raw)?;
        Ok(value != 0)
    }

    /// `fmi2GetStringStatus`, e.g. [`StatusKind::PendingStatus`].
    pub fn get_string_status(&mut self, kind: StatusKind) -> FmiResult<String> {
        const F: &str = "fmi2GetStringStatus";
        self.guard(F, rules::STATUS)?;
        let mut value: fmi2String = ptr::null();
        let mark = self.mark();
        // SAFETY: live component; `value` is a valid out-pointer.
        let raw =
            unsafe { (self.functions().fmi2GetStringStatus)(self.c(), kind.raw(), &mut value) };
        self.finish(F, mark, raw)?;
        // SAFETY: on success the FMU wrote NULL or a NUL-terminated string, copied at once.
        unsafe { read_string(value) }.ok_or_else(|| FmiError::InvalidResult {
            function: F,
            instance: self.name.clone(),
            message: "NULL string".into(),
        })
    }

    /// `fmi2GetDirectionalDerivative`: `out = (∂unknowns/∂knowns) · seed`.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &Selection,
        knowns: &Selection,
        seed: &[f64],
        out: &mut [f64],
    ) -> FmiResult<()> {
        const F: &str = "fmi2GetDirectionalDerivative";
        self.capability(
            F,
            "providesDirectionalDerivative=\"true\"",
            self.shared
                .description
                .co_simulation
                .provides_directional_derivative,
        )?;
        self.check_selection(unknowns, F, ScalarType::Real, out.len())?;
        self.check_selection(knowns, F, ScalarType::Real, seed.len())?;
        self.guard(F, rules::DIRECTIONAL_DERIVATIVE)?;
        let mark = self.mark();
        // SAFETY: live component; each reference list is as long as its value slice.
        let raw = unsafe {
            (self.functions().fmi2GetDirectionalDerivative)(
                self.c(),
                unknowns.refs.as_ptr(),
                out.len(),
                knowns.refs.as_ptr(),
                seed.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        self.finish(F, mark, raw)
    }
}
