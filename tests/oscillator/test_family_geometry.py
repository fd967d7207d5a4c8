"""Family.geometry: the design's scalars set by name (mirrored pairs, the
shared joint with and without l5), the actuators' data kept from the base,
and its messages whole (found by mutation testing, docs/testing.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest

import casing
from casing.design import Family

GEO = casing.Geometry.default()


def whole(text):
    return "^" + re.escape(text) + "$"


def test_values_are_checked_with_whole_messages():
    f = Family(GEO, ["E.x", "l23.max_rate", "b23.y"])
    with pytest.raises(
        ValueError, match=whole("values must have shape (3,), one per parameter, got (2,)")
    ):
        f.geometry([1.5, 0.1])
    with pytest.raises(
        ValueError, match=whole("values must have shape (3,), one per parameter, got (1, 3)")
    ):
        f.geometry([[1.5, 0.1, 1.0]])
    # The first value that is not finite is named.
    with pytest.raises(ValueError, match=whole("values[1] is inf; it must be finite")):
        f.geometry([1.5, np.inf, np.nan])
    with pytest.raises(ValueError, match=whole("values[2] is nan; it must be finite")):
        f.geometry([1.5, 0.1, np.nan])
    with pytest.raises(
        TypeError, match=whole("values must be a real numeric array, got dtype <U3")
    ):
        f.geometry(["1.5", "0.1", "1.0"])
    with pytest.raises(
        ValueError,
        match=whole(
            "values: the design E.x=1.5, l23.max_rate=-1, b23.y=1 is not a valid geometry: "
            "max_rate[1]: -1 must be positive"
        ),
    ):
        f.geometry([1.5, -1.0, 1.0])


def test_the_named_scalars_are_set_and_nothing_else():
    fixed = GEO.without_l5()
    f = Family(fixed, ["E.x", "l23.max_rate", "b23.y", "l1.stroke.max"])
    g = f.geometry([1.7, 0.2, 1.25, 1.5])
    base, platform = fixed.base.copy(), fixed.platform.copy()
    stroke, rate = fixed.stroke.copy(), fixed.max_rate.copy()
    base[[0, 3], 0] = 1.7  # E: B1 and B4 together, without l5
    rate[[1, 2]] = 0.2
    platform[1, 1], platform[2, 1] = 1.25, -1.25  # mirrored in the x-z plane
    stroke[0, 1] = 1.5
    np.testing.assert_array_equal(g.base, base)
    np.testing.assert_array_equal(g.platform, platform)
    np.testing.assert_array_equal(g.stroke, stroke)
    np.testing.assert_array_equal(g.max_rate, rate)
    assert g.l5 is None


def test_the_actuators_data_and_l5_are_kept():
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    assert GEO.l5 is not None
    l5 = casing.L5(*GEO.l5.arrays(), max_force=[2e5, 1e5], stiffness=4e8)
    base = casing.Geometry(
        *GEO.arrays(),
        l5=l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
        joint_limits=0.9,
        leg_diameter=0.3,
    )
    g = Family(base, ["l5.stroke.max", "b14.x"]).geometry([0.5, 0.95])
    assert g.l5 is not None
    np.testing.assert_array_equal(g.l5.stroke, [GEO.l5.stroke[0], 0.5])
    np.testing.assert_array_equal(g.l5.anchor, GEO.l5.anchor)
    np.testing.assert_array_equal(g.l5.direction, GEO.l5.direction)
    assert g.l5.max_rate == GEO.l5.max_rate
    assert g.l5.max_force is not None and list(g.l5.max_force) == [2e5, 1e5]
    assert g.l5.stiffness == 4e8
    assert g.platform[0, 0] == g.platform[3, 0] == 0.95
    for name, want in base.actuator_data().items():
        got = g.actuator_data()[name]
        if want is None:
            assert got is None, name
        else:
            np.testing.assert_array_equal(got, want, err_msg=name)
    assert g.max_force is not None and g.joint_limits is not None
    # An l5 without data stays without.
    plain = Family(GEO, ["l5.stroke.max"]).geometry([0.5])
    assert plain.l5 is not None and plain.l5.max_force is None and plain.l5.stiffness is None
