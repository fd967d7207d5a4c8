"""A manipulability ellipsoid on a 3-D matplotlib axes (``Ellipsoid.plot``).

The axes are fitted to the ellipsoid, not to a cube around its longest
semi-axis: each coordinate's limits are the ellipsoid's extent along it
(``±√Σ_j (σ_j U_ij)²``) with a margin, and the box aspect follows the
limits, so the ellipsoid fills the axes at its true proportions. Panels
that should compare pass the same ``limits``.

This module uses no other module of casing (the oscillator's
``Ellipsoid.plot`` calls it); matplotlib is imported when a plot is drawn.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

#: Labels and unit of each part's space: the velocity ellipsoids' and the
#: force ellipsoids' (``casing.force_ellipsoid``).
AXIS_LABELS: dict[str, tuple[str, str, str, str]] = {
    "trans": ("$v_x$", "$v_y$", "$v_z$", "m/s"),
    "rot": ("$ω_x$", "$ω_y$", "$ω_z$", "rad/s"),
    "force": ("$F_x$", "$F_y$", "$F_z$", "N"),
    "torque": ("$τ_x$", "$τ_y$", "$τ_z$", "N·m"),
}
COLOURS: dict[str, str] = {
    "trans": "tab:blue",
    "rot": "tab:orange",
    "force": "tab:green",
    "torque": "tab:purple",
}

#: Room around the ellipsoid, as a fraction of its extent.
MARGIN = 0.08


class EllipsoidLike(Protocol):
    """What is drawn of an ellipsoid (``casing.Ellipsoid``)."""

    @property
    def semi_axes(self) -> NDArray[np.float64]: ...
    @property
    def directions(self) -> NDArray[np.float64]: ...
    @property
    def singular(self) -> bool | NDArray[np.bool_]: ...
    @property
    def part(self) -> str: ...

    def surface(self, n: int = 24) -> tuple[NDArray[np.float64], ...]: ...


@dataclass(frozen=True, eq=False)
class EllipsoidPlot:
    """What :func:`plot_ellipsoid` drew.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : mpl_toolkits.mplot3d.Axes3D
    limits : ndarray, shape (3,)
        The half-widths of the axes along x, y and z (the part's unit).
    """

    figure: Figure
    axes: Any
    limits: NDArray[np.float64]


def _check_one(ellipsoid: EllipsoidLike) -> None:
    if np.shape(ellipsoid.semi_axes) != (3,):
        raise ValueError(
            "plot one ellipsoid at a time: this holds "
            f"{np.shape(ellipsoid.semi_axes)[:-1]} poses; take one first, e.g. e[0]"
        )


def extent(ellipsoid: EllipsoidLike) -> NDArray[np.float64]:
    """Half-widths of the ellipsoid's bounding box along x, y, z:
    ``√Σ_j (σ_j U_ij)²`` (NaN for a singular pose)."""
    scaled = ellipsoid.directions * ellipsoid.semi_axes
    out: NDArray[np.float64] = np.sqrt(np.sum(scaled**2, axis=1))
    return out


def fitted_limits(ellipsoids: list[EllipsoidLike]) -> NDArray[np.float64]:
    """Half-widths that hold every (non-singular) ellipsoid of the list, with
    the margin; ones where none is drawable."""
    for e in ellipsoids:
        _check_one(e)
    boxes = [extent(e) for e in ellipsoids if not e.singular]
    if not boxes:
        return np.ones(3)
    half = np.max(boxes, axis=0) * (1.0 + MARGIN)
    # a degenerate direction still gets a visible (thin) axis
    floor = 0.05 * float(half.max()) if half.max() > 0 else 1.0
    out: NDArray[np.float64] = np.maximum(half, floor)
    return out


def plot_ellipsoid(
    ellipsoid: EllipsoidLike,
    ax: Any = None,
    *,
    limits: ArrayLike | None = None,
    colour: str | None = None,
    alpha: float = 0.35,
    principal_axes: bool = True,
    n: int = 32,
    title: str | None = None,
) -> EllipsoidPlot:
    """Draws ``ellipsoid`` about the origin of its velocity space.

    Parameters
    ----------
    ellipsoid : casing.Ellipsoid
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Where to draw (default: a new figure of one 3-D axes, made without
        pyplot).
    limits : array_like, shape (3,) or scalar, optional
        Half-widths of the axes (the part's unit); default fitted to this
        ellipsoid (module docs).
    colour : str, optional
        Surface colour (default blue for ``trans``, orange for ``rot``).
    alpha : float
        Surface opacity.
    principal_axes : bool
        Draw the semi-axes ``σ_j U_j`` as black lines.
    n : int
        Surface points per direction (see ``Ellipsoid.surface``).
    title : str, optional
        Axes title (default: the semi-axes).

    Returns
    -------
    EllipsoidPlot
    """
    from matplotlib.ticker import MaxNLocator

    _check_one(ellipsoid)
    if ax is None:
        from matplotlib.figure import Figure

        fig = Figure(figsize=(5.0, 5.0), layout="constrained")
        ax = fig.add_subplot(projection="3d")
    part = ellipsoid.part
    xl, yl, zl, unit = AXIS_LABELS.get(part, ("x", "y", "z", ""))
    half = fitted_limits([ellipsoid]) if limits is None else np.broadcast_to(limits, (3,))
    half = np.asarray(half, dtype=np.float64)
    ax.set_xlim(-half[0], half[0])
    ax.set_ylim(-half[1], half[1])
    ax.set_zlim(-half[2], half[2])
    ax.set_box_aspect(tuple(half / half.max()), zoom=0.85)
    for axis, label in ((ax.xaxis, xl), (ax.yaxis, yl), (ax.zaxis, zl)):
        axis.set_major_locator(MaxNLocator(4))
        # the padding keeps the label clear of its tick labels
        axis.set_label_text(f"{label} ({unit})" if unit else label)
        axis.labelpad = 12
    ax.tick_params(labelsize=7, pad=2)
    if ellipsoid.singular:
        ax.set_title(title or "singular pose: no ellipsoid", fontsize=9)
        return EllipsoidPlot(ax.figure, ax, half)
    x, y, z = ellipsoid.surface(n)
    ax.plot_surface(x, y, z, color=colour or COLOURS.get(part, "tab:blue"), alpha=alpha, lw=0)
    if principal_axes:
        for j in range(3):
            a = ellipsoid.semi_axes[j] * ellipsoid.directions[:, j]
            ax.plot([-a[0], a[0]], [-a[1], a[1]], [-a[2], a[2]], color="k", linewidth=1)
    if title is None:
        sv = ", ".join(f"{s:.3g}" for s in ellipsoid.semi_axes)
        title = f"σ = ({sv}) {unit}"
    ax.set_title(title, fontsize=9)
    return EllipsoidPlot(ax.figure, ax, half)
