"""A hexapod's grid with capability fields against its plain grid, per pose.

``casing.manipulability_grid(hexapod, fields=[...])`` computes the
capability fields in the grid's native pass beside the measures; this
times the plain grid, the grid with the torque, push, pull and stiffness
fields, and with every capability field (the binding actuators and the
legs' joint and clearance limits too), over 91,125 poses, the contenders
interleaved, best and median of the repeats::

    PYTHONPATH=python nice python benches/mechanism_capability.py [repeats]
"""

from __future__ import annotations

import statistics
import sys
import time
from collections.abc import Callable

import numpy as np

import casing


def main(repeats: int = 7) -> None:
    deg = np.pi / 180
    m = casing.machines.stewart_radial(
        1.0,
        0.6,
        20 * deg,
        15 * deg,
        stroke=(0.6, 1.6),
        max_rate=0.15,
        max_force=(2e5, 1.2e5),
        stiffness=1.5e8,
        joint_limits=(0.7, 0.75),
        leg_diameter=0.08,
    )
    axes = {
        "x": np.linspace(-0.1, 0.1, 9),
        "y": np.linspace(-0.1, 0.1, 9),
        "z": np.linspace(1.0, 1.4, 9),
        "roll": np.linspace(-0.1, 0.1, 5),
        "pitch": np.linspace(-0.1, 0.1, 5),
        "yaw": np.linspace(-0.2, 0.2, 5),
    }
    poses = int(np.prod([len(a) for a in axes.values()]))
    forces = ["torque", "push", "pull", "trans_stiffness", "rot_stiffness"]
    cases: dict[str, Callable[[], object]] = {
        "plain grid": lambda: casing.manipulability_grid(m, **axes),
        "+ torque, push, pull, stiffness": lambda: casing.manipulability_grid(
            m, fields=forces, **axes
        ),
        "+ every capability field": lambda: casing.manipulability_grid(
            m, fields=list(casing.CAPABILITY_FIELDS), **axes
        ),
    }
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(repeats):
        for name, run in cases.items():
            t0 = time.perf_counter()
            run()
            times[name].append((time.perf_counter() - t0) / poses * 1e9)
    best0, median0 = min(times["plain grid"]), statistics.median(times["plain grid"])
    print(f"{poses:,} poses, {repeats} repeats; ns per pose")
    print(f"{'call':34s} {'best':>7s} {'median':>7s}  vs plain (best, median)")
    for name, t in times.items():
        best, median = min(t), statistics.median(t)
        print(f"{name:34s} {best:7.0f} {median:7.0f}  {best / best0:.2f}×, {median / median0:.2f}×")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
