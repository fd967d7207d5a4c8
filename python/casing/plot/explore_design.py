"""The interactive page of a design study (``casing design``'s ``design.html``).

The page shows

- the objective over the swept parameters: a line over one parameter (the
  feasible designs as filled dots, the constraint boundary as dashed lines
  half-way between a feasible and an infeasible design) or a heat map over
  two (the boundary as white lines between feasible and infeasible cells,
  which are hatched); hovering gives the parameters and the objective;
  other sweeps (the optimiser's one design, several geometries) have no
  plot;
- a table of every design (its parameters, feasibility and every
  reduction), sorted by clicking a column's header;
- the maps of the base and the best design side by side
  (``casing.plot.explore_view``), on one colour scale, the best design's
  indices normalised on the base design's ranges (as ``compare_maps.png``),
  so that their colours compare.

Feasible: a valid geometry whose every constrained reduction is at least
its bound. The best design: the feasible one of largest objective (the
first on a tie).
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from casing.capability import CAPABILITY_REDUCTIONS
from casing.geometry import Geometry
from casing.grid import REDUCTIONS, ManipulabilityGrid, manipulability_grid
from casing.plot.explore_data import MEASURE_FIELDS
from casing.plot.page import (
    MAX_PAGE_BYTES,
    Explorer,
    check_page,
    number_cell,
    readout_block,
    render_page,
)

if TYPE_CHECKING:  # pragma: no cover
    from casing.design import DesignSweep

#: Colour of the constraint boundary on the heat map, and of infeasible dots.
BOUNDARY_COLOUR = "white"
INFEASIBLE_COLOUR = "#9e9e9e"


def reductions_of(sweep: DesignSweep) -> tuple[str, ...]:
    """The sweep's reductions: ``REDUCTIONS``, and what the machine delivers
    (``CAPABILITY_REDUCTIONS``) for a sweep with ``capability=True``."""
    return REDUCTIONS if sweep.capability is None else REDUCTIONS + CAPABILITY_REDUCTIONS


def feasible(sweep: DesignSweep, constraints: Mapping[str, float]) -> NDArray[np.bool_]:
    """Valid designs whose every constrained reduction is at least its bound."""
    ok: NDArray[np.bool_] = np.asarray(sweep.valid, dtype=bool).copy()
    names = reductions_of(sweep)
    for name, bound in constraints.items():
        if name not in names:
            raise ValueError(f"constraints: unknown reduction {name!r}; expected one of {names}")
        ok &= np.nan_to_num(sweep[name], nan=-np.inf) >= float(bound)
    return ok


def best_design(sweep: DesignSweep, objective: str, ok: NDArray[np.bool_]) -> int | None:
    """The feasible design of largest finite ``objective`` (None if none)."""
    v = np.where(ok, np.nan_to_num(sweep[objective], nan=-np.inf), -np.inf)
    return int(np.argmax(v)) if np.isfinite(v).any() else None


def factorial_axes(values: NDArray[np.float64]) -> list[NDArray[np.float64]] | None:
    """The parameters' axes when ``values`` is their full factorial grid in
    C order (``numpy.meshgrid(..., indexing="ij")``), else None."""
    if values.shape[1] == 0:
        return None
    axes = [np.unique(values[:, j]) for j in range(values.shape[1])]
    if int(np.prod([len(a) for a in axes])) != len(values):
        return None
    mesh = np.stack([m.ravel() for m in np.meshgrid(*axes, indexing="ij")], axis=-1)
    return axes if np.array_equal(mesh, values) else None


def boundary_segments(
    ok: NDArray[np.bool_], xe: NDArray[np.float64], ye: NDArray[np.float64]
) -> tuple[list[list[float]], list[list[float]]]:
    """The cell edges between feasible and infeasible cells of ``ok`` (shape
    ``(len(x), len(y))``), as Bokeh ``multi_line`` xs and ys."""
    xs: list[list[float]] = []
    ys: list[list[float]] = []
    nx, ny = ok.shape
    for i in range(nx - 1):
        for j in range(ny):
            if ok[i, j] != ok[i + 1, j]:
                xs.append([float(xe[i + 1])] * 2)
                ys.append([float(ye[j]), float(ye[j + 1])])
    for i in range(nx):
        for j in range(ny - 1):
            if ok[i, j] != ok[i, j + 1]:
                xs.append([float(xe[i]), float(xe[i + 1])])
                ys.append([float(ye[j + 1])] * 2)
    return xs, ys


def objective_figure(
    sweep: DesignSweep, objective: str, ok: NDArray[np.bool_], best: int | None
) -> Any:
    """The objective over one or two swept parameters (module docs), or None."""
    from bokeh.models import ColorBar, ColumnDataSource, HoverTool, LinearColorMapper, Span
    from bokeh.palettes import Viridis256
    from bokeh.plotting import figure

    from casing.plot.maps import cell_edges

    params = sweep.family.params
    axes = factorial_axes(np.asarray(sweep.values))
    if axes is None or len(params) > 2:
        return None
    obj = np.asarray(sweep[objective], dtype=np.float64)
    finite = np.where(np.isfinite(obj), obj, np.nan)
    if len(params) == 1:
        x = np.asarray(sweep.values[:, 0])
        fig = figure(
            width=620,
            height=380,
            title=f"{objective} over {params[0]}",
            x_axis_label=params[0],
            y_axis_label=objective,
            name="casing-objective",
            tools="pan,wheel_zoom,box_zoom,reset,save",
        )
        src = ColumnDataSource(
            {
                "x": x,
                "v": finite,
                "ok": ["feasible" if f else "infeasible" for f in ok],
                "colour": ["#1f77b4" if f else INFEASIBLE_COLOUR for f in ok],
                "design": np.arange(len(x)),
            },
            name="casing-objective-data",
        )
        fig.line("x", "v", source=src, color="#bbbbbb")
        dots = fig.scatter("x", "v", source=src, size=8, color="colour")
        for i in range(len(x) - 1):
            if ok[i] != ok[i + 1]:
                fig.add_layout(
                    Span(
                        location=float((x[i] + x[i + 1]) / 2),
                        dimension="height",
                        line_dash="dashed",
                    )
                )
        fig.add_tools(
            HoverTool(
                renderers=[dots],
                tooltips=[
                    ("design", "@design"),
                    (params[0], "@x{0.00000}"),
                    (objective, "@v"),
                    ("", "@ok"),
                ],
            )
        )
        return fig
    xa, ya = axes
    grid = finite.reshape(len(xa), len(ya))
    okg = ok.reshape(len(xa), len(ya))
    xe, ye = cell_edges(xa), cell_edges(ya)
    xx, yy = np.meshgrid(xa, ya, indexing="ij")
    wx, wy = np.meshgrid(np.diff(xe), np.diff(ye), indexing="ij")
    fin = grid[np.isfinite(grid)]
    lo, hi = (float(fin.min()), float(fin.max())) if fin.size else (0.0, 1.0)
    if not hi > lo:
        lo, hi = lo - 0.5, hi + 0.5
    mapper = LinearColorMapper(palette=Viridis256, low=lo, high=hi, nan_color="#d9d9d9")
    src = ColumnDataSource(
        {
            "x": xx.ravel(),
            "y": yy.ravel(),
            "w": wx.ravel(),
            "h": wy.ravel(),
            "v": grid.ravel(),
            "hatch": [" " if f else "/" for f in okg.ravel()],
            "ok": ["feasible" if f else "infeasible" for f in okg.ravel()],
            "design": np.arange(grid.size),
        },
        name="casing-objective-data",
    )
    fig = figure(
        width=620,
        height=480,
        title=f"{objective} over {params[0]} × {params[1]} (hatched: infeasible)",
        x_axis_label=params[0],
        y_axis_label=params[1],
        x_range=(float(xe[0]), float(xe[-1])),
        y_range=(float(ye[0]), float(ye[-1])),
        name="casing-objective",
        tools="pan,wheel_zoom,box_zoom,reset,save",
    )
    colour = {"field": "v", "transform": mapper}
    cells = fig.rect(
        "x",
        "y",
        width="w",
        height="h",
        source=src,
        fill_color=colour,
        line_color=colour,
        hatch_pattern={"field": "hatch"},
        hatch_color="#555555",
        hatch_alpha=0.6,
        hatch_scale=8,
    )
    bx, by = boundary_segments(okg, xe, ye)
    if bx:
        fig.multi_line(bx, by, line_color=BOUNDARY_COLOUR, line_width=2.5)
    if best is not None:
        fig.scatter(
            [float(xx.ravel()[best])],
            [float(yy.ravel()[best])],
            marker="star",
            size=16,
            color="red",
        )
    fig.add_layout(ColorBar(color_mapper=mapper, title=objective, width=14), "right")
    fig.grid.visible = False
    fig.add_tools(
        HoverTool(
            renderers=[cells],
            tooltips=[
                ("design", "@design"),
                (params[0], "@x{0.00000}"),
                (params[1], "@y{0.00000}"),
                (objective, "@v"),
                ("", "@ok"),
            ],
        )
    )
    return fig


def design_table(
    sweep: DesignSweep, objective: str, ok: NDArray[np.bool_], labels: list[str]
) -> Any:
    """Every design as a sortable Bokeh ``DataTable``: its label, parameters,
    feasibility, the objective and every reduction."""
    from bokeh.models import ColumnDataSource, DataTable, NumberFormatter, TableColumn

    params = list(sweep.family.params)
    data: dict[str, Any] = {"design": np.arange(len(sweep.values)), "label": labels}
    for j in range(len(params)):
        data[f"p{j}"] = np.asarray(sweep.values[:, j])
    data["feasible"] = ["yes" if f else "no" for f in ok]
    names = [objective, *[r for r in reductions_of(sweep) if r != objective]]
    for k, name in enumerate(names):
        data[f"r{k}"] = np.asarray(sweep[name], dtype=np.float64)
    fmt = NumberFormatter(format="0.00000")
    columns = [TableColumn(field="design", title="design", width=60)]
    if any(labels):
        columns.append(TableColumn(field="label", title="geometry"))
    columns += [TableColumn(field=f"p{j}", title=p, formatter=fmt) for j, p in enumerate(params)]
    columns.append(TableColumn(field="feasible", title="feasible", width=70))
    columns += [
        TableColumn(field=f"r{k}", title=name, formatter=fmt) for k, name in enumerate(names)
    ]
    return DataTable(
        source=ColumnDataSource(data, name="casing-designs-data"),
        columns=columns,
        sortable=True,
        width=min(1300, 110 * len(columns)),
        height=min(420, 30 + 26 * len(sweep.values)),
        index_position=None,
        reorderable=False,
        name="casing-designs",
    )


def design_grids(
    sweep: DesignSweep, base: Geometry, best: Geometry, threads: int | None = None
) -> dict[str, ManipulabilityGrid]:
    """The grids of the ``base`` and ``best`` designs over the sweep's
    workspace, the best one's indices on the base one's ranges."""
    axes: dict[str, Any] = {
        "z": sweep.z,
        "roll": sweep.roll,
        "pitch": sweep.pitch,
        "yaw": sweep.yaw,
    }
    ref = manipulability_grid(base, threads=threads, **axes)
    return {
        "base": ref,
        "best": manipulability_grid(best, ranges=ref.ranges, threads=threads, **axes),
    }


def _summary(
    sweep: DesignSweep, objective: str, constraints: Mapping[str, float], best: int | None
) -> str:
    bounds = ", ".join(f"{html.escape(k)} ≥ {v:g}" for k, v in constraints.items()) or "none"
    out = [
        "<h2>The study</h2>",
        f"<p>{len(sweep.values)} designs; objective <code>{html.escape(objective)}</code> "
        f"(maximised); constraints: {bounds}.</p>",
    ]
    if best is None:
        out.append('<p id="casing-best">No design meets the constraints.</p>')
        return "\n".join(out)
    rows = [f"<tr><th>design</th>{number_cell('best.design', best)}</tr>"]
    for j, p in enumerate(sweep.family.params):
        cell = number_cell(f"best.values.{p}", float(sweep.values[best, j]))
        rows.append(f"<tr><th>{html.escape(p)}</th>{cell}</tr>")
    for name in reductions_of(sweep):
        v = float(sweep[name][best])
        rows.append(
            f"<tr><th>{html.escape(name)}</th>{number_cell(f'best.reductions.{name}', v)}</tr>"
        )
    out.append(
        f'<h3>The best design</h3><table class="casing" id="casing-best">{"".join(rows)}</table>'
    )
    return "\n".join(out)


def design_page(
    sweep: DesignSweep,
    *,
    objective: str = "rot.gci",
    constraints: Mapping[str, float] | None = None,
    grids: Mapping[str, ManipulabilityGrid] | None = None,
    best_geometry: Geometry | None = None,
    labels: list[str] | None = None,
    scale: str = "grid",
    title: str | None = None,
    max_bytes: int | None = MAX_PAGE_BYTES,
    threads: int | None = None,
) -> Explorer:
    """The design study's page (module docs).

    Parameters
    ----------
    sweep : DesignSweep
    objective : str
        The reduction maximised.
    constraints : dict of str to float, optional
        Lower bounds on reductions.
    grids : dict of str to ManipulabilityGrid, optional
        The maps' panels (default: the base and the best design's grids over
        the sweep's workspace, computed here; none without a best design).
    best_geometry : Geometry, optional
        The best design's geometry, for the default ``grids`` (default
        ``sweep.family.geometry`` of its values; give it when the sweep
        compares geometries of their own).
    labels : list of str, optional
        A label per design for the table (e.g. the geometry files compared).
    scale : {"grid", "slice"}
        The maps' colour scale first chosen.
    title : str, optional
    max_bytes : int or None
        Refuse a page that could be larger.
    threads : int, optional
        Worker threads of the grids computed here.

    Raises
    ------
    casing.plot.explorer.PageTooLarge
        Before any grid is computed.
    ValueError
        An unknown objective or constrained reduction, or a sweep of a
        Mechanism family (the page is the oscillator's, for now).
    """
    if objective not in reductions_of(sweep):
        raise ValueError(
            f"objective: unknown reduction {objective!r}; expected one of {reductions_of(sweep)}"
        )
    if not isinstance(sweep.family.base, Geometry):
        raise ValueError(
            "sweep: the design page is the casing oscillator's (a sweep of a Geometry family); "
            f"this sweep is of a {sweep.family.base.kind} machine"
        )
    bounds = dict(constraints or {})
    ok = feasible(sweep, bounds)
    best = best_design(sweep, objective, ok)
    panels = 0 if (grids is None and best is None) else (2 if grids is None else len(grids))
    poses = len(sweep.z) * len(sweep.roll) * len(sweep.pitch) * len(sweep.yaw)
    check_page(
        poses,
        len(MEASURE_FIELDS),
        panels,
        max_bytes,
        "give the workspace fewer values (--z, --roll, --pitch, --yaw), or pass --no-html",
    )
    if grids is None and best is not None:
        geo = best_geometry or sweep.family.geometry(sweep.values[best])
        grids = design_grids(sweep, sweep.family.base, geo, threads)
    name = title or "casing design"
    blocks: list[Any] = [_summary(sweep, objective, bounds, best)]
    fig = objective_figure(sweep, objective, ok, best)
    if fig is not None:
        blocks += ["<h2>The objective</h2>", fig]
    blocks += ["<h2>Every design</h2><p>Click a column's header to sort by it.</p>"]
    blocks.append(design_table(sweep, objective, ok, labels or [""] * len(sweep.values)))
    ready = []
    if grids:
        from casing.plot.explore_view import map_view

        view = map_view(dict(grids), scale=scale)
        blocks += [
            "<h2>Maps: " + " and ".join(html.escape(k) for k in grids) + "</h2>",
            view.layout,
        ]
        blocks.append(readout_block())
        ready.append(view.callback)
    return Explorer(render_page(name, blocks, ready), name)
