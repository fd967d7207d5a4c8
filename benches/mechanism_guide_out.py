"""The best guide position and out= of a Mechanism, timed (not a test).

Two measures, contenders interleaved over ``--repeats`` rounds, best and
median seconds printed:

- ``casing.best_l5`` of the casing oscillator as a Mechanism through the
  general native search (``casing.mechanism.guide``, over the mechanism
  kernel) against the Geometry's native search, the same answers bit for
  bit, and of a hexapod with a guide; each beside the former search in
  Python over native batch calls (``former.py``: the same answers bit for
  bit);
- ``casing.manipulability`` of a hexapod into new arrays against ``out=``
  (the results copied into the caller's arrays).

    nice python benches/mechanism_guide_out.py --poses 2000 --repeats 5
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np
from former import former

import casing
from casing.mechanism import Guide, field_shapes
from casing.mechanism.guide import best_guide


def timed(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--poses", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--threads", type=int, default=None)
    a = ap.parse_args()
    rng = np.random.default_rng(0)
    geo = casing.Geometry.default()
    j = geo.l5
    osc = casing.Mechanism(
        "casing-oscillator",
        geo.base,
        geo.platform,
        geo.stroke,
        geo.max_rate,
        guides=[Guide(tuple(j.anchor), tuple(j.direction), tuple(j.stroke), j.max_rate, (0, 3))],
    )
    radial = casing.machines.stewart_radial(1.0, 0.6, 0.3, 0.25, stroke=(0.7, 1.7), max_rate=0.1)
    hexapod = casing.Mechanism(
        "stewart",
        radial.base,
        radial.platform,
        radial.stroke,
        radial.max_rate,
        guides=[Guide((1.0, 0.0, -0.2), (0.0, 0.0, 1.0), (0.0, 0.4), 0.05, (0,))],
    )
    n = a.poses
    p4 = np.column_stack([rng.uniform(0.7, 0.9, n), rng.uniform(-0.2, 0.2, (n, 3))])
    p6 = np.column_stack(
        [rng.uniform(-0.1, 0.1, (n, 2)), rng.uniform(0.9, 1.2, n), rng.uniform(-0.1, 0.1, (n, 3))]
    )
    big = np.tile(p6, (max(1, 200_000 // n), 1))
    out = {
        k: np.empty(s, dtype=casing.mechanism.MEASURE_FIELDS[k])
        for k, s in field_shapes(hexapod, "measures", big.shape[:-1]).items()
    }
    python_search = former("python/casing/mechanism/guide.py").best_guide
    want = casing.best_l5(geo, p4, "rot.isotropy", threads=a.threads)
    got = best_guide(osc, p4, "rot.isotropy", threads=a.threads)
    assert np.array_equal(got["l5"], want.l5, equal_nan=True)
    slow = python_search(hexapod, p6, "rot.isotropy", threads=a.threads)
    fast = best_guide(hexapod, p6, "rot.isotropy", threads=a.threads)
    assert all(np.array_equal(slow[k], fast[k], equal_nan=True) for k in fast)
    contenders: dict[str, Callable[[], object]] = {
        "oscillator, native search": lambda: casing.best_l5(
            geo, p4, "rot.isotropy", threads=a.threads
        ),
        "oscillator, general search": lambda: best_guide(
            osc, p4, "rot.isotropy", threads=a.threads
        ),
        "oscillator, former Python search": lambda: python_search(
            osc, p4, "rot.isotropy", threads=a.threads
        ),
        "hexapod, general search": lambda: casing.best_l5(
            hexapod, p6, "rot.isotropy", threads=a.threads
        ),
        "hexapod, former Python search": lambda: python_search(
            hexapod, p6, "rot.isotropy", threads=a.threads
        ),
        f"hexapod measures of {len(big):,} poses, new arrays": lambda: casing.manipulability(
            hexapod, big, threads=a.threads
        ),
        f"hexapod measures of {len(big):,} poses, out=": lambda: casing.manipulability(
            hexapod, big, threads=a.threads, out=out
        ),
    }
    times: dict[str, list[float]] = {k: [] for k in contenders}
    for _ in range(a.repeats):
        for k, fn in contenders.items():
            times[k].append(timed(fn))
    print(f"ISA {casing.ISA}, {n} poses, {a.repeats} interleaved rounds")
    for k, ts in times.items():
        print(f"{k}: best {min(ts):.4g} s, median {statistics.median(ts):.4g} s")


if __name__ == "__main__":
    main()
