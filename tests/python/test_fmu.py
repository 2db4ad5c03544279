"""The packaged FMU through fmpy: validation, interface, and Co-Simulation
against the independent reference model (reference_model.py)."""

import math
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.simulation import Input
from fmpy.validation import validate_fmu

import fmu_helpers as fh
import reference_model as rm

R, CANT = 1000.0, math.pi / 30.0
HALL_BUSH = {"longitudinalLayout": 2, "ksx": 8.0e6, "csx": 3.0e4}
CONFIGS = {
    "Ly1Lx1": {},
    "Ly6Lx2": {"lateralLayout": 6, **rm.TABLE3[6], **HALL_BUSH},
    "Ly4Lx1": {"lateralLayout": 4, **rm.TABLE3[4]},
}
CURVE_STOP = 10.0          # curve: 0.5 s straight, 1 s ramp, 6 s hold, 1 s ramp
STEADY_T = 7.4             # end of the hold (front exit ramp starts at 7.5 s)
PARAMETERS = [n for n in rm.DEFAULTS]
CALCULATED = ["f11", "f22", "f23", "epsilon", "Td", "maxRealEigenvalue", "criticalSpeed"]


def rel_err(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def run_fmu(f, params, stop, h, signals=None, foh=False):
    return simulate_fmu(f.unzipdir, model_description=f.md, validate=False,
                        fmi_type="CoSimulation", start_values=dict(params),
                        stop_time=stop, output_interval=h, input=signals,
                        set_input_derivatives=foh, output=rm.OUTPUT_NAMES)


def fmpy_inputs(res_time, sig, foh):
    """The (value, slope) fmpy hands the FMU at the start of every step
    (fmpy.simulation.Input.interpolate, exactly as simulate_fmu calls it)."""
    t = sig["time"]
    table = np.stack([sig[n] for n in rm.INPUT_NAMES])
    vals, ders = [], []
    for tk in res_time[:-1]:
        v, d = Input.interpolate(time=tk, t=t, table=table, discrete=False, after_event=True)
        vals.append(np.array(v, float))
        ders.append(np.array(d, float) if foh else np.zeros(6))
    return np.array(vals), np.array(ders)


def curve_signal(Td, rear="delayed"):
    """Fig. 6 curve sampled at its breakpoints (so that linear interpolation
    reproduces it exactly); rear = 'delayed' (master delay) or 'bogus'."""
    bp = rm.paper_curve_breakpoints()
    t = np.unique(np.concatenate([[0.0, CURVE_STOP], bp, bp + Td]))
    k1, c1 = rm.paper_curve(t)
    cols = {n: np.zeros(len(t)) for n in rm.INPUT_NAMES}
    cols["track1.curvature"], cols["track1.cant"] = k1, c1
    if rear == "delayed":
        cols["track2.curvature"], cols["track2.cant"] = rm.paper_curve(t - Td)
    else:  # ignored by the FMU when delayRearInputs = true
        cols["track2.y"] += 0.01
        cols["track2.curvature"] += 2e-3
        cols["track2.cant"] += 0.05
    return fh.structured_input(t, cols)


def taper(t, t_on=0.3):
    s = np.clip(np.asarray(t) / t_on, 0.0, 1.0)
    return s * s * (3 - 2 * s)


def irregular_signal(V, Td, stop, dt=5e-3, seed=42, rear="delayed"):
    t = np.arange(0.0, stop + dt / 2, dt)
    cols = {n: np.zeros(len(t)) for n in rm.INPUT_NAMES}
    cols["track1.y"] = taper(t) * rm.irregularity(V * t, seed=seed)
    if rear == "delayed":
        cols["track2.y"] = taper(t - Td) * rm.irregularity(V * (t - Td), seed=seed)
    else:
        cols["track2.y"] = 0.02 + 0.0 * t
    return fh.structured_input(t, cols)


def compare_all(res, ref, state_tol, other_tol):
    """Assert every output of the FMU run equals the reference run."""
    assert len(res["time"]) == len(ref["time"])
    assert np.allclose(res["time"], ref["time"], rtol=0, atol=1e-12)
    failures = []
    for name in rm.OUTPUT_NAMES:
        tol = state_tol if name in rm.STATE_OUTPUTS else other_tol
        e = rel_err(res[name], ref[name])
        if not e <= tol:
            k = int(np.argmax(np.abs(res[name] - ref[name])))
            failures.append(f"{name}: rel err {e:.3e} > {tol:g} (worst at t={res['time'][k]:.4f}: "
                            f"FMU {res[name][k]:.12e} vs reference {ref[name][k]:.12e})")
    assert not failures, "\n".join(failures)


# ------------------------------------------------------------- the package
def test_fmu_file_exists():
    """The packaged FMU is where the build puts it (or RAILSIM_FMU)."""
    from conftest import missing_fmu_message
    path = fh.fmu_path()
    assert path.is_file(), missing_fmu_message(path)


def test_fmpy_validate_reports_no_problem(fmu_file):
    """fmpy.validate_fmu: schema, names, ModelStructure, start values, units."""
    problems = validate_fmu(str(fmu_file.path))
    assert problems == []


def test_cli_validate_reports_no_problem(fmu_file):
    """`python -m fmpy validate` exits 0 and says so."""
    p = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu_file.path)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "No problems found" in p.stdout


def test_archive_layout(fmu_file):
    """modelDescription.xml, binaries/linux64/TwoAxleRailVehicle.so (no lib
    prefix) and documentation/index.html are in the archive."""
    import zipfile
    names = set(zipfile.ZipFile(fmu_file.path).namelist())
    assert "modelDescription.xml" in names
    assert "binaries/linux64/TwoAxleRailVehicle.so" in names
    assert "documentation/index.html" in names


def test_documentation_lists_every_variable_and_cites_the_paper(fmu_file):
    """documentation/index.html names every variable and cites the paper."""
    import zipfile
    html = zipfile.ZipFile(fmu_file.path).read("documentation/index.html").decode("utf-8")
    missing = [v.name for v in fmu_file.md.modelVariables if v.name not in html]
    assert not missing, missing
    assert "Inerter-Based Suspension" in html


# ------------------------------------------------------------- the interface
def test_identity_and_capabilities(fmu_file):
    """Names, FMI version, both interfaces, capability flags and DefaultExperiment."""
    md = fmu_file.md
    assert md.fmiVersion == "2.0"
    assert md.modelName == "TwoAxleRailVehicle"
    assert md.guid
    cs = md.coSimulation
    assert cs is not None and md.modelExchange.modelIdentifier == cs.modelIdentifier
    assert cs.modelIdentifier == "TwoAxleRailVehicle"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canInterpolateInputs
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert md.defaultExperiment is not None
    assert float(md.defaultExperiment.stepSize) == pytest.approx(0.001)


def test_inputs_parameters_outputs_are_exactly_the_specified_ones(fmu_file):
    """Every specified variable exists with its causality, variability and
    type; no unexpected inputs or outputs."""
    v = fmu_file.vars
    ins = {n for n, x in v.items() if x.causality == "input"}
    outs = {n for n, x in v.items() if x.causality == "output"}
    assert ins == set(rm.ALL_INPUT_NAMES)
    assert outs == set(rm.OUTPUT_NAMES)
    for n in rm.ALL_INPUT_NAMES:
        assert v[n].type == "Real" and v[n].variability == "continuous"
        assert float(v[n].start) == 0.0
    for n in rm.OUTPUT_NAMES:
        assert v[n].type == "Real" and v[n].variability == "continuous", n
    for n in PARAMETERS:
        assert n in v, n
        assert v[n].causality == "parameter" and v[n].variability == "fixed", n
    for n in CALCULATED:
        assert n in v, n
        assert v[n].causality == "calculatedParameter", n
    assert v["lateralLayout"].type == "Integer"
    assert v["longitudinalLayout"].type == "Integer"
    assert v["delayRearInputs"].type == "Boolean"


def test_parameter_start_values_are_table1_defaults(fmu_file):
    """Start values are the paper's Table 1, rigid series elements 1e30 (the
    FMU's finite rigid; the reference model's INF) and bsyp = 0, layouts
    Ly1/Lx1, delayRearInputs false."""
    v = fmu_file.vars
    for n, expect in rm.DEFAULTS.items():
        s = v[n].start
        assert s is not None, n
        if v[n].type == "Boolean":
            assert s.strip().lower() in ("false", "0"), n
        elif v[n].type == "Integer":
            assert int(s) == expect, n
        elif math.isinf(expect):
            assert float(s) == 1e30, (n, s)
        else:
            assert float(s) == pytest.approx(expect, rel=1e-12), (n, s)
    for n in ("ksy", "bsy", "ksx"):
        assert float(v[n].start) == float(v[n].max) == 1e30, n


def test_every_variable_has_description_and_defined_unit(fmu_file):
    """Every variable is described; Real units are defined in UnitDefinitions
    with the right SI base-unit exponents; V displays in km/h."""
    md = fmu_file.md
    units = {u.name: u for u in md.unitDefinitions}
    problems = []
    for var in md.modelVariables:
        if not (var.description and var.description.strip()):
            problems.append(f"{var.name}: no description")
        unit = var.unit or (var.declaredType.unit if var.declaredType is not None else None)
        if var.type == "Real":
            if not unit:
                problems.append(f"{var.name}: no unit (a dimensionless quantity has the SI unit '1')")
            elif unit not in units or units[unit].baseUnit is None:
                problems.append(f"{var.name}: unit {unit} not in UnitDefinitions with a BaseUnit")

    def exps(name):
        var = fmu_file.vars[name]
        u = units[var.unit or var.declaredType.unit]
        b = u.baseUnit
        return (b.kg, b.m, b.s), b.rad, b.factor

    expect = {
        "track1.y": (0, 1, 0), "track1.curvature": (0, -1, 0), "V": (0, 1, -1),
        "mw": (1, 0, 0), "Iw": (1, 2, 0), "Ky": (1, 0, -2), "csy": (1, 0, -1),
        "bsyp": (1, 0, 0), "wheelset1.left.Fx": (1, 1, -2), "Tgamma": (1, 1, -2),
        "wheelset1.suspensionForce": (1, 1, -2), "wheelset1.suspensionMoment": (1, 2, -2),
        "carbody.ay": (0, 1, -2), "carbody.ayRms": (0, 1, -2), "E": (1, -1, -2),
        "wheelset1.vy": (0, 1, -1), "Td": (0, 0, 1), "criticalSpeed": (0, 1, -1),
        "maxRealEigenvalue": (0, 0, -1), "lwx": (0, 1, 0), "N": (1, 1, -2),
        "actuator1.force": (1, 1, -2), "actuator2.torque": (1, 2, -2), "carbody.moment": (1, 2, -2),
        "carbody.front.force": (1, 1, -2), "carbodyHalfLength": (0, 1, 0),
        "suspension1.deflection": (0, 1, 0), "suspension2.deflectionRate": (0, 1, -1),
        "carbody.rear.y": (0, 1, 0), "carbody.front.vy": (0, 1, -1),
    }
    for name, e in expect.items():
        got, _, factor = exps(name)
        assert got == e, f"{name}: base unit (kg, m, s) {got}, expected {e}"
        assert factor == pytest.approx(1.0), name
    assert exps("track1.cant")[1] == 1, "cant should be in rad"
    v = fmu_file.vars["V"]
    display = v.displayUnit or (v.declaredType.displayUnit if v.declaredType is not None else None)
    assert display is not None and "km" in display.lower()
    du = {d.name: d for d in units[v.unit or v.declaredType.unit].displayUnits}
    assert du[display].factor == pytest.approx(3.6)
    assert not problems, "\n".join(problems)


def _reference_dependencies():
    """Direct input dependencies of every output, union over all 12 layouts
    (with non-trivial element values), from the reference model."""
    rng = np.random.default_rng(0)
    deps = {n: set() for n in rm.OUTPUT_NAMES}
    scales = np.array([1e-3, 1e-3, 0.05, 1e-3, 1e-3, 0.05] + [1e3] * rm.NP)
    for ly in range(1, 7):
        for lxd in ({}, HALL_BUSH):
            p = {**rm.TABLE3[ly], **lxd, "lateralLayout": ly}
            veh = rm.Vehicle(p)
            x = rng.normal(size=veh.n) * 1e-3
            u = rng.normal(size=rm.N_ALL) * scales
            base = veh.outputs(x, u)
            for j in range(rm.N_ALL):
                du = np.zeros(rm.N_ALL)
                du[j] = scales[j]
                pert = veh.outputs(x, u + du)
                for n in rm.OUTPUT_NAMES:
                    if abs(pert[n] - base[n]) > 1e-10 * (abs(pert[n]) + abs(base[n])):
                        deps[n].add(rm.ALL_INPUT_NAMES[j])
    return deps


def test_model_structure_lists_real_output_dependencies(fmu_file):
    """Every output is in ModelStructure/Outputs with exactly the inputs it
    depends on directly (creepages: their own wheelset's track), and the
    continuous states of Model Exchange it reads (a body's motion: its own)."""
    listed = {u.variable.name: u for u in fmu_file.md.outputs}
    assert set(listed) == set(rm.OUTPUT_NAMES)
    ref = _reference_dependencies()
    wrong = []
    for n in rm.OUTPUT_NAMES:
        d = listed[n].dependencies
        assert d is not None, f"{n}: no dependencies attribute (means 'all')"
        got = {x.name for x in d if x.causality == "input"}
        others = {x.name for x in d if x.causality != "input"}
        if got != ref[n]:
            wrong.append(f"{n}: listed {sorted(got)}, real {sorted(ref[n])}")
        states = {x.name for x in d if x.name.startswith("state.")}
        assert not others - states, (n, others)
    assert not wrong, "\n".join(wrong)
    own = {"wheelset1.y": {"state.y1"}, "carbody.yawRate": {"state.dpsiv"}, "carbody.ayRms": {"state.ayIntegral"}}
    for n, expected in own.items():
        assert {x.name for x in listed[n].dependencies} == expected, n


# ------------------------------------------------ calculated parameters
@pytest.mark.parametrize("params", [
    {}, {"V": 20.0, "Kx": 2e6, "creepFactor": 1.0}, {"V": 45.0, "lambda": 0.25, "Ac": 40.0},
    {"lateralLayout": 6, **rm.TABLE3[6], **HALL_BUSH},
])
def test_calculated_parameters_match_reference(instance, params):
    """f11, f22, f23, epsilon, Td and the largest real eigenvalue agree with
    the reference model."""
    inst = instance()
    assert inst.initialize(params) in (fh.OK, fh.WARNING)
    got = dict(zip(CALCULATED, inst.reals(CALCULATED)))
    veh = rm.Vehicle(params)
    d = veh.d
    for n in ("f11", "f22", "f23", "epsilon", "Td"):
        assert got[n] == pytest.approx(d[n], rel=1e-12), n
    assert got["maxRealEigenvalue"] == pytest.approx(veh.max_real_eigenvalue(), rel=1e-7, abs=1e-10)


@pytest.mark.parametrize("params", [{}, {"Kx": 2e6}, HALL_BUSH])
def test_critical_speed_matches_reference(instance, params):
    """criticalSpeed is the lowest V where the largest real eigenvalue
    crosses zero (51.07 m/s for the default vehicle)."""
    inst = instance()
    assert inst.initialize(params) == fh.OK
    (vc,) = inst.reals(["criticalSpeed"])
    ref = rm.critical_speed(params)
    assert vc == pytest.approx(ref, rel=1e-4)


def test_critical_speed_of_low_speed_instability(instance):
    """Half creep destabilises the default vehicle at a few m/s: the FMU's
    criticalSpeed must be that first crossing, not a later one."""
    params = {"creepFactor": 0.5}
    inst = instance()
    inst.initialize(params)
    (vc,) = inst.reals(["criticalSpeed"])
    assert rm.Vehicle(params, V=vc * 0.999).max_real_eigenvalue() < 0
    assert rm.Vehicle(params, V=vc * 1.001).max_real_eigenvalue() > 0
    assert vc == pytest.approx(rm.critical_speed(params), rel=1e-4)


# ------------------------------------------------------ curve (paper Fig. 6)
@pytest.fixture(scope="module")
def curve_runs(fmu_file):
    cache = {}

    def get(Kx, mode):
        key = (Kx, mode)
        if key not in cache:
            params = {"Kx": Kx}
            veh = rm.Vehicle(params)
            if mode == "master":
                sig = curve_signal(veh.d["Td"], "delayed")
            else:
                params["delayRearInputs"] = True
                sig = curve_signal(veh.d["Td"], "bogus")
            res = run_fmu(fmu_file, params, CURVE_STOP, 1e-3, sig)
            vals, _ = fmpy_inputs(res["time"], sig, foh=False)
            ref = veh.simulate(res["time"], vals, None, delay_rear=(mode == "fmu"))
            cache[key] = (res, ref, veh)
        return cache[key]

    return get


@pytest.mark.parametrize("Kx", [1e6, 2e6])
def test_curve_with_master_delay_matches_reference(curve_runs, Kx):
    """Fig. 6 curve, rear inputs delayed by the master, ZOH steps of 1 ms:
    every output equals the exact reference (states 1e-8, others 1e-7)."""
    res, ref, _ = curve_runs(Kx, "master")
    compare_all(res, ref, 1e-8, 1e-7)


def test_curve_with_fmu_delay_matches_reference(curve_runs):
    """delayRearInputs = true: the FMU forms the rear inputs from track1
    delayed by Td (exactly, splitting steps at delayed breakpoints) and
    ignores track2.*, which carries bogus values here."""
    res, ref, _ = curve_runs(1e6, "fmu")
    compare_all(res, ref, 1e-8, 1e-7)


def test_fmu_delay_and_master_delay_agree(curve_runs):
    """Both ways of delaying the rear inputs describe the same vehicle: they
    differ only by the ZOH sampling of the delayed ramps (O(h) = 1 ms shift
    of a 1 s ramp: < 1e-4 on positions, < 1e-2 on rates and on Tgamma,
    which contains the yaw rate)."""
    a, _, _ = curve_runs(1e6, "master")
    b, _, _ = curve_runs(1e6, "fmu")
    for n in rm.STATE_OUTPUTS + ["Tgamma"]:
        tol = 1e-4 if n.endswith((".y", ".yaw")) else 1e-2
        assert rel_err(b[n], a[n]) < tol, n


@pytest.mark.parametrize("Kx, paper", [(1e6, 3.2), (2e6, 13.0)])
def test_curve_steady_tgamma_is_papers(curve_runs, Kx, paper):
    """Steady part of the curve: mean Tgamma 3.2 N (Kx 1e6) and 13 N (2e6)
    as in the paper, equal to the solved equilibrium, left = right wheel."""
    res, _, veh = curve_runs(Kx, "master")
    k = int(np.argmin(np.abs(res["time"] - STEADY_T)))
    tg = res["Tgamma"][k]
    assert tg == pytest.approx(paper, rel=0.10)
    u = np.array([0, 1 / R, CANT, 0, 1 / R, CANT])
    eq = veh.outputs(veh.equilibrium(u), u)
    assert tg == pytest.approx(eq["Tgamma"], rel=2e-3)
    for ws in ("wheelset1", "wheelset2"):
        assert res[f"{ws}.left.Tgamma"][k] == pytest.approx(res[f"{ws}.right.Tgamma"][k], rel=1e-9)
    mean4 = np.mean([res[f"{w}.Tgamma"][k] for w in rm.WHEELS])
    assert tg == pytest.approx(mean4, rel=1e-12)
    if Kx == 2e6:
        res1, _, _ = curve_runs(1e6, "master")
        assert 1 - res1["Tgamma"][k] / tg == pytest.approx(0.75, abs=0.03)


def test_curve_outputs_balance_forces_in_steady_state(curve_runs):
    """Sign conventions of the FMU's force outputs: in the steady curve each
    wheelset's suspension force, creep forces, gravitational stiffness and
    centrifugal/cant load sum to zero, and so do the yaw moments."""
    res, _, veh = curve_runs(1e6, "master")
    k = int(np.argmin(np.abs(res["time"] - STEADY_T)))
    p, d = veh.p, veh.d
    load = p["mw"] * (p["V"] ** 2 / R - p["g"] * CANT)
    for ws in ("wheelset1", "wheelset2"):
        lateral = (res[f"{ws}.suspensionForce"][k] + res[f"{ws}.left.Fy"][k]
                   + res[f"{ws}.right.Fy"][k]
                   + 2 * d["epsilon"] * p["N"] / p["lwy"] * res[f"{ws}.y"][k] + load)
        assert abs(lateral) < 1e-3 * abs(p["mw"] * p["g"] * CANT), ws
        yaw = (res[f"{ws}.suspensionMoment"][k]
               - p["lwy"] * (res[f"{ws}.left.Fx"][k] - res[f"{ws}.right.Fx"][k]))
        assert abs(yaw) < 1e-3 * abs(res[f"{ws}.suspensionMoment"][k]), ws
    body = res["wheelset1.suspensionForce"][k] + res["wheelset2.suspensionForce"][k]
    assert body == pytest.approx(p["mv"] * (p["V"] ** 2 / R - p["g"] * CANT), rel=1e-3)


def test_curve_carbody_ay_rms_is_running_rms(curve_runs):
    """carbody.ayRms = sqrt((1/t) integral ay^2): 0 at t = 0, equal to the
    reference's exact integral, and consistent with the sampled ay."""
    res, ref, _ = curve_runs(1e6, "master")
    assert res["carbody.ayRms"][0] == 0.0
    t, ay = res["time"], res["carbody.ay"]
    trap = math.sqrt(np.trapezoid(ay ** 2, t) / t[-1])
    assert res["carbody.ayRms"][-1] == pytest.approx(trap, rel=2e-2)
    assert res["carbody.ayRms"][-1] == pytest.approx(ref["carbody.ayRms"][-1], rel=1e-7)


# ------------------------------------------- straight irregular track (FOH)
@pytest.fixture(scope="module")
def irregular_runs(fmu_file):
    cache = {}

    def get(config, h, mode="master"):
        key = (config, h, mode)
        if key not in cache:
            params = dict(CONFIGS[config])
            veh = rm.Vehicle(params)
            stop = 2.0
            if mode == "master":
                sig = irregular_signal(veh.p["V"], veh.d["Td"], stop)
            else:
                params["delayRearInputs"] = True
                sig = irregular_signal(veh.p["V"], veh.d["Td"], stop, rear="bogus")
            res = run_fmu(fmu_file, params, stop, h, sig, foh=True)
            vals, ders = fmpy_inputs(res["time"], sig, foh=True)
            ref = veh.simulate(res["time"], vals, ders, delay_rear=(mode == "fmu"))
            cache[key] = (res, ref)
        return cache[key]

    return get


@pytest.mark.parametrize("config", ["Ly1Lx1", "Ly6Lx2"])
@pytest.mark.parametrize("h", [1e-3, 2.5e-3])
def test_irregular_track_foh_states_match_reference(irregular_runs, config, h):
    """Straight irregular track, fmpy with set_input_derivatives=True (FOH):
    the states equal the reference's exact FOH stepping to 1e-8 relative."""
    res, ref = irregular_runs(config, h)
    failures = []
    for n in rm.STATE_OUTPUTS:
        e = rel_err(res[n], ref[n])
        if not e <= 1e-8:
            failures.append(f"{n}: {e:.3e}")
    assert not failures, failures
    assert np.max(np.abs(res["wheelset1.y"])) > 1e-4    # the track did excite it


@pytest.mark.parametrize("config", ["Ly1Lx1", "Ly6Lx2"])
def test_irregular_track_foh_outputs_use_extrapolated_input(irregular_runs, config):
    """With FOH, outputs at the end of a step use the input extrapolated to
    that time (u + du h): creepages, forces, Tgamma, ay, RMS all match."""
    res, ref = irregular_runs(config, 2.5e-3)
    compare_all(res, ref, 1e-8, 1e-7)


def test_irregular_track_foh_with_fmu_delay(irregular_runs):
    """FOH inputs with delayRearInputs = true: the delayed piecewise-linear
    front input drives the rear wheelset exactly; track2 is ignored."""
    res, ref = irregular_runs("Ly4Lx1", 1e-3, "fmu")
    compare_all(res, ref, 1e-8, 1e-7)


def test_irregular_track_results_do_not_depend_on_step_much(irregular_runs):
    """Sanity: the two communication steps describe the same response (they
    differ only by fmpy's input sampling), so the FMU has no step-size bug."""
    a, _ = irregular_runs("Ly1Lx1", 1e-3)
    b, _ = irregular_runs("Ly1Lx1", 2.5e-3)
    ta = np.round(a["time"] / 5e-3)
    tb = np.round(b["time"] / 5e-3)
    ia = np.flatnonzero(np.isclose(a["time"], ta * 5e-3, atol=1e-9))
    ib = np.flatnonzero(np.isclose(b["time"], tb * 5e-3, atol=1e-9))
    common = np.intersect1d(ta[ia], tb[ib])
    sa = ia[np.searchsorted(ta[ia], common)]
    sb = ib[np.searchsorted(tb[ib], common)]
    assert len(common) > 300
    assert rel_err(a["wheelset1.y"][sa], b["wheelset1.y"][sb]) < 1e-2


# ------------------------------------------------------ exactness of doStep
def test_zoh_one_step_equals_many_steps(instance):
    """Held inputs: one doStep of 50 ms equals 50 steps of 1 ms (exact ZOH)."""
    inputs = {"track1.y": 2e-3, "track1.curvature": 1e-3, "track1.cant": 0.05,
              "track2.y": -1e-3, "track2.curvature": 5e-4, "track2.cant": 0.02}
    params = {"lateralLayout": 6, **rm.TABLE3[6], **HALL_BUSH}
    a, b = instance(), instance()
    for inst in (a, b):
        assert inst.initialize(params, inputs=inputs) == fh.OK
    assert a.do_step(0.05) == fh.OK
    for _ in range(50):
        assert b.do_step(0.001) == fh.OK
    names = rm.OUTPUT_NAMES
    ya, yb = a.reals(names), b.reals(names)
    for n, va, vb in zip(names, ya, yb):
        assert va == pytest.approx(vb, rel=1e-9, abs=1e-14), n
    veh = rm.Vehicle(params)
    u = np.array([inputs[n] for n in rm.INPUT_NAMES])
    x, integ = veh.step(veh.zero_state(), 0.05, u)
    ref = veh.outputs(x, u, math.sqrt(integ / 0.05))
    for n, va in zip(names, ya):
        assert va == pytest.approx(ref[n], rel=1e-8, abs=1e-14), n


def test_foh_one_step_equals_many_steps(instance):
    """Linear inputs (fmi2SetRealInputDerivatives): one doStep of 40 ms equals
    8 steps of 5 ms with the input re-set on the same line (exact FOH)."""
    u0 = np.array([1e-3, 2e-4, 0.01, -1e-3, 1e-4, 0.02])
    du = np.array([5e-3, 1e-3, 0.05, -2e-3, 2e-3, 0.03])
    a, b = instance(), instance()
    for inst in (a, b):
        assert inst.initialize({"lateralLayout": 4, **rm.TABLE3[4]}) == fh.OK
    assert a.set_real(rm.INPUT_NAMES, u0) == fh.OK
    assert a.set_input_derivatives(rm.INPUT_NAMES, du) == fh.OK
    assert a.do_step(0.04) == fh.OK
    for k in range(8):
        assert b.set_real(rm.INPUT_NAMES, u0 + du * (k * 0.005)) == fh.OK
        assert b.set_input_derivatives(rm.INPUT_NAMES, du) == fh.OK
        assert b.do_step(0.005) == fh.OK
    ya, yb = a.reals(rm.OUTPUT_NAMES), b.reals(rm.OUTPUT_NAMES)
    for n, va, vb in zip(rm.OUTPUT_NAMES, ya, yb):
        assert va == pytest.approx(vb, rel=1e-9, abs=1e-14), n
    veh = rm.Vehicle({"lateralLayout": 4, **rm.TABLE3[4]})
    x, integ = veh.step(veh.zero_state(), 0.04, u0, du)
    ref = veh.outputs(x, u0 + du * 0.04, math.sqrt(integ / 0.04))
    for n, va in zip(rm.OUTPUT_NAMES, ya):
        assert va == pytest.approx(ref[n], rel=1e-8, abs=1e-14), n


def test_outputs_at_rest_are_zero(instance):
    """At rest on straight track every output is zero after initialisation."""
    inst = instance()
    assert inst.initialize() == fh.OK
    vals = inst.reals(rm.OUTPUT_NAMES)
    assert np.all(vals == 0.0), dict(zip(rm.OUTPUT_NAMES, vals))
