"""The normalisation ranges are stored the same way in the lazy and the
in-memory Datasets: variables ``<part>_<what>_range`` over ``bound``."""

from __future__ import annotations

import numpy as np
import pytest

import casing

cd = pytest.importorskip("casing.dask")

GEO = casing.Geometry.default()
AXES = {
    "z": np.linspace(0.7, 0.9, 3),
    "roll": np.deg2rad(np.linspace(-5, 5, 3)),
    "pitch": np.deg2rad(np.linspace(-5, 5, 3)),
    "yaw": np.deg2rad(np.linspace(-5, 5, 4)),
}


def test_ranges_are_variables_over_bound_in_both():
    grid = casing.manipulability_grid(GEO, **AXES)
    ref = grid.to_xarray()
    lazy = cd.manipulability_grid(GEO, **AXES, chunks={"z": 2}).compute()
    for part in ("trans", "rot"):
        for what in ("volume", "isotropy"):
            name = f"{part}_{what}_range"
            assert ref[name].dims == lazy[name].dims == ("bound",)
            want = getattr(getattr(grid, part), f"{what}_range")
            np.testing.assert_array_equal(ref[name].values, want)
            np.testing.assert_array_equal(lazy[name].values, ref[name].values)
            assert ref.attrs[name] == list(want)  # kept, for readers of earlier files
    assert list(ref["bound"].values) == list(lazy["bound"].values) == ["min", "max"]
