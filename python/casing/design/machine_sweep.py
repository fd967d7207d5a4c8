"""The design sweep of a family of a :class:`casing.Mechanism`: each design's
grid computed by the native mechanism grid, then reduced natively
(``GridSummary``'s numbers) before the next design is computed.

Memory is one design's grid at a time (``MECHANISM_POSE_BYTES`` per pose)
plus the reductions of every design. Each design's numbers are those of
``casing.manipulability_grid(family.geometry(values[d]), **axes)`` reduced
as ``ManipulabilityGrid.summary`` reduces a grid: the reachable fraction,
and per part the GCI, worst isotropy, smallest σ3, mean volume and, with
fixed ``ranges``, the mean index ``M = Π·Ω`` on those ranges (Π and Ω over
the reachable poses, as the grid normalises).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing._arrays import as_real
from casing._memory import check_fits, fewer_values
from casing.grid import REDUCTIONS, Ranges
from casing.mechanism import Mechanism, MechanismGrid, MechanismPartGrid
from casing.mechanism import manipulability_grid as mechanism_grid
from casing.mechanism.summary import PartArrays, native_reductions

_grid: Any = mechanism_grid  # its axes are keywords, as its options are

#: Bytes per pose of one design's grid, besides ``8 × legs`` for its
#: lengths: both parts' singular values and scalar fields, the flags, and
#: the copies ``by_z`` and ``ranges`` take (an upper estimate).
MECHANISM_POSE_BYTES = 320


def task_axes(machine: Mechanism, given: Mapping[str, ArrayLike]) -> dict[str, NDArray[np.float64]]:
    """One 1-D, non-empty axis per task coordinate, in the task's order (a
    scalar is an axis of one value), as views (nothing copied, so that the
    memory check comes first); ValueError naming the axis, or listing the
    coordinates for a missing or unknown one."""
    unknown = sorted(set(given) - set(machine.coordinates))
    missing = [c for c in machine.coordinates if c not in given]
    if unknown or missing:
        what = f"unknown axis {unknown[0]!r}" if unknown else f"missing axis {missing[0]!r}"
        raise ValueError(
            f"{what}: a sweep of a {machine.kind} family takes one axis per task coordinate "
            f"({', '.join(machine.coordinates)})"
        )
    out = {}
    for name in machine.coordinates:
        a = as_real(name, given[name])
        a = a.reshape(1) if a.ndim == 0 else a
        if a.ndim != 1 or a.size == 0:
            raise ValueError(f"{name} must be a scalar or a non-empty 1-D array, got {a.shape}")
        out[name] = a
    return out


def _finite_copies(axes: Mapping[str, NDArray[np.float64]]) -> dict[str, NDArray[np.float64]]:
    """The axes as float64 copies; ValueError naming a non-finite value."""
    out = {}
    for name, a in axes.items():
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:
            raise ValueError(f"{name}[{bad[0]}] is {a[bad[0]]}; it must be finite")
        out[name] = np.array(a, dtype=np.float64)
    return out


def _normalised(x: NDArray[np.float64], include: NDArray[np.bool_], lo: float, hi: float) -> Any:
    """The grid's min-max normalisation on a fixed range (1 for an empty
    range), NaN outside ``include`` or where ``x`` is not finite."""
    ok = include & np.isfinite(x)
    scaled = np.ones_like(x) if hi == lo else (x - lo) / (hi - lo)
    return np.where(ok, scaled, np.nan)


def _part(
    part: MechanismPartGrid, reachable: NDArray[np.bool_], r: tuple[float, ...] | None
) -> PartArrays:
    index = None
    if r is not None:
        pi = _normalised(part.volume, reachable, r[0], r[1])
        omega = _normalised(part.isotropy, reachable, r[2], r[3])
        index = pi * omega
    return (part.singular_values, part.volume, part.isotropy, index)


def summarize(
    grid: MechanismGrid, ranges: Ranges | None, by_z: bool, threads: int | None
) -> dict[str, Any]:
    """The native reductions of one design's grid, its index on the fixed
    ``ranges`` (none: ``mean_index`` NaN); ``by_z``: also per z value."""
    parts = [
        _part(p, grid.reachable, None if ranges is None else ranges[k])
        for k, p in enumerate((grid.trans, grid.rot))
    ]
    z_axis = list(grid.axes).index("z") if by_z else None
    return native_reductions(grid.reachable, grid.singular, parts, z_axis=z_axis, threads=threads)


def sweep(
    family: Any,
    values: NDArray[np.float64],
    given: Mapping[str, ArrayLike],
    *,
    constraint: str,
    inputs: str,
    ranges: Ranges | None,
    by_z: bool,
    invalid: str,
    threads: int | None,
    progress: Callable[[int, int], object] | None,
    design_bytes: Callable[[dict[str, int]], dict[str, int]],
) -> dict[str, Any]:
    """The sweep of ``family`` (of a Mechanism) over ``values`` (D, P): the
    reductions (``values``), ``valid``, ``errors``, ``by_z`` and ``axes``."""
    machine: Mechanism = family.base
    axes = task_axes(machine, given)
    if by_z and "z" not in axes:
        raise ValueError(f"by_z: the task ({', '.join(machine.coordinates)}) has no z coordinate")
    if invalid not in ("raise", "nan"):
        raise ValueError(f"invalid must be 'raise' or 'nan', got {invalid!r}")
    counts = {name: len(a) for name, a in axes.items()}
    poses = math.prod(counts.values())
    parts = design_bytes(counts)
    parts["the grid of one design"] = poses * (MECHANISM_POSE_BYTES + 8 * machine.legs)
    advice = {
        "designs": f"give fewer designs (rows of values: {len(values):,})",
        "per-z reductions": "give by_z=False or fewer z values",
        "workspace axes": fewer_values(counts.items()),
        "the grid of one design": fewer_values(counts.items()),
    }
    n = len(values)
    parts["workspace axes"] += 8 * sum(counts.values())  # the axes' copies
    check_fits(f"the sweep of {n:,} design{'' if n == 1 else 's'}", parts, advice)
    axes = _finite_copies(axes)
    out = np.full((n, len(REDUCTIONS)), np.nan)
    nz = counts.get("z", 1)
    per_z = np.full((n, nz, len(REDUCTIONS)), np.nan) if by_z else None
    valid = np.zeros(n, dtype=bool)
    errors: list[str | None] = [None] * n
    for k in range(n):
        try:
            design = family.geometry(values[k])
            grid = _grid(design, constraint=constraint, inputs=inputs, threads=threads, **axes)
        except ValueError as exc:
            if invalid == "raise":
                raise ValueError(f"values[{k}]: {exc}") from None
            errors[k] = str(exc)
        else:
            d = summarize(grid, ranges, by_z, threads)
            out[k] = d["values"]
            if per_z is not None:
                per_z[k] = d["by_z"]
            valid[k] = True
        if progress is not None:
            progress((k + 1) * poses, n * poses)
    result: dict[str, Any] = {"values": out, "valid": valid, "errors": errors, "axes": axes}
    if per_z is not None:
        result["by_z"] = per_z
    return result
