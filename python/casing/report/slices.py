"""Which grid pose and 2-D slices the report shows.

The slice belongs to the geometry and the workspace. Each axis's value is,
first found:

1. ``at=`` (``casing report --at z=1.2,pitch=5``): a value outside the
   axis's range is an error;
2. the geometry's neutral pose (``Geometry.neutral``, the ``[neutral]``
   table of its file): a value outside the axis's range is not used (the
   axis's middle is, and a note says so), as the file was written for
   another workspace than this one;
3. the middle of the axis: the grid value nearest to the midpoint of its
   range (on a tie, the first one along the axis), so that a workspace at
   other heights than the default machine's is shown inside itself.

For the default geometry and workspace that is the neutral pose
``(0.8 m, 0, 0, 0)``, the paper's Fig. 2 (roll × yaw at pitch 0, pitch ×
yaw at roll 0). A value of 1. or 2. is taken at the nearest grid value,
said in the notes when it differs by more than ``TOLERANCE`` (1 nm or 1
nrad). Nothing is shown outside the workspace. The maps, the ellipsoids'
first panel, the stroke-limit map and the l5 study all use this one slice,
and each says which; ``Slices.sources`` says where each value came from.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from casing.grid import ManipulabilityGrid
from casing.report.workspace import AXES, UNITS, Workspace

#: Largest difference from the neutral value that is not mentioned (m or rad).
TOLERANCE = 1e-9

GridIndex = tuple[int, int, int, int]

#: Where a slice's value of an axis comes from (``Slices.sources``).
SOURCES: tuple[str, ...] = ("at", "geometry", "middle")


def nearest(axis: NDArray[np.float64], value: float) -> int:
    """Index of the value of ``axis`` nearest to ``value`` (the first on a tie)."""
    return int(np.argmin(np.abs(np.asarray(axis) - value)))


@dataclass(frozen=True)
class Slices:
    """The slice's grid pose, and notes on how near it is to what was asked.

    Attributes
    ----------
    neutral : (int, int, int, int)
        Grid index ``(iz, iroll, ipitch, iyaw)`` of the slice's pose (the
        summary's "slice pose"; the name is kept from when it was always
        the neutral pose). The roll × yaw maps are at ``z[iz]``,
        ``pitch[ipitch]``; the pitch × yaw maps at ``z[iz]``, ``roll[iroll]``.
    notes : tuple of str
        One sentence per axis whose value of ``at`` or of the geometry's
        neutral pose is not on the grid, or outside the axis (the geometry's).
    sources : tuple of 4 str
        Per axis (z, roll, pitch, yaw) where its value comes from: ``"at"``,
        ``"geometry"`` (its neutral pose) or ``"middle"`` (of the axis).
    """

    neutral: GridIndex
    notes: tuple[str, ...]
    sources: tuple[str, str, str, str] = ("middle", "middle", "middle", "middle")

    @property
    def iz(self) -> int:
        """Index of the maps' height."""
        return self.neutral[0]


def choose_slices(
    grid: ManipulabilityGrid,
    at: Mapping[str, float] | None = None,
    neutral: Mapping[str, float] | None = None,
) -> Slices:
    """The slice of ``grid`` (see the module docs): ``at[name]`` (m, rad) on
    the axes it names, else the geometry's ``neutral[name]`` where it lies
    within the axis, else the middle of the axis.

    Raises
    ------
    ValueError
        ``at`` names an unknown axis, or a value outside an axis's range.
    """
    return slice_of_axes({name: getattr(grid, name) for name in AXES}, at, neutral)


def slice_of_axes(
    axes: Mapping[str, NDArray[np.float64]],
    at: Mapping[str, float] | None = None,
    neutral: Mapping[str, float] | None = None,
) -> Slices:
    """``choose_slices`` on the axes themselves (m, rad), before any grid."""
    given = dict(at or {})
    unknown = sorted(set(given) - set(AXES))
    if unknown:
        raise ValueError(f"{unknown[0]!r} is not an axis of the workspace ({', '.join(AXES)})")
    pose = dict(neutral or {})
    index = []
    notes = []
    sources = []
    for name in AXES:
        axis: NDArray[np.float64] = np.asarray(axes[name], dtype=np.float64)
        unit = UNITS[name]
        scale = 1.0 if unit == "m" else float(np.rad2deg(1.0))
        lo, hi = float(axis.min()), float(axis.max())
        span = f"[{lo * scale:.6g}, {hi * scale:.6g}] {unit}"
        source = "middle"
        if name in given:
            want = float(given[name])
            if not (lo - TOLERANCE <= want <= hi + TOLERANCE):
                raise ValueError(
                    f"{name} = {want * scale:.6g} {unit} is outside the workspace's {name} "
                    f"axis {span}"
                )
            source = "at"
        elif name in pose and lo - TOLERANCE <= float(pose[name]) <= hi + TOLERANCE:
            want = float(pose[name])
            source = "geometry"
        else:
            want = (lo + hi) / 2.0
        i = nearest(axis, want)
        index.append(i)
        sources.append(source)
        got = float(axis[i])
        asked = "" if source == "at" else "the geometry's neutral "
        if source != "middle" and abs(got - want) > TOLERANCE:
            notes.append(
                f"{asked}{name} {want * scale:.6g} {unit} is not on the grid; the report uses "
                f"the nearest grid value, {name} = {got * scale:.6g} {unit}."
            )
        if name in pose and source == "middle":
            notes.append(
                f"the geometry's neutral {name} {float(pose[name]) * scale:.6g} {unit} is "
                f"outside the workspace's {name} axis {span}; the report uses the middle of "
                f"the axis, {name} = {got * scale:.6g} {unit}."
            )
    iz, ir, ip, iy = index
    zs, rs, ps, ys = sources
    return Slices(neutral=(iz, ir, ip, iy), notes=tuple(notes), sources=(zs, rs, ps, ys))


def check_at(workspace: Workspace, at: Mapping[str, float] | None) -> None:
    """The errors of ``choose_slices`` for ``at`` on ``workspace``'s axes,
    from their ends alone (before any axis is built)."""
    given = dict(at or {})
    unknown = sorted(set(given) - set(AXES))
    if unknown:
        raise ValueError(f"{unknown[0]!r} is not an axis of the workspace ({', '.join(AXES)})")
    for name, want in given.items():
        spec = getattr(workspace, name)
        unit = UNITS[name]
        scale = 1.0 if unit == "m" else float(np.rad2deg(1.0))
        lo, hi = sorted((spec.start / scale, spec.stop / scale))
        if not (lo - TOLERANCE <= float(want) <= hi + TOLERANCE):
            raise ValueError(
                f"{name} = {want * scale:.6g} {unit} is outside the workspace's {name} "
                f"axis [{lo * scale:.6g}, {hi * scale:.6g}] {unit}"
            )


def slice_values(grid: ManipulabilityGrid, slices: Slices) -> dict[str, float]:
    """The slice's value of every axis (m, rad)."""
    return {
        name: float(getattr(grid, name)[i]) for name, i in zip(AXES, slices.neutral, strict=True)
    }


def sources_text(sources: Mapping[str, str]) -> str:
    """Where the slice comes from (``Slices.sources`` by axis, as
    ``summary["maps"]["sources"]``), in words: ``"z as given (--at); roll,
    pitch, yaw at the middle of their axes"``."""
    words = {
        "at": "as given (--at)",
        "geometry": "from the geometry's neutral pose",
        "middle": "at the middle",
    }
    if all(sources.get(n, "middle") == "middle" for n in AXES):
        return "the middle of each axis"
    parts = []
    for source in SOURCES:
        names = [n for n in AXES if sources.get(n, "middle") == source]
        if names:
            of = " of its axis" if len(names) == 1 else " of their axes"
            parts.append(f"{', '.join(names)} {words[source]}{of if source == 'middle' else ''}")
    return "; ".join(parts)


def slice_text(values: Mapping[str, float], names: tuple[str, ...] = AXES) -> str:
    """``"z = 1.2 m, pitch = 0°"`` for the axes ``names`` of a slice."""
    parts = []
    for name in names:
        v = values[name]
        parts.append(f"z = {v:.4g} m" if name == "z" else f"{name} = {np.rad2deg(v):.4g}°")
    return ", ".join(parts)
