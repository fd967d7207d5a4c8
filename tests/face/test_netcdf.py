"""Labelled data: ``to_xarray`` and the report's ``grid.nc``, read back with
netCDF4 directly (not through xarray) for the units, names and flags."""

from __future__ import annotations

import netCDF4
import numpy as np
import pytest
import xarray as xr
from reference import oscillator as ref

import casing
from casing.report.dataset import report_dataset, write_netcdf
from casing.report.workspace import Workspace

NAMES = ("front", "left", "rear", "right")


def named_geometry() -> casing.Geometry:
    d = casing.Geometry.default()
    return casing.Geometry(*d.arrays(), l5=d.l5, names=NAMES)


def small_grid(**kw):
    return casing.manipulability_grid(
        named_geometry(),
        z=[0.6, 0.8, 1.0],
        roll=np.deg2rad([-10.0, 0.0, 10.0]),
        pitch=np.deg2rad([-10.0, 10.0]),
        yaw=np.deg2rad([-15.0, 0.0, 15.0]),
        **kw,
    )


def test_every_variable_has_units_and_long_name():
    ds = small_grid().to_xarray()
    assert ds.attrs["Conventions"].startswith("CF-")
    for name, var in ds.variables.items():
        assert var.attrs.get("long_name"), name
        if name not in ("reachable", "singular", "actuator", "bound", "stroke_binding"):
            assert "units" in var.attrs, name
    assert ds["trans_singular_values"].attrs["units"] == "m/s"
    assert ds["rot_singular_values"].attrs["units"] == "rad/s"
    assert ds["trans_volume"].attrs["units"] == "m3/s3"
    assert ds["rot_volume"].attrs["units"] == "rad3/s3"
    assert ds["trans_index"].attrs["units"] == "1"
    assert ds["lengths"].attrs["units"] == "m"
    assert ds["roll"].attrs["units"] == "rad"
    assert list(ds["actuator"].values) == list(NAMES)
    assert casing.Geometry.from_toml(ds.attrs["geometry_toml"]).names == NAMES
    assert ds.attrs["constraint"] == "exact"


def test_netcdf_round_trip_read_with_netcdf4(tmp_path):
    grid = small_grid()
    path = tmp_path / "grid.nc"
    write_netcdf(report_dataset(grid, geometry_source="x", workspace=Workspace.default()), path)
    with netCDF4.Dataset(path) as nc:
        assert nc.Conventions.startswith("CF-")
        geo = casing.Geometry.from_toml(nc.geometry_toml)
        assert geo == grid.geometry and geo.names == NAMES
        for flag in ("reachable", "singular"):
            v = nc[flag]
            v.set_auto_maskandscale(False)
            assert v.dtype == np.int8
            assert list(v.flag_values) == [0, 1] and v.flag_meanings == "false true"
            np.testing.assert_array_equal(v[:].astype(bool), getattr(grid, flag))
        t = nc["trans_singular_values"]
        assert t.units == "m/s" and "translational" in t.long_name
        assert t.filters()["zlib"] and t.filters()["shuffle"]
        np.testing.assert_array_equal(np.ma.filled(t[:], np.nan), grid.trans.singular_values)
        assert nc["rot_volume"].units == "rad3/s3"
        assert [str(x) for x in nc["actuator"][:]] == list(NAMES)
    with xr.open_dataset(path) as back:
        assert back["reachable"].dtype == bool
        np.testing.assert_array_equal(back["reachable"].values, grid.reachable)
        np.testing.assert_array_equal(back["trans_index"].values, grid.trans.index)


def test_five_d_grid_labels_its_l5_axis():
    grid = casing.manipulability_grid(
        casing.Geometry.default(), z=0.8, roll=0.0, pitch=0.0, yaw=0.0, l5=[0.2, 0.3]
    )
    ds = grid.to_xarray()
    assert ds["l5"].attrs["units"] == "m" and ds["trans_index"].dims[-1] == "l5"


def test_stroke_limits_match_the_reference_margin():
    grid = small_grid()
    geo = grid.geometry
    limits = grid.stroke_limits()
    # l5 held at mid-stroke does not count; an l5 stroke of ±inf never binds
    want = ref.margin(geo.stroke, np.array([-np.inf, np.inf]), grid.lengths, 0.0)
    np.testing.assert_array_equal(limits.margin, want)
    assert limits.names == NAMES
    per = np.minimum(grid.lengths - geo.stroke[:, 0], geo.stroke[:, 1] - grid.lengths)
    np.testing.assert_array_equal(limits.binding, np.argmin(per, axis=-1))
    np.testing.assert_array_equal(limits.margin >= 0, grid.reachable)
    assert len(set(limits.binding.ravel().tolist())) > 1  # the grid is not trivial
    ds = grid.to_xarray()
    np.testing.assert_array_equal(ds["stroke_binding"].values, limits.binding)
    assert ds["stroke_binding"].attrs["flag_meanings"].split() == list(NAMES)
    assert ds["stroke_margin"].attrs["units"] == "m"


def test_stroke_limits_follow_the_l5_axis_and_the_best_l5():
    geo = casing.Geometry.default()
    l5 = np.array([0.16, 0.3, 0.44])
    grid = casing.manipulability_grid(geo, z=[0.7, 0.9], roll=0.1, pitch=0.0, yaw=0.0, l5=l5)
    got = grid.stroke_limits().margin
    want = ref.margin(geo.stroke, geo.l5.stroke, grid.lengths, l5)
    np.testing.assert_array_equal(got, want)
    best = casing.manipulability_grid(geo, z=[0.7, 0.9], roll=0.1, pitch=0.0, yaw=0.0, l5="best")
    at = np.where(np.isnan(best.best_l5), geo.l5.mid, best.best_l5)
    np.testing.assert_array_equal(
        best.stroke_limits().margin, ref.margin(geo.stroke, geo.l5.stroke, best.lengths, at)
    )


def test_stroke_limits_need_lengths():
    grid = casing.manipulability_grid(casing.Geometry.default(), z=0.8, fields=["trans.index"])
    with pytest.raises(ValueError, match="lengths"):
        grid.stroke_limits()
    assert "stroke_margin" not in grid.to_xarray()
