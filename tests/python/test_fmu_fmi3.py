"""The FMI 3.0 edition TwoAxleRailVehicle-fmi3.fmu (issue 12, item 3).

The same model and variable table as the FMI 2.0 FMU on another shell
(fmi3-export): its package and description against the FMI 2.0 one, its
Co-Simulation against FMI 2.0 Co-Simulation bit for bit (the paper's curve;
an irregular track with the FMU's own rear delay and a varying step), its
Model Exchange through fmpy's CVode against exact Co-Simulation, its
directional and adjoint derivatives against the FMI 2.0 ones and the
reference model's matrices, and its conformance (state machine, refused
values and calls with their reasons, FMU states, threads), driven by
fmu_helpers.Instance3 / MeInstance3 with the method names of the FMI 2.0 tests."""

import math
import re
import threading
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import platform_tuple
from fmpy.validation import validate_fmu

import fmu_helpers as fh
import reference_model as rm
from fmu_helpers import ERROR, OK, TRACK_INPUTS, mentions_name, mentions_value

H = 1e-3
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}


def names(f, causality):
    return [v.name for v in f.md.modelVariables if v.causality == causality]


def reals(f):
    """Every Float64 (Real) variable of the table: outputs, states, parameters."""
    return [v.name for v in f.md.modelVariables if v.type in ("Real", "Float64") and v.causality != "independent"]


def error_text(inst):
    errs = inst.errors()
    assert errs, "fmi3Error returned but nothing logged with status fmi3Error"
    return "\n".join(errs)


# ---------------------------------------------------------------- the package
def test_fmpy_validate_reports_no_problem(fmu3_file):
    assert validate_fmu(str(fmu3_file.path)) == []


def test_the_archive_holds_the_fmi3_platform_folder(fmu3_file):
    entries = zipfile.ZipFile(fmu3_file.path).namelist()
    assert entries == ["modelDescription.xml", f"binaries/{platform_tuple}/TwoAxleRailVehicle.so", "documentation/index.html"]


def test_the_library_exports_every_fmi3_function_and_no_fmi2_one(fmu3_file):
    import ctypes
    lib = ctypes.CDLL(str(fh.Path(fmu3_file.unzipdir) / "binaries" / platform_tuple / "TwoAxleRailVehicle.so"))
    from fmpy import fmi3
    # Every function fmpy knows of FMI 3.0 (all of fmi3Functions.h), whichever interface it belongs to.
    names_ = {n for cls in (fmi3.FMU3Model, fmi3.FMU3Slave, fmi3.FMU3ScheduledExecution) for n in dir(cls) if n.startswith("fmi3")}
    assert len(set(names_)) > 70
    missing = [n for n in set(names_) if not hasattr(lib, n)]
    assert not missing, missing
    assert not any(hasattr(lib, n) for n in ["fmi2Instantiate", "fmi2DoStep", "fmi2GetReal"]), "the FMI 2.0 functions stay in the FMI 2.0 library"


def test_the_same_variable_table_as_the_fmi2_edition(fmu_file, fmu3_file):
    """Names, value references, causalities, units, starts and ranges as in
    FMI 2.0, the types in FMI 3.0 names; the instantiation token is the GUID;
    time is the independent variable after the table's last value reference."""
    md2, md3 = fmu_file.md, fmu3_file.md
    assert md3.fmiVersion == "3.0" and md3.guid == md2.guid
    v3 = {v.name: v for v in md3.modelVariables}
    time = v3.pop("time")
    assert time.causality == "independent" and time.valueReference == len(md2.modelVariables)
    assert list(v3) == [v.name for v in md2.modelVariables]
    for v in md2.modelVariables:
        w = v3[v.name]
        assert w.type == TYPES[v.type], v.name
        for attr in ["valueReference", "causality", "variability", "initial", "unit", "displayUnit", "start", "min", "max", "nominal"]:
            assert getattr(w, attr) == getattr(v, attr), (v.name, attr)
        assert (w.derivative.name if w.derivative else None) == (v.derivative.name if v.derivative else None), v.name

    def structure(unknowns):
        return [(u.variable.name, sorted(d.name for d in u.dependencies or [])) for u in unknowns]

    assert structure(md3.outputs) == structure(md2.outputs)
    assert structure(md3.derivatives) == structure(md2.derivatives)
    assert {u.variable.name for u in md3.initialUnknowns} == {u.variable.name for u in md2.initialUnknowns}


def test_the_interfaces_declare_what_the_shell_does(fmu3_file):
    root = ET.fromstring(zipfile.ZipFile(fmu3_file.path).read("modelDescription.xml"))
    cs, me = root.find("CoSimulation").attrib, root.find("ModelExchange").attrib
    both = {"modelIdentifier": "TwoAxleRailVehicle", "canGetAndSetFMUState": "true", "canSerializeFMUState": "true",
            "providesDirectionalDerivatives": "true", "providesAdjointDerivatives": "true"}
    assert both.items() <= cs.items() and both.items() <= me.items()
    assert cs["hasEventMode"] == "false" and cs["canHandleVariableCommunicationStepSize"] == "true" and cs["maxOutputDerivativeOrder"] == "0"
    assert me["needsCompletedIntegratorStep"] == "false"
    assert len(root.findall("UnitDefinitions/Unit")) > 5 and root.find("UnitDefinitions/Unit/DisplayUnit") is not None


def test_the_documentation_names_the_edition(fmu3_file):
    html = zipfile.ZipFile(fmu3_file.path).read("documentation/index.html").decode()
    assert "FMI 3.0 Co-Simulation and Model Exchange" in html
    assert "FMU3Slave" in html and "The FMI 3.0 edition" in html and "eventModeUsed = false" in html


# --------------------------------------------------- Co-Simulation, bit for bit
def run_cs(inst, params, t, u, inputs=TRACK_INPUTS):
    """u[k] held over [t[k], t[k+1]]; every Real variable after each step."""
    assert inst.initialize(params) == OK, inst.errors()
    watched = reals(inst.f)
    rows = [inst.reals(watched)]
    for k in range(len(t) - 1):
        assert inst.set_real(inputs, list(u[k])) == OK, inst.errors()
        assert inst.do_step(t[k + 1] - t[k], t[k]) == OK, inst.errors()
        rows.append(inst.reals(watched))
    return np.array(rows)


def both_editions(fmu_file, fmu3_file, params, t, u, inputs=TRACK_INPUTS):
    a, b = fh.Instance(fmu_file), fh.Instance3(fmu3_file)
    try:
        return run_cs(a, params, t, u, inputs), run_cs(b, params, t, u, inputs)
    finally:
        a.free()
        b.free()


def test_cosimulation_equals_fmi2_bit_for_bit_on_the_papers_curve(fmu_file, fmu3_file):
    params = {"Kx": 2e6}
    ref = rm.Vehicle(params)
    t = np.round(np.arange(0, 801) * 0.01, 12)
    two, three = both_editions(fmu_file, fmu3_file, params, t, rm.curve_inputs(t, 2 * ref.p["lwx"] / ref.p["V"]))
    assert np.array_equal(two, three, equal_nan=False)
    k = int(np.argmin(np.abs(t - 7.4)))
    assert three[k, reals(fmu3_file).index("Tgamma")] == pytest.approx(13.028, abs=5e-4)


def test_cosimulation_equals_fmi2_bit_for_bit_on_an_irregular_track_with_the_fmus_delay(fmu_file, fmu3_file):
    """A Ly6 vehicle on a random-phase irregularity (track1.y; track2 from the
    FMU's own delay line), with a step size that varies from step to step."""
    params = {"lateralLayout": 6, "ksy": 3e5, "bsy": 5e3, "bsyp": 1e3, "delayRearInputs": True}
    rng = np.random.default_rng(7)
    t = np.round(np.concatenate([[0.0], np.cumsum(rng.choice([5e-4, 1e-3, 2.5e-3], size=400))]), 12)
    V = rm.Vehicle({}).p["V"]
    u = np.column_stack([rm.irregularity(V * t), np.zeros_like(t), np.zeros_like(t)])
    assert np.max(np.abs(u[:, 0])) > 1e-4, "the track moves"
    two, three = both_editions(fmu_file, fmu3_file, params, t, u, TRACK_INPUTS[:3])
    assert np.array_equal(two, three)
    assert np.max(np.abs(three[:, reals(fmu3_file).index("wheelset2.y")])) > 0, "the rear wheelset moves with the delayed input"


# ------------------------------------------------ Model Exchange through CVode
@pytest.mark.parametrize("Kx, tgamma", [(1e6, 3.221), (2e6, 13.028)])
def test_cvode_through_fmi3_model_exchange_equals_exact_cosimulation(fmu_file, fmu3_file, Kx, tgamma):
    """The paper's curve, the rear inputs delayed by the master (as the FMI 2.0 test)."""
    params = {"Kx": Kx}
    ref = rm.Vehicle(params)
    t = np.round(np.arange(0, 801) * 0.01, 12)
    u = rm.curve_inputs(t, 2 * ref.p["lwx"] / ref.p["V"])
    r, worst = fh.compare_me_with_exact_cs(fmu_file, t, u, params, me_file=fmu3_file)
    assert len(worst) == 13 and max(worst.values()) <= 1e-6, worst
    k = int(np.argmin(np.abs(r["time"] - 7.4)))
    assert r["Tgamma"][k] == pytest.approx(tgamma, abs=5e-4)


# ------------------------------------------------ directional and adjoint
LY6LX2 = {"lateralLayout": 6, "ksy": 3e5, "bsy": 5e3, "bsyp": 1e3, "longitudinalLayout": 2, "ksx": 5e6}


def at_a_moving_point(inst, f, params):
    """Model Exchange instance started with params, at a random state and input."""
    rng = np.random.default_rng(5)
    inst.start(params)
    x = rng.normal(size=inst.nx) * inst.nominals()[1]
    x[-1] = 1e-3
    assert inst.set_time(0.5) == OK and inst.set_states(list(x)) == OK, inst.errors()
    inputs = names(f, "input")
    assert inst.set_real(inputs, list(rng.normal(size=len(inputs)) * 1e-3)) == OK


def test_directional_derivatives_equal_fmi2s_and_the_adjoint_is_their_transpose(fmu_file, fmu3_file, instance3):
    two, three = fh.MeInstance(fmu_file), instance3(me=True)
    try:
        for inst, f in [(two, fmu_file), (three, fmu3_file)]:
            at_a_moving_point(inst, f, LY6LX2)
        states = fh.state_names(fmu_file)
        unknowns = [n for n in names(fmu_file, "output") if n != "carbody.ayRms"] + [f"der({n})" for n in states]
        knowns = states + names(fmu_file, "input")
        j2, j3 = fh.jacobian(two, unknowns, knowns), fh.jacobian(three, unknowns, knowns)
        assert np.max(np.abs(j3 - j2)) <= 1e-12 * np.max(np.abs(j2))
        seed = np.random.default_rng(9).normal(size=len(unknowns))
        st, adjoint = three.adjoint(unknowns, knowns, list(seed))
        assert st == OK, three.errors()
        expect = j3.T @ seed
        assert np.max(np.abs(adjoint - expect)) <= 1e-12 * np.max(np.abs(expect))
        # One known, many unknowns: a column of the Jacobian both ways.
        st, col = three.adjoint(unknowns[:1], knowns, [1.0])
        assert st == OK and np.max(np.abs(col - j3[0])) <= 1e-12 * np.max(np.abs(j3[0]))
    finally:
        two.free()


def test_state_jacobian_is_the_reference_models_matrix(fmu3_file, instance3):
    ref = rm.Vehicle({})
    inst = instance3(me=True)
    inst.start({})
    used = [n for n in fh.state_names(fmu3_file) if n[6:] in ["y1", "psi1", "y2", "psi2", "yv", "psiv", "dy1", "dpsi1", "dy2", "dpsi2", "dyv", "dpsiv"]]
    a = fh.jacobian(inst, [f"der({n})" for n in used], used)
    assert np.max(np.abs(a - ref.A[:12, :12])) <= 1e-12 * np.max(np.abs(ref.A[:12, :12]))


def test_cosimulation_derivatives_are_with_respect_to_inputs(instance3):
    inst = instance3()
    assert inst.initialize({"Kx": 2e6}) == OK
    st, d = inst.directional(["carbody.ay"], ["track1.curvature"], [1.0])
    assert st == OK and d[0] != 0.0
    assert inst.directional(["Tgamma"], ["state.y1"], [1.0])[0] == ERROR
    assert "state.y1" in error_text(inst) and "knowns" in error_text(inst)


# ---------------------------------------------------------------- conformance
SEQUENCES = {
    "fmi3DoStep before initialisation": lambda i: ("fmi3DoStep", i.do_step(H)),
    "exit before enter": lambda i: ("fmi3ExitInitializationMode", i.exit_init()),
    "get before initialisation": lambda i: ("fmi3GetFloat64", i.get_real(["Tgamma"])[0]),
    "enter twice": lambda i: (i.enter_init(), ("fmi3EnterInitializationMode", i.enter_init()))[1],
    "step after terminate": lambda i: (i.initialize(), i.terminate(), ("fmi3DoStep", i.do_step(H)))[2],
    "parameter after initialisation": lambda i: (i.initialize(), ("fmi3SetFloat64", i.set_real(["V"], [20.0])))[1],
}
ME_SEQUENCES = {
    "states set in Event Mode": lambda i: (i.initialize(), ("fmi3SetContinuousStates", i.set_states([0.0] * i.nx)))[1],
    "no fmi3DoStep in Model Exchange": lambda i: (i.start(), ("fmi3DoStep", i.do_step(H)))[1],
    "discrete states in Continuous-Time Mode": lambda i: (i.start(), ("fmi3UpdateDiscreteStates", i.event_info()[0]))[1],
    "time before initialisation": lambda i: ("fmi3SetTime", i.set_time(0.1)),
}


@pytest.mark.parametrize("sequence", list(SEQUENCES) + list(ME_SEQUENCES))
def test_illegal_call_sequences_are_refused(instance3, sequence):
    inst = instance3(me=sequence in ME_SEQUENCES)
    function, st = {**SEQUENCES, **ME_SEQUENCES}[sequence](inst)
    assert st == ERROR
    text = error_text(inst)
    assert function in text and ("illegal call" in text or "fixed parameter" in text), text


def test_the_model_exchange_sequence_of_an_event_free_fmu(instance3):
    inst = instance3(me=True)
    n = fh.c_size_t(99)
    assert inst._call("fmi3GetNumberOfContinuousStates", fh.byref(n)) == OK and n.value == 19
    assert inst._call("fmi3GetNumberOfEventIndicators", fh.byref(n)) == OK and n.value == 0
    assert inst.initialize() == OK
    st, info = inst.event_info()
    assert st == OK and not any([info.newDiscreteStatesNeeded, info.terminateSimulation, info.nextEventTimeDefined, info.valuesOfContinuousStatesChanged])
    assert inst.enter_ct_mode() == OK
    assert inst.completed_step() == (OK, 0, 0)
    assert inst.enter_event_mode() == OK and inst.enter_ct_mode() == OK
    assert inst.terminate() == OK and inst.derivatives()[0] == OK


def test_refused_instantiations_say_why(fmu3_file):
    for kw, needle in [({"event_mode_used": True}, "eventModeUsed"), ({"guid": "{00000000-0000-0000-0000-000000000000}"}, "instantiationToken")]:
        name = f"fmi3-refused-{needle}"
        with pytest.raises(Exception, match="instantiate"):
            fh.Instance3(fmu3_file, name=name, **kw)
        assert needle in "\n".join(m for (_, _, m) in fh.LOGS.get(name))


def test_what_this_fmu_does_not_offer_is_refused_with_its_reason(instance3):
    calls = [
        ("fmi3EnterConfigurationMode", (), "Configuration Mode"),
        ("fmi3EnterStepMode", (), "hasEventMode = false"),
        ("fmi3SetIntervalDecimal", (None, 0, None), "no clocks"),
        ("fmi3EvaluateDiscreteStates", (), "providesEvaluateDiscreteStates"),
    ]
    for function, args, needle in calls:
        inst = instance3()
        assert inst.initialize() == OK
        assert inst._call(function, *args) == ERROR, function
        assert needle in error_text(inst), function
    inst = instance3()
    assert inst.initialize() == OK
    vr = inst._vrs(["carbody.ay"])
    assert inst._call("fmi3GetFloat32", vr, 1, (fh.ctypes.c_float * 1)(), 1) == ERROR
    assert "variable carbody.ay (value reference" in error_text(inst) and "of type Float64, not Float32" in error_text(inst)
    inst = instance3()
    assert inst.initialize() == OK
    assert inst._call("fmi3GetOutputDerivatives", vr, 1, (fh.ctypes.c_int32 * 1)(1), (fh.c_double * 1)(), 1) == ERROR
    assert "maxOutputDerivativeOrder = 0" in error_text(inst)


def running(instance3, steps=20, params=None):
    inst = instance3()
    assert inst.initialize(params or {"Kx": 1.5e6, "csy": 2e4}) == OK, inst.errors()
    drive(inst, steps)
    return inst


def drive(inst, n):
    """n steps, the inputs held over each (FMI 3.0 has no input derivatives); the outputs after each."""
    inputs, outputs = names(inst.f, "input"), names(inst.f, "output")
    w = 2 * np.pi * (1.0 + np.arange(len(inputs)))
    rows = []
    for _ in range(n):
        assert inst.set_real(inputs, list(1e-3 * np.sin(w * inst.time + 0.3))) == OK, inst.errors()
        assert inst.do_step(H) == OK, inst.errors()
        rows.append(inst.reals(outputs))
    return np.array(rows)


@pytest.mark.parametrize("call, needle", [
    (lambda i: i.set_real(["track1.y"], [math.nan]), ("track1.y", math.nan)),
    (lambda i: i.set_real(["track1.curvature"], [math.inf]), ("track1.curvature", math.inf)),
    (lambda i: i.get_real([10_000])[0], ("10000", None)),
    (lambda i: i.get_integer(["V"])[0], ("V", None)),
    (lambda i: i.set_real(["carbody.ay"], [1.0]), ("carbody.ay", None)),
    (lambda i: i.set_real(["time"], [1.0]), ("time", None)),
    (lambda i: i._call("fmi3GetFloat64", i._vrs(["V"]), 1, (fh.c_double * 2)(), 2), ("nValues", None)),
    (lambda i: i.do_step(-H), ("communicationStepSize", None)),
    (lambda i: i.do_step(H, t=0.5), ("currentCommunicationPoint", 0.5)),
])
def test_refused_values_name_what_was_wrong_and_change_nothing(instance3, call, needle):
    inst = running(instance3)
    before = inst.reals(reals(inst.f))
    assert call(inst) == ERROR
    text = error_text(inst)
    name, value = needle
    assert name in text and (value is None or mentions_value(text, value)), text
    assert np.array_equal(inst.reals(reals(inst.f)), before), "a refused call changed nothing"


def test_out_of_range_parameters_are_refused_by_name_and_value(instance3):
    inst = instance3()
    assert inst.setup() == OK
    assert inst.set_real(["V"], [-1.0]) == ERROR
    assert mentions_name(error_text(inst), "V") and mentions_value(error_text(inst), -1.0)
    inst = instance3()
    assert inst.set_integer(["lateralLayout"], [7]) == ERROR and mentions_name(error_text(inst), "lateralLayout")


def test_time_is_the_independent_variable_and_steps_report_no_event(instance3):
    inst = running(instance3, steps=7)
    assert inst.reals(["time"])[0] == pytest.approx(7 * H, rel=1e-12)
    assert inst.step_flags == [False, False, False] and inst.last_successful_time.value == inst.reals(["time"])[0]


def test_a_saved_state_continues_identically_and_serialises(instance3):
    a = running(instance3, steps=200)
    t = a.time
    st, s = a.get_state()
    assert st == OK
    first = drive(a, 100)
    assert a.set_state(s) == OK
    a.time = t
    assert np.array_equal(drive(a, 100), first)
    st, data = a.serialize(s)
    assert st == OK and data
    b = instance3()
    assert b.initialize({}) == OK
    st, s2 = b.deserialize(data)
    assert st == OK and b.set_state(s2) == OK, b.errors()
    b.time = t
    assert np.array_equal(drive(b, 100), first)
    for blob in [b"", data[:-1], data + b"\0", data[:8] + bytes([data[8] ^ 0x5A]) + data[9:]]:
        assert b.reset() == OK and b.initialize({}) == OK
        b.clear_log()
        assert b.deserialize(blob)[0] == ERROR and b.errors()


def test_an_fmi2_state_continues_in_the_fmi3_edition(fmu_file, instance3):
    """One model, one token: a serialised FMI 2.0 Co-Simulation state runs on in FMI 3.0 bit for bit."""
    a = fh.Instance(fmu_file)
    try:
        assert a.initialize({"Kx": 1.5e6}) == OK
        drive(a, 50)
        st, s = a.get_state()
        st, data = a.serialize(s)
        t = a.time
        ref = drive(a, 50)
    finally:
        a.free()
    b = instance3()
    assert b.initialize({}) == OK
    st, s3 = b.deserialize(data)
    assert st == OK and b.set_state(s3) == OK, b.errors()
    b.time = t
    assert np.array_equal(drive(b, 50), ref)


def test_the_rear_delay_is_the_masters_in_model_exchange(instance3):
    inst = instance3(me=True)
    assert inst.setup() == OK
    assert inst.set_boolean(["delayRearInputs"], [True]) == ERROR
    assert "Transport Delay" in error_text(inst)
    cs = instance3()
    assert cs.setup() == OK and cs.set_boolean(["delayRearInputs"], [True]) == OK


def test_log_categories_select_messages(instance3):
    inst = running(instance3)
    inst.clear_log()
    arr = (fh.ctypes.c_char_p * 2)(b"logCalls", b"logStatusError")
    assert inst._call("fmi3SetDebugLogging", True, 2, arr) == OK
    assert inst.do_step(H) == OK
    assert any(c == "logCalls" and "fmi3DoStep" in m for (_, c, m) in inst.log())
    only = (fh.ctypes.c_char_p * 1)(b"logStatusError")
    assert inst._call("fmi3SetDebugLogging", True, 1, only) == OK
    inst.clear_log()
    assert inst.do_step(H) == OK and not inst.log(), "calls are no longer logged"
    unknown = (fh.ctypes.c_char_p * 1)(b"noSuchCategory")
    assert inst._call("fmi3SetDebugLogging", True, 1, unknown) == ERROR
    assert "noSuchCategory" in error_text(inst)


def test_instances_in_threads_equal_their_serial_runs(fmu3_file):
    configs = [{}, {"Kx": 1.5e6, "csy": 2e4}] * 2

    def run(k, barrier=None):
        inst = fh.Instance3(fmu3_file, name=f"fmi3-thread-{k}-{threading.get_ident()}")
        try:
            assert inst.initialize(configs[k]) == OK
            if barrier:
                barrier.wait()
            return drive(inst, 300 + 50 * k)
        finally:
            inst.free()

    fh.assert_threads_equal_serial_runs(run, len(configs))
