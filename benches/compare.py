"""Poses per second: casing against the NumPy reference and a per-pose loop.

Run from the repository root after installing the package::

    python benches/compare.py            # 10^6-pose grid, and 10^6 arm samples
    python benches/compare.py --quick    # smaller problems, for a smoke test

It times, in one run and on the same machine, ``casing.manipulability_grid``
(the Rust core), the vectorised NumPy implementation in
``tests/reference/oscillator.py`` and a plain Python loop calling that
reference one pose at a time, checks that they agree, and prints the rates
and the ratios (first the grid of the four measures against a Numba kernel
of the same pipeline, ``benches/numba_grid.py``, when Numba is installed,
with casing's grid also timed with every field and into reused arrays,
``out=``;
``CASING_ISA`` picks casing's instruction set); then forward kinematics
(``casing.forward_kinematics`` of 10⁶ poses against the reference's
vectorised NumPy Newton, the contenders interleaved, best and median);
then the parallel-drive arm's inverse dynamics (``benches/compare_arm.py``).
Best of ``--repeat`` runs for each.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import casing

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))
from reference import oscillator as ref  # noqa: E402

DEG = np.pi / 180


def best_of(repeat: int, fn: Callable[[], Any]) -> tuple[float, Any]:
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def grid_axes(shape: tuple[int, int, int, int]) -> dict[str, np.ndarray]:
    nz, nr, npitch, ny = shape
    return {
        "z": np.linspace(0.6, 1.0, nz),
        "roll": np.linspace(-10, 10, nr) * DEG,
        "pitch": np.linspace(-10, 10, npitch) * DEG,
        "yaw": np.linspace(-15, 15, ny) * DEG,
    }


def reference_grid(geo: casing.Geometry, axes: dict[str, np.ndarray]) -> dict[str, Any]:
    return ref.manipulability_grid(
        geo.base, geo.platform, geo.stroke, geo.max_rate, **axes, normalize_over="reachable"
    )


def per_pose_loop(geo: casing.Geometry, poses: np.ndarray) -> list[Any]:
    """What a user would write without casing: one pose at a time."""
    return [
        ref.manipulability(geo.base, geo.platform, geo.stroke, geo.max_rate, p[None, :])
        for p in poses
    ]


def oscillator(args: argparse.Namespace) -> None:
    geo = casing.Geometry.default()
    shape = (4, 10, 25, 50) if args.quick else (10, 20, 50, 100)
    axes = grid_axes(shape)
    n = int(np.prod(shape))
    threads = args.threads
    label = f"{threads} thread(s)" if threads else f"all {os.cpu_count()} cores"
    print(f"casing oscillator grid: {n:,} poses {shape}, every field, {label}")

    t_casing, g = best_of(
        args.repeat, lambda: casing.manipulability_grid(geo, **axes, threads=threads)
    )
    t_numpy, want = best_of(max(1, args.repeat // 2), lambda: reference_grid(geo, axes))
    # agreement (the test suite checks this properly; here a sanity check)
    err = np.nanmax(np.abs(g.trans.index - want["trans"]["index"]))
    assert err < 1e-6, err

    loop_n = 200 if args.quick else 2000
    poses = ref.grid_poses(**axes).reshape(-1, 4)[:: max(1, n // loop_n)][:loop_n]
    t_loop, _ = best_of(1, lambda: per_pose_loop(geo, poses))

    rate_c, rate_n, rate_l = n / t_casing, n / t_numpy, len(poses) / t_loop
    rows = [
        ("casing.manipulability_grid", rate_c, 1.0),
        ("NumPy reference, vectorised", rate_n, rate_c / rate_n),
        ("NumPy reference, per-pose loop", rate_l, rate_c / rate_l),
    ]
    print(f"  {'':32s} {'poses/s':>14s} {'casing is':>12s}")
    for name, rate, ratio in rows:
        print(f"  {name:32s} {rate:14,.0f} {ratio:10.1f}x")
    print(f"  (max |ΔM_T| against the reference: {err:.1e})")
    for fields in (["trans.index", "rot.index"], ["singular"]):
        t, _ = best_of(
            args.repeat,
            lambda f=fields: casing.manipulability_grid(geo, **axes, threads=threads, fields=f),
        )
        size = casing.grid_bytes_per_pose(fields)
        print(f"  casing with fields={fields} ({size} B/pose): {n / t:,.0f} poses/s")


def forward(args: argparse.Namespace) -> None:
    """Forward kinematics of poses spread over the default workspace, from the
    neutral pose, l5 at mid-stroke: casing against the NumPy Newton of
    tests/reference, interleaved run by run; best and median of each."""
    geo = casing.Geometry.default()
    n = 100_000 if args.quick else 1_000_000
    rng = np.random.default_rng(0)
    poses = np.column_stack(
        [
            rng.uniform(0.6, 1.0, n),
            rng.uniform(-10 * DEG, 10 * DEG, (n, 2)),
            rng.uniform(-15 * DEG, 15 * DEG, n),
        ]
    )
    lengths = casing.inverse_kinematics(geo, poses)
    bases = np.broadcast_to(geo.base, (n, 4, 3))
    n_ref = n // 10  # the NumPy Newton on a tenth, to keep the run short
    threads = args.threads
    label = f"{threads} thread(s)" if threads else f"all {os.cpu_count()} cores"
    print(f"casing forward kinematics: {n:,} poses of the default workspace, {label}")
    times: dict[str, list[float]] = {"casing": [], "numpy": []}
    got = want = None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        got = casing.forward_kinematics(geo, lengths, threads=threads)
        times["casing"].append((time.perf_counter() - t0) / n)
        t0 = time.perf_counter()
        want = ref.forward_kinematics(
            bases[:n_ref], geo.platform, lengths[:n_ref], np.array(casing.NEUTRAL_POSE)
        )
        times["numpy"].append((time.perf_counter() - t0) / n_ref)
    assert got is not None and want is not None
    assert got.converged.all() and want[1].all()
    err = max(np.abs(got.poses - poses).max(), np.abs(got.poses[:n_ref] - want[0]).max())
    assert err < 1e-12, err
    best = {k: 1 / min(v) for k, v in times.items()}
    median = {k: 1 / float(np.median(v)) for k, v in times.items()}
    print(f"  {'':32s} {'best poses/s':>14s} {'median':>14s} {'casing is':>12s}")
    for key, name in (
        ("casing", "casing.forward_kinematics"),
        ("numpy", "NumPy Newton, vectorised"),
    ):
        ratio = best["casing"] / best[key]
        print(f"  {name:32s} {best[key]:14,.0f} {median[key]:14,.0f} {ratio:10.1f}x")
    ratios = [b / a for a, b in zip(times["casing"], times["numpy"], strict=True)]
    print(
        f"  (ratio run by run: best {max(ratios):.0f}x, median {np.median(ratios):.0f}x; "
        f"mean Newton steps {got.iterations.mean():.2f}; max |pose error| {err:.1e})"
    )


FOUR = ["trans.volume", "trans.isotropy", "rot.volume", "rot.isotropy"]


def kernel(args: argparse.Namespace) -> None:
    """The grid with the four measures: casing against a Numba kernel of the
    same pipeline (benches/numba_grid.py), interleaved run by run; best and
    median of each. Skipped, with a note, when Numba is not installed."""
    try:
        from numba_grid import grid_measures
    except ImportError:
        print("four measures against Numba: skipped (numba is not installed)")
        return
    geo = casing.Geometry.default()
    shape = (4, 10, 25, 50) if args.quick else (10, 20, 50, 100)
    axes = grid_axes(shape)
    n = int(np.prod(shape))
    arrays = (np.asarray(geo.base), np.asarray(geo.platform), np.asarray(geo.max_rate))
    isa = os.environ.get("CASING_ISA", "detected")
    print(f"casing grid, fields={FOUR}: {n:,} poses, CASING_ISA={isa}, threads={args.threads}")
    grid_measures(*arrays, *(a[:2] for a in axes.values()))  # compile first
    grid_measures(*arrays, *(a[:2] for a in axes.values()), True)
    times: dict[str, list[float]] = {
        k: [] for k in ("casing", "four_out", "every", "every_out", "numba", "numba_casing")
    }
    # Buffers for out=: a previous grid of each kind, whose arrays are reused.
    four_out = casing.manipulability_grid(geo, **axes, threads=args.threads, fields=FOUR)
    every_out = casing.manipulability_grid(geo, **axes, threads=args.threads)
    g = got = None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        g = casing.manipulability_grid(geo, **axes, threads=args.threads, fields=FOUR)
        times["casing"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        casing.manipulability_grid(geo, **axes, threads=args.threads, out=four_out)
        times["four_out"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        casing.manipulability_grid(geo, **axes, threads=args.threads)
        times["every"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        casing.manipulability_grid(geo, **axes, threads=args.threads, out=every_out)
        times["every_out"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        got = grid_measures(*arrays, *axes.values())
        times["numba"].append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        got_casing = grid_measures(*arrays, *axes.values(), True)
        times["numba_casing"].append(time.perf_counter() - t0)
        assert np.nanmax(np.abs(got_casing - got) / np.abs(got)) < 1e-12
    assert g is not None and got is not None
    assert np.array_equal(four_out.trans.isotropy, g.trans.isotropy, equal_nan=True)
    err = np.nanmax(np.abs(got[:, 1] - g.trans.isotropy.ravel()))
    assert err < 1e-9, err
    print(f"  {'':32s} {'best poses/s':>14s} {'median':>14s} {'casing is':>12s}")
    for key, name in (
        ("casing", "casing, four measures"),
        ("four_out", "casing, four measures, out="),
        ("every", "casing, every field"),
        ("every_out", "casing, every field, out="),
        ("numba", "Numba kernel, four measures"),
        ("numba_casing", "Numba, casing's Jacobi form"),
    ):
        best, median = n / min(times[key]), n / float(np.median(times[key]))
        ratio = min(times[key]) / min(times["casing"])
        print(f"  {name:32s} {best:14,.0f} {median:14,.0f} {ratio:10.1f}x")
    for key in ("numba", "numba_casing"):
        ratios = [b / a for a, b in zip(times["casing"], times[key], strict=True)]
        print(
            f"  ({key} / casing run by run: best {max(ratios):.1f}x, "
            f"median {np.median(ratios):.1f}x)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="smaller problems")
    parser.add_argument("--threads", type=int, default=None, help="worker threads for casing")
    parser.add_argument("--repeat", type=int, default=5, help="runs per measurement (best of)")
    parser.add_argument(
        "--only-kernel", action="store_true", help="only the four-measure grid against Numba"
    )
    args = parser.parse_args()
    print(
        f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}, NumPy {np.__version__}, casing {casing.__version__}"
    )
    kernel(args)
    if args.only_kernel:
        return
    oscillator(args)
    forward(args)
    import compare_arm

    compare_arm.run(
        argparse.Namespace(
            samples=100_000 if args.quick else 1_000_000, threads=args.threads, repeat=args.repeat
        )
    )


if __name__ == "__main__":
    main()
