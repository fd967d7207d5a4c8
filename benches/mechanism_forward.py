"""Forward kinematics of every machine, poses per second: the oscillator's
native solver (a ``Geometry``) beside ``casing.forward_kinematics`` of a
``Mechanism`` (the general native solver, casing/mechanism/forward.py)
for the oscillator as a mechanism, a Stewart–Gough hexapod and a 3-RPS,
each beside the former damped Newton in Python over the native batch
(``former.py``); random poses near each machine's neutral pose, started
from it, interleaved; best and median.

    nice python benches/mechanism_forward.py --poses 20000 --repeats 5 --threads 2
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
from former import former

import casing
from casing.mechanism import Guide


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    n = args.poses
    geo = casing.Geometry.default()
    j = geo.l5
    assert j is not None
    guide = Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))
    osc = casing.Mechanism(
        "casing-oscillator", geo.base, geo.platform, geo.stroke, geo.max_rate, guides=[guide]
    )
    hexapod = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
    tripod = casing.machines.rps3(0.6, 0.35, stroke=(0.4, 1.4), max_rate=0.1)
    rng = np.random.default_rng(1)
    poses = {
        "stewart": np.c_[
            rng.uniform(-0.1, 0.1, (n, 2)), rng.uniform(1.0, 1.4, n), rng.uniform(-0.2, 0.2, (n, 3))
        ],
        "rps3": np.c_[rng.uniform(0.7, 1.1, n), rng.uniform(-0.2, 0.2, (n, 2))],
        "casing-oscillator": np.c_[rng.uniform(0.7, 0.9, n), rng.uniform(-0.2, 0.2, (n, 3))],
    }
    lengths = {m.kind: casing.inverse_kinematics(m, poses[m.kind]) for m in (hexapod, tripod, osc)}
    t = args.threads
    python_solver = former("python/casing/mechanism/forward.py").forward_kinematics

    def old(m: casing.Mechanism) -> Callable[[], casing.ForwardKinematics]:
        return lambda: casing.ForwardKinematics(**python_solver(m, lengths[m.kind], threads=t))

    contenders: dict[str, Callable[[], casing.ForwardKinematics]] = {
        "oscillator, Geometry (native solver)": lambda: casing.forward_kinematics(
            geo, lengths["casing-oscillator"], threads=t
        ),
        "oscillator as a Mechanism": lambda: casing.forward_kinematics(
            osc, lengths["casing-oscillator"], threads=t
        ),
        "Stewart-Gough hexapod": lambda: casing.forward_kinematics(
            hexapod, lengths["stewart"], threads=t
        ),
        "3-RPS": lambda: casing.forward_kinematics(tripod, lengths["rps3"], threads=t),
        "oscillator as a Mechanism, former Python": old(osc),
        "Stewart-Gough hexapod, former Python": old(hexapod),
        "3-RPS, former Python": old(tripod),
    }
    times: dict[str, list[float]] = {k: [] for k in contenders}
    for _ in range(args.repeats):
        for name, fn in contenders.items():
            t0 = time.perf_counter()
            result = fn()
            times[name].append(time.perf_counter() - t0)
            assert result.converged.all(), name
    print(f"ISA {casing.ISA}, {n} poses, {args.repeats} interleaved rounds; poses per second")
    for name, v in times.items():
        best, median = n / min(v), n / statistics.median(v)
        print(f"  {name:40s} best {best:10.4g}  median {median:10.4g}")


if __name__ == "__main__":
    main()
