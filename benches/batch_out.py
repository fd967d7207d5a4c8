"""The batch functions with new arrays against ``out=`` (a previous result's
arrays, reused), interleaved, on the installed casing.

    python benches/batch_out.py [--poses 200000] [--repeat 7] [--threads 2]

For each of ``inverse_kinematics``, ``manipulability``, ``jacobians``,
``forward_kinematics`` (of the poses' lengths) and ``best_l5`` (of a tenth
of the poses)
(the default geometry, which has an l5, so ``jacobians`` also gives the
l5 Jacobians), prints the best and the median time per pose of each way and
their ratio, the two ways run in turn in every repeat so that the machine's
noise falls on both.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

import casing


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--poses", type=int, default=200_000)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args()
    geo = casing.Geometry.default()
    rng = np.random.default_rng(0)
    n = args.poses
    poses = np.column_stack(
        [
            rng.uniform(0.2, 0.5, n),
            rng.uniform(-0.1, 0.1, n),
            rng.uniform(-0.1, 0.1, n),
            rng.uniform(-0.3, 0.3, n),
        ]
    )
    t = args.threads
    ik_out = casing.inverse_kinematics(geo, poses, threads=t)
    m_out = casing.manipulability(geo, poses, threads=t)
    j_out = casing.jacobians(geo, poses, threads=t)
    fk_out = casing.forward_kinematics(geo, ik_out, threads=t)
    tenth = poses[: n // 10]
    best_out = casing.best_l5(geo, tenth, threads=t)
    calls: list[tuple[str, Callable[[], object], Callable[[], object]]] = [
        (
            "inverse_kinematics",
            lambda: casing.inverse_kinematics(geo, poses, threads=t),
            lambda: casing.inverse_kinematics(geo, poses, threads=t, out=ik_out),
        ),
        (
            "manipulability",
            lambda: casing.manipulability(geo, poses, threads=t),
            lambda: casing.manipulability(geo, poses, threads=t, out=m_out),
        ),
        (
            "jacobians",
            lambda: casing.jacobians(geo, poses, threads=t),
            lambda: casing.jacobians(geo, poses, threads=t, out=j_out),
        ),
        (
            "forward_kinematics",
            lambda: casing.forward_kinematics(geo, ik_out, threads=t),
            lambda: casing.forward_kinematics(geo, ik_out, threads=t, out=fk_out),
        ),
        (
            "best_l5",
            lambda: casing.best_l5(geo, tenth, threads=t),
            lambda: casing.best_l5(geo, tenth, threads=t, out=best_out),
        ),
    ]
    print(f"{n} poses, threads {t or 'all'}, best / median of {args.repeat} (ns per pose)")
    for name, fresh, reused in calls:
        count = len(tenth) if name == "best_l5" else n
        times: dict[str, list[float]] = {"new arrays": [], "out=": []}
        for _ in range(args.repeat):
            for label, f in (("new arrays", fresh), ("out=", reused)):
                t0 = time.perf_counter()
                f()
                times[label].append((time.perf_counter() - t0) / count * 1e9)
        best = {k: min(v) for k, v in times.items()}
        median = {k: float(np.median(v)) for k, v in times.items()}
        print(
            f"{name:20s} new {best['new arrays']:7.1f} / {median['new arrays']:7.1f}   "
            f"out= {best['out=']:7.1f} / {median['out=']:7.1f}   "
            f"new/out= {best['new arrays'] / best['out=']:.2f} (best) "
            f"{median['new arrays'] / median['out=']:.2f} (median)"
        )


if __name__ == "__main__":
    main()
