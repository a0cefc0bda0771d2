"""geardyn — non-linear spur gear-pair dynamics from Python.

The Rust library ``geardyn`` (Chen, Shao & Lim 2012: a 6-DOF lateral-torsional spur pair
with backlash, time-varying asymmetric mesh stiffness, Dion's contact law, Coulomb
friction) behind a small Python API. SI units throughout (m, kg, s, N, rad).

>>> import geardyn
>>> scenario = geardyn.Scenario.paper().replace({"run.t_end": 0.05})
>>> response = geardyn.simulate(scenario)
>>> response["dte"].shape == response["t"].shape
True

- :class:`Scenario`: a case, from a TOML file or string or a dict; ``replace`` for sweeps;
- :func:`simulate` -> :class:`Response`: NumPy columns, impacts, solver statistics;
- :func:`amplitude_spectrum`, :func:`rattle_metrics`, :func:`rattle_threshold`,
  :func:`poincare_points`: the analysis;
- :func:`sweep`: many points on a thread pool or a Dask cluster, reduced to a table.

Every error is a ``ValueError`` subclass (:class:`GeardynError`) naming the key or
parameter and its value.
"""

from ._geardyn import (
    VERSION as __version__,
    GeardynError,
    ParameterError,
    ScenarioError,
    SimulationError,
)
from ._scenario import Scenario
from ._response import COLUMN_NAMES, COLUMN_UNITS, IMPACT_DTYPE, Response, simulate
from ._analysis import (
    WINDOWS,
    amplitude_spectrum,
    poincare_points,
    rattle_metrics,
    rattle_threshold,
)
from ._sweep import RATTLE_METRICS, Table, grid, sweep

__all__ = [
    "__version__",
    "GeardynError",
    "ParameterError",
    "ScenarioError",
    "SimulationError",
    "Scenario",
    "Response",
    "simulate",
    "COLUMN_NAMES",
    "COLUMN_UNITS",
    "IMPACT_DTYPE",
    "WINDOWS",
    "amplitude_spectrum",
    "poincare_points",
    "rattle_metrics",
    "rattle_threshold",
    "RATTLE_METRICS",
    "Table",
    "grid",
    "sweep",
]
