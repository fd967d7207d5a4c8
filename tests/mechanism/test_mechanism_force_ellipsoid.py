"""casing.force_ellipsoid of any Mechanism: the ends of its axes take unit
normalised actuator forces through the references' force maps (virtual
work, not J_v), it lies inside the linear programme's capability, a 3-RPS's
torque ellipse is padded flat, and the oscillator as a Mechanism gives the
Geometry's ellipsoid."""

from __future__ import annotations

import numpy as np
import pytest
from reference import mechanism as mref
from reference import mechanism_capability as mcref

import casing
from casing import capability_mechanism as cm

DEG = np.pi / 180
PUSH = np.array([2.0e5, 1.8e5, 2.2e5, 2.0e5, 1.9e5, 2.1e5])
PULL = np.array([1.2e5, 1.3e5, 1.1e5, 1.0e5, 1.2e5, 1.4e5])
POSES = np.array(
    [
        [0.0, 0.0, 1.2, 0.0, 0.0, 0.0],
        [0.05, -0.03, 1.1, 3 * DEG, -2 * DEG, 8 * DEG],
        [-0.08, 0.06, 1.35, -5 * DEG, 4 * DEG, -12 * DEG],
    ]
)


def hexapod():
    return casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * DEG,
        15 * DEG,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        max_force=np.column_stack([PUSH, PULL]),
    )


@pytest.mark.parametrize("part", ["force", "torque"])
def test_hexapod_axes_take_unit_normalised_forces(part):
    m = hexapod()
    e = casing.force_ellipsoid(m, POSES, part=part)
    assert e.part == part and e.semi_axes.shape == (3, 3) and e.directions.shape == (3, 3, 3)
    f_lim = np.minimum(PUSH, PULL)
    slots = slice(0, 3) if part == "force" else slice(3, 6)
    rng = np.random.default_rng(5)
    for k, q in enumerate(POSES):
        a = mcref.stewart_map(m.base, m.platform, q)
        u, semi = e.directions[k], e.semi_axes[k]
        np.testing.assert_allclose(u.T @ u, np.eye(3), atol=1e-12)
        assert np.all(np.diff(semi) <= 0) and np.all(semi > 0)
        for j in range(3):
            w = np.zeros(6)
            w[slots] = semi[j] * u[:, j]
            f = np.linalg.solve(a, w)  # the leg forces that hold w
            assert np.linalg.norm(f / f_lim) == pytest.approx(1.0, rel=1e-9)
        # inside what the machine holds, along random directions
        for d in rng.normal(size=(4, 3)):
            d /= np.linalg.norm(d)
            radius = 1.0 / np.linalg.norm((u.T @ d) / semi)
            w = np.zeros(6)
            w[slots] = d
            assert radius <= mcref.lp_capability(a, PUSH, PULL, w) * (1 + 1e-9)
        r, p = mref.stewart_pose(q)
        np.testing.assert_array_equal(e.centre[k], casing.platform_pose(m, q)[:3])
        np.testing.assert_allclose(e.centre[k], p, atol=1e-15)
    one = casing.force_ellipsoid(m, POSES[1], part=part)
    np.testing.assert_array_equal(one.semi_axes, e.semi_axes[1])


def test_a_tripods_torque_ellipse_is_padded_flat():
    t = casing.machines.rps3(
        0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1, max_force=[(1e4, 6e3), (1.2e4, 7e3), (1e4, 8e3)]
    )
    e = np.array([0.8, 0.05, -0.04])
    ell = casing.force_ellipsoid(t, e)
    assert ell.semi_axes[2] == 0.0 and ell.semi_axes[1] > 0
    np.testing.assert_array_equal(ell.directions[:, 2], [0.0, 0.0, 1.0])
    a = mcref.rps3_map(t.base, t.platform, t.axes, e)
    f_lim = t.max_force.min(axis=1)
    for j in range(2):
        w = np.concatenate([[0.0], ell.semi_axes[j] * ell.directions[:2, j]])
        f = np.linalg.solve(a, w)
        # the reference's twist basis is a central difference (h = 1e-6)
        assert np.linalg.norm(f / f_lim) == pytest.approx(1.0, rel=1e-6)
    with pytest.raises(ValueError, match="part 'force': a rps3 machine has one force coordinate"):
        casing.force_ellipsoid(t, e, part="force")


def test_the_oscillator_as_a_mechanism_is_the_geometrys_ellipsoid():
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6)
    geo = casing.Geometry(*g.arrays(), l5=g.l5, max_force=c.max_force)
    poses = np.array([[0.8, 0.05, -0.03, 0.1], [0.7, -0.1, 0.08, -0.2]])
    a = casing.force_ellipsoid(geo, poses)
    b = casing.force_ellipsoid(cm.oscillator_mechanism(geo), poses)
    np.testing.assert_allclose(b.semi_axes, a.semi_axes, rtol=1e-12)
    np.testing.assert_allclose(np.abs(b.directions), np.abs(a.directions), atol=1e-12)
    np.testing.assert_allclose(b.centre, a.centre, atol=1e-14)
    with pytest.raises(ValueError, match="part 'force': the oscillator's translational part"):
        casing.force_ellipsoid(geo, poses, part="force")


def test_bad_input_is_refused():
    bare = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.6, 1.6), max_rate=0.1)
    with pytest.raises(ValueError, match="force_ellipsoid needs the machine's max_force"):
        casing.force_ellipsoid(bare, POSES[0])
    with pytest.raises(ValueError, match="part must be 'torque' or 'force'"):
        casing.force_ellipsoid(hexapod(), POSES[0], part="rot")
    with pytest.raises(ValueError, match=r"poses must have shape \(\.\.\., 6\)"):
        casing.force_ellipsoid(hexapod(), [1.2, 0.0, 0.0])
    with pytest.raises(ValueError, match="l5: only for a casing.Geometry"):
        casing.force_ellipsoid(hexapod(), POSES[0], l5=0.3)


def test_the_ellipsoid_plots_with_its_units():
    pytest.importorskip("matplotlib")
    drawn = casing.force_ellipsoid(hexapod(), POSES[0], part="force").plot()
    assert "N" in drawn.axes.get_xlabel()
