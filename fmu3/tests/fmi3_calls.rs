//! The FMI 3.0 edition through its exported C functions, in process (the
//! crate is also an rlib), as an importer calls them: Co-Simulation steps
//! equal the shared instance's (the FMI 2.0 edition's body) bit for bit, and
//! the FMI 3.0 specifics (event mode refused, time, adjoint derivatives, the
//! state machine, FMU states) behave as declared. FMI 3.0's log callback is
//! not variadic, so a plain Rust function collects the messages.

use std::ffi::{CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi3_export::fmi2_export::instance::Instance;
use fmi3_export::fmi2_export::{self, Model, TableCache, Type};
use fmi3_export::fmi_sys::fmi3::*;
use TwoAxleRailVehicleFmi3 as fmu;
use TwoAxleRailVehicleFmi3::VehicleInstance;

const OK: fmi3Status = fmi3Status_fmi3OK;
const ERROR: fmi3Status = fmi3Status_fmi3Error;

/// What one instance logged: (status, category, message); the instance environment.
#[derive(Default)]
struct Journal(Mutex<Vec<(fmi3Status, String, String)>>);

impl Journal {
    fn text(&self) -> String {
        self.0.lock().unwrap().iter().map(|(_, _, m)| m.as_str()).collect::<Vec<_>>().join("\n")
    }
}

unsafe extern "C" fn collect(env: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String) {
    // SAFETY: the environment is the Journal each test passes; the strings are the FMU's NUL-terminated ones.
    let (journal, category, message) = unsafe { (&*(env as *const Journal), CStr::from_ptr(category), CStr::from_ptr(message)) };
    journal.0.lock().unwrap().push((status, category.to_string_lossy().into_owned(), message.to_string_lossy().into_owned()));
}

fn token() -> CString {
    CString::new(fmi2_export::guid_of(&VehicleInstance::describe())).unwrap()
}

fn vr(name: &str) -> u32 {
    VehicleInstance::describe().variables.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name}")).value_reference
}

/// A Co-Simulation (or, with `me`, Model Exchange) instance logging into `journal`.
fn instantiate(journal: &Journal, me: bool, event_mode_used: bool) -> fmi3Instance {
    let (name, token) = (c"fmi3-test", token());
    let env = journal as *const Journal as fmi3InstanceEnvironment;
    // SAFETY: valid strings and callback; the journal outlives the instance in every test.
    unsafe {
        if me {
            fmu::fmi3InstantiateModelExchange(name.as_ptr(), token.as_ptr(), ptr::null(), false, false, env, Some(collect))
        } else {
            fmu::fmi3InstantiateCoSimulation(name.as_ptr(), token.as_ptr(), ptr::null(), false, false, event_mode_used, false, ptr::null(), 0, env, Some(collect), None)
        }
    }
}

fn get(c: fmi3Instance, vrs: &[u32]) -> (fmi3Status, Vec<f64>) {
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: arrays of the announced lengths.
    let st = unsafe { fmu::fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) };
    (st, out)
}

fn set(c: fmi3Instance, vrs: &[u32], values: &[f64]) -> fmi3Status {
    // SAFETY: arrays of the announced lengths.
    unsafe { fmu::fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
}

fn step(c: fmi3Instance, t: f64, h: f64) -> (fmi3Status, [bool; 3], f64) {
    let (mut flags, mut last) = ([true; 3], -1.0);
    let [a, b, d] = &mut flags;
    // SAFETY: writable outputs.
    let st = unsafe { fmu::fmi3DoStep(c, t, h, true, a, b, d, &mut last) };
    (st, flags, last)
}

fn inputs() -> Vec<u32> {
    ["track1.y", "track1.curvature", "track1.cant"].map(vr).to_vec()
}

fn signal(k: usize) -> [f64; 3] {
    let t = k as f64 * 1e-3;
    [1e-3 * (7.0 * t).sin(), 1e-3 * (t / 3.0).min(1.0), 0.01 * (2.0 * t).sin()]
}

#[test]
fn co_simulation_steps_equal_the_shared_instance_bit_for_bit() {
    let watched: Vec<u32> = ["wheelset1.y", "wheelset2.y", "carbody.ay", "Tgamma", "carbody.ayRms", "state.psiv"].map(vr).to_vec();
    let params = [(vr("Kx"), 2e6), (vr("delayRearInputs"), 1.0)];
    // The FMI 2.0 edition's body, called directly.
    static TABLE: TableCache<<VehicleInstance as Model>::Binding> = TableCache::new();
    let mut reference = Instance::<VehicleInstance>::new("reference".into(), &TABLE);
    reference.setup_experiment(0.0).unwrap();
    reference.set(Type::Real, &[params[0].0], &[params[0].1]).unwrap();
    reference.set(Type::Boolean, &[params[1].0], &[params[1].1]).unwrap();
    reference.enter_initialization();
    reference.exit_initialization().unwrap();

    let journal = Journal::default();
    let c = instantiate(&journal, false, false);
    assert!(!c.is_null(), "{}", journal.text());
    assert_eq!(set(c, &[params[0].0], &[params[0].1]), OK);
    // SAFETY: one Boolean value.
    assert_eq!(unsafe { fmu::fmi3SetBoolean(c, &params[1].0, 1, &true, 1) }, OK);
    assert_eq!(fmu::fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 10.0), OK);
    assert_eq!(fmu::fmi3ExitInitializationMode(c), OK, "{}", journal.text());
    let mut t = 0.0;
    for k in 0..500 {
        let h = if k % 3 == 0 { 2e-3 } else { 1e-3 };
        reference.set(Type::Real, &inputs(), &signal(k)).unwrap();
        reference.do_step(t, h).unwrap();
        assert_eq!(set(c, &inputs(), &signal(k)), OK);
        let (st, flags, last) = step(c, t, h);
        assert_eq!((st, flags), (OK, [false; 3]), "{}", journal.text());
        t += h;
        assert_eq!(last, t, "lastSuccessfulTime is the end of the step");
        let mut expect = vec![0.0; watched.len()];
        reference.get(Type::Real, &watched, &mut expect).unwrap();
        let (st, got) = get(c, &watched);
        assert_eq!(st, OK);
        assert_eq!(got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), expect.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), "step {k}");
    }
    assert!(get(c, &watched).1[0] != 0.0, "the vehicle moved");
    let time = VehicleInstance::describe().variables.len() as u32;
    assert_eq!(get(c, &[time]), (OK, vec![t]), "time is the independent variable after the table");
    assert_eq!(set(c, &[time], &[1.0]), ERROR);
    assert!(journal.text().contains("variable time (value reference") && journal.text().contains("independent variable"), "{}", journal.text());
    // SAFETY: made above, freed once.
    unsafe { fmu::fmi3FreeInstance(c) };
}

#[test]
fn event_mode_and_scheduled_execution_are_refused_with_their_reason() {
    let journal = Journal::default();
    assert!(instantiate(&journal, false, true).is_null());
    assert!(journal.text().contains("eventModeUsed = true is not supported") && journal.text().contains("hasEventMode = false"), "{}", journal.text());
    let env = &journal as *const Journal as fmi3InstanceEnvironment;
    let token = token();
    // SAFETY: valid strings and callback; unused callbacks NULL.
    let c = unsafe { fmu::fmi3InstantiateScheduledExecution(c"x".as_ptr(), token.as_ptr(), ptr::null(), false, false, env, Some(collect), ptr::null(), ptr::null(), ptr::null()) };
    assert!(c.is_null() && journal.text().contains("Scheduled Execution is not offered"));
    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    // SAFETY: as above.
    let c = unsafe { fmu::fmi3InstantiateCoSimulation(c"x".as_ptr(), wrong.as_ptr(), ptr::null(), false, false, false, false, ptr::null(), 0, env, Some(collect), None) };
    assert!(c.is_null() && journal.text().contains("instantiationToken"));
    // No callback at all is allowed in FMI 3.0: the instance simply logs nothing.
    // SAFETY: as above.
    let c = unsafe { fmu::fmi3InstantiateCoSimulation(c"x".as_ptr(), token.as_ptr(), ptr::null(), false, true, false, false, ptr::null(), 0, ptr::null_mut(), None, None) };
    assert!(!c.is_null());
    assert_eq!(step(c, 0.0, 1e-3).0, ERROR, "no step before initialisation, and no crash without a callback");
    // SAFETY: made above, freed once.
    unsafe { fmu::fmi3FreeInstance(c) };
}

#[test]
fn calls_in_the_wrong_state_are_refused_in_fmi3_terms() {
    let journal = Journal::default();
    let c = instantiate(&journal, false, false);
    assert_eq!(step(c, 0.0, 1e-3).0, ERROR);
    assert!(journal.text().contains("fmi3DoStep: illegal call in state Instantiated"), "{}", journal.text());
    assert_eq!(fmu::fmi3Reset(c), OK);
    assert_eq!(fmu::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), OK);
    assert_eq!(fmu::fmi3ExitInitializationMode(c), OK);
    assert_eq!(fmu::fmi3EnterEventMode(c), ERROR, "no Event Mode in Co-Simulation");
    assert!(journal.text().contains("illegal call in state Step Mode"), "{}", journal.text());
    assert_eq!(fmu::fmi3Reset(c), OK);
    assert_eq!(fmu::fmi3EnterInitializationMode(c, false, 0.0, 1.0, true, 0.5), ERROR);
    assert!(journal.text().contains("stopTime = 0.5 is not allowed"));
    // SAFETY: no arrays; a NULL instance is refused.
    assert_eq!(unsafe { fmu::fmi3GetFloat64(ptr::null_mut(), ptr::null(), 0, ptr::null_mut(), 0) }, ERROR, "a NULL instance");
    // SAFETY: made above, freed once.
    unsafe { fmu::fmi3FreeInstance(c) };
}

#[test]
fn the_adjoint_is_the_transposed_directional_derivative() {
    let journal = Journal::default();
    let c = instantiate(&journal, true, false);
    assert_eq!(set(c, &[vr("lateralLayout")], &[0.0]), ERROR, "an Int32 parameter is not a Float64");
    assert!(journal.text().contains("variable lateralLayout (value reference") && journal.text().contains("of type Int32, not Float64"), "{}", journal.text());
    assert_eq!(fmu::fmi3Reset(c), OK);
    assert_eq!(fmu::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), OK);
    assert_eq!(fmu::fmi3ExitInitializationMode(c), OK);
    assert_eq!(fmu::fmi3EnterContinuousTimeMode(c), OK);
    let mut nx = 0usize;
    // SAFETY: writable count.
    assert_eq!(unsafe { fmu::fmi3GetNumberOfContinuousStates(c, &mut nx) }, OK);
    let x: Vec<f64> = (0..nx).map(|i| 1e-3 * ((i as f64) * 0.7).sin()).collect();
    // SAFETY: nx states.
    assert_eq!(unsafe { fmu::fmi3SetContinuousStates(c, x.as_ptr(), nx) }, OK);
    let unknowns: Vec<u32> = ["der(state.dy1)", "der(state.dpsiv)", "carbody.ay", "Tgamma"].map(vr).to_vec();
    let knowns: Vec<u32> = ["state.y1", "state.psiv", "track1.y", "track1.curvature", "state.dyv"].map(vr).to_vec();
    // The Jacobian, one column per known.
    let mut jacobian = vec![vec![0.0; knowns.len()]; unknowns.len()];
    for (j, k) in knowns.iter().enumerate() {
        let mut col = vec![0.0; unknowns.len()];
        // SAFETY: arrays of the announced lengths.
        assert_eq!(unsafe { fmu::fmi3GetDirectionalDerivative(c, unknowns.as_ptr(), unknowns.len(), k, 1, &1.0, 1, col.as_mut_ptr(), col.len()) }, OK);
        for (i, v) in col.into_iter().enumerate() {
            jacobian[i][j] = v;
        }
    }
    assert!(jacobian.iter().flatten().any(|&v| v != 0.0));
    let seed = [0.3, -1.2, 2.0, 0.7];
    let mut adjoint = vec![0.0; knowns.len()];
    // SAFETY: a seed per unknown, a sensitivity per known.
    let st = unsafe { fmu::fmi3GetAdjointDerivative(c, unknowns.as_ptr(), unknowns.len(), knowns.as_ptr(), knowns.len(), seed.as_ptr(), seed.len(), adjoint.as_mut_ptr(), adjoint.len()) };
    assert_eq!(st, OK, "{}", journal.text());
    for (j, a) in adjoint.iter().enumerate() {
        let expect: f64 = (0..unknowns.len()).map(|i| seed[i] * jacobian[i][j]).sum();
        assert!((a - expect).abs() <= 1e-12 * expect.abs().max(1e-300), "{j}: {a} vs {expect}");
    }
    // A seed count that does not match the unknowns is refused by name.
    // SAFETY: as above, with a short count.
    let st = unsafe { fmu::fmi3GetAdjointDerivative(c, unknowns.as_ptr(), unknowns.len(), knowns.as_ptr(), knowns.len(), seed.as_ptr(), 2, adjoint.as_mut_ptr(), adjoint.len()) };
    assert_eq!(st, ERROR);
    assert!(journal.text().contains("nSeed = 2 does not match nUnknowns = 4"), "{}", journal.text());
    // SAFETY: made above, freed once.
    unsafe { fmu::fmi3FreeInstance(c) };
}

#[test]
fn an_fmu_state_serialises_and_continues_bit_for_bit() {
    let journal = Journal::default();
    let c = instantiate(&journal, false, false);
    assert_eq!(fmu::fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0), OK);
    assert_eq!(fmu::fmi3ExitInitializationMode(c), OK);
    let run = |from: usize, n: usize| -> Vec<f64> {
        (from..from + n)
            .map(|k| {
                assert_eq!(set(c, &inputs(), &signal(k)), OK);
                assert_eq!(step(c, k as f64 * 1e-3, 1e-3).0, OK, "{}", journal.text());
                get(c, &[vr("carbody.ay")]).1[0]
            })
            .collect()
    };
    run(0, 100);
    let mut state: fmi3FMUState = ptr::null_mut();
    // SAFETY: a writable slot.
    assert_eq!(unsafe { fmu::fmi3GetFMUState(c, &mut state) }, OK);
    let first = run(100, 50);
    let mut size = 0usize;
    // SAFETY: a state of this FMU.
    assert_eq!(unsafe { fmu::fmi3SerializedFMUStateSize(c, state, &mut size) }, OK);
    let mut bytes = vec![0u8; size];
    // SAFETY: `size` bytes of room.
    assert_eq!(unsafe { fmu::fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size) }, OK);
    // SAFETY: a state of this FMU.
    assert_eq!(unsafe { fmu::fmi3SetFMUState(c, state) }, OK);
    assert_eq!(run(100, 50), first);
    let mut copy: fmi3FMUState = ptr::null_mut();
    // SAFETY: `size` bytes; a writable slot.
    assert_eq!(unsafe { fmu::fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut copy) }, OK);
    // SAFETY: a state of this FMU.
    assert_eq!(unsafe { fmu::fmi3SetFMUState(c, copy) }, OK);
    assert_eq!(run(100, 50), first);
    bytes[size / 2] ^= 0x5a;
    let mut bad: fmi3FMUState = ptr::null_mut();
    // SAFETY: as above.
    assert_eq!(unsafe { fmu::fmi3DeserializeFMUState(c, bytes.as_ptr(), size, &mut bad) }, ERROR);
    assert!(bad.is_null());
    for mut s in [state, copy] {
        // SAFETY: states of this FMU, freed once.
        assert_eq!(unsafe { fmu::fmi3FreeFMUState(c, &mut s) }, OK);
    }
    // SAFETY: made above, freed once.
    unsafe { fmu::fmi3FreeInstance(c) };
}
