"""The redundant actuator l5: geometry and file, backward compatibility, the
kinematics and Jacobians with l5 against the reference and finite
differences, and the five-input measures (docs/model.md)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import assert_close_normwise, call, rodrigues, rpy_from_rotation, workspace_poses
from hypothesis import assume, given, settings
from reference import oscillator as ref
from strategies import l5_geometries, poses

import casing

GEO = casing.Geometry.default()
L5 = GEO.l5
FIXED = GEO.without_l5()
DEG = np.pi / 180
POSES = np.array(
    [[0.8, 0.0, 0.0, 0.0], [0.7, 0.05, -0.03, 0.1], [0.9, -0.1, 0.08, -0.2], [0.65, 0, 0, 0.2]]
)


def ref_l5(geo):
    return geo.l5.anchor, geo.l5.direction


# ------------------------------------------------------------ the geometry


def test_default_l5_is_the_documented_one_and_mid_stroke_is_the_fixed_joint():
    assert L5 is not None
    for key, want in ref.DEFAULT_L5.items():
        np.testing.assert_array_equal(getattr(L5, key), want)
    assert L5.mid == 0.3
    # E at mid-stroke is the paper's fixed joint of l1 and l4, bit for bit.
    np.testing.assert_array_equal(L5.joint(L5.mid), ref.DEFAULT_BASE[0])
    np.testing.assert_array_equal(L5.joint(L5.mid), ref.DEFAULT_BASE[3])
    assert FIXED.l5 is None and FIXED != GEO


BAD_L5 = {
    "anchor shape": ({"anchor": [1.5, 0.0]}, ValueError, r"l5.anchor must have shape \(3,\)"),
    "nan anchor": ({"anchor": [1.5, np.nan, 0]}, ValueError, r"l5.anchor\[1\] is NaN"),
    "not unit": ({"direction": [0, 0, 2.0]}, ValueError, r"l5.direction: must be a unit vector"),
    "stroke order": ({"stroke": [0.4, 0.2]}, ValueError, r"l5.stroke: min_length 0.4"),
    "rate": ({"max_rate": 0.0}, ValueError, r"l5.max_rate: 0 must be positive"),
    "rate shape": ({"max_rate": [0.1, 0.2]}, ValueError, r"l5.max_rate must be a number"),
    "complex": ({"direction": [0, 0, 1j]}, TypeError, r"l5.direction must be real"),
}


@pytest.mark.parametrize("case", BAD_L5)
def test_bad_l5_names_the_field(case):
    change, exc, match = BAD_L5[case]
    with pytest.raises(exc, match=match):
        call(casing.L5, **{**ref.DEFAULT_L5, **change})


def test_base_points_of_l1_and_l4_must_be_the_joint_at_mid_stroke():
    moved = casing.L5(**{**ref.DEFAULT_L5, "stroke": [0.15, 0.55]})
    with pytest.raises(ValueError, match=r"base\[0\]: with an l5, the base point of l1"):
        casing.Geometry(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, l5=moved)
    base = GEO.base.copy()
    base[3, 2] += 1e-6
    with pytest.raises(ValueError, match=r"base\[3\]"):
        casing.Geometry(base, GEO.platform, GEO.stroke, GEO.max_rate, l5=L5)
    with pytest.raises(TypeError, match="l5 must be a casing.L5"):
        casing.Geometry(GEO.base, GEO.platform, GEO.stroke, GEO.max_rate, l5=ref.DEFAULT_L5)


@given(l5_geometries())
def test_toml_round_trip_with_l5_is_exact(tmp_path_factory, geo):
    path = tmp_path_factory.mktemp("geo") / "g.toml"
    geo.to_file(path)
    back = casing.Geometry.from_file(path)
    assert back == geo and back.l5 is not None
    for a, b in zip(back.l5.arrays(), geo.l5.arrays(), strict=True):
        assert np.array_equal(np.asarray(a).view(np.uint64), np.asarray(b).view(np.uint64))


def test_default_file_has_an_l5_table_and_old_files_still_read():
    text = GEO.to_toml()
    assert text.count("[l5]") == 1
    assert casing.Geometry.from_toml(text) == GEO
    old = text.split("[l5]")[0]
    assert casing.Geometry.from_toml(old) == FIXED


L5_TABLE = GEO.to_toml()
BAD_FILES = {
    "missing key": (L5_TABLE.replace("max_rate = 0.05\n", ""), r"l5\.max_rate: missing"),
    "unknown key": (L5_TABLE + "colour = 'red'\n", r"l5\.colour: unknown key"),
    "not a unit": (
        L5_TABLE.replace("direction = [0.0, 0.0, 1.0]", "direction = [0.0, 1.0, 1.0]"),
        r"l5\.direction: must be a unit vector",
    ),
    "short stroke": (
        L5_TABLE.replace("stroke = [0.15, 0.45]", "stroke = [0.15]"),
        r"l5\.stroke: expected a list of 2",
    ),
    "joint moved": (
        L5_TABLE.replace("anchor = [1.5, 0.0, 0.0]", "anchor = [1.4, 0.0, 0.0]"),
        r"actuator\[0\]\.base: with an l5",
    ),
}


@pytest.mark.parametrize("case", BAD_FILES)
def test_bad_l5_tables_name_the_key(case):
    text, match = BAD_FILES[case]
    with pytest.raises(ValueError, match=match):
        casing.Geometry.from_toml(text, source="g.toml")


# --------------------------------------------- backward compatibility


def test_without_l5_the_default_numbers_are_bitwise_todays():
    """l5 omitted means mid-stroke, which is the fixed joint: every output of
    the default geometry equals that of the same machine without an l5."""
    pairs = [
        (casing.inverse_kinematics(GEO, POSES), casing.inverse_kinematics(FIXED, POSES)),
        (casing.inverse_kinematics(GEO, POSES, L5.mid), casing.inverse_kinematics(FIXED, POSES)),
    ]
    a, b = casing.jacobians(GEO, POSES), casing.jacobians(FIXED, POSES)
    pairs += [(getattr(a, k), getattr(b, k)) for k in ("J_b", "G", "J_omega", "J_v", "J_T")]
    ma, mb = casing.manipulability(GEO, POSES), casing.manipulability(FIXED, POSES)
    for part in ("trans", "rot"):
        for key in ("singular_values", "volume", "isotropy"):
            pairs.append((getattr(getattr(ma, part), key), getattr(getattr(mb, part), key)))
    pairs.append((ma.reachable, mb.reachable))
    axes = {"z": [0.7, 0.8], "roll": np.linspace(-0.1, 0.1, 5), "pitch": 0.05, "yaw": [0, 0.2]}
    ga, gb = casing.manipulability_grid(GEO, **axes), casing.manipulability_grid(FIXED, **axes)
    pairs += [(ga.rot.index, gb.rot.index), (ga.trans.volume_norm, gb.trans.volume_norm)]
    for x, y in pairs:
        np.testing.assert_array_equal(x, y)
    assert b.J_v5 is None and a.J_v5 is not None


def test_l5_needs_a_geometry_with_one():
    for fn in (
        lambda: casing.inverse_kinematics(FIXED, POSES, 0.3),
        lambda: casing.jacobians(FIXED, POSES, l5=0.3),
        lambda: casing.manipulability(FIXED, POSES, l5=0.3),
        lambda: casing.manipulability_grid(FIXED, z=0.8, roll=0, pitch=0, yaw=0, l5=0.3),
        lambda: casing.ellipsoid(FIXED, POSES[0], l5=0.3),
    ):
        with pytest.raises(ValueError, match=r"l5: the geometry has no l5 actuator"):
            call(fn)
    for fn in (
        lambda: casing.manipulability(FIXED, POSES, inputs="with-l5"),
        lambda: casing.manipulability_grid(FIXED, z=0.8, roll=0, pitch=0, yaw=0, inputs="with-l5"),
    ):
        with pytest.raises(ValueError, match=r"inputs: 'with-l5' needs a geometry with an l5"):
            call(fn)
    with pytest.raises(ValueError, match=r"inputs must be one of 'fixed-l5', 'with-l5'"):
        call(casing.manipulability, GEO, POSES, inputs="five")


# --------------------------------------------- kinematics with l5


@settings(max_examples=60)
@given(l5_geometries(), poses(n=6))
def test_lengths_with_l5_match_reference(geo, p):
    rng = np.random.default_rng(int(1e6 * abs(p[0, 0])))
    lo, hi = geo.l5.stroke
    l5 = rng.uniform(lo - 0.1, hi + 0.1, len(p))
    want = ref.inverse_kinematics_l5(geo.base, geo.platform, *ref_l5(geo), p, l5)
    assume(np.all(want > 1e-6))
    np.testing.assert_allclose(casing.inverse_kinematics(geo, p, l5), want, rtol=1e-10)


def test_l5_broadcasts_against_the_poses():
    l5 = np.linspace(0.15, 0.45, 7)
    one = casing.inverse_kinematics(GEO, POSES[1], l5)  # one pose, seven l5
    assert one.shape == (7, 4)
    for k, x in enumerate(l5):
        np.testing.assert_array_equal(one[k], casing.inverse_kinematics(GEO, POSES[1], x))
    grid = casing.inverse_kinematics(GEO, POSES[:, None, :], l5)
    assert grid.shape == (4, 7, 4)
    np.testing.assert_array_equal(grid[1], one)
    # l2 and l3 do not depend on l5; l1 and l4 do.
    assert np.ptp(one[:, 1:3], axis=0).max() == 0 and np.ptp(one[:, 0]) > 0.1
    j = casing.jacobians(GEO, POSES, l5=l5[:, None])
    assert j.J_v5.shape == (7, 4, 4, 5) and j.J_R5.shape == (7, 4, 3, 5)
    with pytest.raises(ValueError, match="do not broadcast"):
        casing.inverse_kinematics(GEO, POSES, [0.2, 0.3])
    with pytest.raises(ValueError, match=r"l5\[2\] is NaN"):
        call(casing.inverse_kinematics, GEO, POSES, [0.2, 0.3, np.nan, 0.3])
    with pytest.raises(ValueError, match=r"l5\[1, 0\] is inf"):
        call(casing.manipulability, GEO, POSES[:2], l5=[[0.2], [np.inf]])


def test_reachable_needs_l5_within_its_stroke():
    m = casing.manipulability(GEO, casing.NEUTRAL_POSE, l5=[0.15, 0.45, 0.1499, 0.46])
    np.testing.assert_array_equal(m.reachable, [True, True, False, False])
    assert np.isfinite(m.rot.volume).all()  # measures are computed all the same


@settings(max_examples=80)
@given(l5_geometries(), poses(n=4))
def test_j_v5_matches_reference(geo, p):
    l5 = np.full(len(p), geo.l5.mid) + np.array([0.0, 0.05, -0.05, 0.1])
    want = ref.jacobians_l5(geo.base, geo.platform, *ref_l5(geo), p, l5)
    assume(np.all(want["lengths"] > 1e-3))
    assume(np.all(np.linalg.cond(want["J_omega"]) < 1e6))
    got = casing.jacobians(geo, p, l5=l5)
    for key in ("J_v5", "J_T5", "J_R5"):
        assert_close_normwise(getattr(got, key), want[key], 1e-10, key)
    np.testing.assert_array_equal(got.J_v5[..., :4], got.J_v)


def test_j_v5_is_the_derivative_of_inverse_kinematics():
    """Move the plate with a random task velocity E = (ż, ω) while l5 moves at
    l̇5: central differences of the IK give L̇, and J_v5 [L̇; l̇5] must give
    back E. Every column of J_v5 takes part."""
    rng = np.random.default_rng(20260511)
    n = 800
    p = workspace_poses(n, seed=20260512)
    l5 = rng.uniform(0.15, 0.45, n)
    task = rng.normal(size=(n, 4))
    l5_rate = rng.normal(size=n)
    h = 1e-6
    rot = casing.rotation(p[:, 1], p[:, 2], p[:, 3])
    sides = []
    for sign in (1.0, -1.0):
        q = p.copy()
        q[:, 0] += sign * h * task[:, 0]
        q[:, 1], q[:, 2], q[:, 3] = rpy_from_rotation(rodrigues(sign * h * task[:, 1:]) @ rot)
        sides.append(casing.inverse_kinematics(GEO, q, l5 + sign * h * l5_rate))
    rates = (sides[0] - sides[1]) / (2 * h)
    j = casing.jacobians(GEO, p, l5=l5)
    assert not j.singular.any()
    got = np.einsum("nij,nj->ni", j.J_v5, np.column_stack([rates, l5_rate]))
    np.testing.assert_allclose(got, task, rtol=0, atol=1e-6 * np.abs(task).max())
    # and with l5's rate alone, the four-input J_v would be wrong
    wrong = np.einsum("nij,nj->ni", j.J_v, rates)
    assert np.abs(wrong - task).max() > 1e-2


# --------------------------------------------- five-input measures


def test_five_input_measures_are_the_svd_of_the_weighted_j_t5_and_j_r5():
    n = 300
    p = workspace_poses(n, seed=5)
    l5 = np.random.default_rng(6).uniform(0.15, 0.45, n)
    m = casing.manipulability(GEO, p, l5=l5, inputs="with-l5")
    m4 = casing.manipulability(GEO, p, l5=l5)
    want = ref.jacobians_l5(GEO.base, GEO.platform, *ref_l5(GEO), p, l5)
    w5 = np.append(GEO.max_rate, L5.max_rate)
    for part, key in (("trans", "J_T5"), ("rot", "J_R5")):
        sv, vol, iso = ref.part_measures(want[key], w5)
        got = getattr(m, part)
        np.testing.assert_allclose(got.singular_values, sv, rtol=0, atol=1e-12 * sv.max())
        np.testing.assert_allclose(got.volume, vol, rtol=1e-10)
        np.testing.assert_allclose(got.isotropy, iso, rtol=0, atol=1e-10)
        # a fifth input adds speed in every direction: σ_k can only grow
        assert np.all(got.singular_values >= getattr(m4, part).singular_values * (1 - 1e-12))
    np.testing.assert_array_equal(m.reachable, m4.reachable)
    np.testing.assert_array_equal(m.lengths, m4.lengths)
    e = casing.ellipsoid(GEO, p[3], "rot", l5=l5[3], inputs="with-l5")
    np.testing.assert_array_equal(e.semi_axes, m.rot.singular_values[3])
