"""Inverse dynamics of the 3-DOF parallel-drive arm (Table 1), samples per
second: casing over 10⁶ samples, the vectorised NumPy reference of
``tests/reference/parallel_drive.py`` (general link Jacobians; in chunks,
its einsum intermediates are large), the closed form of
docs/parallel_drive.md written in vectorised NumPy, and a per-sample Python
loop calling casing, printed side by side with the ratios.

Run from the repository root: ``python benches/compare_arm.py``
(``--samples N`` to change 10⁶, ``--threads T`` to pin casing's workers).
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

from casing.parallel_drive import NonPhysicalInertiaWarning, ParallelDriveArm  # noqa: E402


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


if __name__ == "__main__":
    main()
