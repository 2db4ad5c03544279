"""railvehicle: the two-axle railway vehicle with inerter-based suspensions, from Python.

The model crate (Rust) behind a thin PyO3 layer, without an FMU:

- ``Vehicle(**parameters)``: the FMU's parameter names (``parameters()`` lists
  them with units, defaults and allowed ranges); ``eigenvalues()``,
  ``critical_speed()``, ``state_space()``, ``j5(track=...)`` (spectral),
  ``steady_curve(radius, cant)``.
- ``run(scenario)``: a ``railsim run`` scenario (the same JSON, as a dict)
  returning NumPy arrays by output name.
- ``railvehicle.studies``: sweeps, Monte-Carlo studies and optimisations,
  locally or on a Dask cluster.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from typing import Any, Mapping

from ._railvehicle import (
    DEFAULT_STEP_SIZE,
    ModelError,
    ParameterError,
    ScenarioError,
    Vehicle,
    input_names,
    output_names,
    parameters,
    run_json,
)

__all__ = [
    "DEFAULT_STEP_SIZE",
    "ModelError",
    "ParameterError",
    "RunWarning",
    "ScenarioError",
    "Vehicle",
    "input_names",
    "output_names",
    "parameters",
    "run",
    "scenario_json",
]


class RunWarning(UserWarning):
    """A warning railsim would print for the run (the run goes ahead)."""


def _vehicle_from_params(params: Mapping[str, float]) -> Vehicle:
    """Unpickles a Vehicle (its ``__reduce__``)."""
    return Vehicle(**params)


def _jsonable(value: Any) -> Any:
    """JSON has no infinity: railsim's scenarios write a rigid element as "inf"."""
    if isinstance(value, float) and math.isinf(value):
        return "inf" if value > 0 else "-inf"
    if isinstance(value, Mapping):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if hasattr(value, "tolist"):  # NumPy scalars and arrays
        return _jsonable(value.tolist())
    return value


def scenario_json(scenario: Mapping[str, Any]) -> str:
    """The scenario dict as the JSON text ``railsim run`` reads (inf as "inf")."""
    return json.dumps(_jsonable(scenario), allow_nan=True)


def run(scenario: Mapping[str, Any] | str | os.PathLike, *, base_dir: str | os.PathLike | None = None) -> dict:
    """Runs a ``railsim run`` scenario on the model crate and returns
    ``{"time", "distance", <output name>...}`` as NumPy arrays.

    ``scenario`` is the scenario as a dict (or the path of a scenario file);
    relative paths in it (records, lines) are taken from ``base_dir``
    (default: the file's folder, or the working directory for a dict).
    A bad scenario raises ``ScenarioError`` with railsim's message and JSON
    path; with the harness delaying the rear wheelset (the default) the
    outputs equal railsim's bit for bit. What railsim warns about (an
    unstable vehicle, a line's doubtful geometry) is a ``RunWarning``.
    """
    if isinstance(scenario, Mapping):
        text = scenario_json(scenario)
        folder = os.fspath(base_dir) if base_dir is not None else os.getcwd()
        file = os.path.join(folder, "<scenario>")
    else:
        file = os.fspath(scenario)
        try:
            with open(file, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise ScenarioError(f"{file}: at .: cannot read: {e}") from None
        if base_dir is not None:
            file = os.path.join(os.fspath(base_dir), os.path.basename(file))
    result, warned = run_json(text, file)
    for w in warned:  # what railsim prints as warnings (an unstable vehicle, unused record columns, a line's doubts)
        warnings.warn(w, RunWarning, stacklevel=2)
    return result
