"""Wall and CPU time of the default ``casing report``, as a new user runs it.

Each run is a fresh process (``python -m casing report --out TMP -q``), so
imports count as they do for a user; its CPU time (user + system, all its
threads) is read from ``resource.getrusage(RUSAGE_CHILDREN)``. With
``--without-dask`` every other run hides Dask (``sys.modules["dask"] =
None``, as if it were not installed, which is the case after ``pip install
".[report]"``): xarray imports ``dask.array`` and ``distributed`` whenever
Dask is installed. The two kinds alternate, so the machine's load falls on
both alike. Prints best and median of each::

    PYTHONPATH=python python benches/report_time.py --runs 7 --without-dask
    PYTHONPATH=python python benches/report_time.py --phases   # CPU per phase, in-process
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HIDE_DASK = "import sys; sys.modules['dask'] = None; import runpy; "
RUN = "runpy.run_module('casing', run_name='__main__')"


def one(out: Path, hide_dask: bool, extra: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of one ``casing report`` process."""
    code = (HIDE_DASK if hide_dask else "import runpy; ") + RUN
    argv = [sys.executable, "-c", code, "report", "--out", str(out), "-q", *extra]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, env=os.environ.copy())
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def phases() -> None:
    """CPU and wall time of each phase of ``write_report``, in this process."""
    t_start = time.process_time()
    import casing.report as report
    import casing.report.maps as maps

    totals: dict[str, list[float]] = {}

    def timed(module: object, name: str) -> None:
        fn = getattr(module, name)

        def wrapper(*args: object, **kwargs: object) -> object:
            c, w = time.process_time(), time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                acc = totals.setdefault(name, [0.0, 0.0])
                acc[0] += time.process_time() - c
                acc[1] += time.perf_counter() - w

        setattr(module, name, wrapper)

    for name in ("manipulability_grid", "plot_ellipsoids", "report_dataset", "write_netcdf"):
        timed(report, name)
    for name in ("write_report_html", "plot_maps"):
        timed(report, name)
    for name in ("plot_map", "plot_stroke_limits"):
        timed(maps, name)
    t_imported = time.process_time()
    with tempfile.TemporaryDirectory() as tmp:
        report.write_report(Path(tmp) / "r")
    total = time.process_time() - t_start
    for name, (cpu, wall) in totals.items():
        print(f"{name:22s} {cpu:6.2f} s CPU {wall:6.2f} s wall (imports inside included)")
    print(f"{'import casing.report':22s} {t_imported - t_start:6.2f} s CPU")
    print(f"{'total':22s} {total:6.2f} s CPU")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--runs", type=int, default=5, help="runs of each kind")
    parser.add_argument("--without-dask", action="store_true", help="alternate with Dask hidden")
    parser.add_argument("--phases", action="store_true", help="CPU per phase, one run in-process")
    parser.add_argument("extra", nargs="*", help="more flags of casing report (after --)")
    args = parser.parse_args()
    if args.phases:
        phases()
        return
    kinds = [False, True] if args.without_dask else [False]
    results: dict[bool, list[tuple[float, float]]] = {k: [] for k in kinds}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.runs):
            for hide in kinds:
                results[hide].append(one(Path(tmp) / f"r{i}{hide}", hide, args.extra))
    for hide, rows in results.items():
        walls, cpus = [r[0] for r in rows], [r[1] for r in rows]
        label = "Dask hidden" if hide else "as installed"
        print(
            f"{label:12s} wall best {min(walls):5.2f} s median {statistics.median(walls):5.2f} s; "
            f"CPU best {min(cpus):5.2f} s median {statistics.median(cpus):5.2f} s "
            f"({len(rows)} runs)"
        )


if __name__ == "__main__":
    main()
