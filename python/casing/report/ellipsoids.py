"""Pictures of the manipulability ellipsoids at the neutral, best and worst pose.

One PNG per part: the translational ellipsoid of ``J'_T`` (velocities of C,
m/s) at the neutral pose and at the best and worst M_T pose, or the rotational
one of ``J'_R`` (angular velocities, rad/s) at the neutral, best and worst M_R
pose. The three panels share their axis limits, so sizes compare; each
ellipsoid is drawn about the origin of its velocity space with its principal
axes (``σ_j U_j``).

matplotlib is imported only inside the drawing functions. Figures are drawn on
matplotlib's Agg canvas without pyplot, so the caller's backend is left alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid
from casing.kinematics import Constraint
from casing.manipulability import Ellipsoid, Part, ellipsoid
from casing.report.slices import GridIndex
from casing.report.summary import extreme

_COLOUR = {"trans": "tab:blue", "rot": "tab:orange"}
_SYMBOL = {"trans": "$M_T$", "rot": "$M_R$"}
_AXES = {"trans": ("$v_x$", "$v_y$", "$v_z$", "m/s"), "rot": ("$ω_x$", "$ω_y$", "$ω_z$", "rad/s")}


@dataclass(frozen=True)
class Panel:
    """One panel: a title and a pose (m, rad), or None when there is no such pose.

    Attributes
    ----------
    title : str
        e.g. ``"best M_T"``.
    pose : ndarray of shape (4,) or None
    index : float or None
        The part's combined index at the pose (shown in the title).
    """

    title: str
    pose: NDArray[np.float64] | None
    index: float | None


def panels(grid: ManipulabilityGrid, part: Part, neutral: GridIndex) -> list[Panel]:
    """The neutral, best and worst panels of ``part`` (best and worst as in the summary)."""
    index = np.asarray(getattr(grid, part).index)
    symbol = _SYMBOL[part]

    def panel(title: str, at: GridIndex | None) -> Panel:
        if at is None:
            return Panel(title, None, None)
        m = float(index[at])
        return Panel(title, grid.pose(at), m if np.isfinite(m) else None)

    reachable = bool(np.asarray(grid.reachable)[neutral])
    return [
        panel("neutral pose" if reachable else "neutral pose (outside a stroke limit)", neutral),
        panel(f"best {symbol}", extreme(grid, part, "max")),
        panel(f"worst {symbol}", extreme(grid, part, "min")),
    ]


def _pose_text(pose: NDArray[np.float64]) -> str:
    z = float(pose[0])
    r, p, y = (float(a) for a in np.rad2deg(pose[1:]))
    return f"z {z:.3g} m, roll {r:.3g}°, pitch {p:.3g}°, yaw {y:.3g}°"


def plot_ellipsoids(
    geometry: Geometry,
    part: Part,
    panels: list[Panel],
    path: Path,
    *,
    constraint: Constraint = "exact",
    dpi: int = 100,
) -> None:
    """Draws ``part``'s ellipsoids at the poses of ``panels`` side by side to ``path`` (PNG)."""
    from matplotlib.figure import Figure

    ells: list[Ellipsoid | None] = [
        None if p.pose is None else ellipsoid(geometry, p.pose, part, constraint) for p in panels
    ]
    sizes = [float(e.semi_axes.max()) for e in ells if e is not None and not e.singular]
    lim = 1.1 * max(sizes) if sizes else 1.0
    xl, yl, zl, unit = _AXES[part]

    fig = Figure(figsize=(4.4 * len(panels), 5.0))
    fig.subplots_adjust(left=0.02, right=0.97, bottom=0.02, top=0.84, wspace=0.12)
    for k, (panel, ell) in enumerate(zip(panels, ells, strict=True)):
        # mpl_toolkits.mplot3d has no type information: Axes3D is Any here
        ax: Any = fig.add_subplot(1, len(panels), k + 1, projection="3d")
        ax.set_xlim(-lim, lim)
        ax.set_ylim(-lim, lim)
        ax.set_zlim(-lim, lim)
        ax.set_box_aspect((1.0, 1.0, 1.0), zoom=0.82)
        ax.set_xlabel(f"{xl} ({unit})")
        ax.set_ylabel(f"{yl} ({unit})")
        ax.set_zlabel(f"{zl} ({unit})")
        ax.tick_params(labelsize=7)
        if panel.pose is None or ell is None:
            ax.set_title(f"{panel.title}\nno pose in the normalisation set", fontsize=9)
            continue
        head = f"{panel.title}\n{_pose_text(panel.pose)}"
        if ell.singular:
            ax.set_title(f"{head}\nsingular pose: no ellipsoid", fontsize=9)
            continue
        x, y, z = ell.surface(32)
        ax.plot_surface(x, y, z, color=_COLOUR[part], alpha=0.35, linewidth=0)
        for j in range(3):
            a = ell.semi_axes[j] * ell.directions[:, j]
            ax.plot([-a[0], a[0]], [-a[1], a[1]], [-a[2], a[2]], color="k", linewidth=1)
        sv = ", ".join(f"{s:.3g}" for s in ell.semi_axes)
        m = "n/a" if panel.index is None else f"{panel.index:.3g}"
        iso = ell.semi_axes[2] / ell.semi_axes[0]
        ax.set_title(
            f"{head}\n{_SYMBOL[part]} = {m}, σ3/σ1 = {iso:.3g}\nσ = ({sv}) {unit}", fontsize=9
        )
    fig.savefig(path, dpi=dpi)
