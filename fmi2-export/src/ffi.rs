//! The C boundary, generic over the model: every function checks its
//! pointers, runs the state-machine guard, calls the safe [`Instance`] and
//! turns the result into an `fmi2Status`, with the message logged after the
//! call. No panic crosses it (`catch_unwind` → `fmi2Fatal`).
//!
//! [`crate::export_fmu!`] exports these under the standard's names from each
//! FMU's own library.

use std::ffi::{c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

use fmi_sys::fmi2::*;

use crate::instance::Instance;
use crate::logger::{Category, Logger};
use crate::model::{Interface, Model, Success};
use crate::resource;
use crate::slot;
use crate::state::{Function, State};
use crate::table::TableCache;
use crate::variable::Type;

/// What `fmi2Component` points to.
struct Component<M: Model> {
    instance: Instance<M>,
    logger: Logger,
    /// The strings of the last `fmi2GetString`, alive until the next call
    /// (FMI 2.0, 2.1.7: the host copies them before calling again).
    strings: Vec<CString>,
}

/// The standard's `fmi2Status` values, named once.
const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// Runs `body` on the instance behind `c` if `function` is allowed in its
/// state; logs and maps the outcome. Errors are sticky (state `Error`).
fn call<M: Model>(c: fmi2Component, function: Function, name: &str, body: impl FnOnce(&mut Component<M>) -> Result<Success, String>) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-NULL component is one fmi2Instantiate of this library
    // returned (a Component<M>) and the host has not freed (FMI 2.0, 2.1.5);
    // the host calls one instance from one thread at a time.
    let comp = unsafe { &mut *(c as *mut Component<M>) };
    let mut notes: Vec<(fmi2Status, Category, String)> = Vec::new();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if comp.logger.enabled(Category::Calls) {
            notes.push((OK, Category::Calls, format!("{name} (state {})", comp.instance.state)));
        }
        if !function.allowed_in(comp.instance.state) {
            return Err(format!("illegal call in state {}", comp.instance.state));
        }
        if !function.serves(comp.instance.interface) {
            return Err(format!("illegal call in state {}: not a function of {}", comp.instance.state, comp.instance.interface.name()));
        }
        body(comp)
    }));
    let status = match outcome {
        Ok(Ok(Success::Ok)) => OK,
        Ok(Ok(Success::Warning(message))) => {
            notes.push((WARNING, Category::Warning, format!("{name}: {message}")));
            WARNING
        }
        Ok(Err(message)) => {
            notes.push((ERROR, Category::Error, format!("{name}: {message}")));
            if comp.instance.state != State::Fatal {
                comp.instance.state = State::Error;
            }
            ERROR
        }
        Err(panic) => {
            let what = panic.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| panic.downcast_ref::<String>().cloned()).unwrap_or_default();
            comp.instance.state = State::Fatal;
            notes.push((FATAL, Category::Error, format!("{name}: internal error, the instance is unusable: {what}")));
            FATAL
        }
    };
    // A host's logger may call back into this very instance: the messages go
    // out after this call's last use of `comp`, so no two borrows of it overlap.
    if !notes.is_empty() {
        let logger = comp.logger.clone();
        for (status, category, text) in notes {
            logger.log(status, category, &text);
        }
    }
    status
}

/// `call` for functions that only succeed or fail.
fn call_ok<M: Model>(c: fmi2Component, function: Function, name: &str, body: impl FnOnce(&mut Component<M>) -> Result<(), String>) -> fmi2Status {
    call(c, function, name, |comp| body(comp).map(|()| Success::Ok))
}

/// A slice from a C array of `n` elements; `n == 0` needs no pointer.
///
/// # Safety
/// When `n > 0` and `p` is not NULL, `p` must point to `n` valid elements.
pub unsafe fn input_slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(format!("argument {what} is NULL but {n} values were announced"));
    }
    // SAFETY: the caller guarantees `n` valid elements behind a non-NULL `p`.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable counterpart of [`input_slice`].
///
/// # Safety
/// When `n > 0` and `p` is not NULL, `p` must point to `n` writable elements.
pub unsafe fn output_slice<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(format!("argument {what} is NULL but {n} values were requested"));
    }
    // SAFETY: the caller guarantees `n` writable elements behind a non-NULL `p`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A C string argument, or `None` for NULL / invalid UTF-8.
///
/// # Safety
/// A non-NULL `s` must be NUL-terminated.
pub unsafe fn c_str<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        return None;
    }
    // SAFETY: the caller guarantees a NUL-terminated string.
    unsafe { CStr::from_ptr(s) }.to_str().ok()
}

/// # Safety
/// Pointers as the FMI 2.0 standard defines them for `fmi2Instantiate`.
pub unsafe fn instantiate<M: Model>(
    cache: &'static TableCache<M::Binding>,
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    catch_unwind(|| {
        if functions.is_null() {
            return ptr::null_mut();
        }
        // SAFETY: non-NULL, and the standard makes it a valid callback struct.
        let functions = unsafe { &*functions };
        if functions.logger.is_none() {
            // The standard requires a logger; without one nothing could be reported.
            return ptr::null_mut();
        }
        // SAFETY: the standard's strings are NUL-terminated or NULL.
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        let instance = Instance::<M>::new(name.to_owned(), cache);
        let identifier = instance.identifier();
        let mut logger = Logger::new(functions.logger, functions.componentEnvironment, if name.is_empty() { identifier } else { name });
        if logging_on != 0 {
            logger.configure(true, &[]).expect("all categories exist");
        }
        let refuse = |why: String| {
            logger.log(ERROR, Category::Error, &format!("fmi2Instantiate: {why}"));
            ptr::null_mut()
        };
        if name.is_empty() {
            return refuse("instanceName is NULL or empty: a name is required".into());
        }
        let interface = if fmu_type == fmi2Type_fmi2CoSimulation {
            Interface::CoSimulation
        } else if fmu_type == fmi2Type_fmi2ModelExchange && M::model_exchange() {
            Interface::ModelExchange
        } else if M::model_exchange() {
            return refuse(format!("fmuType = {fmu_type} is not supported: fmi2ModelExchange = 0 or fmi2CoSimulation = 1"));
        } else {
            return refuse(format!("fmuType = {fmu_type} is not supported: this FMU is Co-Simulation only (fmi2CoSimulation = 1)"));
        };
        let expected = instance.guid();
        // SAFETY: as above.
        match unsafe { c_str(guid) } {
            Some(g) if g == expected => {}
            Some(got) => return refuse(format!("fmuGUID = \"{got}\" does not match this FMU's GUID {expected}: the modelDescription.xml belongs to another build")),
            None => return refuse(format!("fmuGUID is NULL: this FMU's GUID {expected} is required")),
        }
        let mut instance = instance;
        instance.set_interface(interface);
        // SAFETY: as above.
        if let Some(uri) = unsafe { c_str(resource_location) } {
            match resource::resource_path(uri) {
                Ok(folder) => instance.set_resource_folder(folder),
                Err(why) => logger.log(WARNING, Category::Warning, &format!("fmi2Instantiate: fmuResourceLocation ignored: {why}")),
            }
        }
        Box::into_raw(Box::new(Component { instance, logger, strings: Vec::new() })) as fmi2Component
    })
    .unwrap_or(ptr::null_mut())
}

/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate` not freed yet.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: the host hands back the pointer fmi2Instantiate made with Box::into_raw, once.
    let component = unsafe { Box::from_raw(c as *mut Component<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(component)));
}

/// # Safety
/// `categories` holds `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(c: fmi2Component, logging_on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status {
    call_ok::<M>(c, Function::SetDebugLogging, "fmi2SetDebugLogging", |comp| {
        // SAFETY: the host passes `n` category strings.
        let raw = unsafe { input_slice(categories, n, "categories") }?;
        let names = raw
            .iter()
            // SAFETY: each is a C string (or NULL, refused below).
            .map(|&s| unsafe { c_str(s) }.map(str::to_owned).ok_or_else(|| "a category is NULL or not UTF-8".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        comp.logger.configure(logging_on != 0, &names)
    })
}

pub fn setup_experiment<M: Model>(c: fmi2Component, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::SetupExperiment, "fmi2SetupExperiment", |comp| {
        if stop_time_defined != 0 && !(stop_time >= start_time) {
            return Err(format!("stopTime = {stop_time} is not allowed: it must be >= startTime = {start_time}"));
        }
        comp.instance.setup_experiment(start_time)
    })
}

pub fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::EnterInitializationMode, "fmi2EnterInitializationMode", |comp| {
        comp.instance.enter_initialization();
        Ok(())
    })
}

pub fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call::<M>(c, Function::ExitInitializationMode, "fmi2ExitInitializationMode", |comp| comp.instance.exit_initialization())
}

pub fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::Terminate, "fmi2Terminate", |comp| {
        comp.instance.state = State::Terminated;
        Ok(())
    })
}

pub fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::Reset, "fmi2Reset", |comp| {
        comp.instance.reset();
        Ok(())
    })
}

/// Shared body of the typed getters.
///
/// # Safety
/// `vr` holds `n` value references and `out` room for `n` values.
pub unsafe fn get_values<M: Model, T>(c: fmi2Component, name: &str, ty: Type, vr: *const fmi2ValueReference, n: usize, out: *mut T, convert: fn(f64) -> T) -> fmi2Status {
    call_ok::<M>(c, Function::GetValue, name, |comp| {
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (input_slice(vr, n, "vr")?, output_slice(out, n, "value")?) };
        let mut values = vec![0.0; n];
        comp.instance.get(ty, vrs, &mut values)?;
        for (o, v) in out.iter_mut().zip(values) {
            *o = convert(v);
        }
        Ok(())
    })
}

/// Shared body of the typed setters.
///
/// # Safety
/// `vr` and `values` hold `n` elements.
pub unsafe fn set_values<M: Model, T: Copy>(c: fmi2Component, name: &str, ty: Type, vr: *const fmi2ValueReference, n: usize, values: *const T, convert: fn(T) -> f64) -> fmi2Status {
    call_ok::<M>(c, Function::SetValue, name, |comp| {
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n, "vr")?, input_slice(values, n, "value")?) };
        let values: Vec<f64> = values.iter().map(|&v| convert(v)).collect();
        comp.instance.set(ty, vrs, &values)
    })
}

/// `fmi2SetReal`: [`set_values`] without the converted copy (the master's every step).
///
/// # Safety
/// `vr` and `values` hold `n` elements.
pub unsafe fn set_real<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, values: *const fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::SetValue, "fmi2SetReal", |comp| {
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n, "vr")?, input_slice(values, n, "value")?) };
        comp.instance.set(Type::Real, vrs, values)
    })
}

/// # Safety
/// `vr` holds `n` value references, `value` room for `n` reals.
pub unsafe fn get_real<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
    // The hot path of every master: no intermediate buffer.
    call_ok::<M>(c, Function::GetValue, "fmi2GetReal", |comp| {
        // SAFETY: `vr` holds `n` references and `value` room for `n` reals.
        let (vrs, out) = unsafe { (input_slice(vr, n, "vr")?, output_slice(value, n, "value")?) };
        comp.instance.get(Type::Real, vrs, out)
    })
}

pub fn integer_out(v: f64) -> fmi2Integer {
    v as fmi2Integer
}
pub fn boolean_out(v: f64) -> fmi2Boolean {
    c_int::from(v != 0.0)
}
pub fn from_real(v: f64) -> f64 {
    v
}
pub fn from_integer(v: fmi2Integer) -> f64 {
    f64::from(v)
}
pub fn from_boolean(v: fmi2Boolean) -> f64 {
    f64::from(u8::from(v != 0))
}

/// `fmi2GetString`: the pointers stay valid until the next call on the instance.
///
/// # Safety
/// `vr` holds `n` value references, `value` room for `n` strings.
pub unsafe fn get_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2String) -> fmi2Status {
    call_ok::<M>(c, Function::GetValue, "fmi2GetString", |comp| {
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (input_slice(vr, n, "vr")?, output_slice(value, n, "value")?) };
        let texts = comp.instance.get_strings(vrs)?;
        // Values came in through C strings or the table: no NUL inside; one would end the text.
        comp.strings = texts.into_iter().map(|t| CString::new(t).unwrap_or_else(|e| {
            let end = e.nul_position();
            CString::new(&e.into_vec()[..end]).unwrap_or_default()
        })).collect();
        for (o, s) in out.iter_mut().zip(&comp.strings) {
            *o = s.as_ptr();
        }
        Ok(())
    })
}

/// `fmi2SetString`: every value a non-NULL, NUL-terminated UTF-8 string.
///
/// # Safety
/// `vr` and `value` hold `n` elements; each non-NULL string is NUL-terminated.
pub unsafe fn set_string<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2String) -> fmi2Status {
    call_ok::<M>(c, Function::SetValue, "fmi2SetString", |comp| {
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n, "vr")?, input_slice(value, n, "value")?) };
        let mut texts = Vec::with_capacity(n);
        for (i, &p) in values.iter().enumerate() {
            if p.is_null() {
                return Err(format!("value[{i}] (value reference {}) is NULL: a String value is required", vrs[i]));
            }
            // SAFETY: non-NULL, NUL-terminated per the contract.
            let text = unsafe { CStr::from_ptr(p) }.to_str().map_err(|e| format!("value[{i}] (value reference {}) is not UTF-8: {e}", vrs[i]))?;
            texts.push(text);
        }
        comp.instance.set_strings(vrs, &texts)
    })
}

/// # Safety
/// `state` points to an `fmi2FMUstate` that is NULL or one this FMU made.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi2GetFMUstate", |comp| unsafe { slot::get(&comp.instance, state) })
}

/// # Safety
/// `state` is one this FMU made and has not freed.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the host passes a state from fmi2GetFMUstate / fmi2DeSerializeFMUstate of this FMU.
    call_ok::<M>(c, Function::FmuState, "fmi2SetFMUstate", |comp| unsafe { slot::set(&mut comp.instance, state) })
}

/// # Safety
/// `state` points to NULL or to a state this FMU made.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi2FreeFMUstate", |_| unsafe { slot::free::<M>(state) })
}

/// # Safety
/// `state` is a state this FMU made; `size` is writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi2SerializedFMUstateSize", |comp| unsafe { slot::serialized_size(&comp.instance, state, size) })
}

/// # Safety
/// `state` is a state this FMU made; `bytes` has room for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi2SerializeFMUstate", |comp| unsafe { slot::serialize(&comp.instance, state, bytes as *mut u8, size) })
}

/// # Safety
/// `bytes` holds `size` bytes; `state` points to a writable slot.
pub unsafe fn deserialize_fmu_state<M: Model>(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi2DeSerializeFMUstate", |comp| unsafe { slot::deserialize(&comp.instance, bytes as *const u8, size, state) })
}

/// # Safety
/// `unknown` holds `n_unknown` value references and `dv_unknown` room for as
/// many values; `known` and `dv_known` hold `n_known` elements.
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    call_ok::<M>(c, Function::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", |comp| {
        // SAFETY: per the function's contract.
        let (unknowns, knowns, seeds, out) = unsafe {
            (input_slice(unknown, n_unknown, "vUnknown_ref")?, input_slice(known, n_known, "vKnown_ref")?, input_slice(dv_known, n_known, "dvKnown")?, output_slice(dv_unknown, n_unknown, "dvUnknown")?)
        };
        comp.instance.directional_derivative(unknowns, knowns, seeds, out)
    })
}

// Model Exchange (FMI 2.0, chapter 3). An FMU without it refuses fmuType =
// fmi2ModelExchange at fmi2Instantiate, so these meet only its own instances
// or an illegal call sequence.

pub fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::EnterEventMode, "fmi2EnterEventMode", |comp| {
        comp.instance.enter_event_mode();
        Ok(())
    })
}

/// Event-free: nothing changes at an event; no next event, no new iteration.
///
/// # Safety
/// `info` is NULL or writable.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, info: *mut fmi2EventInfo) -> fmi2Status {
    call_ok::<M>(c, Function::NewDiscreteStates, "fmi2NewDiscreteStates", |_| {
        // SAFETY: a single writable struct per the contract.
        let info = unsafe { output_slice(info, 1, "fmi2eventInfo") }?;
        info[0] = fmi2EventInfo {
            newDiscreteStatesNeeded: 0,
            terminateSimulation: 0,
            nominalsOfContinuousStatesChanged: 0,
            valuesOfContinuousStatesChanged: 0,
            nextEventTimeDefined: 0,
            nextEventTime: 0.0,
        };
        Ok(())
    })
}

pub fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::EnterContinuousTimeMode, "fmi2EnterContinuousTimeMode", |comp| {
        comp.instance.enter_continuous_time_mode();
        Ok(())
    })
}

/// Event-free: never asks for an event or the end.
///
/// # Safety
/// `enter_event_mode` and `terminate` are writable.
pub unsafe fn completed_integrator_step<M: Model>(c: fmi2Component, enter_event_mode: *mut fmi2Boolean, terminate: *mut fmi2Boolean) -> fmi2Status {
    call_ok::<M>(c, Function::CompletedIntegratorStep, "fmi2CompletedIntegratorStep", |_| {
        // SAFETY: single writable flags per the contract.
        let (event, end) = unsafe { (output_slice(enter_event_mode, 1, "enterEventMode")?, output_slice(terminate, 1, "terminateSimulation")?) };
        event[0] = 0;
        end[0] = 0;
        Ok(())
    })
}

pub fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::SetTime, "fmi2SetTime", |comp| comp.instance.set_time(time))
}

/// # Safety
/// `x` holds `nx` values.
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    call_ok::<M>(c, Function::SetContinuousStates, "fmi2SetContinuousStates", |comp| {
        // SAFETY: per the contract.
        let x = unsafe { input_slice(x, nx, "x") }?;
        comp.instance.set_continuous_states(x)
    })
}

/// # Safety
/// `x` has room for `nx` values.
pub unsafe fn get_continuous_states<M: Model>(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    call_ok::<M>(c, Function::GetContinuousStates, "fmi2GetContinuousStates", |comp| {
        // SAFETY: per the contract.
        let x = unsafe { output_slice(x, nx, "x") }?;
        comp.instance.get_continuous_states(x)
    })
}

/// # Safety
/// `dx` has room for `nx` values.
pub unsafe fn get_derivatives<M: Model>(c: fmi2Component, dx: *mut fmi2Real, nx: usize) -> fmi2Status {
    call_ok::<M>(c, Function::GetDerivatives, "fmi2GetDerivatives", |comp| {
        // SAFETY: per the contract.
        let dx = unsafe { output_slice(dx, nx, "derivatives") }?;
        comp.instance.get_derivatives(dx)
    })
}

/// # Safety
/// `nominals` has room for `nx` values.
pub unsafe fn get_nominals<M: Model>(c: fmi2Component, nominals: *mut fmi2Real, nx: usize) -> fmi2Status {
    call_ok::<M>(c, Function::GetNominals, "fmi2GetNominalsOfContinuousStates", |comp| {
        // SAFETY: per the contract.
        let out = unsafe { output_slice(nominals, nx, "x_nominal") }?;
        comp.instance.get_nominals(out)
    })
}

/// The event indicators: this FMU has none (`numberOfEventIndicators = 0`).
pub fn get_event_indicators<M: Model>(c: fmi2Component, ni: usize) -> fmi2Status {
    call_ok::<M>(c, Function::GetContinuousStates, "fmi2GetEventIndicators", |_| {
        if ni != 0 {
            return Err(format!("ni = {ni} is not allowed: this FMU has no event indicators (numberOfEventIndicators = 0)"));
        }
        Ok(())
    })
}

/// # Safety
/// `vr`, `order` and `value` hold `n` elements.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", |comp| {
        // SAFETY: per the contract.
        let (vrs, orders, values) = unsafe { (input_slice(vr, n, "vr")?, input_slice(order, n, "order")?, input_slice(value, n, "value")?) };
        comp.instance.set_input_derivatives(vrs, orders, values)
    })
}

/// # Safety
/// `vr`, `order` and `value` hold `n` elements.
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", |comp| {
        if n > 0 && M::max_output_derivative_order() == 0 {
            return Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into());
        }
        // SAFETY: per the contract.
        let (vrs, orders, values) = unsafe { (input_slice(vr, n, "vr")?, input_slice(order, n, "order")?, output_slice(value, n, "value")?) };
        comp.instance.get_output_derivatives(vrs, orders, values)
    })
}

pub fn do_step<M: Model>(c: fmi2Component, current: fmi2Real, h: fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::DoStep, "fmi2DoStep", |comp| comp.instance.do_step(current, h))
}

pub fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::CancelStep, "fmi2CancelStep", |_| Err("fmi2DoStep never runs asynchronously here: there is no step to cancel".into()))
}

pub fn get_status<M: Model>(c: fmi2Component) -> fmi2Status {
    call_ok::<M>(c, Function::GetStatus, "fmi2GetStatus", |_| Err("fmi2DoStep never returns fmi2Pending here: there is no asynchronous status".into()))
}

/// # Safety
/// `value` is writable.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    call_ok::<M>(c, Function::GetStatus, "fmi2GetRealStatus", |comp| {
        if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
            return Err(format!("status kind {kind} is not a Real status: only fmi2LastSuccessfulTime ({fmi2StatusKind_fmi2LastSuccessfulTime})"));
        }
        // SAFETY: a single writable value.
        let out = unsafe { output_slice(value, 1, "value") }?;
        out[0] = comp.instance.time();
        Ok(())
    })
}

pub fn get_integer_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind) -> fmi2Status {
    call_ok::<M>(c, Function::GetStatus, "fmi2GetIntegerStatus", |_| Err(format!("status kind {kind} has no Integer status")))
}

/// # Safety
/// `value` is writable.
pub unsafe fn get_boolean_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    call_ok::<M>(c, Function::GetStatus, "fmi2GetBooleanStatus", |_| {
        if kind != fmi2StatusKind_fmi2Terminated {
            return Err(format!("status kind {kind} is not a Boolean status: only fmi2Terminated ({fmi2StatusKind_fmi2Terminated})"));
        }
        // SAFETY: a single writable value.
        let out = unsafe { output_slice(value, 1, "value") }?;
        out[0] = 0;
        Ok(())
    })
}

pub fn get_string_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind) -> fmi2Status {
    call_ok::<M>(c, Function::GetStatus, "fmi2GetStringStatus", |_| Err(format!("status kind {kind} has no String status")))
}
