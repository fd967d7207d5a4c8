"""``casing.dask.geometry_study`` without a cluster (``client=None``, the
local path of the same code), against the NumPy reference design by design
(found by mutation testing, docs/testing.md). The cluster path is
tests/dask/test_dask_cluster.py's."""

from __future__ import annotations

import numpy as np
import pytest
from reference import oscillator as ref

import casing

cd = pytest.importorskip("casing.dask")

GEO = casing.Geometry.default()


def scaled_platform(row):
    """The default platform scaled by row[0]."""
    return casing.Geometry(GEO.base, GEO.platform * row[0], GEO.stroke, GEO.max_rate, l5=GEO.l5)


def test_a_local_geometry_study_is_the_reference_design_by_design():
    params = np.array([[0.9], [1.0], [1.1]])
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(0.6, 1.0, 12), *np.deg2rad(rng.uniform(-12, 12, (3, 12)))])
    ds = cd.geometry_study(None, scaled_platform, params, poses, batch=2, threads=1)
    assert ds.attrs["source"] == "casing.dask.geometry_study"
    assert sorted(ds.data_vars) == sorted(
        ["reachable", "singular", "params", "poses"]
        + [f"{p}_{w}" for p in ("trans", "rot") for w in ("volume", "isotropy")]
    )
    assert ds["coordinate"].values.tolist() == ["z", "roll", "pitch", "yaw"]
    np.testing.assert_array_equal(ds["params"].values, params)
    np.testing.assert_array_equal(ds["poses"].values, poses)
    assert ds["params"].dims == ("design", "param") and ds["poses"].dims == ("pose", "coordinate")
    for d, row in enumerate(params):
        platform = GEO.platform * row[0]
        want = ref.manipulability(GEO.base, platform, GEO.stroke, GEO.max_rate, poses)
        np.testing.assert_array_equal(ds["reachable"].values[d], want["reachable"])
        np.testing.assert_array_equal(ds["singular"].values[d], want["singular"])
        for part in ("trans", "rot"):
            for what in ("volume", "isotropy"):
                v = ds[f"{part}_{what}"]
                assert v.dims == ("design", "pose")
                np.testing.assert_allclose(v.values[d], want[part][what], rtol=1e-12, atol=0)
    # the designs differ (the check above is not of one design three times)
    assert not np.array_equal(ds["rot_isotropy"].values[0], ds["rot_isotropy"].values[2])
