"""Grid throughput of the general model beside the oscillator's own kernel.

Poses per second of ``casing.manipulability_grid`` for: the oscillator's
``Geometry`` (its own kernel), the same oscillator as a ``Mechanism``
(the general kernel, casing-line task), a Stewart–Gough hexapod and a
3-RPS (Newton per pose), each about ``--poses`` poses, interleaved over
``--repeats`` rounds; best and median per contender.

    nice python benches/mechanism_grid.py --poses 200000 --repeats 5
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import casing
from casing.mechanism import Guide


def oscillator_mechanism(geo: casing.Geometry) -> casing.Mechanism:
    j = geo.l5
    assert j is not None
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    return casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=200_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args()
    n4 = round(args.poses ** (1 / 4))
    n6 = round(args.poses ** (1 / 6))
    n3 = round(args.poses ** (1 / 3))
    deg = np.pi / 180
    geo = casing.Geometry.default()
    osc_axes = {
        "z": np.linspace(0.6, 1.0, n4),
        "roll": np.linspace(-10, 10, n4) * deg,
        "pitch": np.linspace(-10, 10, n4) * deg,
        "yaw": np.linspace(-15, 15, n4) * deg,
    }
    hexapod = casing.machines.stewart_radial(
        1.0, 0.6, 20 * deg, 15 * deg, stroke=(0.8, 1.6), max_rate=0.15
    )
    hex_axes = {
        "x": np.linspace(-0.1, 0.1, n6),
        "y": np.linspace(-0.1, 0.1, n6),
        "z": np.linspace(1.0, 1.4, n6),
        "roll": np.linspace(-5, 5, n6) * deg,
        "pitch": np.linspace(-5, 5, n6) * deg,
        "yaw": np.linspace(-10, 10, n6) * deg,
    }
    tripod = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    tri_axes = {
        "z": np.linspace(0.6, 1.0, n3),
        "roll": np.linspace(-15, 15, n3) * deg,
        "pitch": np.linspace(-15, 15, n3) * deg,
    }
    contenders = {
        "oscillator (Geometry, own kernel)": (geo, osc_axes),
        "oscillator (Mechanism, general kernel)": (oscillator_mechanism(geo), osc_axes),
        "Stewart-Gough hexapod": (hexapod, hex_axes),
        "3-RPS": (tripod, tri_axes),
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
