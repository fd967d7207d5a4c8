"""Design studies of any machine: a Family over a Mechanism (per-leg, per-
guide and linked parameters), design sweeps against separate grids and the
NumPy reference, the optimiser against a dense sweep."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest
from reference import design as dref
from reference import mechanism as ref

import casing
from casing.design import Family, design_sweep, optimize_geometry, parameter_names
from casing.mechanism import Guide

STROKE = (0.7, 1.5)
#: A small hexapod workspace: 2 · 1 · 3 · 2 · 2 · 2 = 48 poses.
AXES = {
    "x": [-0.05, 0.1],
    "y": 0.0,
    "z": [0.9, 1.1, 1.3],
    "roll": [-0.1, 0.15],
    "pitch": [0.0, 0.1],
    "yaw": [-0.2, 0.3],
}


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 0.3, 0.25, stroke=STROKE, max_rate=[0.1, 0.11, 0.12, 0.1, 0.09, 0.1]
    )


def reference_reductions(m: casing.Mechanism, axes: dict, ranges=None) -> dict[str, float]:
    """The reductions of a hexapod over the grid, pose by pose from the
    NumPy model of tests/reference (G = I for the hexapod's twist)."""
    values = [np.atleast_1d(np.asarray(axes[c], float)) for c in m.coordinates]
    poses = list(itertools.product(*values))
    reach, sing = [], []
    parts: dict[str, dict[str, list]] = {p: {"sv": [], "v": [], "i": []} for p in ("trans", "rot")}
    for q in poses:
        r, p = ref.stewart_pose(np.array(q))
        j = ref.jacobians(m.base, m.platform, r, p, np.eye(6))
        inside = bool(np.all((j["lengths"] >= m.stroke[:, 0]) & (j["lengths"] <= m.stroke[:, 1])))
        reach.append(inside)
        sing.append(bool(j["singular"]))
        for part, jac in (("trans", j["J_T"]), ("rot", j["J_R"])):
            w = ref.measures(jac, m.max_rate)
            parts[part]["sv"].append(w["singular_values"])
            parts[part]["v"].append(w["volume"])
            parts[part]["i"].append(w["isotropy"])
    arrays = {}
    reachable = np.array(reach)
    for k, (part, d) in enumerate(parts.items()):
        vol, iso = np.array(d["v"]), np.array(d["i"])
        index = None
        if ranges is not None:
            index = np.where(reachable, dref.index_on_ranges(vol, iso, ranges[k]), np.nan)
        arrays[part] = {
            "singular_values": np.array(d["sv"]),
            "volume": vol,
            "isotropy": iso,
            "index": index,
        }
    return dref.reductions(reachable, np.array(sing), arrays)


def test_parameter_names_cover_legs_guides_and_the_radial_layout():
    names = parameter_names(hexapod())
    for n in ("B3.x", "b5.z", "l2.stroke.max", "l6.max_rate", "legs.stroke.min"):
        assert n in names
    assert names[-4:] == ("base_radius", "platform_radius", "base_gap", "platform_gap")
    # a hexapod laid by hand is not radial: no layout parameters
    m = hexapod()
    other = casing.machines.stewart(
        m.base[[1, 0, 2, 3, 4, 5]], m.platform, stroke=STROKE, max_rate=0.1
    )
    assert "base_radius" not in parameter_names(other)
    # the 3-3 hexapod (gaps of 0) is laid radially too
    three = casing.machines.stewart_radial(1.0, 0.6, 0.0, 0.0, stroke=STROKE, max_rate=0.1)
    np.testing.assert_array_equal(Family(three, ["base_gap", "platform_gap"]).base_values, 0.0)
    tri = parameter_names(casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1))
    assert tri[-2:] == ("base_radius", "platform_radius") and "base_gap" not in tri


def test_a_family_moves_the_scalars_it_names():
    m = hexapod()
    f = Family(m, ["B3.x", "b5.z", "l2.stroke.max", "legs.max_rate"])
    np.testing.assert_array_equal(f.base_values, [m.base[2, 0], m.platform[4, 2], STROKE[1], 0.1])
    d = f.geometry([0.4, 0.02, 1.6, 0.2])
    assert isinstance(d, casing.Mechanism) and d.kind == "stewart"
    want_base = m.base.copy()
    want_base[2, 0] = 0.4
    want_plat = m.platform.copy()
    want_plat[4, 2] = 0.02
    np.testing.assert_array_equal(d.base, want_base)
    np.testing.assert_array_equal(d.platform, want_plat)
    assert d.stroke[1, 1] == 1.6 and (np.delete(d.stroke, 1, 0) == STROKE).all()
    np.testing.assert_array_equal(d.max_rate, 0.2)
    # the base values give the base back (legs.max_rate takes leg 1's, 0.1, for all)
    f = Family(m, ["B3.x", "b5.z", "l2.stroke.max", "l4.max_rate"])
    assert f.geometry(f.base_values) == m


def test_radial_parameters_lay_the_joints_as_the_constructor():
    m = hexapod()
    f = Family(m, ["base_radius", "platform_gap"])
    np.testing.assert_allclose(f.base_values, [1.0, 0.25], rtol=1e-14)
    d = f.geometry([1.2, 0.4])
    base, plat = ref.radial_joints(1.2, 0.6, 0.3, 0.4)
    np.testing.assert_allclose(d.base, base, atol=1e-14)
    np.testing.assert_allclose(d.platform, plat, atol=1e-14)


def test_bad_parameters_are_named():
    m = hexapod()
    with pytest.raises(ValueError, match=r"'B3\.x'.*'base_radius'"):
        Family(m, ["base_radius", "B3.x"])
    with pytest.raises(ValueError, match=r"'B7\.x': unknown parameter"):
        Family(m, ["B7.x"])
    with pytest.raises(ValueError, match=r"'l2\.stroke\.max'.*'legs\.stroke\.max'"):
        Family(m, ["legs.stroke.max", "l2.stroke.max"])
    with pytest.raises(ValueError, match="E"):
        Family(m, ["E.x"])  # only the oscillator has E
    with pytest.raises(ValueError, match=r"values: the design base_gap=3\.0 is not a valid"):
        Family(m, ["base_gap"]).geometry([3.0])


def test_guides_and_the_oscillators_linked_names():
    geo = casing.Geometry.default()
    j = geo.l5
    assert j is not None
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    m = casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )
    names = parameter_names(m)
    assert "B1.x" not in names and "l5.anchor.z" in names and "E.x" in names
    f = Family(m, ["E.x", "b23.y", "l14.stroke.max", "l5.stroke.min"])
    d = f.geometry([1.7, 0.9, 1.1, 0.1])
    g = d.guides[0]
    u = np.asarray(j.direction) / np.linalg.norm(j.direction)
    mid = 0.5 * (0.1 + j.stroke[1])
    assert g.stroke == (0.1, j.stroke[1])
    assert g.anchor[0] + mid * u[0] == pytest.approx(1.7, abs=1e-15)
    assert d.platform[1, 1] == 0.9 and d.platform[2, 1] == -0.9
    assert d.stroke[0, 1] == d.stroke[3, 1] == 1.1
    with pytest.raises(ValueError, match="rides on guide l5"):
        Family(m, ["B4.y"])
    with pytest.raises(ValueError, match=r"'l5\.anchor\.z'.*'E\.z'"):
        Family(m, ["E.z", "l5.anchor.z"])


def test_a_hexapod_design_sweep_equals_separate_grids_design_by_design():
    m = hexapod()
    f = Family(m, ["platform_radius", "legs.stroke.max"])
    values = np.array([[0.6, 1.5], [0.45, 1.4], [0.75, 1.3], [-0.1, 1.4]])
    s = design_sweep(f, values, invalid="nan", **AXES)
    assert s.valid.dtype == bool and s.valid.tolist() == [True, True, True, False]
    assert s.errors[:3] == (None, None, None) and "platform_radius" in s.errors[3]
    assert np.isnan(s.reductions[3]).all()
    assert tuple(s.axes) == m.coordinates and s.units["yaw"] == "rad"
    for k in range(3):
        design = f.geometry(values[k])
        want = reference_reductions(design, AXES)
        grid = casing.manipulability_grid(design, **AXES)
        assert grid.reachable.mean() == s["reachable_fraction"][k]
        for c, name in enumerate(casing.design.sweep.REDUCTIONS):
            got = s.reductions[k, c]
            if np.isnan(want[name]):
                assert np.isnan(got), name
            else:
                np.testing.assert_allclose(got, want[name], rtol=1e-11, err_msg=name)
    assert 0 < s["reachable_fraction"][0] < 1  # the stroke binds somewhere: a real test


def test_fixed_ranges_and_by_z_of_a_mechanism_sweep():
    m = hexapod()
    f = Family(m, ["b1.z"])
    ranges = ((1e-4, 3e-3, 0.2, 0.6), (1e-3, 4e-2, 0.5, 0.95))
    s = design_sweep(f, [[0.0], [0.05]], ranges=ranges, by_z=True, **AXES)
    for k, v in enumerate((0.0, 0.05)):
        want = reference_reductions(f.geometry([v]), AXES, ranges)
        np.testing.assert_allclose(s["trans.mean_index"][k], want["trans.mean_index"], rtol=1e-11)
        np.testing.assert_allclose(s["rot.mean_index"][k], want["rot.mean_index"], rtol=1e-11)
    assert s.by_z is not None and s.by_z.shape == (2, 3, len(dref.NAMES))
    for iz, z in enumerate(AXES["z"]):
        one = design_sweep(f, [[0.05]], ranges=ranges, **{**AXES, "z": z})
        np.testing.assert_allclose(s.by_z[1, iz], one.reductions[0], rtol=1e-14)


def test_sweep_arguments_of_a_mechanism_family_are_checked():
    f = Family(hexapod(), ["b1.z"])
    with pytest.raises(ValueError, match=r"missing axis 'x'.*\(x, y, z, roll, pitch, yaw\)"):
        design_sweep(f, [[0.0]], z=1.0, roll=0.0, pitch=0.0, yaw=0.0)
    with pytest.raises(ValueError, match="unknown axis 'l5'|l5: only for"):
        design_sweep(f, [[0.0]], l5=0.3, **AXES)
    with pytest.raises(ValueError, match=r"values\[0, 0\] is inf"):
        design_sweep(f, [[np.inf]], **AXES)
    tri = Family(casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1), [])
    with pytest.raises(ValueError, match="unknown axis 'yaw'"):
        design_sweep(tri, np.zeros((1, 0)), z=1.0, roll=0.0, pitch=0.0, yaw=0.0)
    with pytest.raises(TypeError, match="unexpected keyword argument 'x'"):
        design_sweep(Family(casing.Geometry.default(), ["E.x"]), [[1.5]], x=0.0)


def test_a_3rps_sweep_has_no_yaw_axis():
    tri = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    s = design_sweep(
        Family(tri, ["platform_radius"]), [[0.35], [0.3]], z=[0.8, 1.0], roll=0.05, pitch=[0, 0.1]
    )
    assert tuple(s.axes) == ("z", "roll", "pitch") and s.yaw.size == 0
    assert s.valid.all() and (s["reachable_fraction"] > 0).all()
    assert "(2, 1, 2)" in repr(s)


def test_the_optimiser_finds_the_best_of_a_dense_sweep():
    """One parameter over a small grid: the optimum is at least the best of
    a dense sweep (less a little), and its reductions are the reference's.
    The dense sweep is the NumPy reference's, design by design (not
    design_sweep, which the optimiser calls)."""
    m = hexapod()
    f = Family(m, ["base_gap"])
    axes = {**AXES, "z": [1.0, 1.2], "x": 0.0}
    dense = np.linspace(0.0, 1.0, 61)
    gci = np.array([reference_reductions(f.geometry([v]), axes)["rot.gci"] for v in dense])
    best = int(np.argmax(gci))
    assert 0 < best < len(dense) - 1  # an interior optimum
    opt = optimize_geometry(
        f, [(0.0, 1.0)], objective="rot.gci", seed=3, popsize=6, maxiter=12, **axes
    )
    assert isinstance(opt.geometry, casing.Mechanism) and opt.feasible
    assert opt.objective >= gci[best] - 2e-3
    want = reference_reductions(opt.geometry, axes)
    np.testing.assert_allclose(opt.objective, want["rot.gci"], rtol=1e-11)
    assert "stewart, 6 legs" in repr(opt)
    with pytest.raises(ValueError, match="'min_torque' needs the family's base machine's max_"):
        optimize_geometry(f, [(0.0, 1.0)], objective="min_torque", maxiter=1, **axes)


def test_a_sweep_too_large_is_refused_before_anything_is_copied():
    f = Family(hexapod(), [])
    big = np.broadcast_to(0.0, (10**11,))  # a view: nothing of it is allocated
    with pytest.raises(MemoryError, match=r"give fewer values to x \(100,000,000,000\)"):
        design_sweep(f, np.zeros((1, 0)), **{**AXES, "x": big})


def test_too_many_designs_are_refused_before_values_is_copied():
    """A broadcast view of 10^11 designs (800 GB as a copy) gets the
    package's memory message naming the designs, not NumPy's allocator's."""
    f = Family(hexapod(), ["b1.z"])
    many = np.broadcast_to(0.0, (10**11, 1))  # a view: nothing of it is allocated
    with pytest.raises(MemoryError, match=r"the sweep of 100,000,000,000 designs.*fewer designs"):
        design_sweep(f, many, **AXES)


def test_progress_counts_the_poses_of_each_design():
    calls = []
    f = Family(hexapod(), ["b1.z"])
    design_sweep(f, [[0.0], [0.01], [0.02]], progress=lambda d, t: calls.append((d, t)), **AXES)
    assert calls == [(48, 144), (96, 144), (144, 144)]
    with pytest.raises(TypeError, match="progress must be callable"):
        design_sweep(f, [[0.0]], progress=3, **AXES)


@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_the_oscillators_family_as_a_mechanism_is_the_geometrys(constraint):
    """The same names on the oscillator's Geometry (its native family) and
    on the oscillator written as a Mechanism (this package's scheme) give
    the same designs and the same reductions, E with the guide included."""
    geo = casing.Geometry.default()
    j = geo.l5
    assert j is not None
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    m = casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )
    names = ["E.x", "E.z", "b23.y", "l14.stroke.max", "l5.stroke.min", "B2.z"]
    values = [[1.55, 0.32, 1.05, 1.5, 0.1, 0.02], [1.45, 0.28, 1.15, 1.4, 0.12, -0.01]]
    axes = {
        "z": [0.7, 0.8, 0.9],
        "roll": np.radians([-5, 0, 5]),
        "pitch": np.radians([-5, 0, 5]),
        "yaw": np.radians([-10, 0, 10]),
    }
    a = design_sweep(Family(geo, names), values, constraint=constraint, **axes)
    b = design_sweep(Family(m, names), values, constraint=constraint, **axes)
    np.testing.assert_array_equal(a.reductions, b.reductions)
    assert (a["reachable_fraction"] > 0).all()
    for v in values:
        g, d = Family(geo, names).geometry(v), Family(m, names).geometry(v)
        np.testing.assert_allclose(d.platform, g.platform, rtol=0, atol=1e-15)
        assert g.l5 is not None
        np.testing.assert_allclose(d.guides[0].anchor, g.l5.anchor, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(d.guides[0].stroke, g.l5.stroke)


def test_a_mechanism_sweep_advises_by_its_largest_part():
    """The advice of the part that does not fit, here the designs' (given
    a size as the sweep's front end would: 10^18 bytes), without an array
    of that size."""
    from casing.design import machine_sweep

    def huge(counts):
        return {"designs": 10**18, "per-z reductions": 0, "workspace axes": 0}

    f = Family(hexapod(), ["base_gap"])
    with pytest.raises(MemoryError, match=r"give fewer designs \(rows of values: 2\)"):
        machine_sweep.sweep(
            f,
            np.array([[0.3], [0.4]]),
            AXES,
            constraint="exact",
            inputs="legs",
            ranges=None,
            by_z=False,
            invalid="raise",
            threads=None,
            progress=None,
            design_bytes=huge,
        )


def test_e_of_an_oscillator_without_a_guide_moves_both_base_joints():
    """E.<x|y|z> of a casing-oscillator Mechanism with no guide: l1's and
    l4's base joints (which coincide) move together, nothing else does."""
    geo = casing.Geometry.default()
    m = casing.Mechanism("casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate)
    for a, axis in enumerate(("x", "y", "z")):
        d = Family(m, [f"E.{axis}"]).geometry([2.0 + a])
        want = np.array(geo.base, dtype=float)
        want[[0, 3], a] = 2.0 + a
        np.testing.assert_array_equal(d.base, want)
        np.testing.assert_array_equal(d.platform, geo.platform)


def test_an_unknown_parameter_is_a_value_error_naming_it():
    for name in ("q.x", "B9.x", "l9.stroke.max", "l1.colour"):
        with pytest.raises(ValueError, match=rf"^params: '{re.escape(name)}': unknown parameter "):
            Family(hexapod(), [name])
