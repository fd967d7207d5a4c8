"""The report's summary: the numbers a designer reads first, as JSON and Markdown.

Definitions (also written into every summary under ``definitions``):

- **best / worst** pose of a part (``trans`` for M_T, ``rot`` for M_R): the
  arg-max and arg-min of the grid's combined index ``M = Π·Ω`` over the poses
  where it is defined, i.e. the normalisation set (``normalize_over=
  "reachable"``: non-singular poses inside every stroke limit; ``"all"``: every
  non-singular pose). On a tie, the first pose in the grid's C order (lowest
  z index, then roll, pitch, yaw); ``ties`` counts the poses sharing the value.
- **mean_index**: the mean of M over the reachable, non-singular poses.
- **gci**, the global conditioning index of Gosselin and Angeles (1991),
  ``η = ∫_W (1/κ) dW / ∫_W dW`` with ``1/κ = σ3/σ1`` of the weighted Jacobian
  (the isotropy). W is the reachable part of the grid (poses inside every stroke
  limit), each grid pose weighted equally: on the evenly spaced grid this is the
  midpoint rule in ``(z, roll, pitch, yaw)``. Reachable singular poses count with
  ``1/κ = 0``. It does not depend on ``normalize_over``.

References
----------
C. Gosselin and J. Angeles, "A global performance index for the kinematic
optimization of robotic manipulators", J. Mech. Des. 113(3), 220-226, 1991.
Nam, Lee and Park, "Manipulability Analysis of the Casing Oscillator".
"""

from __future__ import annotations

import math
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from casing import _casing
from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid, PartGrid
from casing.report.slices import GridIndex, Slices
from casing.report.workspace import AXES, Workspace

#: Top-level keys of ``summary.json``.
SUMMARY_KEYS: tuple[str, ...] = (
    "casing_version",
    "geometry",
    "workspace",
    "options",
    "poses",
    "reachable_count",
    "reachable_fraction",
    "singular_count",
    "singular_reachable_count",
    "neutral",
    "maps",
    "trans",
    "rot",
    "definitions",
    "files",
    "seconds",
)
#: Keys of ``summary["l5"]``, present with ``write_report(l5=...)``.
L5_KEYS: tuple[str, ...] = (
    "z_m",
    "roll_deg",
    "pitch_deg",
    "yaw_deg",
    "mid_stroke_m",
    "l5_m",
    "pitch_min_deg",
    "pitch_max_deg",
    "pitch_range_deg",
    "gci_rot",
    "mean_rot_index",
    "reachable_fraction",
    "at_mid_stroke",
    "largest_pitch_range",
    "mid_maximises_pitch_range",
)
#: Keys of ``summary["trans"]`` and ``summary["rot"]``.
PART_KEYS: tuple[str, ...] = (
    "measure",
    "best",
    "worst",
    "mean_index",
    "gci",
    "normalized_count",
    "volume_range",
    "isotropy_range",
    "min_sigma3",
)
#: Keys of a pose record (``best``, ``worst``, ``neutral``).
POSE_KEYS: tuple[str, ...] = ("grid_index", "z_m", "roll_deg", "pitch_deg", "yaw_deg")

PART_NAMES = {"trans": "M_T (translational, J'_T)", "rot": "M_R (rotational, J'_R)"}

DEFINITIONS: dict[str, str] = {
    "index": "M = Π·Ω, Π = (Mev − min)/(max − min), Ω = (σ3/σ1 − min)/(max − min), "
    "min and max over the normalisation set (docs/model.md)",
    "best_worst": "arg-max and arg-min of M over the normalisation set; on a tie the first "
    "pose in C order (z, roll, pitch, yaw); ties counts the poses sharing the value",
    "mean_index": "mean of M over the reachable, non-singular poses",
    "gci": "global conditioning index (Gosselin & Angeles 1991): mean of σ3/σ1 of the "
    "weighted Jacobian over the reachable grid poses, equally weighted; reachable singular "
    "poses count as 0",
    "reachable": "every actuator length within its stroke limits (inclusive)",
    "singular": "J_ω singular to working precision (casing.SINGULAR_RCOND)",
    "maps": "the maps show the grid's M (normalised over the whole 4-D grid), one colour "
    "scale per part from 0 to the part's maximum over the grid",
}


def _float(x: Any) -> float | None:
    v = float(x)
    return v if math.isfinite(v) else None


_T = TypeVar("_T", bound=np.generic)


def _array(a: NDArray[_T] | None) -> NDArray[_T]:
    if a is None:  # pragma: no cover - the report always computes every field
        raise ValueError("the report needs every grid field")
    return a


def pose_record(grid: ManipulabilityGrid, index: GridIndex) -> dict[str, Any]:
    """A grid pose as ``{"grid_index", "z_m", "roll_deg", "pitch_deg", "yaw_deg"}``."""
    z, roll, pitch, yaw = grid.pose(index)
    return {
        "grid_index": [int(i) for i in index],
        "z_m": float(z),
        "roll_deg": float(np.rad2deg(roll)),
        "pitch_deg": float(np.rad2deg(pitch)),
        "yaw_deg": float(np.rad2deg(yaw)),
    }


def _measures(part: PartGrid, index: GridIndex) -> dict[str, Any]:
    sv = _array(part.singular_values)[index]
    return {
        "index": _float(_array(part.index)[index]),
        "volume": _float(_array(part.volume)[index]),
        "isotropy": _float(_array(part.isotropy)[index]),
        "volume_norm": _float(_array(part.volume_norm)[index]),
        "isotropy_norm": _float(_array(part.isotropy_norm)[index]),
        "singular_values": [_float(s) for s in sv],
    }


def extreme(grid: ManipulabilityGrid, part: str, which: str) -> GridIndex | None:
    """Grid index of the best (``"max"``) or worst (``"min"``) pose of ``part``.

    The arg-max or arg-min of ``grid.<part>.index`` over its finite values,
    the first in C order on a tie; None if no value is finite.
    """
    m = _array(getattr(grid, part).index)
    finite = np.isfinite(m)
    if not finite.any():
        return None
    fill = -np.inf if which == "max" else np.inf
    filled = np.where(finite, m, fill)
    flat = int(np.argmax(filled) if which == "max" else np.argmin(filled))
    iz, ir, ip, iy = (int(i) for i in np.unravel_index(flat, m.shape))
    return (iz, ir, ip, iy)


def gci(grid: ManipulabilityGrid, part: str) -> float | None:
    """Global conditioning index of ``part`` over the reachable grid poses
    (module docs; ``ManipulabilityGrid.summary``), None without any."""
    return _float(grid.summary()[f"{part}.gci"])


def mean_index(grid: ManipulabilityGrid, part: str) -> float | None:
    """Mean of ``part``'s index over the reachable, non-singular poses
    (``ManipulabilityGrid.summary``), None without any."""
    return _float(grid.summary()[f"{part}.mean_index"])


def part_summary(grid: ManipulabilityGrid, part: str) -> dict[str, Any]:
    """``summary["trans"]`` or ``summary["rot"]`` (keys ``PART_KEYS``)."""
    pg: PartGrid = getattr(grid, part)
    m = _array(pg.index)
    out: dict[str, Any] = {"measure": PART_NAMES[part]}
    for key, which in (("best", "max"), ("worst", "min")):
        idx = extreme(grid, part, which)
        if idx is None:
            out[key] = None
            continue
        rec = pose_record(grid, idx)
        rec.update(_measures(pg, idx))
        rec["ties"] = int(np.count_nonzero(m == m[idx]))
        out[key] = rec
    out["mean_index"] = mean_index(grid, part)
    out["gci"] = gci(grid, part)
    out["normalized_count"] = int(np.count_nonzero(np.isfinite(m)))
    # the slowest direction: the least σ3 over the reachable non-singular
    # poses (m/s for trans, rad/s for rot), as ManipulabilityGrid.summary()
    out["min_sigma3"] = _float(grid.summary()[f"{part}.min_sigma3"])
    out["volume_range"] = None if pg.volume_range is None else [float(v) for v in pg.volume_range]
    out["isotropy_range"] = (
        None if pg.isotropy_range is None else [float(v) for v in pg.isotropy_range]
    )
    return out


def geometry_record(geometry: Geometry, source: str) -> dict[str, Any]:
    """The geometry as JSON: its source (``"default"`` or the file), its
    actuators and its l5 (None without one)."""
    l5 = geometry.l5
    return {
        "source": source,
        "l5": None
        if l5 is None
        else {
            "anchor": l5.anchor.tolist(),
            "direction": l5.direction.tolist(),
            "stroke": l5.stroke.tolist(),
            "max_rate": l5.max_rate,
        },
        "actuators": [
            {
                "name": f"l{i + 1}",
                "base": geometry.base[i].tolist(),
                "platform": geometry.platform[i].tolist(),
                "stroke": geometry.stroke[i].tolist(),
                "max_rate": float(geometry.max_rate[i]),
            }
            for i in range(4)
        ],
    }


def workspace_record(workspace: Workspace) -> dict[str, Any]:
    """The workspace as JSON: flags, shape and each axis's start, stop, count and unit."""
    axes = {}
    for name in AXES:
        a = getattr(workspace, name)
        axes[name] = {"start": a.start, "stop": a.stop, "count": a.count, "unit": a.unit}
    return {"flags": workspace.flags(), "shape": list(workspace.shape), "axes": axes}


def summarize(
    grid: ManipulabilityGrid,
    geometry: Geometry,
    *,
    geometry_source: str,
    workspace: Workspace,
    slices: Slices,
    files: list[str],
    seconds: dict[str, float],
) -> dict[str, Any]:
    """The summary as a JSON-ready dict with the keys ``SUMMARY_KEYS``."""
    reach = _array(grid.reachable)
    sing = _array(grid.singular)
    n = int(reach.size)
    neutral = pose_record(grid, slices.neutral)
    neutral["reachable"] = bool(reach[slices.neutral])
    neutral["singular"] = bool(sing[slices.neutral])
    for part in ("trans", "rot"):
        neutral[part] = _measures(getattr(grid, part), slices.neutral)
    iz, ir, ip, _ = slices.neutral
    return {
        "casing_version": _casing.__version__,
        "geometry": geometry_record(geometry, geometry_source),
        "workspace": workspace_record(workspace),
        "options": {"constraint": grid.constraint, "normalize_over": grid.normalize_over},
        "poses": n,
        "reachable_count": int(np.count_nonzero(reach)),
        "reachable_fraction": float(np.count_nonzero(reach)) / n,
        "singular_count": int(np.count_nonzero(sing)),
        "singular_reachable_count": int(np.count_nonzero(sing & reach)),
        "neutral": neutral,
        "maps": {
            "z_m": float(grid.z[iz]),
            "roll_yaw_at_pitch_deg": float(np.rad2deg(grid.pitch[ip])),
            "pitch_yaw_at_roll_deg": float(np.rad2deg(grid.roll[ir])),
            "notes": list(slices.notes),
            "sources": dict(zip(AXES, slices.sources, strict=True)),
        },
        "trans": part_summary(grid, "trans"),
        "rot": part_summary(grid, "rot"),
        "definitions": dict(DEFINITIONS),
        "files": list(files),
        "seconds": {k: float(v) for k, v in seconds.items()},
    }
