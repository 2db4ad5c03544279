//! Fault tests of the FMU's life cycle through its exported C API: missing or
//! misbehaving loggers, `fmi2FreeInstance` in every state, `fmi2Terminate`
//! twice, `fmi2DoStep` after an error. A host that does any of these must get
//! a refusal with a reason, never a crash.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

mod faults_support;

use std::ffi::{c_char, c_void, CString};
use std::ptr;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering};

use faults_support::*;
use fmi_sys::fmi2::*;
use TwoAxleRailVehicle as fmu;

#[test]
fn a_null_logger_or_null_callbacks_are_refused() {
    assert!(instantiate(Args { logger: None, ..Args::default() }).is_err(), "fmi2Instantiate accepted a NULL logger");
    let guid = CString::new(model_description::guid()).unwrap();
    // SAFETY: NULL callbacks must be refused before they are read.
    let c = unsafe { fmu::fmi2Instantiate(c"x".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), ptr::null(), ptr::null(), 0, 0) };
    assert!(c.is_null(), "fmi2Instantiate accepted NULL callback functions");
}

/// Refusals that the FMU can explain are explained in the log.
#[test]
fn refused_instantiations_say_why() {
    let cases: [(Args, &str); 3] = [
        (Args { guid: Some(c"{wrong}".to_owned()), ..Args::default() }, "fmuGUID"),
        (Args { fmu_type: 7, ..Args::default() }, "fmi2ModelExchange = 0 or fmi2CoSimulation = 1"),
        (Args { name: Some(CString::default()), ..Args::default() }, "instanceName"),
    ];
    for (args, why) in cases {
        let messages = instantiate(args).err().unwrap_or_else(|| panic!("accepted although {why} is wrong"));
        assert!(messages.iter().any(|m| m.status == ERROR && m.text.starts_with("fmi2Instantiate: ") && m.text.contains(why)), "{why}: {messages:?}");
    }
}

/// Drives an instance through errors, warnings and a normal run.
fn busy_run(f: &Fmu) {
    assert_eq!(f.set_real(&["V"], &[f64::NAN]), ERROR); // logged error
    assert_eq!(f.reset(), OK);
    assert_eq!(f.set_real(&["V"], &[40.0]), OK); // unstable: a warning at exit
    assert!(matches!(f.initialize(), OK | WARNING));
    for k in 0..10 {
        assert_eq!(f.set_real(&["track1.y"], &[1e-3]), OK);
        assert_eq!(f.step(f64::from(k) * 1e-3, 1e-3), OK);
    }
    assert_eq!(f.step(0.0, 1e-3), ERROR); // wrong communication point
    assert_eq!(f.terminate(), ERROR); // illegal in the error state
}

#[test]
fn a_logger_that_ignores_its_arguments_is_harmless() {
    let f = instantiate(Args { logger: variadic(ignoring_logger), logging_on: true, ..Args::default() }).expect("instantiated");
    busy_run(&f);
}

/// fmi-sys's formatting shim (real varargs, `vsnprintf`) with a name full of
/// conversions: the FMU must pass names and messages as arguments, never as
/// the format, or `%n` would write through a garbage pointer.
#[test]
fn a_formatting_logger_with_printf_conversions_in_the_name_is_harmless() {
    let logger: fmi2CallbackLogger = Some(fmi_sys::fmi2::logger::callback_logger_handler);
    let f = instantiate(Args { name: Some(c"%s%n%n%s%x%p".to_owned()), logger, logging_on: true, ..Args::default() }).expect("instantiated");
    busy_run(&f);
    let bad_guid = instantiate(Args { guid: Some(c"%n%n%n%s".to_owned()), logger, ..Args::default() });
    assert!(bad_guid.is_err());
}

/// The logger of instance A steps instance B from inside its callback (a
/// host that reacts to messages): both instances must stay consistent.
#[test]
fn a_logger_that_calls_into_another_instance_is_harmless() {
    static OTHER: AtomicPtr<c_void> = AtomicPtr::new(ptr::null_mut());
    unsafe extern "C" fn reentrant(_: fmi2ComponentEnvironment, _: fmi2String, _: fmi2Status, _: fmi2String, _: fmi2String, _: *const c_char) {
        // Set while B is live, cleared before it is freed.
        let other = OTHER.load(Ordering::SeqCst);
        if !other.is_null() {
            let mut t = 0.0;
            // SAFETY: a live instance of this FMU.
            unsafe {
                fmu::fmi2GetRealStatus(other, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t);
                fmu::fmi2DoStep(other, t, 1e-3, 1);
            }
        }
    }
    let b = fmu();
    assert_eq!(b.initialize(), OK);
    OTHER.store(b.c, Ordering::SeqCst);
    let a = instantiate(Args { logger: variadic(reentrant), logging_on: true, ..Args::default() }).expect("instantiated");
    busy_run(&a);
    OTHER.store(ptr::null_mut(), Ordering::SeqCst);
    let steps = (b.time() / 1e-3).round();
    assert!(steps > 10.0, "B was stepped from A's logger {steps} times");
    assert_outputs_finite(&b, "the instance stepped from a logger");
}

/// The logger of an instance calls back into that same instance (a host that
/// adjusts logging when it sees a message). The FMU hands messages out after
/// it has finished with the instance, so the two calls never hold it at once.
#[test]
fn a_logger_that_calls_into_its_own_instance_is_harmless() {
    static SELF: AtomicPtr<c_void> = AtomicPtr::new(ptr::null_mut());
    static INNER_OK: AtomicUsize = AtomicUsize::new(0);
    thread_local!(static INSIDE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) });
    unsafe extern "C" fn reentrant(_: fmi2ComponentEnvironment, _: fmi2String, _: fmi2Status, _: fmi2String, _: fmi2String, _: *const c_char) {
        let me = SELF.load(Ordering::SeqCst);
        // The inner call logs too (call tracing is on): one level only.
        if me.is_null() || INSIDE.with(|i| i.replace(true)) {
            return;
        }
        // Legal in every state, and it changes the very logger that is
        // calling (all categories on, as they are).
        // SAFETY: the live instance whose call is logging; no categories.
        if unsafe { fmu::fmi2SetDebugLogging(me, 1, 0, ptr::null()) } == OK {
            INNER_OK.fetch_add(1, Ordering::SeqCst);
        }
        INSIDE.with(|i| i.set(false));
    }
    let f = instantiate(Args { logger: variadic(reentrant), logging_on: true, ..Args::default() }).expect("instantiated");
    SELF.store(f.c, Ordering::SeqCst);
    busy_run(&f);
    assert_eq!(f.step(0.0, -1.0), ERROR, "refused (and logged) in the error state");
    SELF.store(ptr::null_mut(), Ordering::SeqCst);
    let inner = INNER_OK.load(Ordering::SeqCst);
    assert!(inner > 10, "the logger read V from its own instance {inner} times");
}

/// An instance brought to each state of the standard's state machine.
fn in_state(state: &str) -> Fmu {
    let f = fmu();
    match state {
        "instantiated" => {}
        "initializationMode" => {
            assert_eq!(f.setup(0.0), OK);
            assert_eq!(f.enter(), OK);
        }
        "stepComplete" | "terminated" | "error" => {
            assert_eq!(f.initialize(), OK);
            assert_eq!(f.step(0.0, 1e-3), OK);
            match state {
                "terminated" => assert_eq!(f.terminate(), OK),
                "error" => assert_eq!(f.step(0.0, -1.0), ERROR),
                _ => {}
            }
        }
        _ => unreachable!(),
    }
    f
}

const STATES: [&str; 5] = ["instantiated", "initializationMode", "stepComplete", "terminated", "error"];

#[test]
fn free_instance_in_every_state() {
    for state in STATES {
        // A state copy outstanding while the instance goes: the host frees it first.
        let f = in_state(state);
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a live instance and a slot.
        assert_eq!(unsafe { fmu::fmi2GetFMUstate(f.c, &mut s) }, OK, "{state}");
        assert_eq!(unsafe { fmu::fmi2FreeFMUstate(f.c, &mut s) }, OK, "{state}");
        f.free();
    }
    // SAFETY: NULL is a no-op.
    unsafe { fmu::fmi2FreeInstance(ptr::null_mut()) };
}

#[test]
fn terminate_twice_is_refused_the_second_time() {
    let f = in_state("stepComplete");
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.terminate(), ERROR);
    assert!(f.journal.has(ERROR, "fmi2Terminate: illegal call in state Terminated"), "{:?}", f.journal.take());
}

#[test]
fn do_step_after_an_error_is_refused_until_reset() {
    let f = in_state("stepComplete");
    let before = f.get(&outputs()).unwrap();
    let t = f.time();
    assert_eq!(f.step(t, f64::NAN), ERROR);
    assert!(f.journal.has(ERROR, "communicationStepSize = NaN"));
    assert_eq!(f.step(t, 1e-3), ERROR, "fmi2DoStep accepted after an error");
    assert!(f.journal.has(ERROR, "fmi2DoStep: illegal call in state Error"));
    assert_eq!(f.get(&outputs()).unwrap(), before, "the refused step changed the outputs");
    assert_eq!(f.reset(), OK);
    assert_eq!(f.initialize(), OK);
    assert_eq!(f.step(0.0, 1e-3), OK, "fmi2Reset did not leave the error state");
}

/// A state taken before the error brings the instance back (FMI 2.0, 2.1.8).
#[test]
fn a_state_from_before_the_error_restores_a_steppable_instance() {
    let f = in_state("stepComplete");
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: a live instance and a slot.
    unsafe {
        assert_eq!(fmu::fmi2GetFMUstate(f.c, &mut s), OK);
        let t = f.time();
        assert_eq!(f.step(0.0, 1e-3), ERROR);
        assert_eq!(fmu::fmi2SetFMUstate(f.c, s), OK);
        assert_eq!(f.step(t, 1e-3), OK);
        assert_eq!(fmu::fmi2FreeFMUstate(f.c, &mut s), OK);
    }
}

/// NULL and zero-length arrays: refused with a reason, or a no-op.
#[test]
fn null_and_empty_arrays() {
    let f = in_state("stepComplete");
    let mut v = 0.0;
    // SAFETY: every non-NULL pointer is valid for the count given.
    unsafe {
        assert_eq!(fmu::fmi2GetReal(f.c, ptr::null(), 0, ptr::null_mut()), OK);
        assert_eq!(fmu::fmi2SetReal(f.c, ptr::null(), 0, ptr::null()), OK);
        assert_eq!(fmu::fmi2GetReal(f.c, &vr("carbody.y"), 1, ptr::null_mut()), ERROR);
    }
    assert!(f.journal.has(ERROR, "NULL"));
    let g = in_state("stepComplete");
    // SAFETY: as above.
    unsafe {
        assert_eq!(fmu::fmi2SetReal(g.c, ptr::null(), 2, &v), ERROR);
        assert_eq!(fmu::fmi2GetRealStatus(g.c, fmi2StatusKind_fmi2LastSuccessfulTime, ptr::null_mut()), ERROR);
        assert_eq!(fmu::fmi2GetReal(ptr::null_mut(), &vr("carbody.y"), 1, &mut v), ERROR);
    }
}
