"""Design studies: pose evaluations per second of a design sweep against the
single grid, and the wall time of an optimisation.

Run from the repository root after installing the package::

    python benches/design.py            # 16 designs x 10^6 poses; 4-parameter optimisation
    python benches/design.py --quick    # smaller problems, for a smoke test

The sweep (``casing.design_sweep``: every design's reductions, streamed)
and the grid it is compared with (``casing.manipulability_grid`` of the
base design, with the fields the reductions read: reachable, singular and
per part the singular values, volume and isotropy) are interleaved
``--repeat`` times; best and median rates are printed with their ratio.
Then ``casing.optimize_geometry`` of four parameters over a workspace of
about 10^5 poses (population 60, 50 generations) is timed once.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

import numpy as np

import casing
from casing.design import Family, design_sweep, optimize_geometry

DEG = np.pi / 180
FIELDS = [
    "reachable",
    "singular",
    *(f"{p}.{f}" for p in ("trans", "rot") for f in ("singular_values", "volume", "isotropy")),
]


def axes(nz: int, nr: int, np_: int, ny: int) -> dict[str, np.ndarray]:
    return {
        "z": np.linspace(0.6, 1.0, nz),
        "roll": np.linspace(-10, 10, nr) * DEG,
        "pitch": np.linspace(-10, 10, np_) * DEG,
        "yaw": np.linspace(-15, 15, ny) * DEG,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    geo = casing.Geometry.default()
    grid_axes = axes(9, 21, 21, 25) if args.quick else axes(9, 41, 41, 67)
    poses = int(np.prod([len(a) for a in grid_axes.values()]))
    designs = 4 if args.quick else 16
    family = Family(geo, ["E.x", "E.z", "b23.y", "l23.stroke.max"])
    rng = np.random.default_rng(0)
    lo = np.array([1.35, 0.2, 1.0, 1.1])
    hi = np.array([1.65, 0.4, 1.2, 1.2])
    values = lo + (hi - lo) * rng.random((designs, 4))
    print(f"cores: {os.cpu_count()}, grid: {poses} poses, sweep: {designs} designs")
    design_sweep(family, values[:1], **grid_axes)  # warm up the pools
    sweep_rates, grid_rates = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        casing.manipulability_grid(geo, fields=FIELDS, **grid_axes)
        grid_rates.append(poses / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        design_sweep(family, values, **grid_axes)
        sweep_rates.append(designs * poses / (time.perf_counter() - t0))
    for name, r in (("grid (5 fields)", grid_rates), ("design sweep", sweep_rates)):
        print(
            f"{name:16s} best {max(r) / 1e6:6.2f} M/s  median {statistics.median(r) / 1e6:6.2f} M/s"
        )
    print(
        f"sweep / grid: best {max(sweep_rates) / max(grid_rates):.2f}, "
        f"median {statistics.median(sweep_rates) / statistics.median(grid_rates):.2f}"
    )
    opt_axes = axes(5, 11, 11, 33) if args.quick else axes(10, 21, 21, 23)
    opt_poses = int(np.prod([len(a) for a in opt_axes.values()]))
    generations = 5 if args.quick else 50
    t0 = time.perf_counter()
    best = optimize_geometry(
        family,
        list(zip(lo, hi, strict=True)),
        objective="rot.gci",
        constraints={"reachable_fraction": 0.5},
        seed=1,
        popsize=15,  # x 4 parameters = 60 designs per generation
        maxiter=generations,
        **opt_axes,
    )
    seconds = time.perf_counter() - t0
    print(
        f"optimisation: 4 parameters, {opt_poses} poses, population 60, {generations} "
        f"generations: {seconds:.1f} s, {best.evaluations} designs "
        f"({best.evaluations * opt_poses / seconds / 1e6:.2f} M pose evaluations/s); "
        f"best rot.gci {best.objective:.4f} at {np.round(best.values, 4).tolist()}"
    )


if __name__ == "__main__":
    main()
