"""A large grid study on a dask.distributed LocalCluster, against one process.

Run from the repository root after installing the package with its dask
extra::

    python benches/dask_study.py                       # 10^9 poses (100 x 100 x 100 x 1000)
    python benches/dask_study.py --poses 1e8           # a smaller study
    python benches/dask_study.py --quick               # a smoke test (10^6 poses)

The study is the reductions of ``casing.dask.summary`` (reachable fraction,
GCI and worst isotropy of both parts) over a grid whose per-pose arrays
would not fit in memory: the lazy grid of ``casing.dask.manipulability_grid``
(fields ``reachable``, ``trans.isotropy``, ``rot.isotropy``) is computed
block by block on the cluster's workers and only partial sums travel.
``--zarr DIR`` also writes ``trans.index`` and ``rot.index`` (the normalised
fields: a second pass of the kernel) to a Zarr store in DIR.

The single-process reference computes the same reductions of an in-memory
``casing.manipulability_grid`` (every core, ``threads=None``) over a slab of
the same grid small enough to fit (``--reference-poses``), interleaved with
cluster runs of the same slab and with the in-memory grid alone (no
reductions: the kernel's own rate), best and median of ``--repeat``. The
efficiency is the cluster's pose rate over the in-process ones on the same
cores. Peak memory: the resident set of this process and of every worker
process, summed, sampled every 0.1 s; and each process's own peak.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import psutil

import casing
import casing.dask as cd

DEG = np.pi / 180
FIELDS = ["reachable", "trans.isotropy", "rot.isotropy"]


def axes_for(poses: float) -> dict[str, np.ndarray]:
    """A grid of about ``poses`` poses over the default workspace: yaw 10x
    longer than the other axes."""
    n = max(1, round((poses / 10) ** 0.25))
    ny = max(1, round(poses / n**3))
    return {
        "z": np.linspace(0.6, 1.0, n),
        "roll": np.linspace(-10, 10, n) * DEG,
        "pitch": np.linspace(-10, 10, n) * DEG,
        "yaw": np.linspace(-15, 15, ny) * DEG,
    }


def poses_of(axes: dict[str, np.ndarray]) -> int:
    return int(np.prod([len(a) for a in axes.values()]))


class PeakRss:
    """Samples the summed RSS of this process and its descendants."""

    def __init__(self, period: float = 0.1) -> None:
        self.period, self.peak, self._stop = period, 0, threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        me = psutil.Process()
        while not self._stop.is_set():
            total = 0
            for p in [me, *me.children(recursive=True)]:
                try:
                    total += p.memory_info().rss
                except psutil.Error:
                    pass
            self.peak = max(self.peak, total)
            self._stop.wait(self.period)

    def __enter__(self) -> PeakRss:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def in_process(geo: casing.Geometry, axes: dict[str, np.ndarray]) -> dict[str, Any]:
    """The study's reductions of the in-memory grid (all cores)."""
    grid = casing.manipulability_grid(geo, **axes, fields=FIELDS)
    return cd.summary(grid.to_xarray())


def kernel_only(geo: casing.Geometry, axes: dict[str, np.ndarray]) -> None:
    """The in-memory grid alone (all cores), without the reductions."""
    casing.manipulability_grid(geo, **axes, fields=FIELDS)


def on_cluster(geo: casing.Geometry, axes: dict[str, np.ndarray], threads: int) -> dict[str, Any]:
    ds = cd.manipulability_grid(geo, **axes, fields=FIELDS, threads=threads)
    return cd.summary(ds)


def timed(fn: Any, *args: Any) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn(*args)
    return time.perf_counter() - t0, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--poses", type=float, default=1e9, help="poses of the study (default 1e9)")
    ap.add_argument("--reference-poses", type=float, default=2e7)
    ap.add_argument("--workers", type=int, default=2, help="Dask worker processes")
    ap.add_argument("--threads-per-worker", type=int, default=1)
    ap.add_argument(
        "--threads",
        type=int,
        default=None,
        help="native threads per block (default: cores / (workers x threads per worker))",
    )
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--zarr", type=Path, default=None, help="also write the index fields here")
    ap.add_argument("--quick", action="store_true")
    a = ap.parse_args()
    if a.quick:
        a.poses, a.reference_poses, a.repeat = 1e6, 2e5, 1
    from distributed import Client, LocalCluster

    cores = os.cpu_count() or 1
    threads = a.threads or max(1, cores // (a.workers * a.threads_per_worker))
    geo = casing.Geometry.default()
    study, ref = axes_for(a.poses), axes_for(a.reference_poses)
    n, n_ref = poses_of(study), poses_of(ref)
    in_memory = n * casing.grid_bytes_per_pose(FIELDS)
    print(f"machine: {platform.machine()}, {cores} cores; casing {casing.__version__}")
    print(
        f"cluster: {a.workers} worker processes x {a.threads_per_worker} thread(s), "
        f"native threads per block {threads}; block {cd.BLOCK_POSES} poses"
    )
    print(
        f"study: {' x '.join(str(len(v)) for v in study.values())} = {n:.3e} poses "
        f"(in memory: {in_memory / 1e9:.1f} GB for {FIELDS})"
    )
    with (
        LocalCluster(
            n_workers=a.workers,
            threads_per_worker=a.threads_per_worker,
            processes=True,
            dashboard_address="127.0.0.1:0",
        ) as cluster,
        Client(cluster) as client,
    ):
        # Warm up the workers (imports, pools), then interleave the contenders
        # on the reference slab.
        on_cluster(geo, axes_for(1e5), threads)
        local_t, cluster_t, kernel_t = [], [], []
        for _ in range(a.repeat):
            t, _ = timed(kernel_only, geo, ref)
            kernel_t.append(t)
            t, want = timed(in_process, geo, ref)
            local_t.append(t)
            t, got = timed(on_cluster, geo, ref, threads)
            cluster_t.append(t)
            assert got["reachable_fraction"] == want["reachable_fraction"]
            for p in ("trans", "rot"):
                assert got[p]["worst_isotropy"] == want[p]["worst_isotropy"]
                assert abs(got[p]["gci"] - want[p]["gci"]) <= 1e-12 * abs(want[p]["gci"])
        rate = [n_ref / t for t in local_t]
        krate = [n_ref / t for t in kernel_t]
        crate = [n_ref / t for t in cluster_t]
        print(f"\nreference slab: {n_ref:.3e} poses, {a.repeat} interleaved runs each")
        print(
            f"  in process, {cores} threads: best {max(rate) / 1e6:.2f} M poses/s, "
            f"median {statistics.median(rate) / 1e6:.2f}"
        )
        print(
            f"  in process, the grid alone (no reductions): best {max(krate) / 1e6:.2f} "
            f"M poses/s, median {statistics.median(krate) / 1e6:.2f}"
        )
        print(
            f"  on the cluster:      best {max(crate) / 1e6:.2f} M poses/s, "
            f"median {statistics.median(crate) / 1e6:.2f}"
        )
        print(
            f"  efficiency: best/best {max(crate) / max(rate):.0%}, "
            f"median/median {statistics.median(crate) / statistics.median(rate):.0%}; "
            f"against the grid alone {max(crate) / max(krate):.0%}, "
            f"{statistics.median(crate) / statistics.median(krate):.0%}"
        )
        client.run(lambda: None)
        with PeakRss() as peak:
            t, s = timed(on_cluster, geo, study, threads)
        print(f"\nstudy on the cluster: {t:.1f} s, {n / t / 1e6:.2f} M poses/s")
        print(
            f"  efficiency against the best in-process rate {n / t / max(rate):.0%}, "
            f"the median {n / t / statistics.median(rate):.0%}; against the grid alone "
            f"{n / t / max(krate):.0%}, {n / t / statistics.median(krate):.0%}"
        )
        print(f"  peak RSS, this process and the workers summed: {peak.peak / 1e9:.2f} GB")
        print(f"  result: {s}")
        if a.zarr is not None:
            a.zarr.mkdir(parents=True, exist_ok=True)
            store = Path(tempfile.mkdtemp(dir=a.zarr)) / "study.zarr"
            ds = cd.manipulability_grid(
                geo, **study, fields=["trans.index", "rot.index"], threads=threads
            )
            with PeakRss() as peak:
                t, _ = timed(cd.to_zarr, ds, store)
            print(
                f"\nindex fields to Zarr ({store}): {t:.1f} s, {n / t / 1e6:.2f} M poses/s "
                f"(two kernel passes), peak RSS {peak.peak / 1e9:.2f} GB"
            )
    own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1e6
    print(f"  peak RSS of this process {own:.2f} GB, of the largest worker {child:.2f} GB")


if __name__ == "__main__":
    main()
