"""The co-simulation ports of the FMU (MODEL.md, "Ports for co-simulation"):
with every port at 0 the FMU is bit for bit the one before the ports existed;
each port against the independent reference model under ZOH and FOH; the
signs through static balances and equivalent loads."""

import csv
import math
import struct

import numpy as np
import pytest

import baseline_runs
import fmu_helpers as fh
import reference_model as rm

HALL_BUSH = {"longitudinalLayout": 2, "ksx": 8.0e6, "csx": 3.0e4}
LY6LX2 = {"lateralLayout": 6, **rm.TABLE3[6], **HALL_BUSH}
# A port's typical size: forces in N, moments in N.m.
PORT_SCALE = {"actuator1.force": 2e3, "actuator2.force": 2e3, "actuator1.torque": 1e3,
              "actuator2.torque": 1e3, "carbody.front.force": 2e3, "carbody.rear.force": 2e3,
              "carbody.force": 3e3, "carbody.moment": 2e4}


def bits(v: float) -> int:
    return struct.unpack("<q", struct.pack("<d", float(v)))[0]


# ------------------------------------------------- all ports 0: as before
def golden_rows():
    with open(baseline_runs.GOLDEN, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header[3:], body


def test_without_ports_every_output_is_bit_for_bit_the_baseline(fmu_file):
    """baseline_runs' four runs (irregular track with FOH, with and without
    the FMU's own rear delay; curves with ZOH and steps of three sizes)
    replayed with every port at its default 0: every output the FMU had
    before the ports is the same double (sign of zero included) as pinned
    in golden/baseline_outputs.csv."""
    names, body = golden_rows()
    expected = {}
    for row in body:
        expected.setdefault(row[0], []).append((int(row[1]), float(row[2]), [float(v) for v in row[3:]]))
    runs = {r["name"]: r for r in baseline_runs.runs()}
    assert set(expected) == set(runs), "the golden file and baseline_runs.py describe the same runs"
    mismatches = []
    for name, run in runs.items():
        inst = fh.Instance(fmu_file)
        try:
            got = baseline_runs.drive(inst, run, names)
        finally:
            inst.free()
        assert [(s, t) for s, t, _ in got] == [(s, t) for s, t, _ in expected[name]], name
        for (step, _, values), (_, _, pinned) in zip(got, expected[name]):
            for n, a, b in zip(names, values, pinned):
                if bits(a) != bits(b):
                    mismatches.append(f"{name} step {step} {n}: {a!r} != pinned {b!r}")
    assert not mismatches, f"{len(mismatches)} differences, first: " + "\n".join(mismatches[:10])


def test_golden_file_is_a_real_run():
    """The pinned outputs move (a file of zeros would pin nothing)."""
    names, body = golden_rows()
    ay = [abs(float(r[3 + names.index("carbody.ay")])) for r in body]
    tg = [abs(float(r[3 + names.index("Tgamma")])) for r in body]
    assert max(ay) > 1e-3 and max(tg) > 1e-2
    assert {r[0] for r in body} == {r["name"] for r in baseline_runs.runs()}


# -------------------------------------- each port against the reference
def knots_signal(seed, n, scale):
    """Piecewise-linear knot values (seeded), in [-scale, scale]."""
    rng = np.random.default_rng(seed)
    return rng.uniform(-scale, scale, n)


def run_with_ports(inst, params, times, u_val, u_der, foh, names):
    """Drives inst with rows of all 14 inputs (ALL_INPUT_NAMES) per step."""
    assert inst.initialize(params) in (fh.OK, fh.WARNING), inst.errors()
    # At t0 the outputs see the first inputs (the reference's first row too).
    assert inst.set_real(rm.ALL_INPUT_NAMES, u_val[0]) == fh.OK, inst.errors()
    rows = [inst.reals(names)]
    for k in range(len(times) - 1):
        assert inst.set_real(rm.ALL_INPUT_NAMES, u_val[k]) == fh.OK, inst.errors()
        if foh:
            assert inst.set_input_derivatives(rm.ALL_INPUT_NAMES, u_der[k]) == fh.OK, inst.errors()
        assert inst.do_step(times[k + 1] - times[k], times[k]) == fh.OK, inst.errors()
        rows.append(inst.reals(names))
    return {n: np.array([r[i] for r in rows]) for i, n in enumerate(names)}


def port_inputs(times, ports, seed, foh, track_y=None):
    """Inputs per step: each port in ``ports`` a seeded piecewise-linear
    signal with knots every 0.1 s (FOH: value and slope at the step start;
    ZOH: the value at the step start, held)."""
    nseg = len(times) - 1
    u_val = np.zeros((nseg, rm.N_ALL))
    u_der = np.zeros((nseg, rm.N_ALL))
    knot_t = np.arange(0.0, times[-1] + 0.1 + 1e-9, 0.1)
    for j, name in enumerate(ports):
        col = rm.ALL_INPUT_NAMES.index(name)
        knots = knots_signal(seed + j, len(knot_t), PORT_SCALE[name])
        for k in range(nseg):
            t0, t1 = times[k], times[k + 1]
            v0, v1 = np.interp(t0, knot_t, knots), np.interp(t1, knot_t, knots)
            u_val[k, col] = v0
            u_der[k, col] = (v1 - v0) / (t1 - t0) if foh else 0.0
    if track_y is not None:
        u_val[:, 0] = track_y(times[:-1])
        u_der[:, 0] = (track_y(times[1:]) - track_y(times[:-1])) / np.diff(times) if foh else 0.0
    return u_val, u_der


def assert_matches_reference(res, ref, tol):
    failures = []
    for name in rm.OUTPUT_NAMES:
        a, b = res[name], ref[name]
        scale = np.max(np.abs(b))
        assert scale > 0.0, f"{name} is not excited: the test would not see it"
        e = float(np.max(np.abs(a - b)) / scale)
        if not e <= tol:
            k = int(np.argmax(np.abs(a - b)))
            failures.append(f"{name}: rel err {e:.3e} (step {k}: FMU {a[k]:.15e}, reference {b[k]:.15e})")
    assert not failures, "\n".join(failures)


TIMES = np.arange(0.0, 1.0 + 1e-9, 5e-3)


@pytest.mark.parametrize("foh", [False, True], ids=["zoh", "foh"])
@pytest.mark.parametrize("port", rm.PORT_NAMES)
def test_each_port_matches_reference(instance, port, foh):
    """One port driven (seeded piecewise-linear, knots every 0.1 s), the
    others and the track 0, on Ly6 + Hall-Bush (its parallel inerter gives
    the suspension forces a direct feedthrough): every output equals the
    reference model extended by MODEL.md's port equations to 1e-9 relative."""
    u_val, u_der = port_inputs(TIMES, [port], seed=rm.PORT_NAMES.index(port) + 1, foh=foh)
    res = run_with_ports(instance(), LY6LX2, TIMES, u_val, u_der, foh, rm.OUTPUT_NAMES)
    veh = rm.Vehicle(LY6LX2)
    ref = veh.simulate(TIMES, u_val, u_der if foh else None)
    assert_matches_reference(res, ref, 1e-9)


@pytest.mark.parametrize("foh", [False, True], ids=["zoh", "foh"])
def test_all_ports_with_track_and_fmu_delay_match_reference(instance, foh):
    """Every port at once with an irregular track, the rear track delayed by
    the FMU (the ports are not delayed), default layouts and a shorter
    carbody: the reference to 1e-9 relative."""
    params = {"delayRearInputs": True, "carbodyHalfLength": 5.5}
    y = lambda t: 2e-3 * np.sin(2 * np.pi * 1.3 * t) * np.minimum(t / 0.2, 1.0)  # noqa: E731
    u_val, u_der = port_inputs(TIMES, rm.PORT_NAMES, seed=5, foh=foh, track_y=y)
    res = run_with_ports(instance(), params, TIMES, u_val, u_der, foh, rm.OUTPUT_NAMES)
    veh = rm.Vehicle(params)
    ref = veh.simulate(TIMES, u_val, u_der if foh else None, delay_rear=True)
    assert_matches_reference(res, ref, 1e-9)


def test_port_foh_one_step_equals_many(instance):
    """Ports linear over the step (fmi2SetRealInputDerivatives): one doStep
    of 40 ms equals 8 of 5 ms on the same line, ayRms included (the exact
    integral covers the ports' feedthrough into carbody.ay)."""
    p0 = np.array([1e3, -2e3, 300.0, -500.0, 800.0, 400.0, -1e3, 5e3])
    dp = np.array([2e4, 1e4, -3e3, 2e3, -1e4, 5e3, 3e4, -4e4])
    u0 = np.concatenate([np.zeros(rm.NU), p0])
    du = np.concatenate([np.zeros(rm.NU), dp])
    a, b = instance(), instance()
    for inst in (a, b):
        assert inst.initialize(LY6LX2) == fh.OK
    assert a.set_real(rm.ALL_INPUT_NAMES, u0) == fh.OK
    assert a.set_input_derivatives(rm.ALL_INPUT_NAMES, du) == fh.OK
    assert a.do_step(0.04) == fh.OK
    for k in range(8):
        assert b.set_real(rm.ALL_INPUT_NAMES, u0 + du * (k * 0.005)) == fh.OK
        assert b.set_input_derivatives(rm.ALL_INPUT_NAMES, du) == fh.OK
        assert b.do_step(0.005) == fh.OK
    ya, yb = a.reals(rm.OUTPUT_NAMES), b.reals(rm.OUTPUT_NAMES)
    for n, va, vb in zip(rm.OUTPUT_NAMES, ya, yb):
        assert va == pytest.approx(vb, rel=1e-9, abs=1e-14), n
    assert a.reals(rm.PORT_NAMES) == pytest.approx(p0 + 0.04 * dp, rel=1e-15), \
        "after an FOH step the inputs are the interpolated end values"


# ------------------------------------------------ signs, independently
def steady(instance, params, ports):
    """Outputs after one exact 300 s step with constant ports (steady state)."""
    inst = instance()
    assert inst.initialize(params, inputs=ports) == fh.OK, inst.errors()
    assert inst.do_step(300.0) == fh.OK, inst.errors()
    return dict(zip(rm.OUTPUT_NAMES, inst.reals(rm.OUTPUT_NAMES)))


def creep_and_gravity(o, ws, p):
    """Rail forces on a wheelset in +y: both wheels' creep forces and the
    contact-angle force 2 epsilon N / lwy (y - yt) (straight track, yt = 0)."""
    eps = rm.derived_constants(p)["epsilon"]
    return o[f"{ws}.left.Fy"] + o[f"{ws}.right.Fy"] + 2 * eps * p["N"] / p["lwy"] * o[f"{ws}.y"]


@pytest.mark.parametrize("port, value", [("carbody.force", 3e3), ("carbody.front.force", 3e3),
                                         ("carbody.rear.force", -2e3), ("carbody.moment", 1e4),
                                         ("actuator1.force", 2e3), ("actuator2.torque", 500.0)])
def test_steady_state_balances_forces_and_moments(instance, port, value):
    """Constant port, steady state: the rail balances the external loads
    (actuators are internal: the rail forces sum to 0), the carbody balances
    its suspension forces and moments against the port (lever arms lwx and
    carbodyHalfLength, Newton's third law for the actuators)."""
    p = {**rm.DEFAULTS}
    o = steady(instance, {}, {port: value})
    lwx, lc = p["lwx"], p["carbodyHalfLength"]
    ext_force = {"carbody.force": value, "carbody.front.force": value,
                 "carbody.rear.force": value}.get(port, 0.0)
    ext_moment = {"carbody.moment": value, "carbody.front.force": lc * value,
                  "carbody.rear.force": -lc * value}.get(port, 0.0)
    fa = {"actuator1.force": (value, 0.0)}.get(port, (0.0, 0.0))
    ta = {"actuator2.torque": (0.0, value)}.get(port, (0.0, 0.0))
    s1, s2 = o["wheelset1.suspensionForce"], o["wheelset2.suspensionForce"]
    m1, m2 = o["wheelset1.suspensionMoment"], o["wheelset2.suspensionMoment"]
    size = max(abs(value), abs(value) / lc, 1.0)
    rail = creep_and_gravity(o, "wheelset1", p) + creep_and_gravity(o, "wheelset2", p)
    assert abs(rail + ext_force) < 1e-6 * size, "the rail carries the external lateral load"
    # Carbody: it receives -S_i from the suspensions, -Fa_i and -Ta_i from the actuators.
    body_force = -s1 - s2 - fa[0] - fa[1] + ext_force
    body_moment = -lwx * (s1 + fa[0]) + lwx * (s2 + fa[1]) - m1 - m2 - ta[0] - ta[1] + ext_moment
    assert abs(body_force) < 1e-6 * size
    assert abs(body_moment) < 1e-6 * size * lwx
    for ws, i in (("wheelset1", 0), ("wheelset2", 1)):
        assert abs(o[f"{ws}.suspensionForce"] + fa[i] + creep_and_gravity(o, ws, p)) < 1e-6 * size, ws
    assert abs(o["carbody.ay"]) < 1e-9 and abs(o["carbody.vy"]) < 1e-9


def test_end_forces_are_a_centre_force_and_moment(instance):
    """Equal end forces F, F are a centre force 2F; opposite ones F, -F a
    moment 2 Lc F: the same motion to round-off (lever arm carbodyHalfLength)."""
    lc = 6.0
    params = {"carbodyHalfLength": lc}
    times = np.arange(0.0, 0.5 + 1e-9, 1e-2)
    names = rm.OUTPUT_NAMES
    f = lambda t: 1e3 * np.sin(7 * t)  # noqa: E731

    def run(columns):
        u_val = np.zeros((len(times) - 1, rm.N_ALL))
        for name, factor in columns.items():
            u_val[:, rm.ALL_INPUT_NAMES.index(name)] = factor * f(times[:-1])
        return run_with_ports(instance(), params, times, u_val, None, False, names)

    pairs = [({"carbody.front.force": 1.0, "carbody.rear.force": 1.0}, {"carbody.force": 2.0}),
             ({"carbody.front.force": 1.0, "carbody.rear.force": -1.0}, {"carbody.moment": 2 * lc})]
    for ends, centre in pairs:
        a, b = run(ends), run(centre)
        for n in names:
            scale = max(np.max(np.abs(b[n])), 1e-300)
            # ayRms integrates ay^2 from terms in each end force that cancel
            # (ay feels F - F = 0 directly): more round-off than the motion.
            tol = 1e-9 if n == "carbody.ayRms" else 1e-12
            assert np.max(np.abs(a[n] - b[n])) <= tol * scale, (ends, n)
        assert np.max(np.abs(a["carbody.front.y"])) > 0


def test_end_outputs_are_rigid_body_kinematics(instance):
    """carbody.front/rear.* = yv +- carbodyHalfLength psiv (and rates);
    suspension deflections = yv + s lwx psiv - y_i, s = +1 front, -1 rear."""
    lc = 4.0
    inst = instance()
    assert inst.initialize({"carbodyHalfLength": lc}, inputs={"carbody.moment": 2e4, "actuator1.force": 1e3}) == fh.OK
    assert inst.do_step(0.3) == fh.OK
    o = dict(zip(rm.OUTPUT_NAMES, inst.reals(rm.OUTPUT_NAMES)))
    lwx = rm.DEFAULTS["lwx"]
    assert abs(o["carbody.yaw"]) > 1e-7
    for end, s in (("front", 1), ("rear", -1)):
        assert o[f"carbody.{end}.y"] == pytest.approx(o["carbody.y"] + s * lc * o["carbody.yaw"], rel=1e-12)
        assert o[f"carbody.{end}.vy"] == pytest.approx(o["carbody.vy"] + s * lc * o["carbody.yawRate"], rel=1e-12)
    for i, s in ((1, 1), (2, -1)):
        assert o[f"suspension{i}.deflection"] == pytest.approx(
            o["carbody.y"] + s * lwx * o["carbody.yaw"] - o[f"wheelset{i}.y"], rel=1e-12)
        assert o[f"suspension{i}.deflectionRate"] == pytest.approx(
            o["carbody.vy"] + s * lwx * o["carbody.yawRate"] - o[f"wheelset{i}.vy"], rel=1e-12)


def test_carbody_half_length_is_a_checked_parameter(fmu_file, instance):
    """carbodyHalfLength: default 7 m, at least 1 mm and finite, refused with its name and range."""
    v = fmu_file.vars["carbodyHalfLength"]
    assert v.causality == "parameter" and float(v.start) == 7.0
    for bad in (0.0, -1.0, math.inf):
        inst = instance()
        assert inst.set_real(["carbodyHalfLength"], [bad]) == fh.ERROR
        assert any(fh.mentions_name(m, "carbodyHalfLength") and "0.001 <= value < inf" in m for m in inst.errors()), inst.errors()


def test_ports_are_refused_when_not_finite(instance):
    """A non-finite port value or derivative is refused, naming the port."""
    inst = instance()
    assert inst.initialize() == fh.OK
    assert inst.set_real(["actuator2.torque"], [math.nan]) == fh.ERROR
    assert any(fh.mentions_name(m, "actuator2.torque") for m in inst.errors())
    inst = instance()     # an fmi2Error is sticky: a fresh instance
    assert inst.initialize() == fh.OK
    assert inst.set_input_derivatives(["carbody.moment"], [math.inf]) == fh.ERROR
    assert any(fh.mentions_name(m, "carbody.moment") for m in inst.errors())


def test_serialised_state_keeps_ports_and_their_derivatives(instance):
    """A state serialised with ports and port derivatives set (FOH pending)
    and restored in another instance continues exactly as the original: the
    ports and their slopes are part of the FMU state."""
    p0 = np.array([1e3, -2e3, 300.0, -500.0, 800.0, 400.0, -1e3, 5e3])
    dp = np.array([2e4, 1e4, -3e3, 2e3, -1e4, 5e3, 3e4, -4e4])
    a = instance()
    assert a.initialize({"delayRearInputs": True, **LY6LX2}) == fh.OK
    assert a.set_real(["track1.y"], [1e-3]) == fh.OK
    assert a.do_step(0.01) == fh.OK
    assert a.set_real(rm.PORT_NAMES, p0) == fh.OK
    assert a.set_input_derivatives(rm.PORT_NAMES, dp) == fh.OK
    st, s = a.get_state()
    assert st == fh.OK
    st, data = a.serialize(s)
    assert st == fh.OK
    b = instance()
    assert b.initialize() == fh.OK
    st, s2 = b.deserialize(data)
    assert st == fh.OK, b.errors()
    assert b.set_state(s2) == fh.OK, b.errors()
    b.time = a.time
    assert list(b.reals(rm.PORT_NAMES)) == list(p0)
    for inst in (a, b):
        assert inst.do_step(0.02) == fh.OK, inst.errors()
    assert np.array_equal(a.reals(rm.OUTPUT_NAMES + rm.PORT_NAMES), b.reals(rm.OUTPUT_NAMES + rm.PORT_NAMES))
    assert a.reals(["carbody.ay"])[0] != 0.0
