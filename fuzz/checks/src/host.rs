//! A minimal FMI 2.0 host over the FMU's exported C functions, exactly as an
//! importer calls them: either the functions linked into this process (the
//! FMU crate is also an rlib; fuzzing and the regression tests) or those of a
//! shared library loaded at run time (the memcheck host, on the shipped `.so`).
//!
//! The logger is a real C-variadic function (`c/logger.c`): it formats the
//! message with `vsnprintf` and hands it to [`fuzz_checks_record`], which
//! checks the FMU's side of the logging contract (non-NULL instance name and
//! category, a known category, the `"%s"` format) and keeps the message.

use std::cell::RefCell;
use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;

use fmi_sys::fmi2::*;

/// Declares [`Api`] once, with a constructor for the linked functions and one
/// for a loaded library, so the two can never list different functions.
macro_rules! fmi_api {
    ($($field:ident: $symbol:ident: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The FMI 2.0 Co-Simulation and Model Exchange functions as plain C function pointers.
        #[derive(Clone, Copy)]
        pub struct Api {
            $(pub $field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        impl Api {
            /// The functions of the FMU crate linked into this process.
            pub fn linked() -> Api {
                Api { $($field: TwoAxleRailVehicle::$symbol,)* }
            }

            /// The functions exported by `library`.
            ///
            /// # Safety
            /// `library` must be an FMI 2.0 binary whose functions have the standard's
            /// signatures, and must outlive the returned table.
            pub unsafe fn load(library: &libloading::Library) -> Result<Api, libloading::Error> {
                Ok(Api {
                    $($field: {
                        // SAFETY: the standard fixes each exported function's signature.
                        let s: libloading::Symbol<unsafe extern "C" fn($($arg),*) $(-> $ret)?> =
                            unsafe { library.get(concat!(stringify!($symbol), "\0").as_bytes())? };
                        *s
                    },)*
                })
            }
        }
    };
}

type Vr = fmi2ValueReference;

fmi_api! {
    get_types_platform: fmi2GetTypesPlatform: fn() -> *const c_char;
    get_version: fmi2GetVersion: fn() -> *const c_char;
    instantiate: fmi2Instantiate: fn(fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean, fmi2Boolean) -> fmi2Component;
    free_instance: fmi2FreeInstance: fn(fmi2Component);
    set_debug_logging: fmi2SetDebugLogging: fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    setup_experiment: fmi2SetupExperiment: fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status;
    enter_initialization_mode: fmi2EnterInitializationMode: fn(fmi2Component) -> fmi2Status;
    exit_initialization_mode: fmi2ExitInitializationMode: fn(fmi2Component) -> fmi2Status;
    terminate: fmi2Terminate: fn(fmi2Component) -> fmi2Status;
    reset: fmi2Reset: fn(fmi2Component) -> fmi2Status;
    get_real: fmi2GetReal: fn(fmi2Component, *const Vr, usize, *mut fmi2Real) -> fmi2Status;
    get_integer: fmi2GetInteger: fn(fmi2Component, *const Vr, usize, *mut fmi2Integer) -> fmi2Status;
    get_boolean: fmi2GetBoolean: fn(fmi2Component, *const Vr, usize, *mut fmi2Boolean) -> fmi2Status;
    get_string: fmi2GetString: fn(fmi2Component, *const Vr, usize, *mut fmi2String) -> fmi2Status;
    set_real: fmi2SetReal: fn(fmi2Component, *const Vr, usize, *const fmi2Real) -> fmi2Status;
    set_integer: fmi2SetInteger: fn(fmi2Component, *const Vr, usize, *const fmi2Integer) -> fmi2Status;
    set_boolean: fmi2SetBoolean: fn(fmi2Component, *const Vr, usize, *const fmi2Boolean) -> fmi2Status;
    set_string: fmi2SetString: fn(fmi2Component, *const Vr, usize, *const fmi2String) -> fmi2Status;
    get_fmu_state: fmi2GetFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    set_fmu_state: fmi2SetFMUstate: fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    free_fmu_state: fmi2FreeFMUstate: fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    serialized_fmu_state_size: fmi2SerializedFMUstateSize: fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    serialize_fmu_state: fmi2SerializeFMUstate: fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    de_serialize_fmu_state: fmi2DeSerializeFMUstate: fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    get_directional_derivative: fmi2GetDirectionalDerivative: fn(fmi2Component, *const Vr, usize, *const Vr, usize, *const fmi2Real, *mut fmi2Real) -> fmi2Status;
    set_real_input_derivatives: fmi2SetRealInputDerivatives: fn(fmi2Component, *const Vr, usize, *const fmi2Integer, *const fmi2Real) -> fmi2Status;
    get_real_output_derivatives: fmi2GetRealOutputDerivatives: fn(fmi2Component, *const Vr, usize, *const fmi2Integer, *mut fmi2Real) -> fmi2Status;
    do_step: fmi2DoStep: fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    cancel_step: fmi2CancelStep: fn(fmi2Component) -> fmi2Status;
    get_status: fmi2GetStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    get_real_status: fmi2GetRealStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    get_integer_status: fmi2GetIntegerStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    get_boolean_status: fmi2GetBooleanStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    get_string_status: fmi2GetStringStatus: fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
    enter_event_mode: fmi2EnterEventMode: fn(fmi2Component) -> fmi2Status;
    new_discrete_states: fmi2NewDiscreteStates: fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    enter_continuous_time_mode: fmi2EnterContinuousTimeMode: fn(fmi2Component) -> fmi2Status;
    completed_integrator_step: fmi2CompletedIntegratorStep: fn(fmi2Component, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean) -> fmi2Status;
    set_time: fmi2SetTime: fn(fmi2Component, fmi2Real) -> fmi2Status;
    set_continuous_states: fmi2SetContinuousStates: fn(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
    get_derivatives: fmi2GetDerivatives: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_event_indicators: fmi2GetEventIndicators: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_continuous_states: fmi2GetContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    get_nominals: fmi2GetNominalsOfContinuousStates: fn(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
}

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// One message the FMU sent to the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
}

/// What one instance logged, and any breach of the logging contract.
#[derive(Debug, Default)]
pub struct Journal {
    pub messages: RefCell<Vec<Message>>,
    pub breaches: RefCell<Vec<String>>,
}

impl Journal {
    /// Takes the messages logged so far.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut self.messages.borrow_mut())
    }

    /// Panics if the FMU ever broke the logging contract.
    pub fn assert_contract(&self) {
        let breaches = self.breaches.borrow();
        assert!(breaches.is_empty(), "the FMU broke the logger contract: {breaches:?}");
    }
}

extern "C" {
    fn fuzz_checks_logger(environment: fmi2ComponentEnvironment, instance_name: fmi2String, status: fmi2Status, category: fmi2String, format: fmi2String, ...);
    fn fuzz_checks_silent_logger(environment: fmi2ComponentEnvironment, instance_name: fmi2String, status: fmi2Status, category: fmi2String, format: fmi2String, ...);
}

/// Called by `c/logger.c` with the formatted message.
///
/// # Safety
/// `environment` is NULL or a [`Journal`] that outlives the instance; the
/// strings are NULL or NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fuzz_checks_record(
    environment: fmi2ComponentEnvironment,
    instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    message: *const c_char,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the host set the environment to its Journal.
    let journal = unsafe { &*(environment as *const Journal) };
    // SAFETY: NULL or NUL-terminated, per the contract.
    let text = |s: *const c_char| (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned());
    let mut breaches = journal.breaches.borrow_mut();
    if instance_name.is_null() {
        breaches.push("instanceName is NULL".into());
    }
    let category = text(category);
    match category.as_deref() {
        None => breaches.push("category is NULL".into()),
        Some(c) if !model_description::LOG_CATEGORIES.iter().any(|(k, _)| *k == c) => breaches.push(format!("category {c:?} is not in the modelDescription")),
        _ => {}
    }
    if text(format).as_deref() != Some("%s") {
        breaches.push(format!("format is {:?}, not \"%s\"", text(format)));
    }
    if !(OK..=FATAL).contains(&status) || status == fmi2Status_fmi2Pending {
        breaches.push(format!("status {status} is not a logging status"));
    }
    drop(breaches);
    journal.messages.borrow_mut().push(Message { status, category: category.unwrap_or_default(), text: text(message).unwrap_or_default() });
}

/// Which logger an instance gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoggerKind {
    /// Formats and records every message.
    Recording,
    /// Ignores every argument.
    Silent,
    /// No logger: `fmi2Instantiate` must refuse.
    Null,
}

/// The callback table for `journal`. The journal must outlive the instance.
pub fn callbacks(journal: &Journal, logger: LoggerKind) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: match logger {
            LoggerKind::Recording => Some(fuzz_checks_logger),
            LoggerKind::Silent => Some(fuzz_checks_silent_logger),
            LoggerKind::Null => None,
        },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: journal as *const Journal as *mut c_void,
    }
}

/// A live instance with the callback table and journal it was given (both
/// kept alive, and at fixed addresses, until it is freed).
pub struct Instance {
    pub api: Api,
    pub c: fmi2Component,
    pub journal: Box<Journal>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

/// Arguments of `fmi2Instantiate`.
#[derive(Debug, Clone)]
pub struct InstantiateArgs {
    pub name: Option<CString>,
    pub fmu_type: fmi2Type,
    pub guid: Option<CString>,
    pub resource_location: Option<CString>,
    pub logger: LoggerKind,
    pub logging_on: bool,
}

impl Default for InstantiateArgs {
    /// A correct Co-Simulation instantiation with a recording logger.
    fn default() -> Self {
        InstantiateArgs {
            name: Some(c"fuzz".to_owned()),
            fmu_type: fmi2Type_fmi2CoSimulation,
            guid: Some(CString::new(model_description::guid()).expect("a GUID has no NUL")),
            resource_location: Some(c"file:///tmp/resources".to_owned()),
            logger: LoggerKind::Recording,
            logging_on: false,
        }
    }
}

impl Instance {
    /// `fmi2Instantiate`; `Err` holds what was logged when it returned NULL.
    pub fn new(api: Api, args: &InstantiateArgs) -> Result<Instance, Vec<Message>> {
        let journal = Box::new(Journal::default());
        let callbacks = Box::new(callbacks(&journal, args.logger));
        let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        // SAFETY: every string is NULL or NUL-terminated; the callbacks and
        // journal live in boxes that the Instance keeps until fmi2FreeInstance.
        let c = unsafe { (api.instantiate)(p(&args.name), args.fmu_type, p(&args.guid), p(&args.resource_location), &*callbacks, 0, i32::from(args.logging_on)) };
        journal.assert_contract();
        if c.is_null() {
            Err(journal.take())
        } else {
            Ok(Instance { api, c, journal, _callbacks: callbacks })
        }
    }

    /// A default instance; panics if the FMU refuses it.
    pub fn default_cs(api: Api) -> Instance {
        Instance::new(api, &InstantiateArgs::default()).unwrap_or_else(|m| panic!("fmi2Instantiate refused a correct call: {m:?}"))
    }

    /// Sets reals by value reference.
    pub fn set_real(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: both slices hold vrs.len() elements.
        unsafe { (self.api.set_real)(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// Gets reals; `Err(status)` if the FMU refused.
    pub fn get_real(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: `out` has room for vrs.len() values.
        let s = unsafe { (self.api.get_real)(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        if s <= WARNING {
            Ok(out)
        } else {
            Err(s)
        }
    }

    /// Setup, initialisation and exit with the current start values.
    pub fn initialize(&self, start: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe {
            let s = (self.api.setup_experiment)(self.c, 0, 0.0, start, 0, 0.0);
            if s != OK {
                return s;
            }
            let s = (self.api.enter_initialization_mode)(self.c);
            if s != OK {
                return s;
            }
            (self.api.exit_initialization_mode)(self.c)
        }
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.api.do_step)(self.c, t, h, 1) }
    }

    /// `fmi2GetFMUstate` into a new slot.
    pub fn get_state(&self) -> Result<fmi2FMUstate, fmi2Status> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a valid slot.
        match unsafe { (self.api.get_fmu_state)(self.c, &mut s) } {
            OK => Ok(s),
            e => Err(e),
        }
    }

    /// Size query and serialisation of `state`.
    pub fn serialize(&self, state: fmi2FMUstate) -> Result<Vec<u8>, fmi2Status> {
        let mut size = 0usize;
        // SAFETY: a state of this FMU and a writable size.
        let s = unsafe { (self.api.serialized_fmu_state_size)(self.c, state, &mut size) };
        if s != OK {
            return Err(s);
        }
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` has room for `size` bytes.
        match unsafe { (self.api.serialize_fmu_state)(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size) } {
            OK => Ok(bytes),
            e => Err(e),
        }
    }

    /// `fmi2DeSerializeFMUstate` into `slot`.
    pub fn deserialize(&self, bytes: &[u8], slot: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `bytes` holds its length; `slot` is NULL or a state of this FMU.
        unsafe { (self.api.de_serialize_fmu_state)(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), slot) }
    }

    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: NULL or a state of this FMU.
        unsafe { (self.api.set_fmu_state)(self.c, state) }
    }

    pub fn free_state(&self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: NULL or a state of this FMU.
        unsafe { (self.api.free_fmu_state)(self.c, state) }
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&self) -> Result<f64, fmi2Status> {
        let mut t = f64::NAN;
        // SAFETY: a writable value.
        match unsafe { (self.api.get_real_status)(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) } {
            OK => Ok(t),
            e => Err(e),
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        // SAFETY: the instance is live and freed exactly once, here.
        unsafe { (self.api.free_instance)(self.c) };
        if !std::thread::panicking() {
            self.journal.assert_contract();
        }
    }
}
