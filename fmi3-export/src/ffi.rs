//! The FMI 3.0 C boundary, generic over the model: every function checks its
//! pointers and counts, runs the FMI 3.0 state-machine guard, calls the
//! reused safe [`Instance`] and turns the result into an `fmi3Status`, with
//! the message logged after the call. No panic crosses it (`catch_unwind` →
//! `fmi3Fatal`).
//!
//! [`crate::export_fmu3!`] exports these under the standard's names from each
//! FMU's own library.

use std::ffi::{CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::ptr;

use fmi_sys::fmi3::*;
use fmi2_export::ffi::{c_str, input_slice, output_slice};
use fmi2_export::instance::Instance;
use fmi2_export::logger::Category;
use fmi2_export::slot;
use fmi2_export::{Interface, Model, State, Success, TableCache, Type};

use crate::logger::Logger;
use crate::state::{self, Function};
use crate::{time_value_reference, types};

/// What `fmi3Instance` points to.
struct Component<M: Model> {
    instance: Instance<M>,
    logger: Logger,
    /// The strings of the last `fmi3GetString`, alive until the next call.
    strings: Vec<CString>,
    /// The independent variable's value reference ([`time_value_reference`]).
    time_vr: u32,
}

/// The standard's `fmi3Status` values, named once.
const OK: fmi3Status = fmi3Status_fmi3OK;
const WARNING: fmi3Status = fmi3Status_fmi3Warning;
const ERROR: fmi3Status = fmi3Status_fmi3Error;
const FATAL: fmi3Status = fmi3Status_fmi3Fatal;

/// The reused instance words a few messages in FMI 2.0 names: these are their FMI 3.0 ones.
fn in_fmi3_terms(message: String) -> String {
    const NAMES: [(&str, &str); 6] = [
        ("fmi2SetContinuousStates", "fmi3SetContinuousStates"),
        ("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
        ("FMUstate", "FMUState"),
        ("vUnknown_ref", "unknowns"),
        ("vKnown_ref", "knowns"),
        ("dvKnown", "seed"),
    ];
    if !NAMES.iter().any(|(old, _)| message.contains(old)) {
        return message;
    }
    NAMES.iter().fold(message, |m, (old, new)| m.replace(old, new))
}

/// Runs `body` on the instance behind `c` if `function` is allowed in its
/// state; logs and maps the outcome. Errors are sticky (state `Error`).
fn call<M: Model>(c: fmi3Instance, function: Function, name: &str, body: impl FnOnce(&mut Component<M>) -> Result<Success, String>) -> fmi3Status {
    if c.is_null() {
        return ERROR;
    }
    // SAFETY: a non-NULL instance is one fmi3Instantiate… of this library
    // returned (a Component<M>) and the host has not freed; the host calls one
    // instance from one thread at a time (FMI 3.0, 2.2.2).
    let comp = unsafe { &mut *(c as *mut Component<M>) };
    let mut notes: Vec<(fmi3Status, Category, String)> = Vec::new();
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if comp.logger.enabled(Category::Calls) {
            notes.push((OK, Category::Calls, format!("{name} (state {})", state::name(comp.instance.state))));
        }
        if !function.allowed_in(comp.instance.state) {
            return Err(format!("illegal call in state {}", state::name(comp.instance.state)));
        }
        body(comp)
    }));
    let status = match outcome {
        Ok(Ok(Success::Ok)) => OK,
        Ok(Ok(Success::Warning(message))) => {
            notes.push((WARNING, Category::Warning, format!("{name}: {}", in_fmi3_terms(message))));
            WARNING
        }
        Ok(Err(message)) => {
            notes.push((ERROR, Category::Error, format!("{name}: {}", in_fmi3_terms(message))));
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
    // A host's callback may call back into this very instance: the messages go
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
fn call_ok<M: Model>(c: fmi3Instance, function: Function, name: &str, body: impl FnOnce(&mut Component<M>) -> Result<(), String>) -> fmi3Status {
    call(c, function, name, |comp| body(comp).map(|()| Success::Ok))
}

/// A function this FMU does not offer: refused with `why` in every state.
pub fn unsupported<M: Model>(c: fmi3Instance, name: &str, why: &str) -> fmi3Status {
    call_ok::<M>(c, Function::Unsupported, name, |_| Err(why.to_owned()))
}

/// Writes `value` to an output flag the host may leave NULL.
///
/// # Safety
/// `p` is NULL or writable.
unsafe fn put<T>(p: *mut T, value: T) {
    if !p.is_null() {
        // SAFETY: non-NULL and writable per the contract.
        unsafe { p.write(value) };
    }
}

/// `fmi3InstantiateCoSimulation` (without event mode) and `fmi3InstantiateModelExchange`.
///
/// # Safety
/// Strings NULL or NUL-terminated; `log_message` NULL or a valid callback.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    cache: &'static TableCache<M::Binding>,
    interface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: bool,
    event_mode_used: bool,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        let function = match interface {
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
        };
        let mut logger = Logger::new(log_message, environment);
        if logging_on {
            logger.configure(true, &[]).expect("all categories exist");
        }
        let refuse = |why: String| {
            logger.log(ERROR, Category::Error, &format!("{function}: {why}"));
            ptr::null_mut()
        };
        // SAFETY: the standard's strings are NUL-terminated or NULL.
        let name = unsafe { c_str(instance_name) }.unwrap_or("");
        if name.is_empty() {
            return refuse("instanceName is NULL or empty: a name is required".into());
        }
        if interface == Interface::ModelExchange && !M::model_exchange() {
            return refuse("Model Exchange is not offered: this FMU is Co-Simulation only".into());
        }
        if event_mode_used {
            return refuse(
                "eventModeUsed = true is not supported: this FMU has no Event Mode in Co-Simulation (hasEventMode = false); instantiate with eventModeUsed = false".into(),
            );
        }
        let mut instance = Instance::<M>::new(name.to_owned(), cache);
        let expected = instance.guid();
        // SAFETY: as above.
        match unsafe { c_str(token) } {
            Some(t) if t == expected => {}
            Some(got) => {
                return refuse(format!("instantiationToken = \"{got}\" does not match this FMU's token {expected}: the modelDescription.xml belongs to another build"))
            }
            None => return refuse(format!("instantiationToken is NULL: this FMU's token {expected} is required")),
        }
        instance.set_interface(interface);
        // FMI 3.0 gives the resources folder as a native path; one that is no folder (an FMU without resources) is not used.
        // SAFETY: as above.
        if let Some(folder) = unsafe { c_str(resource_path) }.map(PathBuf::from).filter(|p| p.is_dir()) {
            instance.set_resource_folder(folder);
        }
        let time_vr = time_value_reference(&instance.table());
        Box::into_raw(Box::new(Component { instance, logger, strings: Vec::new(), time_vr })) as fmi3Instance
    }))
    .unwrap_or(ptr::null_mut())
}

/// # Safety
/// `log_message` NULL or a valid callback.
pub unsafe fn refuse_scheduled_execution(environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        Logger::new(log_message, environment).log(
            ERROR,
            Category::Error,
            "fmi3InstantiateScheduledExecution: Scheduled Execution is not offered: this FMU has Co-Simulation and Model Exchange",
        )
    }));
    ptr::null_mut()
}

/// # Safety
/// `c` is NULL or an instance of this library not freed yet.
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    if c.is_null() {
        return;
    }
    // SAFETY: the host hands back the pointer fmi3Instantiate… made with Box::into_raw, once.
    let component = unsafe { Box::from_raw(c as *mut Component<M>) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(component)));
}

/// # Safety
/// `categories` holds `n` C strings when `n > 0`.
pub unsafe fn set_debug_logging<M: Model>(c: fmi3Instance, logging_on: bool, n: usize, categories: *const fmi3String) -> fmi3Status {
    call_ok::<M>(c, Function::SetDebugLogging, "fmi3SetDebugLogging", |comp| {
        // SAFETY: the host passes `n` category strings.
        let raw = unsafe { input_slice(categories, n, "categories") }?;
        let names = raw
            .iter()
            // SAFETY: each is a C string (or NULL, refused below).
            .map(|&s| unsafe { c_str(s) }.map(str::to_owned).ok_or_else(|| "a category is NULL or not UTF-8".to_string()))
            .collect::<Result<Vec<_>, _>>()?;
        comp.logger.configure(logging_on, &names)
    })
}

pub fn enter_initialization_mode<M: Model>(c: fmi3Instance, start_time: f64, stop_time_defined: bool, stop_time: f64) -> fmi3Status {
    call_ok::<M>(c, Function::EnterInitializationMode, "fmi3EnterInitializationMode", |comp| {
        // Negated so that a NaN stop time is refused too.
        if stop_time_defined && !(stop_time >= start_time) {
            return Err(format!("stopTime = {stop_time} is not allowed: it must be >= startTime = {start_time}"));
        }
        comp.instance.setup_experiment(start_time)?;
        comp.instance.enter_initialization();
        Ok(())
    })
}

pub fn exit_initialization_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    call::<M>(c, Function::ExitInitializationMode, "fmi3ExitInitializationMode", |comp| comp.instance.exit_initialization())
}

pub fn enter_event_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    call_ok::<M>(c, Function::EnterEventMode, "fmi3EnterEventMode", |comp| {
        comp.instance.enter_event_mode();
        Ok(())
    })
}

pub fn terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
    call_ok::<M>(c, Function::Terminate, "fmi3Terminate", |comp| {
        comp.instance.state = State::Terminated;
        Ok(())
    })
}

pub fn reset<M: Model>(c: fmi3Instance) -> fmi3Status {
    call_ok::<M>(c, Function::Reset, "fmi3Reset", |comp| {
        comp.instance.reset();
        Ok(())
    })
}

// ------------------------------------------------------------ values

/// Float64 values, `time` included; every reference is checked before any value is written.
fn get_reals<M: Model>(comp: &mut Component<M>, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
    // The master's every step: the list the last get checked (it holds no `time`).
    if comp.instance.is_checked_get(Type::Real, vrs) {
        return comp.instance.get(Type::Real, vrs, out);
    }
    let table = comp.instance.table();
    if !vrs.contains(&comp.time_vr) {
        if !table.all_of_type(vrs, Type::Real) {
            types::check(&table, vrs, "Float64")?;
        }
        return comp.instance.get(Type::Real, vrs, out);
    }
    types::check(&table, vrs, "Float64")?;
    for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
        if vr == comp.time_vr {
            *o = comp.instance.time();
        } else {
            comp.instance.get(Type::Real, &[vr], std::slice::from_mut(o))?;
        }
    }
    Ok(())
}

/// `time` cannot be set: the master moves it (`fmi3DoStep`, `fmi3SetTime`).
fn refuse_time<M: Model>(comp: &Component<M>, vrs: &[u32], what: &str) -> Result<(), String> {
    if vrs.contains(&comp.time_vr) {
        return Err(format!("variable time (value reference {}) is the independent variable: it {what}", comp.time_vr));
    }
    Ok(())
}

/// # Safety
/// `vr` holds `n_vr` value references, `values` room for `n_values` numbers.
pub unsafe fn get_float64<M: Model>(c: fmi3Instance, vr: *const fmi3ValueReference, n_vr: usize, values: *mut f64, n_values: usize) -> fmi3Status {
    // The hot path of every master: no intermediate buffer.
    call_ok::<M>(c, Function::GetValue, "fmi3GetFloat64", |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, output_slice(values, n_values, "values")?) };
        get_reals(comp, vrs, out)
    })
}

/// # Safety
/// `vr` and `values` hold `n_vr` and `n_values` elements.
pub unsafe fn set_float64<M: Model>(c: fmi3Instance, vr: *const fmi3ValueReference, n_vr: usize, values: *const f64, n_values: usize) -> fmi3Status {
    call_ok::<M>(c, Function::SetValue, "fmi3SetFloat64", |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, input_slice(values, n_values, "values")?) };
        refuse_time(comp, vrs, "cannot be set (the master moves it: fmi3DoStep, fmi3SetTime)")?;
        types::check(&comp.instance.table(), vrs, "Float64")?;
        comp.instance.set(Type::Real, vrs, values)
    })
}

/// Shared body of the Int32 and Boolean getters.
///
/// # Safety
/// `vr` holds `n_vr` value references, `values` room for `n_values` values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_values<M: Model, T>(c: fmi3Instance, name: &str, ty: Type, vr: *const fmi3ValueReference, n_vr: usize, values: *mut T, n_values: usize, convert: fn(f64) -> T) -> fmi3Status {
    call_ok::<M>(c, Function::GetValue, name, |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, output_slice(values, n_values, "values")?) };
        types::check(&comp.instance.table(), vrs, types::name(ty))?;
        let mut got = vec![0.0; vrs.len()];
        comp.instance.get(ty, vrs, &mut got)?;
        for (o, v) in out.iter_mut().zip(got) {
            *o = convert(v);
        }
        Ok(())
    })
}

/// Shared body of the Int32 and Boolean setters.
///
/// # Safety
/// `vr` and `values` hold `n_vr` and `n_values` elements.
#[allow(clippy::too_many_arguments)]
pub unsafe fn set_values<M: Model, T: Copy>(c: fmi3Instance, name: &str, ty: Type, vr: *const fmi3ValueReference, n_vr: usize, values: *const T, n_values: usize, convert: fn(T) -> f64) -> fmi3Status {
    call_ok::<M>(c, Function::SetValue, name, |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, input_slice(values, n_values, "values")?) };
        types::check(&comp.instance.table(), vrs, types::name(ty))?;
        let values: Vec<f64> = values.iter().map(|&v| convert(v)).collect();
        comp.instance.set(ty, vrs, &values)
    })
}

pub fn int32_out(v: f64) -> fmi3Int32 {
    v as fmi3Int32
}
pub fn boolean_out(v: f64) -> fmi3Boolean {
    v != 0.0
}
pub fn from_int32(v: fmi3Int32) -> f64 {
    f64::from(v)
}
pub fn from_boolean(v: fmi3Boolean) -> f64 {
    f64::from(u8::from(v))
}

/// `fmi3GetString`: the pointers stay valid until the next call on the instance.
///
/// # Safety
/// `vr` holds `n_vr` value references, `values` room for `n_values` strings.
pub unsafe fn get_string<M: Model>(c: fmi3Instance, vr: *const fmi3ValueReference, n_vr: usize, values: *mut fmi3String, n_values: usize) -> fmi3Status {
    call_ok::<M>(c, Function::GetValue, "fmi3GetString", |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, out) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, output_slice(values, n_values, "values")?) };
        types::check(&comp.instance.table(), vrs, "String")?;
        let texts = comp.instance.get_strings(vrs)?;
        // Values came in through C strings or the table: no NUL inside; one would end the text.
        comp.strings = texts.into_iter().map(|t| CString::new(t.split('\0').next().unwrap_or_default()).unwrap_or_default()).collect();
        for (o, s) in out.iter_mut().zip(&comp.strings) {
            *o = s.as_ptr();
        }
        Ok(())
    })
}

/// `fmi3SetString`: every value a non-NULL, NUL-terminated UTF-8 string.
///
/// # Safety
/// `vr` and `values` hold `n_vr` and `n_values` elements; each non-NULL string is NUL-terminated.
pub unsafe fn set_string<M: Model>(c: fmi3Instance, vr: *const fmi3ValueReference, n_vr: usize, values: *const fmi3String, n_values: usize) -> fmi3Status {
    call_ok::<M>(c, Function::SetValue, "fmi3SetString", |comp| {
        types::check_count(n_vr, n_values)?;
        // SAFETY: per the function's contract.
        let (vrs, values) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, input_slice(values, n_values, "values")?) };
        types::check(&comp.instance.table(), vrs, "String")?;
        let mut texts = Vec::with_capacity(values.len());
        for (i, &p) in values.iter().enumerate() {
            if p.is_null() {
                return Err(format!("values[{i}] (value reference {}) is NULL: a String value is required", vrs[i]));
            }
            // SAFETY: non-NULL, NUL-terminated per the contract.
            let text = unsafe { CStr::from_ptr(p) }.to_str().map_err(|e| format!("values[{i}] (value reference {}) is not UTF-8: {e}", vrs[i]))?;
            texts.push(text);
        }
        comp.instance.set_strings(vrs, &texts)
    })
}

/// A getter or setter of a type this FMU has no variable of (`Float32`,
/// `UInt8`, `Binary`, `Clock`, …): refused, naming each variable's own type.
///
/// # Safety
/// `vr` holds `n_vr` value references.
pub unsafe fn refuse_type<M: Model>(c: fmi3Instance, name: &str, setter: bool, ty: &str, vr: *const fmi3ValueReference, n_vr: usize) -> fmi3Status {
    let function = if setter { Function::SetValue } else { Function::GetValue };
    call_ok::<M>(c, function, name, |comp| {
        // SAFETY: per the function's contract.
        let vrs = unsafe { input_slice(vr, n_vr, "valueReferences") }?;
        types::check(&comp.instance.table(), vrs, ty)?;
        // Only an empty request gets here: the table has no variable of this type.
        Ok(())
    })
}

// -------------------------------------------------------------- FMU states

// The bodies are the FMI 2.0 edition's (fmi2_export::slot): the states and their bytes are the same.

/// # Safety
/// `state` points to an `fmi3FMUState` that is NULL or one this FMU made.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi3GetFMUState", |comp| unsafe { slot::get(&comp.instance, state) })
}

/// # Safety
/// `state` is one this FMU made and has not freed.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: the host passes a state from fmi3GetFMUState / fmi3DeserializeFMUState of this FMU.
    call_ok::<M>(c, Function::FmuState, "fmi3SetFMUState", |comp| unsafe { slot::set(&mut comp.instance, state) })
}

/// # Safety
/// `state` points to NULL or to a state this FMU made.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi3FreeFMUState", |_| unsafe { slot::free::<M>(state) })
}

/// # Safety
/// `state` is a state this FMU made; `size` is writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(c: fmi3Instance, state: fmi3FMUState, size: *mut usize) -> fmi3Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi3SerializedFMUStateSize", |comp| unsafe { slot::serialized_size(&comp.instance, state, size) })
}

/// # Safety
/// `state` is a state this FMU made; `bytes` has room for `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState, bytes: *mut fmi3Byte, size: usize) -> fmi3Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi3SerializeFMUState", |comp| unsafe { slot::serialize(&comp.instance, state, bytes, size) })
}

/// # Safety
/// `bytes` holds `size` bytes; `state` points to a writable slot.
pub unsafe fn deserialize_fmu_state<M: Model>(c: fmi3Instance, bytes: *const fmi3Byte, size: usize, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    call_ok::<M>(c, Function::FmuState, "fmi3DeserializeFMUState", |comp| unsafe { slot::deserialize(&comp.instance, bytes, size, state) })
}

// ------------------------------------------------------------- derivatives

/// The arrays of a directional or adjoint derivative, all scalars.
struct Seeded<'a> {
    unknowns: &'a [u32],
    knowns: &'a [u32],
    seed: &'a [f64],
    sensitivity: &'a mut [f64],
}

/// # Safety
/// Each pointer holds (or has room for) the count that follows it.
#[allow(clippy::too_many_arguments)]
unsafe fn seeded<'a, M: Model>(
    comp: &Component<M>,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
    adjoint: bool,
) -> Result<Seeded<'a>, String> {
    // Directional: a seed per known, a sensitivity per unknown; adjoint: the other way round.
    let (seeds_of, sensitivities_of) = if adjoint { ((n_unknowns, "nUnknowns"), (n_knowns, "nKnowns")) } else { ((n_knowns, "nKnowns"), (n_unknowns, "nUnknowns")) };
    if n_seed != seeds_of.0 {
        return Err(format!("nSeed = {n_seed} does not match {} = {}: one seed each (all variables are scalars)", seeds_of.1, seeds_of.0));
    }
    if n_sensitivity != sensitivities_of.0 {
        return Err(format!("nSensitivity = {n_sensitivity} does not match {} = {}: one sensitivity each (all variables are scalars)", sensitivities_of.1, sensitivities_of.0));
    }
    // SAFETY: per the contract.
    let s = unsafe {
        Seeded {
            unknowns: input_slice(unknowns, n_unknowns, "unknowns")?,
            knowns: input_slice(knowns, n_knowns, "knowns")?,
            seed: input_slice(seed, n_seed, "seed")?,
            sensitivity: output_slice(sensitivity, n_sensitivity, "sensitivity")?,
        }
    };
    refuse_time(comp, s.unknowns, "is no unknown of a partial derivative")?;
    refuse_time(comp, s.knowns, "is no known of a partial derivative (the model is time-invariant)")?;
    Ok(s)
}

/// # Safety
/// Each pointer holds (or has room for) the count that follows it.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> fmi3Status {
    call_ok::<M>(c, Function::Derivatives, "fmi3GetDirectionalDerivative", |comp| {
        // SAFETY: per the function's contract.
        let s = unsafe { seeded(comp, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity, false) }?;
        comp.instance.directional_derivative(s.unknowns, s.knowns, s.seed, s.sensitivity)
    })
}

/// `sensitivity[j] = Σ_i seed[i] · ∂unknowns[i]/∂knowns[j]`: the transposed
/// Jacobian times the seed, from the model's exact directional derivative one
/// known (one column) at a time.
///
/// # Safety
/// Each pointer holds (or has room for) the count that follows it.
#[allow(clippy::too_many_arguments)]
pub unsafe fn get_adjoint_derivative<M: Model>(
    c: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> fmi3Status {
    call_ok::<M>(c, Function::Derivatives, "fmi3GetAdjointDerivative", |comp| {
        // SAFETY: per the function's contract.
        let s = unsafe { seeded(comp, unknowns, n_unknowns, knowns, n_knowns, seed, n_seed, sensitivity, n_sensitivity, true) }?;
        let table = comp.instance.table();
        if let Some((i, v)) = s.seed.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            let name = types::variable_name(&table, s.unknowns[i]).unwrap_or("?");
            return Err(format!("seed[{i}] for {name} = {v} is not allowed: it must be finite"));
        }
        let mut column = vec![0.0; s.unknowns.len()];
        // Every reference checked (by the instance, with zero seeds) before any value is written.
        comp.instance.directional_derivative(s.unknowns, s.knowns, &vec![0.0; s.knowns.len()], &mut column)?;
        let mut result = vec![0.0; s.knowns.len()];
        for (j, r) in result.iter_mut().enumerate() {
            comp.instance.directional_derivative(s.unknowns, &s.knowns[j..=j], &[1.0], &mut column)?;
            *r = s.seed.iter().zip(&column).map(|(a, b)| a * b).sum();
        }
        s.sensitivity.copy_from_slice(&result);
        Ok(())
    })
}

// ---------------------------------------------------------- Model Exchange

pub fn enter_continuous_time_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    call_ok::<M>(c, Function::EnterContinuousTimeMode, "fmi3EnterContinuousTimeMode", |comp| {
        comp.instance.enter_continuous_time_mode();
        Ok(())
    })
}

/// Event-free: never asks for an event or the end.
///
/// # Safety
/// Both flags are NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(c: fmi3Instance, enter_event_mode: *mut bool, terminate: *mut bool) -> fmi3Status {
    call_ok::<M>(c, Function::CompletedIntegratorStep, "fmi3CompletedIntegratorStep", |_| {
        // SAFETY: per the contract.
        unsafe {
            put(enter_event_mode, false);
            put(terminate, false);
        }
        Ok(())
    })
}

/// Event-free: nothing changes at an event; no next event.
///
/// # Safety
/// Every flag is NULL or writable.
pub unsafe fn update_discrete_states<M: Model>(c: fmi3Instance, flags: [*mut bool; 5], next_event_time: *mut f64) -> fmi3Status {
    call_ok::<M>(c, Function::UpdateDiscreteStates, "fmi3UpdateDiscreteStates", |_| {
        for flag in flags {
            // SAFETY: per the contract.
            unsafe { put(flag, false) };
        }
        // SAFETY: per the contract.
        unsafe { put(next_event_time, 0.0) };
        Ok(())
    })
}

pub fn set_time<M: Model>(c: fmi3Instance, time: f64) -> fmi3Status {
    call_ok::<M>(c, Function::SetTime, "fmi3SetTime", |comp| comp.instance.set_time(time))
}

/// # Safety
/// `x` holds `nx` values.
pub unsafe fn set_continuous_states<M: Model>(c: fmi3Instance, x: *const f64, nx: usize) -> fmi3Status {
    call_ok::<M>(c, Function::SetContinuousStates, "fmi3SetContinuousStates", |comp| {
        // SAFETY: per the contract.
        let x = unsafe { input_slice(x, nx, "continuousStates") }?;
        comp.instance.set_continuous_states(x)
    })
}

/// # Safety
/// `x` has room for `nx` values.
pub unsafe fn get_continuous_states<M: Model>(c: fmi3Instance, x: *mut f64, nx: usize) -> fmi3Status {
    call_ok::<M>(c, Function::GetContinuousStates, "fmi3GetContinuousStates", |comp| {
        // SAFETY: per the contract.
        let x = unsafe { output_slice(x, nx, "continuousStates") }?;
        comp.instance.get_continuous_states(x)
    })
}

/// # Safety
/// `dx` has room for `nx` values.
pub unsafe fn get_derivatives<M: Model>(c: fmi3Instance, dx: *mut f64, nx: usize) -> fmi3Status {
    call_ok::<M>(c, Function::GetDerivatives, "fmi3GetContinuousStateDerivatives", |comp| {
        // SAFETY: per the contract.
        let dx = unsafe { output_slice(dx, nx, "derivatives") }?;
        comp.instance.get_derivatives(dx)
    })
}

/// # Safety
/// `nominals` has room for `nx` values.
pub unsafe fn get_nominals<M: Model>(c: fmi3Instance, nominals: *mut f64, nx: usize) -> fmi3Status {
    call_ok::<M>(c, Function::GetNominals, "fmi3GetNominalsOfContinuousStates", |comp| {
        // SAFETY: per the contract.
        let out = unsafe { output_slice(nominals, nx, "nominals") }?;
        comp.instance.get_nominals(out)
    })
}

/// The event indicators: this FMU has none.
pub fn get_event_indicators<M: Model>(c: fmi3Instance, ni: usize) -> fmi3Status {
    call_ok::<M>(c, Function::Structure, "fmi3GetEventIndicators", |_| {
        if ni != 0 {
            return Err(format!("nEventIndicators = {ni} is not allowed: this FMU has no event indicators (fmi3GetNumberOfEventIndicators = 0)"));
        }
        Ok(())
    })
}

/// # Safety
/// `n` is writable.
pub unsafe fn get_number_of_event_indicators<M: Model>(c: fmi3Instance, n: *mut usize) -> fmi3Status {
    call_ok::<M>(c, Function::Structure, "fmi3GetNumberOfEventIndicators", |_| {
        // SAFETY: per the contract.
        unsafe { output_slice(n, 1, "nEventIndicators") }?[0] = 0;
        Ok(())
    })
}

/// # Safety
/// `n` is writable.
pub unsafe fn get_number_of_continuous_states<M: Model>(c: fmi3Instance, n: *mut usize) -> fmi3Status {
    call_ok::<M>(c, Function::Structure, "fmi3GetNumberOfContinuousStates", |comp| {
        let nx = comp.instance.table().states().len();
        // SAFETY: per the contract.
        unsafe { output_slice(n, 1, "nContinuousStates") }?[0] = nx;
        Ok(())
    })
}

// ------------------------------------------------------------ Co-Simulation

/// `fmi3DoStep`: the inputs held over the step (FMI 3.0 has no input
/// derivatives); never an event, an early return or the end.
///
/// # Safety
/// The four outputs are NULL or writable.
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    current: f64,
    h: f64,
    event_handling_needed: *mut bool,
    terminate: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> fmi3Status {
    call_ok::<M>(c, Function::DoStep, "fmi3DoStep", |comp| {
        let result = comp.instance.do_step(current, h);
        // SAFETY: per the contract.
        unsafe {
            put(event_handling_needed, false);
            put(terminate, false);
            put(early_return, false);
            put(last_successful_time, comp.instance.time());
        }
        result
    })
}

/// # Safety
/// `vr` and `orders` hold `n_vr` elements, `values` room for `n_values`.
pub unsafe fn get_output_derivatives<M: Model>(c: fmi3Instance, vr: *const fmi3ValueReference, n_vr: usize, orders: *const fmi3Int32, values: *mut f64, n_values: usize) -> fmi3Status {
    call_ok::<M>(c, Function::GetOutputDerivatives, "fmi3GetOutputDerivatives", |comp| {
        types::check_count(n_vr, n_values)?;
        if n_vr > 0 && M::max_output_derivative_order() == 0 {
            return Err("output derivatives are not provided (maxOutputDerivativeOrder = 0)".into());
        }
        // SAFETY: per the contract.
        let (vrs, orders, values) = unsafe { (input_slice(vr, n_vr, "valueReferences")?, input_slice(orders, n_vr, "orders")?, output_slice(values, n_values, "values")?) };
        comp.instance.get_output_derivatives(vrs, orders, values)
    })
}

#[cfg(test)]
mod tests {
    use super::in_fmi3_terms;

    #[test]
    fn reused_messages_speak_fmi3() {
        assert_eq!(in_fmi3_terms("vKnown_ref: x; set with fmi2SetContinuousStates".into()), "knowns: x; set with fmi3SetContinuousStates");
        assert_eq!(in_fmi3_terms("V = -1 is out of range".into()), "V = -1 is out of range");
    }
}
