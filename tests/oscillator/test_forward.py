"""Forward kinematics: FK(IK(p)) = p, the reference Newton, assembly modes,
non-convergence, bad input (docs/model.md)."""

from __future__ import annotations

import numpy as np
import pytest
from helpers import call, workspace_poses
from hypothesis import assume, given, settings
from reference import oscillator as ref
from strategies import floats, l5_geometries

import casing

GEO = casing.Geometry.default()
L5 = GEO.l5


def default_workspace():
    ax = casing.default_axes()
    return ref.grid_poses(ax["z"], ax["roll"], ax["pitch"], ax["yaw"]).reshape(-1, 4)


def test_forward_of_inverse_over_the_reachable_default_workspace():
    """Every reachable pose of the default workspace (about 108 000), at three
    values of l5, from the neutral start: back to the pose, to 1e-12."""
    poses = default_workspace()
    for l5 in (L5.stroke[0], L5.mid, L5.stroke[1]):
        reach = casing.manipulability(GEO, poses, l5=l5).reachable
        p = poses[reach]
        assert len(p) > 30_000
        f = casing.forward_kinematics(GEO, casing.inverse_kinematics(GEO, p, l5), l5)
        assert f.converged.all() and f.within_stroke.all()
        assert np.abs(f.poses - p).max() <= 1e-12
        assert f.residual.max() <= 1e-12
        assert f.iterations.max() <= 10


@settings(max_examples=40)
@given(l5_geometries(), floats(0.5, 1.2), floats(-0.15, 0.15), floats(-0.15, 0.15))
def test_forward_of_inverse_on_random_geometries(geo, z, roll, pitch):
    """Random geometries with an l5, poses around a random one. A random
    geometry's assembly modes can lie anywhere, even close together (two
    modes 0.01 rad apart are where ∂L/∂p is nearly singular), so FK starts
    within 0.002 of each well-conditioned pose (cond(∂L/∂p) < 100; the pose
    error is about cond times the rounding error of the lengths). From the
    neutral start, whatever it finds must fit the lengths."""
    rng = np.random.default_rng(int(1e6 * z))
    n = 64
    p = np.column_stack(
        [
            z + rng.uniform(-0.05, 0.05, n),
            roll + rng.uniform(-0.05, 0.05, n),
            pitch + rng.uniform(-0.05, 0.05, n),
            rng.uniform(-0.3, 0.3, n),
        ]
    )
    l5 = rng.uniform(*geo.l5.stroke, n)
    bases = ref.bases_at(geo.base, geo.l5.anchor, geo.l5.direction, l5)
    lengths, d = ref.lengths_and_derivative(bases, geo.platform, p)
    good = (np.linalg.cond(d) < 100) & np.all(lengths > 0.05, axis=-1)
    assume(good.sum() >= 8)
    p, l5, lengths = p[good], l5[good], lengths[good]
    start = p + rng.uniform(-0.002, 0.002, p.shape)
    f = call(casing.forward_kinematics, geo, lengths, l5, start)
    assert f.converged.all()
    np.testing.assert_allclose(f.poses, p, rtol=0, atol=1e-12)
    neutral = call(casing.forward_kinematics, geo, lengths, l5)
    ok = neutral.converged
    fits = ref.inverse_kinematics_l5(
        geo.base, geo.platform, geo.l5.anchor, geo.l5.direction, neutral.poses[ok], l5[ok]
    )
    np.testing.assert_allclose(fits, lengths[ok], rtol=0, atol=1e-12)
    assert np.isnan(neutral.poses[~ok]).all()


def test_matches_the_reference_newton():
    n = 2000
    p = workspace_poses(n, seed=8)
    l5 = np.random.default_rng(9).uniform(0.15, 0.45, n)
    lengths = casing.inverse_kinematics(GEO, p, l5)
    bases = ref.bases_at(GEO.base, L5.anchor, L5.direction, l5)
    want, ok, _, res = ref.forward_kinematics(bases, GEO.platform, lengths, casing.NEUTRAL_POSE)
    got = casing.forward_kinematics(GEO, lengths, l5)
    assert ok.all() and got.converged.all()
    np.testing.assert_allclose(got.poses, want, rtol=0, atol=1e-14)
    np.testing.assert_allclose(got.poses, p, rtol=0, atol=1e-14)
    assert got.residual.max() <= 1e-12 and res.max() <= 1e-12


def test_reference_derivative_is_the_derivative_of_the_reference_ik():
    rng = np.random.default_rng(2)
    p = np.column_stack(
        [rng.uniform(0.6, 1.0, 50), rng.uniform(-0.3, 0.3, (50, 2)), rng.uniform(-3, 3, 50)]
    )
    bases = ref.bases_at(GEO.base, L5.anchor, L5.direction, rng.uniform(0.15, 0.45, 50))
    _, d = ref.lengths_and_derivative(bases, GEO.platform, p)
    h = 1e-6
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        up = ref.lengths_and_derivative(bases, GEO.platform, p + e)[0]
        down = ref.lengths_and_derivative(bases, GEO.platform, p - e)[0]
        np.testing.assert_allclose(d[..., k], (up - down) / (2 * h), rtol=0, atol=1e-8)


def test_a_second_assembly_mode_from_another_start():
    """The neutral lengths have other solutions: from z = -0.8 the solver
    finds the plate below the base, pitched by about -22.6 degrees (one of
    the modes docs/model.md lists); from the neutral start, the neutral pose."""
    lengths = casing.inverse_kinematics(GEO, casing.NEUTRAL_POSE)
    here = casing.forward_kinematics(GEO, lengths)
    np.testing.assert_allclose(here.poses, casing.NEUTRAL_POSE, atol=1e-15)
    below = casing.forward_kinematics(GEO, lengths, initial=[-0.8, 0.0, 0.0, 0.0])
    assert below.converged
    z, roll, pitch, yaw = below.poses
    assert z < -0.7 and abs(roll) < 1e-12 and abs(yaw) < 1e-12
    assert np.rad2deg(pitch) == pytest.approx(-22.62, abs=0.01)
    np.testing.assert_allclose(casing.inverse_kinematics(GEO, below.poses), lengths, atol=1e-12)
    # and it is a pose the plate can reach only through a singularity: the
    # two modes have J_omega determinants of opposite sign
    dets = np.linalg.det(casing.jacobians(GEO, [casing.NEUTRAL_POSE, below.poses]).J_omega)
    assert dets[0] * dets[1] < 0


def test_lengths_no_pose_fits_are_nan_and_flagged():
    lengths = np.array(
        [
            [0.5, 5.0, 5.0, 0.5],  # no pose
            [0.9, 0.8, 0.8, 0.9],  # outside l1's stroke? no: inside; solvable
            [2.0, 2.0, 2.0, 2.0],  # outside every stroke, but a pose fits
        ]
    )
    f = casing.forward_kinematics(GEO, lengths)
    assert not f.converged[0] and np.isnan(f.poses[0]).all() and f.residual[0] > 1e-3
    assert f.converged[1:].all() and np.isfinite(f.poses[1:]).all()
    np.testing.assert_array_equal(f.within_stroke, [False, True, False])
    np.testing.assert_allclose(casing.inverse_kinematics(GEO, f.poses[1:]), lengths[1:], atol=1e-12)
    # a single step from far away does not converge, and says so
    one = casing.forward_kinematics(GEO, lengths[2], max_iter=1)
    assert not one.converged and one.iterations == 1 and np.isnan(one.poses).all()


def test_shapes_and_broadcasting():
    p = np.array([[0.8, 0.0, 0.0, 0.0], [0.75, 0.05, -0.05, 0.1]])
    l5 = np.array([[0.2], [0.3], [0.4]])
    lengths = casing.inverse_kinematics(GEO, p, l5)  # (3, 2, 4)
    f = casing.forward_kinematics(GEO, lengths, l5)
    assert f.poses.shape == (3, 2, 4) and f.converged.shape == (3, 2)
    assert f.iterations.dtype == np.int64
    np.testing.assert_allclose(f.poses, np.broadcast_to(p, (3, 2, 4)), atol=1e-14)
    start = casing.forward_kinematics(GEO, lengths, l5, initial=p[1])
    np.testing.assert_allclose(start.poses, f.poses, atol=1e-14)
    assert casing.forward_kinematics(GEO, np.zeros((0, 4))).poses.shape == (0, 4)
    a = casing.forward_kinematics(GEO, lengths.reshape(-1, 4), threads=1)
    b = casing.forward_kinematics(GEO, lengths.reshape(-1, 4), threads=2)
    np.testing.assert_array_equal(a.poses, b.poses)


BAD = {
    "nan length": ({"lengths": [[0.9, 0.8, np.nan, 0.9]]}, r"lengths\[0, 2\] is NaN"),
    "inf l5": ({"l5": [0.3, np.inf]}, r"l5\[1\] is inf"),
    "tilted start": ({"initial": [0.8, 0.0, 1.6, 0.0]}, r"initial\[0\] tilts the casing"),
    "nan start": ({"initial": [[0.8, 0, 0, 0], [0.8, np.nan, 0, 0]]}, r"initial\[1, 1\] is NaN"),
    "start shape": ({"initial": [0.8, 0.0, 0.0]}, r"initial must have shape \(\.\.\., 4\)"),
    "last axis": ({"lengths": [[0.9, 0.8, 0.8]]}, r"lengths must have shape \(\.\.\., 4\)"),
    "tol": ({"tol": 0.0}, r"tol: must be a positive finite number"),
    "max_iter": ({"max_iter": 0}, r"max_iter must be a positive integer"),
    "broadcast": (
        {"l5": [0.2, 0.3, 0.4]},
        r"^the leading shapes do not broadcast: lengths \(2,\), l5 \(3,\)$",
    ),
    "broadcast start": (
        {"initial": [[0.8, 0, 0, 0]] * 3},
        r"^the leading shapes do not broadcast: lengths \(2,\), initial \(3,\)$",
    ),
}


@pytest.mark.parametrize("tol", [True, False, "1e-9", None, [1e-9], np.array([1e-9])])
def test_a_tolerance_must_be_a_number_not_a_bool(tol):
    # True would be a 1 m tolerance: a wrong pose reported converged.
    with pytest.raises(TypeError, match=r"tol must be a number \(m\)"):
        call(casing.forward_kinematics, GEO, np.full((2, 4), 0.9), tol=tol)


@pytest.mark.parametrize("tol", [-1e-9, np.inf, np.nan, 0, 10**400])
def test_a_tolerance_must_be_positive_and_finite(tol):
    with pytest.raises(ValueError, match=r"tol: must be a positive finite number"):
        call(casing.forward_kinematics, GEO, np.full((2, 4), 0.9), tol=tol)


def test_non_numeric_lengths_are_a_type_error_naming_them():
    with pytest.raises(TypeError, match=r"^lengths must be a real numeric array, got dtype <U1$"):
        call(casing.forward_kinematics, GEO, [["a", "b", "c", "d"]])


def test_a_result_is_its_own_out():
    # out= a previous result: its arrays, every field, written in place.
    lengths = casing.inverse_kinematics(GEO, workspace_poses(5, seed=42))
    first = casing.forward_kinematics(GEO, lengths)
    assert set(first.buffers()) == set(casing.forward.FK_FIELDS)
    assert all(first.buffers()[k] is getattr(first, k) for k in casing.forward.FK_FIELDS)
    keep = first.poses.copy()
    again = casing.forward_kinematics(GEO, lengths[::-1].copy(), out=first)
    assert again.poses is first.poses and again.iterations is first.iterations
    np.testing.assert_array_equal(again.poses, keep[::-1])
    missing = r"\['converged', 'iterations', 'residual', 'within_stroke'\]"
    with pytest.raises(
        ValueError,
        match=rf"^out must hold every field of the forward kinematics; missing {missing}$",
    ):
        casing.forward_kinematics(GEO, lengths, out={"poses": np.empty((5, 4))})
    for name, args in (("lengths", {}), ("initial", {"initial": np.zeros((5, 4))})):
        given = args.get("initial", lengths)
        with pytest.raises(ValueError, match=rf"^out\['poses'\] shares memory with {name}$"):
            casing.forward_kinematics(GEO, lengths, **args, out={**first.buffers(), "poses": given})


def test_the_tolerance_messages_whole():
    lengths = np.full((2, 4), 0.9)
    with pytest.raises(TypeError, match=r"^tol must be a number \(m\), got True$"):
        casing.forward_kinematics(GEO, lengths, tol=True)
    too_big = r"^tol: must be a positive finite number \(m\), got <an int of 1329 bits>$"
    with pytest.raises(ValueError, match=too_big):
        casing.forward_kinematics(GEO, lengths, tol=10**400)


def test_a_loose_tolerance_is_a_looser_fit():
    # From far off, 1 mm stops early; the default 1e-12 m fits to rounding.
    poses = workspace_poses(8, seed=41)
    lengths = casing.inverse_kinematics(GEO, poses)
    initial = poses + [0.05, 0.03, -0.03, 0.04]
    loose = casing.forward_kinematics(GEO, lengths, initial=initial, tol=1e-3)
    tight = casing.forward_kinematics(GEO, lengths, initial=initial, tol=np.float64(1e-12))
    assert loose.converged.all() and tight.converged.all()
    assert np.all(loose.residual <= 1e-3) and np.all(tight.residual <= 1e-12)
    assert np.all(loose.iterations <= tight.iterations)
    assert loose.residual.max() > 1e-12


@pytest.mark.parametrize("case", BAD)
def test_bad_input_names_the_argument(case):
    args = {"lengths": np.full((2, 4), 0.9), **BAD[case][0]}
    with pytest.raises(ValueError, match=BAD[case][1]):
        call(casing.forward_kinematics, GEO, **args)
    with pytest.raises(ValueError, match=r"l5: the geometry has no l5 actuator"):
        call(casing.forward_kinematics, GEO.without_l5(), np.full(4, 0.9), 0.3)
