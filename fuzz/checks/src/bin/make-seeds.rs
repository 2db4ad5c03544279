//! `make-seeds FUZZ_DIR`: writes the hand-made seed corpus of every target to
//! `FUZZ_DIR/corpus/<target>/` (small files, committed). Seeds are real
//! serialised states, call sequences that reach every state, small FMU
//! archives, descriptions, scenarios and track CSVs.

use std::fs;
use std::path::{Path, PathBuf};

use fuzz_checks::call_sequence::ops::*;
use fuzz_checks::fmu_archive::{Contents, Entry, Kind, Part};
use fuzz_checks::host::{Api, Instance, OK};
use fuzz_checks::state_bytes::payload;
use fuzz_checks::table::vr;
use fuzz_checks::wire::encode;

fn main() {
    let dir = PathBuf::from(std::env::args().nth(1).expect("usage: make-seeds FUZZ_DIR"));
    deserialize_state(&dir.join("corpus/deserialize_state"));
    call_sequence(&dir.join("corpus/call_sequence"));
    fmu_archive(&dir.join("corpus/fmu_archive"));
    model_description(&dir.join("corpus/model_description"));
    scenario_and_track(&dir.join("corpus/scenario_and_track"));
}

fn write(dir: &Path, name: &str, bytes: &[u8]) {
    fs::create_dir_all(dir).expect("corpus folder");
    fs::write(dir.join(name), bytes).expect("writing a seed");
}

/// Serialised states from every state and with every feature in use.
fn deserialize_state(dir: &Path) {
    let api = Api::linked();
    let states: [(&str, fn(&Instance)); 5] = [
        ("instantiated", |_| {}),
        ("stepped-foh", |i| {
            assert_eq!(i.initialize(0.0), OK);
            let y = vr("track1.y");
            for k in 0..3 {
                assert_eq!(i.set_real(&[y], &[1e-3 * f64::from(k)]), OK);
                // SAFETY: one element each.
                assert_eq!(unsafe { (i.api.set_real_input_derivatives)(i.c, &y, 1, &1, &0.2) }, OK);
                assert_eq!(i.do_step(f64::from(k) * 1e-3, 1e-3), OK);
            }
        }),
        ("delay-ly6-lx2", |i| {
            // SAFETY: one element each.
            unsafe {
                assert_eq!((i.api.set_integer)(i.c, [vr("lateralLayout"), vr("longitudinalLayout")].as_ptr(), 2, [6, 2].as_ptr()), OK);
                assert_eq!((i.api.set_boolean)(i.c, &vr("delayRearInputs"), 1, &1), OK);
            }
            assert_eq!(i.set_real(&[vr("ksy"), vr("bsy"), vr("ksx")], &[2.92e5, 6.42e3, 1e7]), OK);
            assert_eq!(i.initialize(0.0), OK);
            for k in 0..4 {
                assert_eq!(i.set_real(&[vr("track1.y"), vr("track1.curvature")], &[1e-3, 1e-3 * f64::from(k)]), OK);
                assert_eq!(i.do_step(f64::from(k) * 0.1, 0.1), OK);
            }
        }),
        ("terminated", |i| {
            assert_eq!(i.initialize(2.5), OK);
            assert_eq!(i.do_step(2.5, 0.01), OK);
            // SAFETY: a live instance.
            assert_eq!(unsafe { (i.api.terminate)(i.c) }, OK);
        }),
        ("error", |i| {
            assert_eq!(i.initialize(0.0), OK);
            assert_eq!(i.do_step(0.0, 0.0), fuzz_checks::host::ERROR);
        }),
    ];
    for (name, prepare) in states {
        let i = Instance::default_cs(api);
        prepare(&i);
        let mut s = i.get_state().expect("fmi2GetFMUstate");
        let bytes = i.serialize(s).expect("serialising");
        assert_eq!(i.free_state(&mut s), OK);
        write(dir, &format!("{name}.raw"), &[&[0u8][..], &bytes].concat());
        write(dir, &format!("{name}.payload"), &[&[1u8][..], payload(&bytes).expect("framed")].concat());
        if name == "stepped-foh" {
            write(dir, &format!("{name}.over-live-slot"), &[&[2u8][..], &bytes].concat());
        }
    }
    write(dir, "empty", &[]);
}

fn r(value: f64) -> Real {
    // Raw bits: selector 0.
    Real(0, value)
}

fn known(name: &str) -> Vr {
    Vr((vr(name) as u16) << 4)
}

fn normal() -> Arrays {
    Arrays(0)
}

/// Call sequences that reach every state and every group of functions.
fn call_sequence(dir: &Path) {
    let a = false;
    let b = true;
    let exact = Current(5, 0.0);
    let h = |x: f64| Step(0, x);
    let outputs: Vec<Vr> = ["carbody.y", "wheelset1.y", "Tgamma", "carbody.ayRms", "wheelset2.left.Fy", "wheelset1.suspensionMoment", "track1.y", "V"].map(known).to_vec();
    let seeds: Vec<(&str, Vec<Op>)> = vec![
        (
            "run-and-state-round-trip",
            vec![
                Op::Initialize { slot: a, start: r(0.0) },
                Op::SetReal { slot: a, values: vec![(known("track1.y"), r(1e-3)), (known("track1.curvature"), r(1e-3))], arrays: normal() },
                Op::Steps { slot: a, h: h(1e-3), count: 9 },
                Op::GetReal { slot: a, vrs: outputs.clone(), arrays: normal() },
                Op::GetFmuState { slot: a, k: false, null_pointer: false },
                Op::Serialize { slot: a, k: false, size_delta: 0 },
                Op::Steps { slot: a, h: h(1e-2), count: 3 },
                Op::Deserialize { slot: b, k: true, source: Source::Serialized { index: 0 } },
                Op::SetFmuState { slot: b, k: true, null_state: false },
                Op::SetFmuState { slot: a, k: false, null_state: false },
                Op::Deserialize { slot: a, k: false, source: Source::Corrupted { index: 0, at: 100, xor: 4 } },
                Op::SetFmuState { slot: a, k: false, null_state: false },
                Op::Terminate { slot: a },
                Op::Terminate { slot: a },
                Op::Reset { slot: a },
            ],
        ),
        (
            "delay-foh-layouts",
            vec![
                Op::SetInteger { slot: a, values: vec![(known("lateralLayout"), 6), (known("longitudinalLayout"), 2)], arrays: normal() },
                Op::SetBoolean { slot: a, values: vec![(known("delayRearInputs"), 1)], arrays: normal() },
                Op::SetReal { slot: a, values: vec![(known("V"), r(35.0)), (known("ksy"), r(railvehicle::RIGID)), (known("csy"), r(0.0))], arrays: normal() },
                Op::Initialize { slot: a, start: r(1.0) },
                Op::SetRealInputDerivatives { slot: a, values: vec![(known("track1.y"), 1, r(0.01))], arrays: normal() },
                Op::DoStep { slot: a, current: exact, h: h(0.2), no_set_prior: false },
                Op::Steps { slot: a, h: h(0.05), count: 8 },
                Op::GetFmuState { slot: a, k: true, null_pointer: false },
                Op::Serialize { slot: a, k: true, size_delta: -1 },
                Op::Serialize { slot: a, k: true, size_delta: 3 },
                Op::Deserialize { slot: a, k: false, source: Source::Truncated { index: 0, len: 40 } },
            ],
        ),
        (
            "illegal-calls",
            vec![
                Op::DoStep { slot: a, current: exact, h: h(1e-3), no_set_prior: true },
                Op::GetReal { slot: b, vrs: outputs.clone(), arrays: normal() },
                Op::Reset { slot: b },
                Op::ExitInitializationMode { slot: b },
                Op::Reset { slot: b },
                Op::EnterInitializationMode { slot: b },
                Op::SetupExperiment { slot: b, tolerance: None, start: r(0.0), stop: None },
                Op::ExitInitializationMode { slot: b },
                Op::SetReal { slot: b, values: vec![(known("V"), r(20.0))], arrays: normal() },
                Op::CancelStep { slot: b },
                Op::Status { slot: b, function: 1, kind: 2, null_value: false },
                Op::GetDirectionalDerivative { slot: b },
                Op::GetRealOutputDerivatives { slot: b, vrs: vec![known("carbody.y")], order: 1 },
                Op::Free { slot: b },
                Op::NullComponent { function: 9 },
            ],
        ),
        (
            "bad-values",
            vec![
                Op::SetReal { slot: a, values: vec![(known("track1.y"), r(f64::NAN))], arrays: normal() },
                Op::Reset { slot: a },
                Op::SetReal { slot: a, values: vec![(known("nu"), r(0.5))], arrays: Arrays(235) },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::DoStep { slot: a, current: exact, h: h(0.0), no_set_prior: true },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::DoStep { slot: a, current: exact, h: h(1e6), no_set_prior: true },
                Op::DoStep { slot: a, current: exact, h: h(1e-12), no_set_prior: true },
                Op::DoStep { slot: a, current: Current(1, 0.0), h: h(1e-3), no_set_prior: true },
                Op::GetReal { slot: a, vrs: vec![Vr(0xFFFF)], arrays: normal() },
            ],
        ),
        (
            "instantiate-and-logging",
            vec![
                Op::Instantiate {
                    slot: a,
                    args: Instantiation { name: Name::Format, fmu_type: FmuType::CoSimulation, guid: Guid::Right, resource: Resource::Remote, logger: Logger::Recording, null_functions: false, logging_on: true },
                },
                Op::SetDebugLogging { slot: a, on: true, categories: vec![Category(1), Category(2)], null_array: false },
                Op::SetDebugLogging { slot: a, on: true, categories: vec![Category(3)], null_array: false },
                Op::Instantiate { slot: b, args: Instantiation { guid: Guid::Wrong { bytes: b"{nope}".to_vec() }, ..Default::default() } },
                Op::Instantiate { slot: b, args: Instantiation { logger: Logger::Null, ..Default::default() } },
                Op::Instantiate { slot: b, args: Instantiation { logger: Logger::Silent, ..Default::default() } },
                Op::Initialize { slot: b, start: r(0.0) },
                Op::Terminate { slot: b },
                Op::DoStep { slot: b, current: exact, h: h(1e-3), no_set_prior: true },
            ],
        ),
    ];
    for (name, ops) in seeds.into_iter().chain(model_exchange_sequences()) {
        write(dir, name, &encode(&ops));
    }
}

/// Model Exchange: a solver's run with every check, the state round trips,
/// the calls of the wrong interface or state, wrong lengths and extreme values.
fn model_exchange_sequences() -> Vec<(&'static str, Vec<Op>)> {
    let (a, b) = (false, true);
    let me = |slot| Op::Instantiate { slot, args: Instantiation { fmu_type: FmuType::ModelExchange, ..Default::default() } };
    let right = Count(0);
    let state = |k: u8| Pick(0, k);
    let derivative = |k: u8| Pick(2, k);
    let nominal_pattern = |scale: f64| States { base: 2, scale: r(scale), entries: vec![] };
    vec![
        (
            "model-exchange-run",
            vec![
                me(a),
                Op::SetReal { slot: a, values: vec![(known("track1.y"), r(1e-3)), (known("track1.curvature"), r(1e-3))], arrays: normal() },
                Op::GetNominals { slot: a, count: right },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::GetContinuousStates { slot: a, count: right },
                Op::GetDerivatives { slot: a, count: right },
                Op::GetEventIndicators { slot: a, ni: 0 },
                Op::NewDiscreteStates { slot: a, null_info: false },
                Op::EnterContinuousTimeMode { slot: a },
                Op::EulerSteps { slot: a, h: Step(0, 1e-3), count: 7 },
                Op::SetContinuousStates { slot: a, x: nominal_pattern(1.0), count: right },
                Op::DirectionalDerivative {
                    slot: a,
                    unknowns: vec![derivative(6), derivative(10), derivative(18), Pick(3, 2), derivative(0)],
                    knowns: vec![(state(0), r(1.0)), (state(4), r(-2e-3)), (Pick(1, 0), r(1e-3)), (state(11), r(0.5))],
                    arrays: normal(),
                },
                Op::GetFmuState { slot: a, k: false, null_pointer: false },
                Op::Serialize { slot: a, k: false, size_delta: 0 },
                Op::EulerSteps { slot: a, h: Step(0, 1e-2), count: 3 },
                Op::SetFmuState { slot: a, k: false, null_state: false },
                Op::Deserialize { slot: a, k: true, source: Source::Serialized { index: 0 } },
                Op::SetFmuState { slot: a, k: true, null_state: false },
                // A state of Model Exchange's continuous-time mode means nothing to Co-Simulation.
                Op::Deserialize { slot: b, k: false, source: Source::Serialized { index: 0 } },
                Op::SetFmuState { slot: b, k: false, null_state: false },
                Op::EnterEventMode { slot: a },
                Op::SetReal { slot: a, values: vec![(known("track1.y"), r(2e-3))], arrays: normal() },
                Op::EnterContinuousTimeMode { slot: a },
                Op::SetTime { slot: a, dt: Step(0, 0.25) },
                Op::GetDerivatives { slot: a, count: right },
                Op::CompletedIntegratorStep { slot: a, null_flags: false },
                Op::Terminate { slot: a },
                Op::GetDerivatives { slot: a, count: right },
                Op::Reset { slot: a },
            ],
        ),
        (
            "model-exchange-layouts",
            vec![
                me(b),
                // The master delays the rear inputs in Model Exchange: refused.
                Op::SetBoolean { slot: b, values: vec![(known("delayRearInputs"), 1)], arrays: normal() },
                Op::Reset { slot: b },
                Op::SetInteger { slot: b, values: vec![(known("lateralLayout"), 6), (known("longitudinalLayout"), 2)], arrays: normal() },
                Op::SetReal { slot: b, values: vec![(known("ksy"), r(2.92e5)), (known("bsy"), r(6.42e3)), (known("ksx"), r(1e7)), (known("V"), r(35.0))], arrays: normal() },
                Op::Initialize { slot: b, start: r(2.0) },
                Op::EnterContinuousTimeMode { slot: b },
                Op::SetContinuousStates { slot: b, x: States { base: 2, scale: r(3.0), entries: vec![(18, r(-1.0)), (16, r(5.0))] }, count: right },
                Op::EulerSteps { slot: b, h: Step(0, 5e-4), count: 5 },
                Op::DirectionalDerivative {
                    slot: b,
                    unknowns: (12..19).map(derivative).chain([Pick(3, 7)]).collect(),
                    knowns: vec![(state(12), r(1.0)), (state(13), r(1.0)), (Pick(1, 1), r(2.0)), (Pick(1, 7), r(1e3))],
                    arrays: normal(),
                },
            ],
        ),
        (
            "model-exchange-illegal-calls",
            vec![
                me(b),
                Op::DoStep { slot: b, current: Current(5, 0.0), h: Step(0, 1e-3), no_set_prior: true },
                Op::Reset { slot: b },
                Op::SetContinuousStates { slot: b, x: nominal_pattern(1.0), count: right },
                Op::Reset { slot: b },
                Op::SetRealInputDerivatives { slot: b, values: vec![(known("track1.y"), 1, r(0.1))], arrays: normal() },
                Op::Reset { slot: b },
                Op::Initialize { slot: b, start: r(0.0) },
                Op::SetContinuousStates { slot: b, x: nominal_pattern(1.0), count: right },
                Op::Reset { slot: b },
                Op::Initialize { slot: b, start: r(0.0) },
                Op::Terminate { slot: b },
                Op::Status { slot: b, function: 1, kind: 2, null_value: false },
                Op::GetRealOutputDerivatives { slot: b, vrs: vec![known("carbody.y")], order: 1 },
                Op::Reset { slot: b },
                // Co-Simulation meets Model Exchange's functions.
                Op::GetNominals { slot: a, count: right },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::GetContinuousStates { slot: a, count: right },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterEventMode { slot: a },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::DirectionalDerivative { slot: a, unknowns: vec![derivative(0)], knowns: vec![(Pick(1, 0), r(1.0))], arrays: normal() },
            ],
        ),
        (
            "model-exchange-bad-values",
            vec![
                me(a),
                Op::Initialize { slot: a, start: r(-1.0) },
                Op::NewDiscreteStates { slot: a, null_info: true },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::GetDerivatives { slot: a, count: Count(240) },
                Op::GetContinuousStates { slot: a, count: Count(250) },
                Op::GetNominals { slot: a, count: Count(224) },
                Op::GetEventIndicators { slot: a, ni: 2 },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::SetContinuousStates { slot: a, x: States { base: 0, scale: r(1.0), entries: vec![(3, r(f64::NAN))] }, count: right },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::SetContinuousStates { slot: a, x: States { base: 1, scale: r(0.0), entries: vec![(0, r(1e300)), (18, r(1e300))] }, count: right },
                Op::SetTime { slot: a, dt: Step(0, f64::NAN) },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::CompletedIntegratorStep { slot: a, null_flags: true },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::DirectionalDerivative { slot: a, unknowns: vec![state(0)], knowns: vec![(derivative(0), r(1.0))], arrays: normal() },
                Op::Reset { slot: a },
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::DirectionalDerivative { slot: a, unknowns: vec![derivative(0)], knowns: vec![(state(0), r(f64::INFINITY))], arrays: normal() },
            ],
        ),
        (
            "model-exchange-rms-at-a-tiny-time",
            vec![
                me(a),
                Op::Initialize { slot: a, start: r(0.0) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::SetContinuousStates { slot: a, x: States { base: 1, scale: r(0.0), entries: vec![(18, r(1.0))] }, count: right },
                // ayRms = sqrt(1 / 5e-324) overflows.
                Op::SetTime { slot: a, dt: Step(0, 5e-324) },
                Op::GetDerivatives { slot: a, count: right },
            ],
        ),
        (
            "model-exchange-time-span-beyond-the-doubles",
            vec![
                me(a),
                Op::Initialize { slot: a, start: r(-f64::MAX) },
                Op::EnterContinuousTimeMode { slot: a },
                Op::SetTime { slot: a, dt: Step(0, f64::MAX) },
                // t - startTime = MAX - (-MAX) overflows.
                Op::SetTime { slot: a, dt: Step(0, f64::MAX) },
                Op::GetDerivatives { slot: a, count: right },
            ],
        ),
    ]
}

/// Small archives: a plausible FMU, and structured entry lists with every trick.
fn fmu_archive(dir: &Path) {
    let word = |i: u8| Part::Word { index: i };
    let file = |name: Vec<Part>, contents: Contents| Entry { name, kind: Kind::File { contents, mode: 0o644 }, deflate: true };
    let plausible = vec![
        file(vec![word(0)], Contents::Description),
        Entry { name: vec![word(1), word(2), Part::Empty], kind: Kind::Dir, deflate: false },
        file(vec![word(1), word(2), word(3)], Contents::Raw { bytes: b"\x7fELF not really".to_vec() }),
        file(vec![word(5), word(7)], Contents::Raw { bytes: b"<html></html>".to_vec() }),
    ];
    write(dir, "plausible.entries", &[&[1u8][..], &encode(&[plausible.clone()])].concat());
    let hostile = vec![
        file(vec![Part::DotDot, Part::DotDot, word(6)], Contents::Raw { bytes: b"escape".to_vec() }),
        file(vec![Part::Absolute], Contents::Raw { bytes: b"absolute".to_vec() }),
        file(vec![Part::Backslash], Contents::Raw { bytes: b"windows".to_vec() }),
        file(vec![Part::Drive, word(6)], Contents::Raw { bytes: b"drive".to_vec() }),
        Entry { name: vec![word(4), word(6)], kind: Kind::Symlink { target: vec![Part::DotDot, Part::DotDot, Part::DotDot] }, deflate: false },
        file(vec![word(0)], Contents::Truncated { len: 300 }),
        file(vec![word(0)], Contents::Description),
    ];
    for (k, e) in hostile.into_iter().enumerate() {
        let entries = vec![plausible[0].clone(), e];
        write(dir, &format!("hostile-{k}.entries"), &[&[1u8][..], &encode(&[entries])].concat());
    }
    // The same plausible FMU as raw zip bytes, for byte-level mutation.
    let raw = fuzz_checks::fmu_archive::build(&plausible, fuzz_checks::fmu_archive::Sandbox::get());
    write(dir, "plausible.zip", &[&[0u8][..], &raw].concat());
}

fn model_description(dir: &Path) {
    write(dir, "TwoAxleRailVehicle.xml", model_description::model_description_xml().as_bytes());
    write(
        dir,
        "minimal.xml",
        br#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{1}" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="m" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="parameter" variability="fixed"><Integer start="1" min="1" max="6"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="2" dependencies="1" dependenciesKind="dependent"/></Outputs><InitialUnknowns><Unknown index="2"/></InitialUnknowns></ModelStructure>
</fmiModelDescription>
"#,
    );
}

fn scenario_and_track(dir: &Path) {
    let seeds: [(&str, &str); 6] = [
        ("curve.json", r#"{ "name": "curve", "speed": 31, "parameters": { "Kx": 2e6, "lateralLayout": 6, "delayRearInputs": true }, "track": { "type": "curve", "radius": 1000, "cant": 0.1047, "entry": 1, "ramp": 1, "hold": 3 }, "step": 0.001, "stop": { "time": 10 }, "rearDelay": "fmu", "inputDerivatives": true }"#),
        ("record.json", r#"{ "speed": 25, "track": { "type": "straight", "record": "r.csv", "start": 0.25 }, "stop": { "distance": 0.5 }, "outputs": ["carbody.ay", "Tgamma"] }"#),
        ("spectrum.json", r#"{ "speed": 25, "track": { "type": "straight", "spectrum": "erri-high", "seed": 3, "length": 200, "band": [0.02, 1] } }"#),
        ("inputs.json", r#"{ "inputs": { "track1.y": [[0, 0], [1, 0.001], [2, 0]] }, "stop": { "time": 2 }, "step": 0.01 }"#),
        ("track.csv", "# a record\ndistance [m], lateral [mm], gauge [mm]\n0, 0.1, 1435\n0.25, -0.3, 1436\n0.5, 1.5e-1, 1435\n"),
        ("track-km.csv", "chainage_km,alignment_m\n1.000,0.001\n1.00025,0.002\n"),
    ];
    for (name, text) in seeds {
        write(dir, name, text.as_bytes());
    }
}
