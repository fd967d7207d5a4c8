"""The parallel-drive arm against NumPy and SciPy, printed side by side with
the ratios.

Inverse dynamics of the 3-DOF arm (Table 1), samples per second: casing
over 10⁶ samples, the vectorised NumPy reference of
``tests/reference/parallel_drive.py`` (general link Jacobians; in chunks,
its einsum intermediates are large), the closed form of
docs/parallel_drive.md written in vectorised NumPy, and a per-sample Python
loop calling casing.

Closed-loop simulation (RK4, PD plus feedforward), trajectory-steps per
second (trajectories × RK4 steps): casing's ``simulate`` over a batch, the
same RK4 written in NumPy over the batch (the 3-DOF closed form, the same
Hermite midpoints; the results are compared), the same loop calling casing's
vectorised ``mass_matrix`` and ``inverse_dynamics`` at every stage (both
arms), and ``scipy.integrate.solve_ivp`` (RK45) on one trajectory with the
NumPy closed form.

Run from the repository root: ``python benches/compare_arm.py``
(``--samples N`` to change 10⁶, ``--trajectories B`` the batch of 1024,
``--threads T`` to pin casing's workers).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from reference import parallel_drive as ref  # noqa: E402

from casing.parallel_drive import (  # noqa: E402
    NonPhysicalInertiaWarning,
    ParallelDriveArm,
    SixAxisArm,
)


def best_rate(run: Callable[[], object], samples: int, repeat: int) -> float:
    """Samples per second of the fastest of ``repeat`` runs."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return samples / best


def closed_form(
    table: np.ndarray, i1a: float, g: float, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    """τ = D q̈ + C q̇ + ∂P/∂q of the 3-DOF arm in closed form, vectorised."""
    ia, it1, it2, m, rho, a = table.T
    big_a = m[3] * a[0] * rho[3] - m[2] * a[1] * rho[2]
    c2 = it2[0] + it2[2] + m[2] * rho[2] ** 2 + m[3] * a[0] ** 2 - ia[0] - ia[2]
    c3 = it2[1] + it2[3] + m[2] * a[1] ** 2 + m[3] * rho[3] ** 2 - ia[1] - ia[3]
    d22 = it1[0] + it1[2] + m[2] * rho[2] ** 2 + m[3] * a[0] ** 2
    d33 = it1[1] + it1[3] + m[2] * a[1] ** 2 + m[3] * rho[3] ** 2
    b2 = m[0] * rho[0] + m[2] * rho[2] + m[3] * a[0]
    b3 = m[1] * rho[1] + m[2] * a[1] - m[3] * rho[3]
    s2, c2_, s3, c3_ = np.sin(q[:, 1]), np.cos(q[:, 1]), np.sin(q[:, 2]), np.cos(q[:, 2])
    s23, c23 = np.sin(q[:, 1] + q[:, 2]), np.cos(q[:, 1] + q[:, 2])
    d11 = i1a + ia.sum() + c2 * s2**2 + c3 * c3_**2 - 2 * big_a * s2 * c3_
    d11_2 = (2 * c2 * s2 - 2 * big_a * c3_) * c2_
    d11_3 = (-2 * c3 * c3_ + 2 * big_a * s2) * s3
    w1, w2, w3 = qd.T
    tau = np.empty_like(q)
    tau[:, 0] = d11 * qdd[:, 0] + (d11_2 * w2 + d11_3 * w3) * w1
    tau[:, 1] = (
        d22 * qdd[:, 1]
        + big_a * s23 * qdd[:, 2]
        - 0.5 * d11_2 * w1**2
        + big_a * c23 * w3**2
        - g * b2 * s2
    )
    tau[:, 2] = (
        d33 * qdd[:, 2]
        + big_a * s23 * qdd[:, 1]
        - 0.5 * d11_3 * w1**2
        + big_a * c23 * w2**2
        + g * b3 * c3_
    )
    return tau


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--trajectories", type=int, default=1024)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--repeat", type=int, default=5)
    run(parser.parse_args())


def run(args: argparse.Namespace) -> None:
    """Times inverse dynamics of ``args.samples`` samples and prints the table."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", NonPhysicalInertiaWarning)
        arm = ParallelDriveArm.table1()
    n = args.samples
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (n, 3))
    qd = rng.uniform(-3.0, 3.0, (n, 3))
    qdd = rng.uniform(-10.0, 10.0, (n, 3))
    table, i1a, g = arm.table(), arm.I1a, arm.g

    tau = arm.inverse_dynamics(q, qd, qdd, threads=args.threads)
    check = slice(0, 10_000)
    want = ref.inverse_dynamics(table, i1a, g, q[check], qd[check], qdd[check])
    error = np.abs(tau[check] - want).max()

    rate_casing = best_rate(
        lambda: arm.inverse_dynamics(q, qd, qdd, threads=args.threads), n, args.repeat
    )
    chunk = 50_000
    n_ref = min(n, 200_000)

    def reference() -> None:
        for s in range(0, n_ref, chunk):
            sl = slice(s, s + chunk)
            ref.inverse_dynamics(table, i1a, g, q[sl], qd[sl], qdd[sl])

    rate_ref = best_rate(reference, n_ref, max(1, args.repeat // 2))
    error_cf = np.abs(closed_form(table, i1a, g, q, qd, qdd) - tau).max()
    rate_cf = best_rate(lambda: closed_form(table, i1a, g, q, qd, qdd), n, args.repeat)
    n_loop = min(n, 20_000)

    def loop() -> None:
        for k in range(n_loop):
            arm.inverse_dynamics(q[k], qd[k], qdd[k])

    rate_loop = best_rate(loop, n_loop, 1)

    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}"
    )
    print(
        f"inverse dynamics, Table 1 arm; max |casing - reference| = {error:.1e} N*m "
        f"on {check.stop} samples; max |casing - NumPy closed form| = {error_cf:.1e} N*m"
    )
    rows = [
        (f"casing, {n} samples (threads={args.threads or 'all'})", rate_casing),
        (f"NumPy reference, vectorised ({n_ref} samples, chunks of {chunk})", rate_ref),
        (f"NumPy closed form, vectorised ({n} samples)", rate_cf),
        (f"per-sample Python loop calling casing ({n_loop} samples)", rate_loop),
    ]
    for label, rate in rows:
        print(f"  {label:<66} {rate / 1e6:10.3f} M samples/s  x{rate_casing / rate:9.1f}")
    simulation(args)


# ---------------------------------------------------------------- simulation

#: Sampling step and RK4 step (s), and samples per trajectory.
STEP = 1e-3
SAMPLES = 1001


def desired(batch: int, n: int) -> tuple[np.ndarray, ...]:
    """``batch`` trajectories ``q = c + A sin(ω t)`` of SAMPLES samples."""
    rng = np.random.default_rng(1)
    t = np.arange(SAMPLES) * STEP
    c = rng.uniform(-1, 1, (batch, 1, n))
    w = 2.0 + np.arange(n)
    arg = t[None, :, None] * w
    shape = (batch, SAMPLES, n)
    q = c + 0.5 * np.sin(arg)
    qd = np.broadcast_to(0.5 * w * np.cos(arg), shape)
    qdd = np.broadcast_to(-0.5 * w**2 * np.sin(arg), shape)
    return t, q, qd, qdd


def closed_form_terms(table: np.ndarray, i1a: float, g: float, q: np.ndarray, qd: np.ndarray):
    """D ``(B, 3, 3)`` and ``h = C q̇ + ∂P/∂q`` ``(B, 3)`` of the 3-DOF arm, vectorised."""
    d = np.zeros(q.shape[:-1] + (3, 3))
    ia, it1, it2, m, rho, a = table.T
    big_a = m[3] * a[0] * rho[3] - m[2] * a[1] * rho[2]
    c2 = it2[0] + it2[2] + m[2] * rho[2] ** 2 + m[3] * a[0] ** 2 - ia[0] - ia[2]
    c3 = it2[1] + it2[3] + m[2] * a[1] ** 2 + m[3] * rho[3] ** 2 - ia[1] - ia[3]
    s2, s3c = np.sin(q[:, 1]), np.sin(q[:, 1] + q[:, 2])
    c3_ = np.cos(q[:, 2])
    d[:, 0, 0] = i1a + ia.sum() + c2 * s2**2 + c3 * c3_**2 - 2 * big_a * s2 * c3_
    d[:, 1, 1] = it1[0] + it1[2] + m[2] * rho[2] ** 2 + m[3] * a[0] ** 2
    d[:, 2, 2] = it1[1] + it1[3] + m[2] * a[1] ** 2 + m[3] * rho[3] ** 2
    d[:, 1, 2] = d[:, 2, 1] = big_a * s3c
    h = closed_form(table, i1a, g, q, qd, np.zeros_like(q))
    return d, h


def rk4_numpy(terms, inertia, kp, kd, t, q_d, qd_d, qdd_d):
    """PD plus feedforward by RK4 over the batch, at the sampling step, the
    desired midpoints from the quintic Hermite weights at s = 1/2."""
    h = t[1] - t[0]
    # Value, rate and acceleration weights at s = 1/2 of (q0, v0, a0, q1, v1, a1).
    wq = np.array([0.5, 5 * h / 32, h * h / 64, 0.5, -5 * h / 32, h * h / 64])
    wv = np.array([-15 / (8 * h), -7 / 16, -h / 32, 15 / (8 * h), -7 / 16, h / 32])
    wa = np.array([0.0, -3 / (2 * h), -1 / 4, 0.0, 3 / (2 * h), -1 / 4])
    q, v = q_d[:, 0].copy(), qd_d[:, 0].copy()
    out = np.empty_like(q_d)
    out[:, 0] = q

    def acc(x, y, r):
        d, bias = terms(x, y)
        tau = inertia * r[2] + kp * (r[0] - x) + kd * (r[1] - y)
        return np.linalg.solve(d, (tau - bias)[..., None])[..., 0]

    for j in range(len(t) - 1):
        ends = (q_d[:, j], qd_d[:, j], qdd_d[:, j], q_d[:, j + 1], qd_d[:, j + 1], qdd_d[:, j + 1])
        mid = tuple(sum(w[k] * ends[k] for k in range(6)) for w in (wq, wv, wa))
        start, end = ends[:3], ends[3:]
        a1 = acc(q, v, start)
        q2, v2 = q + h / 2 * v, v + h / 2 * a1
        a2 = acc(q2, v2, mid)
        q3, v3 = q + h / 2 * v2, v + h / 2 * a2
        a3 = acc(q3, v3, mid)
        q4, v4 = q + h * v3, v + h * a3
        a4 = acc(q4, v4, end)
        q = q + h / 6 * (v + 2 * v2 + 2 * v3 + v4)
        v = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        out[:, j + 1] = q
    return out


def simulation(args: argparse.Namespace) -> None:
    """Times ``simulate`` against NumPy and SciPy loops and prints the table."""
    from scipy.integrate import solve_ivp

    batch = getattr(args, "trajectories", 1024)
    repeat = args.repeat
    arm = ParallelDriveArm.realisable()
    table, i1a, g = arm.table(), arm.I1a, arm.g
    inertia = arm.linearized_inertias()
    kp, kd = arm.pd_gains(20.0)
    t, q_d, qd_d, qdd_d = desired(batch, 3)
    steps = SAMPLES - 1

    def run_casing(b: int = batch):
        return arm.simulate(t, q_d[:b], qd_d[:b], qdd_d[:b], kp=kp, kd=kd, threads=args.threads)

    sim = run_casing()
    rate_casing = best_rate(run_casing, batch * steps, repeat)
    small = min(batch, 64)
    sub = (t, q_d[:small], qd_d[:small], qdd_d[:small])
    numpy_q = rk4_numpy(lambda x, y: closed_form_terms(table, i1a, g, x, y), inertia, kp, kd, *sub)
    error = np.abs(numpy_q - sim.q[:small]).max()
    rate_numpy = best_rate(
        lambda: rk4_numpy(
            lambda x, y: closed_form_terms(table, i1a, g, x, y), inertia, kp, kd, *sub
        ),
        small * steps,
        max(1, repeat // 3),
    )

    def casing_terms(model):
        def terms(x, y):
            return model.mass_matrix(x), model.inverse_dynamics(x, y, 0.0)

        return terms

    rate_loop = best_rate(
        lambda: rk4_numpy(casing_terms(arm), inertia, kp, kd, *sub), small * steps, 1
    )
    c0 = q_d[0, 0]
    w = 2.0 + np.arange(3)

    def rhs(time: float, y: np.ndarray) -> np.ndarray:
        x, v = y[:3], y[3:]
        r = (
            c0 + 0.5 * np.sin(w * time),
            0.5 * w * np.cos(w * time),
            -0.5 * w**2 * np.sin(w * time),
        )
        d, bias = closed_form_terms(table, i1a, g, x[None], v[None])
        tau = inertia * r[2] + kp * (r[0] - x) + kd * (r[1] - v)
        return np.concatenate([v, np.linalg.solve(d[0], tau - bias[0])])

    y0 = np.concatenate([q_d[0, 0], qd_d[0, 0]])
    rate_ivp = best_rate(
        lambda: solve_ivp(rhs, (0.0, t[-1]), y0, "RK45", t_eval=t, rtol=1e-8, atol=1e-10),
        steps,
        1,
    )
    print(
        f"closed-loop simulation, realisable Table 1 arm, pd+ff, {SAMPLES - 1} RK4 steps of "
        f"{STEP * 1e3:g} ms per trajectory; max |casing - NumPy RK4| = {error:.1e} rad"
    )
    rows = [
        (f"casing simulate, {batch} trajectories (threads={args.threads or 'all'})", rate_casing),
        (f"NumPy RK4, closed form, vectorised over {small} trajectories", rate_numpy),
        (f"NumPy RK4 calling casing's dynamics per stage ({small} trajectories)", rate_loop),
        ("scipy solve_ivp (RK45, rtol 1e-8), one trajectory, per sample step", rate_ivp),
    ]
    for label, rate in rows:
        print(f"  {label:<66} {rate / 1e6:10.3f} M steps/s    x{rate_casing / rate:9.1f}")

    six = SixAxisArm.from_table(six_axis_table(), I1a=1.8)
    kp6, kd6 = six.pd_gains(20.0)
    b6 = min(batch, 256)
    t6, q6, qd6, qdd6 = desired(b6, 6)
    rate_six = best_rate(
        lambda: six.simulate(t6, q6, qd6, qdd6, kp=kp6, kd=kd6, threads=args.threads),
        b6 * steps,
        max(1, repeat // 2),
    )
    small6 = min(b6, 16)
    sub6 = (t6[:101], q6[:small6, :101], qd6[:small6, :101], qdd6[:small6, :101])
    lin6 = six.linearized_inertias()
    rate_loop6 = best_rate(
        lambda: rk4_numpy(casing_terms(six), lin6, kp6, kd6, *sub6), small6 * 100, 1
    )
    print("six-axis arm (Table 1's links, a light wrist), pd+ff:")
    rows6 = [
        (f"casing simulate, {b6} trajectories (threads={args.threads or 'all'})", rate_six),
        (f"NumPy RK4 calling casing's dynamics per stage ({small6} trajectories)", rate_loop6),
    ]
    for label, rate in rows6:
        print(f"  {label:<66} {rate / 1e6:10.3f} M steps/s    x{rate_six / rate:9.1f}")


def six_axis_table() -> np.ndarray:
    """The realisable Table 1 arm with a light wrist (links 6-8), as in benches/arm.rs."""
    table = np.zeros((7, 6))
    table[:4] = ParallelDriveArm.realisable().table()
    table[4] = [0.05, 0.04, 0.03, 4.0, 0.05, 0.15]
    table[5] = [0.02, 0.02, 0.02, 2.0, 0.0, 0.1]
    table[6] = [0.01, 0.01, 0.01, 1.0, -0.1, 0.05]
    return table


if __name__ == "__main__":
    main()
