"""Scenarios: the TOML case format as a Python object."""

from __future__ import annotations

import copy
import os
from typing import Any, Dict, Mapping, Optional, Union

from . import _geardyn
from ._geardyn import ScenarioError

__all__ = ["Scenario"]


def _set_dotted(tree: Dict[str, Any], key: str, value: Any) -> None:
    """Sets ``tree["a"]["b"] = value`` for ``key = "a.b"``; a dict value for a section
    (``key = "mesh"``) is merged into it key by key."""
    parts = key.split(".")
    node: Any = tree
    for i, part in enumerate(parts[:-1]):
        if not isinstance(node, dict) or part not in node:
            raise _error(".".join(parts[: i + 1]), "unknown key")
        node = node[part]
    last = parts[-1]
    if not isinstance(node, dict):
        raise _error(key, "is not inside a section")
    if isinstance(value, Mapping) and isinstance(node.get(last), dict):
        for sub, sub_value in value.items():
            _set_dotted(tree, f"{key}.{sub}", sub_value)
    else:
        node[last] = copy.deepcopy(value)


def _error(key: str, reason: str) -> ScenarioError:
    err = ScenarioError(f"scenario key `{key}`: {reason}")
    err.key = key
    return err


class Scenario:
    """A complete simulation case: the gear pair, its excitation and the run settings.

    The keys are those of the TOML scenario format (SI units; see the library's
    ``Scenario`` docs): ``gears`` (``module`` [m], ``teeth`` [pinion, gear],
    ``pressure_angle_deg`` [deg], ``addendum_coefficient``), ``inertia`` (``moment``
    [kg m^2], ``mass`` [kg]), ``bearings`` (``stiffness`` [N/m], ``damping`` [N s/m]),
    ``mesh`` (``stiffness_model``, ``k_double``/``k_single`` [N/m], ``damping`` [N s/m],
    ``backlash`` [m] (full), ``smoothing`` [m], ``exponent``), ``friction``
    (``coefficient``, ``regularization`` [m/s], ``load_sharing``), ``drive``
    (``mean_speed_rpm`` [rpm], ``accel_amplitude`` [rad/s^2], ``excitation_hz`` [Hz],
    ``theta_p0`` [rad]), ``gear_load`` (``shaft_damping`` [N m s/rad], ``drag_torque``
    [N m]) and ``run`` (``t_end`` [s], ``sample_hz`` [Hz], ``rtol``, ``atol``,
    ``integrator``, ``rk4_step`` [s]). For a mesh stiffness computed from the teeth
    (``stiffness_model`` ``"potential_energy"`` or ``"iso6336"``) the optional sections
    ``material``, ``blank`` and ``modification`` and the optional ``mesh`` key
    ``transition_fraction`` (``"iso6336"`` only) are those of the TOML format too.

    A scenario is immutable and always valid: every constructor checks every key and
    raises :class:`ScenarioError` (a ``ValueError``) naming the key and the value at
    fault. It pickles as its dict, so it travels to a Dask worker as plain data.
    """

    __slots__ = ("_dict",)

    def __init__(self, data: Union["Scenario", Mapping[str, Any], None] = None) -> None:
        """A scenario from a dict with the keys of the TOML format (or a copy of another
        scenario); ``Scenario()`` is the paper's case."""
        if data is None:
            self._dict = _geardyn.scenario_paper()
        elif isinstance(data, Scenario):
            self._dict = copy.deepcopy(data._dict)
        else:
            self._dict = _geardyn.scenario_from_dict(data)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "Scenario":
        """A scenario from a plain dict with the keys of the TOML format."""
        return cls(data)

    @classmethod
    def from_toml(cls, text: str) -> "Scenario":
        """A scenario from TOML text (errors give the key, line and column)."""
        return cls._trusted(_geardyn.scenario_from_toml(text))

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """A scenario from a TOML file (``OSError`` if it cannot be read)."""
        return cls._trusted(_geardyn.scenario_from_file(os.fspath(path)))

    @classmethod
    def paper(cls) -> "Scenario":
        """The paper's case (Chen, Shao & Lim 2012, Table 1): 19/48 teeth, module 2 mm,
        40 um backlash, no friction, 1000 rpm, A = 1000 rad/s^2 at f_e = 30 Hz,
        time-varying stiffness, 0.2 s at rtol = 1e-6."""
        return cls._trusted(_geardyn.scenario_paper())

    @classmethod
    def _trusted(cls, canonical: Dict[str, Any]) -> "Scenario":
        self = cls.__new__(cls)
        self._dict = canonical
        return self

    def to_dict(self) -> Dict[str, Any]:
        """The scenario as a plain dict (a deep copy; every optional key filled in)."""
        return copy.deepcopy(self._dict)

    def to_toml(self) -> str:
        """The scenario as TOML text, readable by :meth:`from_toml` and the Rust library."""
        return _geardyn.scenario_to_toml(self._dict)

    def replace(self, changes: Optional[Mapping[str, Any]] = None, **kwargs: Any) -> "Scenario":
        """A copy with some keys changed, validated.

        Keys are dotted (``{"drive.excitation_hz": 60.0}``), or sections given as dicts
        that are merged (``drive={"excitation_hz": 60.0}``); as keyword arguments a
        double underscore stands for the dot (``drive__excitation_hz=60.0``).
        """
        tree = copy.deepcopy(self._dict)
        items = dict(changes or {})
        items.update({k.replace("__", "."): v for k, v in kwargs.items()})
        for key, value in items.items():
            _set_dotted(tree, key, value)
        return Scenario(tree)

    def get(self, key: str) -> Any:
        """The value at a dotted key, e.g. ``scenario.get("drive.excitation_hz")``."""
        node: Any = self._dict
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise KeyError(key)
            node = node[part]
        return copy.deepcopy(node)

    def rattle_threshold(self) -> float:
        """The closed-form rattle threshold ``A_crit`` [rad/s^2] of this pair and
        excitation: below it the drive flank stays loaded and nothing hits."""
        return _geardyn.scenario_rattle_threshold(self._dict)

    def __reduce__(self):  # pickles as its dict
        return (Scenario.from_dict, (self._dict,))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._dict == other._dict

    def __hash__(self) -> int:
        return hash(self.to_toml())

    def __repr__(self) -> str:
        d = self._dict["drive"]
        return (
            f"Scenario(rpm={d['mean_speed_rpm']}, A={d['accel_amplitude']}, "
            f"f_e={d['excitation_hz']}, t_end={self._dict['run']['t_end']})"
        )
