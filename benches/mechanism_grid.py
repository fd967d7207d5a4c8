"""Grid throughput of the general model beside the oscillator's own kernel.

Poses per second of ``casing.manipulability_grid`` for: the oscillator's
``Geometry`` (its own kernel), the same oscillator as a ``Mechanism``
(the general kernel, casing-line task), a Stewart–Gough hexapod and a
3-RPS (Newton per pose), each about ``--poses`` poses (the workloads of
``workloads.py``), interleaved over ``--repeats`` rounds; best and median
per contender.

    nice python benches/mechanism_grid.py --poses 200000 --repeats 5
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from workloads import hexapod, hexapod_axes, oscillator_axes, tripod, tripod_axes

import casing
from casing.capability_mechanism import oscillator_mechanism


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=200_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args()
    n4 = round(args.poses ** (1 / 4))
    n6 = round(args.poses ** (1 / 6))
    n3 = round(args.poses ** (1 / 3))
    geo = casing.Geometry.default()
    osc_axes = oscillator_axes(n4)
    hex_axes, tri_axes = hexapod_axes(n6), tripod_axes(n3)
    contenders = {
        "oscillator (Geometry, own kernel)": (geo, osc_axes),
        "oscillator (Mechanism, general kernel)": (oscillator_mechanism(geo), osc_axes),
        "Stewart-Gough hexapod": (hexapod(), hex_axes),
        "3-RPS": (tripod(), tri_axes),
    }
    rates: dict[str, list[float]] = {k: [] for k in contenders}
    for _ in range(args.repeats):
        for name, (machine, axes) in contenders.items():
            poses = int(np.prod([len(a) for a in axes.values()]))
            t0 = time.perf_counter()
            casing.manipulability_grid(machine, threads=args.threads, **axes)
            rates[name].append(poses / (time.perf_counter() - t0))
    print(f"ISA {casing.ISA}, {args.repeats} interleaved rounds; poses per second")
    for name, r in rates.items():
        print(f"  {name:40s} best {max(r):12.4g}  median {statistics.median(r):12.4g}")


if __name__ == "__main__":
    main()
