"""Design studies: families, design sweeps, grid summaries, fixed ranges and
the optimiser, against separate grids, NumPy references and dense sweeps."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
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
    with pytest.raises(TypeError, match="params must be a sequence"):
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


def test_a_design_batch_equals_separate_grids_bitwise(family, reference_ranges):
    s = design_sweep(family, VALUES, ranges=reference_ranges, by_z=True, **AXES)
    assert s.reductions.shape == (4, len(casing.REDUCTIONS))
    assert s.by_z is not None and s.by_z.shape == (4, 3, len(casing.REDUCTIONS))
    one = design_sweep(family, VALUES, ranges=reference_ranges, by_z=True, threads=1, **AXES)
    assert bits_equal(one.reductions, s.reductions) and bits_equal(one.by_z, s.by_z)
    for d, v in enumerate(VALUES):
        grid = casing.manipulability_grid(
            family.geometry(v), ranges=reference_ranges, chunk=97, **AXES
        )
        summary = grid.summary(by_z=True)
        want = [summary[name] for name in casing.REDUCTIONS]
        assert bits_equal(s.reductions[d], want), d
        assert bits_equal(s.by_z[d], summary.by_z), d
    assert np.isfinite(s.reductions).all()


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


def test_the_optimiser_finds_the_dense_sweep_optimum(fixed):
    f = Family(fixed, ["E.x"])
    dense = np.linspace(1.2, 1.8, 1201)
    s = design_sweep(f, dense, **SMALL)
    feasible = s["reachable_fraction"] >= 0.55
    obj = np.where(feasible, s["rot.gci"], -np.inf)
    k = int(np.argmax(obj))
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
    assert best.objective >= obj[k] - 1e-6 * abs(obj[k])
    assert abs(best.values[0] - dense[k]) <= 0.01, (best.values, dense[k])
    again = design_sweep(f, best.values[None, :], **SMALL)
    assert bits_equal(again.reductions[0], [best.reductions[n] for n in casing.REDUCTIONS])
    assert best.geometry == f.geometry(best.values)
    assert best.history.shape == (41,) and np.all(np.diff(best.history) >= 0)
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
