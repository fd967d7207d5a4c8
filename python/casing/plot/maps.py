"""Maps of a grid field over two of the grid's axes (the paper's Fig. 2 and more).

``grid_map`` takes a ``ManipulabilityGrid``, the ``MechanismGrid`` of any
machine (a hexapod's ``x``, ``y``, ... axes) or their ``to_xarray()`` Dataset,
a field (``"rot.index"``, ``"trans.volume"``, ``"stroke_margin"``, ... or
the Dataset's name ``"rot_index"``), the two axes to show, and where to hold
the others (the grid value nearest to each; default the neutral pose, and
the middle of an l5 axis). Angles are shown in degrees. Poses outside a
stroke limit are hatched grey (their colour, where they have one, shows
through); singular poses are red; the legend counts both.

The colour scale: ``scale="grid"`` (default) spans the field's finite
values over the whole grid, so maps of one grid compare; ``"slice"`` spans
the map's own values, so a map that uses a narrow part of the grid's range
shows its detail; a pair ``(vmin, vmax)`` fixes it. ``contours=True`` (or a
number of levels, or the levels) draws labelled contour lines.

matplotlib is imported only when a map is drawn; without ``ax``, the figure
is made without pyplot, so the caller's backend is left alone.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from casing._arrays import TILT_SUSPECT, TURN_SUSPECT, check_angle, warn_unit
from casing._display import describe_array
from casing._display import text as text_repr
from casing.geometry import NEUTRAL_POSE
from casing.grid import ManipulabilityGrid
from casing.mechanism import MechanismGrid

if TYPE_CHECKING:  # pragma: no cover
    import xarray
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

UNREACHABLE_FACE = "0.85"
UNREACHABLE_HATCH = "0.45"
SINGULAR_COLOUR = "tab:red"
CMAP = "viridis"
#: Contour levels of ``contours=True``.
CONTOUR_LEVELS = 6

AXES = ("z", "roll", "pitch", "yaw", "l5")
#: Every axis a grid of any machine may have (a mechanism's task coordinates).
TASK_AXES = ("x", "y", "z", "roll", "pitch", "yaw", "l5")
_ANGLES = ("roll", "pitch", "yaw")
_NEUTRAL = dict(zip(AXES[:4], NEUTRAL_POSE, strict=True))

Scale = Literal["grid", "slice"] | tuple[float, float]


@dataclass(frozen=True)
class GridData:
    """What a map reads of a grid or of its Dataset.

    Attributes
    ----------
    axes : dict of str to ndarray
        The grid axes in order (m, rad).
    values : dict of str to ndarray
        The field asked for, by name, over the grid.
    reachable, singular : ndarray of bool or None
    normalize_over : str
    neutral : dict of str to float or None
        Where an axis not shown is held by default (None: the oscillator's
        neutral pose); an axis it leaves out is held at its middle.
    """

    axes: dict[str, NDArray[np.float64]]
    values: dict[str, NDArray[Any]]
    reachable: NDArray[np.bool_] | None
    singular: NDArray[np.bool_] | None
    normalize_over: str
    neutral: dict[str, float] | None = None
    #: What the hatched cells are, in the legend (``~reachable``).
    outside: str = "outside a stroke limit"


def mechanism_neutral(axes: Mapping[str, object]) -> dict[str, float]:
    """A mechanism grid's default holds: 0 on every axis but ``z`` (held at
    its middle: the machine's height has no neutral value here)."""
    return {n: 0.0 for n in axes if n != "z"}


def _mechanism_data(data: MechanismGrid, field: str) -> GridData:
    axes = {a: np.asarray(v) for a, v in data.axes.items()}
    value: Any
    if field in ("stroke_margin", "stroke_binding"):
        if data.machine is None:
            raise ValueError(f"field {field!r} needs the grid's machine (its strokes)")
        st = data.machine.stroke
        margins = np.minimum(data.lengths - st[:, 0], st[:, 1] - data.lengths)
        bad = np.isnan(margins).all(axis=-1)
        filled = np.where(np.isnan(margins), np.inf, margins)
        if field == "stroke_margin":
            value = np.where(bad, np.nan, filled.min(axis=-1))
        else:
            value = np.where(bad, -1, filled.argmin(axis=-1)).astype(np.int8)
    elif field in (data.capability or {}):
        value = (data.capability or {})[field]
    elif "." in field:
        part, name = field.split(".", 1)
        value = getattr(getattr(data, part, None), name, None) if part in ("trans", "rot") else None
    else:
        value = data.__dict__.get(field) if field in ("reachable", "singular", "solved") else None
    if not isinstance(value, np.ndarray) or value.shape != tuple(map(len, axes.values())):
        raise ValueError(f"field {field!r} is not a scalar field of this grid")
    return GridData(
        axes,
        {field: value},
        data.reachable,
        data.singular,
        data.normalize_over,
        mechanism_neutral(axes),
    )


def grid_data(
    data: ManipulabilityGrid | MechanismGrid | xarray.Dataset | GridData, field: str
) -> GridData:
    """The axes, ``field`` and the flags of a grid or its Dataset (a
    ``GridData`` as it is: what ``casing.plot.capability_map`` draws)."""
    if isinstance(data, GridData):
        if field not in data.values:
            raise ValueError(f"field {field!r} is not a field of this map's data")
        return data
    if isinstance(data, MechanismGrid):
        return _mechanism_data(data, field)
    if isinstance(data, ManipulabilityGrid):
        axes = {a: np.asarray(getattr(data, a)) for a in AXES[:4]}
        if data.l5 is not None and data.l5.ndim == 1:
            axes["l5"] = np.asarray(data.l5)
        value: Any
        if field in ("stroke_margin", "stroke_binding"):
            limits = data.stroke_limits()
            value = limits.margin if field == "stroke_margin" else limits.binding
        elif field in (data.capability or {}):
            value = (data.capability or {})[field]
        elif "." in field:
            part, name = field.split(".", 1)
            value = getattr(getattr(data, part, None), name, None)
        else:
            value = getattr(data, field, None)
        if not isinstance(value, np.ndarray) or value.shape != tuple(map(len, axes.values())):
            raise ValueError(f"field {field!r} is not a scalar field of this grid")
        return GridData(axes, {field: value}, data.reachable, data.singular, data.normalize_over)
    name = field.replace(".", "_")
    if name not in data.data_vars:
        raise ValueError(f"field {field!r} is not a variable of this Dataset")
    var = data[name]
    dims = tuple(str(d) for d in var.dims)
    if not set(dims) <= set(TASK_AXES):
        raise ValueError(f"field {field!r} is not a scalar field (dims {dims})")
    axes = {d: np.asarray(data[d].values, dtype=np.float64) for d in dims}
    flags = {
        f: np.asarray(data[f].transpose(*dims).values, dtype=bool) if f in data.data_vars else None
        for f in ("reachable", "singular")
    }
    return GridData(
        axes,
        {field: np.asarray(var.values)},
        flags["reachable"],
        flags["singular"],
        str(data.attrs.get("normalize_over", "reachable")),
        mechanism_neutral(axes) if "kind" in data.attrs else None,
    )


def nearest(axis: NDArray[np.float64], value: float) -> int:
    """Index of the value of ``axis`` nearest to ``value`` (the first on a tie)."""
    return int(np.argmin(np.abs(np.asarray(axis) - value)))


def held_index(
    axes: Mapping[str, NDArray[np.float64]],
    x: str,
    y: str,
    at: Mapping[str, float] | None,
    neutral: Mapping[str, float] | None = None,
) -> dict[str, int]:
    """The index held on every axis but ``x`` and ``y``: nearest to ``at[name]``
    (m, rad), else to ``neutral[name]`` (default the oscillator's neutral
    pose), else the axis's middle (an l5 axis)."""
    home = _NEUTRAL if neutral is None else neutral
    given = dict(at or {})
    unknown = sorted(set(given) - set(axes))
    if unknown:
        raise ValueError(f"at: {unknown[0]!r} is not an axis of the grid ({', '.join(axes)})")
    out = {}
    for name, values in axes.items():
        if name in (x, y):
            continue
        if name in given:
            out[name] = _held(name, values, float(given[name]))
        elif name in home:
            out[name] = nearest(values, home[name])
        else:
            out[name] = len(values) // 2
    return out


def _held(name: str, axis: NDArray[np.float64], value: float) -> int:
    """The index of ``at[name]`` on its axis; a ``UnitWarning`` when an angle
    looks like degrees, or when the value is off the grid by more than half
    a step (the map is then drawn at the nearest grid value, which it says)."""
    if name in _ANGLES:
        check_angle(
            f"at[{name!r}]", np.array([value]), TURN_SUSPECT if name == "yaw" else TILT_SUSPECT
        )
    i = nearest(axis, value)
    a = np.asarray(axis, dtype=np.float64)
    step = float(np.min(np.abs(np.diff(a)))) if a.size > 1 else 0.0
    off = abs(float(a[i]) - value)
    if off > step / 2 + 1e-9 * max(1.0, abs(value)):
        unit = "rad" if name in _ANGLES else "m"
        warn_unit(
            f"at[{name!r}] = {value:.6g} {unit} is off the grid (its {name} axis spans "
            f"[{a.min():.6g}, {a.max():.6g}] {unit}, step {step:.3g}); the map is drawn at the "
            f"nearest grid value {float(a[i]):.6g} {unit}"
        )
    return i


def planes(
    axes: Mapping[str, NDArray[np.float64]],
    x: str,
    y: str,
    at: Mapping[str, float] | None,
    neutral: Mapping[str, float] | None = None,
) -> tuple[Callable[[NDArray[Any]], NDArray[Any]], dict[str, int]]:
    """``(plane, held)``: ``plane(a)`` is the map of a grid array ``a``, rows
    along ``y``; ``held`` the index held on every other axis (``neutral``
    as in ``held_index``)."""
    for name in (x, y):
        if name not in axes:
            raise ValueError(f"{name!r} is not an axis of the grid ({', '.join(axes)})")
    if x == y:
        raise ValueError(f"x and y must be two different axes, got {x!r} twice")
    held = held_index(axes, x, y, at, neutral)
    names = list(axes)
    where = tuple(slice(None) if n in (x, y) else held[n] for n in names)
    transpose = names.index(y) > names.index(x)

    def plane(a: NDArray[Any]) -> NDArray[Any]:
        out = np.asarray(a[where])
        return out.T if transpose else out

    return plane, held


def cell_edges(centres: NDArray[np.float64]) -> NDArray[np.float64]:
    """Cell edges around grid values: midpoints, the ends extended by half a step.

    A single value gets a cell of ±0.5 around it.
    """
    c = np.asarray(centres, dtype=np.float64)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = (c[1:] + c[:-1]) / 2
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int, int]]:
    """``(row, first, last + 1)`` for each run of True cells along the rows of ``mask``."""
    out = []
    for r, row in enumerate(mask):
        padded = np.concatenate([[False], row, [False]]).astype(np.int8)
        d = np.diff(padded)
        starts, ends = np.flatnonzero(d == 1), np.flatnonzero(d == -1)
        out += [(r, int(a), int(b)) for a, b in zip(starts, ends, strict=True)]
    return out


def cells(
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


def axis_label(name: str) -> str:
    """``"roll (°)"``, ``"z (m)"``."""
    return f"{name} (°)" if name in _ANGLES else f"{name} (m)"


def shown(name: str, values: NDArray[np.float64]) -> NDArray[np.float64]:
    """An axis's values as shown: degrees for the angles."""
    return np.rad2deg(values) if name in _ANGLES else np.asarray(values)


@dataclass(frozen=True, eq=False)
class MapPlot:
    """What :func:`grid_map` drew.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
    axes : matplotlib.axes.Axes
    mesh : matplotlib.collections.QuadMesh
    colorbar : matplotlib.colorbar.Colorbar or None
    values : ndarray, shape (len(y), len(x))
        The map's values (rows along ``y``).
    held : dict of str to float
        The value each other axis is held at (m, rad).
    unreachable, singular : int
        Cells of the map outside a stroke limit, and singular.
    """

    figure: Figure
    axes: Axes
    mesh: Any
    colorbar: Any
    values: NDArray[Any]
    held: dict[str, float]
    unreachable: int
    singular: int

    def __repr__(self) -> str:
        held = ", ".join(
            f"{n} = {float(shown(n, np.array(v))):.4g}{'°' if n in _ANGLES else ' m'}"
            for n, v in self.held.items()
        )
        lines = [
            ("values", describe_array(np.asarray(self.values))),
            ("held", held or "-"),
            ("unreachable", f"{self.unreachable} cells"),
            ("singular", f"{self.singular} cells"),
        ]
        return text_repr(f"MapPlot {self.values.shape}: {self.axes.get_title()!r}"[:120], lines)


def _scale(scale: object, full: NDArray[Any], values: NDArray[Any]) -> tuple[float, float]:
    if isinstance(scale, str) and scale in ("grid", "slice"):
        over = full if scale == "grid" else values
        finite = over[np.isfinite(over)]
        if finite.size == 0:
            return 0.0, 1.0
        lo, hi = float(finite.min()), float(finite.max())
        return (lo, hi) if hi > lo else (lo - 0.5, hi + 0.5)
    if isinstance(scale, (tuple, list)) and len(scale) == 2:
        lo, hi = (float(v) for v in scale)
        if np.isfinite(lo) and np.isfinite(hi) and lo < hi:
            return lo, hi
    raise ValueError(
        f"scale must be 'grid', 'slice' or (vmin, vmax) with vmin < vmax, got {scale!r}"
    )


def grid_map(
    data: ManipulabilityGrid | MechanismGrid | xarray.Dataset | GridData,
    field: str = "rot.index",
    *,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    ax: Axes | None = None,
    scale: Scale = "grid",
    contours: bool | int | Sequence[float] = False,
    cmap: str = CMAP,
    colorbar: bool = True,
    legend: bool = True,
    label: str | None = None,
    title: str | None = None,
) -> MapPlot:
    """Draws ``field`` over the axes ``x`` (horizontal) and ``y`` of a grid.

    Parameters
    ----------
    data : ManipulabilityGrid, MechanismGrid or xarray.Dataset
        A grid of the oscillator or of any machine, or its ``to_xarray()``
        (or a ``grid.nc`` opened by xarray).
    field : str
        A scalar field: ``"<part>.<field>"`` (``"rot.index"``, ...),
        ``"best_l5"``, ``"stroke_margin"``, a capability field the grid
        holds (``"torque"``, ...; in SI units: ``casing.plot.capability_map``
        shows them in kN·m, kN, ...), or a Dataset variable name.
    x, y : str
        Two of the grid's axes (``z``, ``roll``, ``pitch``, ``yaw``, ``l5``;
        a mechanism's task coordinates, e.g. ``x`` and ``y`` of a hexapod).
    at : dict, optional
        Values (m, rad) to hold the other axes at (the nearest grid value);
        default the neutral pose, and the middle of an l5 axis (for a
        mechanism: 0 on every axis but ``z``, held at its middle).
    ax : matplotlib.axes.Axes, optional
        Where to draw (default: a new figure, made without pyplot).
    scale : "grid", "slice" or (vmin, vmax)
        The colour scale (module docs).
    contours : bool, int or sequence of float
        Labelled contour lines: True for ``CONTOUR_LEVELS`` levels, a number
        of levels, or the levels.
    cmap : str
        The colour map.
    colorbar, legend : bool
        Draw the colour bar, and the legend of the hatched and red cells.
    label : str, optional
        The colour bar's label (default the field's name).
    title : str, optional
        The axes title (default: the field and the held values).

    Returns
    -------
    MapPlot

    Raises
    ------
    ValueError
        An unknown field or axis, ``x == y``, or a bad ``scale``.
    """
    from matplotlib.patches import Patch

    src = grid_data(data, field)
    plane, held = planes(src.axes, x, y, at, src.neutral)
    full = src.values[field]
    values = plane(full)
    vmin, vmax = _scale(scale, full, values)
    unreachable = np.zeros(values.shape, bool) if src.reachable is None else ~plane(src.reachable)
    singular = np.zeros(values.shape, bool) if src.singular is None else plane(src.singular)

    if ax is None:
        from matplotlib.figure import Figure

        fig: Any = Figure(figsize=(6.4, 5.0), layout="constrained")
        axes: Any = fig.add_subplot()
    else:
        axes = ax
        fig = ax.figure
    xs, ys = shown(x, src.axes[x]), shown(y, src.axes[y])
    xe, ye = cell_edges(xs), cell_edges(ys)
    axes.set_facecolor("white")
    masked = np.ma.masked_invalid(values.astype(np.float64))
    mesh = axes.pcolormesh(xe, ye, masked, cmap=cmap, vmin=vmin, vmax=vmax, shading="flat")
    cells(axes, singular, xe, ye, facecolor=SINGULAR_COLOUR, edgecolor="none", linewidth=0)
    coloured = np.isfinite(values) | singular
    for colour, which in (("none", coloured), (UNREACHABLE_FACE, ~coloured)):
        cells(
            axes,
            unreachable & which,
            xe,
            ye,
            facecolor=colour,
            edgecolor=UNREACHABLE_HATCH,
            hatch="///",
            linewidth=0,
        )
    if contours is not False and len(xs) > 1 and len(ys) > 1 and np.isfinite(values).any():
        levels: Any = CONTOUR_LEVELS if contours is True else contours
        lines = axes.contour(xs, ys, masked, levels=levels, colors="k", linewidths=0.7)
        axes.clabel(lines, fontsize=7, fmt="%.4g")
    axes.set_xlim(xe.min(), xe.max())
    axes.set_ylim(ye.min(), ye.max())
    axes.set_xlabel(axis_label(x))
    axes.set_ylabel(axis_label(y))
    held_at = {n: float(src.axes[n][i]) for n, i in held.items()}
    if title is None:
        text = ", ".join(
            f"{n} = {float(shown(n, np.array(v))):.3g}{'°' if n in _ANGLES else ' m'}"
            for n, v in held_at.items()
        )
        title = f"{field} over {y} × {x}" + (f"\nat {text}" if text else "")
    axes.set_title(title, fontsize=11)
    bar = fig.colorbar(mesh, ax=axes, label=label or field) if colorbar else None
    n_out, n_sing = int(unreachable.sum()), int(singular.sum())
    if legend:
        handles = [
            Patch(
                facecolor=UNREACHABLE_FACE,
                edgecolor=UNREACHABLE_HATCH,
                hatch="///",
                linewidth=0,
                label=f"{src.outside} ({n_out})",
            ),
            Patch(facecolor=SINGULAR_COLOUR, label=f"singular ({n_sing})"),
        ]
        if ax is None:
            fig.legend(handles=handles, loc="outside lower center", ncols=2, frameon=False)
        else:
            axes.legend(handles=handles, loc="best", fontsize=7, framealpha=0.8)
    return MapPlot(fig, axes, mesh, bar, values, held_at, n_out, n_sing)
