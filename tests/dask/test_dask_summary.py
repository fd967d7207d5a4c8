"""``casing.dask.summary`` is ``ManipulabilityGrid.summary``: the same keys
and counts, every value bit for bit, for any chunking."""

from __future__ import annotations

import numpy as np
import pytest

import casing

cd = pytest.importorskip("casing.dask")

GEO = casing.Geometry.default()
# 9 x 13 x 41 = 4797 poses per z slice: two native blocks of 4096 poses
AXES = {
    "z": np.linspace(0.6, 1.0, 5),
    "roll": np.deg2rad(np.linspace(-12, 12, 9)),
    "pitch": np.deg2rad(np.linspace(-12, 12, 13)),
    "yaw": np.deg2rad(np.linspace(-20, 20, 41)),
}


def bits(s: casing.GridSummary) -> dict[str, int]:
    return {k: int(np.float64(v).view(np.uint64)) for k, v in s.reductions.items()}


@pytest.mark.parametrize("chunks", [{"z": 1}, {"z": 2, "roll": 4, "yaw": 7}, {"pitch": 5}])
def test_summary_is_the_native_summary_bit_for_bit(chunks):
    grid = casing.manipulability_grid(GEO, **AXES)
    want = grid.summary()
    got = cd.summary(cd.manipulability_grid(GEO, **AXES, chunks=chunks))
    assert isinstance(got, casing.GridSummary)
    assert list(got.reductions) == list(want.reductions) == list(casing.REDUCTIONS)
    assert bits(got) == bits(want)
    assert (got.poses, got.reachable_count, got.reachable_singular_count) == (
        want.poses,
        want.reachable_count,
        want.reachable_singular_count,
    )
    assert bits(cd.summary(grid.to_xarray())) == bits(want)  # in memory too


def test_summary_without_the_index_or_a_reachable_pose():
    fields = ["reachable", "singular"] + [
        f"{p}.{f}" for p in ("trans", "rot") for f in ("singular_values", "volume", "isotropy")
    ]
    grid = casing.manipulability_grid(GEO, **AXES, fields=fields)
    got = cd.summary(cd.manipulability_grid(GEO, **AXES, fields=fields, chunks={"z": 2}))
    assert np.isnan(got["rot.mean_index"]) and bits(got) == bits(grid.summary())
    far = {**AXES, "z": [5.0]}
    none = cd.summary(cd.manipulability_grid(GEO, **far, fields=fields))
    assert none["reachable_fraction"] == 0.0 and np.isnan(none["rot.gci"])
