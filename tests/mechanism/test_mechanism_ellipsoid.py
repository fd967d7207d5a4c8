"""casing.ellipsoid of any Mechanism: the ellipsoid {J' q' : |q'| <= 1}
checked against the NumPy reference (J' J'^T = U diag(σ²) U^T, σ its
singular values), its centre the platform origin, NaN and flagged where
singular or unsolved; shapes kept."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import mechanism as ref

import casing

HEXAPOD = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
TRIPOD = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)


def reference_outer(q, part):
    r, p = ref.stewart_pose(q)
    j = ref.jacobians(HEXAPOD.base, HEXAPOD.platform, r, p, np.eye(6))
    jw = j["J_T" if part == "trans" else "J_R"] @ np.diag(HEXAPOD.max_rate)
    return jw @ jw.T, np.linalg.svd(jw, compute_uv=False), p


@pytest.mark.parametrize("part", ["trans", "rot"])
def test_a_hexapods_ellipsoid_is_the_references(part):
    poses = np.array([[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.1, -0.05, 1.1, 0.1, 0.05, 0.2]])
    e = casing.ellipsoid(HEXAPOD, poses, part)
    assert e.shape == (2,) and e.part == part
    for k, q in enumerate(poses):
        outer, sv, origin = reference_outer(q, part)
        u, s = e.directions[k], e.semi_axes[k]
        np.testing.assert_allclose(u @ np.diag(s**2) @ u.T, outer, rtol=1e-9, atol=1e-15)
        np.testing.assert_allclose(s, sv, rtol=1e-9)
        np.testing.assert_allclose(u.T @ u, np.eye(3), atol=1e-12)
        np.testing.assert_allclose(e.centre[k], origin, atol=1e-15)
    # the semi-axes are the measures' singular values, bit for bit
    m = casing.manipulability(HEXAPOD, poses)
    np.testing.assert_array_equal(e.semi_axes, getattr(m, part).singular_values)
    one = casing.ellipsoid(HEXAPOD, poses[1], part)
    assert one.shape == () and one.singular is False
    np.testing.assert_array_equal(one.semi_axes, e.semi_axes[1])


def test_a_3rps_ellipsoid_centre_is_its_platform_origin_with_parasitic_motion():
    poses = np.array([[0.8, 0.1, -0.1], [0.9, 0.0, 0.2]])
    e = casing.ellipsoid(TRIPOD, poses, "trans")
    full = casing.platform_pose(TRIPOD, poses)
    np.testing.assert_array_equal(e.centre, full[:, :3])
    assert np.abs(full[:, :2]).max() > 1e-4  # x, y move: the parasitic motion
    m = casing.manipulability(TRIPOD, poses)
    np.testing.assert_array_equal(e.semi_axes, m.trans.singular_values)


def test_singular_and_unsolved_poses_are_nan_and_flagged():
    # a flat hexapod at z = 0 is singular (every leg in the base plane)
    e = casing.ellipsoid(HEXAPOD, [[0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0, 0, 1.0, 0, 0, 0]], "rot")
    np.testing.assert_array_equal(e.singular, [True, False])
    assert np.isnan(e.semi_axes[0]).all() and np.isnan(e.directions[0]).all()
    with pytest.raises(ValueError, match="l5: only for a casing.Geometry"):
        casing.ellipsoid(HEXAPOD, np.zeros(6), l5=0.3)
    with pytest.raises(ValueError, match="part must be"):
        casing.ellipsoid(HEXAPOD, np.zeros(6), "speed")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"poses must have shape \(\.\.\., 6\)"):
        casing.ellipsoid(HEXAPOD, np.zeros(4))


@settings(max_examples=20)
@given(st.lists(st.floats(-0.15, 0.15), min_size=6, max_size=6), st.floats(0.8, 1.4))
def test_fuzz_the_ellipsoid_is_the_references(offsets, z):
    q = np.array(offsets)
    q[2] = z
    e = casing.ellipsoid(HEXAPOD, q, "trans")
    outer, _, _ = reference_outer(q, "trans")
    if not e.singular:
        u, s = e.directions, e.semi_axes
        np.testing.assert_allclose(u @ np.diag(s**2) @ u.T, outer, rtol=1e-8, atol=1e-14)


@pytest.mark.parametrize("part", ["trans", "rot"])
@pytest.mark.parametrize("inputs", ["fixed-l5", "with-l5"])
def test_the_oscillator_as_a_mechanism_has_its_geometrys_ellipsoids(part, inputs):
    """Semi-axes and centre bit for bit the Geometry's native ellipsoid; the
    same ellipsoid (J' J'^T) to rounding, whatever the singular vectors' signs."""
    from casing.mechanism import Guide

    geo = casing.Geometry.default()
    j = geo.l5
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    m = casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )
    poses = np.array([[0.8, 0.1, -0.1, 0.2], [0.75, 0.0, 0.2, -0.1]])
    a = casing.ellipsoid(geo, poses, part, inputs=inputs)
    b = casing.ellipsoid(m, poses, part, inputs=inputs)
    np.testing.assert_array_equal(b.semi_axes, a.semi_axes)
    np.testing.assert_array_equal(b.centre, a.centre)

    def outer(e):
        return np.einsum("...ij,...j,...kj->...ik", e.directions, e.semi_axes**2, e.directions)

    np.testing.assert_allclose(outer(b), outer(a), rtol=1e-12, atol=1e-15)
