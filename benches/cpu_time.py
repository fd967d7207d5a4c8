"""CPU time per pose of one grid, for A/B comparisons of two builds.

Wall-clock rates on a shared virtual machine swing by 2x with the
neighbours' load; the process's CPU time (all its threads) swings far less,
so two builds are compared by CPU time, one thread, alternating processes::

    for i in $(seq 8); do
        PYTHONPATH=/path/to/before/python python benches/cpu_time.py
        python benches/cpu_time.py
    done

Each run prints the best of ``--repeat`` grids, in nanoseconds of CPU per
pose, for a 10^6-pose grid of the four measures (or ``--every`` field),
written into the arrays of a first grid (``out=``, so that page faults do
not count) unless ``--fresh``. ``CASING_ISA`` picks the instruction set.
With ``--sweep``, the workload is instead a design sweep
(``casing.design_sweep`` of 8 designs of four parameters over a
9 × 21 × 21 × 25-pose workspace), in nanoseconds of CPU per pose
evaluation. Release profiles are compared this way (BENCHMARKS.md), one
variant's package per ``PYTHONPATH``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import casing

FOUR = ["trans.volume", "trans.isotropy", "rot.volume", "rot.isotropy"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--every", action="store_true", help="every field, not the four measures")
    parser.add_argument("--fresh", action="store_true", help="fresh arrays, not out=")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=6)
    parser.add_argument("--sweep", action="store_true", help="a design sweep, not one grid")
    args = parser.parse_args()
    geo = casing.Geometry.default()
    deg = np.pi / 180
    if args.sweep:
        sweep(geo, args.threads, args.repeat)
        return
    axes = {
        "z": np.linspace(0.6, 1.0, 10),
        "roll": np.linspace(-10, 10, 20) * deg,
        "pitch": np.linspace(-10, 10, 50) * deg,
        "yaw": np.linspace(-15, 15, 100) * deg,
    }
    fields = None if args.every else FOUR
    first = casing.manipulability_grid(geo, **axes, fields=fields, threads=args.threads)
    n = first.trans.isotropy.size if first.trans.isotropy is not None else 0
    best = float("inf")
    for _ in range(args.repeat):
        t0 = time.process_time()
        if args.fresh:
            casing.manipulability_grid(geo, **axes, fields=fields, threads=args.threads)
        else:
            casing.manipulability_grid(geo, **axes, threads=args.threads, out=first)
        best = min(best, time.process_time() - t0)
    print(f"{best / n * 1e9:.1f} ns CPU per pose ({casing.ISA}, {n:,} poses)")


def sweep(geo: casing.Geometry, threads: int, repeat: int) -> None:
    """The best CPU time per pose evaluation of a design sweep (module docs)."""
    from casing.design import Family, design_sweep

    deg = np.pi / 180
    axes = {
        "z": np.linspace(0.6, 1.0, 9),
        "roll": np.linspace(-10, 10, 21) * deg,
        "pitch": np.linspace(-10, 10, 21) * deg,
        "yaw": np.linspace(-15, 15, 25) * deg,
    }
    family = Family(geo, ["E.x", "E.z", "b23.y", "l23.stroke.max"])
    lo = np.array([1.35, 0.2, 1.0, 1.1])
    hi = np.array([1.65, 0.4, 1.2, 1.2])
    values = lo + (hi - lo) * np.random.default_rng(0).random((8, 4))
    design_sweep(family, values[:1], **axes, threads=threads)  # warm up
    n = len(values) * int(np.prod([len(a) for a in axes.values()]))
    best = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        design_sweep(family, values, **axes, threads=threads)
        best = min(best, time.process_time() - t0)
    print(f"{best / n * 1e9:.1f} ns CPU per pose evaluation (design sweep, {n:,} evaluations)")


if __name__ == "__main__":
    main()
