"""Benchmark (not a test): a time-domain sweep of 5 km runs, one process
against a Dask LocalCluster of 2 worker processes on this machine.

    .venv/bin/python examples/python/bench_cluster.py [--runs 2000] [--length 5000]

Prints both wall times, the speed-up, and the overhead per task: the cluster's
worker time (workers × wall) not spent inside the runs, per task and as a
fraction of a task's run time. The sweep's values are checked equal too.
"""

import argparse
import logging
import os
import time
from dataclasses import dataclass

import numpy as np

from railvehicle import studies as st


@dataclass(frozen=True)
class Timed:
    """J5 of one run and the seconds it took inside the task."""

    inner: st.TimeDomainJ5

    def __call__(self, params):
        t0 = time.perf_counter()
        j5 = self.inner(params)
        return np.array([j5, time.perf_counter() - t0])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=2000)
    ap.add_argument("--length", type=float, default=5000.0, help="run length [m]")
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()

    scenario = {"speed": 31.0, "track": {"type": "straight", "standin": "track110"}, "stop": {"distance": a.length}}
    evaluate = Timed(st.TimeDomainJ5(scenario))
    points = [{"csy": c} for c in np.geomspace(8e3, 8e4, a.runs)]

    load = os.getloadavg()
    t0 = time.perf_counter()
    here = st.sweep(evaluate, points, progress=False)
    local_wall = time.perf_counter() - t0

    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=":0", silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.run(lambda: __import__("railvehicle"))  # imports are not part of the study
        n_tasks = len(st.chunks(len(points), None, a.workers))
        t0 = time.perf_counter()
        there = st.sweep(evaluate, points, client=client, progress=False)
        cluster_wall = time.perf_counter() - t0

    assert np.array_equal(here["values"][:, 0], there["values"][:, 0]), "the cluster's J5 differ from the local ones"
    busy = there["values"][:, 1].sum()
    overhead = (a.workers * cluster_wall - busy) / n_tasks
    per_task_run = busy / n_tasks
    print(f"load average before: {load[0]:.2f} on {os.cpu_count()} cores (other work on the machine slows both sides)")
    print(f"{a.runs} runs of {a.length:g} m ({here['values'][:, 1].mean() * 1e3:.1f} ms each, locally)")
    print(f"  1 process:                {local_wall:8.2f} s")
    print(f"  LocalCluster, {a.workers} workers:  {cluster_wall:8.2f} s   speed-up {local_wall / cluster_wall:.2f}")
    print(f"  {n_tasks} tasks of {len(points) / n_tasks:.0f} runs: overhead {overhead * 1e3:.1f} ms per task, "
          f"{100 * overhead / per_task_run:.2f} % of a task's {per_task_run:.2f} s of runs")


if __name__ == "__main__":
    main()
