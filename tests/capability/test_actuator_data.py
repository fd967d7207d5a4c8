"""The actuators' force limits, stiffness, joint limits and diameters: the
cylinder formulas, the Geometry fields and the TOML keys."""

from __future__ import annotations

import math

import numpy as np
import pytest

import casing

OLD_FILE = """\
[[actuator]]
base = [1.5, 0.0, 0.3]
platform = [0.9, 0.6, 0.0]
stroke = [0.65, 1.45]
max_rate = 0.1
[[actuator]]
base = [0.0, 1.1, 0.0]
platform = [0.0, 1.1, 0.0]
stroke = [0.45, 1.15]
max_rate = 0.1
[[actuator]]
base = [0.0, -1.1, 0.0]
platform = [0.0, -1.1, 0.0]
stroke = [0.45, 1.15]
max_rate = 0.1
[[actuator]]
base = [1.5, 0.0, 0.3]
platform = [0.9, -0.6, 0.0]
stroke = [0.65, 1.45]
max_rate = 0.1
"""


def full() -> casing.Geometry:
    g = casing.Geometry.default()
    assert g.l5 is not None
    l5 = casing.L5(*g.l5.arrays(), max_force=[2e6, 1e6], stiffness=7e8)
    return casing.Geometry(
        *g.arrays(),
        l5=l5,
        max_force=[[1.2e6, 0.8e6], [1e6, 0.7e6], [1.1e6, 0.9e6], [1.3e6, 0.6e6]],
        stiffness=[4e8, 3e8, 3.5e8, 5e8],
        joint_limits=[0.7, 0.6],
        leg_diameter=0.25,
    )


def test_cylinder_areas():
    c = casing.cylinder(bore=0.25, rod=0.14, pressure=25e6)
    assert c.push == pytest.approx(25e6 * math.pi * 0.25**2 / 4, rel=1e-15)
    assert c.pull == pytest.approx(25e6 * math.pi * (0.25**2 - 0.14**2) / 4, rel=1e-15)
    assert c.stiffness is None
    np.testing.assert_array_equal(c.max_force, [c.push, c.pull])
    k = casing.cylinder(bore=0.25, rod=0.14, pressure=25e6, oil_column=0.5, bulk_modulus=1.4e9)
    assert k.stiffness == pytest.approx(1.4e9 * math.pi * 0.25**2 / 4 / 0.5, rel=1e-15)
    four = casing.cylinder(bore=[0.2, 0.25, 0.25, 0.2], rod=0.1, pressure=30e6)
    assert four.max_force.shape == (4, 2)
    geo = casing.Geometry(*casing.Geometry.default().arrays(), max_force=four.max_force)
    assert geo.max_force is not None
    np.testing.assert_array_equal(geo.max_force[:, 0], four.push)


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"bore": 0.0}, "bore"),
        ({"rod": -0.1}, "rod"),
        ({"rod": 0.3}, "rod"),
        ({"pressure": np.nan}, "pressure"),
        ({"oil_column": 0.0}, "oil_column"),
        ({"bulk_modulus": -1.0}, "bulk_modulus"),
    ],
)
def test_cylinder_refuses_bad_values(kw, name):
    args = {"bore": 0.25, "rod": 0.14, "pressure": 25e6, **kw}
    with pytest.raises(ValueError, match=name):
        casing.cylinder(**args)


def test_fields_broadcast_and_compare():
    g = full()
    assert g.max_force is not None and g.max_force.shape == (4, 2)
    assert g.joint_limits is not None and g.joint_limits.shape == (4, 2)
    assert g.leg_diameter is not None and g.leg_diameter.tolist() == [0.25] * 4
    assert not g.max_force.flags.writeable
    assert g == full()
    assert g != casing.Geometry.default()
    assert g.without_l5().stiffness is not None
    assert "max_force" in repr(g) and "stiffness=7" in repr(g.l5)
    assert casing.Geometry.default().max_force is None


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"max_force": [1.0, -1.0]}, r"max_force\[0, 1\]"),
        ({"max_force": np.ones((3, 2))}, "max_force must have shape"),
        ({"stiffness": [1.0, 1.0, np.inf, 1.0]}, r"stiffness\[2\]"),
        ({"joint_limits": [0.0, 0.5]}, r"joint_limits\[0, 0\]"),
        ({"leg_diameter": "wide"}, "leg_diameter"),
    ],
)
def test_fields_refuse_bad_values(kw, message):
    with pytest.raises((ValueError, TypeError), match=message):
        casing.Geometry(*casing.Geometry.default().arrays(), **kw)


def test_l5_fields_refuse_bad_values():
    g = casing.Geometry.default()
    assert g.l5 is not None
    with pytest.raises(ValueError, match="l5.max_force"):
        casing.L5(*g.l5.arrays(), max_force=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="l5.stiffness"):
        casing.L5(*g.l5.arrays(), stiffness=0.0)


def test_toml_round_trip_and_old_files():
    g = full()
    text = g.to_toml()
    assert "max_force = [1200000.0, 800000.0]" in text
    assert casing.Geometry.from_toml(text) == g
    old = casing.Geometry.from_toml(OLD_FILE)
    assert old == casing.Geometry.default().without_l5()
    assert old.max_force is None and "max_force" not in old.to_toml()


def test_toml_errors_name_the_key():
    text = full().to_toml()
    bad = text.replace("stiffness = 300000000.0", "stiffness = -3.0", 1)
    with pytest.raises(ValueError, match=r"actuator\[1\]\.stiffness"):
        casing.Geometry.from_toml(bad)
    lines = text.splitlines()
    first = next(i for i, line in enumerate(lines) if line.startswith("leg_diameter"))
    partial = "\n".join(lines[:first] + lines[first + 1 :])
    with pytest.raises(ValueError, match=r"actuator\[0\]\.leg_diameter: missing"):
        casing.Geometry.from_toml(partial)
    with pytest.raises(ValueError, match=r"actuator\[0\]\.max_force"):
        casing.Geometry.from_toml(
            text.replace("max_force = [1200000.0, 800000.0]", "max_force = 1.0", 1)
        )
    with pytest.raises(ValueError, match=r"l5\.max_force"):
        casing.Geometry.from_toml(
            text.replace("max_force = [2000000.0, 1000000.0]", 'max_force = "a"')
        )
