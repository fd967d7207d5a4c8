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
``L5_TOLERANCE`` = 1e-9 m. A position where a length leaves its stroke
or is zero (below 1e-9 m), the task cannot place the platform or (for the
measures) the pose is singular counts as ``−∞``; the result is the best
position evaluated, so it is always feasible.

The search runs natively (``rust/core/mechanism/guide_search.rs``): the
poses in blocks of SIMD lanes, each lane with its own guide positions,
the blocks in parallel; the answers are those of the former search in
Python over the native batch, bit for bit (a test). It costs some 50 µs
per pose for the casing oscillator and 100 µs for a hexapod on two cores
(``benches/mechanism_guide_out.py``: 17–60× the former search, within
1.5× of the oscillator's own native search), so a million poses take a
minute or two.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing import _casing
from casing.mechanism.model import Mechanism

#: What the best position maximises (the names of ``casing.best_l5``).
GUIDE_OBJECTIVES: tuple[str, ...] = tuple(_casing.OBJECTIVES)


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
    d: dict[str, NDArray[Any]] = _casing.mechanism_best_guide(
        machine.native(), p, objective, k, n, constraint, threads
    )
    return {"l5": d["l5"], "objective": d["objective"], "reachable": d["reachable"]}
