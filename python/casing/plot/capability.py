"""Maps of what the machine delivers over two of a grid's axes.

``capability_map`` draws a capability field of a grid computed with
``fields=[..., "torque", ...]`` (``ManipulabilityGrid.capability`` of the
oscillator, ``MechanismGrid.capability`` of any machine) or of its
``to_xarray()`` Dataset, as ``casing.plot.grid_map`` draws the measures,
in the units a designer sizes a machine by:

==================  ==========  ===========================================
field               shown in    what
==================  ==========  ===========================================
``torque``          kN·m        twisting torque held in both senses
``push``, ``pull``  kN          largest force driving the platform down,
                                lifting it
``trans_stiffness`` MN/m        smallest stiffness against a force
``rot_stiffness``   MN·m/rad    smallest stiffness against a torque
``limit_margin``    %           least margin to a limit, as a share of it
``*_binding``                   which actuator binds (``torque_binding``,
                                ``push_binding``, ``pull_binding``) or
                                which limit (``limit_binding``): one
                                colour per actuator or limit, named on
                                the colour bar (by index for a Dataset
                                without ``lengths``); blank where none
                                binds
==================  ==========  ===========================================

Poses outside a limit are hatched grey: with the field ``feasible`` in the
grid, every pose that is not feasible (outside a stroke, a joint cone past
its limit, two legs touching); without it, the poses outside a stroke
limit. Singular poses are red, as in the other maps.

matplotlib is imported only when a map is drawn.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from casing import capability_mechanism as cm
from casing.grid import ManipulabilityGrid
from casing.mechanism import MechanismGrid
from casing.plot.maps import GridData, MapPlot, Scale, grid_data, grid_map
from casing.plot.stroke import COLOURS

if TYPE_CHECKING:  # pragma: no cover
    import xarray
    from matplotlib.axes import Axes

#: Per force, torque, stiffness or margin field: its display unit, the
#: factor from the grid's SI value to it, and what it is.
DISPLAY: dict[str, tuple[str, float, str]] = {
    "torque": ("kN·m", 1e-3, "torque held in both senses"),
    "push": ("kN", 1e-3, "push capability"),
    "pull": ("kN", 1e-3, "pull capability"),
    "trans_stiffness": ("MN/m", 1e-6, "smallest stiffness against a force"),
    "rot_stiffness": ("MN·m/rad", 1e-6, "smallest stiffness against a torque"),
    "limit_margin": ("%", 100.0, "least margin to a limit"),
}
#: The binding fields, and what binds.
BINDING: dict[str, str] = {
    "torque_binding": "actuator binding the torque",
    "push_binding": "actuator binding the push",
    "pull_binding": "actuator binding the pull",
    "limit_binding": "limit of least margin",
}
#: What a hatched cell is, with ``feasible`` and without.
OUTSIDE = {True: "outside a limit (not feasible)", False: "outside a stroke limit"}


def _capability(data: Any) -> dict[str, NDArray[Any]]:
    if isinstance(data, (ManipulabilityGrid, MechanismGrid)):
        return dict(data.capability or {})
    return {str(n): np.asarray(data[n].values) for n in ("feasible",) if n in data.data_vars}


def binding_names(data: Any, field: str) -> tuple[str, ...]:
    """What a binding field's values index: the inputs (the legs or
    actuators, and l5 or the guide when it was an input), or the limits
    (each leg's stroke, its base and platform joints, the clearance)."""
    if isinstance(data, ManipulabilityGrid):
        if data.geometry is None:
            raise ValueError(f"field {field!r} needs the grid's geometry (its actuators' names)")
        legs: tuple[str, ...] = data.geometry.names
        inputs = (*legs, "l5") if data.inputs == "with-l5" else legs
    elif isinstance(data, MechanismGrid):
        if data.machine is None:
            raise ValueError(f"field {field!r} needs the grid's machine (its legs' names)")
        legs = data.machine.names
        inputs = legs
    else:
        coord = "actuator" if "actuator" in data.coords else "leg" if "leg" in data.coords else None
        if coord is None:  # a Dataset without lengths: the indices themselves
            top = int(np.max(np.asarray(data[field].values), initial=0))
            return tuple(str(i) for i in range(top + 1))
        legs = tuple(str(n) for n in data[coord].values)
        inputs = legs
    if field == "limit_binding":
        return cm.labels_of(legs)
    values = np.asarray(data.capability[field] if hasattr(data, "capability") else data[field])
    extra = "l5" if isinstance(data, ManipulabilityGrid) else "guide"
    if values.size and int(values.max()) >= len(inputs):
        inputs = (*inputs, extra)  # an input beyond the legs: l5, or the guide
    return inputs


def _colours(n: int) -> list[Any]:
    """One colour per category, none of them the singular cells' red: the
    stroke map's for up to six, tab20's others beyond."""
    if n <= len(COLOURS):
        return list(COLOURS[:n])
    from matplotlib import colormaps

    cmap = colormaps["tab20"]
    pool = [cmap(i) for i in range(cmap.N) if i not in (6, 7)]  # 6, 7: the reds
    return [pool[i % len(pool)] for i in range(n)]


def capability_map(
    data: ManipulabilityGrid | MechanismGrid | xarray.Dataset,
    field: str = "torque",
    *,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    ax: Axes | None = None,
    scale: Scale = "grid",
    contours: bool | int = True,
    colorbar: bool = True,
    legend: bool = True,
    title: str | None = None,
) -> MapPlot:
    """Draws a capability field over the axes ``x`` and ``y`` of a grid (module docs).

    Parameters
    ----------
    data : ManipulabilityGrid, MechanismGrid or xarray.Dataset
        A grid computed with the field in ``fields=`` (or its Dataset).
    field : str
        ``"torque"``, ``"push"``, ``"pull"``, ``"trans_stiffness"``,
        ``"rot_stiffness"``, ``"limit_margin"``, or a binding field
        (``"torque_binding"``, ``"push_binding"``, ``"pull_binding"``,
        ``"limit_binding"``).
    x, y, at, ax, scale, colorbar, legend, title
        As for :func:`casing.plot.grid_map` (``scale`` of a binding field
        is its categories).
    contours : bool or int
        Labelled contour lines of a force, torque, stiffness or margin
        field (True: ``casing.plot.maps.CONTOUR_LEVELS`` levels); none on a
        binding map.

    Returns
    -------
    MapPlot
        ``values`` in the display unit (kN·m, kN, MN/m, MN·m/rad, %), or
        the binding index (NaN where none binds).

    Raises
    ------
    ValueError
        A field that is not a capability field, or that the grid lacks
        (compute it with ``fields=[...]``); an unknown axis.
    """
    if field not in DISPLAY and field not in BINDING:
        known = ", ".join(map(repr, [*DISPLAY, *BINDING]))
        raise ValueError(f"field must be one of {known}, got {field!r}")
    try:
        src: GridData = grid_data(data, field)
    except ValueError:
        raise ValueError(
            f"field {field!r} is not in this grid: compute it with "
            f"manipulability_grid(..., fields=[..., {field!r}])"
        ) from None
    feasible = _capability(data).get("feasible")
    values = np.asarray(src.values[field])
    outside = src.reachable
    if feasible is not None:
        outside = np.asarray(feasible, dtype=bool)
    shown: dict[str, Any] = {"outside": OUTSIDE[feasible is not None], "reachable": outside}
    if field in BINDING:
        from matplotlib.colors import ListedColormap

        names = binding_names(data, field)
        n = len(names)
        coded = np.where(values >= 0, values, np.nan).astype(np.float64)
        out = grid_map(
            replace(src, values={field: coded}, **shown),
            field,
            x=x,
            y=y,
            at=at,
            ax=ax,
            scale=(-0.5, n - 0.5),
            cmap=ListedColormap(_colours(n)),  # type: ignore[arg-type]
            colorbar=colorbar,
            legend=legend,
            label=BINDING[field],
            title=title,
        )
        if out.colorbar is not None:
            out.colorbar.set_ticks(np.arange(n), labels=list(names))
        return out
    unit, factor, what = DISPLAY[field]
    scaled = values.astype(np.float64) * factor
    return grid_map(
        replace(src, values={field: scaled}, **shown),
        field,
        x=x,
        y=y,
        at=at,
        ax=ax,
        scale=scale if isinstance(scale, str) else (scale[0], scale[1]),
        contours=contours,
        colorbar=colorbar,
        legend=legend,
        label=f"{what} ({unit})",
        title=title,
    )
