"""`railvehicle.studies` on a Dask LocalCluster (2 worker processes) against
the same studies run here: identical results, bit for bit, for a sweep, a
Monte-Carlo study and an optimisation; a worker killed in the middle of a
study changes nothing; the optimiser reaches the optimum that a dense scan
finds; bad input fails before any task starts."""

import logging
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

try:
    import railvehicle as rv
    from railvehicle import studies as st
except ImportError as e:  # a missing package is a failure, not a skip
    pytest.fail(f"the Python package railvehicle is not installed ({e}): scripts/setup builds and installs it", pytrace=False)

try:
    import distributed
except ImportError as e:  # pinned in tests/python/requirements.txt: missing is a failure
    pytest.fail(f"dask.distributed is not installed ({e}): scripts/setup installs tests/python/requirements.txt", pytrace=False)

# Short time-domain runs on synthesised straight track: each seed its own record.
SHORT = {"speed": 31.0, "track": {"type": "straight", "spectrum": "erri-low", "length": 1000}, "stop": {"distance": 400}}


def local_cluster():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=":0", silence_logs=logging.CRITICAL)
    return cluster, distributed.Client(cluster)


@pytest.fixture(scope="module")
def client():
    cluster, client = local_cluster()
    yield client
    client.close()
    cluster.close()


def same(a, b):
    """Equal to the bit: values (NaN and inf included) and the sets they belong to."""
    assert a.keys() == b.keys()
    for k in a:
        if isinstance(a[k], np.ndarray):
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k], equal_nan=True), k
        else:
            assert a[k] == b[k], k


def test_a_sweep_on_the_cluster_is_the_local_sweep(client):
    evaluate = st.Several(st.J5(), st.CriticalSpeed())
    axes = {"V": [20.0, 30.0, 40.0, 50.0, 60.0], "Kx": [0.5e6, 1e6, 2e6, 4e6]}
    here = st.sweep(evaluate, axes, base={"lateralLayout": 6, **{"ksy": 2.92e5, "csy": 5.03e4, "bsy": 6.42e3, "bsyp": 1.03e3}}, progress=False)
    there = st.sweep(evaluate, axes, base={"lateralLayout": 6, **{"ksy": 2.92e5, "csy": 5.03e4, "bsy": 6.42e3, "bsyp": 1.03e3}},
                     client=client, chunk_size=3, progress=False)
    same(here, there)
    assert here["values"].shape == (20, 2) and here["points"][1] == {"V": 20.0, "Kx": 1e6}
    # The values are the vehicles' own: an unstable one has no J5 (inf).
    for p, (j5, vc) in zip(here["points"], here["values"]):
        assert (j5 == math.inf) == (p["V"] > vc)


def test_a_monte_carlo_on_the_cluster_is_the_local_one(client):
    evaluate = st.Several(st.J5(), st.TimeDomainJ5(SHORT, seeds=[1, 2]))
    tol = st.table1_tolerances()
    here = st.monte_carlo(evaluate, tol, 12, seed=7, progress=False)
    there = st.monte_carlo(evaluate, tol, 12, seed=7, client=client, chunk_size=2, progress=False)
    same(here, there)
    assert here["values"].shape == (12, 3)
    # The samples keep to the tolerances, and the two seeds are two tracks.
    for s in here["samples"]:
        assert all(lo <= s[k] <= hi for k, (lo, hi) in tol.items())
    assert np.all(here["values"][:, 1] != here["values"][:, 2])


def test_an_optimisation_on_the_cluster_is_the_local_one(client):
    kw = dict(bounds={"Ky": (5e4, 1e6), "csy": (1e3, 1e5)}, log=["Ky", "csy"], seed=3, popsize=5, maxiter=6, progress=False)
    here = st.optimise(st.J5(), **kw)
    there = st.optimise(st.J5(), client=client, chunk_size=4, **kw)
    assert np.array_equal(here.pop("x"), there.pop("x"))
    assert here == there and here["nfev"] > 30


def test_the_optimiser_reaches_the_optimum_of_a_dense_scan():
    """Ly1, csy alone: J5 over csy has one minimum; a 400-point log scan brackets it."""
    csy = np.geomspace(2e3, 2e5, 400)
    scan = [st.J5()({"csy": c}) for c in csy]  # inf where unstable
    best = min(scan)
    found = st.optimise(st.J5(), {"csy": (2e3, 2e5)}, log=["csy"], seed=1, popsize=8, maxiter=60, tol=1e-12, progress=False)
    assert found["value"] <= best * (1 + 1e-9)
    assert found["value"] == rv.Vehicle(**found["params"]).j5()
    k = int(np.argmin(scan))
    assert csy[k - 1] <= found["params"]["csy"] <= csy[k + 1]


def test_a_worker_killed_during_a_study_changes_nothing():
    evaluate = st.TimeDomainJ5(SHORT, seeds=[5, 6])
    points = [{"csy": c} for c in np.geomspace(5e3, 5e4, 48)]
    want = st.sweep(evaluate, points, progress=False)
    cluster, client = local_cluster()
    try:
        pids = client.run(os.getpid)
        killed, finished = {}, threading.Event()

        def kill_a_busy_worker():
            while not killed:
                busy = [w for w, tasks in client.processing().items() if tasks]
                if busy:
                    time.sleep(0.05)
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed[busy[0]] = (pids[busy[0]], not finished.is_set())
                time.sleep(0.005)

        killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
        killer.start()
        got = st.sweep(evaluate, points, client=client, chunk_size=4, progress=False)
        finished.set()
        killer.join(timeout=30)
        assert killed, "no worker was killed"
        pid, during = next(iter(killed.values()))
        assert during, "the worker was killed after the study had finished"
        same(want, got)
        # The killed process is gone (its nanny started a new one).
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)
    finally:
        client.close()
        cluster.close()


def test_time_domain_j5_is_the_runs_and_a_swept_speed_replaces_the_scenarios():
    evaluate = st.TimeDomainJ5(SHORT, seeds=[4])
    want = rv.run({**SHORT, "speed": 25.0, "parameters": {"csy": 2e4}, "track": {**SHORT["track"], "seed": 4}})["carbody.ayRms"][-1]
    assert evaluate({"V": 25.0, "csy": 2e4})[0] == want


def test_chunks_cover_the_study_in_order():
    assert st.chunks(10, None, 2) == [range(0, 2), range(2, 4), range(4, 6), range(6, 8), range(8, 10)]
    assert st.chunks(7, 3, 5) == [range(0, 3), range(3, 6), range(6, 7)]
    assert st.chunks(0, None, 2) == []
    with pytest.raises(ValueError, match="chunk_size = 0"):
        st.chunks(5, 0, 2)


def test_progress_is_shown_on_stderr(capsys):
    st.sweep(st.J5(), {"V": [20.0, 25.0, 30.0]}, chunk_size=1)
    err = capsys.readouterr().err
    assert "sweep: 0/3 tasks" in err and "sweep: 3/3 tasks" in err


def test_bad_input_fails_before_any_task():
    with pytest.raises(rv.ParameterError, match=r"parameter lambda = -0\.\d+ is out of range") as e:
        st.monte_carlo(st.J5(), {"lambda": (-0.2, 0.1)}, 50, seed=0, progress=False)
    assert rv.parameters()["lambda"]["range"] in str(e.value)
    with pytest.raises(ValueError, match=r"tolerances \['mv'\]"):
        st.monte_carlo(st.J5(), {"mv": (3e4, math.inf)}, 5, progress=False)
    with pytest.raises(rv.ParameterError, match="unknown parameter 'Kyy'"):
        st.sweep(st.J5(), {"Kyy": [1.0]}, progress=False)
    with pytest.raises(ValueError, match=r"bounds\['csy'\] = \(0, 10\.0\).*log scale"):
        st.optimise(st.J5(), {"csy": (0, 10.0)}, log=["csy"], progress=False)
    with pytest.raises(ValueError, match="only parameters in bounds"):
        st.optimise(st.J5(), {"csy": (1.0, 10.0)}, log=["Ky"], progress=False)


def test_the_monte_carlo_example_runs_and_pairs_its_draws(tmp_path):
    """examples/python/monte_carlo.py on a few samples: its summary is the package's numbers."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "examples/python/monte_carlo.py"
    r = subprocess.run([sys.executable, str(script), "--samples", "6", "--time-samples", "2", "--seeds", "2", "--length", "300",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "monte_carlo.json").read_text())
    data = np.load(tmp_path / "monte_carlo.npz")
    names = list(data["parameter_names"])
    d, l6 = data["default_samples"], data["Ly6_samples"]
    # Paired: the same conicity and the same relative deviation of the masses in both vehicles.
    assert np.array_equal(d[:, names.index("lambda")], l6[:, names.index("lambda")])
    assert np.array_equal(d[:, names.index("mv")], l6[:, names.index("mv")])
    first = dict(zip(names, d[0]))
    assert data["default_values"][0, 0] == rv.Vehicle(**first).j5("track110")
    assert data["default_values"][0, 1] == rv.Vehicle(**first).critical_speed()
    assert np.isnan(data["default_values"][5, 3:]).all() and summary["vehicles"]["default"]["timeDomainJ5"]["n"] <= 4


def test_the_optimiser_asks_for_whole_generations(capsys):
    """Ask/tell: the initial population and then each generation are one map each, in chunks."""
    r = st.optimise(st.J5(), {"csy": (1e3, 1e5), "Ky": (1e5, 5e5)}, log=["csy"], seed=1, popsize=4, maxiter=5, chunk_size=3)
    lines = capsys.readouterr().err.replace("\r", "\n").splitlines()
    done = [l for l in lines if l.startswith("optimise generation") and l.endswith(" tasks") and l.split(": ")[1].split("/")[0] == l.split("/")[1].split(" ")[0]]
    assert len(done) == r["nit"] + 1
    population = r["nfev"] // (r["nit"] + 1)
    assert r["nfev"] == population * (r["nit"] + 1) and population == 8  # popsize × dimensions
    assert all(l.endswith(f"{-(-population // 3)}/{-(-population // 3)} tasks") for l in done)


def test_a_vehicle_pickles_by_its_parameters():
    import pickle

    v = rv.Vehicle(lateralLayout=6, ksy=2.92e5, bsy=6.42e3, V=40.0)
    w = pickle.loads(pickle.dumps(v))
    assert w.params == v.params and w.critical_speed() == v.critical_speed()
