"""Force capability and load factors against linear programmes over the force box."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import coincident_actuators, workspace_poses
from reference import capability as cref
from reference import oscillator as ref

import casing

PUSH = np.array([1.2e6, 1.0e6, 1.1e6, 1.3e6])
PULL = np.array([0.8e6, 0.7e6, 0.9e6, 0.6e6])
L5_FORCE = np.array([2.0e6, 1.5e6])


def machine() -> casing.Geometry:
    g = casing.Geometry.default()
    assert g.l5 is not None
    l5 = casing.L5(*g.l5.arrays(), max_force=L5_FORCE, stiffness=5e8)
    return casing.Geometry(*g.arrays(), l5=l5, max_force=np.column_stack([PUSH, PULL]))


POSES = workspace_poses(6, seed=23)


def directions(pose):
    rot = ref.rotation(pose[1], pose[2], pose[3])
    n = rot[:, 2]
    rng = np.random.default_rng(int(1e6 * pose[0]))
    return {
        "push": np.array([-1.0, 0, 0, 0]),
        "pull": np.array([1.0, 0, 0, 0]),
        "torque+": np.concatenate([[0.0], n]),
        "torque-": np.concatenate([[0.0], -n]),
        "mixed": rng.normal(size=4) * np.array([1.0, 1.0, 1.0, 1.0]),
    }


@pytest.mark.parametrize("i", range(len(POSES)))
def test_capability_is_the_linear_programme_optimum(i):
    geo = machine()
    pose = POSES[i]
    a, _ = cref.force_map(geo.base, geo.platform, pose)
    for name, d in directions(pose).items():
        arg = d if name == "mixed" else name
        got = casing.force_capability(geo, pose, arg)
        want, f = cref.lp_capability(a, PUSH, PULL, d)
        assert got.capability == pytest.approx(want, rel=1e-8), name
        # the binding actuator is at a limit of the LP's optimum
        b = int(got.binding)
        assert abs(f[b]) == pytest.approx(PUSH[b] if f[b] > 0 else PULL[b], rel=1e-6), name
        np.testing.assert_allclose(got.direction, d, rtol=1e-14, atol=1e-16)


def test_torque_is_the_weaker_sense():
    geo = machine()
    both = casing.force_capability(geo, POSES, "torque")
    plus = casing.force_capability(geo, POSES, "torque+")
    minus = casing.force_capability(geo, POSES, "torque-")
    np.testing.assert_array_equal(both.capability, np.minimum(plus.capability, minus.capability))
    weaker = np.where(plus.capability <= minus.capability, plus.binding, minus.binding)
    np.testing.assert_array_equal(both.binding, weaker)
    assert both.capability.shape == (len(POSES),)
    assert both.names == ("l1", "l2", "l3", "l4")


def test_batch_equals_one_pose_at_a_time():
    geo = machine()
    grid = POSES.reshape(2, 3, 4)
    batch = casing.force_capability(geo, grid, "push")
    for idx in np.ndindex(2, 3):
        one = casing.force_capability(geo, grid[idx], "push")
        assert batch.capability[idx] == one.capability
        assert batch.binding[idx] == one.binding


@pytest.mark.parametrize("i", range(3))
def test_with_l5_against_the_guide_left_free(i):
    geo = machine()
    assert geo.l5 is not None
    pose, l5 = POSES[i], 0.22 + 0.05 * i
    bases = ref.bases_at(geo.base, geo.l5.anchor, geo.l5.direction, l5)
    a, u = cref.force_map(bases, geo.platform, pose)
    for name, d in directions(pose).items():
        arg = d if name == "mixed" else name
        got = casing.force_capability(geo, pose, arg, l5=l5, inputs="with-l5")
        guide = (u, geo.l5.direction, L5_FORCE[0], L5_FORCE[1])
        want, _ = cref.lp_capability(a, PUSH, PULL, d, guide=guide)
        assert got.capability == pytest.approx(want, rel=1e-8), name
        assert got.names[-1] == "l5"


@pytest.mark.parametrize("i", range(len(POSES)))
def test_load_factor_is_the_linear_programme_optimum(i):
    geo = machine()
    pose = POSES[i]
    a, _ = cref.force_map(geo.base, geo.platform, pose)
    w = np.array([-5e5, 1e4, -2e4, 1.5e6])
    got = casing.load_factor(geo, pose, w)
    want, f = cref.lp_load_factor(a, PUSH, PULL, w)
    assert got.factor == pytest.approx(want, rel=1e-8)
    np.testing.assert_allclose(got.forces, f, rtol=1e-7, atol=1e-6 * np.abs(f).max())
    assert bool(got.holds) == (want <= 1.0)


def test_load_factor_at_the_capability_is_one():
    geo = machine()
    cap = casing.force_capability(geo, POSES, "torque")
    lf = casing.load_factor(geo, POSES, cap.capability[:, None] * cap.direction)
    np.testing.assert_allclose(lf.factor, 1.0, rtol=1e-12)
    np.testing.assert_array_equal(lf.binding, cap.binding)


def test_singular_poses_give_nan_and_no_binding():
    g = coincident_actuators()
    geo = casing.Geometry(*g.arrays(), max_force=[1e6, 1e6])
    cap = casing.force_capability(geo, POSES[:2], "torque")
    assert np.all(np.isnan(cap.capability)) and np.all(cap.binding == -1) and np.all(cap.singular)
    lf = casing.load_factor(geo, POSES[:2], [0, 0, 0, 1e5])
    assert np.all(np.isnan(lf.factor)) and np.all(lf.binding == -1)


def test_bad_input():
    plain = casing.Geometry.default()
    with pytest.raises(ValueError, match="max_force"):
        casing.force_capability(plain, POSES[0], "torque")
    with pytest.raises(ValueError, match="max_force"):
        casing.load_factor(plain, POSES[0], [0, 0, 0, 1.0])
    geo = machine()
    with pytest.raises(ValueError, match="direction must be one of"):
        casing.force_capability(geo, POSES[0], "twist")
    with pytest.raises(ValueError, match="not be zero"):
        casing.force_capability(geo, POSES[0], [0, 0, 0, 0])
    with pytest.raises(ValueError, match="direction"):
        casing.force_capability(geo, POSES[0], [0, 0, np.nan, 1])
    with pytest.raises(ValueError, match="direction must have shape"):
        casing.force_capability(geo, POSES[0], [0, 0, 1])
    with pytest.raises(ValueError, match="wrench"):
        casing.load_factor(geo, POSES[:3], np.ones((2, 4)))
    with pytest.raises(ValueError, match="inputs"):
        casing.force_capability(geo, POSES[0], "push", inputs="all")
    no_l5_force = casing.Geometry(*geo.arrays(), l5=casing.Geometry.default().l5, max_force=[1, 1])
    with pytest.raises(ValueError, match="l5.max_force"):
        casing.force_capability(no_l5_force, POSES[0], "push", inputs="with-l5")
    with pytest.raises(ValueError, match="with an l5"):
        casing.force_capability(geo.without_l5(), POSES[0], "push", inputs="with-l5")
    with pytest.raises(TypeError, match="geometry"):
        casing.force_capability("default", POSES[0], "push")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="poses"):
        casing.force_capability(geo, [0.8, 0, 0], "push")


def test_force_ellipsoid_lies_within_the_capability():
    """Every point of the torque ellipsoid is held (load factor <= 1), and
    the end of its shortest axis has a load factor of at most 1 too."""
    geo = machine()
    e = casing.force_ellipsoid(geo, POSES[0])
    assert e.part == "torque" and e.semi_axes.shape == (3,)
    assert np.all(np.diff(e.semi_axes) <= 0)
    rng = np.random.default_rng(1)
    unit = rng.normal(size=(200, 3))
    unit /= np.linalg.norm(unit, axis=1)[:, None]
    torques = (e.directions @ (e.semi_axes[:, None] * unit.T)).T
    w = np.column_stack([np.zeros(200), torques])
    lf = casing.load_factor(geo, POSES[0], w)
    assert np.all(lf.factor <= 1.0 + 1e-12)
    # on the ellipsoid the normalised forces have unit norm exactly
    f = lf.forces / np.minimum(PUSH, PULL)
    np.testing.assert_allclose(np.linalg.norm(f, axis=1), 1.0, rtol=1e-10)
    batch = casing.force_ellipsoid(geo, POSES[:3])
    np.testing.assert_allclose(batch.semi_axes[0], e.semi_axes, rtol=1e-14)


def test_physical_loads_as_generalised_forces():
    """A vertical force at C and a pure torque are their own generalised
    components (w = Gᵀ [F; T]); a force along a tilted casing's axis has
    F_z = −P / n_z (docs/model.md)."""
    g = casing.Geometry.default()
    pose = np.array([0.8, 0.1, -0.05, 0.1])
    gt = casing.jacobians(g, pose).G.T
    np.testing.assert_allclose(gt @ [0, 0, 1.0, 0, 0, 0], [1.0, 0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(gt @ [0, 0, 0, 0.3, 0.2, 0.1], [0, 0.3, 0.2, 0.1], atol=1e-15)
    n = ref.rotation(*pose[1:])[:, 2]
    along = gt @ np.concatenate([-n, np.zeros(3)])
    assert along[0] == pytest.approx(-1.0 / n[2], rel=1e-14)
    assert abs(along[3]) < 1e-15
