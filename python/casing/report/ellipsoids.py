"""Pictures of the manipulability ellipsoids at the neutral, best and worst pose.

One PNG per part: the translational ellipsoid of ``J'_T`` (velocities of C,
m/s) at the neutral pose and at the best and worst M_T pose, or the rotational
one of ``J'_R`` (angular velocities, rad/s) at the neutral, best and worst M_R
pose, each drawn by ``casing.plot.plot_ellipsoid`` about the origin of its
velocity space with its principal axes (``σ_j U_j``). The three panels share
their axis limits, fitted to the bounding boxes of the ellipsoids shown (not
to a cube around the longest semi-axis), so sizes compare and the ellipsoids
fill their axes.

matplotlib is imported only inside the drawing functions. Figures are drawn on
matplotlib's Agg canvas without pyplot, so the caller's backend is left alone.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid
from casing.kinematics import Constraint
from casing.manipulability import Ellipsoid, Part, ellipsoid
from casing.plot.ellipsoid import AXIS_LABELS, fitted_limits, plot_ellipsoid
from casing.report.slices import GridIndex
from casing.report.summary import extreme

_SYMBOL = {"trans": "$M_T$", "rot": "$M_R$"}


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
    """The slice's, best and worst panels of ``part`` (best and worst as in the summary)."""
    index = np.asarray(getattr(grid, part).index)
    symbol = _SYMBOL[part]

    def panel(title: str, at: GridIndex | None) -> Panel:
        if at is None:
            return Panel(title, None, None)
        m = float(index[at])
        return Panel(title, grid.pose(at), m if np.isfinite(m) else None)

    reachable = bool(np.asarray(grid.reachable)[neutral])
    return [
        panel("slice pose" if reachable else "slice pose (outside a stroke limit)", neutral),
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
    ells: list[Ellipsoid | None] = [
        None if p.pose is None else ellipsoid(geometry, p.pose, part, constraint) for p in panels
    ]
    draw_panels(part, panels, ells, _pose_text, path, dpi=dpi)


def draw_panels(
    part: str,
    panels: list[Panel],
    ells: list[Ellipsoid | None],
    pose_text: Callable[[NDArray[np.float64]], str],
    path: Path,
    *,
    size: tuple[float, float] = (4.4, 5.0),
    top: float = 0.84,
    dpi: int = 100,
) -> None:
    """The figure of ``plot_ellipsoids`` (the oscillator's) and of a
    mechanism report's: one 3-D panel per ellipsoid (None: no pose), titled
    with its panel's title, ``pose_text(pose)``, the part's index M,
    σ3/σ1 and the semi-axes; ``size`` is a panel's (width, height) in
    inches and ``top`` the figure fraction above the panels (for the
    titles), saved as a PNG."""
    from matplotlib.figure import Figure

    # one set of limits fitted to every ellipsoid shown, so sizes compare
    limits = fitted_limits([e for e in ells if e is not None])

    fig = Figure(figsize=(size[0] * len(panels), size[1]))
    fig.subplots_adjust(left=0.03, right=0.95, bottom=0.04, top=top, wspace=0.18)
    for k, (panel, ell) in enumerate(zip(panels, ells, strict=True)):
        # mpl_toolkits.mplot3d has no type information: Axes3D is Any here
        ax: Any = fig.add_subplot(1, len(panels), k + 1, projection="3d")
        if panel.pose is None or ell is None:
            ax.set_title(f"{panel.title}\nno pose in the normalisation set", fontsize=9)
            ax.set_axis_off()
            continue
        head = f"{panel.title}\n{pose_text(panel.pose)}"
        if ell.singular:
            plot_ellipsoid(ell, ax, limits=limits, title=f"{head}\nsingular pose: no ellipsoid")
            continue
        sv = ", ".join(f"{s:.3g}" for s in ell.semi_axes)
        m = "n/a" if panel.index is None else f"{panel.index:.3g}"
        iso = ell.semi_axes[2] / ell.semi_axes[0]
        unit = AXIS_LABELS[part][3]
        title = f"{head}\n{_SYMBOL[part]} = {m}, σ3/σ1 = {iso:.3g}\nσ = ({sv}) {unit}"
        plot_ellipsoid(ell, ax, limits=limits, title=title)
    fig.savefig(path, dpi=dpi)
