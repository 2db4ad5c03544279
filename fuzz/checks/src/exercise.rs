//! Every FMI function in every state, refusals and error paths included,
//! against any [`Api`]: `scripts/memcheck` runs it on the shipped shared
//! library under valgrind (`memcheck-host`), and `tests/exercise.rs` runs it
//! in-process. A status other than fmi2OK / fmi2Warning / fmi2Error, or a
//! broken promise of the standard, panics.

use std::ffi::CString;
use std::ptr;

use fmi_sys::fmi2::*;

use crate::host::{Api, Instance, InstantiateArgs, LoggerKind, ERROR, OK, WARNING};
use crate::table::{table, vr};

/// The states an instance is brought to before each call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
    Error,
}

pub const PHASES: [Phase; 5] = [Phase::Instantiated, Phase::Initialization, Phase::StepComplete, Phase::Terminated, Phase::Error];

/// How many calls of each outcome.
#[derive(Debug, Default)]
pub struct Tally {
    pub ok: usize,
    pub warning: usize,
    pub error: usize,
    pub instances: usize,
}

impl Tally {
    fn count(&mut self, s: fmi2Status) {
        match s {
            OK => self.ok += 1,
            WARNING => self.warning += 1,
            ERROR => self.error += 1,
            other => panic!("status {other}: only fmi2OK, fmi2Warning and fmi2Error are expected"),
        }
    }
}

/// An instance in `phase`, reached with the delay line and input derivatives in use.
fn instance_in(api: Api, phase: Phase, tally: &mut Tally) -> Instance {
    let i = Instance::default_cs(api);
    tally.instances += 1;
    if phase == Phase::Instantiated {
        return i;
    }
    let delay = vr("delayRearInputs");
    // SAFETY: one value reference and one value.
    assert_eq!(unsafe { (api.set_boolean)(i.c, &delay, 1, &1) }, OK);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!((api.setup_experiment)(i.c, 0, 0.0, 0.0, 1, 10.0), OK);
        assert_eq!((api.enter_initialization_mode)(i.c), OK);
    }
    if phase == Phase::Initialization {
        return i;
    }
    // SAFETY: a live instance.
    tally.count(unsafe { (api.exit_initialization_mode)(i.c) });
    let y1 = vr("track1.y");
    let order = 1;
    for k in 0..5 {
        let t = f64::from(k) * 1e-3;
        assert_eq!(i.set_real(&[y1], &[1e-3 * f64::from(k)]), OK);
        // SAFETY: one element each.
        assert_eq!(unsafe { (api.set_real_input_derivatives)(i.c, &y1, 1, &order, &0.5) }, OK);
        assert_eq!(i.do_step(t, 1e-3), OK);
    }
    match phase {
        // SAFETY: a live instance.
        Phase::Terminated => assert_eq!(unsafe { (api.terminate)(i.c) }, OK),
        Phase::Error => assert_eq!(i.do_step(0.0, -1.0), ERROR),
        _ => {}
    }
    i
}

/// One call of every function on a fresh instance in every phase, then fmi2FreeInstance.
pub fn run(api: Api) -> Tally {
    let mut tally = Tally::default();
    global_functions(api);
    refused_instantiations(api);
    for phase in PHASES {
        for (name, call) in calls() {
            let i = instance_in(api, phase, &mut tally);
            let s = call(&i);
            tally.count(s);
            assert!(s == ERROR || phase != Phase::Error || name.starts_with("fmi2Get") || name.contains("FMUstate") || name == "fmi2Reset" || name == "fmi2SetDebugLogging",
                "{name} succeeded in the error state");
            i.journal.assert_contract();
        }
    }
    round_trips(api, &mut tally);
    tally
}

fn global_functions(api: Api) {
    // SAFETY: no arguments; static strings back.
    unsafe {
        assert_eq!(std::ffi::CStr::from_ptr((api.get_types_platform)()).to_str(), Ok("default"));
        assert_eq!(std::ffi::CStr::from_ptr((api.get_version)()).to_str(), Ok("2.0"));
        (api.free_instance)(ptr::null_mut());
    }
}

/// Every way fmi2Instantiate must return NULL.
fn refused_instantiations(api: Api) {
    let good = InstantiateArgs::default();
    let cases = [
        InstantiateArgs { logger: LoggerKind::Null, ..good.clone() },
        InstantiateArgs { name: None, ..good.clone() },
        InstantiateArgs { name: Some(CString::default()), ..good.clone() },
        InstantiateArgs { guid: Some(c"{00000000-0000-0000-0000-000000000000}".to_owned()), ..good.clone() },
        InstantiateArgs { guid: None, ..good.clone() },
        InstantiateArgs { fmu_type: 7, ..good.clone() },
    ];
    for args in cases {
        assert!(Instance::new(api, &args).is_err(), "fmi2Instantiate accepted {args:?}");
    }
    let p = good.guid.as_ref().expect("a GUID").as_ptr();
    // SAFETY: NULL callbacks must be refused before anything is read through them.
    let c = unsafe { (api.instantiate)(c"x".as_ptr(), fmi2Type_fmi2CoSimulation, p, ptr::null(), ptr::null(), 0, 0) };
    assert!(c.is_null(), "fmi2Instantiate accepted NULL callbacks");
}

type Call = fn(&Instance) -> fmi2Status;

/// One call of each function with ordinary arguments.
fn calls() -> Vec<(&'static str, Call)> {
    // SAFETY (all): live instance; every array holds the count passed with it.
    vec![
        ("fmi2SetDebugLogging", |i| unsafe {
            let c = [c"logCalls".as_ptr(), c"logStatusError".as_ptr()];
            (i.api.set_debug_logging)(i.c, 1, 2, c.as_ptr())
        }),
        ("fmi2SetupExperiment", |i| unsafe { (i.api.setup_experiment)(i.c, 1, 1e-6, 0.0, 0, 0.0) }),
        ("fmi2EnterInitializationMode", |i| unsafe { (i.api.enter_initialization_mode)(i.c) }),
        ("fmi2ExitInitializationMode", |i| unsafe { (i.api.exit_initialization_mode)(i.c) }),
        ("fmi2Terminate", |i| unsafe { (i.api.terminate)(i.c) }),
        ("fmi2Reset", |i| unsafe { (i.api.reset)(i.c) }),
        ("fmi2GetReal", |i| i.get_real(&table().reals).map_or_else(|s| s, |_| OK)),
        ("fmi2GetReal(calculated)", |i| i.get_real(&[vr("f11"), vr("Td"), vr("maxRealEigenvalue")]).map_or_else(|s| s, |_| OK)),
        ("fmi2GetInteger", |i| unsafe {
            let t = table();
            let mut v = vec![0; t.integers.len()];
            (i.api.get_integer)(i.c, t.integers.as_ptr(), v.len(), v.as_mut_ptr())
        }),
        ("fmi2GetBoolean", |i| unsafe {
            let t = table();
            let mut v = vec![0; t.booleans.len()];
            (i.api.get_boolean)(i.c, t.booleans.as_ptr(), v.len(), v.as_mut_ptr())
        }),
        ("fmi2GetString", |i| unsafe {
            let mut s: fmi2String = ptr::null();
            (i.api.get_string)(i.c, &0, 1, &mut s)
        }),
        ("fmi2SetReal", |i| {
            // Every input: the front track, and a port (the others 0).
            let vrs = &table().inputs;
            let values: Vec<f64> = vrs.iter().map(|&v| if v == vr("track1.y") { 1e-3 } else if v == vr("track1.curvature") { 1e-4 } else if v == vr("track1.cant") { 0.01 } else if v == vr("actuator1.force") { 500.0 } else { 0.0 }).collect();
            i.set_real(vrs, &values)
        }),
        ("fmi2SetReal(unknown)", |i| i.set_real(&[u32::MAX], &[1.0])),
        ("fmi2SetReal(NaN)", |i| i.set_real(&[vr("track1.y")], &[f64::NAN])),
        ("fmi2SetInteger", |i| unsafe { (i.api.set_integer)(i.c, &vr("lateralLayout"), 1, &6) }),
        ("fmi2SetBoolean", |i| unsafe { (i.api.set_boolean)(i.c, &vr("delayRearInputs"), 1, &0) }),
        ("fmi2SetString", |i| unsafe { (i.api.set_string)(i.c, &0, 1, &c"x".as_ptr()) }),
        ("fmi2SetReal(NULL)", |i| unsafe { (i.api.set_real)(i.c, ptr::null(), 3, ptr::null()) }),
        ("fmi2GetFMUstate+Set+Free", |i| {
            let s = i.get_state();
            let Ok(mut s) = s else { return s.unwrap_err() };
            let r = i.set_state(s);
            assert_eq!(i.free_state(&mut s), OK);
            r
        }),
        ("fmi2SerializeFMUstate+DeSerialize", |i| {
            let Ok(mut s) = i.get_state() else { return ERROR };
            let bytes = i.serialize(s);
            let r = match &bytes {
                Ok(b) => i.deserialize(b, &mut s),
                Err(e) => *e,
            };
            assert_eq!(i.free_state(&mut s), OK);
            r
        }),
        ("fmi2DeSerializeFMUstate(garbage)", |i| {
            let mut s: fmi2FMUstate = ptr::null_mut();
            i.deserialize(b"TARVSTAT\x01\0\0\0garbage", &mut s)
        }),
        ("fmi2SerializeFMUstate(short buffer)", |i| unsafe {
            let Ok(mut s) = i.get_state() else { return ERROR };
            let mut b = [0u8; 8];
            let r = (i.api.serialize_fmu_state)(i.c, s, b.as_mut_ptr() as *mut fmi2Byte, b.len());
            assert_eq!(i.free_state(&mut s), OK);
            r
        }),
        ("fmi2GetDirectionalDerivative", |i| unsafe {
            let mut dv = 0.0;
            (i.api.get_directional_derivative)(i.c, &vr("carbody.y"), 1, &vr("track1.y"), 1, &1.0, &mut dv)
        }),
        ("fmi2SetRealInputDerivatives", |i| unsafe { (i.api.set_real_input_derivatives)(i.c, &vr("track1.y"), 1, &1, &0.1) }),
        ("fmi2GetRealOutputDerivatives", |i| unsafe {
            let mut v = 0.0;
            (i.api.get_real_output_derivatives)(i.c, &vr("carbody.y"), 1, &1, &mut v)
        }),
        ("fmi2DoStep", |i| {
            let t = i.last_successful_time().unwrap_or(0.0);
            i.do_step(t, 1e-3)
        }),
        ("fmi2DoStep(h = 0)", |i| i.do_step(0.0, 0.0)),
        ("fmi2CancelStep", |i| unsafe { (i.api.cancel_step)(i.c) }),
        ("fmi2GetStatus", |i| unsafe {
            let mut s = 0;
            (i.api.get_status)(i.c, fmi2StatusKind_fmi2DoStepStatus, &mut s)
        }),
        ("fmi2GetRealStatus", |i| unsafe {
            let mut v = 0.0;
            (i.api.get_real_status)(i.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v)
        }),
        ("fmi2GetIntegerStatus", |i| unsafe {
            let mut v = 0;
            (i.api.get_integer_status)(i.c, fmi2StatusKind_fmi2PendingStatus, &mut v)
        }),
        ("fmi2GetBooleanStatus", |i| unsafe {
            let mut v = 0;
            (i.api.get_boolean_status)(i.c, fmi2StatusKind_fmi2Terminated, &mut v)
        }),
        ("fmi2GetStringStatus", |i| unsafe {
            let mut v: fmi2String = ptr::null();
            (i.api.get_string_status)(i.c, fmi2StatusKind_fmi2PendingStatus, &mut v)
        }),
    ]
}

/// A longer run: states taken mid-run, serialised, restored into a second
/// instance and continued there, compared with the original; then reset.
fn round_trips(api: Api, tally: &mut Tally) {
    let a = instance_in(api, Phase::StepComplete, tally);
    let b = instance_in(api, Phase::StepComplete, tally);
    let mut s = a.get_state().expect("fmi2GetFMUstate");
    let bytes = a.serialize(s).expect("serialising");
    let mut into_b: fmi2FMUstate = ptr::null_mut();
    assert_eq!(b.deserialize(&bytes, &mut into_b), OK);
    assert_eq!(b.set_state(into_b), OK);
    let t0 = a.last_successful_time().expect("time");
    for k in 0..50 {
        let t = t0 + f64::from(k) * 1e-3;
        for i in [&a, &b] {
            assert_eq!(i.set_real(&[vr("track1.y")], &[(t * 7.0).sin() * 1e-3]), OK);
            assert_eq!(i.do_step(t, 1e-3), OK);
        }
    }
    let outputs = &table().outputs;
    assert_eq!(a.get_real(outputs), b.get_real(outputs), "a restored copy diverged from its original");
    assert_eq!(a.set_state(s), OK);
    assert_eq!(a.free_state(&mut s), OK);
    assert_eq!(b.free_state(&mut into_b), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { (api.reset)(a.c) }, OK);
    assert_eq!(a.initialize(0.0), OK);
    assert_eq!(a.do_step(0.0, 1e6), OK, "a step of 1e6 s");
}
