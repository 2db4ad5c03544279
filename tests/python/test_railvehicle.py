"""The Python package `railvehicle` (python/, PyO3) against the FMU, railsim
and the independent reference model.

* Where the same Rust code runs, bit for bit: the FMU's calculated
  parameters `maxRealEigenvalue` and `criticalSpeed` (through fmpy), and
  `railsim run`'s CSV for the same scenario (railsim drives the FMU; the
  package drives the model crate through railsim's own loop).
* Against the reference model (NumPy/SciPy, written apart): eigenvalues
  (<= 1e-9 relative), the critical speed, the steady curve (<= 1e-9), and
  spectral J5 by SciPy quadrature of the reference model's frequency response
  (<= 1e-6: the Rust quadrature's tolerance is 1e-7 on J5²).
* Bad input from Python: an exception naming the parameter and its allowed
  range (read from the package's own table), or the JSON path, never a crash.
"""

import csv
import json
import math
import os
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate

import fmu_helpers as fh
import reference_model as rm

try:
    import railvehicle as rv
except ImportError as e:  # a missing package is a failure, not a skip
    pytest.fail(f"the Python package railvehicle is not installed ({e}): scripts/setup builds and installs it", pytrace=False)

ROOT = Path(__file__).resolve().parents[2]
RAILSIM = Path(os.environ.get("RAILSIM_BIN", ROOT / "target/debug/railsim"))
LY6 = {"lateralLayout": 6, **rm.TABLE3[6]}
LY6_LX2 = {**LY6, "longitudinalLayout": 2, "ksx": 8.0e6, "csx": 3.0e4}
VEHICLES = {"default": {}, "ly6": LY6, "ly6-lx2-45": {**LY6_LX2, "V": 45.0}, "half-creep": {"creepFactor": 0.5}}


def railsim_run(tmp_path: Path, scenario: dict):
    if not RAILSIM.is_file():
        pytest.fail(f"the railsim binary does not exist: {RAILSIM} (cargo build -p railsim)", pytrace=False)
    path = tmp_path / f"{scenario['name']}.json"
    path.write_text(rv.scenario_json(scenario))
    r = subprocess.run([str(RAILSIM), "run", "--no-plots", "--fmu", str(fh.fmu_path()), "--out", str(tmp_path / "out"), str(path)],
                       capture_output=True, text=True, timeout=300)
    return r, tmp_path / "out" / f"{scenario['name']}.csv"


def read_csv(path: Path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


# ------------------------------------------------------------ the FMU's numbers
@pytest.fixture(scope="module")
def vehicle_fmu(tmp_path_factory):
    path = fh.fmu_path()
    if not path.is_file():
        pytest.fail(f"{path} is missing: run scripts/build-fmu", pytrace=False)
    return fh.FmuFile.open(path, str(tmp_path_factory.mktemp("vehicle")))


@pytest.mark.parametrize("name", list(VEHICLES))
def test_stability_is_the_fmus_bit_for_bit(name, vehicle_fmu):
    params = VEHICLES[name]
    inst = fh.Instance(vehicle_fmu)
    try:
        assert inst.set_params(params) == fh.OK and inst.setup() == fh.OK and inst.enter_init() == fh.OK, inst.errors()
        fmu = dict(zip(["maxRealEigenvalue", "criticalSpeed"], inst.reals(["maxRealEigenvalue", "criticalSpeed"])))
    finally:
        inst.free()
    v = rv.Vehicle(**params)
    assert v.max_real_eigenvalue() == fmu["maxRealEigenvalue"]
    assert v.critical_speed() == fmu["criticalSpeed"]


# ------------------------------------------------------- the reference model
@pytest.mark.parametrize("name", list(VEHICLES))
def test_eigenvalues_and_critical_speed_match_the_reference_model(name):
    params = VEHICLES[name]
    got = rv.Vehicle(**params).eigenvalues()
    ref = rm.Vehicle(params).eigenvalues()
    assert got.dtype == np.complex128 and len(got) == len(ref)
    for z in got:
        nearest = ref[np.argmin(np.abs(ref - z))]
        assert abs(z - nearest) <= 1e-9 * abs(nearest), (z, nearest)
    assert rv.Vehicle(**params).max_real_eigenvalue() == pytest.approx(max(ref.real), rel=1e-9, abs=1e-12)


def test_the_default_vehicles_critical_speed_is_51_07():
    """Issue 13's figure; the reference model bisects max Re = 0 (the crate 1e-7, hence 1e-6)."""
    v = rv.Vehicle().critical_speed()
    assert round(v, 2) == 51.07
    assert v == pytest.approx(rm.critical_speed({}), rel=1e-6)


def test_state_space_is_the_reference_models_and_names_every_row():
    for params in [{}, LY6_LX2]:
        ss = rv.Vehicle(**params).state_space()
        ref = rm.Vehicle(params)
        n = ref.A.shape[0]
        assert ss["A"].shape == (n, n) and ss["B"].shape == (n, len(ss["input_names"]))
        assert ss["C"].shape == (len(ss["output_names"]), n) and ss["D"].shape == (len(ss["output_names"]), len(ss["input_names"]))
        assert len(ss["state_names"]) == n and ss["input_names"] == rv.input_names()
        # The reference model orders its states as the crate: compare the spectra (basis-free) and B's track columns' norm.
        assert np.allclose(np.sort_complex(np.linalg.eigvals(ss["A"])), np.sort_complex(ref.eigenvalues()), rtol=1e-9, atol=1e-9)
        row = ss["output_names"].index("carbody.ay")
        c, d = ref.ay_row(ports=True)
        assert np.allclose(ss["C"][row], c, rtol=1e-12, atol=1e-12 * np.abs(c).max())
        assert np.allclose(ss["D"][row], d, rtol=1e-12, atol=1e-12 * np.abs(d).max())


def reference_j5(params: dict, a: float, band=(3.0, 200.0)) -> float:
    """J5 of the reference model on an ERRI B176 spectrum of level `a` (TRACK.md), by SciPy quadrature."""
    veh = rm.Vehicle(params)
    V, td = veh.p["V"], 2 * veh.p["lwx"] / veh.p["V"]
    c, d = veh.ay_row()
    n = veh.A.shape[0]
    oc, orr = 0.8246, 0.0206

    def integrand(f):
        w = 2 * math.pi * f
        u = np.zeros(rm.NU, complex)
        u[0], u[3] = 1.0, np.exp(-1j * w * td)
        h = c @ np.linalg.solve(1j * w * np.eye(n) - veh.A, veh.B @ u) + d @ u
        om = 2 * math.pi * f / V
        s_f = 2 * math.pi * a * oc ** 2 / ((om ** 2 + orr ** 2) * (om ** 2 + oc ** 2))
        return abs(h) ** 2 * s_f / V

    lo, hi = V / band[1], V / band[0]
    edges = np.geomspace(lo, hi, 40)
    total = sum(scipy.integrate.quad(integrand, x0, x1, epsrel=1e-12, limit=200)[0] for x0, x1 in zip(edges, edges[1:]))
    return math.sqrt(total)


@pytest.mark.parametrize("name", ["default", "ly6"])
def test_spectral_j5_matches_the_reference_models_quadrature(name):
    params = VEHICLES[name]
    assert rv.Vehicle(**params).j5("track110") == pytest.approx(reference_j5(params, 4.18e-7), rel=1e-6)
    assert rv.Vehicle(**params).j5("erri-low", band=(2.0, 100.0)) == pytest.approx(reference_j5(params, 2.119e-7, (2.0, 100.0)), rel=1e-6)


@pytest.mark.parametrize("layout", [1, 6])
def test_spectral_j5_is_railsims_bit_for_bit(layout, tmp_path):
    """The same model-crate code behind `railsim optimise`: its baseline and its
    optimum (parameters as railsim wrote them) give the package's J5 exactly."""
    r = subprocess.run([str(RAILSIM), "optimise", "--track", "track110", "--layouts", str(layout), "--quick", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    table = json.loads((tmp_path / "table.json").read_text())
    base = {"lateralLayout": layout, "V": table["speed"]}
    rows = [table["baseline"], *table["rows"]]
    assert len(rows) == 2 and rows[1]["j5"] < rows[0]["j5"]
    for row in rows:
        params = {**base, **{k: (math.inf if v == "inf" else v) for k, v in row["parameters"].items()}}
        assert rv.Vehicle(**params).j5("track110") == row["j5"], row


def test_steady_curve_is_the_reference_models_and_the_papers_wear_number():
    for kx, paper in [(1e6, 3.2), (2e6, 13.0)]:
        got = rv.Vehicle(Kx=kx).steady_curve(1000.0, math.pi / 30)
        ref = rm.steady_curving({"Kx": kx})
        for name in ["wheelset1.y", "wheelset1.yaw", "carbody.y", "Tgamma", "wheelset1.left.Tgamma"]:
            assert got[name] == pytest.approx(ref[name], rel=1e-9, abs=1e-15), name
        assert round(got["Tgamma"], 1 if paper < 10 else 0) == paper
        assert "carbody.ayRms" not in got  # needs a run's history


# ------------------------------------------------- runs: railsim's bit for bit
LINE = {"type": "line",
        "geometry": [{"straight": 60}, {"transition": 40, "radius": 500, "cant": "90 mm"},
                     {"curve": 150, "radius": 500, "cant": "90 mm"}, {"transition": 40}, {"straight": 60}],
        "irregularity": {"spectrum": "erri-high", "seed": 3, "fadeIn": 20}}
RUNS = {
    "standin": {"speed": 31.0, "track": {"type": "straight", "standin": "track110"}, "stop": {"distance": 300}},
    "curve-ly6": {"parameters": {**LY6, "Kx": 2e6}, "track": {"type": "curve", "radius": 800, "cant": 0.09, "entry": 0.2, "ramp": 0.5, "hold": 1.0}},
    "line-zoh": {"speed": 27.0, "step": 0.002, "track": LINE, "inputDerivatives": False},
    "ports": {"speed": 31.0, "stop": {"time": 2.0}, "inputs": {"actuator1.force": [[0, 0], [0.5, 800], [1.0, -300]]},
              "outputs": ["carbody.ay", "carbody.ayRms", "suspension1.deflection", "wheelset2.y"]},
}


@pytest.mark.parametrize("name", list(RUNS))
def test_a_run_is_railsims_bit_for_bit(name, tmp_path):
    scenario = {"name": name, **RUNS[name]}
    r, csv_path = railsim_run(tmp_path, scenario)
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(csv_path)
    got = rv.run(scenario)
    assert list(got)[:2] == ["time", "distance"] and len(got["time"]) == len(rows)
    assert np.array_equal(got["time"], rows[:, 0])
    outputs = [n for n in got if n != "time"]
    assert len(outputs) >= 4 and set(outputs) <= set(header)
    for n in outputs:
        col = rows[:, header.index(n)]
        bad = np.flatnonzero(got[n] != col)
        assert bad.size == 0, f"{n} differs from railsim's first at row {bad[:1]}: {got[n][bad[:1]]} vs {col[bad[:1]]}"
    # J5 as railsim's summary gives it: the running RMS at the end.
    summary = json.loads((tmp_path / "out" / f"{name}.summary.json").read_text()) if (tmp_path / "out" / f"{name}.summary.json").is_file() else None
    if summary is not None and "J5" in summary.get("results", {}) and "assessWindow" not in summary["results"]:
        assert got["carbody.ayRms"][-1] == summary["results"]["J5"]


def test_a_run_reads_a_scenario_file_with_relative_paths(tmp_path):
    (tmp_path / "rec.csv").write_text("distance [m],lateral [m]\n0,0\n50,0.002\n100,0\n")
    scenario = {"speed": 20.0, "track": {"type": "straight", "record": "rec.csv"}, "outputs": ["wheelset1.y"]}
    (tmp_path / "s.json").write_text(json.dumps(scenario))
    from_file = rv.run(tmp_path / "s.json")
    from_dict = rv.run(scenario, base_dir=tmp_path)
    assert np.array_equal(from_file["wheelset1.y"], from_dict["wheelset1.y"]) and np.abs(from_file["wheelset1.y"]).max() > 1e-4


def test_the_gil_is_released_during_a_run():
    """Another Python thread keeps running while a 5 km run computes."""
    done = threading.Event()
    count = 0

    def work():
        rv.run({"speed": 31.0, "track": {"type": "straight", "standin": "track110"}, "outputs": ["carbody.ayRms"]})
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        count += 1
    t.join()
    # Held, the GIL would let this loop run only between the call's few bytecodes.
    assert count > 10_000


# ------------------------------------------------------------------ bad input
RANGES = rv.parameters()


@pytest.mark.parametrize("name, value", [("Ky", -1.0), ("lateralLayout", 7), ("lateralLayout", 2.5), ("V", 0.0), ("mw", math.inf),
                                         ("nu", math.nextafter(0.5, 1.0)), ("csy", math.nan), ("Ac", -math.inf)])
def test_a_value_out_of_range_names_the_parameter_and_its_range(name, value):
    with pytest.raises(rv.ParameterError) as e:
        rv.Vehicle(**{name: value})
    text = str(e.value)
    assert f"parameter {name} = " in text and RANGES[name]["range"] in text, text
    assert isinstance(e.value, ValueError)


def test_unknown_and_mistyped_parameters():
    with pytest.raises(rv.ParameterError, match="unknown parameter 'Kyy'; known parameters: lateralLayout"):
        rv.Vehicle(Kyy=1.0)
    with pytest.raises(rv.ParameterError, match="parameter csy = 'stiff' is not a number") as e:
        rv.Vehicle(csy="stiff")
    assert RANGES["csy"]["range"] in str(e.value)
    with pytest.raises(rv.ParameterError, match="parameter V = True is not a number"):
        rv.Vehicle(V=True)
    with pytest.raises(rv.ParameterError, match="parameter Ky = -5"):
        rv.Vehicle().replace(Ky=-5.0)


def test_the_table_is_the_model_crates():
    assert list(RANGES)[:3] == ["lateralLayout", "longitudinalLayout", "V"]
    assert rv.Vehicle().params == {k: float(d["default"]) for k, d in RANGES.items()}
    assert rv.Vehicle(lateralLayout=6, ksy=1e5).params["ksy"] == 1e5 and rv.Vehicle().params["ksy"] == math.inf


def test_model_errors_are_exceptions():
    unstable = rv.Vehicle(V=80.0)
    assert unstable.max_real_eigenvalue() > 0
    with pytest.raises(rv.ModelError, match="unstable|eigen"):
        unstable.j5()
    with pytest.raises(rv.ParameterError, match="track trak110: .*track110, track160"):
        rv.Vehicle().j5("trak110")
    with pytest.raises(rv.ParameterError, match="radius = 0 m is not allowed"):
        rv.Vehicle().steady_curve(0.0)
    with pytest.raises(rv.ModelError, match="the static stiffness matrix is singular"):
        rv.Vehicle(Ky=0.0, Kx=0.0).steady_curve(1000.0)


@pytest.mark.parametrize("scenario, path", [
    ({"track": {"type": "curve", "radius": -5, "cant": 0}}, "track.radius"),
    ({"speed": -1}, "speed"),
    ({"parameters": {"Ky": -1}}, "parameters.Ky"),
    ({"track": {"type": "straight", "standin": "track110"}, "speed": 31, "stop": {"distance": 6000}}, "stop.distance"),
    ({"speed": 31, "spead": 3}, "spead"),
    ({"outputs": ["carbody.az"], "stop": {"time": 0.01}}, None),
])
def test_a_bad_scenario_is_railsims_message(scenario, path, tmp_path):
    scenario = {"name": "bad", **scenario}
    with pytest.raises(rv.ScenarioError) as e:
        rv.run(scenario)
    text = str(e.value)
    if path is not None:
        assert f"at {path}:" in text, text
        r, _ = railsim_run(tmp_path, scenario)
        assert r.returncode == 2 and f"at {path}:" in r.stderr, r.stderr
        if not path.startswith("parameters."):
            # railsim's own words (a parameter's range it words from the FMU's XML, the package from the Param table).
            assert text.split(f"at {path}:", 1)[1].strip() in r.stderr, (text, r.stderr)
        else:
            assert RANGES[path.split(".")[1]]["range"] in text
    else:
        assert "carbody.az" in text and "carbody.ay" in text


def test_a_diverging_run_raises_and_does_not_crash():
    with pytest.raises(rv.ModelError, match="overflow|grows beyond"):
        rv.run({"speed": 31.0, "stop": {"time": 1.0}, "inputs": {"track1.y": [[0, 0], [0.1, 1e300]]}})


def test_railsims_warnings_are_run_warnings(tmp_path):
    scenario = {"name": "fast", "speed": 60.0, "stop": {"time": 0.2}, "outputs": ["carbody.ay"]}
    r, _ = railsim_run(tmp_path, scenario)
    assert r.returncode == 0, r.stderr
    theirs = json.loads((tmp_path / "out" / "fast.summary.json").read_text())["warnings"]
    with pytest.warns(rv.RunWarning) as caught:
        rv.run(scenario)
    ours = [str(w.message) for w in caught]
    assert ours and all(w in theirs for w in ours) and "critical speed 51.07 m/s" in ours[0]
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        rv.run({**scenario, "speed": 31.0})  # stable: no warning
