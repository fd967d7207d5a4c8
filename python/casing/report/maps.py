"""The four maps of the paper's Fig. 2 as PNG files.

Each map shows a part's combined index ``M`` (M_R or M_T) of the grid, over yaw
(horizontal) and roll or pitch (vertical), in degrees, at the neutral height
with the other tilt angle at 0 (see ``casing.report.slices``). The values are
the grid's: normalised over the whole 4-D grid, not over the slice, so the
maps, the summary and the NetCDF file agree and the colours of two maps can be
compared. Both maps of a part share one colour scale, from 0 to the part's
maximum over the grid.

Poses outside a stroke limit are hatched grey (with ``normalize_over="all"``
their colour shows through the hatching); singular poses are red. The legend
counts both in the slice.

matplotlib is imported only inside the drawing functions. Figures are drawn on
matplotlib's Agg canvas without pyplot, so the caller's backend is left alone.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from casing.grid import ManipulabilityGrid
from casing.report.files import MAPS, MapSpec
from casing.report.slices import Slices

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

UNREACHABLE_FACE = "0.85"
UNREACHABLE_HATCH = "0.45"
SINGULAR_COLOUR = "tab:red"
CMAP = "viridis"

_SYMBOL = {"trans": "$M_T$", "rot": "$M_R$"}
_NAME = {"trans": "translational", "rot": "rotational"}


def cell_edges(centres: NDArray[np.float64]) -> NDArray[np.float64]:
    """Cell edges around grid values: midpoints, the ends extended by half a step.

    A single value gets a cell of ±0.5 around it.
    """
    c = np.asarray(centres, dtype=np.float64)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = (c[1:] + c[:-1]) / 2
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def map_slice(grid: ManipulabilityGrid, spec: MapSpec, slices: Slices) -> tuple[slice | int, ...]:
    """The index into a ``(z, roll, pitch, yaw)`` array that gives ``spec``'s map,
    shape ``(len(tilt axis), len(yaw))``."""
    iz, ir, ip, _ = slices.neutral
    if spec.tilt == "roll":
        return (iz, slice(None), ip, slice(None))
    return (iz, ir, slice(None), slice(None))


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int, int]]:
    """``(row, first, last + 1)`` for each run of True cells along the rows of ``mask``."""
    out = []
    for r, row in enumerate(mask):
        padded = np.concatenate([[False], row, [False]]).astype(np.int8)
        d = np.diff(padded)
        starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
        out += [(r, int(a), int(b)) for a, b in zip(starts, ends, strict=True)]
    return out


def _cells(
    ax: Axes,
    mask: NDArray[np.bool_],
    xe: NDArray[np.float64],
    ye: NDArray[np.float64],
    **style: object,
) -> None:
    """Draws the True cells of ``mask`` (rows along y) as rectangles, merged along rows."""
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Rectangle

    rects = [Rectangle((xe[a], ye[r]), xe[b] - xe[a], ye[r + 1] - ye[r]) for r, a, b in _runs(mask)]
    if rects:
        ax.add_collection(PatchCollection(rects, **style))  # type: ignore[arg-type]


def plot_map(
    grid: ManipulabilityGrid, spec: MapSpec, slices: Slices, path: Path, *, dpi: int = 100
) -> None:
    """Draws one map of Fig. 2 to ``path`` (PNG)."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    part = getattr(grid, spec.part)
    full = np.asarray(part.index)
    where = map_slice(grid, spec, slices)
    values = full[where]
    unreachable = ~np.asarray(grid.reachable)[where]
    singular = np.asarray(grid.singular)[where]
    finite = full[np.isfinite(full)]
    vmax = float(finite.max()) if finite.size and finite.max() > 0 else 1.0

    yaw = np.rad2deg(grid.yaw)
    tilt = np.rad2deg(getattr(grid, spec.tilt))
    xe, ye = cell_edges(yaw), cell_edges(tilt)
    iz, ir, ip, _ = slices.neutral
    held = float(np.rad2deg(grid.pitch[ip] if spec.held == "pitch" else grid.roll[ir]))

    fig = Figure(figsize=(6.4, 5.0), layout="constrained")
    ax = fig.add_subplot()
    ax.set_facecolor("white")
    mesh = ax.pcolormesh(
        xe, ye, np.ma.masked_invalid(values), cmap=CMAP, vmin=0.0, vmax=vmax, shading="flat"
    )
    _cells(ax, singular, xe, ye, facecolor=SINGULAR_COLOUR, edgecolor="none", linewidth=0)
    shows = np.isfinite(values) | singular  # a colour to show through the hatching
    for colour, cells in (("none", shows), (UNREACHABLE_FACE, ~shows)):
        _cells(
            ax,
            unreachable & cells,
            xe,
            ye,
            facecolor=colour,
            edgecolor=UNREACHABLE_HATCH,
            hatch="///",
            linewidth=0,
        )
    ax.set_xlim(xe.min(), xe.max())
    ax.set_ylim(ye.min(), ye.max())
    ax.set_xlabel("yaw (°)")
    ax.set_ylabel(f"{spec.tilt} (°)")
    ax.set_title(
        f"({spec.panel}) {_NAME[spec.part]} index {_SYMBOL[spec.part]} over {spec.tilt} × yaw\n"
        f"at {spec.held} = {held:.3g}°, z = {float(grid.z[iz]):.3g} m",
        fontsize=11,
    )
    norm = "reachable" if grid.normalize_over == "reachable" else "non-singular"
    fig.colorbar(
        mesh, ax=ax, label=f"{_SYMBOL[spec.part]} = Π·Ω (normalised over the grid's {norm} poses)"
    )
    handles = [
        Patch(
            facecolor=UNREACHABLE_FACE,
            edgecolor=UNREACHABLE_HATCH,
            hatch="///",
            linewidth=0,
            label=f"outside a stroke limit ({int(unreachable.sum())})",
        ),
        Patch(facecolor=SINGULAR_COLOUR, label=f"singular ({int(singular.sum())})"),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncols=2, frameon=False)
    fig.savefig(path, dpi=dpi)


def plot_maps(grid: ManipulabilityGrid, slices: Slices, out: Path) -> list[str]:
    """Draws the four maps of Fig. 2 into the folder ``out``; returns their file names."""
    for spec in MAPS:
        plot_map(grid, spec, slices, out / spec.file)
    return [spec.file for spec in MAPS]
