"""Task stiffness against finite differences of the loaded equilibrium."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import workspace_poses
from reference import capability as cref
from reference import oscillator as ref

import casing

K = np.array([4e8, 3e8, 3.5e8, 5e8])
K5 = 6e8


def machine() -> casing.Geometry:
    g = casing.Geometry.default()
    assert g.l5 is not None
    l5 = casing.L5(*g.l5.arrays(), stiffness=K5)
    return casing.Geometry(*g.arrays(), l5=l5, stiffness=K)


POSES = workspace_poses(4, seed=5)
LOADS = [
    np.array([1e5, 0, 0, 0]),
    np.array([0, 2e5, 0, 0]),
    np.array([0, 0, 0, 1.5e6]),
    np.array([-3e5, 1e5, -2e5, 8e5]),
]


@pytest.mark.parametrize("i", range(len(POSES)))
def test_compliance_is_the_loaded_displacement(i):
    geo = machine()
    pose = POSES[i]
    s = casing.stiffness(geo, pose)
    for w in LOADS:
        eps = 1e-3  # loads of ~1e2..1e3 N(m): displacements of ~1e-6
        plus = cref.loaded_displacement(geo.base, geo.platform, pose, K, eps * w)
        minus = cref.loaded_displacement(geo.base, geo.platform, pose, K, -eps * w)
        fd = (plus - minus) / (2 * eps)
        want = s.compliance @ w
        np.testing.assert_allclose(want, fd, rtol=1e-5, atol=1e-7 * np.abs(fd).max())


@pytest.mark.parametrize("i", range(2))
def test_with_l5_yielding(i):
    geo = machine()
    assert geo.l5 is not None
    pose, l5 = POSES[i], 0.25 + 0.1 * i
    s = casing.stiffness(geo, pose, l5=l5, inputs="with-l5")
    fixed = casing.stiffness(geo, pose, l5=l5)
    guide = (geo.l5.anchor, geo.l5.direction, l5, K5)
    for w in LOADS:
        eps = 1e-3
        plus = cref.loaded_displacement(geo.base, geo.platform, pose, K, eps * w, guide)
        minus = cref.loaded_displacement(geo.base, geo.platform, pose, K, -eps * w, guide)
        fd = (plus - minus) / (2 * eps)
        np.testing.assert_allclose(s.compliance @ w, fd, rtol=1e-5, atol=1e-7 * np.abs(fd).max())
    # a yielding guide makes the machine softer
    assert np.all(np.linalg.eigvalsh(s.compliance - fixed.compliance) >= -1e-20)


def test_stiffness_is_the_inverse_and_the_parts_their_smallest():
    geo = machine()
    s = casing.stiffness(geo, POSES, direction="torque+")
    eye = np.broadcast_to(np.eye(4), (len(POSES), 4, 4))
    np.testing.assert_allclose(s.matrix @ s.compliance, eye, atol=1e-9)
    np.testing.assert_allclose(s.trans, 1.0 / s.compliance[:, 0, 0], rtol=1e-14)
    # smallest rotational stiffness: least 1 / (d^T C d) over unit torques
    rng = np.random.default_rng(3)
    d = rng.normal(size=(4000, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    for p in range(len(POSES)):
        c = s.compliance[p, 1:, 1:]
        sampled = 1.0 / np.einsum("ki,ij,kj->k", d, c, d)
        assert s.rot[p] <= sampled.min() * (1 + 1e-12)
        assert s.rot[p] == pytest.approx(1.0 / np.linalg.eigvalsh(c).max(), rel=1e-12)
        n = ref.rotation(*POSES[p, 1:])[:, 2]
        assert s.along is not None
        assert s.along[p] == pytest.approx(n @ c @ n, rel=1e-12)
    assert s.compliance.shape == (4, 4, 4) and s.rot.shape == (4,)


def test_bad_input():
    with pytest.raises(ValueError, match="stiffness"):
        casing.stiffness(casing.Geometry.default(), POSES[0])
    geo = machine()
    plain_l5 = casing.Geometry(*geo.arrays(), l5=casing.Geometry.default().l5, stiffness=K)
    with pytest.raises(ValueError, match="l5.stiffness"):
        casing.stiffness(plain_l5, POSES[0], inputs="with-l5")
    with pytest.raises(ValueError, match="direction must be one of"):
        casing.stiffness(geo, POSES[0], direction="torque")
    with pytest.raises(ValueError, match="zero"):
        casing.stiffness(geo, POSES[0], direction=[0, 0, 0, 0])
    with pytest.raises(ValueError, match="stiffness"):
        casing.Geometry(*geo.arrays(), stiffness=[1e8, 0, 1e8, 1e8])
