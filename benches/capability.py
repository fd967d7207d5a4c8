"""What the machine delivers per pose, against the four-measure grid per pose.

The capability functions (``casing.force_capability``, ``casing.stiffness``)
take the Jacobians of ``casing.jacobians`` and run the machine-independent
native kernels on them; the grid computes the four measures in one native
pass; with capability fields (``fields=[..., "torque", "push", "pull",
"trans_stiffness", "rot_stiffness"]``) the grid is one pass of the general
kernel that computes them beside the measures, and ``capability_grid``
runs that pass. All over the same poses (the default workspace, 123,039
poses), the contenders interleaved, best and median of the repeats::

    PYTHONPATH=python nice python benches/capability.py [repeats]
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np

import casing
from casing.capability_mechanism import oscillator_mechanism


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
        "grid + capability fields": [],
        "capability_grid": [],
        "grid (general kernel)": [],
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

    asked = [*casing.FIELDS, "torque", "push", "pull", "trans_stiffness", "rot_stiffness"]

    def with_fields() -> None:
        casing.manipulability_grid(geo, fields=asked, **axes)

    def cap_grid() -> None:
        casing.capability_grid(geo, **axes)

    mech = oscillator_mechanism(geo)

    def general() -> None:
        casing.manipulability_grid(mech, **axes)

    calls = dict(zip(runs, (grid, jac, torque, both, with_fields, cap_grid, general), strict=True))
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
