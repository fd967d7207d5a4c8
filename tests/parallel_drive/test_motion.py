"""The arm in motion (docs/parallel_drive.md): forward dynamics and the RK4
closed-loop simulation, against the independent references in
``reference/parallel_drive.py`` and ``reference/arm_motion.py``, against
``scipy.integrate.solve_ivp`` and against energy conservation.

Tolerances are argued where they are set; none is tuned to pass.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from helpers import call, random_arm, states
from hypothesis import given, settings
from reference import arm_motion as motion_ref
from reference import parallel_drive as ref
from scipy.integrate import solve_ivp
from strategies import seeds

from casing.parallel_drive import (
    CONTROLLERS,
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    SixAxisArm,
)

ARMS = {3: ParallelDriveArm, 6: SixAxisArm}
#: PD gains (Kp in N·m/rad, Kd in N·m·s/rad) set by hand for the random arms
#: of the convergence test, so that the simulation and its reference use
#: numbers that no code of the package computed.
HAND_GAINS = {
    3: (np.array([990.0, 600.0, 450.0]), np.array([92.0, 56.0, 42.0])),
    6: (
        np.array([1800.0, 200.0, 1090.0, 640.0, 470.0, 250.0]),
        np.array([168.0, 19.0, 101.0, 60.0, 44.0, 23.0]),
    ),
}
both_arms = pytest.mark.parametrize("dof", [3, 6])


def sine_trajectory(t: np.ndarray, n: int, seed: int = 0) -> tuple[np.ndarray, ...]:
    """``q_d = c + A sin(ω t + φ)``, shape (len(t), n), with its derivatives."""
    rng = np.random.default_rng(seed)
    c, amp = rng.uniform(-1, 1, n), rng.uniform(0.2, 0.8, n)
    w, phase = rng.uniform(1.0, 4.0, n), rng.uniform(0, np.pi, n)
    arg = np.outer(t, w) + phase
    return c + amp * np.sin(arg), amp * w * np.cos(arg), -amp * w**2 * np.sin(arg)


def d11_free_arm() -> ParallelDriveArm:
    """An arm whose D11 vanishes at every pose: no joint-1 inertia, no axial
    or in-plane transverse moments, no mass on links 4 and 5."""
    table = ParallelDriveArm.realisable().table()
    table[:, 0] = 0.0
    table[:, 2] = 0.0
    table[2:, 3] = 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        return ParallelDriveArm.from_table(table, I1a=0.0)


# ------------------------------------------------------------ forward dynamics


@both_arms
@settings(max_examples=20)
@given(seeds)
def test_forward_dynamics_inverts_inverse_dynamics_and_matches_the_reference(
    dof: int, seed: int
) -> None:
    arm, table, i1a = random_arm(seed, ARMS[dof])
    q, qd, qdd = states(seed, n=32, dof=dof)
    tau = arm.inverse_dynamics(q, qd, qdd)
    fd = arm.forward_dynamics(q, qd, tau)
    assert fd.qdd.shape == q.shape and fd.singular.shape == q.shape[:1]
    assert not fd.singular.any()
    # D is well conditioned for these random physical arms (cond < 1e4), so
    # the solve loses at most ~4 digits of the ~1e-15 relative torques.
    np.testing.assert_allclose(fd.qdd, qdd, rtol=0, atol=1e-9 * np.abs(qdd).max())
    # Against the reference: q̈ = D⁻¹(τ − C q̇ − g) from its own D, C, g.
    d = ref.mass_matrix(table, i1a, q)
    h = np.einsum("sij,sj->si", ref.coriolis(table, i1a, q, qd), qd) + ref.gravity(table, arm.g, q)
    want = np.linalg.solve(d, (tau - h)[..., None])[..., 0]
    np.testing.assert_allclose(fd.qdd, want, rtol=0, atol=1e-9 * np.abs(want).max())


def test_forward_dynamics_flags_a_singular_mass_matrix() -> None:
    # No joint-1 inertia, no axial or in-plane transverse moments and no
    # translating mass: D11 is zero at every pose.
    arm = d11_free_arm()
    q, qd, tau = states(3, n=10)
    fd = arm.forward_dynamics(q, qd, tau)
    assert fd.singular.all() and np.isnan(fd.qdd).all()
    # A massless wrist leaves joints 4-6 of the six-axis arm without inertia.
    six_table = np.zeros((7, 6))
    six_table[:4] = ParallelDriveArm.realisable().table()
    six = SixAxisArm.from_table(six_table, I1a=1.0)
    fd6 = six.forward_dynamics(np.zeros(6), np.zeros(6), np.ones(6))
    assert fd6.singular and np.isnan(fd6.qdd).all()
    # The same call on a physical arm is not singular, and shapes broadcast.
    fd = ParallelDriveArm.realisable().forward_dynamics(q, 0.0, [1.0, 2.0, 3.0])
    assert fd.qdd.shape == (10, 3) and not fd.singular.any()


def test_forward_dynamics_bad_input() -> None:
    arm = ParallelDriveArm.realisable()
    q = np.zeros((4, 3))
    tau = np.ones((4, 3))
    tau[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"tau\[2, 1\] is NaN"):
        call(arm.forward_dynamics, q, q, tau)
    with pytest.raises(ValueError, match="do not broadcast"):
        call(arm.forward_dynamics, q, q, np.ones((3, 3)))
    with pytest.raises(ValueError, match=r"\(\.\.\., 3\)"):
        call(arm.forward_dynamics, np.zeros((4, 6)), np.zeros((4, 6)), np.zeros((4, 6)))


# ------------------------------------------------------------ the integrator


@both_arms
def test_energy_is_conserved_without_torque_or_gravity(dof: int) -> None:
    """With τ = 0 (PD with zero gains) and g = 0 the Hamiltonian ½ q̇ᵀ D q̇ is
    conserved; RK4's energy error per step is O((ω dt)⁵) for the arm's
    rates ω ~ 1 rad/s, so at dt = 1 ms 10⁴ steps drift ~1e-12 relative,
    rounding ~1e-13: 1e-9 is the issue's bound, not loosened."""
    arm0, table, i1a = random_arm(11, ARMS[dof])
    arm = ARMS[dof].from_table(table, I1a=i1a, g=0.0)
    steps = 10_000
    t = np.arange(steps + 1) * 1e-3
    zero = np.zeros((steps + 1, dof))
    rng = np.random.default_rng(5)
    q0, qd0 = rng.uniform(-np.pi, np.pi, dof), rng.uniform(-1.0, 1.0, dof)
    sim = arm.simulate(t, zero, zero, zero, kp=0.0, kd=0.0, controller="pd", q0=q0, qd0=qd0)
    assert not sim.failed and np.all(sim.tau == 0)
    every = slice(None, None, 50)
    q, qd = sim.q[every], sim.qd[every]
    d = ref.mass_matrix(table, i1a, q)
    energy = 0.5 * np.einsum("si,sij,sj->s", qd, d, qd)
    drift = np.abs(energy - energy[0]).max() / energy[0]
    assert drift <= 1e-9, drift
    # The motion is not trivial: the arm turned through its joints.
    assert np.ptp(q, axis=0).max() > 1.0


@pytest.mark.parametrize(("dof", "controller"), [(3, c) for c in CONTROLLERS] + [(6, "pd+ff")])
def test_rk4_converges_to_solve_ivp_on_the_same_closed_loop(dof: int, controller: str) -> None:
    """The closed loop (reference controllers, SciPy's quintic Hermite
    interpolant of the samples, q̈ by numpy.linalg.solve) integrated by
    DOP853 at rtol = atol = 1e-12 against casing's RK4 at dt and dt/2:
    RK4's error must fall by ~2⁴ = 16 (fourth order) and be small at dt/2.
    An error in the model, the controller or the interpolant would leave an
    O(1) gap that does not shrink. For the 3-DOF arm D and C q̇ + g come
    from the reference; for the six-axis arm (whose sympy reference costs
    ~70 ms a call) from the package's D and inverse dynamics, which
    test_parallel_drive checks against that reference to 1e-12."""
    arm, table, i1a = random_arm(21 + dof, ARMS[dof])
    t = np.linspace(0.0, 0.4, 21)  # samples every 20 ms
    q, qd, qdd = sine_trajectory(t, dof, seed=dof)
    # Hand-set gains (about J ω² and 2 ζ ω J of these arms at ω = 15 rad/s,
    # ζ = 0.7), the same numbers on both sides, none from pd_gains.
    kp, kd = HAND_GAINS[dof]
    q0 = q[0] + 0.05
    model = None
    if dof == 6:

        def model(x: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            return arm.mass_matrix(x), arm.inverse_dynamics(x, v, np.zeros(dof))

    desired = motion_ref.hermite(t, q, qd, qdd)
    rhs = motion_ref.closed_loop(table, i1a, arm.g, controller, kp, kd, desired, model=model)
    y0 = np.concatenate([q0, qd[0]])
    exact = solve_ivp(rhs, (t[0], t[-1]), y0, method="DOP853", t_eval=t, rtol=1e-12, atol=1e-12)
    assert exact.success
    want = exact.y[:dof].T
    errors = []
    for dt in (0.01, 0.005):
        sim = arm.simulate(t, q, qd, qdd, kp=kp, kd=kd, controller=controller, q0=q0, dt=dt)
        assert sim.dt == pytest.approx(dt, rel=1e-12)
        errors.append(np.abs(sim.q - want).max())
    ratio = errors[0] / errors[1]
    assert 12 < ratio < 20, (errors, ratio)
    assert errors[1] < 1e-6, errors


def test_saturation_is_applied_reported_and_matches_solve_ivp() -> None:
    arm, table, i1a = random_arm(31)
    t = np.linspace(0.0, 0.4, 41)
    q, qd, qdd = sine_trajectory(t, 3, seed=3)
    kp, kd = np.array([2500.0, 1300.0, 830.0]), np.array([250.0, 130.0, 83.0])  # by hand
    limit = np.array([5.0, np.inf, 8.0])
    q0 = q[0] + np.array([0.3, -0.2, 0.25])
    sim = arm.simulate(t, q, qd, qdd, kp=kp, kd=kd, q0=q0, tau_max=limit, dt=0.0025)
    assert np.all(np.abs(sim.tau[:, 0]) <= 5.0) and np.all(np.abs(sim.tau[:, 2]) <= 8.0)
    # Joint 1 starts 0.3 rad off with kp ~ J ω² ≫ 5 N·m/0.3 rad: it saturates at once.
    assert sim.saturated[0, 0] and sim.tau[0, 0] == pytest.approx(5.0 * np.sign(sim.tau[0, 0]))
    assert not sim.saturated[:, 1].any()
    # Where a sample's torque sits at a limit, that sample says so.
    at_limit = np.abs(sim.tau[:, [0, 2]]) == limit[[0, 2]]
    assert np.all(sim.saturated[:, [0, 2]][at_limit])
    # Clipping makes the right-hand side only piecewise smooth, so RK4 is
    # not fourth order across the switches; at dt = 2.5 ms it still agrees
    # with DOP853 (on the same clipped loop) to 1e-5 rad.
    rhs = motion_ref.closed_loop(
        table, i1a, arm.g, "pd+ff", kp, kd, motion_ref.hermite(t, q, qd, qdd), limit
    )
    exact = solve_ivp(
        rhs, (0, t[-1]), np.concatenate([q0, qd[0]]), "DOP853", t_eval=t, rtol=1e-11, atol=1e-11
    )
    np.testing.assert_allclose(sim.q, exact.y[:3].T, rtol=0, atol=1e-5)


# ------------------------------------------------------------ what the controllers do


def quartic(t: np.ndarray, n: int) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(7)
    c = rng.uniform(-1, 1, (5, n))
    powers = np.arange(5)
    q = (t[:, None, None] ** powers[None, :, None] * c).sum(axis=1)
    qd = (powers[1:, None] * t[:, None, None] ** (powers[1:, None] - 1) * c[1:]).sum(axis=1)
    k = powers[2:, None]
    qdd = (k * (k - 1) * t[:, None, None] ** (k - 2) * c[2:]).sum(axis=1)
    return q, qd, qdd


@both_arms
def test_computed_torque_feedforward_tracks_an_exact_model_to_rounding(dof: int) -> None:
    """Without feedback, computed torque gives q̈ = q̈_d(t) through the full
    model, and RK4 integrates that exactly when q̈_d is quadratic in t
    (Simpson's rule), so from the desired initial state the error is
    rounding: ~1e-16 per step over 500 steps, relative to q ~ 1."""
    arm, _, _ = random_arm(41, ARMS[dof])
    t = np.linspace(0.0, 1.0, 501)
    q, qd, qdd = quartic(t, dof)
    sim = arm.simulate(t, q, qd, qdd, kp=0.0, kd=0.0, controller="computed_torque")
    assert np.abs(sim.error).max() < 1e-11
    # PD plus the constant-inertia feedforward on the same (unlinearised)
    # arm leaves a real error: the model matters.
    pdff = arm.simulate(t, q, qd, qdd, kp=0.0, kd=0.0, controller="pd+ff")
    assert np.abs(pdff.error).max() > 1e-3


def test_on_the_realisable_design_pd_ff_is_computed_torque() -> None:
    """The realisable design satisfies (9)-(15): D = diag(J) and C q̇ + g = 0
    to rounding, so PD plus the constant-inertia feedforward is computed
    torque, and both track to the same error; on an unbalanced arm PD+ff
    errs much more."""
    arm = ParallelDriveArm.realisable()
    t = np.linspace(0.0, 2.0, 1001)
    q, qd, qdd = sine_trajectory(t, 3, seed=4)
    kp, kd = arm.pd_gains(20.0)
    q0 = q[0] + 0.01
    runs = {
        c: arm.simulate(t, q, qd, qdd, kp=kp, kd=kd, controller=c, q0=q0)
        for c in ("pd+ff", "computed_torque")
    }
    np.testing.assert_allclose(runs["pd+ff"].q, runs["computed_torque"].q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(runs["pd+ff"].tau, runs["computed_torque"].tau, rtol=0, atol=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        b = ParallelDriveArm.table1()
        unbalanced = ParallelDriveArm(b.I_a, b.I_t1, b.I_t2, b.m, b.a / 2, b.a, I1a=b.I1a)
    kp_u, kd_u = unbalanced.pd_gains(20.0)
    off = unbalanced.simulate(t, q, qd, qdd, kp=kp_u, kd=kd_u, q0=q0)
    # Over the second second the initial offset has decayed (e^{-20}·21 of
    # 0.01 rad) on the linear arm; the unbalanced arm's coupling, varying
    # inertia and gravity keep an error of order 0.01 rad.
    late = slice(500, None)
    assert np.abs(runs["pd+ff"].error[late]).max() < 1e-8
    assert np.abs(off.error[late]).max() > 1e-3


def test_gains_give_the_nominal_error_dynamics() -> None:
    """On the realisable (linear) arm with τ = J q̈_d + Kp e + Kd ė and a
    constant desired pose, each joint's error obeys ë + 2ζω ė + ω² e = 0:
    e(t) = e0 (1 + ω t) e^{−ω t} for ζ = 1 from rest."""
    arm = ParallelDriveArm.realisable(g=0.0)
    omega = 12.0
    kp, kd = arm.pd_gains(omega, 1.0)
    np.testing.assert_allclose(kp, arm.linearized_inertias() * omega**2)
    np.testing.assert_allclose(kd, 2 * omega * arm.linearized_inertias())
    # Per joint and with ζ ≠ 1: Kp = J ω², Kd = 2 ζ ω J, J by the reference.
    j = motion_ref.linearized_inertias(arm.table(), arm.I1a)
    np.testing.assert_allclose(arm.linearized_inertias(), j, rtol=1e-14)
    w, z = np.array([5.0, 7.0, 9.0]), np.array([0.3, 0.7, 1.4])
    kp2, kd2 = arm.pd_gains(w, z)
    np.testing.assert_allclose(kp2, j * w**2, rtol=1e-15)
    np.testing.assert_allclose(kd2, 2 * z * w * j, rtol=1e-15)
    np.testing.assert_allclose(arm.pd_gains(5.0)[1], 2 * 5.0 * j, rtol=1e-15)  # ζ = 1
    t = np.linspace(0.0, 1.0, 401)
    target = np.tile([0.3, -0.2, 0.5], (len(t), 1))
    zero = np.zeros_like(target)
    e0 = np.array([0.02, -0.01, 0.015])
    sim = arm.simulate(t, target, zero, zero, kp=kp, kd=kd, q0=target[0] - e0)
    want = e0 * ((1 + omega * t) * np.exp(-omega * t))[:, None]
    # RK4 at ω dt = 0.03: relative error ~ (ω dt)⁴ ~ 1e-6 of e0.
    np.testing.assert_allclose(sim.error, want, rtol=0, atol=1e-8)
    # The summaries of the error, against the analytic curve's: the RMS over
    # the 401 samples (fsum of squares / 401) and the largest |e|, e0 at t = 0.
    rms = [math.sqrt(math.fsum(want[:, j] ** 2) / len(t)) for j in range(3)]
    np.testing.assert_allclose(sim.rms_error, rms, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sim.max_error, np.abs(e0), rtol=0, atol=1e-15)
    assert np.all(sim.rms_error < 0.5 * sim.max_error)  # the error decays: RMS well below


# ------------------------------------------------------------ batches, shapes, errors


def test_batches_equal_single_trajectories_bitwise_whatever_the_threads() -> None:
    arm = ParallelDriveArm.realisable()
    t = np.linspace(0.0, 0.2, 21)
    trajectories = [sine_trajectory(t, 3, seed=s) for s in range(19)]
    q, qd, qdd = (np.stack([tr[k] for tr in trajectories]) for k in range(3))
    kp, kd = arm.pd_gains(20.0)
    q0 = q[:, 0] + 0.01 * np.arange(19)[:, None]
    batch = arm.simulate(t, q, qd, qdd, kp=kp, kd=kd, q0=q0, tau_max=30.0, controller="pd")
    assert batch.q.shape == (19, 21, 3) and batch.failed.shape == (19,)
    for threads in (1, 2):
        again = arm.simulate(
            t, q, qd, qdd, kp=kp, kd=kd, q0=q0, tau_max=30.0, controller="pd", threads=threads
        )
        np.testing.assert_array_equal(again.q, batch.q)
    for k in (0, 9, 18):  # in a block of eight, and one left over
        one = arm.simulate(
            t, q[k], qd[k], qdd[k], kp=kp, kd=kd, q0=q0[k], tau_max=30.0, controller="pd"
        )
        np.testing.assert_array_equal(one.q, batch.q[k])
        np.testing.assert_array_equal(one.tau, batch.tau[k])
        np.testing.assert_array_equal(one.saturated, batch.saturated[k])
    # A batch of shape (2, 3): leading axes are kept; q0 broadcasts.
    grid = arm.simulate(t, q[:6].reshape(2, 3, 21, 3), 0.0, 0.0, kp=kp, kd=kd, q0=[0.1, 0.2, 0.3])
    assert grid.q.shape == (2, 3, 21, 3) and grid.max_error.shape == (2, 3, 3)
    assert grid.rms_error.shape == (2, 3, 3)
    np.testing.assert_allclose(
        grid.rms_error[1, 2], np.sqrt((grid.error[1, 2] ** 2).sum(axis=0) / 21), rtol=1e-15
    )
    np.testing.assert_array_equal(grid.q[:, :, 0], np.broadcast_to([0.1, 0.2, 0.3], (2, 3, 3)))


def test_a_failing_trajectory_is_flagged_not_raised() -> None:
    arm = d11_free_arm()
    t = np.linspace(0, 0.1, 11)
    sim = arm.simulate(t, np.zeros((2, 11, 3)), 0.0, 0.0, kp=1.0, kd=1.0, controller="pd")
    assert sim.failed.all() and np.isnan(sim.q).all()
    # An unstable step diverges: flagged too, no exception.
    good = ParallelDriveArm.realisable()
    kp, kd = good.pd_gains(2000.0)
    t = np.linspace(0, 1, 101)
    sim = good.simulate(t, np.zeros((101, 3)), 0.0, 0.0, kp=kp, kd=kd, q0=[0.1, 0.1, 0.1])
    assert sim.failed and np.isnan(sim.q[-1]).all()


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"t": [0.0, 0.1, 0.25]}, r"t: must be uniformly spaced: t\[1\] = 0.1"),
        ({"t": [0.0]}, "at least 2 sample times"),
        ({"dt": 0.003}, "does not divide the sampling step"),
        ({"kp": [1.0, -1.0, 1.0]}, "kp: element 1 is -1"),
        ({"kd": [1.0, 1.0]}, r"kd must be a scalar or have shape \(3,\)"),
        ({"tau_max": 0.0}, "tau_max: element 0 is 0"),
        ({"controller": "lqr"}, "controller must be one of 'pd\\+ff', 'pd', 'computed_torque'"),
        ({"q0": np.zeros((4, 3))}, "q0 has shape"),
        ({"qdd_desired": np.zeros((5, 3))}, "do not broadcast"),
        ({"q_desired": np.zeros((3, 3))}, "q_desired must have shape"),
    ],
)
def test_bad_simulation_arguments_are_value_errors(change: dict, match: str) -> None:
    arm = ParallelDriveArm.realisable()
    args = {
        "t": np.linspace(0, 0.1, 3),
        "q_desired": np.zeros((3, 3)),
        "qd_desired": np.zeros((3, 3)),
        "qdd_desired": np.zeros((3, 3)),
    }
    kwargs = {"kp": 1.0, "kd": 1.0}
    for k, v in change.items():
        (args if k in args else kwargs)[k] = v
    if "q_desired" in change:
        args["t"] = np.linspace(0, 0.1, 4)
    with pytest.raises(ValueError, match=match):
        call(arm.simulate, *args.values(), **kwargs)


def test_non_finite_inputs_name_the_array_and_index() -> None:
    arm = ParallelDriveArm.realisable()
    t = np.linspace(0, 0.1, 4)
    q = np.zeros((2, 4, 3))
    qd = np.zeros((2, 4, 3))
    qd[1, 2, 0] = np.inf
    with pytest.raises(ValueError, match=r"qd_desired\[1, 2, 0\] is inf"):
        call(arm.simulate, t, q, qd, 0.0, kp=1.0, kd=1.0)
    with pytest.raises(ValueError, match=r"qd0\[1, 2\] is NaN"):
        call(arm.simulate, t, q, 0.0, 0.0, kp=1.0, kd=1.0, qd0=[[0, 0, 0], [0, 0, np.nan]])
    with pytest.raises(TypeError):
        call(arm.simulate, t, q, 0.0, 0.0, kp="fast", kd=1.0)


def test_pd_gains_bad_input() -> None:
    arm = ParallelDriveArm.realisable()
    with pytest.raises(ValueError, match=r"omega\[1\] is -1"):
        arm.pd_gains([1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match=r"zeta\[0\] is -0.5"):
        arm.pd_gains(1.0, -0.5)
    # A six-axis arm whose (29) diagonal has a non-positive entry.
    table = np.zeros((7, 6))
    table[:4] = arm.table()
    table[4:, 3] = 1.0
    six = SixAxisArm.from_table(table, I1a=1.0)
    with pytest.raises(ValueError, match="joint 4"):
        six.pd_gains(10.0)
    with pytest.raises(ValueError, match="joint 4 has 0"):
        call(
            six.simulate,
            [0.0, 0.1],
            np.zeros((2, 6)),
            0.0,
            0.0,
            kp=1.0,
            kd=1.0,
            controller="computed_torque",
        )


def test_forward_dynamics_that_overflow_are_nan_and_flagged():
    """Rates near 1e300 rad/s overflow C q̇: NaN and the flag, never infinities.

    (Not on a linearised arm, whose C vanishes: a random one.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        arm = random_arm(0, ParallelDriveArm)[0]
    q = np.zeros((2, 3))
    qd = np.array([[0.0, 0.0, 1e300], [0.1, 0.2, 0.3]])
    fd = arm.forward_dynamics(q, qd, np.zeros(3))
    assert fd.singular.tolist() == [True, False]
    assert np.isnan(fd.qdd[0]).all() and np.isfinite(fd.qdd[1]).all()


def test_gains_that_overflow_are_a_value_error():
    arm = ParallelDriveArm.realisable()
    with pytest.raises(ValueError, match=r"omega\[0\] = 1e\+200 .* give gains that overflow"):
        arm.pd_gains(1e200)
    kp, kd = arm.pd_gains(10.0)
    assert np.isfinite(kp).all() and np.isfinite(kd).all()
