"""Latency of small calls, and time of two mid-sized ones, of the installed casing.

    python benches/small_calls.py LABEL

prints, per call, the best and the median of five loops. Used to compare
two builds (two venvs, run in turn): one pose goes through one or two trips
to the thread pool, so a change to the pools shows here first.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable

import numpy as np

import casing


def timed(f: Callable[[], object], n: int) -> tuple[float, float]:
    runs = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        runs.append((time.perf_counter() - t0) / n)
    return min(runs), sorted(runs)[2]


def main() -> None:
    label = sys.argv[1] if len(sys.argv) > 1 else "casing"
    geo = casing.Geometry.default()
    one = np.array([[0.8, 0.0, 0.0, 0.0]])
    batch = np.tile([0.8, 0.01, 0.02, 0.03], (200_000, 1))
    calls = [
        ("inverse_kinematics, 1 pose", lambda: casing.inverse_kinematics(geo, one), 5000),
        ("manipulability, 1 pose", lambda: casing.manipulability(geo, one), 5000),
        ("rotation, 1 angle", lambda: casing.rotation(0.1, 0.2, 0.3), 5000),
        ("manipulability, 2e5 poses", lambda: casing.manipulability(geo, batch), 5),
        ("default grid, 123,039 poses", lambda: casing.manipulability_grid(geo), 5),
    ]
    for name, f, n in calls:
        best, median = timed(f, n)
        print(f"{label}  {name:28s} best {best * 1e6:9.1f} us  median {median * 1e6:9.1f} us")


if __name__ == "__main__":
    main()
