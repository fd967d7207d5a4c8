"""casing.dask.manipulability_grid: lazy blocks, bitwise the in-memory grid.

These run on Dask's local threaded scheduler; test_dask_cluster.py runs the
same graphs on a real LocalCluster.
"""

from __future__ import annotations

import dask
import dask.array as da
import numpy as np
import pytest
import xarray as xr
from helpers import one_singular_pose
from reference import design as design_ref

import casing
import casing.dask as cd

GEO = casing.Geometry.default()
# A small grid around the default workspace (9 × 21 × 21 × 31 there), cut
# into uneven blocks along every axis; wide enough in pitch that some poses
# are out of reach.
AXES = {
    "z": np.linspace(0.55, 1.05, 5),
    "roll": np.deg2rad(np.linspace(-12, 12, 7)),
    "pitch": np.deg2rad(np.linspace(-20, 20, 6)),
    "yaw": np.deg2rad(np.linspace(-15, 15, 9)),
}
CHUNKS = {"z": 2, "roll": 3, "pitch": 4, "yaw": 5}


def bits(a):
    a = np.asarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


def assert_bitwise(lazy: xr.Dataset, grid: casing.ManipulabilityGrid):
    """Every variable of the in-memory Dataset, bit for bit, and the ranges."""
    ref = grid.to_xarray()
    computed = lazy.compute()
    for name, var in ref.data_vars.items():
        got = computed[name]
        assert got.dims == var.dims, name
        assert got.dtype == var.dtype, name
        np.testing.assert_array_equal(bits(got.values), bits(var.values), err_msg=name)
    for name in ("z", "roll", "pitch", "yaw", "l5"):
        if name in ref.coords:
            np.testing.assert_array_equal(computed[name].values, ref[name].values)
    for key, value in ref.attrs.items():
        if key.endswith("_range"):
            np.testing.assert_array_equal(computed[key].values, value, err_msg=key)
        elif key != "source":
            assert computed.attrs[key] == value, key
    lazy_only = set(computed.data_vars) - set(ref.data_vars)
    assert all(n.endswith("_range") for n in lazy_only), lazy_only


def test_every_field_is_lazy_and_bitwise_the_in_memory_grid():
    ds = cd.manipulability_grid(GEO, **AXES, chunks=CHUNKS)
    assert all(isinstance(v.data, da.Array) for v in ds.data_vars.values())
    assert ds["trans_index"].data.numblocks == (3, 3, 2, 2)
    grid = casing.manipulability_grid(GEO, **AXES)
    # Some poses out of reach, some in: the normalisation set matters.
    assert 0 < grid.reachable.sum() < grid.reachable.size
    assert_bitwise(ds, grid)


def test_per_block_normalisation_would_differ():
    # Why the reduction: normalised per block, the index differs.
    grid = casing.manipulability_grid(GEO, **AXES, fields=["trans.index"])
    block = casing.manipulability_grid(GEO, **{**AXES, "z": AXES["z"][:2]}, fields=["trans.index"])
    diff = np.nanmax(np.abs(block.trans.index - grid.trans.index[:2]))
    assert diff > 1e-3


@pytest.mark.parametrize(
    "options",
    [
        {"normalize_over": "all"},
        {"constraint": "paper", "inputs": "with-l5"},
        {"l5": 0.05},
        {"l5": "best", "objective": "margin", "samples": 9},
        {"fields": ["trans.index", "rot.isotropy_norm"]},
        {"fields": ["rot.volume_norm", "singular", "lengths"], "normalize_over": "all"},
    ],
    ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()),
)
def test_options_are_bitwise_the_in_memory_grid(options):
    if options.get("l5") not in (None, "best"):
        options = {**options, "l5": GEO.l5.mid + options["l5"]}
    ds = cd.manipulability_grid(GEO, **AXES, chunks=CHUNKS, **options)
    assert_bitwise(ds, casing.manipulability_grid(GEO, **AXES, **options))


def test_an_l5_axis_is_a_fifth_chunked_dimension():
    l5 = GEO.l5.mid + np.linspace(-0.1, 0.1, 5)
    axes = {**AXES, "z": AXES["z"][:3]}
    ds = cd.manipulability_grid(GEO, **axes, l5=l5, chunks={"l5": 2, "roll": 4})
    assert ds["trans_index"].dims == ("z", "roll", "pitch", "yaw", "l5")
    assert ds["trans_index"].data.numblocks == (1, 2, 1, 1, 3)
    assert_bitwise(ds, casing.manipulability_grid(GEO, **axes, l5=l5))


def test_no_pose_in_the_normalisation_set():
    # Every pose out of reach: no range, every normalised value NaN, as in memory.
    axes = {**AXES, "z": [5.0, 6.0]}
    ds = cd.manipulability_grid(GEO, **axes, chunks={"roll": 2})
    grid = casing.manipulability_grid(GEO, **axes)
    assert grid.trans.volume_range is None
    assert np.isnan(ds["trans_volume_range"].values).all()
    for name in ("trans_index", "rot_volume_norm", "rot_isotropy_norm"):
        np.testing.assert_array_equal(bits(ds[name].values), bits(grid.to_xarray()[name].values))


def test_default_chunks_keep_blocks_bounded(monkeypatch):
    monkeypatch.setattr(cd.grid, "BLOCK_POSES", 100)
    ds = cd.manipulability_grid(GEO, **AXES, fields=["rot.index"])
    chunks = ds["rot_index"].data.chunksize
    assert int(np.prod(chunks)) <= 100
    assert chunks[-1] == len(AXES["yaw"])  # trailing axes whole
    assert_bitwise(ds, casing.manipulability_grid(GEO, **AXES, fields=["rot.index"]))


def test_zarr_round_trip(tmp_path):
    ds = cd.manipulability_grid(GEO, **AXES, chunks=CHUNKS)
    cd.to_zarr(ds, tmp_path / "grid.zarr")
    back = cd.open_zarr(tmp_path / "grid.zarr")
    assert back["lengths"].dims[-1] == "actuator"
    assert list(back["actuator"].values) == ["l1", "l2", "l3", "l4"]
    assert isinstance(back["trans_index"].data, da.Array)  # read lazily too
    assert_bitwise(back, casing.manipulability_grid(GEO, **AXES))


def reference_summary(geo, axes):
    """cd.summary's numbers by the NumPy reference over the full grid."""
    want = design_ref.grid_reductions(geo.base, geo.platform, geo.stroke, geo.max_rate, axes)
    return want, {
        p: {k: want[f"{p}.{k}"] for k in ("gci", "worst_isotropy")} for p in ("trans", "rot")
    }


@pytest.mark.parametrize("case", ["default", "singular"])
def test_reductions_match_numpy_on_the_full_grid(case):
    # "singular": one reachable pose on a singularity (helpers.one_singular_pose),
    # in a block with regular poses; it counts as 0 in the GCI and the worst
    # isotropy, and it is still a pose of the reachable fraction.
    geo, axes = (GEO, AXES) if case == "default" else one_singular_pose()
    chunks = CHUNKS if case == "default" else {"z": 2, "roll": 2, "pitch": 2, "yaw": 3}
    ds = cd.manipulability_grid(geo, **axes, chunks=chunks)
    want, parts = reference_summary(geo, axes)
    n = int(np.prod([len(v) for v in axes.values()]))
    s = cd.summary(ds)
    assert s.poses == n
    assert s["reachable_fraction"] == want["reachable_fraction"]
    assert float(cd.reachable_fraction(ds)) == want["reachable_fraction"]
    assert 0 < want["reachable_fraction"] < 1
    for part in ("trans", "rot"):
        gci, worst = parts[part]["gci"], parts[part]["worst_isotropy"]
        # The reference sums in another order: to rounding.
        assert s[f"{part}.gci"] == pytest.approx(gci, rel=1e-13, abs=0), part
        assert float(cd.gci(ds, part)) == pytest.approx(gci, rel=1e-13, abs=0), part
        assert s[f"{part}.worst_isotropy"] == pytest.approx(worst, rel=1e-13, abs=0), part
        assert float(cd.worst_isotropy(ds, part)) == s[f"{part}.worst_isotropy"], part
        assert isinstance(cd.gci(ds, part).data, da.Array)  # lazy until computed
        if case == "singular":
            assert worst == 0.0
    # The in-memory Dataset of the same grid (one block): the same reductions,
    # bit for bit, whatever the chunking (summary sums in the native order).
    memory = cd.summary(casing.manipulability_grid(geo, **axes).to_xarray())
    assert memory.reductions == s.reductions


def test_reductions_without_a_reachable_pose_are_nan():
    ds = cd.manipulability_grid(GEO, **{**AXES, "z": [5.0]}, fields=["reachable", "rot.isotropy"])
    assert float(cd.reachable_fraction(ds)) == 0.0
    assert np.isnan(float(cd.gci(ds, "rot"))) and np.isnan(float(cd.worst_isotropy(ds, "rot")))


def test_reductions_name_a_missing_field():
    ds = cd.manipulability_grid(GEO, **AXES, fields=["reachable"])
    with pytest.raises(ValueError, match="trans_isotropy"):
        cd.gci(ds, "trans")
    with pytest.raises(ValueError, match="part"):
        cd.worst_isotropy(ds, "arm")


def test_a_reduction_computes_only_the_raw_pass():
    # GCI needs isotropy and reachable only: no normalisation pass, no range.
    calls = []
    original = cd.blocks.Study.block

    def counting(self, location, fields):
        calls.append(tuple(fields))
        return original(self, location, fields)

    ds = cd.manipulability_grid(GEO, **AXES, chunks=CHUNKS)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cd.blocks.Study, "block", counting)
        with dask.config.set(scheduler="synchronous"):
            cd.gci(ds, "rot").compute()
    assert len(calls) == 3 * 3 * 2 * 2  # one native call per block
    assert all("rot.index" not in f for f in calls)


def test_arguments_are_checked_when_the_grid_is_built():
    with pytest.raises(ValueError, match="roll"):
        cd.manipulability_grid(GEO, **{**AXES, "roll": [0.0, 1.6]})
    with pytest.raises(ValueError, match="fields"):
        cd.manipulability_grid(GEO, **AXES, fields=["trans.idx"])
    with pytest.raises(ValueError, match="normalize_over"):
        cd.manipulability_grid(GEO, **AXES, normalize_over="some")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="chunks"):
        cd.manipulability_grid(GEO, **AXES, chunks={"x": 2})
    with pytest.raises(ValueError, match=r"chunks\['z'\]"):
        cd.manipulability_grid(GEO, **AXES, chunks={"z": 0})
    with pytest.raises(TypeError, match="chunks"):
        cd.manipulability_grid(GEO, **AXES, chunks=4)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="fields"):
        cd.manipulability_grid(GEO, **AXES, fields="trans.index")
    with pytest.raises(TypeError, match="Geometry"):
        cd.manipulability_grid("default", **AXES)  # type: ignore[arg-type]
