"""Joint angles and leg clearances against the sampled segments."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import workspace_poses
from reference import capability as cref
from reference import oscillator as ref

import casing

LIMITS = np.array([[0.75, 0.7], [0.3, 0.35], [0.3, 0.35], [0.75, 0.7]])
DIAMETER = np.array([0.25, 0.2, 0.2, 0.25])


def machine(**kw) -> casing.Geometry:
    g = casing.Geometry.default()
    data = {"joint_limits": LIMITS, "leg_diameter": DIAMETER, **kw}
    return casing.Geometry(*g.arrays(), l5=g.l5, **data)


POSES = workspace_poses(8, seed=11)


def test_angles_and_clearance_against_the_segments():
    geo = machine()
    lim = casing.limits(geo, POSES)
    for p, pose in enumerate(POSES):
        rot = ref.rotation(*pose[1:])
        legs, rb, c = ref.legs_from_rotation(geo.base, geo.platform, pose[0], rot)
        base = geo.base
        top = c + rb
        for i in range(4):
            np.testing.assert_allclose(
                lim.joint_angles[p, i],
                [
                    cref.cone_angle(legs[i], np.array([0, 0, 1.0])),
                    cref.cone_angle(legs[i], rot[:, 2]),
                ],
                atol=1e-12,
            )
        best, slack = np.inf, 0.0
        for i in range(4):
            for j in range(i + 1, 4):
                if (i, j) == (0, 3):  # one base joint
                    continue
                d, step = cref.sampled_distance(base[i], top[i], base[j], top[j])
                got = d - (DIAMETER[i] + DIAMETER[j]) / 2
                if got < best:
                    best, slack = got, step
        # the exact distance is below every sampled one, and within a step of it
        assert best - slack <= lim.clearance[p] <= best + 1e-12
    margin = (LIMITS - lim.joint_angles).min(axis=(1, 2))
    np.testing.assert_allclose(lim.joint_margin, margin, atol=1e-12)


def test_distance_of_known_segments_through_the_kernel():
    """Two legs whose closest points are interior, at a distance known exactly."""
    base = np.array([[[0.0, 0, 0], [1.0, -1, 1], [5.0, 5, 0], [9.0, 9, 0]]])
    top = np.array([[[2.0, 0, 0], [1.0, 1, 1], [5.0, 5, 1], [9.0, 9, 1]]])
    axes = np.broadcast_to([0, 0, 1.0], base.shape).copy()
    from casing import _casing

    angles, clearance, pair = _casing.leg_limits(base, top, axes, axes, np.array([0.1, 0.3, 0, 0]))
    assert clearance[0] == pytest.approx(1.0 - 0.2, abs=1e-15)
    assert pair[0].tolist() == [0, 1]
    assert angles[0, 0, 0] == pytest.approx(np.pi / 2, abs=1e-15)


def test_feasible_is_reachable_and_within_every_limit():
    geo = machine()
    lim = casing.limits(geo, POSES)
    reach = casing.manipulability(geo, POSES).reachable
    np.testing.assert_array_equal(lim.reachable, reach)
    want = reach & (lim.joint_margin >= 0) & (lim.clearance >= 0)
    np.testing.assert_array_equal(lim.feasible, want)
    np.testing.assert_array_equal(casing.feasible(geo, POSES), want)
    # tight cones make poses infeasible but leave them reachable
    tight = casing.limits(machine(joint_limits=[0.2, 0.2]), POSES)
    assert np.any(tight.reachable & ~tight.feasible)
    assert np.all(tight.joint_margin < lim.joint_margin)
    labels = tight.labels
    assert labels[:4] == ("l1 stroke", "l2 stroke", "l3 stroke", "l4 stroke")
    assert labels[-1] == "clearance"
    bound = [labels[b] for b in tight.binding[~tight.feasible]]
    assert all("joint" in b or "stroke" in b for b in bound)
    assert np.all(tight.margin[~tight.feasible] < 0)
    assert np.all(tight.margin[tight.feasible] >= 0)


def test_fat_legs_collide():
    geo = machine(leg_diameter=2.2, joint_limits=np.pi)  # l2 and l3 are 2.2 m apart
    lim = casing.limits(geo, POSES)
    assert np.all(lim.clearance < 0) and not np.any(lim.feasible)
    assert {tuple(p) for p in lim.clearance_pair.tolist()} <= {
        (0, 1),
        (0, 2),
        (1, 2),
        (1, 3),
        (2, 3),
    }
    elsewhere_fine = lim.reachable & (lim.joint_margin >= 0)
    assert np.any(elsewhere_fine)
    assert np.all(np.array(lim.labels)[lim.binding[elsewhere_fine]] == "clearance")


def test_with_l5_moves_the_shared_joint():
    geo = machine()
    assert geo.l5 is not None
    lim = casing.limits(geo, POSES[0], l5=0.2)
    rot = ref.rotation(*POSES[0, 1:])
    bases = ref.bases_at(geo.base, geo.l5.anchor, geo.l5.direction, 0.2)
    legs, _, _ = ref.legs_from_rotation(bases, geo.platform, POSES[0, 0], rot)
    assert lim.joint_angles[0, 0] == pytest.approx(
        cref.cone_angle(legs[0], np.array([0, 0, 1.0])), abs=1e-12
    )
    assert "l5 stroke" in lim.labels


def test_bad_input():
    plain = casing.Geometry.default()
    with pytest.raises(ValueError, match="joint_limits"):
        casing.limits(plain, POSES)
    with pytest.raises(ValueError, match="leg_diameter"):
        casing.limits(casing.Geometry(*plain.arrays(), joint_limits=[0.5, 0.5]), POSES)
    with pytest.raises(ValueError, match="joint_limits"):
        machine(joint_limits=[0.5, 4.0])
    with pytest.raises(ValueError, match="leg_diameter"):
        machine(leg_diameter=-0.1)
    with pytest.raises(ValueError, match="poses"):
        casing.limits(machine(), [[0.8, 0, 0, np.nan]])


def test_joint_axes_given():
    """Axes along the legs at the neutral pose: every angle 0 there, and at
    another pose the angles to the given axes (the platform's turned by R)."""
    g = casing.Geometry.default()
    legs = g.platform + [0.0, 0.0, 0.8] - g.base  # R = I, C = (0, 0, 0.8)
    geo = machine(base_axes=legs, platform_axes=legs)
    assert geo.base_axes is not None
    np.testing.assert_allclose(casing.limits(geo, casing.NEUTRAL_POSE).joint_angles, 0, atol=1e-7)
    pose = POSES[2]
    rot = ref.rotation(*pose[1:])
    vec, _, _ = ref.legs_from_rotation(g.base, g.platform, pose[0], rot)
    got = casing.limits(geo, pose).joint_angles
    for i in range(4):
        assert got[i, 0] == pytest.approx(cref.cone_angle(vec[i], legs[i]), abs=1e-12)
        assert got[i, 1] == pytest.approx(cref.cone_angle(vec[i], rot @ legs[i]), abs=1e-12)
    text = geo.to_toml()
    assert "base_axes = " in text and casing.Geometry.from_toml(text) == geo
    with pytest.raises(ValueError, match=r"platform_axes\[1\] is zero"):
        machine(platform_axes=[[0, 0, 1.0], [0, 0, 0], [0, 0, 1], [0, 0, 1]])
