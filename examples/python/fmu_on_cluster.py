"""The same studies with the FMU through fmpy instead of the FMU-free package.

``FmuJ5`` is an evaluator for ``railvehicle.studies``: time-domain J5 of
``TwoAxleRailVehicle.fmu`` run by fmpy on a straight irregularity record
(``railsim track`` writes one: ``distance [m],lateral [m]``), the FMU
delaying the rear wheelset's input itself. Each worker process extracts the
FMU once. The FMU and the record must be readable on every worker (a shared
file system, or ``client.upload_file`` for small files).

    .venv/bin/python examples/python/fmu_on_cluster.py [--scheduler tcp://host:8786] [--length 500]

compares a small sweep through the FMU with the same sweep through the package
(both printed: about 0.5 % apart on 300 m, not to the bit: fmpy steps the
FMU with its inputs held over each step and the FMU delays the held front
input, where railsim gives the FMU the exact track at both wheelsets).
"""

from __future__ import annotations

import argparse
import csv
import functools
import logging
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from railvehicle import studies as st

ROOT = Path(__file__).resolve().parents[2]


@functools.lru_cache(maxsize=4)
def _extracted(fmu: str) -> tuple[str, object]:
    """The FMU unzipped once per worker process, with its model description."""
    from fmpy import extract, read_model_description

    return extract(fmu, unzipdir=tempfile.mkdtemp(prefix="railvehicle-fmu-")), read_model_description(fmu)


@functools.lru_cache(maxsize=4)
def _record(path: str) -> tuple[np.ndarray, np.ndarray]:
    with open(path) as f:
        rows = [r for r in csv.reader(f)][1:]
    x, y = np.array([[float(a), float(b)] for a, b in rows]).T
    return x, y


@dataclass(frozen=True)
class FmuJ5:
    """J5 [m/s²] of the FMU at speed ``params["V"]`` (default 31 m/s) over ``length`` m of ``record``."""

    fmu: str
    record: str
    length: float = 5000.0
    step: float = 1e-3

    def __call__(self, params) -> float:
        from fmpy import simulate_fmu

        unzipdir, description = _extracted(self.fmu)
        x, y = _record(self.record)
        speed = float(params.get("V", 31.0))
        stop = self.length / speed
        keep = x <= x[0] + self.length + 1.0
        u = np.array(list(zip((x[keep] - x[0]) / speed, y[keep])), dtype=[("time", float), ("track1.y", float)])
        r = simulate_fmu(unzipdir, model_description=description, stop_time=stop, step_size=self.step, output_interval=self.step,
                         start_values={**params, "delayRearInputs": True}, input=u, output=["carbody.ayRms"])
        return float(r["carbody.ayRms"][-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scheduler", help="address of a running Dask scheduler; default: a LocalCluster of 2 processes")
    ap.add_argument("--fmu", default=str(ROOT / "target/fmu/TwoAxleRailVehicle.fmu"))
    ap.add_argument("--railsim", default=str(ROOT / "target/release/railsim"))
    ap.add_argument("--length", type=float, default=500.0)
    a = ap.parse_args()

    record = str(Path(tempfile.mkdtemp(prefix="railvehicle-track-")) / "track110.csv")
    subprocess.run([a.railsim, "track", "--standin", "track110", "--out", record], check=True, capture_output=True)

    from distributed import Client, LocalCluster

    cluster = None if a.scheduler else LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                                    dashboard_address=":0", silence_logs=logging.ERROR)
    with Client(a.scheduler or cluster) as client:
        axes = {"csy": [1e4, 1.51e4, 3e4]}
        fmu = st.sweep(FmuJ5(a.fmu, record, a.length), axes, client=client, progress=False)
        package = st.sweep(st.TimeDomainJ5({"speed": 31.0, "track": {"type": "straight", "record": record}, "stop": {"distance": a.length}}),
                           axes, client=client, progress=False)
    if cluster is not None:
        cluster.close()
    for p, f, q in zip(fmu["points"], fmu["values"], package["values"]):
        print(f"  csy = {p['csy']:8.0f} N.s/m: J5 FMU through fmpy {f:.6f}, package {q:.6f} m/s² ({100 * (f / q - 1):+.3f} %)")


if __name__ == "__main__":
    main()
