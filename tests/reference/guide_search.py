"""The best guide position's search (docs/model.md, "The best guide
position") in plain NumPy, vectorised over poses: the search the package
ran in Python before it ran natively, kept as a reference.

The objective is given as a callable ``f(rows, s)``: the value at the poses
``rows`` (an index array) with the guide held at the one position ``s``,
``−∞`` where infeasible; the caller builds it from whatever it trusts (the
tests: the public batch functions of a machine with the guide held there).
This module imports nothing of casing.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

GOLDEN = 0.6180339887498949
TOLERANCE = 1e-9

Objective = Callable[[np.ndarray, float], np.ndarray]


def _steps(lo: float, hi: float, samples: int) -> int:
    """Golden-section steps that bring the two-spacing bracket below the tolerance."""
    width = 2.0 * (hi - lo) / (samples - 1)
    steps = 0
    while width > TOLERANCE:
        width *= GOLDEN
        steps += 1
    return steps


def _sample(lo: float, hi: float, k: int, samples: int) -> float:
    return hi if k + 1 == samples else lo + (hi - lo) * (k / (samples - 1))


def _evaluate(f: Objective, x: np.ndarray) -> np.ndarray:
    """``f`` at each pose with its own position ``x[i]``: one call per distinct position."""
    out = np.empty(len(x))
    values, inverse = np.unique(x, return_inverse=True)
    for j, s in enumerate(values):
        rows = np.flatnonzero(inverse == j)
        out[rows] = f(rows, float(s))
    return out


def best_position(f: Objective, count: int, lo: float, hi: float, samples: int) -> dict:
    """The best position in ``[lo, hi]`` at each of ``count`` poses: the
    samples (both ends exact, the first sample wins a tie), then the
    golden-section search of the two spacings around the best sample.
    ``l5``, ``objective`` (NaN where no position is feasible), ``reachable``."""
    every = np.arange(count)
    best_v = np.full(count, -np.inf)
    best_x = np.full(count, lo)
    best_k = np.zeros(count)
    for step in range(samples):
        x = _sample(lo, hi, step, samples)
        v = f(every, x)
        better = best_v < v
        best_v = np.where(better, v, best_v)
        best_x = np.where(better, x, best_x)
        best_k = np.where(better, float(step), best_k)
    h = (hi - lo) / (samples - 1)
    a = np.maximum(lo + h * (best_k - 1.0), lo)
    b = np.minimum(lo + h * (best_k + 1.0), hi)
    c = b - GOLDEN * (b - a)
    d = a + GOLDEN * (b - a)
    fc = _evaluate(f, c)
    fd = _evaluate(f, d)
    for x, v in ((c, fc), (d, fd)):
        better = best_v < v
        best_v, best_x = np.where(better, v, best_v), np.where(better, x, best_x)
    for _ in range(_steps(lo, hi, samples)):
        left = fd < fc  # the maximum is in [a, d] where f(c) > f(d), else in [c, b]
        a, b = np.where(left, a, c), np.where(left, d, b)
        x = np.where(left, b - GOLDEN * (b - a), a + GOLDEN * (b - a))
        v = _evaluate(f, x)
        c, d = np.where(left, x, d), np.where(left, c, x)
        fc, fd = np.where(left, v, fd), np.where(left, fc, v)
        better = best_v < v
        best_v, best_x = np.where(better, v, best_v), np.where(better, x, best_x)
    reachable = best_v > -np.inf
    return {
        "l5": np.where(reachable, best_x, math.nan),
        "objective": np.where(reachable, best_v, math.nan),
        "reachable": reachable,
    }
