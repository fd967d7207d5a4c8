"""Dask arrays given to the in-memory functions are refused, never computed."""

from __future__ import annotations

import subprocess
import sys

import dask
import dask.array as da
import numpy as np
import pytest
import xarray as xr

import casing

GEO = casing.Geometry.default()
ARM = casing.ParallelDriveArm.realisable()


def _never(shape):
    raise AssertionError("a dask input was computed")


def lazy(shape):
    """A dask array that fails if anything computes it."""
    return da.from_delayed(dask.delayed(_never)(shape), shape=shape, dtype=np.float64)


POSES = np.array([[0.8, 0.01, -0.02, 0.03]] * 3)
LENGTHS = casing.inverse_kinematics(GEO, POSES)
Q = np.zeros((2, 3))

CALLS = {
    "inverse_kinematics": ("poses", lambda x: casing.inverse_kinematics(GEO, x), (3, 4)),
    "inverse_kinematics l5": (
        "l5",
        lambda x: casing.inverse_kinematics(GEO, POSES, l5=x),
        (3,),
    ),
    "jacobians": ("poses", lambda x: casing.jacobians(GEO, x), (3, 4)),
    "manipulability": ("poses", lambda x: casing.manipulability(GEO, x), (3, 4)),
    "ellipsoid": ("pose", lambda x: casing.ellipsoid(GEO, x), (4,)),
    "rotation": ("roll", lambda x: casing.rotation(x, 0.0, 0.0), (3,)),
    "manipulability_grid": ("z", lambda x: casing.manipulability_grid(GEO, z=x), (3,)),
    "manipulability_grid l5": (
        "l5",
        lambda x: casing.manipulability_grid(GEO, z=0.8, l5=x),
        (3,),
    ),
    "forward_kinematics": ("lengths", lambda x: casing.forward_kinematics(GEO, x), (3, 4)),
    "forward_kinematics initial": (
        "initial",
        lambda x: casing.forward_kinematics(GEO, LENGTHS, initial=x),
        (3, 4),
    ),
    "best_l5": ("poses", lambda x: casing.best_l5(GEO, x), (3, 4)),
    "Geometry": (
        "base",
        lambda x: casing.Geometry(x, GEO.platform, GEO.stroke, GEO.max_rate),
        (4, 3),
    ),
    "arm.mass_matrix": ("q", lambda x: ARM.mass_matrix(x), (2, 3)),
    "arm.coriolis": ("qd", lambda x: ARM.coriolis(Q, x), (2, 3)),
    "arm.gravity": ("q", lambda x: ARM.gravity(x), (2, 3)),
    "arm.inverse_dynamics": ("qdd", lambda x: ARM.inverse_dynamics(Q, Q, x), (2, 3)),
    "arm.forward_dynamics": ("tau", lambda x: ARM.forward_dynamics(Q, Q, x), (2, 3)),
}


@pytest.mark.parametrize("case", sorted(CALLS))
def test_a_dask_array_is_refused_by_name_without_being_computed(case):
    name, call, shape = CALLS[case]
    with pytest.raises(TypeError, match=rf"^{name} is a dask array.*\.compute\(\).*casing\.dask"):
        call(lazy(shape))


def test_an_xarray_object_backed_by_dask_is_refused_but_not_one_in_memory():
    backed = xr.DataArray(lazy((3, 4)), dims=("pose", "coordinate"))
    with pytest.raises(TypeError, match="poses is a dask array"):
        casing.inverse_kinematics(GEO, backed)
    in_memory = xr.DataArray(POSES, dims=("pose", "coordinate"))
    np.testing.assert_array_equal(casing.inverse_kinematics(GEO, in_memory), LENGTHS)


def test_import_casing_does_not_import_dask():
    code = (
        "import sys, casing\n"
        "casing.manipulability_grid(casing.Geometry.default(), z=0.8)\n"
        "bad = sorted(m for m in ('dask', 'distributed', 'zarr', 'xarray') if m in sys.modules)\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
