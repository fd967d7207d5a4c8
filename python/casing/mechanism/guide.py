"""The best position of a guide of any :class:`~casing.mechanism.Mechanism`
(``casing.best_l5`` for a machine with guides; docs/model.md).

A guide makes a machine redundant: every pose is reached with a range of
guide positions ``s`` (m along the guide's unit direction, base joints of
its legs at ``A + s·u``). :func:`best_guide` picks, per pose, the ``s``
within the guide's stroke, with every leg length within its stroke, that
maximises an objective of the machine with the guide held at ``s`` (the
other guides held where the machine holds them):

- ``"margin"``: the smallest stroke margin of the legs and the guide (m),
  the distance of the nearest length (``s`` included) to one of its limits;
- ``"trans.isotropy"``, ``"rot.isotropy"``: ``σ3/σ1`` of ``J'_T`` or
  ``J'_R`` (the legs as inputs, the guide held);
- ``"trans.volume"``, ``"rot.volume"``: the ellipsoid volumes.

The search is the casing oscillator's (``casing.redundancy``), step for
step: the objective at ``samples`` evenly spaced positions (both ends of
the stroke exact), then a golden-section search of the two sample spacings
around the best sample (the first sample wins a tie) down to a bracket of
``L5_TOLERANCE`` = 1e-9 m. A position where a length leaves its stroke, the
task cannot place the platform or (for the measures) the pose is singular
counts as ``−∞``; the result is the best position evaluated, so it is
always feasible. Each evaluation is one call of the machine's native
kernel with the guide held at that position, for every pose sharing it:
the samples are one call each over all poses, the refinement one call per
distinct position per step (about 40 steps), so its cost grows with the
number of poses (1.5–3 ms per pose measured, some 80× the oscillator's
native search, ``benches/mechanism_guide_out.py``: thousands of poses take
seconds, not millions).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing import _casing
from casing.mechanism.model import Mechanism

#: What the best position maximises (the names of ``casing.best_l5``).
GUIDE_OBJECTIVES: tuple[str, ...] = tuple(_casing.OBJECTIVES)
#: The golden-section ratio ``(√5 − 1) / 2``.
GOLDEN = 0.6180339887498949


def chosen_guide(machine: Mechanism, guide: int | None) -> int:
    """The 0-based index of the guide to place: ``guide``, or the machine's
    only one.

    Raises
    ------
    ValueError
        A machine without guides, several guides and no ``guide``, or an
        index that is not one of them.
    TypeError
        ``guide`` not an integer.
    """
    count = len(machine.guides)
    if count == 0:
        raise ValueError(
            f"machine: this {machine.kind} machine has no guides, so no guide position to "
            "choose (add a [[guide]] table)"
        )
    if guide is None:
        if count > 1:
            raise ValueError(
                f"guide: this {machine.kind} machine has {count} guides; choose one with "
                f"guide=0 to {count - 1}"
            )
        return 0
    if isinstance(guide, bool) or not isinstance(guide, (int, np.integer)):
        raise TypeError(f"guide must be an integer (0-based), got {type(guide).__name__}")
    if not 0 <= int(guide) < count:
        raise ValueError(f"guide must be from 0 to {count - 1} (0-based), got {int(guide)}")
    return int(guide)


def _samples(samples: int | None) -> int:
    if samples is None:
        return int(_casing.L5_SAMPLES)
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)):
        raise TypeError(f"samples must be an integer, got {type(samples).__name__}")
    if samples < 2:
        raise ValueError(f"samples: must be at least 2, got {int(samples)}")
    return int(samples)


def _steps(lo: float, hi: float, samples: int) -> int:
    """Golden-section steps that bring the two-spacing bracket below the tolerance."""
    width = 2.0 * (hi - lo) / (samples - 1)
    steps = 0
    while width > _casing.L5_TOLERANCE:
        width *= GOLDEN
        steps += 1
    return steps


def _sample(lo: float, hi: float, k: int, samples: int) -> float:
    return hi if k + 1 == samples else lo + (hi - lo) * (k / (samples - 1))


class _Objective:
    """The objective of ``machine`` at poses with guide ``k`` held at ``s``."""

    def __init__(
        self,
        machine: Mechanism,
        k: int,
        objective: str,
        constraint: str,
        threads: int | None,
    ) -> None:
        self.m = machine
        self.k = k
        self.part, _, self.measure = objective.partition(".")
        self.constraint = constraint
        self.threads = threads
        self.guides = [
            (g.anchor, g.direction, g.stroke, g.max_rate, list(g.legs), g.held())
            for g in machine.guides
        ]

    def native(self, s: float) -> Any:
        guides = list(self.guides)
        anchor, direction, stroke, rate, legs, _ = guides[self.k]
        guides[self.k] = (anchor, direction, stroke, rate, legs, s)
        m = self.m
        return _casing.Machine(m.kind, m.base, m.platform, m.stroke, m.max_rate, m.axes, guides)

    def __call__(self, poses: NDArray[np.float64], s: float) -> NDArray[np.float64]:
        """The objective at ``poses (n, N)`` with the guide at ``s``; −∞ where infeasible."""
        margin = self.part == "margin"
        d = _casing.mechanism_batch(
            self.native(s),
            "inverse_kinematics" if margin else "measures",
            poses,
            "legs",
            self.constraint,
            self.threads,
        )
        lengths = d["lengths"]
        lo, hi = self.m.stroke[:, 0], self.m.stroke[:, 1]
        with np.errstate(invalid="ignore"):
            if margin:
                g_lo, g_hi = self.m.guides[self.k].stroke
                value = np.minimum(
                    np.min(np.minimum(lengths - lo, hi - lengths), axis=-1),
                    min(s - g_lo, g_hi - s),
                )
                feasible = np.all((lo <= lengths) & (lengths <= hi), axis=-1)
            else:
                value = d[f"{self.part}.{self.measure}"]
                feasible = d["reachable"]
            feasible = feasible & np.isfinite(value)
        out: NDArray[np.float64] = np.where(feasible, value, -np.inf)
        return out


def _evaluate(f: _Objective, poses: NDArray[np.float64], x: NDArray[np.float64]) -> Any:
    """``f`` at each pose with its own position ``x[i]``: one native call per
    distinct position."""
    out = np.empty(len(x))
    values, inverse = np.unique(x, return_inverse=True)
    if len(values) == 1:
        out[:] = f(poses, float(values[0]))
        return out
    for j, s in enumerate(values):
        rows = np.flatnonzero(inverse == j)
        out[rows] = f(poses[rows], float(s))
    return out


def best_guide(
    machine: Mechanism,
    poses: NDArray[np.float64],
    objective: str = "margin",
    constraint: str = "exact",
    *,
    guide: int | None = None,
    samples: int | None = None,
    threads: int | None = None,
) -> dict[str, NDArray[Any]]:
    """The position of guide ``guide`` that maximises ``objective`` at each
    pose (module docs), as the arrays of ``casing.BestL5`` by field name
    (``casing.best_l5`` is the public face).

    Parameters
    ----------
    machine : Mechanism
        A machine with at least one guide.
    poses : ndarray, shape (..., N)
        Rows of the task coordinates (m, rad), in the order
        ``machine.coordinates``; finite.
    objective : {"margin", "trans.isotropy", "rot.isotropy", "trans.volume", "rot.volume"}
    constraint : {"exact", "paper"}
        A casing-oscillator's velocity model (ignored by the other tasks).
    guide : int, optional
        The guide to place (0-based); default the machine's only one.
    samples : int, optional
        Samples of the guide's stroke, at least 2 (default 33).
    threads : int, optional

    Returns
    -------
    dict
        ``l5``: the best position (m; NaN where none reaches the pose),
        ``objective``: its value there (NaN likewise), ``reachable``: some
        position reaches it; each of the leading shape ``...``.

    Raises
    ------
    ValueError
        No guide, an ambiguous or unknown guide, an unknown objective,
        fewer than 2 samples, poses of the wrong last axis or not finite.
    TypeError
        ``guide`` or ``samples`` not an integer.
    """
    k = chosen_guide(machine, guide)
    if not isinstance(objective, str) or objective not in GUIDE_OBJECTIVES:
        raise ValueError(
            f"objective must be one of {', '.join(map(repr, GUIDE_OBJECTIVES))}, got {objective!r}"
        )
    n = _samples(samples)
    p = np.asarray(poses, dtype=np.float64)
    if p.ndim == 0 or p.shape[-1] != machine.legs:
        names = ", ".join(machine.coordinates)
        raise ValueError(f"poses must have shape (..., {machine.legs}) as ({names}), got {p.shape}")
    bad = np.argwhere(~np.isfinite(p))
    if bad.size:
        raise ValueError(f"poses{list(bad[0])} is {p[tuple(bad[0])]}; poses must be finite")
    lead = p.shape[:-1]
    rows = np.ascontiguousarray(p.reshape(-1, machine.legs))
    count = rows.shape[0]
    f = _Objective(machine, k, objective, constraint, threads)
    lo, hi = (float(v) for v in machine.guides[k].stroke)
    best_v = np.full(count, -np.inf)
    best_x = np.full(count, lo)
    best_k = np.zeros(count)
    if count:
        for step in range(n):
            x = _sample(lo, hi, step, n)
            v = f(rows, x)
            better = best_v < v  # strictly: the first sample wins a tie
            best_v = np.where(better, v, best_v)
            best_x = np.where(better, x, best_x)
            best_k = np.where(better, float(step), best_k)
        h = (hi - lo) / (n - 1)
        a = np.maximum(lo + h * (best_k - 1.0), lo)
        b = np.minimum(lo + h * (best_k + 1.0), hi)
        c = b - GOLDEN * (b - a)
        d = a + GOLDEN * (b - a)
        fc = _evaluate(f, rows, c)
        fd = _evaluate(f, rows, d)
        for x, v in ((c, fc), (d, fd)):
            better = best_v < v
            best_v, best_x = np.where(better, v, best_v), np.where(better, x, best_x)
        for _ in range(_steps(lo, hi, n)):
            # The maximum is in [a, d] where f(c) > f(d), else in [c, b].
            left = fd < fc
            a, b = np.where(left, a, c), np.where(left, d, b)
            x = np.where(left, b - GOLDEN * (b - a), a + GOLDEN * (b - a))
            v = _evaluate(f, rows, x)
            c, d = np.where(left, x, d), np.where(left, c, x)
            fc, fd = np.where(left, v, fd), np.where(left, fc, v)
            better = best_v < v
            best_v, best_x = np.where(better, v, best_v), np.where(better, x, best_x)
    reachable = best_v > -np.inf
    return {
        "l5": np.where(reachable, best_x, math.nan).reshape(lead),
        "objective": np.where(reachable, best_v, math.nan).reshape(lead),
        "reachable": reachable.reshape(lead),
    }
