"""The best l5 against a dense sweep, and grids over l5 (a fifth axis, or
every pose at its best l5): shapes, values, memory, determinism."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import call, workspace_poses
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import oscillator as ref
from strategies import l5_geometries

import casing

GEO = casing.Geometry.default()
L5 = GEO.l5
DEG = np.pi / 180
SWEEP = np.linspace(0.15, 0.45, 6001)  # 0.05 mm apart


def dense(geo, poses, objective, l5=SWEEP):
    """The objective at every l5 of ``l5`` (a dense sweep), -inf where not
    feasible: by casing.manipulability and the reference margin."""
    m = casing.manipulability(geo, poses[:, None, :], l5=l5)
    if objective == "margin":
        value = ref.margin(geo.stroke, geo.l5.stroke, m.lengths, l5)
    else:
        part, key = objective.split(".")
        value = getattr(getattr(m, part), key)
    feasible = m.reachable & np.isfinite(value)
    return np.where(feasible, value, -np.inf)


@pytest.mark.parametrize("objective", casing.redundancy.OBJECTIVES)
def test_best_l5_is_at_least_the_best_of_a_dense_sweep(objective):
    poses = workspace_poses(40, seed=11)
    poses[0] = casing.NEUTRAL_POSE
    poses[1] = [1.3, 0.0, 0.0, 0.0]  # too high for any l5
    best = casing.best_l5(GEO, poses, objective)
    sweep = dense(GEO, poses, objective)
    top = sweep.max(axis=1)
    np.testing.assert_array_equal(best.reachable, np.isfinite(top))
    assert not best.reachable[1] and np.isnan(best.l5[1]) and np.isnan(best.objective[1])
    ok = best.reachable
    assert ok.sum() > 30
    # never worse than the sweep, up to what a 1e-9 m bracket can change
    assert np.all(best.objective[ok] >= top[ok] - 1e-9 * np.maximum(1.0, np.abs(top[ok])))
    # and the value reported is the value at the l5 reported
    again = dense(GEO, poses[ok], objective, best.l5[ok][:, None])
    np.testing.assert_array_equal(again[:, 0], best.objective[ok])
    lo, hi = L5.stroke
    assert np.all((lo <= best.l5[ok]) & (best.l5[ok] <= hi))
    # where the sweep's maximum is interior and sharp, the argmax agrees
    arg = SWEEP[np.argmax(sweep, axis=1)]
    near = np.abs(best.l5[ok] - arg[ok])
    assert np.median(near) < 1e-3, near


@settings(max_examples=25)
@given(l5_geometries(), st.sampled_from(["margin", "rot.isotropy", "trans.volume"]))
def test_best_l5_on_random_geometries(geo, objective):
    poses = workspace_poses(12, seed=3)
    lo, hi = geo.l5.stroke
    l5 = np.linspace(lo, hi, 2001)
    best = call(casing.best_l5, geo, poses, objective)
    top = dense(geo, poses, objective, l5).max(axis=1)
    # a feasible window narrower than the 33 samples' spacing may be missed
    # (documented), never invented
    assert not np.any(best.reachable & ~np.isfinite(top))
    ok = best.reachable
    assert np.all(best.objective[ok] >= top[ok] - 1e-9 * np.maximum(1.0, np.abs(top[ok])))


def reference_objective(geo, poses, l5, objective, constraint):
    """The objective of the machine with l5 held at ``l5`` (poses (n, 4),
    l5 (n, k)), -inf where a length or l5 is out of its stroke or the pose
    is singular: everything by the NumPy reference."""
    p = np.broadcast_to(poses[:, None, :], (*l5.shape, 4))
    bases = ref.bases_at(geo.base, geo.l5.anchor, geo.l5.direction, l5)
    lengths = ref.lengths_from_rotation(
        bases, geo.platform, p[..., 0], ref.rotation(p[..., 1], p[..., 2], p[..., 3])
    )
    reach = np.all((lengths >= geo.stroke[:, 0]) & (lengths <= geo.stroke[:, 1]), axis=-1)
    reach &= (geo.l5.stroke[0] <= l5) & (l5 <= geo.l5.stroke[1])
    if objective == "margin":
        value = ref.margin(geo.stroke, geo.l5.stroke, lengths, l5)
    else:
        part, key = objective.split(".")
        jac = ref.jacobians(bases, geo.platform, p, constraint)
        sv, volume, isotropy = ref.part_measures(
            jac["J_T" if part == "trans" else "J_R"], geo.max_rate
        )
        value = isotropy if key == "isotropy" else volume
        value = np.where(jac["rcond"] >= ref.SINGULAR_RCOND, value, np.nan)
    return np.where(reach & np.isfinite(value), value, -np.inf)


@pytest.mark.parametrize("objective", ["rot.isotropy", "trans.volume"])
def test_best_l5_with_the_paper_constraint_is_the_reference_optimum(objective):
    poses = workspace_poses(24, seed=19)
    sweep = np.broadcast_to(np.linspace(0.15, 0.45, 1201), (24, 1201))
    top = reference_objective(GEO, poses, sweep, objective, "paper").max(axis=1)
    best = casing.best_l5(GEO, poses, objective, "paper")
    np.testing.assert_array_equal(best.reachable, np.isfinite(top))
    ok = best.reachable
    assert ok.sum() >= 20
    # the value reported is the reference's at the l5 reported ...
    at = reference_objective(GEO, poses[ok], best.l5[ok][:, None], objective, "paper")[:, 0]
    np.testing.assert_allclose(best.objective[ok], at, rtol=1e-10, atol=0)
    # ... never worse than the dense sweep (up to what a 1e-9 m bracket changes)
    assert np.all(best.objective[ok] >= top[ok] - 1e-9 * np.maximum(1.0, np.abs(top[ok])))
    # and the constraint model matters: the exact one's optimum is elsewhere
    exact = casing.best_l5(GEO, poses, objective, "exact")
    assert np.nanmax(np.abs(exact.objective - best.objective) / np.abs(best.objective)) > 1e-3
    paper_at_exact = reference_objective(GEO, poses[ok], exact.l5[ok][:, None], objective, "paper")
    assert np.all(best.objective[ok] >= paper_at_exact[:, 0] - 1e-9 * np.abs(at))


def test_best_l5_is_deterministic_over_threads_and_samples_matter():
    poses = workspace_poses(3000, seed=4)
    a = casing.best_l5(GEO, poses, "rot.isotropy", threads=1)
    b = casing.best_l5(GEO, poses, "rot.isotropy", threads=2)
    np.testing.assert_array_equal(a.l5.view(np.uint64), b.l5.view(np.uint64))
    np.testing.assert_array_equal(a.objective, b.objective)
    c = casing.best_l5(GEO, poses, "rot.isotropy", samples=5)
    assert np.nanmax(np.abs(c.l5 - a.l5)) > 0  # a coarser search, another answer somewhere
    assert casing.best_l5(GEO, poses.reshape(30, 100, 4), "margin").l5.shape == (30, 100)


def test_a_best_l5_result_is_its_own_out():
    poses = workspace_poses(6, seed=43)
    first = casing.best_l5(GEO, poses, "rot.isotropy", "paper")
    assert set(first.buffers()) == set(casing.redundancy.BEST_L5_FIELDS)
    assert all(first.buffers()[k] is getattr(first, k) for k in casing.redundancy.BEST_L5_FIELDS)
    want = casing.best_l5(GEO, poses[::-1], "rot.isotropy", "paper")
    again = casing.best_l5(GEO, poses[::-1].copy(), "rot.isotropy", "paper", out=first)
    assert again.l5 is first.l5 and again.reachable is first.reachable
    np.testing.assert_array_equal(again.l5, want.l5)
    np.testing.assert_array_equal(again.objective, want.objective)
    with pytest.raises(
        ValueError,
        match=r"^out must hold every field of the best l5; missing \['objective', 'reachable'\]$",
    ):
        casing.best_l5(GEO, poses, out={"l5": np.empty(6)})
    with pytest.raises(ValueError, match=r"out\['l5'\] shares memory with poses"):
        casing.best_l5(GEO, poses, out={**first.buffers(), "l5": poses[:, 0]})


def test_best_l5_errors():
    with pytest.raises(ValueError, match="needs a geometry with an l5"):
        call(casing.best_l5, GEO.without_l5(), casing.NEUTRAL_POSE)
    with pytest.raises(ValueError, match="objective must be one of 'margin', 'trans.isotropy'"):
        call(casing.best_l5, GEO, casing.NEUTRAL_POSE, "pitch")
    with pytest.raises(ValueError, match="samples must be at least 2"):
        call(casing.best_l5, GEO, casing.NEUTRAL_POSE, samples=1)
    with pytest.raises(ValueError, match=r"poses\[1, 2\] is NaN"):
        call(casing.best_l5, GEO, [[0.8, 0, 0, 0], [0.8, 0, np.nan, 0]])


# --------------------------------------------- grids over l5

AXES = {
    "z": np.array([0.7, 0.8]),
    "roll": np.linspace(-10, 10, 5) * DEG,
    "pitch": np.linspace(-10, 10, 4) * DEG,
    "yaw": np.array([-0.2, 0.0, 0.25]),
}
L5_AXIS = np.linspace(0.15, 0.45, 7)


def test_l5_axis_is_the_fifth_dimension():
    g = casing.manipulability_grid(GEO, **AXES, l5=L5_AXIS)
    assert g.shape == (2, 5, 4, 3, 7)
    assert g.rot.index.shape == g.shape and g.lengths.shape == g.shape + (4,)
    assert g.trans.singular_values.shape == g.shape + (3,)
    poses = ref.grid_poses(*AXES.values())
    for k, x in enumerate(L5_AXIS):
        m = casing.manipulability(GEO, poses, l5=x)
        np.testing.assert_array_equal(g.lengths[..., k, :], m.lengths)
        np.testing.assert_array_equal(g.reachable[..., k], m.reachable)
        np.testing.assert_array_equal(g.rot.volume[..., k], m.rot.volume)
        np.testing.assert_array_equal(g.trans.isotropy[..., k], m.trans.isotropy)
    # normalised over the whole 5-D grid
    inside = g.reachable & ~g.singular
    assert g.rot.volume_range == (g.rot.volume[inside].min(), g.rot.volume[inside].max())
    assert g.pose((1, 2, 3, 0, 6)).tolist() == [0.8, 0.0, AXES["pitch"][3], -0.2]
    # a scalar l5 keeps the grid 4-D
    one = casing.manipulability_grid(GEO, **AXES, l5=0.2)
    assert one.shape == (2, 5, 4, 3)
    np.testing.assert_array_equal(one.rot.volume, g.rot.volume[..., 1])


def test_l5_grid_memory_counts_the_fifth_dimension():
    per_pose = casing.grid_bytes_per_pose()
    n4 = 2 * 5 * 4 * 3
    casing.manipulability_grid(GEO, **AXES, l5=L5_AXIS, max_bytes=per_pose * n4 * 7)
    with pytest.raises(MemoryError, match=rf"{n4 * 7} poses x {per_pose} bytes"):
        casing.manipulability_grid(GEO, **AXES, l5=L5_AXIS, max_bytes=per_pose * n4 * 7 - 1)
    best = casing.grid_bytes_per_pose(best_l5=True)
    assert best == per_pose + 8
    with pytest.raises(MemoryError, match=rf"{n4} poses x {best} bytes"):
        casing.manipulability_grid(GEO, **AXES, l5="best", max_bytes=per_pose * n4)


@pytest.mark.parametrize("objective", ["margin", "rot.isotropy"])
def test_best_grid_is_every_pose_at_its_best_l5(objective):
    g = casing.manipulability_grid(GEO, **AXES, l5="best", objective=objective)
    poses = ref.grid_poses(*AXES.values())
    best = casing.best_l5(GEO, poses, objective)
    np.testing.assert_array_equal(g.best_l5, best.l5)
    assert g.shape == (2, 5, 4, 3) and g.objective == objective
    at = np.where(best.reachable, best.l5, L5.mid)
    m = casing.manipulability(GEO, poses, l5=at)
    np.testing.assert_array_equal(g.rot.volume, m.rot.volume)
    np.testing.assert_array_equal(g.reachable, m.reachable & best.reachable)
    if objective == "rot.isotropy":
        np.testing.assert_array_equal(
            g.rot.isotropy[best.reachable], best.objective[best.reachable]
        )
    # at its best l5, a pose is at least as isotropic as at mid-stroke
    mid = casing.manipulability_grid(GEO, **AXES)
    both = g.reachable & mid.reachable
    if objective == "rot.isotropy":
        assert np.all(g.rot.isotropy[both] >= mid.rot.isotropy[both])
    assert g.reachable.sum() >= mid.reachable.sum()


@pytest.mark.parametrize("l5", [L5_AXIS, "best"])
def test_l5_grids_do_not_depend_on_threads_or_chunks(l5):
    kw = {"l5": l5, "objective": "rot.isotropy", "inputs": "with-l5"}
    a = casing.manipulability_grid(GEO, **AXES, **kw, threads=1, chunk=4096)
    for threads, chunk in [(2, 1), (2, 7), (1, 33)]:
        b = casing.manipulability_grid(GEO, **AXES, **kw, threads=threads, chunk=chunk)
        for x, y in [(a.rot.index, b.rot.index), (a.trans.volume, b.trans.volume)]:
            np.testing.assert_array_equal(x.view(np.uint64), y.view(np.uint64))
        if isinstance(l5, str):
            np.testing.assert_array_equal(a.best_l5.view(np.uint64), b.best_l5.view(np.uint64))


def test_five_input_grid_equals_five_input_manipulability():
    g = casing.manipulability_grid(GEO, **AXES, l5=L5_AXIS, inputs="with-l5")
    poses = ref.grid_poses(*AXES.values())
    m = casing.manipulability(GEO, poses[..., None, :], l5=L5_AXIS, inputs="with-l5")
    np.testing.assert_array_equal(g.rot.singular_values, m.rot.singular_values)
    np.testing.assert_array_equal(g.trans.volume, m.trans.volume)
    assert g.inputs == "with-l5"


def test_l5_grid_errors_and_xarray():
    with pytest.raises(ValueError, match=r"l5 must be a scalar, a 1-D array or 'best'"):
        casing.manipulability_grid(GEO, **AXES, l5=np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"l5 must be a number, a 1-D array, 'best' or None"):
        casing.manipulability_grid(GEO, **AXES, l5="mid")
    with pytest.raises(ValueError, match=r"l5\[2\] is NaN"):
        call(casing.manipulability_grid, GEO, **AXES, l5=[0.2, 0.3, np.nan])
    xr = pytest.importorskip("xarray")
    ds = casing.manipulability_grid(GEO, **AXES, l5=L5_AXIS).to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert ds["rot_index"].dims == ("z", "roll", "pitch", "yaw", "l5")
    assert ds["lengths"].dims == ("z", "roll", "pitch", "yaw", "l5", "actuator")
    np.testing.assert_array_equal(ds["l5"].values, L5_AXIS)
    best = casing.manipulability_grid(GEO, **AXES, l5="best").to_xarray()
    assert best["best_l5"].dims == ("z", "roll", "pitch", "yaw")
    assert best.attrs["objective"] == "margin"
    assert casing.manipulability_grid(GEO, **AXES, l5=0.2).to_xarray().attrs["l5"] == 0.2
