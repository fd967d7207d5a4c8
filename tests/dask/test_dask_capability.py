"""Capability fields in casing.dask: the lazy grid of the oscillator and of
a hexapod with fields=[..., "torque", ...] on a real LocalCluster, every
variable (values, dtypes, labels) bitwise the in-memory grid's, and its
summary's capability reductions bitwise ManipulabilityGrid.summary's and
equal to the linear programmes of the references over the feasible poses.

The cluster is started here, once for the module, and closed at its end."""

from __future__ import annotations

import numpy as np
import pytest
from reference import capability as cref
from reference import mechanism as mref
from reference import mechanism_capability as mcref

import casing

cd = pytest.importorskip("casing.dask")
distributed = pytest.importorskip("distributed")

DEG = np.pi / 180
CAP = list(casing.CAPABILITY_FIELDS)
AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.radians([-10.0, 0.0, 10.0]),
    "pitch": np.radians([-8.0, 3.0]),
    "yaw": np.radians([-15.0, 0.0, 15.0]),
}
HEX_AXES = {
    "x": [-0.05, 0.04],
    "y": 0.02,
    "z": [1.1, 1.3],
    "roll": [-0.05, 0.05],
    "pitch": 0.03,
    "yaw": [-0.1, 0.0, 0.12],
}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address="127.0.0.1:0",
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def oscillator() -> casing.Geometry:
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    return casing.Geometry(
        *g.arrays(),
        l5=g.l5,
        max_force=c.max_force,
        stiffness=c.stiffness,
        joint_limits=0.9,
        leg_diameter=0.3,
    )


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * DEG,
        15 * DEG,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        leg_diameter=0.08,
        max_force=(2.0e5, 1.2e5),
        stiffness=1.5e8,
        joint_limits=(0.7, 0.6),
    )


def bits(a):
    a = np.asarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


def assert_bitwise(lazy, ref) -> None:
    got = lazy.compute()
    for name in ref.data_vars:
        if name.endswith("_range"):  # lazy variables of the lazy grid only
            continue
        assert got[name].dtype == ref[name].dtype, name
        np.testing.assert_array_equal(bits(got[name].values), bits(ref[name].values), name)
        assert {k: str(v) for k, v in got[name].attrs.items()} == {
            k: str(v) for k, v in ref[name].attrs.items()
        }, name


def test_the_oscillators_capability_fields_on_the_cluster(client):
    geo = oscillator()
    fields = [*casing.FIELDS, *CAP]
    lazy = cd.manipulability_grid(geo, fields=fields, chunks={"z": 2}, **AXES)
    grid = casing.manipulability_grid(geo, fields=fields, **AXES)
    assert all(isinstance(lazy[f].data, __import__("dask").array.Array) for f in CAP)
    assert_bitwise(lazy, grid.to_xarray())
    assert lazy["torque"].attrs["units"] == "N m"
    got, want = cd.summary(lazy), grid.summary()
    assert list(got.reductions) == list(want.reductions)
    assert {k: bits(v) for k, v in got.reductions.items()} == {
        k: bits(v) for k, v in want.reductions.items()
    }
    # the smallest push over the feasible poses: the linear programme's
    feasible = grid.capability["feasible"]
    assert 0 < feasible.sum() < feasible.size
    push = [
        cref.lp_capability(
            cref.force_map(geo.base, geo.platform, grid.pose(i))[0],
            geo.max_force[:, 0],
            geo.max_force[:, 1],
            [-1.0, 0.0, 0.0, 0.0],
        )[0]
        for i in zip(*np.nonzero(feasible), strict=True)
    ]
    assert got["min_push"] == pytest.approx(min(push), rel=1e-8)
    assert got["feasible_fraction"] == feasible.sum() / feasible.size


def test_a_hexapods_capability_fields_on_the_cluster(client):
    m = hexapod()
    lazy = cd.manipulability_grid(m, fields=CAP, chunks={"x": 1, "yaw": 2}, **HEX_AXES)
    grid = casing.manipulability_grid(m, fields=CAP, **HEX_AXES)
    ref = grid.to_xarray()
    assert list(lazy.data_vars) == list(ref.data_vars)
    assert_bitwise(lazy, ref)
    got = cd.summary(lazy)
    assert {k: bits(v) for k, v in got.reductions.items()} == {
        k: bits(v) for k, v in cd.summary(ref).reductions.items()
    }
    ok = grid.capability["feasible"]
    coords = np.stack(
        np.meshgrid(*(np.atleast_1d(HEX_AXES[c]) for c in m.coordinates), indexing="ij"), axis=-1
    )
    torques = []
    for q in coords[ok]:
        a = mcref.stewart_map(m.base, m.platform, q)
        r, _ = mref.stewart_pose(q)
        axis = np.concatenate([np.zeros(3), r[:, 2]])
        push, pull = m.max_force[:, 0], m.max_force[:, 1]
        torques.append(min(mcref.lp_capability(a, push, pull, d) for d in (axis, -axis)))
    assert got["min_torque"] == pytest.approx(min(torques), rel=1e-7)
    assert np.isfinite(got["min_pull"]) and got["min_pull"] > 0


def test_bad_capability_fields_are_refused_now():
    t = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, max_force=(1e4, 6e3))
    axes = {"z": [0.7, 0.9], "roll": 0.0, "pitch": 0.0}
    with pytest.raises(ValueError, match="'torque': a rps3 machine has no rotation"):
        cd.manipulability_grid(t, fields=["torque"], **axes)
    with pytest.raises(ValueError, match="unknown field 'torq'"):
        cd.manipulability_grid(t, fields=["torq"], **axes)
    with pytest.raises(ValueError, match="'stiffness' needs|needs the machine's stiffness"):
        cd.manipulability_grid(t, fields=["rot_stiffness"], **axes)
    with pytest.raises(ValueError, match="not with the capability fields"):
        cd.manipulability_grid(oscillator(), fields=["push"], l5=[0.2, 0.3], **AXES)
