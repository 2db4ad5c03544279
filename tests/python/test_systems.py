"""The shipped systems (systems/*/SystemStructure.ssd, packaged to target/ssp/) and the
skyhook loop's convergence to the exact continuous closed loop.

Convergence: without actuator lag the skyhook loop is linear. A first-order lag (the test
FMU) rises to 1 mm and is the track under both wheelsets; the vehicle's carbody end
velocities go to the SkyhookController, whose forces go back to the vehicle's actuators.
The exact continuous closed loop is the reference model's state space with the skyhook law
F_i = c_sky (vy_v + x_i yawRate_v), x_1 = +lwx, x_2 = -lwx, fed into actuator1/2.force,
augmented by the lag's ODE T dy/dt = K u - y, solved with the matrix exponential.
A fixed-step master holds each exchanged signal over a step, so its error is first order in
the step: halving the step halves the error, under Jacobi and Gauss-Seidel alike.
"""

import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

import reference_model as rm
from ssp_helpers import railsim_system, ssd_document

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target/fmu"
SSP_DIR = ROOT / "target/ssp"
RAILSIM = Path(os.environ.get("RAILSIM_BIN", ROOT / "target/debug/railsim"))

C_SKY, LAG_T, LAG_U = 2.0e5, 0.2, 1.0e-3
STOP = 2.0


def require(*files: Path):
    for f in files:
        if not f.is_file():
            pytest.fail(f"{f} does not exist (scripts/build-fmu, scripts/build-ssp and cargo build -p railsim build it)", pytrace=False)


def parameters(ps):
    body = "".join(f'<ssv:Parameter name="{n}"><ssv:{t} value="{v}"/></ssv:Parameter>' for n, t, v in ps)
    return ('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p">'
            f'<ssv:Parameters>{body}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>')


def component(name, source, connectors, ps):
    cs = "".join(f'<ssd:Connector name="{c}" kind="{k}"><ssc:Real/></ssd:Connector>' for c, k in connectors)
    return f'<ssd:Component name="{name}" source="resources/{source}"><ssd:Connectors>{cs}</ssd:Connectors>{parameters(ps)}</ssd:Component>'


def skyhook_loop_ssd() -> str:
    elements = [
        component("lag", "FirstOrderLag.fmu", [("y", "output")], [("u", "Real", LAG_U), ("T", "Real", LAG_T), ("y0", "Real", 0)]),
        component("vehicle", "TwoAxleRailVehicle.fmu",
                  [("track1.y", "input"), ("track2.y", "input"), ("actuator1.force", "input"), ("actuator2.force", "input"),
                   ("carbody.front.vy", "output"), ("carbody.rear.vy", "output"), ("carbody.y", "output"), ("carbody.yaw", "output")],
                  [("V", "Real", 31), ("delayRearInputs", "Boolean", "false")]),
        component("skyhook", "SkyhookController.fmu",
                  [("carbody.front.vy", "input"), ("carbody.rear.vy", "input"), ("actuator1.force", "output"), ("actuator2.force", "output")],
                  [("c_sky", "Real", C_SKY), ("tau", "Real", 0)]),
    ]
    links = [("lag", "y", "vehicle", "track1.y"), ("lag", "y", "vehicle", "track2.y"),
             ("vehicle", "carbody.front.vy", "skyhook", "carbody.front.vy"), ("vehicle", "carbody.rear.vy", "skyhook", "carbody.rear.vy"),
             ("skyhook", "actuator1.force", "vehicle", "actuator1.force"), ("skyhook", "actuator2.force", "vehicle", "actuator2.force")]
    return ssd_document("SkyhookLoop", elements, links, STOP)


@pytest.fixture(scope="module")
def loop_ssp(tmp_path_factory) -> Path:
    fmus = [FMU_DIR / f for f in ("FirstOrderLag.fmu", "TwoAxleRailVehicle.fmu", "SkyhookController.fmu")]
    require(RAILSIM, *fmus)
    path = tmp_path_factory.mktemp("loop") / "SkyhookLoop.ssp"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", skyhook_loop_ssd())
        for f in fmus:
            z.write(f, f"resources/{f.name}")
    return path


def continuous_closed_loop(times, c_sky):
    """carbody.y and carbody.yaw of the exact continuous loop (vehicle + skyhook + lag)."""
    veh = rm.Vehicle(V=31.0)
    n, lwx = veh.n, veh.p["lwx"]
    vy, yaw_rate = rm.NQ + rm.YV, rm.NQ + rm.PV
    act1, act2 = rm.ALL_INPUT_NAMES.index("actuator1.force"), rm.ALL_INPUT_NAMES.index("actuator2.force")
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = veh.A
    for col, x in ((act1, lwx), (act2, -lwx)):
        gain = np.zeros(n)
        gain[vy], gain[yaw_rate] = c_sky, c_sky * x
        a[:n, :n] += np.outer(veh.Ball[:, col], gain)
    for name in ("track1.y", "track2.y"):
        a[:n, n] += veh.Ball[:, rm.ALL_INPUT_NAMES.index(name)]
    a[n, n] = -1.0 / LAG_T
    # the lag's constant input as a state-free forcing: the equilibrium shift
    forcing = np.zeros(n + 1)
    forcing[n] = LAG_U / LAG_T
    x_eq = -np.linalg.solve(a, forcing)   # a x_eq + forcing = 0
    states = [x_eq + scipy.linalg.expm(a * t) @ (-x_eq) for t in times]
    return np.array([s[rm.YV] for s in states]), np.array([s[rm.PV] for s in states])


def test_continuous_closed_loop_has_the_lag_and_skyhook_in_it():
    """The oracle itself: the track settles at 1 mm and carries the carbody with it; the
    skyhook damping changes the response (so the test below can tell a missing loop)."""
    t = np.linspace(0.0, 20.0, 201)
    y, _ = continuous_closed_loop(t, C_SKY)
    y_open, _ = continuous_closed_loop(t, 0.0)
    assert abs(y[-1] - LAG_U) < 1e-5 and abs(y_open[-1] - LAG_U) < 1e-5
    assert np.max(np.abs(y - y_open)) > 0.05 * LAG_U


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_skyhook_loop_converges_first_order_to_the_continuous_loop(loop_ssp, tmp_path, algorithm):
    grid = np.arange(0.0, STOP + 1e-12, 1.0 / 16)   # points common to every step below
    ref_y, _ = continuous_closed_loop(grid, C_SKY)
    open_y, _ = continuous_closed_loop(grid, 0.0)
    errors = []
    for k, step in enumerate((2.0 ** -6, 2.0 ** -7, 2.0 ** -8)):
        header, rows = railsim_system(RAILSIM, loop_ssp, tmp_path / f"h{k}", "--algorithm", algorithm, "--step", repr(step))
        times = rows[:, 0]
        idx = np.searchsorted(times, grid)
        np.testing.assert_allclose(times[idx], grid, atol=1e-12)
        y = rows[idx, header.index("vehicle.carbody.y")]
        errors.append(np.max(np.abs(y - ref_y)) / np.max(np.abs(ref_y)))
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    print(f"{algorithm}: relative errors {errors}, ratios {ratios}")
    for r in ratios:
        assert 1.7 < r < 2.3, (errors, ratios)
    # converging to the closed loop, not to the open one: the error is far below the
    # skyhook's own effect
    assert errors[-1] * np.max(np.abs(ref_y)) < 0.05 * np.max(np.abs(ref_y - open_y))


# ------------------------------------------------------------------ the shipped systems

import json
import subprocess
import xml.etree.ElementTree as ET

from ssp_helpers import compare, fmpy_parameter_set, simulate_ssp_from_initial_outputs

SSD_NS = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSC_NS = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
SHIPPED = ["ActiveSkyhook", "ThreeCarTrain"]


def shipped(name: str) -> Path:
    """target/ssp/<name>.ssp. Both systems need TrackLine.fmu (its own crate and branch):
    until it is built they are skipped, saying so, rather than failed."""
    if not (FMU_DIR / "TrackLine.fmu").is_file():
        pytest.skip(f"{FMU_DIR / 'TrackLine.fmu'} is not built, so scripts/build-ssp skips {name}.ssp")
    path = SSP_DIR / f"{name}.ssp"
    require(path)
    return path


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_system_is_its_source_with_its_fmus_and_omsimulator_annotation(name):
    """target/ssp/<name>.ssp holds systems/<name>/SystemStructure.ssd as it is, every FMU
    the SSD names, and the root ssd:System carries OMSimulator's FixedStepMaster
    annotation after ssd:Connections (OMSimulator runs the .ssp only then)."""
    source = (ROOT / "systems" / name / "SystemStructure.ssd").read_bytes()
    with zipfile.ZipFile(shipped(name)) as z:
        assert z.read("SystemStructure.ssd") == source
        root = ET.fromstring(source)
        system = root.find(f"{SSD_NS}System")
        sources = {c.get("source") for c in system.iter(f"{SSD_NS}Component")}
        assert sources <= set(z.namelist()), sources - set(z.namelist())
        for s in sources:
            assert z.read(s) == (FMU_DIR / Path(s).name).read_bytes(), s
    tags = [child.tag for child in system]
    assert tags.index(f"{SSD_NS}Annotations") > tags.index(f"{SSD_NS}Connections")
    (oms,) = [a for a in system.find(f"{SSD_NS}Annotations") if a.get("type") == "org.openmodelica"]
    masters = [e for e in oms.iter() if e.tag.endswith("}FixedStepMaster")]
    assert len(masters) == 1 and float(masters[0].get("stepSize")) == 1e-3


def test_active_skyhook_railsim_jacobi_equals_fmpy_ssp(tmp_path):
    """The acceptance comparison on ActiveSkyhook.ssp over 1 s at its 1 ms step, with the
    skyhook acting (forces well away from 0), to 1e-12 relative."""
    ssp = shipped("ActiveSkyhook")
    step, stop = 1e-3, 1.0
    header, ours = railsim_system(RAILSIM, ssp, tmp_path / "out", "--algorithm", "jacobi", "--stop", repr(stop))
    theirs = simulate_ssp_from_initial_outputs(ssp, stop_time=stop, step_size=step, parameter_set=fmpy_parameter_set(ssp))
    compare(header, ours, theirs, step)
    force = ours[:, header.index("skyhook.actuator1.force")]
    assert np.max(np.abs(force)) > 10.0   # newtons: the loop is closed and active


def bind_root(ssp: Path, bindings: dict, out: Path) -> Path:
    """A copy of `ssp` whose root system binds `bindings` (they override the components')."""
    from xml.sax.saxutils import quoteattr
    typed = lambda v: f'<ssv:String value={quoteattr(v)}/>' if isinstance(v, str) else f'<ssv:Real value="{v!r}"/>'
    body = "".join(f'<ssv:Parameter name="{n}">{typed(v)}</ssv:Parameter>' for n, v in bindings.items())
    block = ('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="test">'
             f'<ssv:Parameters>{body}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>')
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.namelist():
            data = src.read(item)
            if item == "SystemStructure.ssd":
                data = data.decode().replace("<ssd:Elements>", block + "<ssd:Elements>", 1).encode()
            dst.writestr(item, data)
    return out


def standalone_car(tmp_path: Path, offset: float, stop: float):
    """`railsim run` of the vehicle on track110 from 37 m at 31 m/s, `offset` m behind the
    train's head (TrackLine's own form, start + V t - offset), inputs held over each 1 ms
    step (as the fixed-step master holds them), the rear wheelset 2 lwx behind."""
    start = 37.0
    scenario = {"name": "car", "speed": 31, "offset": offset, "step": 0.001, "stop": {"time": stop},
                "track": {"type": "straight", "standin": "track110", "start": start},
                "rearDelay": "harness", "inputDerivatives": False}
    tmp_path.mkdir(parents=True, exist_ok=True)
    path = tmp_path / "car.json"
    path.write_text(json.dumps(scenario))
    out = tmp_path / "run"
    r = subprocess.run([str(RAILSIM), "run", "--no-plots", "--fmu", str(FMU_DIR / "TwoAxleRailVehicle.fmu"), "--out", str(out), str(path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    with open(out / "car.csv") as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(out / "car.csv", delimiter=",", skiprows=1, ndmin=2)


UNCOUPLED = {f"coupler{c}.{p}": 0.0 for c in ("12", "23") for p in ("stiffness", "damping")}


def train_against_standalone_runs(tmp_path, ssp, algorithm, stop=3.0):
    """Car k's outputs in the train and in a standalone run 14 (k - 1) m behind the head, for
    each car: (name, in the train, standalone) for every output both record."""
    header, train = railsim_system(RAILSIM, ssp, tmp_path / "train", "--algorithm", algorithm, "--stop", repr(stop))
    pairs = []
    for k in (1, 2, 3):
        car_header, car = standalone_car(tmp_path / f"car{k}", 14.0 * (k - 1), stop)
        assert car.shape[0] == train.shape[0]
        assert np.array_equal(car[:, 0], train[:, 0])
        # the car's outputs (the system's CSV also has its inputs, as their sources' values)
        names = [h[len(f"car{k}."):] for h in header if h.startswith(f"car{k}.") and h[len(f"car{k}."):] in car_header]
        assert {"carbody.y", "carbody.ay", "carbody.ayRms", "Tgamma"} <= set(names), names
        for n in names:
            ours, theirs = train[:, header.index(f"car{k}.{n}")], car[:, car_header.index(n)]
            pairs.append((f"car{k}.{n}", ours, theirs))
    # the cars see different track: the comparison is not of equal signals
    ay = [train[:, header.index(f"car{k}.carbody.ay")] for k in (1, 2, 3)]
    assert np.max(np.abs(ay[0] - ay[2])) > 1e-3 * np.max(np.abs(ay[0]))
    return pairs


def test_three_car_train_without_couplers_is_three_standalone_runs(tmp_path):
    """The shipped train (TrackLine offsets 0, 14, 28 m, the head 37 m in) with coupler
    stiffness and damping 0: under Jacobi every car is bit for bit a standalone `railsim run`
    of the vehicle with the same "offset", every output and every row, t = 0 included (the
    master passes the TrackLines' initial outputs to the vehicles in Initialization Mode, as
    railsim run sets the track inputs before the vehicle leaves it: Tγ at t = 0, direct
    feedthrough of the track, agrees too).
    (Gauss-Seidel steps the TrackLines first and holds their new values, the track at the
    step's end, over the step: a different, equally first-order, discretisation.)"""
    ssp = bind_root(shipped("ThreeCarTrain"), UNCOUPLED, tmp_path / "free.ssp")
    pairs = train_against_standalone_runs(tmp_path, ssp, "jacobi")
    assert any(name == "car3.Tgamma" and theirs[0] != 0.0 for name, _, theirs in pairs)
    for name, ours, theirs in pairs:
        assert np.array_equal(ours, theirs), f"{name}: max difference {np.max(np.abs(ours - theirs))}"


def test_couplers_change_the_train(tmp_path):
    """With the shipped couplers the cars' carbody motions differ from the free cars'."""
    stop = 3.0
    free = bind_root(shipped("ThreeCarTrain"), UNCOUPLED, tmp_path / "free.ssp")
    h1, coupled = railsim_system(RAILSIM, shipped("ThreeCarTrain"), tmp_path / "a", "--stop", repr(stop))
    h2, uncoupled = railsim_system(RAILSIM, free, tmp_path / "b", "--stop", repr(stop))
    a, b = coupled[:, h1.index("car2.carbody.y")], uncoupled[:, h2.index("car2.carbody.y")]
    assert np.max(np.abs(a - b)) > 1e-2 * np.max(np.abs(b))
    force = coupled[:, h1.index("coupler12.leading.rear.force")]
    assert np.max(np.abs(force)) > 1.0


def test_study_active_binds_its_cases_and_measures_power_as_documented(tmp_path):
    """`railsim study active` over 3 s: the passive cases' actuators give exactly 0 N (the
    root binding c_sky = 0 reached the controller), Ly6's J5 differs from the default's,
    and the skyhook case's RMS force and mean power (force x deflection rate, sampled at
    the communication points after t = 0) are those of `railsim system` on the same
    archive with c_sky bound the same way, computed here from its CSV."""
    require(RAILSIM)
    shipped("ActiveSkyhook"), shipped("ThreeCarTrain")
    out = tmp_path / "study"
    r = subprocess.run([str(RAILSIM), "study", "active", "--ssp-dir", str(SSP_DIR), "--stop", "3", "--sweep", "1e5",
                        "--c-sky", "5e4", "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "| skyhook 5e4 N.s/m, Ly6 |" in (out / "table.md").read_text()
    summary = json.loads((out / "active.json").read_text())
    cases = [c["results"] for c in summary["cases"]]
    assert cases[0]["rmsForce"] == [0.0, 0.0] and cases[1]["rmsForce"] == [0.0, 0.0]
    assert cases[0]["J5"] != cases[1]["J5"]
    ssp = bind_root(shipped("ActiveSkyhook"), {"skyhook.c_sky": 5e4}, tmp_path / "sky.ssp")
    header, rows = railsim_system(RAILSIM, ssp, tmp_path / "sys", "--algorithm", "gauss-seidel", "--stop", "3")
    col = lambda n: rows[1:, header.index(n)]
    forces = [np.sqrt(np.mean(col(f"skyhook.actuator{i}.force") ** 2)) for i in (1, 2)]
    power = sum(np.mean(col(f"skyhook.actuator{i}.force") * col(f"vehicle.suspension{i}.deflectionRate")) for i in (1, 2))
    np.testing.assert_allclose(cases[2]["rmsForce"], forces, rtol=1e-12)
    np.testing.assert_allclose(cases[2]["meanPower"], power, rtol=1e-9)
    assert min(forces) > 1.0
    assert cases[2]["J5"] == rows[-1, header.index("vehicle.carbody.ayRms")]
    assert len(summary["train"]["coupled"]) == 3 and summary["train"]["coupled"] != summary["train"]["uncoupled"]
    assert (out / "active.png").is_file() and (out / "active.svg").is_file()
