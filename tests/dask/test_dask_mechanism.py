"""casing.dask for a Mechanism: the lazy grid over any task axes bitwise the
in-memory MechanismGrid (every kind, both normalisation sets, uneven
blocks), its reductions bitwise the in-memory Dataset's, on the threaded
scheduler and on a real LocalCluster; bad arguments refused now."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
import xarray as xr

import casing
import casing.dask as cd
from casing.mechanism import Guide

distributed = pytest.importorskip("distributed")


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=[0.1, 0.11, 0.12, 0.1, 0.09, 0.1]
    )


def oscillator() -> casing.Mechanism:
    geo = casing.Geometry.default()
    j = geo.l5
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    return casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )


CASES = {
    "stewart": (
        hexapod,
        {
            "x": np.linspace(-0.1, 0.1, 3),
            "y": 0.02,
            "z": np.linspace(0.9, 1.6, 5),
            "roll": np.linspace(-0.3, 0.3, 4),
            "pitch": np.linspace(-0.2, 0.2, 3),
            "yaw": np.linspace(-0.5, 0.5, 7),
        },
        {"x": 2, "z": 2, "roll": 3, "yaw": 4},
    ),
    "rps3": (
        lambda: casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1),
        {
            "z": np.linspace(0.5, 1.3, 7),
            "roll": np.linspace(-0.6, 0.6, 9),
            "pitch": np.linspace(-0.6, 0.6, 8),
        },
        {"z": 3, "roll": 4, "pitch": 5},
    ),
    "casing-oscillator": (
        oscillator,
        {
            "z": np.linspace(0.55, 1.05, 5),
            "roll": np.deg2rad(np.linspace(-12, 12, 7)),
            "pitch": np.deg2rad(np.linspace(-20, 20, 6)),
            "yaw": np.deg2rad(np.linspace(-15, 15, 5)),
        },
        {"z": 2, "roll": 3, "pitch": 4},
    ),
}


def bits(a):
    a = np.asarray(a)
    return a.view(np.uint64) if a.dtype == np.float64 else a


def assert_bitwise(lazy: xr.Dataset, ref: xr.Dataset, ordered: bool = True) -> None:
    computed = lazy.compute()
    if ordered:
        assert list(computed.data_vars) == list(ref.data_vars)
    assert set(computed.data_vars) == set(ref.data_vars)
    for name, var in ref.data_vars.items():
        got = computed[name]
        assert got.dims == var.dims and got.dtype == var.dtype, name
        assert got.attrs == var.attrs, name
        np.testing.assert_array_equal(bits(got.values), bits(var.values), err_msg=name)
    for name in ref.coords:
        np.testing.assert_array_equal(computed[name].values, ref[name].values)
        assert computed[name].attrs == ref[name].attrs
    assert computed.attrs == {**ref.attrs, "source": "casing.dask.manipulability_grid"}


@pytest.mark.parametrize("kind", list(CASES))
@pytest.mark.parametrize("over", ["reachable", "all"])
def test_the_lazy_grid_is_bitwise_the_in_memory_grid(kind, over):
    make, axes, chunks = CASES[kind]
    m = make()
    lazy = cd.manipulability_grid(m, **axes, chunks=chunks, normalize_over=over)
    assert all(v.chunks is not None for v in lazy.data_vars.values())
    ref = casing.manipulability_grid(m, **axes, normalize_over=over)
    assert 0 < ref.reachable.mean() < 1  # both sets differ: the test can tell
    assert_bitwise(lazy, ref.to_xarray())
    # One block: the same bits.
    assert_bitwise(cd.manipulability_grid(m, **axes, normalize_over=over), ref.to_xarray())


def test_blocks_of_one_pose():
    m = CASES["rps3"][0]()
    axes = {"z": [0.6, 0.9, 1.2], "roll": [-0.5, 0.0, 0.4], "pitch": [-0.6, 0.1, 0.5]}
    lazy = cd.manipulability_grid(m, **axes, chunks=dict.fromkeys(m.coordinates, 1))
    ref = casing.manipulability_grid(m, **axes)
    assert 0 < ref.reachable.mean() < 1
    assert_bitwise(lazy, ref.to_xarray())


def test_a_mechanism_pickles_for_the_workers():
    for make, _, _ in CASES.values():
        m = make()
        again = pickle.loads(pickle.dumps(m))
        assert again == m and again.names == m.names and again.guides == m.guides
        p = np.zeros(m.legs) + 0.1
        np.testing.assert_array_equal(
            casing.inverse_kinematics(again, p), casing.inverse_kinematics(m, p)
        )


def test_guides_as_inputs_and_the_paper_constraint():
    _, axes, chunks = CASES["casing-oscillator"]
    m = oscillator()
    options = {"inputs": "with-guides", "constraint": "paper"}
    lazy = cd.manipulability_grid(m, **axes, chunks=chunks, **options)
    assert_bitwise(lazy, casing.manipulability_grid(m, **axes, **options).to_xarray())
    # The oscillator's names of the inputs mean the same.
    lazy = cd.manipulability_grid(m, **axes, chunks=chunks, inputs="with-l5")
    want = casing.manipulability_grid(m, **axes, inputs="with-guides").to_xarray()
    assert_bitwise(lazy, want)


@pytest.mark.parametrize("kind", ["stewart", "rps3"])
def test_the_reductions_are_the_in_memory_datasets(kind):
    make, axes, chunks = CASES[kind]
    m = make()
    lazy = cd.manipulability_grid(m, **axes, chunks=chunks)
    ref = casing.manipulability_grid(m, **axes)
    memory = ref.to_xarray()
    got, want = cd.summary(lazy), cd.summary(memory)
    assert got.poses == want.poses == ref.reachable.size
    assert got.reachable_count == want.reachable_count == int(ref.reachable.sum())
    for key, value in want.reductions.items():
        np.testing.assert_array_equal(bits(got.reductions[key]), bits(value), err_msg=key)
    # Against the definitions, on the in-memory grid's arrays.
    r = ref.reachable
    iso = np.where(np.isfinite(ref.rot.isotropy), ref.rot.isotropy, 0.0)[r]
    np.testing.assert_allclose(want["rot.gci"], iso.mean(), rtol=1e-13)
    assert want["rot.worst_isotropy"] == iso.min()
    assert float(cd.reachable_fraction(lazy)) == r.mean()
    assert float(cd.worst_isotropy(lazy, "rot")) == iso.min()
    np.testing.assert_allclose(float(cd.gci(lazy, "rot")), iso.mean(), rtol=1e-13)


def test_bad_arguments_are_refused_now():
    make, axes, _ = CASES["stewart"]
    m = make()
    with pytest.raises(ValueError, match="missing axis 'yaw'"):
        cd.manipulability_grid(m, **{k: v for k, v in axes.items() if k != "yaw"})
    with pytest.raises(ValueError, match="unknown axis 'w'"):
        cd.manipulability_grid(m, **{**axes, "w": 0.3})
    with pytest.raises(ValueError, match=r"z\[1\] is nan"):
        cd.manipulability_grid(m, **{**axes, "z": [1.0, np.nan]})
    with pytest.raises(ValueError, match="chunks names unknown axes"):
        cd.manipulability_grid(m, **axes, chunks={"l5": 2})
    with pytest.raises(ValueError, match="normalize_over"):
        cd.manipulability_grid(m, **axes, normalize_over="some")
    with pytest.raises(ValueError, match="fields: unknown field 'rot.volum'"):
        cd.manipulability_grid(m, **axes, fields=["rot.volum"])
    with pytest.raises(ValueError, match="'push' needs the machine's max_force"):
        cd.manipulability_grid(m, **axes, fields=["push"])
    with pytest.raises(TypeError, match="unexpected keyword argument 'x'"):
        cd.manipulability_grid(casing.Geometry.default(), x=[0.0])


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0"
    )
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def test_on_a_local_cluster(client):
    make, axes, _ = CASES["stewart"]
    m = make()
    lazy = cd.manipulability_grid(m, **axes, chunks={"z": 3, "yaw": 4}, threads=1)
    ref = casing.manipulability_grid(m, **axes)
    assert_bitwise(lazy, ref.to_xarray())
    got, want = cd.summary(lazy), cd.summary(ref.to_xarray())
    for key, value in want.reductions.items():
        np.testing.assert_array_equal(bits(got.reductions[key]), bits(value), err_msg=key)


def test_a_zarr_store_round_trip(tmp_path):
    make, axes, chunks = CASES["rps3"]
    m = make()
    lazy = cd.manipulability_grid(m, **axes, chunks=chunks)
    cd.to_zarr(lazy, tmp_path / "grid.zarr")
    back = cd.open_zarr(tmp_path / "grid.zarr")
    ref = casing.manipulability_grid(m, **axes).to_xarray()
    assert_bitwise(back, ref, ordered=False)  # a store lists its variables sorted
    got, want = cd.summary(back), cd.summary(ref)
    for key, value in want.reductions.items():
        np.testing.assert_array_equal(bits(got.reductions[key]), bits(value), err_msg=key)
