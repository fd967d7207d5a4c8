"""The ellipsoid pictures of a mechanism report (``casing report`` of a
hexapod, a 3-RPS or any machine file): as the oscillator's
(``casing.report.ellipsoids``), over the machine's own task.

One PNG per part, ``ellipsoids_trans.png`` and ``ellipsoids_rot.png``: the
translational ellipsoid of ``J'_T`` (velocities of the platform origin,
m/s) or the rotational one of ``J'_R`` (angular velocities, rad/s) at the
report's slice pose and at the grid's best and worst pose of the part's
index (as ``summary.json`` names them), each drawn by
``casing.plot.plot_ellipsoid`` about the origin of its velocity space with
its principal axes; the three panels share their axis limits. Each title
gives the pose in the task's own coordinates and units (m, degrees).

matplotlib is imported only inside the drawing function (the oscillator's
``casing.report.ellipsoids.draw_panels``, shared).
"""

from __future__ import annotations

from functools import partial
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from casing.manipulability import Ellipsoid, ellipsoid
from casing.mechanism import Mechanism, MechanismGrid
from casing.report.ellipsoids import Panel, draw_panels

#: The files, by part.
ELLIPSOID_FILES: dict[str, str] = {"trans": "ellipsoids_trans.png", "rot": "ellipsoids_rot.png"}
_SYMBOL = {"trans": "$M_T$", "rot": "$M_R$"}  # as the oscillator's panels


def _index_of(grid: MechanismGrid, part: str, best: bool) -> tuple[int, ...] | None:
    """The grid index of the part's largest (``best``) or smallest finite
    index (the first in C order on a tie), None when there is none."""
    index = np.asarray(getattr(grid, part).index)
    finite = np.isfinite(index)
    if not finite.any():
        return None
    flat = np.where(finite, index, -np.inf if best else np.inf)
    k = int(np.argmax(flat) if best else np.argmin(flat))
    return tuple(int(i) for i in np.unravel_index(k, index.shape))


def mechanism_panels(grid: MechanismGrid, part: str, held: dict[str, float]) -> list[Panel]:
    """The slice's (``held``: one value per task coordinate, m, rad), best
    and worst panels of ``part``."""
    index = np.asarray(getattr(grid, part).index)
    symbol = _SYMBOL[part]
    axes = list(grid.axes.values())

    def at(i: tuple[int, ...] | None, title: str) -> Panel:
        if i is None:
            return Panel(title, None, None)
        m = float(index[i])
        pose = np.array([float(a[k]) for a, k in zip(axes, i, strict=True)])
        return Panel(title, pose, m if np.isfinite(m) else None)

    near = tuple(
        int(np.argmin(np.abs(a - held[name]))) for name, a in grid.axes.items()
    )  # the slice, on the grid
    reachable = bool(np.asarray(grid.reachable)[near])
    return [
        at(near, "slice pose" if reachable else "slice pose (outside a stroke limit)"),
        at(_index_of(grid, part, True), f"best {symbol}"),
        at(_index_of(grid, part, False), f"worst {symbol}"),
    ]


def pose_text(machine: Mechanism, pose: NDArray[np.float64]) -> str:
    """``x 0 m, roll 5°, ...`` over the task's coordinates (three significant digits)."""
    parts = []
    for name, unit, v in zip(machine.coordinates, machine.units, pose, strict=True):
        parts.append(f"{name} {np.rad2deg(v):.3g}°" if unit == "rad" else f"{name} {v:.3g} {unit}")
    text = ", ".join(parts)
    if len(parts) > 4:  # two lines for a hexapod's six
        half = (len(parts) + 1) // 2
        text = ", ".join(parts[:half]) + "\n" + ", ".join(parts[half:])
    return text


def plot_mechanism_ellipsoids(
    machine: Mechanism,
    part: str,
    panels: list[Panel],
    path: Path,
    *,
    constraint: str | None = None,
    dpi: int = 100,
) -> None:
    """Draws ``part``'s ellipsoids at the poses of ``panels`` side by side
    to ``path`` (PNG), as the oscillator's report draws its own (a taller
    panel: a hexapod's pose takes two lines)."""
    ells: list[Ellipsoid | None] = [
        None if p.pose is None else ellipsoid(machine, p.pose, part, constraint or "exact")  # type: ignore[arg-type]
        for p in panels
    ]
    draw_panels(
        part, panels, ells, partial(pose_text, machine), path, size=(4.6, 5.4), top=0.80, dpi=dpi
    )
