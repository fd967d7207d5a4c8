"""Forward kinematics of any Mechanism: FK(IK(p)) = p for every kind, the
Newton direction against finite differences of the inverse kinematics,
the oscillator as a mechanism against the oscillator's own solver,
relabelled hexapod legs, the 3-RPS's parasitic motion from the reference,
poses that do not converge or meet a singular pose, bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference import mechanism as ref

import casing
from casing.mechanism import Guide
from casing.mechanism import forward as fwd


def hexapod() -> casing.Mechanism:
    return casing.machines.stewart_radial(
        1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=[0.1, 0.11, 0.12, 0.1, 0.09, 0.1]
    )


def tripod() -> casing.Mechanism:
    return casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)


def oscillator(geo: casing.Geometry | None = None) -> casing.Mechanism:
    geo = casing.Geometry.default() if geo is None else geo
    j = geo.l5
    guides = (
        []
        if j is None
        else [Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))]
    )
    return casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=guides
    )


MACHINES = {"stewart": hexapod, "rps3": tripod, "casing-oscillator": oscillator}

#: Poses around each machine's neutral pose: (low, high) per coordinate.
BOXES = {
    "stewart": ([-0.1, -0.1, 1.0, -0.2, -0.2, -0.3], [0.1, 0.1, 1.4, 0.2, 0.2, 0.3]),
    "rps3": ([0.7, -0.25, -0.25], [1.1, 0.25, 0.25]),
    "casing-oscillator": ([0.65, -0.2, -0.2, -0.3], [0.95, 0.2, 0.2, 0.3]),
}


#: Where each kind's task holds (roll, pitch, yaw), whose rates ``E`` maps to ω.
ANGLES = {"stewart": slice(3, 6), "casing-oscillator": slice(1, 4), "rps3": None}


def euler_rates(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """ω = E (roll̇, pitcḣ, yaẇ) for R = Rz Ry Rx, by central differences of
    the reference rotation (independent of the module's closed form)."""
    h = 1e-6
    q = np.array([roll, pitch, yaw])
    r = ref.rotation(*q)
    cols = []
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = h
        dr = (ref.rotation(*(q + dq)) - ref.rotation(*(q - dq))) / (2 * h)
        w = dr @ r.T
        cols.append([w[2, 1], w[0, 2], w[1, 0]])
    return np.array(cols).T


@pytest.mark.parametrize("kind", list(MACHINES))
def test_the_newton_direction_inverts_the_inverse_kinematics_derivative(kind):
    """``C⁻¹ J_v`` (the Newton step's ∂q/∂L, docs/model.md) times central
    differences of the inverse kinematics in the task coordinates is the
    identity (the native solver's steps are checked by its round trips)."""
    m = MACHINES[kind]()
    lo, hi = map(np.array, BOXES[kind])
    q = lo + 0.3 * (hi - lo)
    n = m.legs
    h = 1e-6
    fd = np.stack(
        [
            (casing.inverse_kinematics(m, q + h * e) - casing.inverse_kinematics(m, q - h * e))
            / (2 * h)
            for e in np.eye(n)
        ],
        axis=1,
    )
    # The chart: e = C q̇, C = I but E (from differences) on the angles.
    c = np.eye(n)
    angles = ANGLES[kind]
    if angles is not None:
        c[angles, angles] = euler_rates(*q[angles])
    dq_dl = np.linalg.solve(c, casing.jacobians(m, q).J_v)
    np.testing.assert_allclose(dq_dl @ fd, np.eye(n), atol=2e-9)
    # And the chart itself: J_omega C = diag(L) ∂L/∂q.
    jj = casing.jacobians(m, q)
    np.testing.assert_allclose(jj.J_omega @ c, jj.lengths[:, None] * fd, atol=2e-9)


def _box_poses(kind: str, u: np.ndarray) -> np.ndarray:
    lo, hi = map(np.array, BOXES[kind])
    return lo + u * (hi - lo)


@settings(max_examples=8)
@given(
    st.sampled_from(list(MACHINES)),
    st.lists(st.floats(0.0, 1.0), min_size=6 * 6, max_size=6 * 6),
)
def test_forward_of_inverse_is_the_pose(kind, u):
    m = MACHINES[kind]()
    n = m.legs
    p = _box_poses(kind, np.array(u[: 6 * n]).reshape(6, n))
    f = casing.forward_kinematics(m, casing.inverse_kinematics(m, p))
    assert isinstance(f, casing.ForwardKinematics)
    assert f.poses.shape == (6, n) and f.converged.shape == (6,)
    assert f.converged.all() and not f.mode_changed.any()
    np.testing.assert_allclose(f.poses, p, atol=1e-11)
    assert (f.residual <= casing.forward.FK_TOL).all()
    assert (f.rcond > 0).all() and f.iterations.dtype == np.int64


@pytest.mark.parametrize("kind", list(MACHINES))
def test_a_given_start_and_the_leading_shape(kind):
    m = MACHINES[kind]()
    p = _box_poses(kind, np.random.default_rng(3).uniform(size=(2, 3, m.legs)))
    lengths = casing.inverse_kinematics(m, p)
    start = _box_poses(kind, np.full(m.legs, 0.5))
    f = casing.forward_kinematics(m, lengths, initial=start)
    assert f.poses.shape == (2, 3, m.legs) and f.rcond.shape == (2, 3)
    np.testing.assert_allclose(f.poses, p, atol=1e-11)
    # Starting at the answer: no step but the polishing one.
    g = casing.forward_kinematics(m, lengths, initial=p)
    assert (g.iterations <= 1).all() and g.converged.all()


def test_neutral_poses():
    np.testing.assert_array_equal(fwd.neutral_pose(oscillator()), casing.NEUTRAL_POSE)
    # The radial hexapod's legs are alike: at its neutral height each is at
    # mid-stroke, 1.2 m.
    m = hexapod()
    q = fwd.neutral_pose(m)
    assert q.shape == (6,) and q[[0, 1, 3, 4, 5]].tolist() == [0.0] * 5
    np.testing.assert_allclose(casing.inverse_kinematics(m, q), 1.2, rtol=1e-14)
    t = tripod()
    np.testing.assert_allclose(casing.inverse_kinematics(t, fwd.neutral_pose(t)), 0.9, rtol=1e-14)


@pytest.mark.parametrize("with_l5", [True, False])
def test_the_oscillator_as_a_mechanism_is_the_oscillators_solver(with_l5):
    geo = casing.Geometry.default() if with_l5 else casing.Geometry.default().without_l5()
    m = oscillator(geo)
    rng = np.random.default_rng(7)
    p = _box_poses("casing-oscillator", rng.uniform(size=(40, 4)))
    l5 = rng.uniform(0.16, 0.44, 40) if with_l5 else None
    lengths = casing.inverse_kinematics(geo, p, l5)
    want = casing.forward_kinematics(geo, lengths, l5)
    got = casing.forward_kinematics(m, lengths, l5)
    assert got.converged.all() and want.converged.all()
    np.testing.assert_allclose(got.poses, want.poses, rtol=0, atol=1e-12)
    np.testing.assert_allclose(got.rcond, want.rcond, rtol=1e-10)
    np.testing.assert_array_equal(got.within_stroke, want.within_stroke)
    np.testing.assert_array_equal(got.mode_changed, want.mode_changed)
    # Far starts (tens of degrees): both may change mode; where the
    # oscillator's solver converges, so does this one, to the same pose.
    start = np.array([0.8, 0.5, -0.4, 0.6])
    want = casing.forward_kinematics(geo, lengths, l5, start)
    got = casing.forward_kinematics(m, lengths, l5, start)
    both = want.converged & got.converged
    assert both.mean() > 0.9
    np.testing.assert_allclose(got.poses[both], want.poses[both], atol=1e-12)
    np.testing.assert_array_equal(got.mode_changed[both], want.mode_changed[both])


def test_guides_and_l5_are_the_same_positions():
    m = oscillator()
    geo = casing.Geometry.default()
    p = np.array([[0.8, 0.1, 0.0, 0.1], [0.7, -0.1, 0.1, 0.0], [0.9, 0.0, 0.0, -0.2]])
    l5 = np.array([0.2, 0.4, 0.2])
    lengths = casing.inverse_kinematics(geo, p, l5)
    a = casing.forward_kinematics(m, lengths, l5)
    b = casing.forward_kinematics(m, lengths, guides=l5[:, None])
    np.testing.assert_array_equal(a.poses, b.poses)
    np.testing.assert_allclose(a.poses, p, atol=1e-12)
    # Held where the machine holds it (mid-stroke) without either.
    held = casing.inverse_kinematics(geo, p)
    np.testing.assert_allclose(casing.forward_kinematics(m, held).poses, p, atol=1e-12)
    # within_stroke covers the guide's stroke.
    out = casing.forward_kinematics(m, lengths, [0.2, 0.5, 0.2])
    assert out.within_stroke.tolist() == [True, False, True]


def test_relabelled_hexapod_legs_give_the_same_poses():
    m = hexapod()
    perm = np.array([3, 0, 5, 1, 4, 2])
    r = casing.machines.stewart(
        m.base[perm], m.platform[perm], stroke=m.stroke[perm], max_rate=m.max_rate[perm]
    )
    p = _box_poses("stewart", np.random.default_rng(5).uniform(size=(10, 6)))
    lengths = casing.inverse_kinematics(m, p)
    a = casing.forward_kinematics(m, lengths)
    b = casing.forward_kinematics(r, lengths[:, perm])
    assert a.converged.all() and b.converged.all()
    np.testing.assert_allclose(b.poses, a.poses, atol=1e-13)
    np.testing.assert_allclose(b.rcond, a.rcond, rtol=1e-10)


def test_the_tripod_from_reference_lengths_has_the_reference_parasitic_motion():
    """Lengths from the reference's own parasitic motion (scipy's root
    finder) and inverse kinematics give back the task pose, and the
    platform pose there is the reference's."""
    rb, rp = 0.6, 0.35
    m = tripod()
    base, plat, axes = ref.rps3_joints(rb, rp)
    task = np.array([[0.8, 0.1, -0.2], [0.9, -0.2, 0.15], [1.0, 0.2, 0.2]])
    lengths = []
    for e in task:
        r, p = ref.rps3_pose(base, plat, axes, e)
        lengths.append(ref.lengths(base, plat, r, p))
    f = casing.forward_kinematics(m, np.array(lengths))
    assert f.converged.all()
    np.testing.assert_allclose(f.poses, task, atol=1e-11)
    full = casing.platform_pose(m, f.poses)
    for k, (z, roll, pitch) in enumerate(task):
        x, y, yaw = ref.rps3_parasitic(base, plat, axes, z, roll, pitch)
        np.testing.assert_allclose(full[k], [x, y, z, roll, pitch, yaw], atol=1e-11)


def test_poses_that_do_not_converge_are_nan_per_pose():
    m = hexapod()
    good = casing.inverse_kinematics(m, [0.02, 0.0, 1.2, 0.05, 0.0, 0.1])
    # Legs that no pose fits: two adjacent legs far apart in length.
    bad = np.array([0.3, 3.0, 0.3, 3.0, 0.3, 3.0])
    f = casing.forward_kinematics(m, np.stack([good, bad, good]))
    assert f.converged.tolist() == [True, False, True]
    assert np.isnan(f.poses[1]).all() and np.isfinite(f.poses[[0, 2]]).all()
    assert f.residual[1] > casing.forward.FK_TOL and np.isnan(f.rcond[1])
    assert not f.mode_changed[1]
    # A budget of one step: not converged, and reported as such.
    g = casing.forward_kinematics(m, good, max_iter=1)
    assert not g.converged and g.iterations == 1 and np.isnan(g.poses).all()


def test_a_singular_or_unplaceable_start_is_nan_with_the_flag():
    m = hexapod()
    lengths = casing.inverse_kinematics(m, [0.0, 0.0, 1.2, 0.0, 0.0, 0.0])
    # The platform in the base plane: every leg horizontal, J_omega singular.
    flat = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    assert casing.jacobians(m, flat).singular
    f = casing.forward_kinematics(m, lengths, initial=flat)
    assert not f.converged and np.isnan(f.poses).all() and np.isnan(f.rcond)
    # Base and platform joints together at z = 0: zero-length legs, which
    # the native batch refuses; that row alone is not converged.
    same = casing.machines.stewart(m.base, m.base, stroke=(0.5, 1.5), max_rate=0.1)
    want = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
    lengths = casing.inverse_kinematics(same, want)
    g = casing.forward_kinematics(same, [lengths, lengths], initial=[flat, want])
    assert g.converged.tolist() == [False, True] and g.residual[0] == np.inf
    # A 3-RPS start beyond its parasitic solver's reach (unsolved there).
    t = tripod()
    far = [0.9, 1.4, 1.4]
    assert np.isnan(casing.platform_pose(t, far)).all()
    h = casing.forward_kinematics(t, [0.9, 0.9, 0.9], initial=far)
    assert not h.converged and h.residual == np.inf and not h.mode_changed


def test_mode_changed_is_the_sign_of_det_j_omega():
    """From starts scattered widely, every converged pose's flag is the
    comparison of det J_omega at the start and at the solution."""
    m = hexapod()
    rng = np.random.default_rng(11)
    lengths = casing.inverse_kinematics(m, [0.0, 0.0, 1.2, 0.1, 0.0, 0.0])
    starts = np.c_[
        rng.uniform(-1, 1, (60, 2)), rng.uniform(-1.5, 1.5, 60), rng.uniform(-2, 2, (60, 3))
    ]
    f = casing.forward_kinematics(m, np.broadcast_to(lengths, (60, 6)), initial=starts)
    ok = f.converged
    assert ok.sum() > 10
    s0 = np.sign(np.linalg.det(casing.jacobians(m, starts[ok]).J_omega))
    s1 = np.sign(np.linalg.det(casing.jacobians(m, f.poses[ok]).J_omega))
    np.testing.assert_array_equal(f.mode_changed[ok], s0 != s1)
    assert f.mode_changed.any()


def test_out_is_filled():
    m = tripod()
    p = np.array([[0.8, 0.1, 0.0], [0.9, 0.0, -0.1]])
    lengths = casing.inverse_kinematics(m, p)
    first = casing.forward_kinematics(m, lengths)
    again = casing.forward_kinematics(m, lengths[::-1].copy(), out=first)
    assert again.poses is first.poses
    np.testing.assert_allclose(first.poses, p[::-1], atol=1e-12)
    bad = {k: np.zeros((3,) + a.shape[1:], a.dtype) for k, a in first.buffers().items()}
    with pytest.raises(ValueError, match=r"out\['poses'\] has shape"):
        casing.forward_kinematics(m, lengths, out=bad)
    # an out array that is an input is refused by the input's name
    start = p.copy()
    for name, args in (("lengths", {}), ("initial", {"initial": start})):
        given = args.get("initial", lengths)
        with pytest.raises(ValueError, match=rf"^out\['poses'\] shares memory with {name}$"):
            casing.forward_kinematics(m, lengths, **args, out={**first.buffers(), "poses": given})


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda m: casing.forward_kinematics(m, [1.0] * 5), r"lengths must have shape"),
        (lambda m: casing.forward_kinematics(m, [1.0] * 5 + [np.nan]), r"lengths\[5\] is nan"),
        (lambda m: casing.forward_kinematics(m, [1.0] * 6, initial=[0.0] * 4), "initial must have"),
        (
            lambda m: casing.forward_kinematics(m, [1.0] * 6, initial=[0, 0, np.inf, 0, 0, 0]),
            r"initial\[2\] is inf",
        ),
        (lambda m: casing.forward_kinematics(m, [1.0] * 6, 0.3), "l5: this stewart machine has no"),
        (
            lambda m: casing.forward_kinematics(m, [1.0] * 6, guides=[0.3]),
            "guides: this stewart machine has no",
        ),
        (lambda m: casing.forward_kinematics(m, [1.0] * 6, tol=0), "tol: must be a positive"),
        (lambda m: casing.forward_kinematics(m, [1.0] * 6, max_iter=0), "max_iter must be"),
        (
            lambda m: casing.forward_kinematics(m, np.ones((2, 6)), initial=np.zeros((3, 6))),
            "leading shapes do not broadcast",
        ),
    ],
)
def test_bad_input_names_the_argument(call, message):
    with pytest.raises(ValueError, match=message):
        call(hexapod())


def test_bad_input_of_the_oscillator_as_a_mechanism():
    m = oscillator()
    with pytest.raises(ValueError, match=r"initial\[1\] tilts the casing by 90"):
        casing.forward_kinematics(m, [1.0] * 4, initial=[[0.8, 0, 0, 0], [0.8, 2.0, 0, 0]])
    with pytest.raises(ValueError, match="l5 and guides: give one"):
        casing.forward_kinematics(m, [1.0] * 4, 0.3, guides=[0.3])
    with pytest.raises(ValueError, match=r"guides must have shape \(\.\.\., 1\)"):
        casing.forward_kinematics(m, [1.0] * 4, guides=[0.3, 0.2])
    with pytest.raises(TypeError, match="tol must be a number"):
        casing.forward_kinematics(m, [1.0] * 4, tol="1e-9")
    with pytest.raises(ValueError, match="guides: only for a Mechanism"):
        casing.forward_kinematics(casing.Geometry.default(), [1.0] * 4, guides=[0.3])


def test_a_batch_too_large_for_memory_is_refused_before_allocating():
    lengths = np.broadcast_to(np.ones(6), (10**9, 6))
    with pytest.raises(MemoryError, match="the forward kinematics of 1,000,000,000 poses needs"):
        casing.forward_kinematics(hexapod(), lengths)


@pytest.mark.parametrize("threads", [0, 10**9, -1])
def test_a_bad_thread_count_is_an_error_not_a_failed_solve(threads):
    m = tripod()
    with pytest.raises(ValueError, match="threads"):
        casing.forward_kinematics(m, [0.9, 0.9, 0.9], threads=threads)


def test_an_empty_batch():
    r = casing.forward_kinematics(hexapod(), np.zeros((0, 6)))
    assert r.poses.shape == (0, 6) and r.converged.shape == (0,)
    r = casing.forward_kinematics(oscillator(), np.zeros((2, 0, 4)), np.zeros(0))
    assert r.poses.shape == (2, 0, 4) and r.iterations.shape == (2, 0)


def test_non_numeric_initial_poses_are_a_type_error_naming_them():
    m = tripod()
    lengths = casing.inverse_kinematics(m, np.array([[0.8, 0.1, 0.0]]))
    with pytest.raises(TypeError, match=r"^initial must be a real numeric array, got dtype <U1$"):
        casing.forward_kinematics(m, lengths, initial=["a", "b", "c"])
