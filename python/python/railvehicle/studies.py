"""Sweeps, Monte-Carlo studies and optimisations, locally or on a Dask cluster.

Every study is a list of parameter sets evaluated by one function
``evaluate(params) -> float | array`` (``J5``, ``CriticalSpeed``,
``TimeDomainJ5`` or your own picklable callable). The sets are cut into
chunks (one task each, ``chunk_size`` sets; by default four tasks per worker)
so that a task lasts long enough to hide the scheduler's overhead; results are
gathered in the order of the sets, whatever order the tasks finish in.

With ``client=None`` the chunks run here, one after the other. With a
``dask.distributed.Client`` they run on its workers; a task whose worker is
lost is run again elsewhere by the scheduler (the tasks are pure functions of
their chunk), so the result is the same, and the same bit for bit as a local
run: every number comes from the same Rust code on the same inputs, and all
randomness (samples, the optimiser's population) is drawn here, seeded.
"""

from __future__ import annotations

import itertools
import math
import sys
import uuid
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Mapping, Sequence

import numpy as np

from . import Vehicle, run

Params = Mapping[str, float]


# ------------------------------------------------------------------ evaluators
@dataclass(frozen=True)
class J5:
    """Spectral J5 [m/s²] on ``track`` (a stand-in or a spectrum name, with
    ``band``); ``inf`` for a vehicle without one (unstable)."""

    track: str = "track110"
    band: tuple[float, float] | None = None

    def __call__(self, params: Params) -> float:
        from . import ModelError

        try:
            return Vehicle(**params).j5(self.track, band=self.band)
        except ModelError:
            return math.inf


@dataclass(frozen=True)
class CriticalSpeed:
    """The critical speed [m/s] (``inf``: stable up to 150 m/s)."""

    def __call__(self, params: Params) -> float:
        return Vehicle(**params).critical_speed()


@dataclass(frozen=True)
class TimeDomainJ5:
    """Time-domain J5 [m/s²]: the running RMS of ``carbody.ay`` at the end of
    a ``railvehicle.run`` of ``scenario`` with the parameters set, one value
    per irregularity seed in ``seeds`` (the track's ``"seed"``; ``None``: the
    scenario's track as it is)."""

    scenario: Mapping[str, Any] = field(default_factory=lambda: {"track": {"type": "straight", "standin": "track110"}})
    seeds: Sequence[int] | None = None

    def __call__(self, params: Params) -> float | np.ndarray:
        base = dict(self.scenario)
        params = dict(params)
        if "speed" in base and "V" in params:
            # The scenario's speed is the parameter V: a swept V replaces it.
            base["speed"] = params.pop("V")
        base["parameters"] = {**base.get("parameters", {}), **params}
        base["outputs"] = ["carbody.ayRms"]
        if self.seeds is None:
            return float(run(base)["carbody.ayRms"][-1])
        out = np.empty(len(self.seeds))
        for k, seed in enumerate(self.seeds):
            base["track"] = {**self.scenario["track"], "seed": int(seed)}
            out[k] = run(base)["carbody.ayRms"][-1]
        return out


@dataclass(frozen=True)
class Several:
    """Several evaluators at once, concatenated: ``Several(J5(), CriticalSpeed())``."""

    parts: tuple

    def __init__(self, *parts: Callable[[Params], Any]):
        object.__setattr__(self, "parts", tuple(parts))

    def __call__(self, params: Params) -> np.ndarray:
        return np.concatenate([np.atleast_1d(np.asarray(p(params), dtype=float)) for p in self.parts])


# ------------------------------------------------------------------ the engine
def _evaluate_chunk(evaluate: Callable[[Any], Any], items: list) -> list:
    """One task: a chunk of sets, evaluated in order."""
    return [evaluate(item) for item in items]


class _Progress:
    """``label: done/total tasks`` on stderr, rewritten in place."""

    def __init__(self, label: str, total: int, show: bool):
        self.label, self.total, self.show, self.done = label, total, show, 0
        self._draw()

    def step(self) -> None:
        self.done += 1
        self._draw()

    def _draw(self) -> None:
        if self.show:
            end = "\n" if self.done == self.total else ""
            print(f"\r{self.label}: {self.done}/{self.total} tasks", end=end, file=sys.stderr, flush=True)


def _n_workers(client) -> int:
    if client is None:
        return 1
    return max(1, len(client.scheduler_info().get("workers", {})))


def chunks(n: int, chunk_size: int | None, n_workers: int) -> list[range]:
    """Consecutive index ranges covering ``0..n``: ``chunk_size`` each, or by
    default about four per worker (so a slow task does not leave a worker idle
    at the end), never empty."""
    if n == 0:
        return []
    size = chunk_size if chunk_size is not None else max(1, math.ceil(n / (4 * n_workers)))
    if size < 1:
        raise ValueError(f"chunk_size = {chunk_size} is not allowed: give a positive number of evaluations per task")
    return [range(a, min(a + size, n)) for a in range(0, n, size)]


def evaluate_all(evaluate: Callable[[Any], Any], items: Sequence, *, client=None, chunk_size: int | None = None,
                 progress: bool = True, label: str = "study") -> list:
    """``[evaluate(x) for x in items]``, in chunks, on ``client`` or here."""
    items = list(items)
    parts = chunks(len(items), chunk_size, _n_workers(client))
    bar = _Progress(label, len(parts), progress and len(parts) > 0)
    if client is None:
        results = []
        for r in parts:
            results.extend(_evaluate_chunk(evaluate, [items[i] for i in r]))
            bar.step()
        return results
    from distributed import as_completed

    # The evaluator travels with each task (it is small): a task then needs
    # nothing that a lost worker held. A unique key per study: nothing of an
    # earlier one is reused.
    study = uuid.uuid4().hex[:12]
    tag = label.replace(" ", "-")
    futures = [client.submit(_evaluate_chunk, evaluate, [items[i] for i in r], key=f"railvehicle-{tag}-{study}-{k}", pure=False)
               for k, r in enumerate(parts)]
    index = {f.key: k for k, f in enumerate(futures)}
    gathered: list = [None] * len(parts)
    for future in as_completed(futures):
        gathered[index[future.key]] = future.result()
        bar.step()
    return [x for chunk in gathered for x in chunk]


def _check(sets: list[dict]) -> None:
    """Every set is a vehicle: an unknown name or a value out of range is a
    ``ParameterError`` here, before any task starts (about 20 µs a set)."""
    for s in sets:
        Vehicle(**s)


def _stack(values: list) -> np.ndarray:
    return np.array([np.asarray(v, dtype=float) for v in values])


# ----------------------------------------------------------------------- sweep
def grid(**axes: Iterable[float]) -> list[dict]:
    """The Cartesian product of the axes, the last varying fastest:
    ``grid(V=[20, 30], Kx=[1e6, 2e6])``."""
    names = list(axes)
    return [dict(zip(names, values)) for values in itertools.product(*(list(axes[n]) for n in names))]


def sweep(evaluate: Callable[[Params], Any], points: Sequence[Params] | Mapping[str, Iterable[float]], *,
          base: Params | None = None, client=None, chunk_size: int | None = None, progress: bool = True) -> dict:
    """``evaluate`` at every point (a list of parameter dicts, or a dict of
    axes for ``grid``), each on top of ``base``; returns ``{"points": [...],
    "values": array}`` in the points' order."""
    pts = grid(**points) if isinstance(points, Mapping) else [dict(p) for p in points]
    sets = [{**(base or {}), **p} for p in pts]
    _check(sets)
    values = evaluate_all(evaluate, sets, client=client, chunk_size=chunk_size, progress=progress, label="sweep")
    return {"points": pts, "values": _stack(values)}


# ---------------------------------------------------------------- Monte Carlo
MASSES = ("mw", "Iw", "mv", "Iv")
STIFFNESSES_AND_DAMPINGS = ("Ky", "csy", "ksy", "bsy", "bsyp", "Kx", "csx", "ksx")


def table1_tolerances(params: Params | None = None, *, masses: float = 0.05, suspension: float = 0.10,
                      conicity: tuple[float, float] = (0.1, 0.4)) -> dict[str, tuple[float, float]]:
    """Uniform bounds around a vehicle: masses and inertias ±5 %, the
    suspension's stiffnesses, dampings and inertances ±10 % (rigid and zero
    elements stay as they are), conicity 0.1–0.4 (issue 16's tolerances)."""
    p = Vehicle(**(params or {})).params
    bounds: dict[str, tuple[float, float]] = {}
    for names, rel in [(MASSES, masses), (STIFFNESSES_AND_DAMPINGS, suspension)]:
        for n in names:
            v = p[n]
            if math.isfinite(v) and v != 0.0:
                bounds[n] = (v * (1 - rel), v * (1 + rel))
    bounds["lambda"] = tuple(conicity)
    return bounds


def sample(tolerances: Mapping[str, tuple[float, float]], n: int, seed: int, base: Params | None = None) -> list[dict]:
    """``n`` parameter sets, each parameter uniform in its bounds (NumPy's
    PCG64 seeded with ``seed``: the same sets on every machine)."""
    if n < 0:
        raise ValueError(f"n = {n} is not allowed: give the number of samples, >= 0")
    rng = np.random.default_rng(seed)
    names = list(tolerances)
    lo = np.array([tolerances[k][0] for k in names], dtype=float)
    hi = np.array([tolerances[k][1] for k in names], dtype=float)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(lo <= hi)):
        bad = [k for k, a, b in zip(names, lo, hi) if not (math.isfinite(a) and math.isfinite(b) and a <= b)]
        raise ValueError(f"tolerances {bad}: give finite bounds (low, high) with low <= high")
    u = rng.random((n, len(names)))
    values = lo + (hi - lo) * u
    return [{**(base or {}), **dict(zip(names, map(float, row)))} for row in values]


def monte_carlo(evaluate: Callable[[Params], Any], tolerances: Mapping[str, tuple[float, float]], n: int, *,
                seed: int = 0, base: Params | None = None, client=None, chunk_size: int | None = None,
                progress: bool = True) -> dict:
    """``evaluate`` on ``n`` random vehicles (``sample``); returns
    ``{"samples": [...], "values": array}`` in the samples' order."""
    sets = sample(tolerances, n, seed, base)
    _check(sets)
    values = evaluate_all(evaluate, sets, client=client, chunk_size=chunk_size, progress=progress, label="monte-carlo")
    return {"samples": sets, "values": _stack(values)}


# ------------------------------------------------------------------ optimise
@dataclass(frozen=True)
class _Objective:
    """The optimiser's vector ``x`` (log10 of log-scaled parameters) as a parameter set."""

    evaluate: Callable[[Params], float]
    names: tuple[str, ...]
    log: tuple[bool, ...]
    base: tuple[tuple[str, float], ...]

    def params(self, x: Sequence[float]) -> dict:
        values = {n: float(10.0 ** v if lg else v) for n, v, lg in zip(self.names, x, self.log)}
        return {**dict(self.base), **values}

    def __call__(self, x: Sequence[float]) -> float:
        v = float(self.evaluate(self.params(x)))
        return v if not math.isnan(v) else math.inf


class _ClusterMap:
    """The map-like ``workers`` of SciPy's differential evolution: one
    generation's population evaluated in chunks, on the client or here."""

    def __init__(self, client, chunk_size, progress):
        self.client, self.chunk_size, self.progress, self.generation = client, chunk_size, progress, 0

    def __call__(self, func, iterable):
        self.generation += 1
        return evaluate_all(func, list(iterable), client=self.client, chunk_size=self.chunk_size,
                            progress=self.progress, label=f"optimise generation {self.generation}")


def optimise(evaluate: Callable[[Params], float], bounds: Mapping[str, tuple[float, float]], *, base: Params | None = None,
             log: Iterable[str] = (), seed: int = 0, popsize: int = 15, maxiter: int = 100, tol: float = 1e-8,
             client=None, chunk_size: int | None = None, progress: bool = True) -> dict:
    """Minimises ``evaluate`` over ``bounds`` (parameter → (low, high); the
    names in ``log`` searched on a log scale) with SciPy's differential
    evolution, seeded: each generation's whole population is asked for,
    evaluated in parallel (on ``client`` if given) and told back
    (``updating="deferred"``), so the path and the optimum are the same on a
    cluster as here. An unstable or failing vehicle should evaluate to
    ``inf`` (``J5`` does). Returns ``{"params", "value", "x", "nfev", "nit",
    "success", "message"}``."""
    import scipy.optimize

    names = tuple(bounds)
    logs = set(log)
    unknown = logs - set(names)
    if unknown:
        raise ValueError(f"log {sorted(unknown)}: only parameters in bounds can be searched on a log scale")
    box = []
    for n in names:
        lo, hi = bounds[n]
        if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or (n in logs and lo <= 0):
            raise ValueError(f"bounds[{n!r}] = ({lo}, {hi}) is not allowed: give finite low < high{' (> 0 on a log scale)' if n in logs else ''}")
        box.append((math.log10(lo), math.log10(hi)) if n in logs else (lo, hi))
    objective = _Objective(evaluate, names, tuple(n in logs for n in names), tuple(sorted((base or {}).items())))
    Vehicle(**objective.params([(a + b) / 2 for a, b in box]))  # bad names or ranges fail here, not on a worker
    result = scipy.optimize.differential_evolution(
        objective, box, rng=np.random.default_rng(seed), popsize=popsize, maxiter=maxiter, tol=tol,
        updating="deferred", workers=_ClusterMap(client, chunk_size, progress), polish=False)
    return {"params": objective.params(result.x), "value": float(result.fun), "x": result.x, "nfev": int(result.nfev),
            "nit": int(result.nit), "success": bool(result.success), "message": str(result.message)}
