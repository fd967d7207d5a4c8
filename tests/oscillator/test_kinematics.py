"""Kinematics against the NumPy reference, finite differences and the formulas of docs/model.md."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
from helpers import (
    assert_close_normwise,
    coincident_actuators,
    rodrigues,
    rpy_from_rotation,
    well_conditioned,
)
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from reference import oscillator as ref
from strategies import floats, geometries, poses

import casing

# --------------------------------------------------------------- rotation


def spec_rotation(roll, pitch, yaw):
    """The rotation matrix of docs/model.md, typed entry by entry."""
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


@given(floats(-3.2, 3.2), floats(-3.2, 3.2), floats(-3.2, 3.2))
def test_rotation_matches_spec_matrix_and_is_orthonormal(roll, pitch, yaw):
    r = casing.rotation(roll, pitch, yaw)
    assert r.shape == (3, 3)
    np.testing.assert_allclose(r, spec_rotation(roll, pitch, yaw), rtol=0, atol=1e-15)
    np.testing.assert_allclose(r @ r.T, np.eye(3), rtol=0, atol=1e-15)
    assert abs(np.linalg.det(r) - 1.0) < 1e-14
    np.testing.assert_allclose(r, ref.rotation(roll, pitch, yaw), rtol=0, atol=1e-15)


def test_rotation_broadcasts():
    r = casing.rotation(np.zeros((2, 1)), np.array([0.1, 0.2, 0.3]), 0.5)
    assert r.shape == (2, 3, 3, 3)
    np.testing.assert_allclose(r[1, 2], spec_rotation(0.0, 0.3, 0.5), atol=1e-15)


# ------------------------------------------------------ inverse kinematics


@given(geometries(), poses())
def test_lengths_match_reference(geo, p):
    want = ref.inverse_kinematics(geo.base, geo.platform, p)
    # A zero-length actuator is an error (tested in test_inputs.py).
    assume(np.all(want > 1e-6))
    got = casing.inverse_kinematics(geo, p)
    np.testing.assert_allclose(got, want, rtol=1e-10, atol=0)


def test_default_geometry_is_the_spec_table():
    g = casing.Geometry.default()
    np.testing.assert_array_equal(g.base, ref.DEFAULT_BASE)
    np.testing.assert_array_equal(g.platform, ref.DEFAULT_PLATFORM)
    np.testing.assert_array_equal(g.stroke, ref.DEFAULT_STROKE)
    np.testing.assert_array_equal(g.max_rate, ref.DEFAULT_MAX_RATE)


def test_neutral_pose_is_inside_every_stroke():
    g = casing.Geometry.default()
    lengths = casing.inverse_kinematics(g, casing.NEUTRAL_POSE)
    assert np.all((g.stroke[:, 0] <= lengths) & (lengths <= g.stroke[:, 1]))


# --------------------------------------------------------------- Jacobians


@settings(max_examples=150)
@given(geometries(), poses(), st.sampled_from(["exact", "paper"]))
def test_jacobians_match_reference(geo, p, constraint):
    assume(well_conditioned(geo, p, constraint))
    got = casing.jacobians(geo, p, constraint)
    want = ref.jacobians(geo.base, geo.platform, p, constraint)
    for key in ("J_b", "G", "J_omega", "J_v", "J_T", "J_R"):
        assert_close_normwise(getattr(got, key), want[key], 1e-10, key)
    np.testing.assert_allclose(got.lengths, want["lengths"], rtol=1e-12)
    np.testing.assert_allclose(got.rcond, want["rcond"], rtol=1e-6)
    assert not got.singular.any()


def exact_inverse(a):
    """The exact inverse of a float matrix, in rationals (Gauss-Jordan)."""
    n = len(a)
    m = [
        [Fraction(float(x)) for x in row] + [Fraction(int(i == j)) for j in range(n)]
        for i, row in enumerate(a)
    ]
    for k in range(n):
        pivot = next(i for i in range(k, n) if m[i][k] != 0)
        m[k], m[pivot] = m[pivot], m[k]
        m[k] = [x / m[k][k] for x in m[k]]
        for i in range(n):
            if i != k and m[i][k] != 0:
                f = m[i][k]
                m[i] = [x - f * y for x, y in zip(m[i], m[k], strict=True)]
    return np.array([[float(x) for x in row[n:]] for row in m])


# Geometries whose J_omega has two small singular values (hypothesis found
# the first: the adjugate inverse used before gave J_v to 1.8e-10 there,
# pivoted elimination to 7.5e-14), and random ones near singular.
HARD = [
    (
        [[1, 0, 0], [0, 0, 0], [0, 0, 2.14087791e-04], [0, 0, 1e-3]],
        [[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 0, 0]],
        [1.0, 0.25, 0.25, 0.0],
    ),
    (
        [[1, 0, 0], [0, 1, 0], [0, 0, 1e-4], [1e-4, 0, 0]],
        [[0, 0, 0], [0, 0, 0], [1, 0, 0], [0, 1e-4, 0]],
        [0.8, 0.1, -0.2, 0.3],
    ),
]


def test_j_v_is_the_inverse_to_kappa_eps_where_singular_values_cluster():
    """J_v = J_ω⁻¹·diag(L) against the exact inverse of the package's own
    J_ω: within a small multiple of cond(J_ω)·ε, the accuracy of an inverse
    by pivoted elimination, also where two singular values are small."""
    rng = np.random.default_rng(20261213)
    cases = list(HARD)
    for _ in range(60):
        base = rng.uniform(-1, 1, (4, 3))
        platform = rng.uniform(-1, 1, (4, 3))
        scale = 10.0 ** rng.uniform(-6, -2)
        base[3] = base[2] + scale * rng.uniform(-1, 1, 3)
        platform[3] = platform[2] + scale * rng.uniform(-1, 1, 3)
        base[:, 2] = np.minimum(base[:, 2], 0.0)
        pose = [rng.uniform(0.5, 1.5), *rng.uniform(-0.3, 0.3, 3)]
        cases.append((base, platform, pose))
    checked = 0
    for base, platform, pose in cases:
        geo = casing.Geometry(
            base=np.array(base, float),
            platform=np.array(platform, float),
            stroke=np.array([[0.0, 10.0]] * 4),
            max_rate=np.full(4, 0.5),
        )
        j = casing.jacobians(geo, np.array(pose))
        if j.singular:
            continue
        want = exact_inverse(j.J_omega) * j.lengths
        kappa = np.linalg.cond(j.J_omega)
        err = np.abs(j.J_v - want).max() / np.abs(want).max()
        assert err <= 4 * kappa * np.finfo(float).eps, (pose, kappa, err)
        checked += 1
    assert checked > 40


def test_exact_model_is_the_derivative_of_inverse_kinematics():
    """J_v⁻¹ equals central differences of the package's IK along (ż, ω)."""
    rng = np.random.default_rng(20261212)
    geo = casing.Geometry.default()
    n = 1200
    p = np.column_stack(
        [
            rng.uniform(0.6, 1.0, n),
            rng.uniform(-0.17, 0.17, n),
            rng.uniform(-0.17, 0.17, n),
            rng.uniform(-0.26, 0.26, n),
        ]
    )
    h = 1e-6
    rot = casing.rotation(p[:, 1], p[:, 2], p[:, 3])
    fd = np.empty((n, 4, 4))
    for k in range(4):
        sides = []
        for sign in (1.0, -1.0):
            q = p.copy()
            if k == 0:
                q[:, 0] += sign * h
            else:
                w = np.zeros((n, 3))
                w[:, k - 1] = sign * h
                roll, pitch, yaw = rpy_from_rotation(rodrigues(w) @ rot)
                q[:, 1], q[:, 2], q[:, 3] = roll, pitch, yaw
            sides.append(casing.inverse_kinematics(geo, q))
        fd[:, :, k] = (sides[0] - sides[1]) / (2 * h)
    jac = casing.jacobians(geo, p, "exact")
    assert not jac.singular.any()
    assert_close_normwise(np.linalg.inv(jac.J_v), fd, 1e-6, "J_v^-1 vs FD")


def test_exact_model_derivative_on_random_geometries():
    """The same finite-difference check with random geometries (reference IK)."""
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(200):
        base = rng.uniform(-1.8, 1.8, (4, 3))
        platform = rng.uniform(-1.5, 1.5, (4, 3))
        base[:, 2] *= 0.2
        platform[:, 2] *= 0.1
        geo = casing.Geometry(base, platform, [[0.0, 5.0]] * 4, [0.1] * 4)
        p = np.array([[rng.uniform(0.5, 1.2), *rng.uniform(-0.3, 0.3, 2), rng.uniform(-3, 3)]])
        if not well_conditioned(geo, p, limit=1e4):
            continue
        rot = ref.rotation(p[:, 1], p[:, 2], p[:, 3])
        h = 1e-6
        fd = np.empty((4, 4))
        for k in range(4):
            dz = h if k == 0 else 0.0
            w = np.zeros(3)
            if k:
                w[k - 1] = h
            plus = ref.lengths_from_rotation(base, platform, p[:, 0] + dz, rodrigues(w) @ rot)
            minus = ref.lengths_from_rotation(base, platform, p[:, 0] - dz, rodrigues(-w) @ rot)
            fd[:, k] = ((plus - minus) / (2 * h))[0]
        jac = casing.jacobians(geo, p[0], "exact")
        assert_close_normwise(np.linalg.inv(jac.J_v), fd, 1e-6, "J_v^-1 vs FD")
        checked += 1
    assert checked > 100


@given(geometries(), poses(n=4))
def test_paper_j_omega_rows_are_the_corrected_formula(geo, p):
    rot = ref.rotation(p[:, 1], p[:, 2], p[:, 3])
    legs, rb, c = ref.legs_from_rotation(geo.base, geo.platform, p[:, 0], rot)
    # A zero-length actuator is refused (tested with the inputs), not a row.
    assume(np.all(np.linalg.norm(legs, axis=-1) > 1e-6))
    jac = casing.jacobians(geo, p, "paper")
    m = np.cross(rb, legs)
    x, y, z = c[:, None, 0], c[:, None, 1], c[:, None, 2]
    lx, ly, lz = legs[..., 0], legs[..., 1], legs[..., 2]
    want = np.stack(
        [
            lz,
            -ly * z + m[..., 0],
            lx * z + m[..., 1],
            -lx * y + ly * x + m[..., 2],
        ],
        axis=-1,
    )
    assert_close_normwise(jac.J_omega, want, 1e-13, "paper J_omega")


@given(geometries(), floats(0.4, 1.4), floats(-3.1, 3.1))
def test_models_coincide_when_level(geo, z, yaw):
    p = np.array([z, 0.0, 0.0, yaw])
    exact = casing.jacobians(geo, p, "exact")
    paper = casing.jacobians(geo, p, "paper")
    assert_close_normwise(exact.G, paper.G, 1e-15, "G")
    assert_close_normwise(exact.J_omega, paper.J_omega, 1e-14, "J_omega")


def test_models_differ_by_a_few_percent_when_tilted():
    geo = casing.Geometry.default()
    p = np.array([0.8, 0.1, 0.0, 0.0])
    exact = casing.jacobians(geo, p, "exact").J_v
    paper = casing.jacobians(geo, p, "paper").J_v
    rel = np.max(np.abs(exact - paper)) / np.max(np.abs(exact))
    assert 1e-3 < rel < 0.1


def test_singular_pose_gives_nan_and_flag():
    # Two actuators with the same base and platform points: identical rows of
    # J_b, so J_omega is singular at every pose.
    geo = coincident_actuators()
    jac = casing.jacobians(geo, [[0.8, 0.0, 0.0, 0.0], [0.9, 0.05, 0.02, 0.1]])
    assert jac.singular.all()
    for key in ("J_v", "J_T", "J_R"):
        assert np.isnan(getattr(jac, key)).all()
    assert np.isfinite(jac.J_omega).all()
    assert not np.isinf(jac.J_v).any()


def test_shapes_are_kept():
    geo = casing.Geometry.default()
    one = casing.jacobians(geo, casing.NEUTRAL_POSE)
    assert one.J_v.shape == (4, 4) and one.singular.shape == ()
    batch = casing.jacobians(geo, np.tile(casing.NEUTRAL_POSE, (2, 3, 1)))
    assert batch.J_b.shape == (2, 3, 4, 6)
    assert batch.G.shape == (2, 3, 6, 4)
    assert batch.J_T.shape == (2, 3, 3, 4)
    assert batch.rcond.shape == (2, 3)
    assert casing.inverse_kinematics(geo, np.zeros((0, 4))).shape == (0, 4)


def test_threads_do_not_change_results():
    rng = np.random.default_rng(3)
    p = np.column_stack(
        [
            rng.uniform(0.6, 1, 5000),
            rng.uniform(-0.1, 0.1, (5000, 2)),
            rng.uniform(-0.2, 0.2, 5000),
        ]
    )
    geo = casing.Geometry.default()
    a = casing.jacobians(geo, p, threads=1)
    b = casing.jacobians(geo, p, threads=2)
    np.testing.assert_array_equal(a.J_v, b.J_v)


@pytest.mark.parametrize("constraint", ["exact", "paper"])
def test_jacobians_at_neutral_pose_by_hand(constraint):
    """At the level neutral pose both models give V = (z ωy, −z ωx, ż)."""
    geo = casing.Geometry.default()
    jac = casing.jacobians(geo, casing.NEUTRAL_POSE, constraint)
    want_g = np.zeros((6, 4))
    want_g[0, 2], want_g[1, 1], want_g[2, 0] = 0.8, -0.8, 1.0
    want_g[3:, 1:] = np.eye(3)
    np.testing.assert_allclose(jac.G, want_g, atol=1e-15)
    # ż alone: every leg lengthens by l_z / L per unit ż.
    lengths = jac.lengths
    legs = ref.DEFAULT_PLATFORM + [0, 0, 0.8] - ref.DEFAULT_BASE
    np.testing.assert_allclose(np.linalg.inv(jac.J_v)[:, 0], legs[:, 2] / lengths, rtol=1e-14)
