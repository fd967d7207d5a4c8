"""Kernel speed of several builds of the native module, interleaved in one run.

Each build is a package folder for ``PYTHONPATH`` (a copy of ``python/``
with that build's ``_casing.abi3.so``), named ``LABEL=PATH``. Every round
runs ``benches/cpu_time.py`` (the default 10^6-pose grid of the four
measures, one thread) and ``benches/cpu_time.py --sweep`` (a design sweep)
once per build, in a new process each and in a rotating order, so that the
machine's load falls on every build alike; CPU time, not wall time, is
compared. Prints per build and workload the best and median nanoseconds of
CPU per pose, and their ratios to the first build::

    python benches/profiles.py --rounds 8 fat=/tmp/fat/python off=/tmp/off/python
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).with_name("cpu_time.py")
WORKLOADS = {"grid": [], "sweep": ["--sweep"]}


def one(path: str, flags: list[str], repeat: int) -> float:
    """ns of CPU per pose of one run of ``cpu_time.py`` with the package at ``path``."""
    env = {**os.environ, "PYTHONPATH": path}
    argv = [sys.executable, str(BENCH), "--repeat", str(repeat), *flags]
    out = subprocess.run(argv, env=env, check=True, capture_output=True, text=True).stdout
    m = re.match(r"([0-9.]+) ns", out.strip())
    if m is None:
        raise RuntimeError(f"unexpected output of {BENCH.name}: {out!r}")
    return float(m.group(1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("builds", nargs="+", metavar="LABEL=PATH")
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--repeat", type=int, default=3, help="best of this many per run")
    args = parser.parse_args()
    builds = dict(b.split("=", 1) for b in args.builds)
    labels = list(builds)
    times: dict[tuple[str, str], list[float]] = {(b, w): [] for b in labels for w in WORKLOADS}
    for r in range(args.rounds):
        order = labels[r % len(labels) :] + labels[: r % len(labels)]
        for label in order:
            for work, flags in WORKLOADS.items():
                times[label, work].append(one(builds[label], flags, args.repeat))
        print(f"round {r + 1}/{args.rounds} done", file=sys.stderr)
    for work in WORKLOADS:
        first = labels[0]
        best0 = min(times[first, work])
        med0 = statistics.median(times[first, work])
        for label in labels:
            t = times[label, work]
            best, med = min(t), statistics.median(t)
            print(
                f"{work:5s} {label:10s} best {best:7.1f} ns  median {med:7.1f} ns  "
                f"(x{best / best0:.3f} / x{med / med0:.3f} of {first})"
            )


if __name__ == "__main__":
    main()
