"""Error handling of the FMU through fmpy's low-level FMU2Slave API: bad
values, unknown or mistyped value references, illegal call sequences, the
sticky error state of FMI 2.0, and instantiation failures.

FMI 2.0 (section 2.1.3): after fmi2Error "the simulation cannot be continued
with this FMU instance"; it may be restarted from a saved FMU state
(fmi2SetFMUstate) or the instance must be reset or freed.  In the error state
fmi2GetReal, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance stay legal,
fmi2DoStep and the setters do not.
"""

import math
import re
import urllib.parse
from ctypes import CFUNCTYPE, byref, c_char_p, c_int, c_void_p, cast, string_at
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)
from fmpy import calloc, free

import fmu_helpers as fh
import reference_model as rm
from fmu_helpers import ERROR, OK, mentions_name, mentions_value

CURVE_INPUTS = {"track1.y": 1e-3, "track1.curvature": 1e-3, "track1.cant": 0.05,
                "track2.y": -1e-3, "track2.curvature": 1e-3, "track2.cant": 0.05}
WATCH = rm.OUTPUT_NAMES + rm.INPUT_NAMES + ["V", "Kx", "mw", "Td", "f11"]


def running(instance, params=None, steps=20, h=1e-3):
    """An instance in stepComplete at t = steps * h, in a curve."""
    inst = instance()
    assert inst.initialize(params, inputs=CURVE_INPUTS) == OK, inst.errors()
    for _ in range(steps):
        assert inst.do_step(h) == OK, inst.errors()
    return inst


def error_text(inst):
    errs = inst.errors()
    assert errs, "fmi2Error returned but nothing logged with status fmi2Error"
    return "\n".join(errs)


def assert_unchanged(inst, before):
    """fmi2GetReal is legal in every state after initialisation (also in the
    error state): nothing the failed call touched may have changed."""
    st, after = inst.get_real(WATCH)
    assert st == OK, f"fmi2GetReal after the failed call returned {st}: {inst.errors()}"
    diff = [n for n, a, b in zip(WATCH, after, before) if not (a == b or (a != a and b != b))]
    assert not diff, f"changed by a rejected call: {diff}"


# -------------------------------------------------------------- bad inputs
@pytest.mark.parametrize("name, value", [
    ("track1.y", math.nan), ("track2.cant", math.nan), ("track1.curvature", math.inf),
    ("track2.y", -math.inf),
])
def test_non_finite_input_rejected_without_state_change(instance, name, value):
    """NaN/inf inputs: fmi2Error, a message naming the input and its value,
    and every output, input and parameter unchanged."""
    inst = running(instance)
    before = inst.reals(WATCH)
    st = inst.set_real([name], [value])
    assert st == ERROR
    text = error_text(inst)
    assert mentions_name(text, name), text
    assert mentions_value(text, value), text
    assert_unchanged(inst, before)


def test_non_finite_value_among_valid_ones_changes_nothing(instance):
    """A vector fmi2SetReal with one NaN is rejected as a whole."""
    inst = running(instance)
    before = inst.reals(WATCH)
    st = inst.set_real(["track1.y", "track1.curvature", "track1.cant"], [5e-3, math.nan, 0.0])
    assert st == ERROR
    assert mentions_name(error_text(inst), "track1.curvature")
    assert_unchanged(inst, before)


def test_non_finite_input_derivative_rejected(instance):
    """fmi2SetRealInputDerivatives with NaN: fmi2Error naming the input."""
    inst = running(instance)
    st = inst.set_input_derivatives(["track1.y"], [math.nan])
    assert st == ERROR
    assert mentions_name(error_text(inst), "track1.y")


@pytest.mark.parametrize("names, order", [(["track1.y"], 2), (["V"], 1), (["wheelset1.y"], 1)])
def test_bad_input_derivative_call_rejected(instance, names, order):
    """Input derivatives: only order 1 (canInterpolateInputs, FOH) and only
    for inputs; anything else is fmi2Error."""
    inst = running(instance)
    st = inst.set_input_derivatives(names, [1e-3], order=order)
    assert st == ERROR
    assert error_text(inst)


# ---------------------------------------------------------- bad parameters
def test_rigid_series_elements_are_their_finite_max_and_inf_is_refused(instance):
    """ksy, bsy, ksx = 1e30 (their max: rigid) are accepted and read back as
    1e30; +inf, once the rigid value, is refused (importers refuse non-finite
    values) with the parameter's name."""
    inst = instance()
    assert inst.setup() == OK
    p = {"lateralLayout": 6, "longitudinalLayout": 2, "ksy": 1e30, "bsy": 1e30,
         "ksx": 1e30, "bsyp": 500.0}
    assert inst.set_params(p) == OK, inst.errors()
    assert inst.enter_init() == OK
    assert inst.exit_init() == OK
    assert list(inst.reals(["ksy", "bsy", "ksx"])) == [1e30] * 3
    for name in ("ksy", "bsy", "ksx"):
        fresh = instance()
        assert fresh.setup() == OK
        assert fresh.set_real([name], [math.inf]) == ERROR
        assert any(name in m and "1e30" in m for m in fresh.errors()), fresh.errors()


@pytest.mark.parametrize("name, value", [
    ("Kx", math.inf), ("csy", math.inf), ("V", math.inf), ("mw", math.inf), ("bsyp", math.inf),
    ("Ky", math.inf), ("csx", math.inf), ("ksy", -math.inf), ("ksy", math.inf), ("E", math.inf),
    ("csx", math.nan), ("nu", math.nan), ("ksy", math.nan), ("g", math.nan),
])
def test_non_finite_parameter_rejected(instance, name, value):
    """inf is never legal (rigid is 1e30), nor NaN: fmi2Error with a
    message naming the parameter and the value."""
    inst = instance()
    assert inst.setup() == OK
    st = inst.set_real([name], [value])
    assert st == ERROR
    text = error_text(inst)
    assert mentions_name(text, name), text
    assert mentions_value(text, value), text


OUT_OF_RANGE = [
    ("mw", -1.0), ("Iw", 0.0), ("mv", -3e4), ("Iv", 0.0), ("V", 0.0), ("V", -5.0),
    ("nu", 0.5000000000000001), ("nu", -0.1), ("E", 0.0), ("N", -1.0), ("r0", 0.0), ("lx", 0.0),
    ("lwx", -1.0), ("lwy", 0.0), ("csy", -1.0), ("csx", -1.0), ("bsyp", -1.0),
    ("ksy", -1.0), ("bsy", -2.0), ("ksx", -1.0), ("Ky", -1.0), ("Kx", -1.0),
    ("creepFactor", -0.1), ("lateralLayout", 7), ("lateralLayout", 0),
    ("longitudinalLayout", 3), ("longitudinalLayout", 0),
]


@pytest.mark.parametrize("name, value", OUT_OF_RANGE)
def test_out_of_range_parameter_rejected(instance, name, value):
    """Values outside the model's ranges (non-positive mass, nu > 0.5,
    layout 7, ...): fmi2Error naming the parameter and the rejected value."""
    inst = instance()
    assert inst.setup() == OK
    st = inst.set_params({name: value})
    assert st == ERROR
    text = error_text(inst)
    assert mentions_name(text, name), text
    assert mentions_value(text, float(value)), text


def test_rejected_parameter_keeps_old_value_and_error_is_sticky(instance, fmu_file):
    """After mw = -1 is refused, mw still reads 1250 (getReal is legal in the
    error state), the next state transition is refused, and fmi2Reset makes
    the instance usable again."""
    inst = instance()
    assert inst.setup() == OK
    assert inst.set_real(["mw"], [-1.0]) == ERROR
    st, (mw,) = inst.get_real(["mw"])
    assert st == OK and mw == 1250.0
    inst.clear_log()
    assert inst.enter_init() == ERROR, "fmi2EnterInitializationMode accepted after fmi2Error"
    assert inst.reset() == OK
    assert inst.initialize() == OK
    assert inst.do_step(1e-3) == OK


# ---------------------------------------------------- value references, types
def test_value_references_are_unique_across_types(fmu_file):
    """Each variable has its own value reference, so a wrongly typed access
    can be detected (the tests below rely on it)."""
    vrs = [v.valueReference for v in fmu_file.md.modelVariables]
    assert len(vrs) == len(set(vrs))


def test_unknown_value_reference_rejected(instance, fmu_file):
    """Unknown value references: fmi2Error naming the reference, for every
    getter and setter."""
    bad = max(v.valueReference for v in fmu_file.md.modelVariables) + 1000
    calls = {
        "fmi2SetReal": lambda i: i.set_real([bad], [0.0]),
        "fmi2GetReal": lambda i: i.get_real([bad])[0],
        "fmi2SetInteger": lambda i: i.set_integer([bad], [1]),
        "fmi2GetInteger": lambda i: i.get_integer([bad])[0],
        "fmi2SetBoolean": lambda i: i.set_boolean([bad], [True]),
        "fmi2GetBoolean": lambda i: i.get_boolean([bad])[0],
    }
    for function, call in calls.items():
        inst = running(instance)        # a fresh one: fmi2Error is sticky
        before = inst.reals(WATCH)
        assert call(inst) == ERROR, function
        text = error_text(inst)
        assert mentions_value(text, float(bad)), (function, text)
        assert_unchanged(inst, before)


@pytest.mark.parametrize("call, name", [
    ("set_real", "lateralLayout"), ("set_real", "delayRearInputs"), ("set_integer", "V"),
    ("set_boolean", "Kx"), ("get_integer", "V"), ("get_real", "lateralLayout"),
    ("get_boolean", "track1.y"), ("set_integer", "track1.y"),
])
def test_wrong_type_rejected(instance, call, name):
    """Accessing a variable with the getter/setter of another type:
    fmi2Error naming the variable."""
    inst = instance()
    assert inst.setup() == OK
    assert inst.enter_init() == OK
    fn = getattr(inst, call)
    if call.startswith("set"):
        st = fn([name], [1])
    else:
        st = fn([name])[0]
    assert st == ERROR
    assert mentions_name(error_text(inst), name)


@pytest.mark.parametrize("name, value", [("V", 40.0), ("lateralLayout", 2), ("delayRearInputs", True),
                                          ("ksy", 1e5), ("Kx", 2e6)])
def test_fixed_parameter_cannot_change_after_initialisation(instance, name, value):
    """Fixed parameters are frozen after fmi2ExitInitializationMode: setting
    one is fmi2Error naming it, and nothing changes."""
    inst = running(instance)
    before = inst.reals(WATCH)
    ints_before = inst.get_integer(["lateralLayout"])[1]
    assert inst.set_params({name: value}) == ERROR
    assert mentions_name(error_text(inst), name)
    assert_unchanged(inst, before)
    assert inst.get_integer(["lateralLayout"]) == (OK, ints_before)


def test_calculated_parameter_and_output_cannot_be_set(instance):
    """Calculated parameters and outputs are not settable."""
    for name in ("criticalSpeed", "wheelset1.y", "Tgamma"):
        inst = instance()
        assert inst.setup() == OK
        assert inst.set_real([name], [1.0]) == ERROR, name
        assert mentions_name(error_text(inst), name)


# --------------------------------------------------------------- doStep
@pytest.mark.parametrize("h", [0.0, -1e-3, math.nan, math.inf])
def test_do_step_with_invalid_step_size_rejected(instance, h):
    """communicationStepSize <= 0 (or not finite): fmi2Error naming the
    argument, nothing changes."""
    inst = running(instance)
    before = inst.reals(WATCH)
    st = inst.do_step(h)
    assert st == ERROR
    text = error_text(inst)
    assert re.search(r"communicationStepSize|step ?size", text, re.I), text
    assert_unchanged(inst, before)


def test_do_step_at_wrong_communication_point_rejected(instance):
    """currentCommunicationPoint must be the FMU's time (0.02 s here):
    fmi2Error naming the argument and both values."""
    inst = running(instance)          # at t = 0.02
    before = inst.reals(WATCH)
    st = inst.do_step(1e-3, t=0.5)
    assert st == ERROR
    text = error_text(inst)
    assert re.search(r"currentCommunicationPoint|communication point", text, re.I), text
    assert mentions_value(text, 0.5, rel=1e-9), text
    assert mentions_value(text, 0.02, rel=1e-9), text
    assert_unchanged(inst, before)


# ------------------------------------------------------- illegal sequences
def _seq_do_step_before_init(inst):
    return "fmi2DoStep", inst.do_step(1e-3)


def _seq_exit_before_enter(inst):
    inst.setup()
    return "fmi2ExitInitializationMode", inst.exit_init()


def _seq_get_real_when_instantiated(inst):
    return "fmi2GetReal", inst.get_real(["wheelset1.y"])[0]


def _seq_enter_twice(inst):
    inst.setup()
    assert inst.enter_init() == OK
    return "fmi2EnterInitializationMode", inst.enter_init()


def _seq_setup_after_init(inst):
    assert inst.initialize() == OK
    return "fmi2SetupExperiment", inst.setup()


def _seq_do_step_in_init_mode(inst):
    inst.setup()
    assert inst.enter_init() == OK
    return "fmi2DoStep", inst.do_step(1e-3)


def _seq_do_step_after_terminate(inst):
    assert inst.initialize() == OK
    assert inst.do_step(1e-3) == OK
    assert inst.terminate() == OK
    return "fmi2DoStep", inst.do_step(1e-3)


@pytest.mark.parametrize("sequence", [
    _seq_do_step_before_init, _seq_exit_before_enter, _seq_get_real_when_instantiated,
    _seq_enter_twice, _seq_setup_after_init, _seq_do_step_in_init_mode, _seq_do_step_after_terminate,
])
def test_illegal_call_sequence_rejected(instance, sequence):
    """Calls outside the FMI 2.0 CS state machine: fmi2Error and a log
    '<function>: illegal call in state <state>'."""
    inst = instance()
    function, st = sequence(inst)
    assert st == ERROR
    text = error_text(inst)
    assert "illegal call" in text, text
    assert function in text, text


# ------------------------------------------------------- sticky error state
def test_error_is_sticky_until_reset(instance):
    """After fmi2Error (a NaN input) doStep and setters are refused, getters
    still work, and after fmi2Reset the instance simulates like a new one."""
    inst = running(instance)
    assert inst.set_real(["track1.y"], [math.nan]) == ERROR
    assert inst.do_step(1e-3) == ERROR, "doStep accepted after fmi2Error"
    assert inst.set_real(["track1.y"], [0.0]) == ERROR, "fmi2SetReal accepted after fmi2Error"
    assert inst.get_real(["wheelset1.y"])[0] == OK
    assert inst.reset() == OK
    assert inst.initialize(inputs=CURVE_INPUTS) == OK
    for _ in range(20):
        assert inst.do_step(1e-3) == OK
    fresh = running(instance)
    assert np.array_equal(inst.reals(rm.OUTPUT_NAMES), fresh.reals(rm.OUTPUT_NAMES))


def test_saved_state_restarts_after_error(instance):
    """FMI 2.0: after fmi2Error the simulation may restart from a formerly
    stored FMU state; it then continues exactly like an undisturbed run."""
    inst = running(instance)
    st, saved = inst.get_state()
    assert st == OK
    assert inst.set_real(["track1.cant"], [math.inf]) == ERROR
    assert inst.set_state(saved) == OK, inst.errors()
    for _ in range(10):
        assert inst.do_step(1e-3, ) == OK, inst.errors()
    ref = running(instance, steps=30)
    assert np.array_equal(inst.reals(rm.OUTPUT_NAMES), ref.reals(rm.OUTPUT_NAMES))
    assert inst.free_state(saved) == OK


# ------------------------------------------------------------ instantiation
def test_instantiate_with_wrong_guid_returns_null(fmu_file):
    """A wrong GUID: fmi2Instantiate returns NULL and logs why."""
    name = "railsim-wrong-guid"
    with pytest.raises(Exception, match="instantiate"):
        fh.Instance(fmu_file, name=name, guid="{00000000-0000-0000-0000-000000000000}")
    text = "\n".join(m for (s, c, m) in fh.LOGS.get(name))
    assert re.search("guid", text, re.I), f"no GUID message logged: {text!r}"


def _raw_instantiate(fmu_file, kind=1, uri=None, name="railsim-raw", guid=None):
    from fmpy.fmi2 import FMU2Slave
    f = FMU2Slave(guid=fmu_file.md.guid, unzipDirectory=fmu_file.unzipdir,
                  modelIdentifier=fmu_file.md.coSimulation.modelIdentifier, instanceName=name)
    if uri is None:
        uri = Path(fmu_file.unzipdir, "resources").as_uri()
    fh.LOGS.clear(name)
    comp = f.fmi2Instantiate(name.encode(), kind, (guid or fmu_file.md.guid).encode(),
                             uri.encode(), byref(fh.LOGS.callbacks), 0, 1)
    return f, comp


def test_instantiate_as_an_unknown_fmu_type_returns_null(fmu_file):
    """Co-Simulation (1) and Model Exchange (0) are the FMU's types: any other is NULL, with the reason."""
    f, comp = _raw_instantiate(fmu_file, kind=7, name="railsim-kind")
    assert not comp
    assert any("fmuType = 7" in m for (_, _, m) in fh.LOGS.get("railsim-kind")), "no reason logged"
    f.freeLibrary()


def test_instantiate_without_instance_name_returns_null(fmu_file):
    """A NULL instance name is refused (NULL, no crash)."""
    from fmpy.fmi2 import FMU2Slave
    f = FMU2Slave(guid=fmu_file.md.guid, unzipDirectory=fmu_file.unzipdir,
                  modelIdentifier=fmu_file.md.coSimulation.modelIdentifier)
    uri = Path(fmu_file.unzipdir, "resources").as_uri().encode()
    comp = f.fmi2Instantiate(None, 1, fmu_file.md.guid.encode(), uri, byref(fh.LOGS.callbacks), 0, 1)
    assert not comp
    f.freeLibrary()


def test_instantiate_without_callback_struct_returns_null(fmu_file):
    """A NULL callback-functions pointer is refused (NULL, no crash)."""
    from fmpy.fmi2 import FMU2Slave
    f = FMU2Slave(guid=fmu_file.md.guid, unzipDirectory=fmu_file.unzipdir,
                  modelIdentifier=fmu_file.md.coSimulation.modelIdentifier)
    uri = Path(fmu_file.unzipdir, "resources").as_uri().encode()
    comp = f.fmi2Instantiate(b"railsim-nullcb", 1, fmu_file.md.guid.encode(), uri, None, 0, 1)
    assert not comp
    f.freeLibrary()


def test_instantiate_without_callbacks_returns_null(fmu_file):
    """Missing callback functions (a struct whose logger is NULL) are
    refused, as in the FMI reference implementations; no crash."""
    from fmpy.fmi2 import FMU2Slave
    f = FMU2Slave(guid=fmu_file.md.guid, unzipDirectory=fmu_file.unzipdir,
                  modelIdentifier=fmu_file.md.coSimulation.modelIdentifier)
    cb = fmi2CallbackFunctions()        # all NULL
    uri = Path(fmu_file.unzipdir, "resources").as_uri().encode()
    comp = f.fmi2Instantiate(b"railsim-nocb", 1, fmu_file.md.guid.encode(), uri, byref(cb), 0, 1)
    if comp:
        f.fmi2FreeInstance(comp)
    f.freeLibrary()
    assert not comp, "fmi2Instantiate accepted callbacks with a NULL logger"


def test_resource_uri_forms_accepted(fmu_file, tmp_path):
    """file:///... and file:/... resource URIs, percent-encoded, both work."""
    res = tmp_path / "dir with space%" / "resources"
    res.mkdir(parents=True)
    quoted = urllib.parse.quote(str(res))
    for i, uri in enumerate([f"file://{quoted}", f"file:{quoted}"]):
        f, comp = _raw_instantiate(fmu_file, uri=uri, name=f"railsim-uri-{i}")
        assert comp, f"{uri} refused: {fh.LOGS.get(f'railsim-uri-{i}')}"
        f.component = comp
        f.freeInstance()


# ------------------------------------------------------ pointers and arrays
def test_zero_length_and_null_arrays(instance):
    """Zero-length get/set with NULL arrays are no-ops; NULL arrays with a
    non-zero length are fmi2Error, not a crash."""
    inst = running(instance)
    fmu, c = inst.fmu, inst.c
    assert fh._status(fmu.fmi2SetReal, c, None, 0, None) == OK
    assert fh._status(fmu.fmi2GetReal, c, None, 0, None) == OK
    assert fh._status(fmu.fmi2GetReal, c, None, 1, None) == ERROR


# ------------------------------------------------------------------ logging
def test_logger_is_called_with_percent_s_format_and_a_category(fmu_file):
    """Every log call passes the text through a "%s" format (no format-string
    injection, e.g. from the instance name) and a non-NULL category."""
    import platform
    assert platform.machine() in ("x86_64", "AMD64"), "this check reads the variadic argument (x86-64)"
    calls = []
    RAW = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_void_p)

    def raw(env, name, status, category, fmt, arg):
        text = string_at(arg).decode("utf-8", "replace") if fmt == b"%s" and arg else None
        calls.append((status, category, fmt, text))

    raw_cb = RAW(raw)
    cb = fmi2CallbackFunctions()
    cb.logger = cast(raw_cb, fmi2CallbackLoggerTYPE)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    inst = fh.Instance(fmu_file, name="inst %s %n %d", callbacks=cb)
    try:
        inst.setup()
        inst.set_real(["mw"], [-1.0])          # an error message
        inst.do_step(1e-3)                      # an illegal call
    finally:
        inst.free()
    assert calls, "nothing logged"
    for status, category, fmt, text in calls:
        assert fmt == b"%s", f"format {fmt!r}"
        assert category is not None
        assert text
    assert any("mw" in t for (_, _, _, t) in calls)


# ------------------------------------------------------------ log categories
def _set_debug_logging(inst, on, categories):
    from ctypes import c_char_p as s
    arr = (s * max(len(categories), 1))(*[c.encode() for c in categories])
    return fh._status(inst.fmu.fmi2SetDebugLogging, inst.c, 1 if on else 0, len(categories), arr)


def test_log_categories_filter_messages(instance, fmu_file):
    """logStatusWarning, logStatusError and logCalls are declared and
    fmi2SetDebugLogging selects which of them reach the logger."""
    cats = {c.name for c in fmu_file.md.logCategories}
    assert {"logStatusWarning", "logStatusError", "logCalls"} <= cats
    inst = running(instance)
    inst.clear_log()
    assert inst.do_step(1e-3) == OK
    calls = [m for (s, c, m) in inst.log() if c == "logCalls"]
    assert any("fmi2DoStep" in m for m in calls), inst.log()
    assert _set_debug_logging(inst, True, ["logStatusError"]) == OK
    inst.clear_log()
    assert inst.do_step(1e-3) == OK
    assert not [m for (s, c, m) in inst.log() if c == "logCalls"], inst.log()
    assert _set_debug_logging(inst, False, []) == OK
    inst.clear_log()
    assert inst.do_step(1e-3) == OK
    assert not inst.log(), inst.log()
    assert _set_debug_logging(inst, True, []) == OK      # nCategories = 0: all
    inst.clear_log()
    assert inst.do_step(1e-3) == OK
    assert any(c == "logCalls" for (s, c, m) in inst.log())
    assert all(c in cats for (s, c, m) in inst.log())
