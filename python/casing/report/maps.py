"""The four maps of the paper's Fig. 2, and the stroke-limit map, as PNG files.

Each Fig. 2 map shows a part's combined index ``M`` (M_R or M_T) of the
grid, over yaw (horizontal) and roll or pitch (vertical), in degrees, at the
report's slice (by default the middle of each axis: for the default
workspace the neutral height with the other tilt angle at 0; see
``casing.report.slices``), which every title gives, drawn by
``casing.plot.grid_map``. The values are the grid's: normalised over the
whole 4-D grid, not over the slice, so the maps, the summary and the
NetCDF file agree. With ``scale="grid"`` (default) both maps of a part
share one colour scale, the part's range over the grid, so their colours
compare; with ``scale="slice"`` each map spans
its own values, for the detail of a slice that uses a narrow part of the
grid's range. Labelled contours are drawn on every map.

Poses outside a stroke limit are hatched grey (with ``normalize_over="all"``
their colour shows through the hatching); singular poses are red. The legend
counts both in the slice.

``stroke_limits.png`` shows which actuator's stroke limit binds, with the
margin's contours (``casing.plot.stroke_map``), over roll × yaw and pitch ×
yaw at the same slices.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from casing.grid import ManipulabilityGrid
from casing.plot import grid_map, stroke_map
from casing.report.files import MAPS, STROKE_PNG, MapSpec
from casing.report.slices import Slices, slice_text, slice_values

MapScale = Literal["grid", "slice"]
#: The colour scales of ``casing report --map-scale``.
MAP_SCALES: tuple[str, ...] = ("grid", "slice")

_SYMBOL = {"trans": "$M_T$", "rot": "$M_R$"}
_NAME = {"trans": "translational", "rot": "rotational"}


def held_values(grid: ManipulabilityGrid, slices: Slices) -> dict[str, float]:
    """The slice's values of every axis (m, rad)."""
    return slice_values(grid, slices)


def plot_map(
    grid: ManipulabilityGrid,
    spec: MapSpec,
    slices: Slices,
    path: Path,
    *,
    scale: MapScale = "grid",
    dpi: int = 100,
) -> None:
    """Draws one map of Fig. 2 to ``path`` (PNG)."""
    at = held_values(grid, slices)
    norm = "reachable" if grid.normalize_over == "reachable" else "non-singular"
    sym = _SYMBOL[spec.part]
    plot = grid_map(
        grid,
        f"{spec.part}.index",
        x="yaw",
        y=spec.tilt,
        at=at,
        scale=scale,
        contours=True,
        label=f"{sym} = Π·Ω (normalised over the grid's {norm} poses)",
        title=(
            f"({spec.panel}) {_NAME[spec.part]} index {sym} over {spec.tilt} × yaw\n"
            f"at {slice_text(at, ('z', spec.held))} (the report's slice)"
        ),
    )
    plot.figure.savefig(path, dpi=dpi)


def stroke_limits_figure(grid: ManipulabilityGrid, slices: Slices) -> Any:
    """The binding stroke limit over roll × yaw and pitch × yaw at the slice."""
    from matplotlib.figure import Figure

    at = held_values(grid, slices)
    fig = Figure(figsize=(12.4, 5.0), layout="constrained")
    for ax, tilt in zip(fig.subplots(1, 2), ("roll", "pitch"), strict=True):
        held = "pitch" if tilt == "roll" else "roll"
        stroke_map(
            grid,
            x="yaw",
            y=tilt,
            at=at,
            ax=ax,
            title=f"binding stroke limit over {tilt} × yaw at {slice_text(at, ('z', held))}\n"
            "(least margin, mm, as contours)",
        )
    return fig


def plot_stroke_limits(
    grid: ManipulabilityGrid, slices: Slices, path: Path, *, dpi: int = 100
) -> None:
    """Draws the binding stroke limit over roll × yaw and pitch × yaw to ``path`` (PNG)."""
    stroke_limits_figure(grid, slices).savefig(path, dpi=dpi)


def plot_maps(
    grid: ManipulabilityGrid, slices: Slices, out: Path, *, scale: MapScale = "grid"
) -> list[str]:
    """Draws the four maps of Fig. 2 and the stroke-limit map into the folder
    ``out``; returns their file names."""
    for spec in MAPS:
        plot_map(grid, spec, slices, out / spec.file, scale=scale)
    plot_stroke_limits(grid, slices, out / STROKE_PNG)
    return [spec.file for spec in MAPS] + [STROKE_PNG]
