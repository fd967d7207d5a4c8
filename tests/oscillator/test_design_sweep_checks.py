"""A design sweep's arguments, memory estimate, progress, repr and its
client path, each pinned whole: the messages naming the argument, the
refusal at exactly the bytes it says it needs, the batches sent to a
client (an in-process stand-in for ``distributed.Client``) and their
reductions against the NumPy reference. Small grids (found by mutation
testing, docs/testing.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from reference import design as ref

import casing
import casing._memory
from casing.design import Family, design_sweep
from casing.design.sweep import SWEEP_BYTES

DEG = np.pi / 180
TINY = {"z": [0.7, 0.9], "roll": [-5 * DEG, 5 * DEG], "pitch": [0.0], "yaw": [-5 * DEG, 0.0]}


@pytest.fixture(scope="module")
def family():
    return Family(casing.Geometry.default().without_l5(), ["E.x", "l23.max_rate"])


def whole(text):
    return "^" + re.escape(text) + "$"


class InProcessClient:
    """What ``design_sweep`` uses of a ``distributed.Client``: the workers
    the scheduler knows, ``submit`` (run at once here) and ``gather``."""

    def __init__(self, workers):
        self.workers = workers
        self.keys = []
        self.batches = []

    def scheduler_info(self):
        return {"workers": {f"tcp://w{k}": {} for k in range(self.workers)}}

    def submit(self, fn, items, *, key, retries, pure):
        self.keys.append(key)
        self.batches.append(len(items))
        return fn(items)

    def gather(self, futures):
        return list(futures)


def reference_rows(family, values):
    out = []
    for v in values:
        g = family.geometry(v)
        want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, TINY)
        out.append([want[name] for name in ref.NAMES])
    return np.array(out)


VALUES = np.array([[1.4, 0.1], [1.5, 0.12], [1.6, 0.08], [1.45, -1.0], [1.55, 0.1]])


def test_on_a_client_the_designs_go_in_batches_in_order(family):
    # 5 designs on 2 workers: about four tasks a worker, so batches of 1.
    client = InProcessClient(2)
    s = design_sweep(family, VALUES, invalid="nan", by_z=True, client=client, **TINY)
    assert client.batches == [1] * 5
    assert all(k.startswith("casing-_run_rows-") for k in client.keys)
    assert s.valid.tolist() == [True, True, True, False, True]
    assert "l23.max_rate" in (s.errors[3] or "") and s.errors[0] is None
    ok = s.valid
    np.testing.assert_allclose(s.reductions[ok], reference_rows(family, VALUES[ok]), rtol=1e-11)
    assert np.isnan(s.reductions[3]).all()
    assert s.by_z is not None and s.by_z.shape == (5, 2, len(ref.NAMES))
    # by_z per design and z value: the reference over that z alone.
    for d in np.flatnonzero(ok):
        g = family.geometry(VALUES[d])
        for iz, z in enumerate(TINY["z"]):
            want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, {**TINY, "z": [z]})
            got = s.by_z[d, iz]
            np.testing.assert_allclose(got, [want[n] for n in ref.NAMES], rtol=1e-11)
    # One worker and 9 designs: ceil(9 / 4) = 3 a batch; a batch given is kept.
    one = InProcessClient(1)
    values = np.repeat(VALUES[:3], 3, axis=0)
    s = design_sweep(family, values, client=one, **TINY)
    assert one.batches == [3, 3, 3]
    np.testing.assert_allclose(s.reductions, reference_rows(family, values), rtol=1e-11)
    assert s.by_z is None
    two = InProcessClient(2)
    design_sweep(family, values, client=two, batch=4, **TINY)
    assert two.batches == [4, 4, 1]
    # No workers known yet: counted as one.
    none = InProcessClient(0)
    design_sweep(family, values, client=none, **TINY)
    assert none.batches == [3, 3, 3]


def test_on_a_client_an_invalid_design_is_named_by_its_row(family):
    # The invalid design is the second of the second batch: row 3 of the whole.
    with pytest.raises(ValueError, match=r"^values\[3\]: .*l23\.max_rate"):
        design_sweep(family, VALUES, client=InProcessClient(1), batch=2, **TINY)


def test_arguments_are_checked_with_whole_messages(family):
    geo = family.base
    with pytest.raises(
        TypeError, match=whole("family must be a casing.design.Family, got Geometry")
    ):
        design_sweep(geo, VALUES, **TINY)  # type: ignore[arg-type]
    with pytest.raises(
        TypeError, match=whole("progress must be callable as progress(done, total)")
    ):
        design_sweep(family, VALUES, progress=3, **TINY)  # type: ignore[arg-type]
    with pytest.raises(
        ValueError,
        match=whole(
            "values must have shape (designs, 2), one column per parameter "
            "(E.x, l23.max_rate), got (2, 3)"
        ),
    ):
        design_sweep(family, np.zeros((2, 3)), **TINY)
    with pytest.raises(
        ValueError, match=whole("batch= is the designs per task of a client=: give a client")
    ):
        design_sweep(family, VALUES, batch=2, **TINY)
    with pytest.raises(
        ValueError,
        match=whole("progress= is not called with client= (use the Dask dashboard)"),
    ):
        design_sweep(family, VALUES, progress=print, client=InProcessClient(1), **TINY)
    s = design_sweep(family, VALUES[:1], **TINY)
    with pytest.raises(
        KeyError, match=re.escape(f"unknown reduction 'gci'; expected one of {casing.REDUCTIONS}")
    ):
        s["gci"]


def test_one_dimensional_values(family):
    # A 1-D array is one design; for a one-parameter family, one value a design.
    s = design_sweep(family, [1.5, 0.1], **TINY)
    assert s.values.shape == (1, 2)
    one = Family(family.base, ["E.x"])
    s = design_sweep(one, [1.4, 1.5, 1.6], **TINY)
    assert s.values.shape == (3, 1) and s.values[:, 0].tolist() == [1.4, 1.5, 1.6]
    assert s.values.dtype == np.float64
    ints = design_sweep(one, [1, 2], **TINY)
    assert ints.values.dtype == np.float64 and ints.values[:, 0].tolist() == [1.0, 2.0]


def test_progress_counts_every_pose_of_every_design(family):
    calls = []
    design_sweep(
        family,
        VALUES[:2],
        progress=lambda done, total: calls.append((done, total)),
        **TINY,
    )
    # 2 designs x 2 x 2 x 1 x 2 poses, in one call at the end on a small grid.
    assert calls and calls[-1] == (16, 16)
    assert all(0 < d <= t == 16 for d, t in calls)


def sweep_need(designs, params, counts, by_z=False, client=False):
    """The documented estimate: per design (less on the caller with a
    client), per design and parameter, per design and z value with by_z,
    per value of each axis."""
    per = SWEEP_BYTES["client design" if client else "design"]
    out = designs * (per + params * SWEEP_BYTES["parameter"])
    if by_z:
        out += designs * counts[0] * SWEEP_BYTES["z value"]
    return out + sum(counts) * SWEEP_BYTES["axis value"]


@pytest.mark.parametrize("client", [False, True])
def test_the_memory_check_refuses_at_exactly_the_estimate(family, monkeypatch, client):
    # 3 designs of 2 parameters by z over TINY with 2 l5 values: the axes
    # count 2, 2, 1, 2 and 2 values.
    axes = {**TINY, "l5": [0.2, 0.3]}
    family = Family(casing.Geometry.default(), ["E.x", "l23.max_rate"])
    need = sweep_need(3, 2, [2, 2, 1, 2, 2], by_z=True, client=client)
    kwargs = {"by_z": True, **axes}
    if client:
        kwargs["client"] = InProcessClient(1)
    monkeypatch.setattr(casing._memory, "available_memory", lambda: need)
    assert design_sweep(family, VALUES[:3], **kwargs).reductions.shape == (3, len(ref.NAMES))
    monkeypatch.setattr(casing._memory, "available_memory", lambda: need - 1)
    with pytest.raises(MemoryError) as err:
        design_sweep(family, VALUES[:3], **kwargs)
    text = str(err.value)
    assert text.startswith("the sweep of 3 designs needs about "), text
    # What to reduce: the largest part, the designs (2,624 bytes each) or,
    # with a client (576 bytes each on the caller), the per-z reductions.
    if client:
        assert text.endswith("memory available: give by_z=False or fewer z values"), text
    else:
        assert text.endswith("memory available: give fewer designs (rows of values: 3)"), text
    # Without by_z, no per-z reductions: exactly the rest.
    flat = sweep_need(3, 2, [2, 2, 1, 2, 2], client=client)
    monkeypatch.setattr(casing._memory, "available_memory", lambda: flat)
    kwargs["by_z"] = False
    assert design_sweep(family, VALUES[:3], **kwargs).by_z is None
    # The default workspace's axes count when left out; one design is singular.
    counts = [n for _, _, _, n, _ in casing.grid.DEFAULT_AXES]
    need = sweep_need(1, 2, counts)
    monkeypatch.setattr(casing._memory, "available_memory", lambda: need - 1)
    with pytest.raises(MemoryError, match="^the sweep of 1 design needs about "):
        design_sweep(family, VALUES[:1])
    monkeypatch.setattr(casing._memory, "available_memory", lambda: 10**6)
    with pytest.raises(MemoryError, match=re.escape("give by_z=False or fewer z values")):
        design_sweep(family, np.broadcast_to(VALUES[:1], (100, 2)), by_z=True, z=np.zeros(100))


def test_the_repr_shows_the_sweep_whole(family):
    ranges = casing.manipulability_grid(family.geometry(VALUES[0]), **TINY).ranges
    s = design_sweep(family, VALUES, invalid="nan", by_z=True, ranges=ranges, **TINY)
    lines = repr(s).splitlines()
    assert lines[0] == "<DesignSweep of 5 designs of (E.x, l23.max_rate) over a grid (2, 2, 1, 2)>"
    rows = dict(line.split(None, 1) for line in lines[1:])
    assert list(rows) == [
        "E.x",
        "l23.max_rate",
        "valid",
        *casing.REDUCTIONS,
        "by_z",
        "ranges",
    ]
    assert rows["E.x"] == "(5,) float64 [1.4, 1.6]"
    assert rows["l23.max_rate"] == "(5,) float64 [-1, 0.12]"
    assert rows["valid"] == "(5,) bool 4 of 5 set (80%)"
    gci = s["rot.gci"][s.valid]
    assert rows["rot.gci"] == f"(5,) float64 [{gci.min():.4g}, {gci.max():.4g}] (1 non-finite)"
    sigma = s["trans.min_sigma3"][s.valid]
    assert rows["trans.min_sigma3"] == (
        f"(5,) float64 [{sigma.min():.4g}, {sigma.max():.4g}] (1 non-finite) m/s"
    )
    assert rows["by_z"].startswith("(5, 2, 11) float64 [")
    assert rows["ranges"] == "fixed (trans, rot)"
    plain = repr(design_sweep(family, VALUES[:2], **TINY))
    assert "by_z" not in plain and "ranges" not in plain


def test_to_xarray_puts_every_variable_on_the_design_dimension(family):
    pytest.importorskip("xarray")
    ds = design_sweep(family, VALUES, invalid="nan", by_z=True, **TINY).to_xarray()
    assert dict(ds.sizes) == {"design": 5, "z": 2}
    assert ds["valid"].dims == ("design",) and ds["valid"].values.tolist() == [
        True,
        True,
        True,
        False,
        True,
    ]
    for name in ref.NAMES:
        var = name.replace(".", "_")
        assert ds[var].dims == ("design",), var
        assert ds[f"{var}_by_z"].dims == ("design", "z"), var
    assert ds["E.x"].dims == ("design",) and ds["design"].dims == ("design",)


class Lazy:
    """The dask protocol's one method, as a dask collection has it."""

    def __dask_graph__(self):
        return {"a": 1}


def test_a_lazy_axis_is_refused_by_its_name(family):
    with pytest.raises(TypeError, match=r"^yaw is a dask array \(or backed by one\); "):
        design_sweep(family, VALUES[:1], yaw=Lazy(), **{k: TINY[k] for k in ("z", "roll")})


def test_many_axis_values_are_refused_naming_the_axes(family, monkeypatch):
    # 10 million yaw values (a broadcast view: never copied) and 3 z values.
    monkeypatch.setattr(casing._memory, "available_memory", lambda: 10**8)
    yaw = np.broadcast_to(0.0, (10**7,))
    with pytest.raises(MemoryError) as err:
        design_sweep(family, VALUES[:1], z=[0.7, 0.8, 0.9], roll=0.0, pitch=0.0, yaw=yaw)
    assert str(err.value).endswith(
        "memory available: give fewer values to yaw (10,000,000), z (3)"
    ), str(err.value)
