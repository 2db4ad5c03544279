//! The shell's C boundary with a toy model exported by `export_fmu!` into
//! this test binary, called as an importer would: a panicking model becomes
//! `fmi2Fatal` with a message (never an unwind into C), errors are sticky,
//! FMU states round-trip and refuse foreign bytes, and FOH inputs move along
//! their derivatives.
//!
//! The logger: `fmi2CallbackLogger` is C-variadic and stable Rust cannot
//! define one; on x86-64 System V a function with the five fixed parameters
//! plus the one `"%s"` argument the shell passes receives exactly those (the
//! caller cleans up), so it is cast to the variadic type. Hence the target gate.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ffi::{c_char, CStr, CString};
use std::sync::Mutex;

use fmi2_export::fmi_sys::fmi2::*;
use fmi2_export::{CallError, Description, Model, Range, Reader, Signals, State, Step, Success, TableBuilder, Variable, Writer};

/// `y = gain · u`, with a running integral `z` of `u` (exact under FOH), and a
/// parameter that makes the next step panic.
#[derive(Clone)]
struct Toy {
    gain: f64,
    panic_on_step: bool,
    z: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum B {
    U,
    Gain,
    PanicOnStep,
    Y,
    Z,
}

impl Model for Toy {
    type Binding = B;
    type Saved = Toy;

    fn describe() -> Description<B> {
        let mut b = TableBuilder::default();
        b.input("u", "m", "input", B::U);
        b.parameter("gain", "1", 2.0, Range::Finite, "gain", B::Gain);
        b.push("panicOnStep", fmi2_export::Causality::Parameter, fmi2_export::Type::Boolean, "", "panic in the next step", Some(0.0), None, B::PanicOnStep);
        b.output("y", "m", "gain u", B::Y);
        b.output("z", "1", "integral of u", B::Z);
        Description {
            model_identifier: "Toy",
            description: "toy".into(),
            version: "0",
            default_experiment: (1.0, 0.1),
            can_interpolate_inputs: true,
            state_magic: *b"TOYSTATE",
            state_version: 3,
            display_units: Vec::new(),
            guid: None,
            variables: b.build(),
        }
    }
    fn new(_: &[Variable<B>]) -> Toy {
        Toy { gain: 2.0, panic_on_step: false, z: 0.0 }
    }
    fn get(&mut self, v: &Variable<B>, s: &Signals) -> Result<f64, CallError> {
        Ok(match v.binding {
            B::Gain => self.gain,
            B::PanicOnStep => f64::from(u8::from(self.panic_on_step)),
            B::Y => self.gain * s.inputs[0],
            B::Z => self.z,
            B::U => unreachable!(),
        })
    }
    fn set(&mut self, changes: &[(&Variable<B>, f64)], _: &Signals) -> Result<(), CallError> {
        for (v, x) in changes {
            match v.binding {
                B::Gain => self.gain = *x,
                B::PanicOnStep => self.panic_on_step = *x != 0.0,
                _ => {}
            }
        }
        Ok(())
    }
    fn exit_initialization(&mut self, _: &Signals) -> Result<Success, CallError> {
        Ok(if self.gain < 0.0 { Success::Warning("a negative gain".into()) } else { Success::Ok })
    }
    fn do_step(&mut self, step: &Step) -> Result<(), CallError> {
        assert!(!self.panic_on_step, "the toy panics as asked");
        // ∫ (u + s t) dt over h, exactly
        self.z += step.h * step.inputs[0] + 0.5 * step.h * step.h * step.slopes.map_or(0.0, |s| s[0]);
        Ok(())
    }
    fn capture(&self) -> Toy {
        self.clone()
    }
    fn restore(&mut self, s: &Toy) {
        *self = s.clone();
    }
    fn encode(s: &Toy, signals: &Signals, w: &mut Writer) {
        w.f64(s.gain);
        w.bool(s.panic_on_step);
        w.f64(s.z);
        signals.encode(w);
    }
    fn decode(r: &mut Reader, _: State, n: usize) -> Result<(Toy, Signals), String> {
        let toy = Toy { gain: r.f64()?, panic_on_step: r.bool()?, z: r.f64()? };
        Ok((toy, Signals::decode(r, n)?))
    }
    fn documentation() -> String {
        "<p>toy</p>".into()
    }
}

fmi2_export::export_fmu!(Toy);

static LOG: Mutex<Vec<(fmi2Status, String, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(_: fmi2ComponentEnvironment, _: fmi2String, status: fmi2Status, category: fmi2String, format: fmi2String, message: *const c_char) {
    // SAFETY: the shell passes NUL-terminated strings, "%s" and one string argument.
    let (category, format, message) = unsafe { (CStr::from_ptr(category), CStr::from_ptr(format), CStr::from_ptr(message)) };
    assert_eq!(format.to_bytes(), b"%s");
    LOG.lock().unwrap().push((status, category.to_string_lossy().into(), message.to_string_lossy().into()));
}

type Fixed = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, *const c_char);

fn callbacks() -> fmi2CallbackFunctions {
    // SAFETY: same size; the ABI argument is in the module docs.
    let logger = unsafe { std::mem::transmute::<Fixed, unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...)>(logger) };
    fmi2CallbackFunctions { logger: Some(logger), allocateMemory: None, freeMemory: None, stepFinished: None, componentEnvironment: std::ptr::null_mut() }
}

fn guid() -> CString {
    CString::new(fmi2_export::Table::new(Toy::describe()).guid).unwrap()
}

/// An instance in step mode (logging on); the messages so far are dropped.
fn running(cb: &fmi2CallbackFunctions) -> fmi2Component {
    // SAFETY: valid strings and callbacks that outlive the instance.
    let c = unsafe { fmi2Instantiate(c"toy".as_ptr(), fmi2Type_fmi2CoSimulation, guid().as_ptr(), std::ptr::null(), cb, 0, 1) };
    assert!(!c.is_null());
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Status_fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
    c
}

fn real(c: fmi2Component, vr: u32) -> (fmi2Status, f64) {
    let mut v = f64::NAN;
    // SAFETY: one reference, one value.
    (unsafe { fmi2GetReal(c, &vr, 1, &mut v) }, v)
}

fn messages_containing(needle: &str) -> usize {
    LOG.lock().unwrap().iter().filter(|(_, _, m)| m.contains(needle)).count()
}

#[test]
fn a_panicking_model_gives_fatal_and_only_free_remains() {
    let cb = callbacks();
    let c = running(&cb);
    // SAFETY: one reference and value each.
    assert_eq!(unsafe { fmi2SetBoolean(c, &2, 1, &1) }, fmi2Status_fmi2Error, "a parameter after initialisation");
    assert_eq!(fmi2Reset(c), fmi2Status_fmi2OK);
    // SAFETY: as above.
    assert_eq!(unsafe { fmi2SetBoolean(c, &2, 1, &1) }, fmi2Status_fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
    assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), fmi2Status_fmi2Fatal);
    assert!(messages_containing("fmi2DoStep: internal error, the instance is unusable: the toy panics as asked") > 0);
    assert_eq!(real(c, 3).0, fmi2Status_fmi2Error, "fmi2GetReal after fmi2Fatal");
    assert_eq!(fmi2Reset(c), fmi2Status_fmi2Error, "fmi2Reset after fmi2Fatal");
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn foh_inputs_move_along_their_derivatives_and_the_integral_is_exact() {
    let cb = callbacks();
    let c = running(&cb);
    // SAFETY: one element per array.
    unsafe {
        assert_eq!(fmi2SetReal(c, &0, 1, &1.0), fmi2Status_fmi2OK);
        assert_eq!(fmi2SetRealInputDerivatives(c, &0, 1, &1, &4.0), fmi2Status_fmi2OK);
    }
    assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), fmi2Status_fmi2OK);
    // u = 1 + 4t over 0.5 s: u(0.5) = 3, ∫ = 0.5 + 0.5 = 1; then held (the derivative was for one step)
    assert_eq!(real(c, 0), (fmi2Status_fmi2OK, 3.0));
    assert_eq!(real(c, 3), (fmi2Status_fmi2OK, 6.0));
    assert_eq!(real(c, 4), (fmi2Status_fmi2OK, 1.0));
    assert_eq!(fmi2DoStep(c, 0.5, 0.5, 1), fmi2Status_fmi2OK);
    assert_eq!(real(c, 4), (fmi2Status_fmi2OK, 2.5));
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn fmu_states_round_trip_and_foreign_bytes_are_refused() {
    let cb = callbacks();
    let c = running(&cb);
    // SAFETY: one element per array; the state slot is ours.
    unsafe {
        assert_eq!(fmi2SetReal(c, &0, 1, &1.0), fmi2Status_fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, 1), fmi2Status_fmi2OK);
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2Status_fmi2OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut size), fmi2Status_fmi2OK);
        let mut bytes = vec![0 as fmi2Byte; size];
        assert_eq!(fmi2SerializeFMUstate(c, s, bytes.as_mut_ptr(), size), fmi2Status_fmi2OK);
        assert_eq!(&bytes[..8].iter().map(|&b| b as u8).collect::<Vec<_>>(), b"TOYSTATE");
        assert_eq!(fmi2DoStep(c, 1.0, 1.0, 1), fmi2Status_fmi2OK);
        assert_eq!(real(c, 4).1, 2.0);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut s2), fmi2Status_fmi2OK);
        assert_eq!(fmi2SetFMUstate(c, s2), fmi2Status_fmi2OK);
        assert_eq!(real(c, 4).1, 1.0, "the integral is back");
        assert_eq!(fmi2DoStep(c, 1.0, 1.0, 1), fmi2Status_fmi2OK, "and the time");
        // version 3 is this FMU's; another version is refused by number
        bytes[8] = 4;
        let mut s3: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2DeSerializeFMUstate(c, bytes.as_ptr(), size, &mut s3), fmi2Status_fmi2Error);
        assert!(messages_containing("format version 4 is not supported (this FMU reads version 3)") > 0);
        assert_eq!(fmi2SetFMUstate(c, s), fmi2Status_fmi2OK, "a saved state restarts after an error");
        assert_eq!(fmi2DoStep(c, 1.0, 1.0, 1), fmi2Status_fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2Status_fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut s2), fmi2Status_fmi2OK);
        assert!(s.is_null() && s2.is_null());
        fmi2FreeInstance(c);
    }
}

#[test]
fn warnings_from_the_model_reach_the_logger_and_the_status() {
    let cb = callbacks();
    // SAFETY: valid strings and callbacks.
    let c = unsafe { fmi2Instantiate(c"toy-w".as_ptr(), fmi2Type_fmi2CoSimulation, guid().as_ptr(), std::ptr::null(), &cb, 0, 0) };
    // SAFETY: one element each.
    assert_eq!(unsafe { fmi2SetReal(c, &1, 1, &-1.0) }, fmi2Status_fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Status_fmi2Warning);
    assert!(messages_containing("fmi2ExitInitializationMode: a negative gain") > 0);
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(c) };
}

/// The calls of every step take fast paths for the usual values; whatever
/// those do not take (a refusal, a parameter among the inputs) is refused or
/// set with the same message and effect as before.
#[test]
fn every_step_calls_refuse_by_name_and_set_in_order() {
    let cb = callbacks();
    let refused = |call: &dyn Fn(fmi2Component) -> fmi2Status, message: &str| {
        let c = running(&cb);
        assert_eq!(call(c), fmi2Status_fmi2Error, "{message}");
        assert!(messages_containing(message) > 0, "no message {message:?}");
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(c) };
    };
    // SAFETY (every closure): the arrays hold the announced number of elements.
    refused(&|c| unsafe { fmi2SetReal(c, [0, 0].as_ptr(), 2, [1.0, f64::NAN].as_ptr()) }, "fmi2SetReal: variable u = NaN is not allowed: inputs must be finite");
    refused(&|c| unsafe { fmi2SetReal(c, [0, 1].as_ptr(), 2, [1.0, 3.0].as_ptr()) }, "fmi2SetReal: variable gain is a fixed parameter: it cannot be set after initialisation");
    refused(&|c| unsafe { fmi2SetReal(c, &99, 1, &1.0) }, "fmi2SetReal: value reference 99 is unknown");
    refused(&|c| unsafe { fmi2SetRealInputDerivatives(c, &3, 1, &1, &1.0) }, "variable y is not an input: only inputs take derivatives");
    refused(&|c| unsafe { fmi2SetRealInputDerivatives(c, &0, 1, &2, &1.0) }, "derivative order 2 for u is not supported");
    refused(&|c| unsafe { fmi2SetRealInputDerivatives(c, &0, 1, &1, &f64::INFINITY) }, "derivative of u = inf is not allowed: it must be finite");
    refused(&|c| unsafe { fmi2SetRealInputDerivatives(c, &2, 1, &1, &1.0) }, "variable panicOnStep (value reference 2) is of type Boolean, not Real");

    let c = running(&cb);
    // SAFETY: two references and values; then the lists of each get.
    unsafe {
        assert_eq!(fmi2SetReal(c, [0, 0].as_ptr(), 2, [1.0, 2.5].as_ptr()), fmi2Status_fmi2OK, "the later value of a repeated reference wins");
        let mut out = [0.0; 2];
        assert_eq!(fmi2GetReal(c, [3, 0].as_ptr(), 2, out.as_mut_ptr()), fmi2Status_fmi2OK);
        assert_eq!(out, [5.0, 2.5]);
        // Another list right after (the shell keeps the last one checked): read afresh.
        assert_eq!(fmi2GetReal(c, [0, 1, 3].as_ptr(), 3, [0.0; 3].as_mut_ptr()), fmi2Status_fmi2OK);
        let mut three = [0.0; 3];
        assert_eq!(fmi2GetReal(c, [1, 3, 0].as_ptr(), 3, three.as_mut_ptr()), fmi2Status_fmi2OK);
        assert_eq!(three, [2.0, 5.0, 2.5]);
        assert_eq!(fmi2GetReal(c, [3, 2].as_ptr(), 2, out.as_mut_ptr()), fmi2Status_fmi2Error, "a Boolean in a Real list");
    }
    assert!(messages_containing("fmi2GetReal: variable panicOnStep (value reference 2) is of type Boolean, not Real") > 0);
    // SAFETY: freed once.
    unsafe { fmi2FreeInstance(c) };
}
