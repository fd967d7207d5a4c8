"""What the machine delivers per pose, against the four-measure grid per pose.

The capability functions (``casing.force_capability``, ``casing.stiffness``)
take the Jacobians of ``casing.jacobians`` and run the machine-independent
native kernels on them; the grid computes the four measures in one native
pass. Both over the same poses (the default workspace, 123,039 poses), the
contenders interleaved, best and median of the repeats::

    PYTHONPATH=python nice python benches/capability.py [repeats]
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import casing


def main(repeats: int = 5) -> None:
    g = casing.Geometry.default()
    c = casing.cylinder(bore=0.25, rod=0.16, pressure=30e6, oil_column=0.6)
    geo = casing.Geometry(*g.arrays(), l5=g.l5, max_force=c.max_force, stiffness=c.stiffness)
    axes = casing.default_axes()
    mesh = np.meshgrid(*axes.values(), indexing="ij")
    poses = np.stack(mesh, axis=-1).reshape(-1, 4)
    n = len(poses)
    runs: dict[str, list[float]] = {
        "grid (four measures)": [],
        "jacobians": [],
        "torque": [],
        "torque + stiffness": [],
    }

    def grid() -> None:
        casing.manipulability_grid(geo, **axes)

    def jac() -> None:
        casing.jacobians(geo, poses)

    def torque() -> None:
        casing.force_capability(geo, poses, "torque+")

    def both() -> None:
        casing.force_capability(geo, poses, "torque+")
        casing.stiffness(geo, poses)

    calls = dict(zip(runs, (grid, jac, torque, both), strict=True))
    for _ in range(repeats):
        for name, fn in calls.items():
            t = time.perf_counter()
            fn()
            runs[name].append((time.perf_counter() - t) / n * 1e9)
    base = min(runs["grid (four measures)"])
    for name, times in runs.items():
        best, median = min(times), statistics.median(times)
        ratio = best / base
        print(f"{name:22s} best {best:8.1f} ns/pose  median {median:8.1f}  ({ratio:.2f}x the grid)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 5)
