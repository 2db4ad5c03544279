"""Type stubs of the compiled core (python/src, PyO3)."""

from typing import Any

import numpy as np
import numpy.typing as npt

DEFAULT_STEP_SIZE: float

class ParameterError(ValueError):
    """A parameter unknown or out of its allowed range (the message names both)."""

class ScenarioError(ValueError):
    """A scenario that railsim would refuse, with the JSON path of the bad value."""

class ModelError(RuntimeError):
    """The model cannot answer: no eigenvalues, an unstable vehicle for J5, a run that diverges."""

class Vehicle:
    """The two-axle vehicle with the FMU's parameter names, e.g.
    ``Vehicle(lateralLayout=6, ksy=1.2e5, bsy=180, V=31)``; unset ones are Table 1's.
    Raises ``ParameterError`` for an unknown name or a value out of range."""

    def __init__(self, **params: float) -> None: ...
    def replace(self, **changes: float) -> Vehicle:
        """A new vehicle with these parameters changed, the others kept."""
    @property
    def params(self) -> dict[str, float]:
        """Every parameter by its FMU name (layouts as floats, rigid elements as inf)."""
    def eigenvalues(self) -> npt.NDArray[np.complex128]:
        """Eigenvalues of A [1/s]."""
    def max_real_eigenvalue(self) -> float:
        """The largest real part of the eigenvalues [1/s] (the FMU's ``maxRealEigenvalue``)."""
    def critical_speed(self) -> float:
        """The lowest speed [m/s] in 0.5-150 m/s at which the vehicle turns unstable
        (the FMU's ``criticalSpeed``): 0.5 if unstable there already, inf if stable throughout."""
    def state_space(self) -> dict[str, Any]:
        """``{"A", "B", "C", "D"}`` (NumPy arrays) with ``state_names``, ``input_names``,
        ``output_names`` and their ``*_units``: ``x' = A x + B u``, ``y = C x + D u``."""
    def j5(self, track: str = "track110", band: tuple[float, float] | None = None) -> float:
        """Spectral J5 [m/s²] on a stand-in (track110, track160) or a named spectrum
        (paper, erri-low, erri-high, fra1-fra6) over ``band`` [m] (default 3-200 m)."""
    def steady_curve(self, radius: float, cant: float = 0.0) -> dict[str, float]:
        """Every FMU output but the running RMS at the steady state in a curve of
        ``radius`` [m] and ``cant`` [rad]."""

def parameters() -> dict[str, dict[str, Any]]:
    """Every parameter: ``{name: {"unit", "default", "range", "description"}}``."""

def output_names() -> list[str]:
    """The FMU's Real outputs (``railsim run``'s default columns)."""

def input_names() -> list[str]:
    """The FMU's Real inputs in the model's input order."""

def run_json(text: str, file: str = "<scenario>") -> tuple[dict[str, npt.NDArray[np.float64]], list[str]]:
    """Runs the scenario JSON ``text`` (relative paths from ``file``'s folder): the outputs and railsim's warnings."""
