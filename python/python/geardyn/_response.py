"""Simulated responses as NumPy columns."""

from __future__ import annotations

from typing import Any, Dict, Iterator, List, Optional

import numpy as np

from . import _geardyn
from ._scenario import Scenario

__all__ = ["Response", "simulate", "COLUMN_NAMES", "COLUMN_UNITS", "IMPACT_DTYPE"]

#: The names of the output columns, in the library's CSV order.
COLUMN_NAMES: List[str] = list(_geardyn.COLUMN_NAMES)

#: The unit of each column.
COLUMN_UNITS: Dict[str, str] = {
    "t": "s",
    "dte": "m",
    "dte_rate": "m/s",
    "theta_g": "rad",
    "omega_g": "rad/s",
    "x_p": "m",
    "x_g": "m",
    "y_p": "m",
    "y_g": "m",
    "force_drive": "N",
    "force_coast": "N",
    "k_drive": "N/m",
    "k_coast": "N/m",
    "contact": "code: 0 free, 1 drive, -1 coast, 2 both",
    "drive_torque": "N m",
    "theta_p": "rad",
    "omega_p": "rad/s",
    "gap_coast": "m",
    "alpha_g": "rad/s^2",
    "bearing_force_pinion": "N",
    "bearing_force_gear": "N",
}

#: The impacts' structured dtype: onset time [s], flank (+1 drive, -1 coast) and the gap
#: rate at onset [m/s] (positive on the drive flank, negative on the coast flank).
IMPACT_DTYPE = np.dtype([("t", "<f8"), ("flank", "i1"), ("velocity", "<f8")])


class Response:
    """A simulated response on a uniform time grid.

    ``response["dte"]`` (or ``response.dte``) is a read-only NumPy column; the names are
    :data:`COLUMN_NAMES`, the units :data:`COLUMN_UNITS` (SI: ``t`` [s], ``dte`` [m],
    ``force_drive`` [N], ...; ``contact`` holds ``int8`` codes). ``impacts`` is a
    structured array with the fields ``t`` [s], ``flank`` (+1 drive, -1 coast) and
    ``velocity`` [m/s]; ``stats`` the solver statistics (``rhs_evals``, ``steps``,
    ``accepted``, ``rejected``, ``events``). A response pickles with all its data.
    """

    __slots__ = ("_columns", "impacts", "stats", "sample_rate")

    def __init__(
        self,
        columns: Dict[str, np.ndarray],
        impacts: np.ndarray,
        stats: Dict[str, int],
        sample_rate: float,
    ) -> None:
        self._columns = {}
        for name in COLUMN_NAMES:
            column = np.asarray(columns[name])
            column.setflags(write=False)
            self._columns[name] = column
        impacts = np.asarray(impacts, dtype=IMPACT_DTYPE)
        impacts.setflags(write=False)
        self.impacts: np.ndarray = impacts
        self.stats: Dict[str, int] = dict(stats)
        self.sample_rate: float = float(sample_rate)

    @classmethod
    def _from_native(cls, native: Any) -> "Response":
        columns, raw, stats, sample_rate = native
        impacts = np.empty(len(raw["t"]), dtype=IMPACT_DTYPE)
        for field in ("t", "flank", "velocity"):
            impacts[field] = raw[field]
        return cls(columns, impacts, stats, sample_rate)

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; the columns are {COLUMN_NAMES}") from None

    def __getattr__(self, name: str) -> np.ndarray:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self._columns[name]
        except KeyError:
            raise AttributeError(name) from None

    def __len__(self) -> int:
        return len(self._columns["t"])

    def __iter__(self) -> Iterator[str]:
        return iter(COLUMN_NAMES)

    def keys(self) -> List[str]:
        """The column names."""
        return list(COLUMN_NAMES)

    @property
    def columns(self) -> Dict[str, np.ndarray]:
        """The columns by name (read-only arrays)."""
        return dict(self._columns)

    def impacts_on(self, flank: str) -> np.ndarray:
        """The impacts on ``"drive"`` or ``"coast"``."""
        code = {"drive": 1, "coast": -1}.get(flank)
        if code is None:
            raise _geardyn.ParameterError(f"invalid flank = `{flank}`: expected drive or coast")
        return self.impacts[self.impacts["flank"] == code]

    def to_pandas(self):
        """The columns as a ``pandas.DataFrame`` indexed by ``t`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self._columns).set_index("t")

    def impacts_to_pandas(self):
        """The impacts as a ``pandas.DataFrame``, ``flank`` as ``"drive"``/``"coast"``."""
        import pandas as pd

        frame = pd.DataFrame(
            {
                "t": self.impacts["t"],
                "flank": np.where(self.impacts["flank"] > 0, "drive", "coast"),
                "velocity": self.impacts["velocity"],
            }
        )
        return frame

    def to_polars(self):
        """The columns as a ``polars.DataFrame`` (polars must be installed)."""
        import polars as pl

        return pl.DataFrame({k: np.asarray(v) for k, v in self._columns.items()})

    def rattle_metrics(self, scenario: Scenario, t_from: float = 0.0) -> Dict[str, float]:
        """The rattle metrics of this response of ``scenario`` from ``t_from`` [s] on
        (see :func:`geardyn.rattle_metrics`)."""
        from ._analysis import rattle_metrics

        return rattle_metrics(self, scenario, t_from)

    def __reduce__(self):
        columns = {k: np.array(v) for k, v in self._columns.items()}
        return (Response, (columns, np.array(self.impacts), self.stats, self.sample_rate))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Response):
            return NotImplemented
        return (
            self.sample_rate == other.sample_rate
            and self.stats == other.stats
            and all(np.array_equal(self[k], other[k]) for k in COLUMN_NAMES)
            and np.array_equal(self.impacts, other.impacts)
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"Response({len(self)} samples at {self.sample_rate} Hz, "
            f"{len(self.impacts)} impacts, {self.stats['accepted']} steps)"
        )


def simulate(scenario: Optional[Scenario] = None) -> Response:
    """Simulates a scenario (the paper's case by default) and returns its response.

    The integration runs with the GIL released, so simulations in several Python threads
    run in parallel. Raises :class:`geardyn.SimulationError` if the integration fails.
    """
    if scenario is None:
        scenario = Scenario.paper()
    elif not isinstance(scenario, Scenario):
        scenario = Scenario(scenario)
    return Response._from_native(_geardyn.simulate(scenario._dict))
