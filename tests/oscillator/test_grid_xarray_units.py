"""The units of every variable and coordinate of a grid's Dataset, and its
bound coordinate, written out (found by mutation testing, docs/testing.md)."""

from __future__ import annotations

import numpy as np
import pytest
from reference import oscillator as ref

import casing

UNITS = {
    "lengths": "m",
    "stroke_margin": "m",
    "trans_singular_values": "m/s",
    "trans_volume": "m3/s3",
    "trans_isotropy": "1",
    "trans_index": "1",
    "trans_volume_range": "m3/s3",
    "trans_isotropy_range": "1",
    "rot_singular_values": "rad/s",
    "rot_volume": "rad3/s3",
    "rot_isotropy": "1",
    "rot_volume_range": "rad3/s3",
    "rot_isotropy_range": "1",
    "z": "m",
    "roll": "rad",
    "pitch": "rad",
    "yaw": "rad",
    "sigma": "1",
}


def test_every_unit_and_the_bounds_are_written_out():
    pytest.importorskip("xarray")
    grid = casing.manipulability_grid(
        casing.Geometry.default(), z=[0.7, 0.8], roll=[0.0, 0.1], pitch=0.0, yaw=[0.0]
    )
    ds = grid.to_xarray()
    for name, unit in UNITS.items():
        assert ds[name].attrs.get("units") == unit, name
    assert ds["bound"].values.tolist() == ["min", "max"]
    assert ds["stroke_binding"].attrs["flag_meanings"] == "l1 l2 l3 l4"
    assert np.array_equal(ds["roll"].values, [0.0, 0.1])


def test_a_one_value_l5_axis_counts_in_the_stroke_limits():
    # an l5 axis of one value is still an axis: l5 moves with the pose and
    # binds where it is nearer its stroke limit than any of l1..l4 (0.16 m
    # is 0.01 m above its lower limit of 0.15 m)
    geo = casing.Geometry.default()
    grid = casing.manipulability_grid(geo, z=[0.7, 0.9], roll=0.1, pitch=0.0, yaw=0.0, l5=[0.16])
    limits = grid.stroke_limits()
    assert limits.names == ("l1", "l2", "l3", "l4", "l5")
    want = ref.margin(geo.stroke, geo.l5.stroke, grid.lengths, 0.16)
    np.testing.assert_allclose(limits.margin, want, rtol=0, atol=1e-15)
    np.testing.assert_allclose(limits.margin, 0.01, rtol=1e-12)
    assert (limits.binding == 4).all()
