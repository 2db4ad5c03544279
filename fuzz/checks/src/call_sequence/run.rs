//! Executes decoded calls against the linked FMU and checks every invariant
//! listed in the module documentation of `call_sequence`.

use std::ffi::{c_char, CString};
use std::ptr;

use fmi_sys::fmi2::*;
use model_description::{Binding, Calculated, Type};

use super::ops::*;
use super::shadow::{gettable, is_input, settable, St, F};
use crate::host::{Api, Instance, InstantiateArgs, LoggerKind, ERROR, OK, WARNING};
use crate::observe::{non_finite_signals, observe, Observed};
use crate::state_bytes::{payload, state_code};

/// What the values looked like when a state was taken.
#[derive(Debug, Clone)]
pub(super) struct Capture {
    pub(super) st: St,
    pub(super) observed: Option<Observed>,
}

#[derive(Debug)]
struct Saved {
    ptr: fmi2FMUstate,
    capture: Option<Capture>,
}

impl Default for Saved {
    fn default() -> Saved {
        Saved { ptr: ptr::null_mut(), capture: None }
    }
}

/// Serialised bytes and what restoring them must give.
struct Blob {
    bytes: Vec<u8>,
    capture: Capture,
}

pub(super) struct Live {
    pub(super) inst: Instance,
    pub(super) st: St,
    /// Instantiated for Model Exchange.
    pub(super) me: bool,
    /// Model Exchange: the time the host last gave (setup, fmi2SetTime).
    pub(super) time: f64,
    states: [Saved; 2],
    /// Errors are logged to the journal (recording logger, category on).
    error_log: bool,
    recording: bool,
    /// The values after the last call, while readable (nothing else changes them).
    last: Option<Observed>,
    /// The inputs as the master set them (table order), and the slopes for
    /// the next step; `None` once an FMU state was restored (not tracked).
    inputs: Option<Inputs>,
}

/// The oracle's own record of the inputs: a step moves them to `u + h·s`
/// and clears the slopes, which apply to that step only.
#[derive(Debug, Clone)]
struct Inputs {
    values: Vec<f64>,
    slopes: Option<Vec<f64>>,
}

impl Inputs {
    fn start() -> Inputs {
        Inputs { values: vec![0.0; crate::table::table().inputs.len()], slopes: None }
    }

    fn index(vr: u32) -> Option<usize> {
        crate::table::table().inputs.iter().position(|&v| v == vr)
    }
}

impl Live {
    fn fresh(inst: Instance, recording: bool, me: bool) -> Live {
        Live { inst, st: St::Instantiated, me, time: 0.0, states: Default::default(), error_log: true, recording, last: None, inputs: Some(Inputs::start()) }
    }
}

/// What a call's outcome must be, when its state allows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Expect {
    Ok,
    Error,
    Either,
}

impl Expect {
    pub(super) fn ok_if(valid: bool) -> Expect {
        if valid {
            Expect::Ok
        } else {
            Expect::Error
        }
    }
}

/// The outcome of one checked call.
pub(super) struct Outcome {
    pub(super) status: fmi2Status,
    /// What the FMU logged during the call.
    pub(super) messages: Vec<crate::host::Message>,
    pub(super) before: Option<Observed>,
    pub(super) after: Option<Observed>,
}

pub struct Run {
    api: Api,
    slots: [Option<Live>; 2],
    blobs: Vec<Blob>,
}

/// Serialised states kept for later deserialisation.
const POOL: usize = 6;

impl Run {
    /// Two freshly instantiated instances, so that every input acts at once.
    pub fn new() -> Run {
        let api = Api::linked();
        let fresh = || Some(Live::fresh(Instance::default_cs(api), true, false));
        Run { api, slots: [fresh(), fresh()], blobs: Vec::new() }
    }

    pub(super) fn live(&mut self, slot: Slot) -> Option<&mut Live> {
        self.slots[usize::from(slot)].as_mut()
    }

    /// Frees the instance in `slot` (its FMU states first, as a host must).
    fn free(&mut self, slot: Slot) {
        if let Some(mut live) = self.slots[usize::from(slot)].take() {
            for s in &mut live.states {
                if !s.ptr.is_null() {
                    assert_eq!(live.inst.free_state(&mut s.ptr), OK, "fmi2FreeFMUstate in state {:?}", live.st);
                    assert!(s.ptr.is_null(), "fmi2FreeFMUstate did not clear the slot");
                }
            }
        }
    }

    /// One FMI call on the instance in `slot`, with every generic invariant
    /// checked; `None` if the slot is empty. `next` is the state after success.
    pub(super) fn call(&mut self, slot: Slot, f: F, name: &'static str, expect: Expect, next: Option<St>, body: impl FnOnce(&Instance) -> fmi2Status) -> Option<Outcome> {
        let live = self.live(slot)?;
        let st = live.st;
        let before = if st.readable() {
            Some(live.last.take().unwrap_or_else(|| observe(&live.inst).unwrap_or_else(|e| panic!("before {name} in state {st:?}: {e}"))))
        } else {
            None
        };
        let time = if st == St::StepComplete { live.inst.last_successful_time().ok() } else { None };
        live.inst.journal.take();
        let status = body(&live.inst);
        live.inst.journal.assert_contract();
        let messages = live.inst.journal.take();
        assert!(matches!(status, OK | WARNING | ERROR), "{name} in state {st:?} returned status {status} ({messages:?})");
        let allowed = f.allowed_in(st, live.me);
        if !allowed {
            assert_eq!(status, ERROR, "{name} is not allowed in state {st:?} but was not refused");
        } else if expect != Expect::Either {
            assert_eq!(status == ERROR, expect == Expect::Error, "{name} in state {st:?}: expected {expect:?}, got status {status} ({messages:?})");
        }
        let mut after = None;
        if status == ERROR {
            if live.error_log && live.recording {
                let logged = messages.iter().any(|m| m.status == ERROR && m.category == "logStatusError" && m.text.starts_with(&format!("{name}: ")));
                assert!(logged, "{name} returned fmi2Error without an error message naming it: {messages:?}");
                // The FMU's own table allows fmi2CancelStep / fmi2GetStatus in more states than
                // the standard's, and refuses them there with another reason (minor finding).
                if !allowed && !matches!(f, F::CancelStep | F::GetStatus) {
                    assert!(messages.iter().any(|m| m.text.contains("illegal call in state")), "illegal {name} not logged as such: {messages:?}");
                }
            }
            live.st = St::Error;
            assert_eq!(live.inst.do_step(time.unwrap_or(0.0), 1e-3), ERROR, "fmi2DoStep accepted after {name} returned fmi2Error");
            let now = observe(&live.inst).unwrap_or_else(|e| panic!("values not readable in the error state after {name}: {e}"));
            if let Some(b) = &before {
                assert_eq!(&now, b, "{name} returned fmi2Error but changed the values");
            }
            after = Some(now);
        } else {
            live.st = next.unwrap_or(st);
            if live.st.readable() {
                let now = observe(&live.inst).unwrap_or_else(|e| panic!("after {name} (status {status}) in state {:?}: {e}", live.st));
                let bad = non_finite_signals(&now);
                assert!(bad.is_empty(), "after {name} returned {status}: non-finite signals {bad:?}");
                after = Some(now);
            }
        }
        live.last = after.clone();
        live.inst.journal.take();
        Some(Outcome { status, messages, before, after })
    }

    pub fn apply(&mut self, op: &Op) {
        match op {
            Op::Instantiate { slot, args } => self.instantiate(*slot, args),
            Op::Free { slot } => self.free(*slot),
            Op::NullComponent { function } => null_component(&self.api, *function),
            Op::SetDebugLogging { slot, on, categories, null_array } => self.set_debug_logging(*slot, *on, categories, *null_array),
            Op::SetupExperiment { slot, tolerance, start, stop } => {
                self.setup_experiment(*slot, *tolerance, *start, *stop);
            }
            Op::EnterInitializationMode { slot } => {
                self.call(*slot, F::EnterInitializationMode, "fmi2EnterInitializationMode", Expect::Ok, Some(St::Initialization), |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.enter_initialization_mode)(i.c) }
                });
            }
            Op::ExitInitializationMode { slot } => self.exit_initialization(*slot),
            Op::Initialize { slot, start } => {
                let ok = |o: Option<Outcome>| o.is_some_and(|o| o.status != ERROR);
                if ok(self.setup_experiment(*slot, None, *start, None))
                    && ok(self.call(*slot, F::EnterInitializationMode, "fmi2EnterInitializationMode", Expect::Ok, Some(St::Initialization), |i| {
                        // SAFETY: a live instance.
                        unsafe { (i.api.enter_initialization_mode)(i.c) }
                    }))
                {
                    self.exit_initialization(*slot);
                }
            }
            Op::Terminate { slot } => {
                self.call(*slot, F::Terminate, "fmi2Terminate", Expect::Ok, Some(St::Terminated), |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.terminate)(i.c) }
                });
            }
            Op::Reset { slot } => {
                let o = self.call(*slot, F::Reset, "fmi2Reset", Expect::Ok, Some(St::Instantiated), |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.reset)(i.c) }
                });
                if o.is_some_and(|o| o.status == OK) {
                    if let Some(live) = self.live(*slot) {
                        live.inputs = Some(Inputs::start());
                        live.time = 0.0;
                    }
                }
            }
            Op::GetReal { slot, vrs, arrays } => self.get(*slot, Type::Real, vrs, *arrays),
            Op::GetInteger { slot, vrs, arrays } => self.get(*slot, Type::Integer, vrs, *arrays),
            Op::GetBoolean { slot, vrs, arrays } => self.get(*slot, Type::Boolean, vrs, *arrays),
            Op::GetString { slot, vrs, arrays } => self.strings(*slot, vrs, *arrays, false),
            Op::SetReal { slot, values, arrays } => {
                let v: Vec<(u32, f64)> = values.iter().map(|(vr, x)| (vr.get(), x.get(vr.get()))).collect();
                self.set(*slot, Type::Real, &v, *arrays);
            }
            Op::SetInteger { slot, values, arrays } => {
                let v: Vec<(u32, f64)> = values.iter().map(|(vr, x)| (vr.get(), f64::from(*x))).collect();
                self.set(*slot, Type::Integer, &v, *arrays);
            }
            Op::SetBoolean { slot, values, arrays } => {
                let v: Vec<(u32, f64)> = values.iter().map(|(vr, x)| (vr.get(), f64::from(*x))).collect();
                self.set(*slot, Type::Boolean, &v, *arrays);
            }
            Op::SetString { slot, vrs, arrays } => self.strings(*slot, vrs, *arrays, true),
            Op::SetRealInputDerivatives { slot, values, arrays } => self.input_derivatives(*slot, values, *arrays),
            Op::GetRealOutputDerivatives { slot, vrs, order } => {
                let vrs: Vec<u32> = vrs.iter().map(|v| v.get()).collect();
                let orders = vec![i32::from(*order); vrs.len()];
                let mut out = vec![0.0; vrs.len()];
                self.call(*slot, F::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", Expect::Either, None, |i| {
                    // SAFETY: each array holds vrs.len() elements.
                    unsafe { (i.api.get_real_output_derivatives)(i.c, vrs.as_ptr(), vrs.len(), orders.as_ptr(), out.as_mut_ptr()) }
                });
            }
            Op::GetDirectionalDerivative { slot } => {
                self.call(*slot, F::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", Expect::Either, None, |i| {
                    // SAFETY: zero-length arrays need no pointers.
                    unsafe { (i.api.get_directional_derivative)(i.c, ptr::null(), 0, ptr::null(), 0, ptr::null(), ptr::null_mut()) }
                });
            }
            Op::DoStep { slot, current, h, no_set_prior } => {
                self.do_step(*slot, *current, h.get(), *no_set_prior);
            }
            Op::Steps { slot, h, count } => {
                for _ in 0..=(count % 16) {
                    let ok = self.do_step(*slot, Current(5, 0.0), h.get(), true).is_some_and(|s| s == OK);
                    if !ok {
                        break;
                    }
                }
            }
            Op::CancelStep { slot } => {
                self.call(*slot, F::CancelStep, "fmi2CancelStep", Expect::Either, None, |i| {
                    // SAFETY: a live instance.
                    unsafe { (i.api.cancel_step)(i.c) }
                });
            }
            Op::Status { slot, function, kind, null_value } => self.status(*slot, *function, *kind, *null_value),
            Op::GetFmuState { slot, k, null_pointer } => self.get_fmu_state(*slot, *k, *null_pointer),
            Op::SetFmuState { slot, k, null_state } => self.set_fmu_state(*slot, *k, *null_state),
            Op::FreeFmuState { slot, k, null_pointer } => self.free_fmu_state(*slot, *k, *null_pointer),
            Op::Serialize { slot, k, size_delta } => self.serialize(*slot, *k, *size_delta),
            Op::Deserialize { slot, k, source } => self.deserialize(*slot, *k, source),
            Op::EnterEventMode { .. }
            | Op::NewDiscreteStates { .. }
            | Op::EnterContinuousTimeMode { .. }
            | Op::CompletedIntegratorStep { .. }
            | Op::SetTime { .. }
            | Op::SetContinuousStates { .. }
            | Op::GetContinuousStates { .. }
            | Op::GetDerivatives { .. }
            | Op::GetNominals { .. }
            | Op::GetEventIndicators { .. }
            | Op::DirectionalDerivative { .. }
            | Op::EulerSteps { .. } => self.apply_model_exchange(op),
        }
    }

    fn instantiate(&mut self, slot: Slot, a: &Instantiation) {
        self.free(slot);
        let guid = model_description::guid();
        let c_bytes = |b: &[u8]| CString::new(b.iter().copied().filter(|&x| x != 0).collect::<Vec<u8>>()).expect("NULs removed");
        let name = match &a.name {
            Name::Plain => Some(c"instance".to_owned()),
            Name::Empty => Some(CString::default()),
            Name::Null => None,
            Name::Format => Some(c"%s%s%n%n%x%p".to_owned()),
            Name::Other { bytes } => Some(c_bytes(bytes)),
        };
        let fmu_type = match a.fmu_type {
            FmuType::CoSimulation => fmi2Type_fmi2CoSimulation,
            FmuType::ModelExchange => fmi2Type_fmi2ModelExchange,
            FmuType::Raw { value } => value as fmi2Type,
        };
        let guid_arg = match &a.guid {
            Guid::Right => Some(CString::new(guid).expect("no NUL")),
            Guid::Null => None,
            Guid::Wrong { bytes } => Some(c_bytes(bytes)),
            Guid::RightWithSuffix => Some(CString::new(format!("{guid} ")).expect("no NUL")),
        };
        let resource_location = match &a.resource {
            Resource::Good => Some(c"file:///tmp/fuzz%20resources/".to_owned()),
            Resource::Null => None,
            Resource::Remote => Some(c"http://example.invalid/resources".to_owned()),
            Resource::Other { bytes } => Some(c_bytes(bytes)),
        };
        let logger = match a.logger {
            Logger::Recording => LoggerKind::Recording,
            Logger::Silent => LoggerKind::Silent,
            Logger::Null => LoggerKind::Null,
        };
        let valid_name = name.as_ref().and_then(|n| n.to_str().ok()).is_some_and(|n| !n.is_empty());
        let valid = valid_name
            && (fmu_type == fmi2Type_fmi2CoSimulation || fmu_type == fmi2Type_fmi2ModelExchange)
            && guid_arg.as_ref().is_some_and(|g| g.to_bytes() == guid.as_bytes())
            && logger != LoggerKind::Null
            && !a.null_functions;
        if a.null_functions {
            let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
            // SAFETY: strings are NULL or NUL-terminated; NULL callbacks must be refused.
            let c = unsafe { (self.api.instantiate)(p(&name), fmu_type, p(&guid_arg), p(&resource_location), ptr::null(), 0, i32::from(a.logging_on)) };
            if !c.is_null() {
                // SAFETY: the instance just made.
                unsafe { (self.api.free_instance)(c) };
                panic!("fmi2Instantiate accepted NULL callback functions");
            }
            return;
        }
        let args = InstantiateArgs { name, fmu_type, guid: guid_arg, resource_location, logger, logging_on: a.logging_on };
        match Instance::new(self.api, &args) {
            Ok(inst) => {
                assert!(valid, "fmi2Instantiate accepted invalid arguments {args:?}");
                self.slots[usize::from(slot)] = Some(Live::fresh(inst, logger == LoggerKind::Recording, fmu_type == fmi2Type_fmi2ModelExchange));
            }
            Err(messages) => {
                assert!(!valid, "fmi2Instantiate refused valid arguments {args:?}: {messages:?}");
                if logger == LoggerKind::Recording {
                    assert!(messages.iter().any(|m| m.status == ERROR && m.text.starts_with("fmi2Instantiate: ")), "refused without a reason logged: {messages:?}");
                }
            }
        }
    }

    fn set_debug_logging(&mut self, slot: Slot, on: bool, categories: &[Category], null_array: bool) {
        let names: Vec<Option<CString>> = categories.iter().map(|c| c.name().map(|n| CString::new(n).expect("no NUL"))).collect();
        let pointers: Vec<*const c_char> = names.iter().map(|n| n.as_ref().map_or(ptr::null(), |n| n.as_ptr())).collect();
        let known = |n: &str| model_description::LOG_CATEGORIES.iter().any(|(c, _)| *c == n);
        let all_known = categories.iter().all(|c| c.name().is_some_and(known));
        let null = null_array && !pointers.is_empty();
        let expect = Expect::ok_if(all_known && !null);
        let outcome = self.call(slot, F::SetDebugLogging, "fmi2SetDebugLogging", expect, None, |i| {
            let p = if null { ptr::null() } else { pointers.as_ptr() };
            // SAFETY: `p` is NULL or holds pointers.len() C strings (or NULLs).
            unsafe { (i.api.set_debug_logging)(i.c, i32::from(on), pointers.len(), p) }
        });
        if let (Some(o), Some(live)) = (outcome, self.live(slot)) {
            if o.status == OK {
                let error_named = categories.iter().any(|c| c.name() == Some("logStatusError"));
                live.error_log = match (categories.is_empty(), on) {
                    (true, on) => on,
                    (false, true) => error_named,
                    (false, false) => live.error_log && !error_named,
                };
            }
        }
    }

    fn setup_experiment(&mut self, slot: Slot, tolerance: Option<Real>, start: Real, stop: Option<Real>) -> Option<Outcome> {
        let start = start.get(u32::MAX);
        let stop = stop.map(|s| s.get(u32::MAX));
        let tolerance = tolerance.map(|t| t.get(u32::MAX));
        let valid = start.is_finite() && stop.is_none_or(|s| s >= start);
        let o = self.call(slot, F::SetupExperiment, "fmi2SetupExperiment", Expect::ok_if(valid), None, |i| {
            // SAFETY: a live instance.
            unsafe { (i.api.setup_experiment)(i.c, i32::from(tolerance.is_some()), tolerance.unwrap_or(0.0), start, i32::from(stop.is_some()), stop.unwrap_or(0.0)) }
        })?;
        if o.status == OK {
            self.live(slot).expect("still live").time = start;
        }
        Some(o)
    }

    fn exit_initialization(&mut self, slot: Slot) {
        // Refused only for a vehicle without eigenvalues (restored from raw
        // bytes: parameter sets refuse such a vehicle at once).
        let Some(live) = self.live(slot) else { return };
        let (st, me) = (live.st, live.me);
        // Model Exchange starts in event mode (FMI 2.0, 3.2.3).
        let next = if me { St::EventMode } else { St::StepComplete };
        let o = self.call(slot, F::ExitInitializationMode, "fmi2ExitInitializationMode", Expect::Either, Some(next), |i| {
            // SAFETY: a live instance.
            unsafe { (i.api.exit_initialization_mode)(i.c) }
        });
        if let Some(o) = o {
            if F::ExitInitializationMode.allowed_in(st, me) && o.status == ERROR {
                assert_reason(&o, "fmi2ExitInitializationMode", &["cannot be computed"]);
            }
        }
    }

    fn get(&mut self, slot: Slot, ty: Type, vrs: &[Vr], arrays: Arrays) {
        let kind = arrays.kind();
        let vrs: Vec<u32> = if kind == ArrayKind::Empty { Vec::new() } else { vrs.iter().map(|v| v.get()).collect() };
        let n = vrs.len();
        let valid = n == 0 || (kind == ArrayKind::Normal && vrs.iter().all(|&v| gettable(v, ty)));
        let vr_ptr = if kind == ArrayKind::NullVr || n == 0 { ptr::null() } else { vrs.as_ptr() };
        let null_values = kind == ArrayKind::NullValues || n == 0;
        let mut reals = vec![0.0; n];
        let mut ints = vec![0; n];
        let (name, f) = match ty {
            Type::Real => ("fmi2GetReal", F::Get),
            Type::Integer => ("fmi2GetInteger", F::Get),
            Type::Boolean => ("fmi2GetBoolean", F::Get),
        };
        // The eigenvalues behind two calculated parameters may not exist for
        // extreme parameter values ("cannot be computed").
        let eigen = vrs.iter().any(|&vr| {
            matches!(
                model_description::by_value_reference(vr).map(|v| v.binding),
                Some(Binding::Calculated(Calculated::MaxRealEigenvalue | Calculated::CriticalSpeed))
            )
        });
        let expect = if !valid {
            Expect::Error
        } else if eigen {
            Expect::Either
        } else {
            Expect::Ok
        };
        let st = self.live(slot).map(|l| (l.st, l.me));
        let outcome = self.call(slot, f, name, expect, None, |i| {
            // SAFETY: each non-NULL array holds n elements.
            unsafe {
                match ty {
                    Type::Real => (i.api.get_real)(i.c, vr_ptr, n, if null_values { ptr::null_mut() } else { reals.as_mut_ptr() }),
                    Type::Integer => (i.api.get_integer)(i.c, vr_ptr, n, if null_values { ptr::null_mut() } else { ints.as_mut_ptr() }),
                    Type::Boolean => (i.api.get_boolean)(i.c, vr_ptr, n, if null_values { ptr::null_mut() } else { ints.as_mut_ptr() }),
                }
            }
        });
        if let Some(o) = outcome {
            if valid && st.is_some_and(|(st, me)| f.allowed_in(st, me)) && o.status == ERROR {
                assert_reason(&o, name, &["cannot be computed"]);
            }
            if o.status == OK && ty == Type::Real {
                for (vr, v) in vrs.iter().zip(&reals) {
                    let signal = is_input(*vr) || crate::table::table().outputs.contains(vr);
                    assert!(!signal || v.is_finite(), "fmi2GetReal returned fmi2OK with value reference {vr} = {v}");
                }
            }
            if o.status == OK && ty == Type::Boolean {
                assert!(ints.iter().all(|&b| b == 0 || b == 1), "fmi2GetBoolean returned a value other than fmi2True/fmi2False: {ints:?}");
            }
        }
    }

    fn strings(&mut self, slot: Slot, vrs: &[Vr], arrays: Arrays, set: bool) {
        let kind = arrays.kind();
        let vrs: Vec<u32> = if kind == ArrayKind::Empty { Vec::new() } else { vrs.iter().map(|v| v.get()).collect() };
        let n = vrs.len();
        let mut values: Vec<fmi2String> = vec![c"x".as_ptr(); n];
        let vr_ptr = if kind == ArrayKind::NullVr || n == 0 { ptr::null() } else { vrs.as_ptr() };
        let (f, name) = if set { (F::Set, "fmi2SetString") } else { (F::Get, "fmi2GetString") };
        self.call(slot, f, name, Expect::ok_if(n == 0), None, |i| {
            // SAFETY: each non-NULL array holds n elements.
            unsafe {
                if set {
                    (i.api.set_string)(i.c, vr_ptr, n, values.as_ptr())
                } else {
                    (i.api.get_string)(i.c, vr_ptr, n, values.as_mut_ptr())
                }
            }
        });
    }

    fn set(&mut self, slot: Slot, ty: Type, values: &[(u32, f64)], arrays: Arrays) {
        let Some((st, me)) = self.live(slot).map(|l| (l.st, l.me)) else { return };
        let kind = arrays.kind();
        let values: &[(u32, f64)] = if kind == ArrayKind::Empty { &[] } else { values };
        let n = values.len();
        let vrs: Vec<u32> = values.iter().map(|v| v.0).collect();
        // In Model Exchange the master delays the rear inputs: the FMU's own delay is refused.
        let own_delay = |&(vr, v): &(u32, f64)| model_description::by_value_reference(vr).is_some_and(|x| x.binding == Binding::DelayRearInputs) && v as i32 != 0;
        let valid = n == 0 || (kind == ArrayKind::Normal && values.iter().all(|&(vr, v)| settable(vr, ty, v, st)) && !(me && values.iter().any(own_delay)));
        let vr_ptr = if kind == ArrayKind::NullVr || n == 0 { ptr::null() } else { vrs.as_ptr() };
        let null_values = kind == ArrayKind::NullValues || n == 0;
        let reals: Vec<f64> = values.iter().map(|v| v.1).collect();
        let ints: Vec<i32> = values.iter().map(|v| v.1 as i32).collect();
        let name = match ty {
            Type::Real => "fmi2SetReal",
            Type::Integer => "fmi2SetInteger",
            Type::Boolean => "fmi2SetBoolean",
        };
        // In-range parameters may still be refused together ("give no usable model":
        // the state-space matrices would overflow), and finite inputs whose
        // outputs would not be ("beyond what the model can represent").
        let expect = if valid { Expect::Either } else { Expect::Error };
        let outcome = self.call(slot, F::Set, name, expect, None, |i| {
            // SAFETY: each non-NULL array holds n elements.
            unsafe {
                match ty {
                    Type::Real => (i.api.set_real)(i.c, vr_ptr, n, if null_values { ptr::null() } else { reals.as_ptr() }),
                    Type::Integer => (i.api.set_integer)(i.c, vr_ptr, n, if null_values { ptr::null() } else { ints.as_ptr() }),
                    Type::Boolean => (i.api.set_boolean)(i.c, vr_ptr, n, if null_values { ptr::null() } else { ints.as_ptr() }),
                }
            }
        });
        if let Some(o) = outcome {
            if valid && F::Set.allowed_in(st, me) && o.status == ERROR {
                assert_reason(&o, name, &["give no usable model", "beyond what the model can represent"]);
            }
            if o.status != ERROR && ty == Type::Real {
                if let Some(record) = self.live(slot).and_then(|l| l.inputs.as_mut()) {
                    for &(vr, v) in values {
                        if let Some(k) = Inputs::index(vr) {
                            record.values[k] = v;
                        }
                    }
                }
            }
        }
    }

    fn input_derivatives(&mut self, slot: Slot, values: &[(Vr, i8, Real)], arrays: Arrays) {
        let kind = arrays.kind();
        let values: &[(Vr, i8, Real)] = if kind == ArrayKind::Empty { &[] } else { values };
        let n = values.len();
        let vrs: Vec<u32> = values.iter().map(|v| v.0.get()).collect();
        let orders: Vec<i32> = values.iter().map(|v| i32::from(v.1)).collect();
        let slopes: Vec<f64> = values.iter().map(|v| v.2.get(v.0.get())).collect();
        let valid = n == 0 || (kind == ArrayKind::Normal && vrs.iter().zip(&orders).zip(&slopes).all(|((&vr, &o), &s)| is_input(vr) && o == 1 && s.is_finite()));
        let vr_ptr = if kind == ArrayKind::NullVr || n == 0 { ptr::null() } else { vrs.as_ptr() };
        let value_ptr = if kind == ArrayKind::NullValues || n == 0 { ptr::null() } else { slopes.as_ptr() };
        let o = self.call(slot, F::SetRealInputDerivatives, "fmi2SetRealInputDerivatives", Expect::ok_if(valid), None, |i| {
            // SAFETY: each non-NULL array holds n elements.
            unsafe { (i.api.set_real_input_derivatives)(i.c, vr_ptr, n, if n == 0 { ptr::null() } else { orders.as_ptr() }, value_ptr) }
        });
        if o.is_some_and(|o| o.status == OK) {
            if let Some(record) = self.live(slot).and_then(|l| l.inputs.as_mut()) {
                let next = record.slopes.get_or_insert_with(|| vec![0.0; record.values.len()]);
                for (&vr, &s) in vrs.iter().zip(&slopes) {
                    if let Some(k) = Inputs::index(vr) {
                        next[k] = s;
                    }
                }
            }
        }
    }

    /// `fmi2DoStep`, with the end time checked on success.
    fn do_step(&mut self, slot: Slot, current: Current, h: f64, no_set_prior: bool) -> Option<fmi2Status> {
        let live = self.live(slot)?;
        let time = if live.st == St::StepComplete { live.inst.last_successful_time().expect("fmi2GetRealStatus in stepComplete") } else { 0.0 };
        let t = current.get(time, h);
        let far = !t.is_finite() || (t - time).abs() > 1e-6 * time.abs().max(h.abs()).max(1.0);
        let expect = if !(h > 0.0 && h.is_finite()) || far { Expect::Error } else { Expect::Either };
        let o = self.call(slot, F::DoStep, "fmi2DoStep", expect, None, |i| {
            // SAFETY: a live instance.
            unsafe { (i.api.do_step)(i.c, t, h, i32::from(no_set_prior)) }
        })?;
        if o.status == OK {
            let live = self.live(slot).expect("still live");
            let end = live.inst.last_successful_time().expect("fmi2GetRealStatus after a step");
            assert_eq!(end.to_bits(), (t + h).to_bits(), "after fmi2DoStep({t}, {h}) the FMU's time is {end}, not {}", t + h);
            assert!(end.is_finite(), "fmi2DoStep({t}, {h}) returned fmi2OK with the FMU's time at {end}");
            // The inputs end the step at u + h·s; the slopes were for this step only.
            if let Some(record) = live.inputs.as_mut() {
                if let Some(s) = record.slopes.take() {
                    record.values.iter_mut().zip(&s).for_each(|(u, s)| *u += h * s);
                }
                let now = live.inst.get_real(&crate::table::table().inputs).expect("inputs readable after a step");
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&now), bits(&record.values), "after fmi2DoStep({t}, {h}) the inputs are {now:?}, not their end values {:?}", record.values);
            }
        }
        Some(o.status)
    }

    fn status(&mut self, slot: Slot, function: u8, kind: i8, null_value: bool) {
        let kind = kind as fmi2StatusKind;
        let (name, which) = match function % 5 {
            0 => ("fmi2GetStatus", 0),
            1 => ("fmi2GetRealStatus", 1),
            2 => ("fmi2GetIntegerStatus", 2),
            3 => ("fmi2GetBooleanStatus", 3),
            _ => ("fmi2GetStringStatus", 4),
        };
        self.call(slot, F::GetStatus, name, Expect::Either, None, |i| {
            let mut status: fmi2Status = 0;
            let mut real = 0.0;
            let mut int = 0;
            let mut string: fmi2String = ptr::null();
            // SAFETY: every value pointer is NULL or writable.
            unsafe {
                match which {
                    0 => (i.api.get_status)(i.c, kind, if null_value { ptr::null_mut() } else { &mut status }),
                    1 => (i.api.get_real_status)(i.c, kind, if null_value { ptr::null_mut() } else { &mut real }),
                    2 => (i.api.get_integer_status)(i.c, kind, if null_value { ptr::null_mut() } else { &mut int }),
                    3 => (i.api.get_boolean_status)(i.c, kind, if null_value { ptr::null_mut() } else { &mut int }),
                    _ => (i.api.get_string_status)(i.c, kind, if null_value { ptr::null_mut() } else { &mut string }),
                }
            }
        });
    }

    fn get_fmu_state(&mut self, slot: Slot, k: StateSlot, null_pointer: bool) {
        let Some(live) = self.live(slot) else { return };
        let st = live.st;
        let mut p = live.states[usize::from(k)].ptr;
        let o = self.call(slot, F::FmuState, "fmi2GetFMUstate", Expect::ok_if(!null_pointer), None, |i| {
            // SAFETY: NULL (refused) or the host's slot, NULL or holding a state of this FMU.
            unsafe { (i.api.get_fmu_state)(i.c, if null_pointer { ptr::null_mut() } else { &mut p }) }
        });
        if let (Some(o), Some(live)) = (o, self.live(slot)) {
            let saved = &mut live.states[usize::from(k)];
            if o.status == OK {
                assert!(!p.is_null(), "fmi2GetFMUstate returned fmi2OK and no state");
                *saved = Saved { ptr: p, capture: Some(Capture { st, observed: o.before }) };
            } else {
                assert_eq!(p, saved.ptr, "a refused fmi2GetFMUstate changed the host's slot");
            }
        }
    }

    fn set_fmu_state(&mut self, slot: Slot, k: StateSlot, null_state: bool) {
        let Some(live) = self.live(slot) else { return };
        // A restored state brings its own inputs and slopes: no longer tracked.
        live.inputs = None;
        let saved = &live.states[usize::from(k)];
        let p = if null_state { ptr::null_mut() } else { saved.ptr };
        let capture = if p.is_null() { None } else { saved.capture.clone() };
        let foreign = foreign(capture.as_ref(), live.me);
        let o = self.call(slot, F::FmuState, "fmi2SetFMUstate", Expect::ok_if(!p.is_null() && !foreign), capture.as_ref().map(|c| c.st), |i| {
            // SAFETY: NULL (refused) or a state this FMU made and has not freed.
            unsafe { (i.api.set_fmu_state)(i.c, p) }
        });
        if let (Some(o), Some(c)) = (o, capture) {
            if o.status == OK {
                if let (Some(then), Some(now)) = (&c.observed, &o.after) {
                    assert_eq!(now, then, "fmi2SetFMUstate did not give back the values seen when the state was taken");
                }
            }
        }
    }

    fn free_fmu_state(&mut self, slot: Slot, k: StateSlot, null_pointer: bool) {
        let Some(live) = self.live(slot) else { return };
        let mut p = live.states[usize::from(k)].ptr;
        let expect = if null_pointer { Expect::Either } else { Expect::Ok };
        let o = self.call(slot, F::FmuState, "fmi2FreeFMUstate", expect, None, |i| {
            // SAFETY: NULL or the host's slot, NULL or holding a state of this FMU.
            unsafe { (i.api.free_fmu_state)(i.c, if null_pointer { ptr::null_mut() } else { &mut p }) }
        });
        if let (Some(o), Some(live)) = (o, self.live(slot)) {
            if o.status == OK && !null_pointer {
                assert!(p.is_null(), "fmi2FreeFMUstate did not set the host's slot to NULL");
                live.states[usize::from(k)] = Saved::default();
            }
        }
    }

    fn serialize(&mut self, slot: Slot, k: StateSlot, size_delta: i8) {
        let Some(live) = self.live(slot) else { return };
        let p = live.states[usize::from(k)].ptr;
        let capture = live.states[usize::from(k)].capture.clone();
        let mut size = 0usize;
        let Some(o) = self.call(slot, F::FmuState, "fmi2SerializedFMUstateSize", Expect::ok_if(!p.is_null()), None, |i| {
            // SAFETY: NULL (refused) or a state of this FMU; a writable size.
            unsafe { (i.api.serialized_fmu_state_size)(i.c, p, &mut size) }
        }) else {
            return;
        };
        if o.status != OK {
            return;
        }
        let delta = isize::from(size_delta % 9);
        let len = size.saturating_add_signed(delta);
        const SENTINEL: u8 = 0xA5;
        let mut buffer = vec![SENTINEL; len.max(size) + 16];
        let Some(o) = self.call(slot, F::FmuState, "fmi2SerializeFMUstate", Expect::ok_if(len >= size), None, |i| {
            // SAFETY: `buffer` has room for at least `len` bytes.
            unsafe { (i.api.serialize_fmu_state)(i.c, p, buffer.as_mut_ptr() as *mut fmi2Byte, len) }
        }) else {
            return;
        };
        if o.status == OK {
            assert!(buffer[size..].iter().all(|&b| b == SENTINEL), "fmi2SerializeFMUstate wrote past the size it announced");
            buffer.truncate(size);
            if let Some(capture) = capture {
                if self.blobs.len() == POOL {
                    self.blobs.remove(0);
                }
                self.blobs.push(Blob { bytes: buffer, capture });
            }
        } else {
            assert!(buffer.iter().all(|&b| b == SENTINEL), "a refused fmi2SerializeFMUstate wrote into the buffer");
        }
    }

    fn deserialize(&mut self, slot: Slot, k: StateSlot, source: &Source) {
        let pick = |i: u8| (!self.blobs.is_empty()).then(|| &self.blobs[usize::from(i) % self.blobs.len()]);
        let (bytes, expect, capture): (Option<Vec<u8>>, Expect, Option<Capture>) = match source {
            Source::Serialized { index } => match pick(*index) {
                Some(b) => (Some(b.bytes.clone()), Expect::Ok, Some(b.capture.clone())),
                None => return,
            },
            Source::Corrupted { index, at, xor } => match pick(*index) {
                Some(b) => {
                    let mut bytes = b.bytes.clone();
                    let at = usize::from(*at) % bytes.len();
                    bytes[at] ^= xor | 1;
                    (Some(bytes), Expect::Error, None)
                }
                None => return,
            },
            Source::Truncated { index, len } => match pick(*index) {
                Some(b) => (Some(b.bytes[..usize::from(*len) % b.bytes.len()].to_vec()), Expect::Error, None),
                None => return,
            },
            Source::Raw { bytes } => {
                let st = payload(bytes).and_then(state_code).and_then(St::from_code);
                (Some(bytes.clone()), Expect::Either, st.map(|st| Capture { st, observed: None }))
            }
            Source::Null => (None, Expect::Error, None),
            Source::Empty => (Some(Vec::new()), Expect::Error, None),
        };
        let Some(live) = self.live(slot) else { return };
        // Refused as fmi2SetFMUstate would refuse it, so that an accepted state can be set.
        let expect = if expect == Expect::Ok && foreign(capture.as_ref(), live.me) { Expect::Error } else { expect };
        let old = live.states[usize::from(k)].ptr;
        let mut p = old;
        let Some(o) = self.call(slot, F::FmuState, "fmi2DeSerializeFMUstate", expect, None, |i| {
            let (data, size) = match &bytes {
                Some(b) => (b.as_ptr(), b.len()),
                None => (ptr::null(), 16),
            };
            // SAFETY: `data` holds `size` bytes (or is NULL: refused); the slot is NULL or a state of this FMU.
            unsafe { (i.api.de_serialize_fmu_state)(i.c, data as *const fmi2Byte, size, &mut p) }
        }) else {
            return;
        };
        let live = self.live(slot).expect("still live");
        if o.status == OK {
            assert!(!p.is_null(), "fmi2DeSerializeFMUstate returned fmi2OK and no state");
            assert!(old.is_null() || p == old, "fmi2DeSerializeFMUstate replaced the host's state instead of overwriting it");
            let bytes = bytes.expect("accepted bytes");
            assert_eq!(live.inst.serialize(p).as_ref(), Ok(&bytes), "a deserialised state does not serialise back to its bytes");
            let capture = capture.expect("a state code in accepted bytes");
            live.states[usize::from(k)] = Saved { ptr: p, capture: Some(capture) };
        } else {
            assert_eq!(p, old, "a refused fmi2DeSerializeFMUstate changed the host's slot");
        }
    }
}

/// Whether a state taken as `capture` belongs to the other interface's state
/// machine (event mode into Co-Simulation, stepComplete into Model Exchange):
/// it has no meaning in an instance of this one, and is refused.
fn foreign(capture: Option<&Capture>, me: bool) -> bool {
    capture.is_some_and(|c| c.st.model_exchange().is_some_and(|theirs| theirs != me))
}

/// A valid call that was refused names one of `reasons` in its error message,
/// when there is one: the host may have switched the error category off and
/// left others (call tracing) on.
pub(super) fn assert_reason(o: &Outcome, name: &str, reasons: &[&str]) {
    let mut errors = o.messages.iter().filter(|m| m.status != OK).peekable();
    assert!(
        errors.peek().is_none() || errors.any(|m| reasons.iter().any(|r| m.text.contains(r))),
        "{name} refused a valid call for another reason than {reasons:?}: {:?}",
        o.messages
    );
}

impl Drop for Run {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            self.free(false);
            self.free(true);
        }
    }
}

/// A function called with a NULL instance: fmi2Error (or nothing), no crash.
fn null_component(api: &Api, function: u8) {
    let c: fmi2Component = ptr::null_mut();
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut real = 0.0;
    let vr = 0u32;
    let mut size = 0usize;
    // SAFETY: the FMU must check the component before using any other argument.
    let status = unsafe {
        match function % 12 {
            0 => (api.set_debug_logging)(c, 1, 0, ptr::null()),
            1 => (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
            2 => (api.enter_initialization_mode)(c),
            3 => (api.exit_initialization_mode)(c),
            4 => (api.terminate)(c),
            5 => (api.reset)(c),
            6 => (api.get_real)(c, &vr, 1, &mut real),
            7 => (api.set_real)(c, &vr, 1, &real),
            8 => (api.get_fmu_state)(c, &mut state),
            9 => (api.do_step)(c, 0.0, 1e-3, 1),
            10 => (api.serialized_fmu_state_size)(c, state, &mut size),
            _ => {
                (api.free_instance)(c);
                ERROR
            }
        }
    };
    assert_eq!(status, ERROR, "a call with a NULL fmi2Component returned {status}");
    assert!(state.is_null(), "a call with a NULL fmi2Component made a state");
}
