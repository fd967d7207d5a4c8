"""Inverse dynamics of the 3-DOF parallel-drive arm (Table 1), samples per
second: casing over 10⁶ samples, the vectorised NumPy reference of
``tests/reference_arm.py`` (in chunks, its einsum intermediates are large),
and a per-sample Python loop calling casing, printed side by side with the
ratios.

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

import reference_arm as ref  # noqa: E402
from casing.parallel_drive import NonPhysicalInertiaWarning, ParallelDriveArm  # noqa: E402


def best_rate(run: Callable[[], object], samples: int, repeat: int) -> float:
    """Samples per second of the fastest of ``repeat`` runs."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        best = min(best, time.perf_counter() - start)
    return samples / best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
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
        f"on {check.stop} samples"
    )
    rows = [
        (f"casing, {n} samples (threads={args.threads or 'all'})", rate_casing),
        (f"NumPy reference, vectorised ({n_ref} samples, chunks of {chunk})", rate_ref),
        (f"per-sample Python loop calling casing ({n_loop} samples)", rate_loop),
    ]
    for label, rate in rows:
        print(f"  {label:<66} {rate / 1e6:10.3f} M samples/s  x{rate_casing / rate:9.1f}")


if __name__ == "__main__":
    main()
