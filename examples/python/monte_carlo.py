"""A Monte-Carlo study of the paper's two vehicles under Table 1 tolerances.

The default vehicle (Ly1, Lx1) and Ly6 with the paper's Table 3 values, each
drawn SAMPLES times with masses and inertias ±5 %, the suspension's
stiffnesses, dampings and inertances ±10 % and the conicity uniform in
0.1–0.4; the two vehicles share each draw (the same relative deviations, the
same conicity), so the Ly6 gain is a paired difference. Per sample:

* spectral J5 on track110 and the critical speed (milliseconds: every sample);
* time-domain J5 on 5 km of straight ERRI B176 low-level track at 31 m/s,
  one run per irregularity seed (SEEDS seeds), for the first TIME_SAMPLES
  samples (1.4 s a sample: the expensive part); a vehicle unstable at 31 m/s
  has none (NaN).

    .venv/bin/python examples/python/monte_carlo.py                  # the full study, here
    .venv/bin/python examples/python/monte_carlo.py --local-cluster 2 --time-samples 100
    .venv/bin/python examples/python/monte_carlo.py --scheduler tcp://host:8786

Writes OUT/monte_carlo.json (summary), OUT/monte_carlo.npz (every value) and,
with matplotlib (examples/python/requirements.txt), OUT/monte_carlo.png.

The figure and summary beside this file (monte_carlo.png, .json) are from the
full study, ``--local-cluster 2``: 1,000 paired draws, each in the spectral J5
and the critical speed and × 10 seeds × 5 km in the time domain (16,650 runs;
the Ly6 draws unstable at 31 m/s have none), 1,333 s on this 2-core machine
while other work ran beside it at low priority.

Findings: a third of the Ly6 draws (33.5 %) are unstable at 31 m/s (Ly6's
critical speed, 34.6 m/s at the median, 26.3-54.2 m/s for 5-95 %, falls below
31 m/s at high conicity); every default draw is stable at 31 m/s, though 2 %
lose stability in a window near 5 m/s. Where both are stable the Ly6 gain is
40.5 % at the median (5-95 %: -21.6 to 50.3 %) spectrally and 40.2 % (-22.2 to
50.1 %) in the time domain, against the paper's single 43.6 %.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import railvehicle as rv
from railvehicle import studies as st

LY6_TABLE3 = {"lateralLayout": 6, "ksy": 2.92e5, "csy": 5.03e4, "bsy": 6.42e3, "bsyp": 1.03e3}
VEHICLES = {"default": {}, "Ly6": LY6_TABLE3}
SPEED = 31.0
THRESHOLD = 1e-7  # the model crate's instability threshold [1/s]


def paired_samples(n: int, seed: int) -> dict[str, list[dict]]:
    """One draw of relative deviations and conicity, applied to each vehicle's own values."""
    relative = {**{k: 0.05 for k in st.MASSES}, **{k: 0.10 for k in st.STIFFNESSES_AND_DAMPINGS}}
    unit = st.sample({**{k: (-1.0, 1.0) for k in relative}, "lambda": (0.1, 0.4)}, n, seed)
    out = {}
    for name, params in VEHICLES.items():
        nominal = rv.Vehicle(**params, V=SPEED).params
        sets = []
        for d in unit:
            s = {**params, "V": SPEED, "lambda": d["lambda"]}
            for k, rel in relative.items():
                v = nominal[k]
                if math.isfinite(v) and v != 0.0:  # rigid and absent elements stay so
                    s[k] = v * (1.0 + rel * d[k])
            sets.append(s)
        out[name] = sets
    return out


@dataclass(frozen=True)
class Metrics:
    """[spectral J5, critical speed, largest real eigenvalue part at 31 m/s,
    time-domain J5 per seed…] of one vehicle."""

    seeds: tuple[int, ...]
    length: float

    def __call__(self, params) -> np.ndarray:
        v = rv.Vehicle(**params)
        spectral = st.J5("track110")(params)
        critical = v.critical_speed()
        growth = v.max_real_eigenvalue()
        time_domain = np.full(len(self.seeds), np.nan)
        if self.seeds and growth <= THRESHOLD:
            scenario = {"speed": SPEED, "track": {"type": "straight", "spectrum": "erri-low", "length": self.length}}
            time_domain = st.TimeDomainJ5(scenario, seeds=self.seeds)(params)
        return np.concatenate([[spectral, critical, growth], time_domain])


def percentiles(x: np.ndarray) -> dict:
    x = x[np.isfinite(x)]
    if x.size == 0:
        return {"n": 0}
    p = np.percentile(x, [5, 50, 95])
    return {"n": int(x.size), "mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else 0.0,
            "p5": float(p[0]), "median": float(p[1]), "p95": float(p[2])}


def shown(x: np.ndarray, lo: float | None = None, hi: float | None = None) -> tuple[np.ndarray, int]:
    """The finite values within [lo, hi] (default: up to the 99th percentile) and how many lie beyond."""
    x = x[np.isfinite(x)]
    if x.size == 0:
        return x, 0
    lo = x.min() if lo is None else lo
    hi = np.percentile(x, 99) if hi is None else hi
    keep = (x >= lo) & (x <= hi)
    return x[keep], int((~keep).sum())


def figure(path: Path, values: dict, gain_spec: np.ndarray, gain_time: np.ndarray, title: str, length: float) -> bool:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("monte_carlo: no matplotlib (examples/python/requirements.txt): no figure", file=sys.stderr)
        return False
    fig, ax = plt.subplots(2, 2, figsize=(11, 7.5))
    colours = {"default": "tab:blue", "Ly6": "tab:orange"}

    def bins(parts: list[np.ndarray], n: int = 50) -> np.ndarray:
        both = np.concatenate([p for p in parts if p.size] or [np.zeros(1)])
        return np.linspace(both.min(), both.max() if both.max() > both.min() else both.min() + 1.0, n + 1)

    panels = {}
    for name, v in values.items():
        j5, beyond_j5 = shown(v[:, 0])
        vc, _ = shown(v[:, 1], hi=np.inf)
        td, beyond_td = shown(v[:, 3:].ravel())
        panels[name] = (j5, beyond_j5, int(np.sum(~np.isfinite(v[:, 0]))), vc, 100 * np.mean(v[:, 2] <= THRESHOLD), td, beyond_td)
    b_j5 = bins([p[0] for p in panels.values()])
    b_vc = bins([p[3] for p in panels.values()])
    b_td = bins([p[5] for p in panels.values()])
    for name, (j5, beyond_j5, unstable, vc, stable, td, beyond_td) in panels.items():
        ax[0, 0].hist(j5, bins=b_j5, alpha=0.6, color=colours[name], label=f"{name}: {j5.size} shown, {beyond_j5} beyond, {unstable} unstable")
        ax[0, 1].hist(vc, bins=b_vc, alpha=0.6, color=colours[name], label=f"{name}: stable at {SPEED:g} m/s {stable:.1f} %")
        if td.size:
            ax[1, 0].hist(td, bins=b_td, alpha=0.6, color=colours[name], label=f"{name}: {td.size} runs shown, {beyond_td} beyond")
    ax[0, 0].set(xlabel="spectral J5 on track110 [m/s²]", ylabel="samples", title="J5, spectral (to the 99th percentile)")
    ax[0, 1].axvline(SPEED, color="k", lw=0.8, ls="--")
    ax[0, 1].set(xlabel="critical speed: first crossing [m/s]", ylabel="samples", title=f"critical speed (dashed: {SPEED:g} m/s)")
    ax[1, 0].set(xlabel=f"time-domain J5, {length / 1000:g} km ERRI low, per seed [m/s²]", ylabel="runs",
                 title="J5, time domain (samples stable at 31 m/s; to the 99th percentile)")
    for label, gains, colour in [("spectral", gain_spec, "tab:green"), ("time domain", gain_time, "tab:red")]:
        g, beyond = shown(100 * gains, lo=-50.0, hi=100.0)
        if g.size:
            ax[1, 1].hist(g, bins=np.linspace(-50, 70, 61), alpha=0.6, color=colour, label=f"{label}: {g.size} shown, {beyond} below -50 %")
    ax[1, 1].set(xlabel="Ly6 gain: 1 − J5(Ly6)/J5(default) [%]", ylabel="count", title="the paper's Ly6 gain as a distribution (both stable)")
    for a in ax.ravel():
        a.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=1000, help="vehicles drawn (spectral J5, critical speed)")
    ap.add_argument("--time-samples", type=int, default=None, help="of which in the time domain (default all)")
    ap.add_argument("--seeds", type=int, default=10, help="irregularity seeds per time-domain sample")
    ap.add_argument("--length", type=float, default=5000.0, help="time-domain track length [m]")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the draws")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:8786)")
    ap.add_argument("--local-cluster", type=int, metavar="N", help="start a LocalCluster of N worker processes")
    ap.add_argument("--out", type=Path, default=Path("out/monte-carlo"))
    a = ap.parse_args()
    n_time = a.samples if a.time_samples is None else min(a.time_samples, a.samples)

    client = cluster = None
    if a.scheduler:
        from distributed import Client

        client = Client(a.scheduler)
    elif a.local_cluster:
        from distributed import Client, LocalCluster

        cluster = LocalCluster(n_workers=a.local_cluster, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=":0", silence_logs=logging.ERROR)
        client = Client(cluster)

    samples = paired_samples(a.samples, a.seed)
    seeds = tuple(range(1, a.seeds + 1))
    began = time.perf_counter()
    values = {}
    try:
        for name, sets in samples.items():
            with_time = st.sweep(Metrics(seeds, a.length), sets[:n_time], client=client) if n_time else None
            without = st.sweep(Metrics((), a.length), sets[n_time:], client=client) if n_time < a.samples else None
            parts = [r["values"] for r in (with_time, without) if r is not None]
            width = 3 + len(seeds)
            values[name] = np.vstack([np.pad(p, ((0, 0), (0, width - p.shape[1])), constant_values=np.nan) for p in parts])
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - began

    d, l6 = values["default"], values["Ly6"]
    gain_spec = 1.0 - l6[:, 0] / d[:, 0]
    gain_time = (1.0 - l6[:, 3:] / d[:, 3:]).ravel()
    summary = {
        "samples": a.samples, "timeDomainSamples": n_time, "seeds": len(seeds), "lengthM": a.length, "speed": SPEED,
        "drawSeed": a.seed, "wallTimeS": wall,
        "tolerances": "masses and inertias ±5 %, suspension stiffnesses, dampings and inertances ±10 %, conicity 0.1–0.4 (paired draws)",
        "vehicles": {name: {"spectralJ5": percentiles(v[:, 0]), "criticalSpeed": percentiles(v[:, 1]),
                            "stableAt31": float(np.mean(v[:, 2] <= THRESHOLD)), "timeDomainJ5": percentiles(v[:, 3:].ravel())}
                     for name, v in values.items()},
        "ly6Gain": {"spectral": percentiles(gain_spec), "timeDomain": percentiles(gain_time)},
        "nominal": {name: {"spectralJ5": rv.Vehicle(**p, V=SPEED).j5("track110"), "criticalSpeed": rv.Vehicle(**p).critical_speed()}
                    for name, p in VEHICLES.items()},
    }
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "monte_carlo.json").write_text(json.dumps(summary, indent=2))
    np.savez(a.out / "monte_carlo.npz", **{f"{k}_values": v for k, v in values.items()},
             **{f"{k}_samples": np.array([list(rv.Vehicle(**s).params.values()) for s in samples[k]]) for k in samples},
             parameter_names=np.array(list(rv.parameters())), seeds=np.array(seeds))
    title = (f"{a.samples} paired draws (Table 1 tolerances) of the default and Ly6 vehicles at {SPEED:g} m/s; "
             f"time domain: {n_time} draws × {len(seeds)} seeds × {a.length / 1000:g} km")
    drew = figure(a.out / "monte_carlo.png", values, gain_spec, gain_time, title, a.length)

    g = summary["ly6Gain"]
    print(f"{a.samples} samples ({n_time} × {len(seeds)} seeds in the time domain) in {wall:.1f} s")
    for name, s in summary["vehicles"].items():
        j, c = s["spectralJ5"], s["criticalSpeed"]
        print(f"  {name:8s} spectral J5 {j['median']:.4f} m/s² (5–95 %: {j['p5']:.4f}–{j['p95']:.4f}), "
              f"critical speed {c['median']:.1f} m/s ({c['p5']:.1f}–{c['p95']:.1f}), stable at {SPEED:g} m/s: {100 * s['stableAt31']:.1f} %")
    for kind in ("spectral", "timeDomain"):
        if g[kind].get("n"):
            print(f"  Ly6 gain, {kind}: median {100 * g[kind]['median']:.1f} % (5–95 %: {100 * g[kind]['p5']:.1f}–{100 * g[kind]['p95']:.1f} %; "
                  f"{g[kind]['n']} pairs with both vehicles stable)")
    print(f"  written: {a.out}/monte_carlo.json, .npz{', .png' if drew else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
