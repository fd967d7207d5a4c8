"""Forward kinematics says when it converged to another assembly mode than
its start's (the sign of det J_omega), and how well conditioned J_omega is
at the solution; checked against the NumPy reference Jacobians."""

from __future__ import annotations

import numpy as np
from reference import oscillator as ref

import casing

GEO = casing.Geometry.default()
FIXED = GEO.without_l5()


def wide_poses(n: int, seed: int, degrees: float = 40.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    tilt = np.deg2rad(degrees)
    return np.column_stack([rng.uniform(0.6, 1.0, n), rng.uniform(-tilt, tilt, (n, 3))])


def reference_modes(poses: np.ndarray, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    jac = ref.jacobians(FIXED.base, FIXED.platform, poses)
    j0 = ref.jacobians(FIXED.base, FIXED.platform, start)
    changed = np.sign(np.linalg.det(jac["J_omega"])) != np.sign(np.linalg.det(j0["J_omega"]))
    return changed, jac["rcond"]


def test_mode_changed_and_rcond_match_the_reference_from_the_neutral_pose():
    poses = wide_poses(600, seed=5, degrees=60.0)
    f = casing.forward_kinematics(FIXED, casing.inverse_kinematics(FIXED, poses))
    ok = f.converged
    assert ok.sum() > 500
    changed, rcond = reference_modes(f.poses[ok], np.array(casing.NEUTRAL_POSE))
    np.testing.assert_array_equal(f.mode_changed[ok], changed)
    np.testing.assert_allclose(f.rcond[ok], rcond, rtol=1e-9)
    assert changed.any() and not changed.all()  # at 60 degrees, a few percent change mode
    assert not f.mode_changed[~ok].any() and np.isnan(f.rcond[~ok]).all()
    assert f.mode_changed.dtype == bool and f.rcond.shape == f.converged.shape


def test_mode_is_judged_against_each_given_start():
    poses = wide_poses(40, seed=9)
    lengths = casing.inverse_kinematics(FIXED, poses)
    # Started at the true pose, the solver stays there: same mode.
    f = casing.forward_kinematics(FIXED, lengths, initial=poses)
    assert f.converged.all() and not f.mode_changed.any()
    changed, _ = reference_modes(f.poses, poses)
    np.testing.assert_array_equal(f.mode_changed, changed)


def test_mode_fields_with_an_l5_and_a_batch_shape():
    poses = wide_poses(12, seed=2).reshape(3, 4, 4)
    l5 = np.array([0.2, 0.3, 0.35, 0.4])
    f = casing.forward_kinematics(GEO, casing.inverse_kinematics(GEO, poses, l5), l5)
    assert f.mode_changed.shape == (3, 4) and f.rcond.shape == (3, 4)
    jac = casing.jacobians(GEO, np.where(f.converged[..., None], f.poses, 0.8), l5=l5)
    np.testing.assert_array_equal(f.rcond[f.converged], jac.rcond[f.converged])
    assert "mode_changed" in repr(f)
