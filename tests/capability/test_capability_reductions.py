"""The capability reductions over poses (``capability_mechanism.reduce_fields``:
a singular pose holds nothing and counts 0) and the message of missing
actuator data written out whole (found by mutation testing, docs/testing.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from helpers import one_singular_pose

import casing
from casing import capability_mechanism as cm
from casing.mechanism import Guide


def test_the_reductions_by_hand():
    ok = np.array([True, True, False, True])
    fields = {
        "torque": np.array([5.0, np.nan, -1.0, 3.0]),  # NaN: a singular pose, counts 0
        "push": np.array([2.0, 4.0, 0.5, 1.0]),  # 0.5 is not among ok
        "pull": None,
        "trans_stiffness": np.array([7.0, 8.0, 9.0, 6.0]),
    }
    got = cm.reduce_fields(fields, ok)
    assert list(got) == [name for name, _, _ in cm.REDUCTIONS]
    assert got["feasible_fraction"] == 0.75
    assert got["min_torque"] == 0.0
    assert got["min_push"] == 1.0
    assert got["trans.min_stiffness"] == 6.0
    assert np.isnan(got["min_pull"]) and np.isnan(got["rot.min_stiffness"])
    none = cm.reduce_fields(fields, np.zeros(4, dtype=bool))
    assert none["feasible_fraction"] == 0.0 and np.isnan(none["min_torque"])


def test_a_reachable_singular_pose_holds_nothing():
    geo, axes = one_singular_pose()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    geo = casing.Geometry(*geo.arrays(), max_force=c.max_force, stiffness=c.stiffness)
    s = casing.capability_summary(geo, **axes)
    # 117 of the 135 poses are reachable (helpers.one_singular_pose), one of
    # them singular: it holds no torque and has no rotational stiffness
    assert s["feasible_fraction"] == 117 / 135
    assert s["min_torque"] == 0.0 and s["rot.min_stiffness"] == 0.0
    # without the singular z (0.3 m) every reachable pose holds some torque
    rest = casing.capability_summary(geo, **{**axes, "z": axes["z"][1:]})
    assert rest["min_torque"] > 0.0 and rest["rot.min_stiffness"] > 0.0


def test_missing_actuator_data_is_named_whole():
    # the geometry's l5, and a Mechanism's guide: the keyword to give named
    # without its owner's prefix
    geo = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    no_l5_force = casing.Geometry(*geo.arrays(), l5=geo.l5, max_force=c.max_force)
    want = (
        "force_capability with inputs='with-l5' needs the geometry's l5.max_force, which it "
        "does not have: give L5(..., max_force=...) or the key in its file"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        casing.force_capability(no_l5_force, [0.8, 0.0, 0.0, 0.0], "push", inputs="with-l5")
    j = geo.l5
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    m = casing.Mechanism(
        "casing-oscillator",
        geo.base,
        geo.platform,
        geo.stroke,
        geo.max_rate,
        guides=[guide],
        max_force=(2e5, 1.2e5),
    )
    want = (
        "force_capability with inputs='with-guides' needs the machine's guide.max_force, "
        "which it does not have: give Guide(..., max_force=...) or the key in its file"
    )
    with pytest.raises(ValueError, match=f"^{re.escape(want)}$"):
        casing.force_capability(m, [0.8, 0.0, 0.0, 0.0], "push", inputs="with-guides")
