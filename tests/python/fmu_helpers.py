"""Helpers for driving the TwoAxleRailVehicle FMU through fmpy.

* ``fmu3_path()``: its FMI 3.0 edition (``RAILSIM_FMU3`` overrides the default
  ``TwoAxleRailVehicle-fmi3.fmu`` beside the FMU under test or in ``<repo>/target/fmu``); ``Instance3`` and
  ``MeInstance3`` drive it with the method names of ``Instance`` and
  ``MeInstance``, so that a test body serves both editions.

* ``fmu_path()``: the FMU under test (``RAILSIM_FMU`` overrides the default
  ``<repo>/target/fmu/TwoAxleRailVehicle.fmu``).
* ``LOGS``: one process-wide FMI logger.  fmpy's native logger proxy (which
  formats the variadic message) keeps a single global Python callback, so the
  messages of all instances arrive here and are filed by instance name.
* ``Instance``: a thin wrapper over ``fmpy.fmi2.FMU2Slave`` whose calls return
  the fmi2Status instead of raising, addressed by variable name.
"""

from __future__ import annotations

import ctypes
import itertools
import math
import os
import re
import threading
from ctypes import byref, c_double, c_int, c_size_t, c_uint, create_string_buffer
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Model, FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2FMUstate)
from fmpy import calloc, free

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_FMU = REPO_ROOT / "target" / "fmu" / "TwoAxleRailVehicle.fmu"

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4


def _fix_fmpy_input_derivative_buffer() -> None:
    """fmpy 0.3.32's simulation.Input allocates its input-derivative buffer
    with a fixed length of 9 (``(value_type * 9)()``), so
    ``set_input_derivatives=True`` raises ValueError for any FMU with another
    number of continuous inputs (ours has 6).  Resize that buffer to the
    number of inputs; fmpy's interpolation and FMI call sequence are kept."""
    from fmpy import simulation
    orig = simulation.Input.__init__
    if getattr(orig, "_railsim_fixed", False):
        return

    def __init__(self, *args, **kwargs):
        orig(self, *args, **kwargs)
        fixed = []
        for info in getattr(self, "continuous", []):
            n = len(info.vrs)
            if len(info.derivatives) != n:
                info = info._replace(derivatives=(info.values._type_ * n)())
            fixed.append(info)
        if hasattr(self, "continuous"):
            self.continuous = fixed

    __init__._railsim_fixed = True
    simulation.Input.__init__ = __init__


_fix_fmpy_input_derivative_buffer()


def fmu_path() -> Path:
    env = os.environ.get("RAILSIM_FMU")
    return Path(env) if env else DEFAULT_FMU


def fmu3_path() -> Path:
    """RAILSIM_FMU3, else the FMI 3.0 edition beside the FMU under test, else the default one
    (scripts/memcheck points RAILSIM_FMU at a sanitizer build that has no FMI 3.0 edition)."""
    env = os.environ.get("RAILSIM_FMU3")
    if env:
        return Path(env)
    beside = fmu_path().with_name("TwoAxleRailVehicle-fmi3.fmu")
    return beside if beside.is_file() else DEFAULT_FMU.with_name(beside.name)


def companion_path(name: str) -> Path:
    """A companion FMU (SkyhookController, Coupler) next to the vehicle's."""
    return fmu_path().parent / f"{name}.fmu"


# ------------------------------------------------------------------ logging
class LogHub:
    """Collects (status, category, message) per instance name."""

    def __init__(self):
        self.lock = threading.Lock()
        self.by_name: dict[str, list[tuple[int, str | None, str]]] = {}
        self._cb = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._cb
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        from fmpy.logging import addLoggerProxy
        addLoggerProxy(byref(self.callbacks))

    def _log(self, env, instance_name, status, category, message):
        name = instance_name.decode("utf-8", "replace") if instance_name else ""
        self.add(name, status, category, message)

    def add(self, name: str, status, category, message):
        """Files one message (category and message as the C strings' bytes)."""
        cat = category.decode("utf-8", "replace") if category is not None else None
        msg = message.decode("utf-8", "replace") if message is not None else ""
        with self.lock:
            self.by_name.setdefault(name, []).append((int(status), cat, msg))

    def get(self, name: str):
        with self.lock:
            return list(self.by_name.get(name, []))

    def clear(self, name: str):
        with self.lock:
            self.by_name.pop(name, None)


LOGS = LogHub()

NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf(?:inity)?|nan", re.I)


def numbers_in(text: str) -> list[float]:
    out = []
    for tok in NUMBER.findall(text):
        try:
            out.append(float(tok))
        except ValueError:
            pass
    return out


def mentions_value(text: str, value: float, rel: float = 1e-6) -> bool:
    """Does text contain a number equal to value (NaN/inf aware)?"""
    if isinstance(value, float) and math.isnan(value):
        return re.search(r"\bnan\b", text, re.I) is not None
    for v in numbers_in(text):
        if math.isinf(value) or math.isinf(v):
            if v == value:
                return True
        elif abs(v - value) <= rel * max(abs(value), 1e-300):
            return True
    return False


def mentions_name(text: str, name: str) -> bool:
    return re.search(rf"(?<![\w.]){re.escape(name)}(?![\w])", text) is not None


# ------------------------------------------------------------------ the FMU
class FmuFile:
    """The FMU extracted once, with its model description and variable table."""

    def __init__(self, path: Path, unzipdir: str):
        self.path = path
        self.unzipdir = unzipdir
        self.md = read_model_description(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.type = {v.name: v.type for v in self.md.modelVariables}

    @classmethod
    def open(cls, path: Path, tmpdir: str) -> "FmuFile":
        unzipdir = extract(str(path), unzipdir=tmpdir)
        return cls(path, unzipdir)


_counter = itertools.count()


def _status(fn, *args):
    try:
        r = fn(*args)
    except FMICallException as e:
        return e.status
    return OK if r is None else int(r)


class Instance:
    """One FMI 2.0 instance, Co-Simulation unless model_exchange; every call
    returns the fmi2Status."""

    def __init__(self, f: FmuFile, name: str | None = None, logging_on: bool = True,
                 guid: str | None = None, callbacks=None, model_exchange: bool = False):
        self.f = f
        self.name = name or f"railsim-test-{next(_counter)}"
        LOGS.clear(self.name)
        kind = FMU2Model if model_exchange else FMU2Slave
        self.fmu = kind(guid=guid or f.md.guid, unzipDirectory=f.unzipdir,
                        modelIdentifier=f.md.coSimulation.modelIdentifier,
                        instanceName=self.name)
        self.fmu.instantiate(callbacks=callbacks or LOGS.callbacks, loggingOn=logging_on)
        self.c = self.fmu.component
        self.time = 0.0
        self._freed = False
        # FMU states this instance made and the test did not free: a
        # well-behaved host frees them before the instance (fmi2FreeFMUstate).
        self._states = []

    # -- logging
    def log(self):
        return LOGS.get(self.name)

    def errors(self):
        return [m for (s, c, m) in self.log() if s >= ERROR]

    def warnings(self):
        return [m for (s, c, m) in self.log() if s == WARNING]

    def clear_log(self):
        LOGS.clear(self.name)

    # -- value references
    def _vrs(self, names):
        return (c_uint * len(names))(*[n if isinstance(n, int) else self.f.vr[n] for n in names])

    # -- setters / getters (status, values)
    def set_real(self, names, values):
        vals = (c_double * len(names))(*values)
        return _status(self.fmu.fmi2SetReal, self.c, self._vrs(names), len(names), vals)

    def set_integer(self, names, values):
        vals = (c_int * len(names))(*values)
        return _status(self.fmu.fmi2SetInteger, self.c, self._vrs(names), len(names), vals)

    def set_boolean(self, names, values):
        vals = (c_int * len(names))(*[1 if v else 0 for v in values])
        return _status(self.fmu.fmi2SetBoolean, self.c, self._vrs(names), len(names), vals)

    def set_string(self, names, values):
        vals = (ctypes.c_char_p * len(names))(*[v.encode() for v in values])
        return _status(self.fmu.fmi2SetString, self.c, self._vrs(names), len(names), vals)

    def get_string(self, names):
        vals = (ctypes.c_char_p * len(names))()
        st = _status(self.fmu.fmi2GetString, self.c, self._vrs(names), len(names), vals)
        return st, [v.decode() if v is not None else None for v in vals]

    def get_real(self, names):
        vals = (c_double * len(names))()
        st = _status(self.fmu.fmi2GetReal, self.c, self._vrs(names), len(names), vals)
        return st, list(vals)

    def get_integer(self, names):
        vals = (c_int * len(names))()
        st = _status(self.fmu.fmi2GetInteger, self.c, self._vrs(names), len(names), vals)
        return st, list(vals)

    def get_boolean(self, names):
        vals = (c_int * len(names))()
        st = _status(self.fmu.fmi2GetBoolean, self.c, self._vrs(names), len(names), vals)
        return st, [bool(v) for v in vals]

    def reals(self, names):
        st, vals = self.get_real(names)
        assert st == OK, f"fmi2GetReal returned {st}: {self.errors()}"
        return np.array(vals)

    def set_params(self, params: dict):
        """Set parameters by name with the right typed setter; returns the
        worst status."""
        worst = OK
        for name, value in params.items():
            t = self.f.type[name]
            if t in ("Real", "Float64"):
                value = float(value)
                # +inf (the reference model's rigid series element) is the
                # declared max: the FMU's finite encoding of rigid.
                if value == math.inf and self.f.vars[name].max is not None:
                    value = float(self.f.vars[name].max)
                st = self.set_real([name], [value])
            elif t in ("Integer", "Int32"):
                st = self.set_integer([name], [int(value)])
            elif t == "Boolean":
                st = self.set_boolean([name], [bool(value)])
            elif t == "String":
                st = self.set_string([name], [str(value)])
            else:
                raise TypeError(t)
            worst = max(worst, st)
        return worst

    def set_input_derivatives(self, names, values, order=1):
        n = len(names)
        orders = (c_int * n)(*([order] * n))
        vals = (c_double * n)(*values)
        return _status(self.fmu.fmi2SetRealInputDerivatives, self.c, self._vrs(names), n, orders, vals)

    # -- life cycle
    def setup(self, start=0.0, stop=None):
        self.time = start
        return _status(self.fmu.fmi2SetupExperiment, self.c, 0, 0.0, start,
                       0 if stop is None else 1, 0.0 if stop is None else stop)

    def enter_init(self):
        return _status(self.fmu.fmi2EnterInitializationMode, self.c)

    def exit_init(self):
        return _status(self.fmu.fmi2ExitInitializationMode, self.c)

    def initialize(self, params: dict | None = None, start=0.0, inputs: dict | None = None):
        """setup, parameters (instantiated mode), enter/exit init; returns the
        status of fmi2ExitInitializationMode after asserting the others."""
        assert self.setup(start) == OK
        if params:
            st = self.set_params(params)
            assert st <= WARNING, f"setting {params} failed: {self.errors()}"
        assert self.enter_init() == OK, self.errors()
        if inputs:
            assert self.set_real(list(inputs), list(inputs.values())) == OK, self.errors()
        return self.exit_init()

    def do_step(self, h, t=None):
        t = self.time if t is None else t
        st = _status(self.fmu.fmi2DoStep, self.c, t, h, 1)
        if st <= WARNING:
            self.time = t + h
        return st

    def terminate(self):
        return _status(self.fmu.fmi2Terminate, self.c)

    def reset(self):
        st = _status(self.fmu.fmi2Reset, self.c)
        self.time = 0.0
        return st

    # -- FMU state
    def get_state(self):
        state = fmi2FMUstate()
        st = _status(self.fmu.fmi2GetFMUstate, self.c, byref(state))
        self._states.append(state)
        return st, state

    def set_state(self, state):
        return _status(self.fmu.fmi2SetFMUstate, self.c, state)

    def free_state(self, state):
        return _status(self.fmu.fmi2FreeFMUstate, self.c, byref(state))

    def serialize(self, state):
        size = c_size_t()
        st = _status(self.fmu.fmi2SerializedFMUstateSize, self.c, state, byref(size))
        if st > WARNING:
            return st, b""
        buf = create_string_buffer(size.value)
        st = _status(self.fmu.fmi2SerializeFMUstate, self.c, state, buf, size)
        return st, buf.raw

    def deserialize(self, data: bytes):
        state = fmi2FMUstate()
        buf = create_string_buffer(data, len(data)) if data else create_string_buffer(1)
        st = _status(self.fmu.fmi2DeSerializeFMUstate, self.c, buf, len(data), byref(state))
        self._states.append(state)
        return st, state

    def free(self):
        if not self._freed:
            for state in self._states:
                if state:
                    self.free_state(state)
            self.fmu.freeInstance()
            self._freed = True


def output_names(f: FmuFile) -> list[str]:
    return [v.name for v in f.md.modelVariables if v.causality == "output"]


def structured_input(t, columns: dict[str, np.ndarray]) -> np.ndarray:
    """fmpy input signal array: a 'time' column plus one per input."""
    dtype = [("time", np.float64)] + [(n, np.float64) for n in columns]
    arr = np.zeros(len(t), dtype=dtype)
    arr["time"] = t
    for n, v in columns.items():
        arr[n] = v
    return arr


class MeInstance(Instance):
    """A Model Exchange instance with the calls of chapter 3."""

    def __init__(self, f: FmuFile, **kw):
        super().__init__(f, model_exchange=True, **kw)
        self.nx = f.md.numberOfContinuousStates

    def event_info(self):
        from fmpy.fmi2 import fmi2EventInfo
        info = fmi2EventInfo()
        return _status(self.fmu.fmi2NewDiscreteStates, self.c, byref(info)), info

    def enter_event_mode(self):
        return _status(self.fmu.fmi2EnterEventMode, self.c)

    def enter_ct_mode(self):
        return _status(self.fmu.fmi2EnterContinuousTimeMode, self.c)

    def set_time(self, t):
        st = _status(self.fmu.fmi2SetTime, self.c, t)
        if st <= WARNING:
            self.time = t
        return st

    def _array(self, fn, n=None):
        n = self.nx if n is None else n
        out = (c_double * max(n, 1))()
        return _status(fn, self.c, out, n), np.array(out[:n])

    def states(self):
        return self._array(self.fmu.fmi2GetContinuousStates)

    def derivatives(self, n=None):
        return self._array(self.fmu.fmi2GetDerivatives, n)

    def nominals(self, n=None):
        return self._array(self.fmu.fmi2GetNominalsOfContinuousStates, n)

    def set_states(self, x):
        vals = (c_double * max(len(x), 1))(*x)
        return _status(self.fmu.fmi2SetContinuousStates, self.c, vals, len(x))

    def completed_step(self):
        enter, end = c_int(7), c_int(7)
        st = _status(self.fmu.fmi2CompletedIntegratorStep, self.c, 1, byref(enter), byref(end))
        return st, enter.value, end.value

    def start(self, params: dict | None = None):
        """Initialised and in continuous-time mode."""
        st = self.initialize(params)
        assert st <= WARNING, self.errors()
        st2, info = self.event_info()
        assert st2 == OK and not info.newDiscreteStatesNeeded and not info.nextEventTimeDefined
        assert self.enter_ct_mode() == OK, self.errors()
        return st

    def directional(self, unknowns, knowns, seeds):
        n, m = len(unknowns), len(knowns)
        out = (c_double * max(n, 1))()
        st = _status(self.fmu.fmi2GetDirectionalDerivative, self.c, self._vrs(unknowns), n, self._vrs(knowns), m,
                     (c_double * max(m, 1))(*seeds), out)
        return st, np.array(out[:n])


def jacobian(inst, unknowns, knowns):
    """The matrix d(unknowns)/d(knowns), a column per known, from the instance's directional derivatives."""
    cols = []
    for k in knowns:
        st, col = inst.directional(unknowns, [k], [1.0])
        assert st == OK, inst.errors()
        cols.append(col)
    return np.array(cols).T


def assert_threads_equal_serial_runs(run, n):
    """``run(k)`` for k < n one after the other, then all at once in n threads
    (``run(k, barrier)`` waits at the barrier after initialisation): each
    threaded result equals its serial one bit for bit."""
    serial = [run(k) for k in range(n)]
    results, errors = [None] * n, []
    barrier = threading.Barrier(n)

    def worker(k):
        try:
            results[k] = run(k, barrier)
        except BaseException as e:
            errors.append(repr(e))
            barrier.abort()

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=120)
    assert not errors, errors
    for k in range(n):
        assert np.array_equal(results[k], serial[k]), k


def directional(inst: Instance, unknowns, knowns, seeds):
    """fmi2GetDirectionalDerivative on any instance: (status, values)."""
    return MeInstance.directional(inst, unknowns, knowns, seeds)


# ------------------------------------------------- Model Exchange vs exact CS
TRACK_INPUTS = ["track1.y", "track1.curvature", "track1.cant", "track2.y", "track2.curvature", "track2.cant"]


def state_names(f):
    return [v.name for v in f.md.modelVariables if v.name.startswith("state.")]


# fmpy's Model Exchange driver applies the inputs at its communication points
# only (not in CVode's right-hand side): the inputs are a staircase. Given as
# one (a repeated time at every sample is an input event: fmpy restarts CVode
# there), the exact counterpart is Co-Simulation with the same values held
# over each step (ZOH).
def cs_exact(fmu_file, t, u, params):
    inst = Instance(fmu_file)
    try:
        assert inst.initialize(params) == OK, inst.errors()
        names = state_names(fmu_file)
        rows = [inst.reals(names + ["Tgamma"])]
        for k in range(len(t) - 1):
            assert inst.set_real(TRACK_INPUTS, list(u[k])) == OK
            assert inst.do_step(t[k + 1] - t[k], t[k]) == OK, inst.errors()
            rows.append(inst.reals(names + ["Tgamma"]))
        return np.array(rows)
    finally:
        inst.free()


def staircase(t, u):
    """u[k] held on [t[k], t[k+1]): every sample twice, before and after its step."""
    tt = np.repeat(t, 2)[1:]
    uu = np.repeat(u, 2, axis=0)[:-1]
    return structured_input(tt, {n: uu[:, i] for i, n in enumerate(TRACK_INPUTS)})


def compare_me_with_exact_cs(fmu_file, t, u, params, rtol=1e-10, me_file=None):
    """fmpy's CVode through the Model Exchange interface of ``me_file`` (default:
    ``fmu_file``; the FMI 3.0 edition, say) against exact Co-Simulation of the
    FMI 2.0 ``fmu_file``: the ME result at ``t`` and the largest difference of
    each state, relative to the state's largest magnitude."""
    from fmpy import simulate_fmu
    names = state_names(fmu_file)
    r = simulate_fmu((me_file or fmu_file).unzipdir, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                     stop_time=t[-1], output_interval=t[1] - t[0], input=staircase(t, u), start_values=params,
                     output=names + ["Tgamma"], validate=False)
    exact = cs_exact(fmu_file, t, u, params)
    # fmpy records before and after each input event: the last sample at each time is after it.
    idx = np.array([np.flatnonzero(np.abs(r["time"] - tk) < 1e-9)[-1] for tk in t])
    r = {n: r[n][idx] for n in r.dtype.names}
    worst = {}
    for j, n in enumerate(names):
        scale = np.max(np.abs(exact[:, j]))
        if scale == 0.0:
            assert np.all(r[n] == 0.0), f"{n}: a slot the layout lacks stays 0"
            continue
        worst[n] = np.max(np.abs(r[n] - exact[:, j])) / scale
    return r, worst


# ------------------------------------------------------------- FMI 3.0
class Instance3(Instance):
    """One instance of the FMI 3.0 edition, Co-Simulation unless
    model_exchange, with Instance's method names (Float64 for Real, Int32 for
    Integer); every call returns the fmi3Status. FMI 3.0 has no
    fmi2SetupExperiment: setup() keeps the times for fmi3EnterInitializationMode."""

    def __init__(self, f: FmuFile, name: str | None = None, logging_on: bool = True,
                 guid: str | None = None, model_exchange: bool = False, event_mode_used: bool = False):
        from fmpy.fmi3 import FMU3Model, FMU3Slave
        self.f = f
        self.name = name or f"railsim-test3-{next(_counter)}"
        LOGS.clear(self.name)
        kind = FMU3Model if model_exchange else FMU3Slave
        self.fmu = kind(guid=guid or f.md.guid, unzipDirectory=f.unzipdir,
                        modelIdentifier=f.md.coSimulation.modelIdentifier, instanceName=self.name)
        name_ = self.name

        def log(env, status, category, message):
            LOGS.add(name_, status, category, message)

        extra = {} if model_exchange else {"eventModeUsed": event_mode_used}
        self.fmu.instantiate(loggingOn=logging_on, logMessage=log, **extra)
        self.c = self.fmu.component
        self.time = 0.0
        self._start, self._stop = 0.0, None
        self._freed = False
        self._states = []

    def _call(self, name, *args):
        return _status(getattr(self.fmu, name), self.c, *args)

    def set_real(self, names, values):
        return self._call("fmi3SetFloat64", self._vrs(names), len(names), (c_double * len(names))(*values), len(names))

    def set_integer(self, names, values):
        return self._call("fmi3SetInt32", self._vrs(names), len(names), (ctypes.c_int32 * len(names))(*values), len(names))

    def set_boolean(self, names, values):
        return self._call("fmi3SetBoolean", self._vrs(names), len(names), (ctypes.c_bool * len(names))(*values), len(names))

    def _get(self, function, ctype, names):
        vals = (ctype * max(len(names), 1))()
        return self._call(function, self._vrs(names), len(names), vals, len(names)), list(vals[:len(names)])

    def get_real(self, names):
        return self._get("fmi3GetFloat64", c_double, names)

    def get_integer(self, names):
        return self._get("fmi3GetInt32", ctypes.c_int32, names)

    def get_boolean(self, names):
        return self._get("fmi3GetBoolean", ctypes.c_bool, names)

    def setup(self, start=0.0, stop=None):
        self.time, self._start, self._stop = start, start, stop
        return OK

    def enter_init(self):
        stop = self._stop
        return self._call("fmi3EnterInitializationMode", False, 0.0, self._start, stop is not None, 0.0 if stop is None else stop)

    def exit_init(self):
        return self._call("fmi3ExitInitializationMode")

    def do_step(self, h, t=None):
        from fmpy.fmi3 import fmi3Boolean, fmi3Float64
        t = self.time if t is None else t
        flags = [fmi3Boolean(True) for _ in range(3)]
        self.last_successful_time = fmi3Float64(-1.0)
        st = self._call("fmi3DoStep", t, h, True, *[byref(f) for f in flags], byref(self.last_successful_time))
        self.step_flags = [f.value for f in flags]
        if st <= WARNING:
            self.time = t + h
        return st

    def terminate(self):
        return self._call("fmi3Terminate")

    def reset(self):
        self.time, self._start, self._stop = 0.0, 0.0, None
        return self._call("fmi3Reset")

    def get_state(self):
        from fmpy.fmi3 import fmi3FMUState
        state = fmi3FMUState()
        st = self._call("fmi3GetFMUState", byref(state))
        self._states.append(state)
        return st, state

    def set_state(self, state):
        return self._call("fmi3SetFMUState", state)

    def free_state(self, state):
        return self._call("fmi3FreeFMUState", byref(state))

    def serialize(self, state):
        size = c_size_t()
        st = self._call("fmi3SerializedFMUStateSize", state, byref(size))
        if st > WARNING:
            return st, b""
        buf = create_string_buffer(size.value)
        st = self._call("fmi3SerializeFMUState", state, ctypes.cast(buf, ctypes.POINTER(ctypes.c_uint8)), size)
        return st, buf.raw

    def deserialize(self, data: bytes):
        from fmpy.fmi3 import fmi3FMUState
        state = fmi3FMUState()
        buf = create_string_buffer(data, len(data)) if data else create_string_buffer(1)
        st = self._call("fmi3DeserializeFMUState", ctypes.cast(buf, ctypes.POINTER(ctypes.c_uint8)), len(data), byref(state))
        self._states.append(state)
        return st, state

    def _seeded(self, function, unknowns, knowns, seeds, n_out):
        n, m = len(unknowns), len(knowns)
        out = (c_double * max(n_out, 1))()
        st = self._call(function, self._vrs(unknowns), n, self._vrs(knowns), m,
                        (c_double * max(len(seeds), 1))(*seeds), len(seeds), out, n_out)
        return st, np.array(out[:n_out])

    def directional(self, unknowns, knowns, seeds):
        """fmi3GetDirectionalDerivative: a sensitivity per unknown."""
        return self._seeded("fmi3GetDirectionalDerivative", unknowns, knowns, seeds, len(unknowns))

    def adjoint(self, unknowns, knowns, seeds):
        """fmi3GetAdjointDerivative: a seed per unknown, a sensitivity per known."""
        return self._seeded("fmi3GetAdjointDerivative", unknowns, knowns, seeds, len(knowns))


class MeInstance3(Instance3):
    """A Model Exchange instance of the FMI 3.0 edition, with MeInstance's method names."""

    def __init__(self, f: FmuFile, **kw):
        super().__init__(f, model_exchange=True, **kw)
        self.nx = len(f.md.derivatives)

    def event_info(self):
        """fmi3UpdateDiscreteStates: (status, flags as a namespace like fmi2EventInfo's)."""
        from types import SimpleNamespace
        from fmpy.fmi3 import fmi3Boolean, fmi3Float64
        flags = [fmi3Boolean(True) for _ in range(5)]
        t = fmi3Float64(-1.0)
        st = self._call("fmi3UpdateDiscreteStates", *[byref(f) for f in flags], byref(t))
        names = ["newDiscreteStatesNeeded", "terminateSimulation", "nominalsOfContinuousStatesChanged",
                 "valuesOfContinuousStatesChanged", "nextEventTimeDefined"]
        return st, SimpleNamespace(**{n: f.value for n, f in zip(names, flags)}, nextEventTime=t.value)

    # Initialised and in Continuous-Time Mode, as MeInstance.start.
    start = MeInstance.start

    def enter_event_mode(self):
        return self._call("fmi3EnterEventMode")

    def enter_ct_mode(self):
        return self._call("fmi3EnterContinuousTimeMode")

    def set_time(self, t):
        st = self._call("fmi3SetTime", t)
        if st <= WARNING:
            self.time = t
        return st

    def _array(self, function, n=None):
        n = self.nx if n is None else n
        out = (c_double * max(n, 1))()
        return self._call(function, out, n), np.array(out[:n])

    def states(self):
        return self._array("fmi3GetContinuousStates")

    def derivatives(self, n=None):
        return self._array("fmi3GetContinuousStateDerivatives", n)

    def nominals(self, n=None):
        return self._array("fmi3GetNominalsOfContinuousStates", n)

    def set_states(self, x):
        return self._call("fmi3SetContinuousStates", (c_double * max(len(x), 1))(*x), len(x))

    def completed_step(self):
        enter, end = ctypes.c_bool(True), ctypes.c_bool(True)
        st = self._call("fmi3CompletedIntegratorStep", True, byref(enter), byref(end))
        return st, int(enter.value), int(end.value)
