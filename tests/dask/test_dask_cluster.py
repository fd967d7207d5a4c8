"""casing.dask on a real dask.distributed LocalCluster: two worker processes.

The cluster is started here, once for the module, and closed at its end.
"""

from __future__ import annotations

import os
import signal
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from reference import design as design_ref

import casing
import casing.dask as cd

distributed = pytest.importorskip("distributed")

GEO = casing.Geometry.default()
AXES = {
    "z": np.linspace(0.55, 1.05, 4),
    "roll": np.deg2rad(np.linspace(-12, 12, 5)),
    "pitch": np.deg2rad(np.linspace(-20, 20, 6)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 7)),
}


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        # Any free port: 8787 may be another cluster's on a shared machine.
        dashboard_address="127.0.0.1:0",
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def bits(a):
    a = np.asarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


def scaled_platform(row):
    """A design family for the tests: the default platform scaled by row[0]."""
    return casing.Geometry(GEO.base, GEO.platform * row[0], GEO.stroke, GEO.max_rate, l5=GEO.l5)


def per_design_summary(params, poses, threads=1):
    """For each design: reachable count, summed isotropy of both parts."""
    out = []
    for row in params:
        m = casing.manipulability(scaled_platform(row), poses, threads=threads)
        iso = [np.where(np.isfinite(p.isotropy), p.isotropy, 0.0) for p in (m.trans, m.rot)]
        out.append([m.reachable.sum(), *(float(np.sum(i[m.reachable])) for i in iso)])
    return np.array(out)


def dying_once(marker, batch_first_row, fn):
    """``fn``, except that the worker running the batch starting with
    ``batch_first_row`` kills its own process the first time."""

    def run(params, *args):
        if params[0, 0] == batch_first_row and not Path(marker).exists():
            Path(marker).write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
        return fn(params, *args)

    return run


def test_the_lazy_grid_on_the_cluster_is_bitwise_the_in_memory_grid(client, tmp_path):
    ds = cd.manipulability_grid(GEO, **AXES, chunks={"z": 1, "pitch": 4}, threads=1)
    grid = casing.manipulability_grid(GEO, **AXES).to_xarray()
    computed = client.compute(ds).result()
    for name, var in grid.data_vars.items():
        np.testing.assert_array_equal(bits(computed[name]), bits(var), err_msg=name)
    # Written to Zarr by the workers, read back and reduced lazily.
    cd.to_zarr(ds, tmp_path / "grid.zarr")
    back = cd.open_zarr(tmp_path / "grid.zarr")
    np.testing.assert_array_equal(bits(back["rot_index"]), bits(grid["rot_index"]))
    # Reduced on the workers, against the NumPy reference of the full grid.
    want = design_ref.grid_reductions(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, AXES)
    s = client.compute(cd.gci(back, "rot")).result()
    assert float(s) == pytest.approx(want["rot.gci"], rel=1e-13, abs=0)
    summary = cd.summary(back)
    assert summary["reachable_fraction"] == want["reachable_fraction"]
    for part in ("trans", "rot"):
        for key in ("gci", "worst_isotropy"):
            got, ref = summary[f"{part}.{key}"], want[f"{part}.{key}"]
            assert got == pytest.approx(ref, rel=1e-13, abs=0), (part, key)


def test_a_geometry_study_on_the_cluster_is_bitwise_the_local_one(client):
    params = np.linspace(0.9, 1.1, 7)[:, None]
    rng = np.random.default_rng(3)
    poses = np.column_stack(
        [
            rng.uniform(0.6, 1.0, 50),
            *(np.deg2rad(rng.uniform(-12, 12, (3, 50)))),
        ]
    )
    remote = cd.geometry_study(client, scaled_platform, params, poses, batch=2, threads=1)
    local = cd.geometry_study(None, scaled_platform, params, poses, batch=2, threads=1)
    xr.testing.assert_identical(remote, local)
    for name in local.data_vars:
        np.testing.assert_array_equal(bits(remote[name]), bits(local[name]), err_msg=name)
    # The local path is casing.manipulability design by design.
    m = casing.manipulability(scaled_platform(params[4]), poses)
    np.testing.assert_array_equal(bits(local["rot_isotropy"][4]), bits(m.rot.isotropy))
    assert remote["trans_volume"].dims == ("design", "pose")


def test_map_batches_gathers_forward_kinematics_in_order(client):
    params = np.linspace(0.95, 1.05, 5)[:, None]
    poses = np.array([[0.8, 0.02, -0.03, 0.05], [0.75, -0.04, 0.01, -0.1]])

    def fk_of(params, poses):
        out = []
        for row in params:
            g = scaled_platform(row)
            out.append(casing.forward_kinematics(g, casing.inverse_kinematics(g, poses)).poses)
        return np.stack(out)

    got = cd.map_batches(client, fk_of, params, batch=2, args=(poses,))
    want = fk_of(params, poses)
    assert got.shape == (5, 2, 4)
    np.testing.assert_array_equal(bits(got), bits(want))
    np.testing.assert_allclose(got, np.broadcast_to(poses, got.shape), atol=1e-9)


def test_a_worker_killed_mid_sweep_changes_nothing(client, tmp_path):
    params = np.linspace(0.9, 1.1, 12)[:, None]
    rng = np.random.default_rng(7)
    poses = np.column_stack(
        [rng.uniform(0.6, 1.0, 20_000), *(np.deg2rad(rng.uniform(-12, 12, (3, 20_000))))]
    )
    before = set(client.run(os.getpid).values())
    marker = tmp_path / "killed"
    fn = dying_once(str(marker), params[6, 0], per_design_summary)
    got = cd.map_batches(client, fn, params, batch=2, args=(poses,))
    # The batch's worker did die, mid-sweep, and the nanny replaced it.
    assert marker.exists()
    assert int(marker.read_text()) in before
    client.wait_for_workers(2, timeout=60)
    after = set(client.run(os.getpid).values())
    assert int(marker.read_text()) not in after
    want = per_design_summary(params, poses)
    np.testing.assert_array_equal(bits(got), bits(want))


def test_client_map_is_an_optimisers_parallel_map(client):
    from scipy.optimize import differential_evolution

    def cost(x):
        # Minus the rotational isotropy at the neutral pose of a scaled platform.
        m = casing.manipulability(scaled_platform(x), [0.8, 0.0, 0.0, 0.0], threads=1)
        return -float(m.rot.isotropy)

    mapper = cd.ClientMap(client, batch=3)
    assert mapper(abs, [-1, 2, -3, 4, -5]) == [1, 2, 3, 4, 5]
    assert mapper(abs, []) == []
    kw = {"bounds": [(0.8, 1.2)], "seed": 1, "maxiter": 3, "popsize": 4, "polish": False}
    remote = differential_evolution(cost, workers=mapper, updating="deferred", **kw)
    local = differential_evolution(cost, workers=map, updating="deferred", **kw)
    assert remote.x[0] == local.x[0] and remote.fun == local.fun


def test_a_batch_that_raises_names_its_error(client):
    def broken(params):
        raise ValueError(f"design {params[0, 0]} is broken")

    with pytest.raises(ValueError, match="is broken"):
        cd.map_batches(client, broken, np.ones((3, 1)), batch=1, retries=0)


def test_map_batches_refuses_dask_items_and_bad_batches(client):
    import dask.array as da

    with pytest.raises(TypeError, match="items is a dask collection"):
        cd.map_batches(client, len, da.ones((4, 2)), batch=2)
    with pytest.raises(ValueError, match="batch"):
        cd.map_batches(client, len, np.ones((4, 2)), batch=0)
    with pytest.raises(TypeError, match="fn"):
        cd.map_batches(client, 3, np.ones((4, 2)), batch=1)  # type: ignore[arg-type]


# ------------------------------------------------- design sweeps and the optimiser

from casing.design import Family, design_sweep, optimize_geometry  # noqa: E402

DESIGN_AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.deg2rad(np.linspace(-10, 10, 5)),
    "pitch": np.deg2rad(np.linspace(-10, 10, 5)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 5)),
}


def test_a_design_sweep_on_the_cluster_is_bitwise_the_local_one(client):
    family = Family(GEO, ["E.x", "l3.stroke.min"])
    values = np.column_stack([np.linspace(1.3, 1.8, 9), np.full(9, 0.45)])
    values[4, 1] = 5.0  # not a valid geometry: min > max
    ref = casing.manipulability_grid(GEO, **DESIGN_AXES)
    kw = dict(DESIGN_AXES, ranges=ref.ranges, by_z=True, invalid="nan", threads=1)
    local = design_sweep(family, values, **kw)
    remote = design_sweep(family, values, client=client, batch=2, **kw)
    np.testing.assert_array_equal(
        remote.reductions.view(np.uint64), local.reductions.view(np.uint64)
    )
    np.testing.assert_array_equal(remote.by_z.view(np.uint64), local.by_z.view(np.uint64))
    np.testing.assert_array_equal(remote.valid, local.valid)
    assert remote.errors == local.errors and not remote.valid[4]
    # invalid="raise" names the row of the whole batch, as the local path does
    with pytest.raises(ValueError, match=r"^values\[4\]: .*l3.stroke.min=5") as got:
        design_sweep(family, values, client=client, batch=2, **{**kw, "invalid": "raise"})
    with pytest.raises(ValueError, match=r"^values\[4\]: ") as want:
        design_sweep(family, values, **{**kw, "invalid": "raise"})
    assert str(got.value) == str(want.value)


def test_the_optimiser_on_the_cluster_is_the_local_run(client):
    family = Family(GEO, ["E.x"])
    kw = dict(
        DESIGN_AXES,
        objective="rot.gci",
        constraints={"reachable_fraction": 0.5},
        seed=3,
        popsize=6,
        maxiter=4,
        threads=1,
    )
    local = optimize_geometry(family, [(1.3, 1.8)], **kw)
    remote = optimize_geometry(family, [(1.3, 1.8)], client=client, **kw)
    np.testing.assert_array_equal(remote.values, local.values)
    assert remote.objective == local.objective
    np.testing.assert_array_equal(remote.history, local.history)


def test_client_only_options_are_refused_without_a_client():
    family = Family(GEO, ["E.x"])
    with pytest.raises(ValueError, match="batch= is the designs per task"):
        design_sweep(family, [1.5], batch=2, **DESIGN_AXES)
