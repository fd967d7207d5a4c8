"""Design studies: families, design sweeps, grid summaries, fixed ranges and
the optimiser, against separate grids, NumPy references and dense sweeps."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from helpers import one_singular_pose
from reference import design as ref
from reference import oscillator as osc_ref

import casing
from casing.design import Family, design_sweep, optimize_geometry, parameter_names

DEG = np.pi / 180
AXES = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.linspace(-10, 10, 5) * DEG,
    "pitch": np.linspace(-10, 10, 4) * DEG,
    "yaw": np.linspace(-15, 15, 7) * DEG,
}


def bits_equal(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return a.shape == b.shape and np.array_equal(a.view(np.int64), b.view(np.int64))


@pytest.fixture(scope="module")
def geo():
    return casing.Geometry.default()


@pytest.fixture(scope="module")
def fixed(geo):
    return geo.without_l5()


@pytest.fixture(scope="module")
def reference_ranges(geo):
    return casing.manipulability_grid(geo, **AXES).ranges


# ---------------------------------------------------------------- families


def test_every_parameter_name_round_trips(geo, fixed):
    for g in (geo, fixed):
        names = parameter_names(g)
        assert len(set(names)) == len(names)
        for name in names:
            f = Family(g, [name])
            assert f.geometry(f.base_values) == Family(f.geometry(f.base_values), [name]).base
    assert "l5.stroke.min" in parameter_names(geo) and "B1.x" not in parameter_names(geo)
    assert "B1.x" in parameter_names(fixed) and "l5.max_rate" not in parameter_names(fixed)


def test_parameters_move_the_named_scalars(geo, fixed):
    f = Family(fixed, ["E.x", "b23.y", "l3.stroke.max", "l14.max_rate"])
    g = f.geometry([1.6, 1.2, 1.2, 0.2])
    base = fixed.base.copy()
    base[[0, 3], 0] = 1.6
    platform = fixed.platform.copy()
    platform[1, 1], platform[2, 1] = 1.2, -1.2
    stroke = fixed.stroke.copy()
    stroke[2, 1] = 1.2
    rate = fixed.max_rate.copy()
    rate[[0, 3]] = 0.2
    assert g == casing.Geometry(base, platform, stroke, rate)
    # With an l5, E moves the guide's anchor; B1 and B4 follow the joint.
    h = Family(geo, ["E.x", "l5.stroke.min"]).geometry([1.7, 0.25])
    assert h.l5 is not None
    assert h.l5.anchor[0] == 1.7
    np.testing.assert_allclose(h.base[0], [1.7, 0.0, 0.35], rtol=0, atol=1e-15)
    assert np.array_equal(h.base[0], h.base[3])


@pytest.mark.parametrize(
    ("g", "names", "match"),
    [
        ("fixed", ["B9.x"], "'B9.x': unknown parameter"),
        ("fixed", ["l1.stroke"], "'l1.stroke': unknown parameter"),
        ("fixed", ["l5.anchor.x"], "'l5.anchor.x': the base geometry has no l5"),
        ("geo", ["B4.y"], "'B4.y': with an l5"),
        ("geo", ["l5.anchor.x", "E.x"], "'E.x': sets a scalar that 'l5.anchor.x' sets too"),
        ("fixed", ["b14.z", "b4.z"], "'b4.z': sets a scalar that 'b14.z'"),
    ],
)
def test_bad_parameters_are_named(request, g, names, match):
    with pytest.raises(ValueError, match=match):
        Family(request.getfixturevalue(g), names)


def test_a_family_shows_its_base_values_and_is_immutable(fixed):
    f = Family(fixed, ["E.x", "l14.max_rate", "b23.y"])
    assert repr(f) == "Family(E.x=1.5, l14.max_rate=0.1, b23.y=1.1)"
    assert f.params == ("E.x", "l14.max_rate", "b23.y")
    np.testing.assert_array_equal(f.base_values, [1.5, 0.1, 1.1])
    assert not f.base_values.flags.writeable
    with pytest.raises(AttributeError, match=r"^Family is immutable; cannot set 'params'$"):
        f.params = ("E.y",)
    with pytest.raises(
        ValueError, match=r"^values must have shape \(3,\), one per parameter, got \(2,\)$"
    ):
        f.geometry([1.5, 0.1])
    with pytest.raises(ValueError, match=r"^values\[2\] is inf; it must be finite$"):
        f.geometry([1.5, 0.1, np.inf])
    with pytest.raises(TypeError, match=r"^values must be a real numeric array, got dtype <U1$"):
        f.geometry(["a", "b", "c"])


def test_bad_values_are_named(fixed):
    f = Family(fixed, ["l2.stroke.min", "l2.max_rate"])
    with pytest.raises(ValueError, match=r"l2.stroke.min=2.*stroke\[1\]"):
        f.geometry([2.0, 0.1])
    with pytest.raises(ValueError, match=r"values\[1\] is nan"):
        f.geometry([0.4, np.nan])
    with pytest.raises(ValueError, match=r"values\[1\]: .*l2.max_rate=-1"):
        design_sweep(f, [[0.45, 0.1], [0.45, -1.0]], **AXES)
    with pytest.raises(ValueError, match=r"values\[0, 1\] is inf"):
        design_sweep(f, [[0.45, np.inf]], **AXES)
    with pytest.raises(ValueError, match=r"shape \(designs, 2\)"):
        design_sweep(f, np.zeros((3, 3)), **AXES)
    with pytest.raises(TypeError, match=r"^params must be a sequence of parameter names \(str\)$"):
        Family(fixed, "E.x")
    s = design_sweep(f, [[0.45, 0.1], [0.45, -1.0]], invalid="nan", **AXES)
    assert s.valid.tolist() == [True, False]
    assert np.isnan(s.reductions[1]).all() and np.isfinite(s["rot.gci"][0])
    assert s.errors[0] is None and "max_rate" in (s.errors[1] or "")


# ------------------------------------------------- sweeps against grids


@pytest.fixture(scope="module")
def family(geo):
    return Family(geo, ["E.x", "l5.stroke.max", "b23.y"])


VALUES = np.array([[1.5, 0.45, 1.1], [1.6, 0.5, 1.0], [1.4, 0.40, 1.2], [1.55, 0.47, 1.15]])


def test_a_design_batch_is_the_numpy_reference_design_by_design():
    # b14.x = 1.5 puts one reachable pose of this grid on a singularity
    # (helpers.one_singular_pose): the GCI counts it as 0, the other
    # reductions leave it out; 1.4 and 1.6 have none.
    geo, axes = one_singular_pose()
    f = Family(geo, ["b14.x"])
    values = np.array([[1.5], [1.4], [1.6]])
    ranges = casing.manipulability_grid(f.geometry([1.4]), **axes).ranges
    s = design_sweep(f, values, ranges=ranges, **axes)
    assert np.isfinite(s.reductions).all()
    for d, v in enumerate(values):
        g = f.geometry(v)
        want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, axes, ranges=ranges)
        for k, name in enumerate(ref.NAMES):
            assert s.reductions[d, k] == pytest.approx(want[name], rel=1e-11, abs=0), (d, name)
    grid = casing.manipulability_grid(f.geometry(values[0]), **axes)
    assert (grid.reachable & grid.singular).sum() == 1
    # Counting the singular pose as 0 (not leaving it out) is what lowers the GCI.
    iso = grid.rot.isotropy[grid.reachable & ~grid.singular]
    assert s["rot.gci"][0] == pytest.approx(iso.sum() / grid.reachable.sum(), rel=1e-12)
    assert s["rot.gci"][0] < iso.mean()
    # Threads change nothing; each design is, as documented, bit for bit the
    # summary of its own grid (both pinned to the reference above).
    one = design_sweep(f, values, ranges=ranges, by_z=True, threads=1, **axes)
    assert bits_equal(one.reductions, s.reductions)
    summary = casing.manipulability_grid(f.geometry(values[0]), ranges=ranges, **axes).summary()
    assert bits_equal(s.reductions[0], [summary[name] for name in casing.REDUCTIONS])
    assert summary.reachable_singular_count == 1


def test_reductions_equal_numpy_on_the_full_grids(family, reference_ranges):
    s = design_sweep(family, VALUES, ranges=reference_ranges, by_z=True, **AXES)
    for d, v in enumerate(VALUES):
        g = family.geometry(v)
        m = osc_ref.manipulability_grid(g.base, g.platform, g.stroke, g.max_rate, **AXES)
        parts = {}
        for k, part in enumerate(("trans", "rot")):
            p = dict(m[part])
            p["index"] = ref.index_on_ranges(p["volume"], p["isotropy"], reference_ranges[k])
            parts[part] = p
        want = ref.reductions(m["reachable"], m["singular"], parts)
        for k, name in enumerate(ref.NAMES):
            assert s.reductions[d, k] == pytest.approx(want[name], rel=1e-11, abs=0), (d, name)
        for iz in range(len(AXES["z"])):
            slab = {
                part: {f: (None if a is None else a[iz]) for f, a in p.items()}
                for part, p in parts.items()
            }
            want_z = ref.reductions(m["reachable"][iz], m["singular"][iz], slab)
            got = s.by_z[d, iz]
            for k, name in enumerate(ref.NAMES):
                assert got[k] == pytest.approx(want_z[name], rel=1e-11, abs=0), (d, iz, name)


def test_grid_summary_counts_reachable_singular_poses_as_zero(geo):
    grid = casing.manipulability_grid(geo, **AXES)
    reach = grid.reachable.copy()
    sing = grid.singular.copy()
    first = tuple(np.argwhere(reach)[0])
    sing[first] = True
    g = dataclasses.replace(grid, singular=sing)
    s = g.summary()
    parts = {n: dataclasses.asdict(getattr(g, n)) for n in ("trans", "rot")}
    want = ref.reductions(reach, sing, parts)
    for name in ref.NAMES:
        assert s[name] == pytest.approx(want[name], rel=1e-12, abs=0), name
    assert s.reachable_singular_count == 1 and s.poses == reach.size
    assert s["trans.gci"] < grid.summary()["trans.gci"]
    with pytest.raises(
        ValueError, match="needs the grid fields trans.singular_values, trans.volume"
    ):
        casing.manipulability_grid(geo, fields=["reachable", "singular"], **AXES).summary()
    with pytest.raises(KeyError, match="unknown reduction"):
        s["gci"]


# ------------------------------------------------------------- ranges


def test_ranges_from_a_grid_reproduce_its_own_index(geo):
    grid = casing.manipulability_grid(geo, **AXES)
    again = casing.manipulability_grid(geo, ranges=grid.ranges, **AXES)
    for part in ("trans", "rot"):
        a, b = getattr(grid, part), getattr(again, part)
        for f in ("index", "volume_norm", "isotropy_norm"):
            assert np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True), (part, f)
        assert b.volume_range == a.volume_range


def test_fixed_ranges_compare_designs_unclipped(family, reference_ranges):
    other = family.geometry([1.6, 0.5, 1.0])
    grid = casing.manipulability_grid(other, ranges=reference_ranges, **AXES)
    for k, part in enumerate(("trans", "rot")):
        p = getattr(grid, part)
        ok = grid.reachable & ~grid.singular
        want = ref.index_on_ranges(p.volume, p.isotropy, reference_ranges[k])
        np.testing.assert_allclose(p.index[ok], want[ok], rtol=1e-12, atol=1e-15)
        assert np.isnan(p.index[~ok]).all()
    ms = [grid.trans.index, grid.rot.index]
    assert any((m[np.isfinite(m)] > 1).any() or (m[np.isfinite(m)] < 0).any() for m in ms)
    with pytest.raises(ValueError, match="rot volume range"):
        casing.manipulability_grid(other, ranges=((0, 1, 0, 1), (1, 0, 0, 1)), **AXES)
    with pytest.raises(ValueError, match=r"shape \(2, 4\)"):
        casing.manipulability_grid(other, ranges=(0, 1, 0, 1), **AXES)


# ---------------------------------------------------------- optimiser

SMALL = {
    "z": np.linspace(0.6, 1.0, 3),
    "roll": np.linspace(-10, 10, 3) * DEG,
    "pitch": np.linspace(-10, 10, 5) * DEG,
    "yaw": np.linspace(-15, 15, 3) * DEG,
}


@pytest.fixture(scope="module")
def dense_e_x(fixed):
    """E.x every 1 mm over [1.2, 1.8] and every reduction of each design on
    SMALL, by the NumPy reference (a brute-force sweep, not design_sweep)."""
    f = Family(fixed, ["E.x"])
    xs = np.linspace(1.2, 1.8, 601)
    rows = []
    for x in xs:
        g = f.geometry([x])
        want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, SMALL)
        rows.append([want[name] for name in ref.NAMES])
    return f, xs, np.array(rows)


def dense_optimum(dense, objective, bound):
    """(argmax, max) of ``objective`` over the dense designs with
    reachable_fraction >= ``bound``."""
    _, _, r = dense
    ok = r[:, ref.NAMES.index("reachable_fraction")] >= bound
    obj = np.where(ok, r[:, ref.NAMES.index(objective)], -np.inf)
    k = int(np.argmax(obj))
    return k, obj[k]


def test_the_optimiser_finds_the_dense_sweep_optimum(dense_e_x):
    f, xs, _ = dense_e_x
    k, top = dense_optimum(dense_e_x, "rot.gci", 0.55)
    best = optimize_geometry(
        f,
        [(1.2, 1.8)],
        objective="rot.gci",
        constraints={"reachable_fraction": 0.55},
        seed=3,
        popsize=20,
        maxiter=40,
        **SMALL,
    )
    assert best.feasible
    assert best.objective >= top - 1e-6 * abs(top)
    assert abs(best.values[0] - xs[k]) <= 0.01, (best.values, xs[k])
    g = best.geometry
    want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, SMALL)
    for name in ref.NAMES:
        assert best.reductions[name] == pytest.approx(want[name], rel=1e-11, abs=0, nan_ok=True), (
            name
        )
    assert best.geometry == f.geometry(best.values)
    assert best.history.shape == (41,) and np.all(np.diff(best.history) >= 0)
    assert best.history[-1] == best.objective
    # 20 designs per generation (popsize x 1 parameter), the initial
    # population and 40 generations, no polishing step.
    assert best.evaluations == 20 * 41
    assert "iterations" in best.message
    rerun = optimize_geometry(
        f,
        [(1.2, 1.8)],
        constraints={"reachable_fraction": 0.55},
        seed=3,
        popsize=20,
        maxiter=40,
        **SMALL,
    )
    assert bits_equal(rerun.values, best.values)


def test_a_constraint_met_exactly_is_met(dense_e_x):
    # 83 of the 135 poses of SMALL: the largest reachable fraction of the
    # family, met with equality only. A strict bound would leave no design.
    f, xs, r = dense_e_x
    fraction = r[:, ref.NAMES.index("reachable_fraction")]
    bound = 83 / 135
    assert fraction.max() == bound
    on = xs[fraction == bound]
    k, top = dense_optimum(dense_e_x, "rot.gci", bound)
    best = optimize_geometry(
        f,
        [(1.2, 1.8)],
        objective="rot.gci",
        constraints={"reachable_fraction": bound},
        seed=5,
        popsize=10,
        maxiter=15,
        **SMALL,
    )
    assert best.feasible and best.reductions["reachable_fraction"] == bound
    # Among the designs on the bound (E.x within 1 mm of the dense ones there),
    # and no better than the best of them.
    assert on.min() - 1e-3 <= best.values[0] <= on.max() + 1e-3, (best.values, on)
    assert best.objective <= top + 1e-9 * abs(top)


def test_a_nan_constraint_or_objective_is_never_feasible(fixed):
    # Without ranges mean_index is NaN for every design: not a met constraint,
    # not a finite objective. The optimum then reports infeasible, NaN history.
    f = Family(fixed, ["E.x"])
    run = {"seed": 1, "popsize": 5, "maxiter": 3, **SMALL}
    for kwargs in (
        {"constraints": {"trans.mean_index": -1.0}},
        {"objective": "trans.mean_index"},
    ):
        best = optimize_geometry(f, [(1.3, 1.7)], **kwargs, **run)  # type: ignore[arg-type]
        assert not best.feasible, kwargs
        assert np.isnan(best.history).all(), kwargs
    # A met constraint next to a NaN one does not make it feasible either.
    best = optimize_geometry(
        f, [(1.3, 1.7)], constraints={"reachable_fraction": 0.0, "rot.mean_index": 0.0}, **run
    )
    assert not best.feasible
    # The same bound that is met (0.0 on a fraction) alone is feasible.
    best = optimize_geometry(f, [(1.3, 1.7)], constraints={"reachable_fraction": 0.0}, **run)
    assert best.feasible and np.isfinite(best.history).all()


def test_invalid_designs_rank_below_every_valid_one(fixed):
    # l14.stroke.min above l14.stroke.max (1.45 m) is not a geometry: such
    # designs are never the optimum, even though they have no violation to add.
    f = Family(fixed, ["l14.stroke.min"])
    best = optimize_geometry(
        f, [(0.3, 2.5)], objective="rot.gci", seed=4, popsize=10, maxiter=4, **SMALL
    )
    assert best.feasible and best.values[0] < 1.45
    assert np.isfinite(best.objective) and best.history[-1] == best.objective


def test_the_optimiser_ranks_infeasible_designs_by_their_violation(fixed):
    # No design reaches a fraction of 0.99: the optimum is infeasible, and it
    # is the least violating design evaluated (the largest fraction).
    f = Family(fixed, ["E.x"])
    seen = []
    best = optimize_geometry(
        f,
        [(1.2, 1.8)],
        constraints={"reachable_fraction": 0.99},
        seed=2,
        popsize=8,
        maxiter=4,
        callback=lambda gen, value: seen.append((gen, value)),
        **SMALL,
    )
    assert not best.feasible and np.isnan(best.history).all()
    assert [g for g, _ in seen] == list(range(1, 5))
    g = best.geometry
    want = ref.grid_reductions(g.base, g.platform, g.stroke, g.max_rate, SMALL)
    assert best.reductions["reachable_fraction"] == pytest.approx(want["reachable_fraction"])
    assert best.reductions["reachable_fraction"] >= 0.55  # near the family's best 0.6


def test_optimiser_arguments_are_checked(fixed):
    f = Family(fixed, ["E.x"])
    with pytest.raises(ValueError, match="objective: unknown reduction 'gci'"):
        optimize_geometry(f, [(1.2, 1.8)], objective="gci", **SMALL)
    with pytest.raises(ValueError, match=r"bounds\[0\] \(E.x\)"):
        optimize_geometry(f, [(1.8, 1.2)], **SMALL)
    with pytest.raises(ValueError, match=r"constraints\['reachable_fraction'\]"):
        optimize_geometry(f, [(1.2, 1.8)], constraints={"reachable_fraction": np.nan}, **SMALL)


# --------------------------------------------------------------- xarray


def test_to_xarray_has_a_design_dimension(family):
    s = design_sweep(family, VALUES[:2], by_z=True, **AXES)
    ds = s.to_xarray()
    assert ds.sizes["design"] == 2 and ds.sizes["z"] == 3
    assert np.array_equal(ds["E.x"].values, VALUES[:2, 0])
    assert np.array_equal(ds["rot_gci"].values, s["rot.gci"])
    assert ds["trans_min_sigma3"].attrs["units"] == "m/s"
    assert ds["rot_min_sigma3_by_z"].dims == ("design", "z")


def test_to_xarray_holds_every_parameter_reduction_and_attribute(family, reference_ranges):
    s = design_sweep(family, VALUES[:3], ranges=reference_ranges, by_z=True, **AXES)
    ds = s.to_xarray()
    for j, name in enumerate(("E.x", "l5.stroke.max", "b23.y")):
        assert ds[name].dims == ("design",)
        assert np.array_equal(ds[name].values, VALUES[:3, j]), name
    assert np.array_equal(ds["design"].values, [0, 1, 2])
    assert np.array_equal(ds["valid"].values, [True, True, True])
    for k, name in enumerate(ref.NAMES):
        var = name.replace(".", "_")
        assert np.array_equal(ds[var].values, s.reductions[:, k]), name
        assert np.array_equal(ds[f"{var}_by_z"].values, s.by_z[:, :, k]), name
    units = {
        "reachable_fraction": "1",
        "trans_gci": "1",
        "rot_worst_isotropy": "1",
        "trans_min_sigma3": "m/s",
        "rot_min_sigma3": "rad/s",
        "trans_mean_volume": "m3/s3",  # as grid.nc spells it (UDUNITS)
        "rot_mean_volume": "rad3/s3",
        "rot_mean_index": "1",
    }
    for var, unit in units.items():
        assert ds[var].attrs["units"] == unit, var
        assert ds[f"{var}_by_z"].attrs["units"] == unit, var
    assert ds["z"].attrs["units"] == "m" and np.array_equal(ds["z"].values, AXES["z"])
    assert ds.attrs["params"] == ["E.x", "l5.stroke.max", "b23.y"]
    assert ds.attrs["base_values"] == list(family.base_values)
    assert ds.attrs["source"] == "casing.design_sweep"
    for axis in ("z", "roll", "pitch", "yaw"):
        assert ds.attrs[axis] == list(AXES[axis]), axis
    assert ds.attrs["trans_ranges"] == list(reference_ranges[0])
    assert ds.attrs["rot_ranges"] == list(reference_ranges[1])
    flat = design_sweep(family, VALUES[:2], **AXES).to_xarray()
    assert "z" not in flat.dims and "rot_gci_by_z" not in flat
    assert "trans_ranges" not in flat.attrs and "rot_ranges" not in flat.attrs


def test_best_skips_invalid_and_nan_designs_and_takes_the_first_of_a_tie(family):
    s = design_sweep(family, VALUES[:1], **AXES)
    k = casing.REDUCTIONS.index("rot.gci")
    column = [np.nan, 0.5, 0.7, np.inf, 0.7, -np.inf, np.nan]
    r = np.zeros((len(column), len(casing.REDUCTIONS)))
    r[:, k] = column
    r[:, 0] = [0.9, np.nan, np.nan, np.nan, np.nan, np.nan, 1.0]
    t = dataclasses.replace(s, reductions=r)
    assert t.best("rot.gci") == 2  # not the infinite one, the first of the two 0.7
    assert t.best("reachable_fraction") == 6
    assert t.best("trans.gci") == 0  # all equal: the first
    r[:, k] = [np.nan, -np.inf, np.inf, np.nan, np.nan, np.nan, np.nan]
    with pytest.raises(ValueError, match="no design has a finite rot.gci"):
        dataclasses.replace(s, reductions=r).best("rot.gci")
    r[:, k] = [np.nan, -3.0, np.nan, -2.0, -2.0, np.nan, np.nan]
    assert dataclasses.replace(s, reductions=r).best("rot.gci") == 3  # negative values too
    with pytest.raises(KeyError, match="unknown reduction 'gci'"):
        s.best("gci")
    # An invalid design of a real sweep (NaN reductions) is never the best.
    f = Family(family.base, ["l14.max_rate"])
    bad = design_sweep(f, [[0.2], [-1.0], [0.1], [0.2]], invalid="nan", **AXES)
    assert bad.valid.tolist() == [True, False, True, True]
    # faster actuators, a faster machine; two equal designs: the first
    assert bad.best("rot.min_sigma3") == 0
    assert bad.to_xarray()["valid"].values.tolist() == [True, False, True, True]
