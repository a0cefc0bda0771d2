"""Type stubs of the native module ``geardyn._geardyn`` (the Rust side of the package).

Scenarios cross as plain dicts with the keys of the TOML format; units are SI (m, kg, s,
N, rad). Use the public API in ``geardyn`` rather than these functions.
"""

from os import PathLike
from typing import Any, Dict, List, Tuple, Union

import numpy as np
import numpy.typing as npt

ScenarioDict = Dict[str, Dict[str, Any]]
FloatArray = npt.NDArray[np.float64]

#: The response columns, in the library's CSV order.
COLUMN_NAMES: List[str]
VERSION: str

class GeardynError(ValueError):
    """Base of every geardyn error."""

class ScenarioError(GeardynError):
    """A scenario key is missing, unknown, of the wrong type or out of range."""

    key: str  # the dotted key, e.g. "mesh.backlash"

class ParameterError(GeardynError):
    """A function argument is out of range."""

    name: str
    value: str

class SimulationError(GeardynError):
    """The integration failed."""

def scenario_from_toml(text: str) -> ScenarioDict: ...
def scenario_from_file(path: Union[str, PathLike[str]]) -> ScenarioDict: ...
def scenario_from_dict(dict: Any) -> ScenarioDict: ...
def scenario_to_toml(dict: ScenarioDict) -> str: ...
def scenario_paper() -> ScenarioDict: ...
def simulate(
    scenario: ScenarioDict,
) -> Tuple[Dict[str, np.ndarray], Dict[str, np.ndarray], Dict[str, int], float]:
    """``(columns, impacts {t [s], flank +1/-1, velocity [m/s]}, stats, sample_rate [Hz])``;
    the GIL is released while the library integrates."""

def rattle_point(scenario: ScenarioDict, t_from: float) -> Dict[str, float]:
    """Rattle metrics from ``t_from`` [s] on, streamed (no samples kept), and ``a_crit``."""

def sweep_rattle(scenarios: List[ScenarioDict], t_from: float, threads: int) -> List[Dict[str, float]]:
    """``rattle_point`` of each scenario on the library's rayon pool, in order."""

def amplitude_spectrum(
    signal: FloatArray, sample_rate: float, window: str = "hann", detrend: bool = False
) -> Tuple[FloatArray, FloatArray]:
    """``(frequencies [Hz], amplitudes [signal unit])``."""

def rattle_threshold(
    gear_inertia: float,
    shaft_damping: float,
    drag_torque: float,
    base_radius_ratio: float,
    mean_speed: float,
    excitation_frequency: float,
) -> float:
    """``A_crit`` [rad/s^2] from J_g [kg m^2], C_s [N m s/rad], T_s [N m], R_gb/R_pb [-],
    Omega [rad/s] and f_e [Hz]."""

def scenario_rattle_threshold(scenario: ScenarioDict) -> float: ...
def rattle_metrics_of(
    columns: Dict[str, FloatArray],
    impacts: Dict[str, np.ndarray],
    scenario: ScenarioDict,
    t_from: float,
) -> Dict[str, float]: ...
def poincare_points(
    scenario: ScenarioDict, transient_periods: int, periods: int
) -> Tuple[FloatArray, FloatArray, FloatArray]:
    """``(t [s], dte [m], dte_rate [m/s])`` once per excitation period."""
