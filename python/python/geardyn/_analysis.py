"""The analysis functions on NumPy arrays and scenarios."""

from __future__ import annotations

import math
from typing import Dict, Tuple, Union

import numpy as np

from . import _geardyn
from ._response import Response
from ._scenario import Scenario

__all__ = [
    "amplitude_spectrum",
    "rattle_threshold",
    "rattle_metrics",
    "poincare_points",
    "WINDOWS",
]

#: The window names :func:`amplitude_spectrum` takes.
WINDOWS = ("rectangular", "hann", "hamming", "blackman", "flattop")


def amplitude_spectrum(
    signal: np.ndarray, sample_rate: float, window: str = "hann", detrend: bool = False
) -> Tuple[np.ndarray, np.ndarray]:
    """The one-sided amplitude spectrum of a real signal sampled at ``sample_rate`` [Hz].

    Returns ``(frequencies [Hz], amplitudes)``, the amplitudes in the signal's unit and
    corrected for the window's coherent gain (a sine of amplitude ``a`` on a bin gives
    ``a``). ``window`` is one of :data:`WINDOWS`; ``detrend`` removes the mean first.
    """
    values = np.ascontiguousarray(signal, dtype=np.float64)
    if values.ndim != 1:
        raise _geardyn.ParameterError(
            f"invalid signal: expected a one-dimensional array, found shape {values.shape}"
        )
    return _geardyn.amplitude_spectrum(values, float(sample_rate), window, bool(detrend))


def rattle_threshold(
    scenario: Union[Scenario, None] = None,
    *,
    gear_inertia: float = math.nan,
    shaft_damping: float = math.nan,
    drag_torque: float = 0.0,
    base_radius_ratio: float = math.nan,
    mean_speed: float = math.nan,
    excitation_frequency: Union[float, np.ndarray] = math.nan,
) -> Union[float, np.ndarray]:
    """The closed-form rattle threshold ``A_crit`` [rad/s^2]:
    ``(C_s Omega + T_s R_gb/R_pb) / sqrt(J_g^2 + (C_s / w)^2)`` (see docs/theory.md).

    Either of a scenario, or from its parameters: ``gear_inertia`` J_g [kg m^2],
    ``shaft_damping`` C_s [N m s/rad], ``drag_torque`` T_s [N m], ``base_radius_ratio``
    R_gb/R_pb [-], ``mean_speed`` Omega [rad/s] and ``excitation_frequency`` f_e [Hz]
    (a NumPy array gives an array).
    """
    if scenario is not None:
        return scenario.rattle_threshold()
    f = np.asarray(excitation_frequency, dtype=np.float64)
    one = lambda f_e: _geardyn.rattle_threshold(  # noqa: E731
        float(gear_inertia),
        float(shaft_damping),
        float(drag_torque),
        float(base_radius_ratio),
        float(mean_speed),
        float(f_e),
    )
    if f.ndim == 0:
        return one(f)
    return np.array([one(v) for v in f.ravel()]).reshape(f.shape)


def rattle_metrics(
    response: Union[Response, Scenario], scenario: Union[Scenario, None] = None, t_from: float = 0.0
) -> Dict[str, float]:
    """Rattle metrics from ``t_from`` [s] on, as a dict of floats.

    ``rattle_metrics(response, scenario, t_from)`` reduces a response of ``scenario``;
    ``rattle_metrics(scenario, t_from=...)`` simulates the scenario and reduces it on the
    fly (no samples kept). The keys: ``impacts_drive``/``_coast``,
    ``impacts_per_cycle_*``, ``mean_impact_velocity_*`` and ``max_impact_velocity_*``
    [m/s], ``impact_energy_*`` [J], ``side_changes``, ``contact_fraction_*``,
    ``rattle_index`` [rad/s^2] (RMS gear acceleration), ``mesh_force_rms_*`` and
    ``bearing_force_rms_pinion``/``_gear`` [N], ``duration`` [s], ``samples`` and the
    closed-form threshold ``a_crit`` [rad/s^2].
    """
    if isinstance(response, Scenario):
        return _geardyn.rattle_point(response._dict, float(t_from))
    if scenario is None:
        raise _geardyn.ParameterError("invalid scenario = None: a response needs its scenario")
    columns = {k: np.ascontiguousarray(response[k], dtype=np.float64) for k in response.keys()}
    impacts = {
        "t": np.ascontiguousarray(response.impacts["t"]),
        "flank": np.ascontiguousarray(response.impacts["flank"]),
        "velocity": np.ascontiguousarray(response.impacts["velocity"]),
    }
    return _geardyn.rattle_metrics_of(columns, impacts, scenario._dict, float(t_from))


def poincare_points(
    scenario: Scenario, transient_periods: int = 20, periods: int = 50
) -> Dict[str, np.ndarray]:
    """The state once per excitation period after ``transient_periods`` periods:
    ``periods`` points ``{"t" [s], "dte" [m], "dte_rate" [m/s]}``, taken from the
    integrator's dense output (the run's ``t_end`` and ``sample_hz`` are replaced). One
    repeated point is a period-1 response, n points period n, a cloud chaos."""
    t, dte, rate = _geardyn.poincare_points(scenario._dict, int(transient_periods), int(periods))
    return {"t": t, "dte": dte, "dte_rate": rate}
