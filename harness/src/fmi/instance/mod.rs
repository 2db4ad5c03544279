//! [`Instance`]: one FMU instance behind a safe interface. Every call is checked against the
//! FMI 2.0 state machine and the variables' causality and variability before it reaches the
//! FMU; the returned status becomes a `Result` naming the function.

use std::collections::HashMap;
use std::ffi::{c_void, CString};
use std::ptr::{self, NonNull};
use std::sync::atomic::Ordering;
use std::sync::Arc;

use fmi_sys::fmi2::*;

use super::binding::Functions;
use super::description::ScalarType;
use super::error::FmiError;
use super::fmu::{Fmu, Selection, Shared};
use super::log::{Capture, LogMessage};
use super::rules;
use super::status::{Phase, PhaseSet, Status};

mod cosim;
mod lifecycle;
mod states;
mod values;

pub use cosim::StatusKind;
use states::SavedState;
pub use states::{FmuState, SerializedFmuState};

pub type FmiResult<T> = Result<T, FmiError>;

extern "C" {
    // The C library's allocator, handed to the FMU as allocateMemory/freeMemory (FMI 2.0
    // specifies calloc semantics).
    fn calloc(nobj: usize, size: usize) -> *mut c_void;
    fn free(obj: *mut c_void);
}

/// Options of `fmi2Instantiate`, and whether to capture the instance's log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InstanceOptions {
    pub visible: bool,
    /// The FMU's debug logging (`loggingOn`); errors are logged by FMUs regardless.
    pub logging_on: bool,
    /// Keep this instance's messages (needs [`super::log::install`]).
    pub capture_log: bool,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        InstanceOptions {
            visible: false,
            logging_on: false,
            capture_log: true,
        }
    }
}

/// One instance of an FMU; not shareable between threads, but it may move to another thread.
pub struct Instance {
    component: NonNull<c_void>,
    shared: Arc<Shared>,
    name: String,
    phase: Phase,
    warnings: u64,
    last_step_size: Option<f64>,
    capture: Option<Capture>,
    states: HashMap<u64, SavedState>,
    next_state: u64,
    id: u64,
    /// Scratch for the fmi2Boolean conversions.
    booleans: Vec<fmi2Boolean>,
    // The FMU may keep these pointers: they live as long as the instance.
    _callbacks: Box<fmi2CallbackFunctions>,
    _c_name: CString,
}

// SAFETY: the component is only touched through `&mut self`, so never from two threads at
// once, which is all FMI 2.0 asks of a host (an instance's functions are not called
// concurrently); the saved-state pointers are likewise used only through `&mut self`.
unsafe impl Send for Instance {}

impl Instance {
    pub(crate) fn new(
        shared: Arc<Shared>,
        name: &str,
        options: &InstanceOptions,
    ) -> FmiResult<Instance> {
        if shared.fatal.load(Ordering::Acquire) {
            return Err(FmiError::Poisoned {
                instance: name.to_owned(),
            });
        }
        let c_name = CString::new(name).map_err(|_| FmiError::InvalidArgument {
            function: "fmi2Instantiate",
            message: format!("instance name {name:?} contains a NUL character"),
        })?;
        let guid = CString::new(shared.description.guid.as_str()).map_err(|_| {
            FmiError::InvalidArgument {
                function: "fmi2Instantiate",
                message: "the GUID contains a NUL character".into(),
            }
        })?;
        let previous = shared.live_instances.fetch_add(1, Ordering::AcqRel);
        if previous > 0
            && shared
                .description
                .co_simulation
                .can_be_instantiated_only_once_per_process
        {
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(FmiError::OnlyOneInstance {
                model: shared.description.model_name.clone(),
            });
        }
        let capture = options.capture_log.then(|| Capture::register(name));
        let mark = capture.as_ref().map_or(0, Capture::mark);
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: super::callback::logger(),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        });
        // SAFETY: every string is NUL-terminated and outlives the instance (`_c_name`, the
        // resource URI in `shared`; the GUID is only read during the call), `callbacks` is
        // boxed and kept for the instance's lifetime, and the function pointers in it are
        // valid for the whole process.
        let component = unsafe {
            (shared.binding.functions.fmi2Instantiate)(
                c_name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                shared.resource_uri.as_ptr(),
                &*callbacks,
                fmi2Boolean::from(options.visible),
                fmi2Boolean::from(options.logging_on),
            )
        };
        let Some(component) = NonNull::new(component) else {
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            let messages = capture
                .as_ref()
                .map(|c| c.fmu_messages_since(mark))
                .unwrap_or_default();
            return Err(FmiError::InstantiateFailed {
                instance: name.to_owned(),
                model: shared.description.model_name.clone(),
                messages,
            });
        };
        static NEXT_INSTANCE: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
        Ok(Instance {
            component,
            shared,
            name: name.to_owned(),
            phase: Phase::Instantiated,
            warnings: 0,
            last_step_size: None,
            capture,
            states: HashMap::new(),
            next_state: 1,
            id: NEXT_INSTANCE.fetch_add(1, Ordering::Relaxed),
            booleans: Vec::new(),
            _callbacks: callbacks,
            _c_name: c_name,
        })
    }

    // -----------------------------------------------------------------------------------------
    // State, log and checks
    // -----------------------------------------------------------------------------------------

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The FMU this is an instance of.
    pub fn fmu(&self) -> Fmu {
        Fmu {
            shared: Arc::clone(&self.shared),
        }
    }

    /// How many calls returned `fmi2Warning` so far.
    pub fn warnings(&self) -> u64 {
        self.warnings
    }

    /// The captured messages (empty unless capturing with the logger installed).
    pub fn log_messages(&self) -> Vec<LogMessage> {
        self.capture
            .as_ref()
            .map(Capture::messages)
            .unwrap_or_default()
    }

    /// The captured messages, emptying the buffer.
    pub fn take_log_messages(&mut self) -> Vec<LogMessage> {
        self.capture.as_ref().map(Capture::take).unwrap_or_default()
    }

    #[inline]
    fn functions(&self) -> &Functions {
        &self.shared.binding.functions
    }

    #[inline]
    fn c(&self) -> fmi2Component {
        self.component.as_ptr()
    }

    #[inline]
    fn mark(&self) -> u64 {
        self.capture.as_ref().map_or(0, Capture::mark)
    }

    /// Refuses every call once an instance of the FMU returned `fmi2Fatal`.
    #[inline]
    fn alive(&self) -> FmiResult<()> {
        if self.phase == Phase::Fatal || self.shared.fatal.load(Ordering::Relaxed) {
            return Err(FmiError::Poisoned {
                instance: self.name.clone(),
            });
        }
        Ok(())
    }

    /// Refuses the call unless the phase allows it and no instance of the FMU is fatal.
    #[inline]
    fn guard(&self, function: &'static str, allowed: PhaseSet) -> FmiResult<()> {
        self.alive()?;
        if !allowed.contains(self.phase) {
            return Err(FmiError::IllegalCall {
                function,
                instance: self.name.clone(),
                phase: self.phase,
                allowed,
            });
        }
        Ok(())
    }

    /// Turns a returned status into a result, updating the phase and the warning count.
    /// `fmi2OK`, the answer of nearly every call, is decided inline.
    #[inline]
    fn finish(&mut self, function: &'static str, mark: u64, raw: fmi2Status) -> FmiResult<()> {
        if raw == fmi2Status_fmi2OK {
            return Ok(());
        }
        self.finish_other(function, mark, raw)
    }

    #[cold]
    fn finish_other(&mut self, function: &'static str, mark: u64, raw: fmi2Status) -> FmiResult<()> {
        let status = Status::from_raw(raw);
        match status {
            Status::Ok => return Ok(()),
            Status::Warning => {
                self.warnings += 1;
                log::warn!(target: self.name.as_str(), "{function} returned fmi2Warning");
                return Ok(());
            }
            Status::Discard | Status::Pending => {}
            Status::Error | Status::Invalid(_) => self.phase = Phase::Error,
            Status::Fatal => {
                self.phase = Phase::Fatal;
                self.shared.fatal.store(true, Ordering::Release);
            }
        }
        log::error!(target: self.name.as_str(), "{function} returned {status}");
        let messages = self
            .capture
            .as_ref()
            .map(|c| c.fmu_messages_since(mark))
            .unwrap_or_default();
        Err(FmiError::Call {
            function,
            instance: self.name.clone(),
            status,
            messages,
        })
    }

    fn capability(
        &self,
        function: &'static str,
        capability: &'static str,
        present: bool,
    ) -> FmiResult<()> {
        if present {
            Ok(())
        } else {
            Err(FmiError::NotCapable {
                function,
                capability,
                model: self.shared.description.model_name.clone(),
            })
        }
    }

    /// The selection is from this FMU, of the function's type, and as long as the values.
    #[inline]
    fn check_selection(
        &self,
        selection: &Selection,
        function: &'static str,
        wanted: ScalarType,
        n: usize,
    ) -> FmiResult<()> {
        if selection.fmu_id != self.shared.id {
            return Err(FmiError::Foreign { what: "selection" });
        }
        if selection.base.is_some_and(|b| b != wanted) {
            let variable = &self.shared.description.variables[selection.indices[0]];
            return Err(FmiError::WrongType {
                name: variable.name.clone(),
                expected: wanted,
                actual: variable.scalar_type(),
            });
        }
        if n != selection.len() {
            return Err(FmiError::LengthMismatch {
                function,
                expected: selection.len(),
                found: n,
            });
        }
        Ok(())
    }

    #[inline]
    fn check_set(
        &self,
        selection: &Selection,
        function: &'static str,
        wanted: ScalarType,
        n: usize,
    ) -> FmiResult<()> {
        self.check_selection(selection, function, wanted, n)?;
        self.guard(function, rules::SET_VALUES)?;
        if selection.settable.contains(self.phase) {
            return Ok(());
        }
        let description = &self.shared.description;
        let refused = selection
            .indices
            .iter()
            .map(|&i| &description.variables[i])
            .find(|v| !rules::settable_in(v).contains(self.phase))
            .unwrap_or(&description.variables[selection.indices[0]]);
        Err(FmiError::NotSettable {
            name: refused.name.clone(),
            causality: refused.causality,
            variability: refused.variability,
            initial: refused.initial,
            phase: self.phase,
            allowed: rules::settable_in(refused),
        })
    }

    #[inline]
    fn check_get(
        &self,
        selection: &Selection,
        function: &'static str,
        wanted: ScalarType,
        n: usize,
    ) -> FmiResult<()> {
        self.check_selection(selection, function, wanted, n)?;
        self.alive()?;
        if rules::GET_VALUES.contains(self.phase) {
            return Ok(());
        }
        let name = selection.indices.first().map_or_else(String::new, |&i| {
            self.shared.description.variables[i].name.clone()
        });
        Err(FmiError::NotGettable {
            name,
            phase: self.phase,
        })
    }

    fn finite(function: &'static str, what: &str, value: f64) -> FmiResult<()> {
        if value.is_finite() {
            Ok(())
        } else {
            Err(FmiError::InvalidArgument {
                function,
                message: format!("{what} = {value} is not finite"),
            })
        }
    }
}

impl Drop for Instance {
    /// Terminates an initialised instance, frees its saved states and the instance, the way
    /// a host ends a simulation. After `fmi2Fatal` nothing is called: the standard forbids it.
    fn drop(&mut self) {
        if self.phase != Phase::Fatal && !self.shared.fatal.load(Ordering::Acquire) {
            if matches!(
                self.phase,
                Phase::Initialized | Phase::StepFailed | Phase::StepCanceled
            ) {
                // SAFETY: live component; terminating from these phases is allowed.
                let raw = unsafe { (self.functions().fmi2Terminate)(self.c()) };
                if !Status::from_raw(raw).is_success() {
                    log::warn!(target: self.name.as_str(), "fmi2Terminate while dropping returned {}", Status::from_raw(raw));
                }
            }
            for (_, mut saved) in self.states.drain() {
                // SAFETY: live component; each saved state is freed exactly once (drained).
                unsafe {
                    (self.shared.binding.functions.fmi2FreeFMUstate)(
                        self.component.as_ptr(),
                        &mut saved.pointer,
                    )
                };
            }
            // SAFETY: the component came from fmi2Instantiate and is freed exactly once, here.
            unsafe { (self.functions().fmi2FreeInstance)(self.c()) };
        }
        self.shared.live_instances.fetch_sub(1, Ordering::AcqRel);
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("model", &self.shared.description.model_name)
            .field("phase", &self.phase)
            .field("warnings", &self.warnings)
            .finish_non_exhaustive()
    }
}
