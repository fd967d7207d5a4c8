"""Measures and ellipsoids against the NumPy reference and numpy.linalg.svd."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import coincident_actuators, well_conditioned, workspace_poses
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference import oscillator as ref
from strategies import geometries, poses

import casing

# Tolerances. J_v agrees with the reference to ~1e-10 relative where
# cond(J_omega) < 1e6 (test_kinematics), and the SVDs are backward stable, so
# |Δσ_i| <= 1e-9 σ_1 for every i. Then |Δ(σ3/σ1)| <= 2e-9 and the volume,
# a product of three σ, has relative error <= 3e-9 σ1/σ3.
SV_TOL = 1e-9


@settings(max_examples=150)
@given(geometries(), poses(), st.sampled_from(["exact", "paper"]))
def test_measures_match_reference(geo, p, constraint):
    assume(well_conditioned(geo, p, constraint))
    got = casing.manipulability(geo, p, constraint)
    want = ref.manipulability(geo.base, geo.platform, geo.stroke, geo.max_rate, p, constraint)
    np.testing.assert_array_equal(got.reachable, want["reachable"])
    assert not got.singular.any()
    np.testing.assert_allclose(got.lengths, want["lengths"], rtol=1e-12)
    for part in ("trans", "rot"):
        g, w = getattr(got, part), want[part]
        sv = w["singular_values"]
        s1 = sv[:, :1]
        assert np.all(np.abs(g.singular_values - sv) <= SV_TOL * s1), part
        assert np.all(np.abs(g.isotropy - w["isotropy"]) <= 2 * SV_TOL), part
        rel = np.abs(g.volume - w["volume"]) / w["volume"]
        assert np.all(rel <= 3 * SV_TOL * sv[:, 0] / sv[:, 2]), part
        assert np.all((0 <= g.isotropy) & (g.isotropy <= 1))


def test_measures_are_the_svd_of_the_weighted_jacobians():
    """Independent of the reference: numpy's SVD of the package's own J W."""
    rng = np.random.default_rng(11)
    geo = casing.Geometry.default()
    p = np.column_stack(
        [
            rng.uniform(0.6, 1.0, 500),
            rng.uniform(-0.17, 0.17, (500, 2)),
            rng.uniform(-0.26, 0.26, 500),
        ]
    )
    jac = casing.jacobians(geo, p)
    m = casing.manipulability(geo, p)
    for part, j in (("trans", jac.J_T), ("rot", jac.J_R)):
        sv = np.linalg.svd(j * geo.max_rate, compute_uv=False)
        got = getattr(m, part)
        assert np.all(np.abs(got.singular_values - sv) <= 1e-13 * sv[:, :1])
        np.testing.assert_allclose(got.volume, 4 * np.pi / 3 * sv.prod(axis=1), rtol=1e-12)
        np.testing.assert_allclose(got.isotropy, sv[:, 2] / sv[:, 0], rtol=1e-12)


def approaching_singularity(s):
    """The default geometry with actuator 4 moved onto actuator 1 as s -> 0."""
    g = casing.Geometry.default()
    base, platform = g.base.copy(), g.platform.copy()
    base[3] = base[0] + s * np.array([0.3, -0.2, 0.1])
    platform[3] = platform[0] + s * np.array([-0.1, 0.4, 0.2])
    return casing.Geometry(base, platform, [[0.0, 5.0]] * 4, g.max_rate)


@pytest.mark.parametrize("part", ["trans", "rot"])
def test_smallest_singular_value_is_accurate_near_a_singularity(part):
    """σ_min to 1e-12·σ_max absolute while σ_min/σ_max falls to 1e-9.

    An eigen-decomposition of J'J'ᵀ would lose σ_min entirely here (its error
    is about ε σ_max² / σ_min); the second half of the test shows that this
    check would catch such an implementation.
    """
    pose = np.array([0.8, 0.03, -0.02, 0.05])
    ratios = []
    gram_errors = []
    for s in 10.0 ** -np.arange(1, 10):
        geo = approaching_singularity(s)
        jac = casing.jacobians(geo, pose)
        assert not jac.singular
        jw = getattr(jac, "J_T" if part == "trans" else "J_R") * geo.max_rate
        want = np.linalg.svd(jw, compute_uv=False)
        got = getattr(casing.manipulability(geo, pose), part).singular_values
        assert abs(got[2] - want[2]) <= 1e-12 * want[0], s
        assert np.all(np.abs(got - want) <= 1e-12 * want[0]), s
        ratios.append(want[2] / want[0])
        gram = np.sqrt(np.clip(np.linalg.eigvalsh(jw @ jw.T), 0, None))[::-1]
        gram_errors.append(abs(gram[2] - want[2]) / want[0])
    assert min(ratios) < 1e-8  # the poses really do approach a singularity
    assert max(gram_errors) > 1e-12  # and the naive method fails there


def test_unit_ball_volume_reference_matches_gamma():
    for k in range(1, 7):
        want = math.pi ** (k / 2) / math.gamma(k / 2 + 1)
        assert math.isclose(ref.unit_ball_volume(k), want, rel_tol=1e-14)


def test_singular_pose_measures_are_nan_never_inf():
    geo = coincident_actuators()
    m = casing.manipulability(geo, [[0.8, 0, 0, 0], [0.7, 0.1, 0.0, 0.1]])
    assert m.singular.all()
    for part in (m.trans, m.rot):
        for v in (part.singular_values, part.volume, part.isotropy):
            assert np.isnan(v).all() and not np.isinf(v).any()
    assert np.isfinite(m.lengths).all()
    e = casing.ellipsoid(geo, [0.8, 0, 0, 0])
    assert e.singular and np.isnan(e.semi_axes).all() and np.isnan(e.directions).all()


def test_shapes_are_kept():
    geo = casing.Geometry.default()
    one = casing.manipulability(geo, casing.NEUTRAL_POSE)
    assert one.trans.singular_values.shape == (3,)
    assert one.rot.volume.shape == () and one.singular.shape == ()
    batch = casing.manipulability(geo, np.tile(casing.NEUTRAL_POSE, (2, 5, 1)))
    assert batch.trans.singular_values.shape == (2, 5, 3)
    assert batch.lengths.shape == (2, 5, 4) and batch.reachable.shape == (2, 5)
    empty = casing.manipulability(geo, np.zeros((0, 4)))
    assert empty.rot.isotropy.shape == (0,)


@pytest.mark.parametrize("part", ["trans", "rot"])
@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_ellipsoid_axes_and_directions(part, constraint):
    geo = casing.Geometry.default()
    pose = np.array([0.85, 0.06, -0.04, 0.2])
    e = casing.ellipsoid(geo, pose, part, constraint)
    jac = casing.jacobians(geo, pose, constraint)
    jw = (jac.J_T if part == "trans" else jac.J_R) * geo.max_rate
    u, s, _ = np.linalg.svd(jw)
    np.testing.assert_allclose(e.semi_axes, s, rtol=1e-12)
    np.testing.assert_allclose(e.directions.T @ e.directions, np.eye(3), atol=1e-14)
    # Each direction is a left singular vector: |J'ᵀ u_j| = σ_j, and it
    # agrees with numpy's up to sign.
    np.testing.assert_allclose(np.linalg.norm(jw.T @ e.directions, axis=0), s, rtol=1e-12)
    np.testing.assert_allclose(np.abs(np.sum(u * e.directions, axis=0)), 1.0, atol=1e-12)
    want_c = ref.centre_from_rotation(pose[0], ref.rotation(*pose[1:]))
    np.testing.assert_allclose(e.centre, want_c, atol=1e-15)
    x, y, z = e.surface(8)
    assert x.shape == y.shape == z.shape == (8, 8)
    m = casing.manipulability(geo, pose, constraint)
    np.testing.assert_array_equal(e.semi_axes, getattr(m, part).singular_values)


def test_ellipsoid_bad_input():
    geo = casing.Geometry.default()
    with pytest.raises(ValueError, match="part must be one of 'trans', 'rot'"):
        casing.ellipsoid(geo, casing.NEUTRAL_POSE, "rotation")
    with pytest.raises(ValueError, match=r"pose must have shape \(4,\)"):
        casing.ellipsoid(geo, np.zeros(5))
    with pytest.raises(ValueError, match=r"pose must have shape \(4,\) or \(\.\.\., 4\)"):
        casing.ellipsoid(geo, np.zeros((2, 5)))
    with pytest.raises(ValueError, match=r"pose\[2\] is NaN"):
        casing.ellipsoid(geo, [0.8, 0, np.nan, 0])
    with pytest.raises(ValueError, match="tilts"):
        casing.ellipsoid(geo, [0.8, 2.0, 0, 0])


def test_yoshikawa_and_condition_match_numpy():
    """Yoshikawa's √det(J'J'ᵀ) and numpy's condition number of J' = J W, by
    the reference Jacobians; Mev is 4π/3 times Yoshikawa's (k = 3)."""
    geo = casing.Geometry.default()
    p = workspace_poses(300, seed=5)
    want = ref.jacobians(geo.base, geo.platform, p)
    got = casing.manipulability(geo, p)
    for part, key in (("trans", "J_T"), ("rot", "J_R")):
        jw = want[key] * geo.max_rate
        w = np.sqrt(np.linalg.det(jw @ np.swapaxes(jw, -1, -2)))
        kappa = np.linalg.cond(jw)
        g = getattr(got, part)
        np.testing.assert_allclose(g.yoshikawa, w, rtol=1e-8)
        np.testing.assert_allclose(g.condition, kappa, rtol=1e-8)
        np.testing.assert_allclose(g.volume, 4 * math.pi / 3 * w, rtol=1e-8)
        np.testing.assert_allclose(g.condition, 1 / g.isotropy, rtol=1e-12)


def test_grid_yoshikawa_and_condition_are_the_pointwise_ones():
    geo = casing.Geometry.default()
    grid = casing.manipulability_grid(geo, z=0.8, roll=[0.0, 0.1], pitch=0.05, yaw=[0.0, 0.2])
    poses = np.stack(np.meshgrid(grid.z, grid.roll, grid.pitch, grid.yaw, indexing="ij"), -1)
    m = casing.manipulability(geo, poses)
    for part in ("trans", "rot"):
        np.testing.assert_array_equal(getattr(grid, part).yoshikawa, getattr(m, part).yoshikawa)
        np.testing.assert_array_equal(getattr(grid, part).condition, getattr(m, part).condition)
    small = casing.manipulability_grid(geo, z=0.8, fields=["trans.index"])
    assert small.trans.yoshikawa is None and small.trans.condition is None


def test_ellipsoid_is_vectorised_over_poses():
    geo = casing.Geometry.default()
    poses = workspace_poses(6, seed=3).reshape(2, 3, 4)
    l5 = np.array([0.2, 0.3, 0.4])  # broadcast against the leading shape (2, 3)
    batch = casing.ellipsoid(geo, poses, "rot", l5=l5)
    assert batch.shape == (2, 3) and batch.directions.shape == (2, 3, 3, 3)
    assert batch.singular.shape == (2, 3) and batch.part == "rot"
    m = casing.manipulability(geo, poses, l5=l5)
    np.testing.assert_allclose(batch.semi_axes, m.rot.singular_values, rtol=1e-12)
    for i in np.ndindex(2, 3):
        one = casing.ellipsoid(geo, poses[i], "rot", l5=l5[i[1]])
        got = batch[i]
        assert got.shape == () and got.singular is False
        for name in ("centre", "semi_axes", "directions"):
            np.testing.assert_array_equal(getattr(got, name), getattr(one, name))
    assert batch[1].shape == (3,)
    with pytest.raises(ValueError, match="draws one ellipsoid"):
        batch.surface()
    with pytest.raises(IndexError):
        batch[0, 0, 0]
    with pytest.raises(IndexError, match="one pose"):
        batch[0, 0][0]
    with pytest.raises(ValueError, match=r"pose\[1, 2\]"):
        bad = poses.copy()
        bad[1, 2, 1] = 2.0  # a tilt of more than 90°
        casing.ellipsoid(geo, bad)
