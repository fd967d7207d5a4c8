"""Capability fields of the oscillator's grid (manipulability_grid(geometry,
fields=[...capability fields...])): one native pass of the general kernel,
equal bit for bit to the per-pose calls, the measures unchanged."""

from __future__ import annotations

import numpy as np
import pytest

import casing
from casing import capability_mechanism as cm

AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians([-10.0, 0.0, 10.0]),
    "pitch": np.radians([-8.0, 3.0]),
    "yaw": np.radians([-15.0, 0.0, 15.0]),
}


def machine(**extra) -> casing.Geometry:
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    l5 = casing.L5(
        g.l5.anchor,
        g.l5.direction,
        g.l5.stroke,
        g.l5.max_rate,
        max_force=(3e6, 2e6),
        stiffness=5e8,
    )
    data = {
        "max_force": c.max_force,
        "stiffness": c.stiffness,
        "joint_limits": 0.9,
        "leg_diameter": 0.3,
    }
    data.update(extra)
    return casing.Geometry(*g.arrays(), l5=l5, **data)


def poses() -> np.ndarray:
    return np.stack(np.meshgrid(*AXES.values(), indexing="ij"), axis=-1)


def test_fields_equal_the_per_pose_calls_bit_for_bit():
    geo = machine()
    asked = ["trans.index", "rot.volume", "reachable", *casing.CAPABILITY_FIELDS]
    g = casing.manipulability_grid(geo, fields=asked, **AXES)
    plain = casing.manipulability_grid(geo, **AXES)
    np.testing.assert_array_equal(g.trans.index, plain.trans.index)
    np.testing.assert_array_equal(g.rot.volume, plain.rot.volume)
    np.testing.assert_array_equal(g.reachable, plain.reachable)
    assert g.lengths is None and g.rot.index is None
    assert g.rot.volume_range == plain.rot.volume_range
    cap = g.capability
    assert cap is not None and set(cap) == set(casing.CAPABILITY_FIELDS)
    p = poses()
    mech = cm.oscillator_mechanism(geo)
    for name in ("torque", "push", "pull"):
        for who in (geo, mech):
            fc = casing.force_capability(who, p, name)
            np.testing.assert_array_equal(cap[name], fc.capability, err_msg=name)
            np.testing.assert_array_equal(cap[f"{name}_binding"], fc.binding, err_msg=name)
    for who in (geo, mech):
        s = casing.stiffness(who, p)
        np.testing.assert_array_equal(cap["trans_stiffness"], s.trans)
        np.testing.assert_array_equal(cap["rot_stiffness"], s.rot)
    lim = casing.limits(mech, p)
    np.testing.assert_array_equal(cap["feasible"], lim.feasible)
    np.testing.assert_array_equal(cap["limit_margin"], lim.margin)
    np.testing.assert_array_equal(cap["limit_binding"], lim.binding)
    # the oscillator's own limits (the legs by NumPy): the same flags and binding
    own = casing.limits(geo, p)
    np.testing.assert_array_equal(cap["feasible"], own.feasible)
    np.testing.assert_array_equal(cap["limit_binding"], own.binding)
    np.testing.assert_allclose(cap["limit_margin"], own.margin, rtol=1e-12)
    grid = casing.capability_grid(geo, **AXES)
    np.testing.assert_array_equal(grid.torque, cap["torque"])
    np.testing.assert_array_equal(grid.feasible, cap["feasible"])


def test_with_l5_and_an_l5_position():
    geo = machine()
    p = poses()
    g = casing.manipulability_grid(
        geo, fields=["torque", "rot_stiffness"], inputs="with-l5", l5=0.3, **AXES
    )
    fc = casing.force_capability(geo, p, "torque", inputs="with-l5", l5=0.3)
    np.testing.assert_array_equal(g.capability["torque"], fc.capability)
    s = casing.stiffness(geo, p, inputs="with-l5", l5=0.3)
    np.testing.assert_array_equal(g.capability["rot_stiffness"], s.rot)
    assert g.trans.volume is None and g.reachable is None


def test_only_the_fields_asked_for_and_their_data():
    geo = machine()
    g = casing.manipulability_grid(geo, fields=["push"], **AXES)
    assert set(g.capability) == {"push"}
    ds = g.to_xarray()
    assert ds["push"].attrs["units"] == "N" and ds["push"].dims == ("z", "roll", "pitch", "yaw")
    assert "capability.push" in repr(g)
    bare = casing.Geometry.default()
    with pytest.raises(ValueError, match="'torque' needs the geometry's max_force"):
        casing.manipulability_grid(bare, fields=["torque"], **AXES)
    with pytest.raises(ValueError, match="'feasible' needs the geometry's joint_limits"):
        casing.manipulability_grid(bare, fields=["feasible"], **AXES)
    with pytest.raises(ValueError, match="ranges: not with the capability fields"):
        casing.manipulability_grid(geo, fields=["push"], ranges=((0, 1, 0, 1), (0, 1, 0, 1)))
    with pytest.raises(ValueError, match="unknown field 'torq'"):
        casing.manipulability_grid(geo, fields=["push", "torq"], **AXES)
    with pytest.raises(MemoryError):
        casing.manipulability_grid(geo, fields=["push"], max_bytes=1000, **AXES)
    plain = casing.manipulability_grid(geo, fields=["trans.index"], **AXES)
    assert plain.capability is None
