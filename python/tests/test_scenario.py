"""Scenarios: dict <-> TOML <-> Scenario round trips, `replace`, and a ValueError naming
the key and the value for every bad key, value and type of the schema."""

import copy
import math
import re

import numpy as np
import pytest

import geardyn
from geardyn import Scenario, ScenarioError

PAPER = Scenario.paper().to_dict()
OPTIONAL = {"drive.theta_p0", "run.atol", "run.rk4_step"}


def leaves(tree, prefix=""):
    for key, value in tree.items():
        dotted = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from leaves(value, dotted + ".")
        else:
            yield dotted, value


def with_value(key, value):
    tree = copy.deepcopy(PAPER)
    section, name = key.split(".")
    tree[section][name] = value
    return tree


def without(key):
    tree = copy.deepcopy(PAPER)
    section, name = key.split(".")
    del tree[section][name]
    return tree


def test_dict_toml_scenario_round_trips():
    s = Scenario.paper()
    assert Scenario(s.to_dict()) == s
    assert Scenario.from_toml(s.to_toml()) == s
    assert Scenario.from_toml(s.to_toml()).to_dict() == s.to_dict()
    changed = s.replace({"mesh.backlash": 60e-6, "bearings.stiffness": [1e8, 2e8, 3e8, 4e8]})
    again = Scenario.from_toml(changed.to_toml())
    assert again == changed and again.to_dict()["bearings"]["stiffness"] == [1e8, 2e8, 3e8, 4e8]
    # Floats survive both paths exactly.
    odd = s.replace(drive__excitation_hz=0.1 + 0.2)
    assert Scenario.from_toml(odd.to_toml()).get("drive.excitation_hz") == 0.1 + 0.2


def test_from_file_and_toml_errors_give_line_and_column(tmp_path):
    path = tmp_path / "bad.toml"
    text = re.sub(r"(?m)^backlash = .*$", 'backlash = "wide"', Scenario.paper().to_toml())
    path.write_text(text)
    with pytest.raises(ScenarioError) as e:
        Scenario.from_file(path)
    assert e.value.key == "mesh.backlash" and "line" in str(e.value)
    with pytest.raises(OSError):
        Scenario.from_file(tmp_path / "missing.toml")


def test_replace_forms_agree_and_leave_the_original():
    s = Scenario.paper()
    a = s.replace({"drive.excitation_hz": 60.0})
    b = s.replace(drive__excitation_hz=60.0)
    c = s.replace(drive={"excitation_hz": 60.0})
    assert a == b == c and a.get("drive.excitation_hz") == 60.0
    assert s.get("drive.excitation_hz") == 30.0
    assert a.get("drive.accel_amplitude") == s.get("drive.accel_amplitude")
    # NumPy scalars and arrays are accepted.
    d = s.replace({"drive.excitation_hz": np.float64(60.0), "gears.teeth": np.array([19, 48])})
    assert d == a.replace({"gears.teeth": [19, 48]})


@pytest.mark.parametrize("key", [k for k, _ in leaves(PAPER)])
def test_a_string_where_a_number_belongs_names_key_and_value(key):
    value = PAPER[key.split(".")[0]][key.split(".")[1]]
    bad = "bogus-value" if not isinstance(value, str) else 12345
    with pytest.raises(ScenarioError) as e:
        Scenario(with_value(key, bad))
    assert isinstance(e.value, ValueError)
    assert e.value.key == key
    assert str(bad) in str(e.value)


@pytest.mark.parametrize("key", [k for k, _ in leaves(PAPER) if k not in OPTIONAL])
def test_a_missing_key_is_named(key):
    with pytest.raises(ScenarioError) as e:
        Scenario(without(key))
    assert e.value.key == key and "missing" in str(e.value)


@pytest.mark.parametrize("section", list(PAPER))
def test_an_unknown_key_is_named(section):
    tree = copy.deepcopy(PAPER)
    tree[section]["no_such_key"] = 1.0
    with pytest.raises(ScenarioError) as e:
        Scenario(tree)
    assert e.value.key == f"{section}.no_such_key"


def test_an_unknown_section_and_a_non_dict_are_named():
    with pytest.raises(ScenarioError) as e:
        Scenario({**PAPER, "gearbox": {}})
    assert e.value.key == "gearbox"
    with pytest.raises(ScenarioError) as e:
        Scenario({**PAPER, "mesh": 3.0})
    assert e.value.key == "mesh"
    with pytest.raises(ScenarioError) as e:
        Scenario.paper().replace({"mesh.no_such_key": 1.0})
    assert e.value.key == "mesh.no_such_key"


BAD_VALUES = [
    ("gears.module", 0.0),
    ("gears.module", -2e-3),
    ("gears.module", math.nan),
    ("gears.teeth", [1, 48]),
    ("gears.teeth", [19]),
    ("gears.pressure_angle_deg", 95.0),
    ("inertia.moment", [-1.0, 8e-3]),
    ("inertia.mass", [0.96, math.inf]),
    ("mesh.k_double", -1.0),
    ("mesh.backlash", -40e-6),
    ("mesh.backlash", math.inf),
    ("mesh.smoothing", 1.0),
    ("mesh.stiffness_model", "wavy"),
    ("friction.coefficient", -0.1),
    ("friction.load_sharing", "random"),
    ("drive.mean_speed_rpm", math.nan),
    ("drive.excitation_hz", -30.0),
    ("run.t_end", -1.0),
    ("run.rtol", 2.0),
    ("run.atol", 0.0),
    ("run.integrator", "euler"),
    ("run.rk4_step", -1e-6),
    ("run.sample_hz", 0.0),
]


@pytest.mark.parametrize("key,value", BAD_VALUES)
def test_an_out_of_range_value_names_key_and_value(key, value):
    with pytest.raises(ScenarioError) as e:
        Scenario(with_value(key, value))
    assert e.value.key == key, str(e.value)
    message = str(e.value).lower()
    if isinstance(value, float):
        forms = {
            str(value),
            f"{value:g}",
            repr(value).replace("e-0", "e-"),
            np.format_float_positional(value, trim="-"),
        }
        assert any(f.lower() in message for f in forms), message
    elif isinstance(value, str):
        assert value in message


@pytest.mark.parametrize("bad", [None, object(), {1, 2}, b"bytes"])
def test_a_value_without_toml_equivalent_is_named(bad):
    with pytest.raises(ScenarioError) as e:
        Scenario(with_value("mesh.damping", bad))
    assert e.value.key == "mesh.damping" and type(bad).__name__ in str(e.value)


def test_not_a_dict_and_non_string_keys():
    with pytest.raises(ScenarioError):
        Scenario([1, 2, 3])
    with pytest.raises(ScenarioError) as e:
        Scenario({**PAPER, 7: {}})
    assert "7" in e.value.key


def test_every_error_is_a_value_error():
    for cls in (geardyn.ScenarioError, geardyn.ParameterError, geardyn.SimulationError):
        assert issubclass(cls, geardyn.GeardynError) and issubclass(cls, ValueError)
