"""FMI 2.0 conformance that holds for every FMU of the workspace (the vehicle
and the companions on the same export shell): validation, the state
machine, refused values and calls, the sticky error state, FMU states and
their serialisation, logging, and independent instances in threads.

Everything here is derived from each FMU's modelDescription.xml (its inputs,
outputs and parameter ranges), plus one in-range parameter change per FMU
(PARAMS) so that the FMU-state tests also cover parameters.  The vehicle's
own, more specific versions of some of these are in test_fmu_errors.py and
test_fmu_state.py."""

import math
import re
import threading
import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu

import fmu_helpers as fh
from fmu_helpers import ERROR, OK, WARNING, mentions_name, mentions_value

H = 1e-3
# An in-range, non-default parameter set of each FMU (a stable vehicle).
PARAMS = {
    "TwoAxleRailVehicle": {"Kx": 1.5e6, "csy": 2e4},
    "SkyhookController": {"c_sky": 3e4, "tau": 0.02, "forceLimit": 50.0},
    "Coupler": {"stiffness": 1e5, "damping": 5e3},
    "TrackLine": {"V": 25.0, "offset": 12.5, "lwx": 4.0},
}


def names(f, causality):
    return [v.name for v in f.md.modelVariables if v.causality == causality]


def inputs(f):
    return names(f, "input")


def outputs(f):
    return names(f, "output")


def watched(f):
    """Every Real variable a failed call must leave unchanged."""
    return [v.name for v in f.md.modelVariables if v.type == "Real"]


def signal(f, t):
    """Smooth inputs (values, slopes) at t: small sines, one frequency per input."""
    n = len(inputs(f))
    w = 2 * np.pi * (1.0 + np.arange(n))
    return 1e-3 * np.sin(w * t + 0.3), 1e-3 * w * np.cos(w * t + 0.3)


def params_of(f):
    return PARAMS[f.md.coSimulation.modelIdentifier]


def running(f, steps=20, params=None):
    inst = fh.Instance(f)
    assert inst.initialize(params_of(f) if params is None else params) == OK, inst.errors()
    drive(inst, steps)
    return inst


def drive(inst, n):
    """n FOH steps; the outputs after each."""
    rows = []
    for _ in range(n):
        v, d = signal(inst.f, inst.time)
        assert inst.set_real(inputs(inst.f), v) == OK, inst.errors()
        assert inst.set_input_derivatives(inputs(inst.f), d) == OK, inst.errors()
        assert inst.do_step(H) == OK, inst.errors()
        rows.append(inst.reals(outputs(inst.f)))
    return np.array(rows)


@pytest.fixture
def made(any_fmu):
    """Instances of the FMU under test, freed at the end."""
    out = []

    def make(**kw):
        inst = running(any_fmu, **kw) if kw.pop("run", True) else fh.Instance(any_fmu)
        out.append(inst)
        return inst

    yield make
    for inst in out:
        try:
            inst.free()
        except Exception:
            pass


def error_text(inst):
    errs = inst.errors()
    assert errs, "fmi2Error returned but nothing logged with status fmi2Error"
    return "\n".join(errs)


def assert_unchanged(inst, before):
    st, after = inst.get_real(watched(inst.f))
    assert st == OK, inst.errors()
    diff = [n for n, a, b in zip(watched(inst.f), after, before) if not (a == b or (a != a and b != b))]
    assert not diff, f"changed by a rejected call: {diff}"


# ---------------------------------------------------------------- the package
def test_fmpy_validate_reports_no_problem(any_fmu):
    assert validate_fmu(str(any_fmu.path)) == []


def test_archive_and_documentation(any_fmu):
    """The binary is named after the modelIdentifier; the documentation
    names every variable; capabilities are the shell's."""
    z = zipfile.ZipFile(any_fmu.path)
    cs = any_fmu.md.coSimulation
    assert f"binaries/linux64/{cs.modelIdentifier}.so" in z.namelist()
    html = z.read("documentation/index.html").decode()
    assert not [v.name for v in any_fmu.md.modelVariables if v.name not in html]
    assert any_fmu.md.guid in html
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canInterpolateInputs
    assert cs.canHandleVariableCommunicationStepSize and not cs.canBeInstantiatedOnlyOncePerProcess


def test_every_output_lists_its_dependencies(any_fmu):
    """ModelStructure lists every output with an explicit dependencies
    attribute that names inputs only, and continuous states (Model Exchange)."""
    listed = {u.variable.name: u for u in any_fmu.md.outputs}
    assert set(listed) == set(outputs(any_fmu))
    states = {d.variable.derivative.name for d in any_fmu.md.derivatives}
    for n, u in listed.items():
        assert u.dependencies is not None, n
        assert all(d.causality == "input" or d.name in states for d in u.dependencies), n


# ------------------------------------------------------------ refused values
def test_non_finite_inputs_are_refused_and_change_nothing(made):
    for name in inputs(made(run=False).f):
        for value in (math.nan, math.inf):
            inst = made()
            before = inst.reals(watched(inst.f))
            assert inst.set_real([name], [value]) == ERROR
            text = error_text(inst)
            assert mentions_name(text, name) and mentions_value(text, value), text
            assert_unchanged(inst, before)


def test_out_of_range_parameters_are_refused_by_name_and_value(made):
    f = made(run=False).f
    ranged = [v for v in f.md.modelVariables if v.causality == "parameter" and v.type == "Real" and v.min is not None]
    assert ranged, "no parameter declares a range"
    for v in ranged:
        inst = made(run=False)
        assert inst.setup() == OK
        bad = float(v.min) - 1.0
        assert inst.set_real([v.name], [bad]) == ERROR, v.name
        text = error_text(inst)
        assert mentions_name(text, v.name) and mentions_value(text, bad), text


def test_outputs_cannot_be_set_and_parameters_are_fixed_after_initialisation(made):
    inst = made()
    before = inst.reals(watched(inst.f))
    for name in outputs(inst.f)[:1] + list(params_of(inst.f))[:1]:
        inst = made()
        assert inst.set_real([name], [1.0]) == ERROR, name
        assert mentions_name(error_text(inst), name)
        assert_unchanged(inst, before)


def test_unknown_value_references_are_refused_for_every_type(made):
    f = made(run=False).f
    bad = max(v.valueReference for v in f.md.modelVariables) + 1000
    calls = [lambda i: i.set_real([bad], [0.0]), lambda i: i.get_real([bad])[0],
             lambda i: i.set_integer([bad], [1]), lambda i: i.get_integer([bad])[0],
             lambda i: i.set_boolean([bad], [True]), lambda i: i.get_boolean([bad])[0]]
    for call in calls:
        inst = made()
        before = inst.reals(watched(inst.f))
        assert call(inst) == ERROR
        assert mentions_value(error_text(inst), float(bad))
        assert_unchanged(inst, before)


def test_wrong_typed_access_is_refused_by_name(made):
    inst = made()
    name = (inputs(inst.f) or outputs(inst.f))[0]
    assert inst.get_integer([name])[0] == ERROR
    assert mentions_name(error_text(inst), name)


@pytest.mark.parametrize("order, target", [(2, "input"), (1, "output")])
def test_bad_input_derivatives_are_refused(made, order, target):
    inst = made()
    names = (inputs if target == "input" else outputs)(inst.f)
    if not names:
        pytest.skip(f"{inst.f.md.coSimulation.modelIdentifier} has no {target}s")
    name = names[0]
    assert inst.set_input_derivatives([name], [1.0], order=order) == ERROR
    assert mentions_name(error_text(inst), name)


@pytest.mark.parametrize("h", [0.0, -1e-3, math.nan, math.inf])
def test_invalid_step_sizes_are_refused(made, h):
    inst = made()
    before = inst.reals(watched(inst.f))
    assert inst.do_step(h) == ERROR
    assert re.search("communicationStepSize", error_text(inst))
    assert_unchanged(inst, before)


def test_a_step_at_the_wrong_communication_point_is_refused(made):
    inst = made()
    assert inst.do_step(H, t=0.5) == ERROR
    text = error_text(inst)
    assert mentions_value(text, 0.5) and mentions_value(text, inst.time, rel=1e-9), text


def test_null_arrays(made):
    inst = made()
    assert fh._status(inst.fmu.fmi2GetReal, inst.c, None, 0, None) == OK
    assert fh._status(inst.fmu.fmi2GetReal, inst.c, None, 1, None) == ERROR


# -------------------------------------------------------- the state machine
SEQUENCES = {
    "fmi2DoStep before initialisation": lambda i: ("fmi2DoStep", i.do_step(H)),
    "exit before enter": lambda i: (i.setup(), ("fmi2ExitInitializationMode", i.exit_init()))[1],
    "get before initialisation": lambda i: ("fmi2GetReal", i.get_real([outputs(i.f)[0]])[0]),
    "enter twice": lambda i: (i.setup(), i.enter_init(), ("fmi2EnterInitializationMode", i.enter_init()))[2],
    "setup after initialisation": lambda i: (i.initialize(), ("fmi2SetupExperiment", i.setup()))[1],
    "step after terminate": lambda i: (i.initialize(), i.terminate(), ("fmi2DoStep", i.do_step(H)))[2],
}


@pytest.mark.parametrize("sequence", list(SEQUENCES))
def test_illegal_call_sequences_are_refused(made, sequence):
    inst = made(run=False)
    function, st = SEQUENCES[sequence](inst)
    assert st == ERROR
    text = error_text(inst)
    assert "illegal call" in text and function in text, text


def test_an_error_is_sticky_until_reset(made):
    """After fmi2Error only diagnostics, state restore, reset and free are
    allowed; after fmi2Reset the instance runs like a new one."""
    inst = made()
    # A non-finite input, or (an FMU without inputs) a refused step.
    assert (inst.set_real([inputs(inst.f)[0]], [math.nan]) if inputs(inst.f) else inst.do_step(-H)) == ERROR
    assert inst.do_step(H) == ERROR
    if inputs(inst.f):
        assert inst.set_real([inputs(inst.f)[0]], [0.0]) == ERROR
    assert inst.get_real([outputs(inst.f)[0]])[0] == OK
    assert inst.reset() == OK
    assert inst.initialize(params_of(inst.f)) == OK
    inst.time = 0.0
    a = drive(inst, 30)
    fresh = made(run=False)
    assert fresh.initialize(params_of(fresh.f)) == OK
    assert np.array_equal(a, drive(fresh, 30))


def test_wrong_guid_is_refused_with_a_message(any_fmu):
    name = "conformance-wrong-guid"
    with pytest.raises(Exception, match="instantiate"):
        fh.Instance(any_fmu, name=name, guid="{00000000-0000-0000-0000-000000000000}")
    assert re.search("guid", "\n".join(m for (_, _, m) in fh.LOGS.get(name)), re.I)


def test_log_categories_select_messages(made):
    inst = made()
    from ctypes import c_char_p
    inst.clear_log()
    assert inst.do_step(H) == OK
    assert any(c == "logCalls" and "fmi2DoStep" in m for (_, c, m) in inst.log())
    arr = (c_char_p * 1)(b"logStatusError")
    assert fh._status(inst.fmu.fmi2SetDebugLogging, inst.c, 1, 1, arr) == OK
    inst.clear_log()
    assert inst.do_step(H) == OK
    assert not inst.log()
    unknown = (c_char_p * 1)(b"noSuchCategory")
    assert fh._status(inst.fmu.fmi2SetDebugLogging, inst.c, 1, 1, unknown) == ERROR
    assert "noSuchCategory" in error_text(inst)


# ---------------------------------------------------------------- FMU states
def test_a_saved_state_continues_identically(made):
    """States, time, inputs and parameters come back: the run after a
    restore repeats the outputs bit for bit."""
    inst = made(steps=200)
    t = inst.time
    st, s = inst.get_state()
    assert st == OK
    first = drive(inst, 100)
    assert inst.set_state(s) == OK
    inst.time = t
    assert np.array_equal(drive(inst, 100), first)


def test_a_restored_state_brings_its_parameters_and_calculated_parameters(made):
    """Restored into an instance of other parameters, whose calculated
    parameters were already read (and cached), a state brings its own: every
    Real parameter and calculated parameter reads as in the instance that saved it."""
    a = made()
    f = a.f
    fixed = [v.name for v in f.md.modelVariables if v.type == "Real" and v.causality in ("parameter", "calculatedParameter")]
    st, s = a.get_state()
    expect = a.reals(fixed)
    b = made(run=False)
    assert b.initialize({}) == OK
    b.reals(fixed)
    assert b.set_state(s) == OK
    assert np.array_equal(b.reals(fixed), expect)


def test_a_serialised_state_continues_in_a_fresh_instance(made):
    a = made(steps=200)
    st, s = a.get_state()
    st, data = a.serialize(s)
    assert st == OK and data and a.serialize(s) == (OK, data)
    t = a.time
    ref = drive(a, 100)
    b = made(run=False)
    assert b.initialize({}) == OK
    st, s2 = b.deserialize(data)
    assert st == OK, b.errors()
    assert b.set_state(s2) == OK
    b.time = t
    assert np.array_equal(drive(b, 100), ref)
    got = b.reals(list(params_of(b.f)))
    assert got.tolist() == list(params_of(b.f).values())


def test_corrupted_serialised_states_are_refused(made):
    a = made(steps=50)
    st, s = a.get_state()
    st, data = a.serialize(s)
    n = len(data)
    bad = [b"", data[:1], data[: n // 2], data[:-1], data + b"\0"]
    for pos in sorted({0, 8, n // 3, n // 2, n - 1}):
        b = bytearray(data)
        b[pos] ^= 0x5A
        bad.append(bytes(b))
    b = made(run=False)
    accepted = []
    for k, blob in enumerate(bad):
        assert b.initialize({}) == OK
        b.clear_log()
        st, _ = b.deserialize(blob)
        if st != ERROR or not b.errors():
            accepted.append(k)
        assert b.reset() == OK
    assert not accepted, accepted


def test_a_state_of_another_fmu_is_refused(fmu_files):
    """The magic and the GUID keep FMU states apart."""
    sky, cpl = fh.Instance(fmu_files("SkyhookController")), fh.Instance(fmu_files("Coupler"))
    try:
        assert sky.initialize({}) == OK and cpl.initialize({}) == OK
        st, s = sky.get_state()
        st, data = sky.serialize(s)
        st, _ = cpl.deserialize(data)
        assert st == ERROR and cpl.errors()
    finally:
        sky.free()
        cpl.free()


# ------------------------------------------------------------------- threads
def test_instances_in_threads_equal_their_serial_runs(any_fmu):
    """Four instances with different parameters in four threads share no
    mutable state: each equals its serial run bit for bit."""
    configs = [{}, params_of(any_fmu)] * 2

    def run(k, barrier=None):
        inst = fh.Instance(any_fmu, name=f"conformance-thread-{k}-{threading.get_ident()}")
        try:
            assert inst.initialize(configs[k]) == OK
            if barrier:
                barrier.wait()
            inst.time = 0.0
            return drive(inst, 300 + 50 * k)
        finally:
            inst.free()

    fh.assert_threads_equal_serial_runs(run, len(configs))
