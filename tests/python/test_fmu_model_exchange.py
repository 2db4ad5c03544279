"""Model Exchange in TwoAxleRailVehicle.fmu (issue 12, items 1 and 2).

fmpy's own solver (CVode, tight tolerances) integrates the FMU through the
Model Exchange interface; the result is compared with the exact
Co-Simulation result (matrix exponential, the same piecewise-linear inputs
as FOH) on the paper's curve and on track110. The directional derivatives
are compared with the independent Python reference model's matrices and
with central differences of the FMU's own values. The Model Exchange state
machine, its errors, FMU states and threads are checked as the conformance
tests check Co-Simulation."""

import math
import threading

import numpy as np
import pytest
from fmpy import simulate_fmu

import fmu_helpers as fh
import reference_model as rm
from fmu_helpers import ERROR, OK

R, CANT = 1000.0, math.pi / 30.0
STEADY_T = 7.4            # end of the hold (the front's exit ramp starts at 7.5 s)
TRACK_INPUTS = fh.TRACK_INPUTS
SLOTS_USED_BY_DEFAULT = ["y1", "psi1", "y2", "psi2", "yv", "psiv", "dy1", "dpsi1", "dy2", "dpsi2", "dyv", "dpsiv", "ayIntegral"]


state_names = fh.state_names


def me(fmu_file, **kw):
    return fh.MeInstance(fmu_file, **kw)


# ------------------------------------------------------------- description
def test_one_fmu_declares_both_interfaces(fmu_file):
    md = fmu_file.md
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier == "TwoAxleRailVehicle"
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    assert md.numberOfEventIndicators == 0
    # The full state vector of every layout: q, q', every series-branch state, the integral behind ayRms.
    assert md.numberOfContinuousStates == 19 == len(md.derivatives)
    assert [d.variable.name for d in md.derivatives] == [f"der({n})" for n in state_names(fmu_file)]
    assert all(d.variable.derivative.name == d.variable.name[4:-1] for d in md.derivatives)


# -------------------------------------------------------- ME vs exact CS
# The comparison (fmpy's CVode on the ZOH staircase against exact
# Co-Simulation) is fmu_helpers.compare_me_with_exact_cs, shared with the FMI 3.0 edition's tests.
def compare(fmu_file, t, u, params, rtol=1e-10):
    return fh.compare_me_with_exact_cs(fmu_file, t, u, params, rtol=rtol)


@pytest.mark.parametrize("Kx, tgamma", [(1e6, 3.221), (2e6, 13.028)])
def test_cvode_on_the_papers_curve_equals_exact_cosimulation(fmu_file, Kx, tgamma):
    """The paper's curve (Fig. 6), the rear inputs delayed by the master by Td = 2 lwx / V."""
    params = {"Kx": Kx}
    ref = rm.Vehicle(params)
    t = np.round(np.arange(0, 801) * 0.01, 12)
    r, worst = compare(fmu_file, t, rm.curve_inputs(t, 2 * ref.p["lwx"] / ref.p["V"]), params)
    assert set(worst) == {f"state.{n}" for n in SLOTS_USED_BY_DEFAULT}
    assert max(worst.values()) <= 1e-6, worst
    k = int(np.argmin(np.abs(r["time"] - STEADY_T)))
    assert r["Tgamma"][k] == pytest.approx(tgamma, abs=5e-4)


def test_cvode_on_track110_equals_exact_cosimulation(fmu_files):
    """Straight running on the stand-in track110 (sampled through TrackLine.fmu,
    the numbers railsim feeds), a Ly6 vehicle so that the branch states count too."""
    track = simulate_fmu(fmu_files("TrackLine").unzipdir, stop_time=0.5, output_interval=1e-3,
                         output=TRACK_INPUTS, validate=False)
    t = np.round(track["time"], 12)
    u = np.column_stack([track[n] for n in TRACK_INPUTS])
    assert np.max(np.abs(u[:, 0])) > 1e-4, "track110 moves the track"
    params = {"lateralLayout": 6, "ksy": 3e5, "bsy": 5e3, "bsyp": 1e3}
    _, worst = compare(fmu_files("TwoAxleRailVehicle"), t, u, params)
    assert {"state.lateral1.F", "state.lateral1.w", "state.ayIntegral"} <= set(worst)
    assert max(worst.values()) <= 1e-6, worst


# ------------------------------------------------- directional derivatives
jacobian = fh.jacobian


LAYOUTS = {"Ly1Lx1": {}, "Ly2": {"lateralLayout": 2, "bsyp": 1e3},
           "Ly6Lx2": {"lateralLayout": 6, "ksy": 3e5, "bsy": 5e3, "bsyp": 1e3, "longitudinalLayout": 2, "ksx": 5e6}}


@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_state_jacobian_is_the_reference_models_matrices(fmu_file, layout):
    """d(der x)/d(x, u) at a moving state equals A and [B Bp] of the Python
    reference model (<= 1e-12 relative): for q and q' in every layout, and
    whole where the layout has no branch state whose basis could differ."""
    params = LAYOUTS[layout]
    ref = rm.Vehicle(params)
    inst = me(fmu_file)
    try:
        inst.start(params)
        names = state_names(fmu_file)
        used = [n for n in names if n[6:] in SLOTS_USED_BY_DEFAULT[:12]]
        inputs = [v.name for v in fmu_file.md.modelVariables if v.causality == "input"]
        der = [f"der({n})" for n in used]
        a = jacobian(inst, der, used)
        b = jacobian(inst, der, inputs)
        ra, rb = ref.A[:12, :12], ref.Ball[:12, :]
        assert np.max(np.abs(a - ra)) <= 1e-12 * np.max(np.abs(ra))
        assert np.max(np.abs(b - rb)) <= 1e-12 * np.max(np.abs(rb))
        if ref.n == 12:
            assert np.all(jacobian(inst, [f"der({n})" for n in names], names)[12:18] == 0.0), "unused slots are constant"
    finally:
        inst.free()


def test_directional_derivatives_match_central_differences(fmu_file):
    """Outputs and derivatives along a random direction of states and inputs,
    at a moving point, against central differences of the FMU's own values
    (exact up to round-off: everything is at most quadratic)."""
    params = LAYOUTS["Ly6Lx2"]
    names = state_names(fmu_file)
    inputs = [v.name for v in fmu_file.md.modelVariables if v.causality == "input"]
    outputs = [v.name for v in fmu_file.md.modelVariables if v.causality == "output" and v.name != "carbody.ayRms"]
    der = [f"der({n})" for n in names]
    rng = np.random.default_rng(12)
    inst = me(fmu_file)
    try:
        inst.start(params)
        x0 = rng.normal(size=19) * np.array(inst.nominals()[1])
        x0[-1] = 1e-3
        u0 = rng.normal(size=len(inputs)) * 1e-3
        dx, du = rng.normal(size=19) * np.array(inst.nominals()[1]), rng.normal(size=len(inputs)) * 1e-3
        dx[-1] = 0.0

        def values(s):
            assert inst.set_states(list(x0 + s * dx)) == OK
            assert inst.set_real(inputs, list(u0 + s * du)) == OK
            return inst.reals(outputs + der)

        h = 1e-2
        fd = (values(h) - values(-h)) / (2 * h)
        values(0.0)
        st, got = inst.directional(outputs + der, names + inputs, list(dx) + list(du))
        assert st == OK, inst.errors()
        scale = np.maximum(np.abs(fd), 1e-12 * np.max(np.abs(fd)))
        bad = {n: (g, e) for n, g, e, s in zip(outputs + der, got, fd, scale) if abs(g - e) > 1e-6 * s}
        assert not bad, bad
    finally:
        inst.free()


def test_cosimulation_gives_output_derivatives_wrt_inputs(fmu_file):
    """Co-Simulation: d(outputs)/d(inputs) equal the Model Exchange ones at
    the same point; states are not knowns there, derivatives not unknowns."""
    cs = fh.Instance(fmu_file)
    try:
        assert cs.initialize({"Kx": 2e6}) == OK
        st, d = fh.directional(cs, ["Tgamma", "carbody.ay", "wheelset1.suspensionForce"], ["track1.curvature"], [1.0])
        assert st == OK and d[0] == 0.0 and d[1] != 0.0, (st, d, cs.errors())
        assert cs.set_real(["track1.curvature"], [1e-3]) == OK
        st, d = fh.directional(cs, ["Tgamma"], ["track1.curvature", "track1.y"], [1.0, 0.0])
        assert st == OK and d[0] != 0.0
        assert fh.directional(cs, ["Tgamma"], ["state.y1"], [1.0])[0] == ERROR
        assert "state.y1" in "\n".join(cs.errors()) and "inputs" in "\n".join(cs.errors())
    finally:
        cs.free()


# -------------------------------------------------------------- conformance
def test_delay_in_the_fmu_is_refused_in_model_exchange(fmu_file):
    inst = me(fmu_file)
    try:
        assert inst.setup() == OK
        assert inst.set_boolean(["delayRearInputs"], [True]) == ERROR
        text = "\n".join(inst.errors())
        assert "delayRearInputs" in text and "Transport Delay" in text and "master delays" in text.replace("master delays", "master delays")
    finally:
        inst.free()
    cs = fh.Instance(fmu_file)
    try:
        assert cs.setup() == OK and cs.set_boolean(["delayRearInputs"], [True]) == OK
    finally:
        cs.free()


def test_the_model_exchange_state_machine(fmu_file):
    inst = me(fmu_file)
    try:
        assert inst.set_time(0.1) == ERROR, "fmi2SetTime before initialisation"
        inst.reset()
        assert inst.nominals()[0] == OK, "nominals may be asked for when instantiated"
        assert inst.initialize() == OK
        assert inst.set_states([0.0] * 19) == ERROR, "states are set in continuous-time mode only"
        inst.reset()
        inst.start()
        assert inst.event_info()[0] == ERROR, "fmi2NewDiscreteStates in event mode only"
        inst.reset()
        inst.start()
        st, enter, end = inst.completed_step()
        assert (st, enter, end) == (OK, 0, 0)
        assert _status_of(inst, "fmi2GetEventIndicators", 0) == OK
        assert _status_of(inst, "fmi2GetEventIndicators", 2) == ERROR
        inst.reset()
        inst.start()
        assert inst.enter_event_mode() == OK and inst.enter_ct_mode() == OK
        assert inst.terminate() == OK
        assert inst.derivatives()[0] == OK, "derivatives may be read when terminated"
    finally:
        inst.free()


def _status_of(inst, name, n):
    out = (fh.c_double * max(n, 1))()
    return fh._status(getattr(inst.fmu, name), inst.c, out, n)


def test_bad_model_exchange_calls_are_refused_with_a_reason(fmu_file):
    inst = me(fmu_file)
    try:
        inst.start()
        assert inst.set_states([0.0] * 18) == ERROR
        assert "19 continuous states" in "\n".join(inst.errors())
        inst.reset()
        inst.start()
        x = [0.0] * 19
        x[4] = math.nan
        assert inst.set_states(x) == ERROR and "state.yv" in "\n".join(inst.errors())
        inst.reset()
        inst.start()
        assert inst.set_real(["state.y1"], [1.0]) == ERROR and "fmi2SetContinuousStates" in "\n".join(inst.errors())
        inst.reset()
        inst.start()
        assert inst.set_time(math.inf) == ERROR
        inst.reset()
        inst.start()
        assert inst.derivatives(3)[0] == ERROR
    finally:
        inst.free()


def test_states_read_back_and_unused_slots_stay_zero(fmu_file):
    inst = me(fmu_file)
    try:
        inst.start()
        st, x = inst.states()
        assert st == OK and np.all(x == 0.0)
        st, nominal = inst.nominals()
        assert st == OK and np.all(nominal > 0)
        x = np.linspace(1e-3, 2e-3, 19)
        assert inst.set_states(list(x)) == OK
        got = inst.states()[1]
        used = [i for i, n in enumerate(state_names(fmu_file)) if n[6:] in SLOTS_USED_BY_DEFAULT]
        assert np.all(got[used] == x[used]) and np.all(np.delete(got, used) == 0.0)
        assert np.all(inst.derivatives()[1][[i for i in range(19) if i not in used]] == 0.0)
        assert inst.reals(["state.y1"])[0] == x[0]
        assert inst.reals(["der(state.y1)"])[0] == x[6]
    finally:
        inst.free()


def test_fmu_states_in_model_exchange_continue_identically(fmu_file):
    """Get, set and serialise an FMU state in continuous-time mode."""
    a = me(fmu_file)
    b = me(fmu_file)
    try:
        a.start({"Kx": 2e6})
        x = np.linspace(-1e-3, 1e-3, 19)
        assert a.set_time(0.5) == OK and a.set_states(list(x)) == OK
        assert a.set_real(["track1.curvature"], [1e-3]) == OK
        st, state = a.get_state()
        assert st == OK
        before = a.derivatives()[1]
        assert a.set_states([0.0] * 19) == OK and a.set_time(0.7) == OK
        assert a.set_state(state) == OK
        assert np.array_equal(a.derivatives()[1], before)
        assert a.reals(["carbody.ayRms"])[0] == math.sqrt(x[-1] / 0.5)
        st, data = a.serialize(state)
        assert st == OK
        b.start()
        st, copy = b.deserialize(data)
        assert st == OK and b.set_state(copy) == OK
        assert np.array_equal(b.derivatives()[1], before)
        assert b.set_states(list(x)) == OK, "restored in continuous-time mode"
    finally:
        a.free()
        b.free()


def run_me(fmu_file, params):
    """A short forward-Euler run through the Model Exchange calls: the derivatives at the end."""
    inst = me(fmu_file)
    try:
        inst.start(params)
        x = inst.states()[1]
        for k in range(200):
            t = k * 1e-3
            inst.set_time(t)
            inst.set_real(["track1.y", "track2.y"], [1e-3 * math.sin(5 * t), 1e-3 * math.sin(5 * t - 1)])
            inst.set_states(list(x))
            x = x + 1e-3 * inst.derivatives()[1]
            inst.completed_step()
        return x
    finally:
        inst.free()


def test_model_exchange_instances_in_threads_equal_their_serial_runs(fmu_file):
    cases = [{"Kx": 1e6 * (1 + k)} for k in range(4)]
    serial = [run_me(fmu_file, p) for p in cases]
    results = [None] * len(cases)

    def work(k):
        results[k] = run_me(fmu_file, cases[k])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(len(cases))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for a, b in zip(serial, results):
        assert np.array_equal(a, b)


# ------------------------------------------------------------ documentation
def test_documentation_says_how_to_use_each_interface(fmu_file):
    """documentation/index.html: both interfaces, fmpy's solver, Simulink's
    block and Transport Delay, the default vehicle's critical speed (the
    reference model's), and no file the FMU does not contain."""
    import re
    import zipfile
    z = zipfile.ZipFile(fmu_file.path)
    html = z.read("documentation/index.html").decode()
    for needle in ["Co-Simulation and Model Exchange", "CVode", "FMU Import block", "Transport Delay", "delayRearInputs = true</code> is refused"]:
        assert needle in html, needle
    assert f"{rm.critical_speed({}):.2f} m/s" in html
    text = re.sub(r"<[^>]+>", " ", html)
    mentioned = set(re.findall(r"[\w./-]+\.(?:md|py|rs|json|csv|ssp|ssd|txt|so|fmu)\b", text))
    assert all(name in z.namelist() or any(n.endswith(name) for n in z.namelist()) for name in mentioned), mentioned


@pytest.mark.parametrize("layout", ["Ly1Lx1", "Ly6Lx2"])
def test_model_structure_holds_every_nonzero_directional_derivative(fmu_file, layout):
    """Every state and input an output or a derivative moves with (a non-zero
    directional derivative at a moving point) is in its ModelStructure list."""
    md = fmu_file.md
    names = state_names(fmu_file)
    knowns = names + [v.name for v in md.modelVariables if v.causality == "input"]
    listed = {u.variable.name: {d.name for d in u.dependencies} for u in list(md.outputs) + list(md.derivatives)}
    rng = np.random.default_rng(3)
    inst = me(fmu_file)
    try:
        inst.start(LAYOUTS[layout])
        assert inst.set_time(0.5) == OK
        x = rng.normal(size=19) * inst.nominals()[1]
        x[-1] = 1e-3
        assert inst.set_states(list(x)) == OK
        assert inst.set_real(["track1.y", "track1.curvature"], [1e-3, 1e-3]) == OK
        unknowns = [n for n in listed if n != "carbody.ayRms"]
        missing = []
        for k in knowns:
            st, col = inst.directional(unknowns, [k], [1.0])
            assert st == OK, inst.errors()
            missing += [f"{u} on {k}" for u, d in zip(unknowns, col) if d != 0.0 and k not in listed[u]]
        assert not missing, missing
    finally:
        inst.free()
