"""A map of which actuator's stroke limit binds, with the margin's contours.

Each cell is coloured by the actuator of least stroke margin at that pose
(``ManipulabilityGrid.stroke_limits``; for the ``MechanismGrid`` of any
machine, the leg of least margin), and labelled contours of the margin
itself (mm) are drawn over it: the zero contour is the edge of the
reachable workspace, and a designer reads off which actuator to lengthen
and by how much.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from casing.grid import ManipulabilityGrid
from casing.mechanism import MechanismGrid
from casing.plot.maps import MapPlot, grid_data, grid_map, planes, shown

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

#: One colour per actuator (l1..l4, l5; a hexapod's l6).
COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:cyan")


def stroke_map(
    grid: ManipulabilityGrid | MechanismGrid,
    *,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    ax: Axes | None = None,
    levels: int = 6,
    title: str | None = None,
) -> MapPlot:
    """Draws the binding actuator over the axes ``x`` and ``y`` of ``grid``,
    with contours of the least stroke margin in mm (module docs).

    Parameters are those of :func:`casing.plot.grid_map` (``x``, ``y``,
    ``at``, ``ax``, ``title``); ``levels`` is the number of contour levels
    (the zero level is always drawn, dashed). ``grid`` needs its lengths and
    geometry (see ``ManipulabilityGrid.stroke_limits``), or is a
    ``MechanismGrid`` of ``manipulability_grid`` (its machine's legs).
    Returns the ``MapPlot`` of the binding actuator.
    """
    from matplotlib.colors import ListedColormap

    if isinstance(grid, MechanismGrid):
        if grid.machine is None:
            raise ValueError("stroke_map needs the grid's machine: a grid of manipulability_grid")
        names: tuple[str, ...] = grid.machine.names
    else:
        names = grid.stroke_limits().names
    n = len(names)
    out = grid_map(
        grid,
        "stroke_binding",
        x=x,
        y=y,
        at=at,
        ax=ax,
        scale=(-0.5, n - 0.5),
        cmap=ListedColormap(COLOURS[:n]),  # type: ignore[arg-type]
        label="actuator of least stroke margin",
        title=title or f"binding stroke limit over {y} × {x} (margin contours in mm)",
        legend=False,
    )
    if out.colorbar is not None:
        out.colorbar.set_ticks(np.arange(n), labels=list(names))
    src = grid_data(grid, "stroke_margin")
    plane, _ = planes(src.axes, x, y, at, src.neutral)
    margin_mm = plane(src.values["stroke_margin"]) * 1e3
    xs, ys = shown(x, src.axes[x]), shown(y, src.axes[y])
    axes: Any = out.axes
    if len(xs) > 1 and len(ys) > 1 and np.isfinite(margin_mm).any():
        lines = axes.contour(xs, ys, margin_mm, levels=levels, colors="k", linewidths=0.7)
        axes.clabel(lines, fontsize=7, fmt="%.0f")
        if margin_mm.min() < 0 < margin_mm.max():
            axes.contour(xs, ys, margin_mm, levels=[0.0], colors="k", linewidths=1.6)
    return out
