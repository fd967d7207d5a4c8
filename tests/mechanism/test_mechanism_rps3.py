"""The 3-RPS: its parasitic motion against scipy's root finder and the
symmetric machine's closed form, its twist basis against central
differences of the solved pose, and its Jacobians against the reference."""

from __future__ import annotations

import numpy as np
import pytest
from reference import mechanism as ref

import casing

RB, RP = 0.6, 0.35


def tripod() -> casing.Mechanism:
    return casing.machines.rps3(RB, RP, stroke=(0.4, 1.4), max_rate=[0.1, 0.12, 0.08])


TASK = np.array([[0.8, 0.0, 0.0], [0.8, 0.1, -0.2], [0.6, -0.3, 0.25], [1.0, 0.35, 0.3]])


def test_the_closed_form_is_a_root_of_the_joint_constraints():
    """The reference's two forms of the parasitic motion agree."""
    base, plat, axes = ref.rps3_joints(RB, RP)
    for z, roll, pitch in TASK:
        closed = ref.rps3_closed_form(RP, roll, pitch)
        found = ref.rps3_parasitic(base, plat, axes, z, roll, pitch)
        np.testing.assert_allclose(found, closed, atol=1e-13)


def test_parasitic_motion_matches_the_root_finder():
    m = tripod()
    full = casing.platform_pose(m, TASK)
    assert full.shape == (4, 6)
    base, plat, axes = ref.rps3_joints(RB, RP)
    for k, (z, roll, pitch) in enumerate(TASK):
        x, y, yaw = ref.rps3_parasitic(base, plat, axes, z, roll, pitch)
        np.testing.assert_allclose(full[k], [x, y, z, roll, pitch, yaw], atol=1e-13)
    # Level poses have no parasitic motion; tilted ones a yaw of second order.
    np.testing.assert_array_equal(full[0, [0, 1, 5]], 0.0)
    assert abs(full[1, 5]) > 1e-3


def test_an_asymmetric_tripod_matches_the_root_finder():
    """Axes and joints off the symmetric design: only the root finder knows."""
    base, plat, axes = ref.rps3_joints(RB, RP)
    base = base + [[0.02, -0.01, 0.0], [0.0, 0.03, 0.01], [-0.02, 0.0, 0.0]]
    plat = plat * [[1.0, 1.0, 1.0], [1.1, 1.1, 1.0], [0.9, 0.9, 1.0]]
    axes = axes + [[0.05, 0.0, 0.02], [0.0, 0.0, -0.03], [0.02, 0.05, 0.0]]
    m = casing.Mechanism("rps3", base, plat, (0.4, 1.4), 0.1, axes=axes)
    full = casing.platform_pose(m, TASK)
    unit = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    for k, (z, roll, pitch) in enumerate(TASK):
        x, y, yaw = ref.rps3_parasitic(base, plat, unit, z, roll, pitch)
        np.testing.assert_allclose(full[k], [x, y, z, roll, pitch, yaw], atol=1e-12)


def test_twist_basis_and_jacobians_match_the_reference():
    m = tripod()
    base, plat, axes = ref.rps3_joints(RB, RP)
    j = casing.jacobians(m, TASK)
    mm = casing.manipulability(m, TASK)
    assert j.G.shape == (4, 6, 3) and j.J_v.shape == (4, 3, 3) and j.J_T.shape == (4, 3, 3)
    for k, e in enumerate(TASK):
        g = ref.twist_basis_fd(lambda e: ref.rps3_pose(base, plat, axes, e), e)
        np.testing.assert_allclose(j.G[k], g, atol=1e-8)
        want = ref.jacobians(base, plat, *ref.rps3_pose(base, plat, axes, e), j.G[k])
        for f in ("J_b", "J_v", "J_T", "J_R"):
            np.testing.assert_allclose(getattr(j, f)[k], want[f], rtol=1e-9, atol=1e-11, err_msg=f)
        w = ref.measures(want["J_T"], m.max_rate)
        np.testing.assert_allclose(mm.trans.singular_values[k], w["singular_values"], rtol=1e-9)
    assert j.solved.all() and not j.singular.any()


def test_inverse_kinematics_moves_each_leg_alone():
    """Finite differences of the reference's inverse kinematics along the
    task velocities J_v[:, c] change leg c alone."""
    m = tripod()
    base, plat, axes = ref.rps3_joints(RB, RP)
    e = TASK[1]
    j = casing.jacobians(m, e)
    h = 1e-6
    for c in range(3):
        d = h * j.J_v[:, c]
        lp = ref.lengths(base, plat, *ref.rps3_pose(base, plat, axes, e + d))
        lm = ref.lengths(base, plat, *ref.rps3_pose(base, plat, axes, e - d))
        np.testing.assert_allclose((lp - lm) / (2 * h), np.eye(3)[c], atol=1e-7)


def test_grid_of_the_tripod():
    m = tripod()
    g = casing.manipulability_grid(m, z=[0.7, 0.9], roll=[-0.1, 0.0, 0.1], pitch=0.05)
    assert g.shape == (2, 3, 1) and g.solved.all()
    assert repr(g).startswith("<MechanismGrid")


def test_rps3_needs_its_axes():
    base, plat, _ = ref.rps3_joints(RB, RP)
    with pytest.raises(ValueError, match="3 revolute axes"):
        casing.Mechanism("rps3", base, plat, (0.4, 1.4), 0.1)
    with pytest.raises(ValueError, match=r"leg.axis\[1\]"):
        casing.Mechanism(
            "rps3", base, plat, (0.4, 1.4), 0.1, axes=[[1, 0, 0], [0, 0, 0], [0, 1, 0]]
        )


def test_poses_newton_does_not_reach_are_nan_and_flagged():
    """Extreme tilts: each pose is either solved (a root of the joint
    constraints, as the reference checks) or NaN everywhere with
    ``solved`` False. At roll = pitch = 1.5 rad the level pose's start is
    outside Newton's reach in its twelve steps."""
    m = tripod()
    base, plat, axes = ref.rps3_joints(RB, RP)
    task = np.array([[0.8, 1.5, 1.5], [0.8, 1.0, -1.0], [0.7, 1.2, 0.4]])
    full = casing.platform_pose(m, task)
    j = casing.jacobians(m, task)
    mm = casing.manipulability(m, task)
    for k, (z, roll, pitch) in enumerate(task):
        if j.solved[k]:
            x, y, _, _, _, yaw = full[k]
            res = ref.rps3_residual(base, plat, axes, z, roll, pitch, [x, y, yaw])
            assert np.abs(res).max() < 1e-12
        else:
            assert np.isnan(full[k]).all() and np.isnan(j.J_v[k]).all()
            assert np.isnan(mm.trans.volume[k]) and not mm.reachable[k] and not j.singular[k]
    assert not j.solved[0]


def test_rps3_refuses_bad_radii_naming_them():
    with pytest.raises(ValueError, match="^platform_radius must be positive, got -0.3$"):
        casing.machines.rps3(0.6, -0.3, stroke=(0.4, 1.4), max_rate=0.1)
    with pytest.raises(ValueError, match="^base_radius must be a scalar, got shape \\(2,\\)$"):
        casing.machines.rps3([0.6, 0.6], 0.3, stroke=(0.4, 1.4), max_rate=0.1)
