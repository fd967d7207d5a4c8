"""The maps of an interactive page as Bokeh models (``casing.plot.explorer``).

One map per panel (a grid; two for a design's base and best), side by side,
sharing one set of controls: the field, the two map axes, the colour scale
and a slider for every other axis with more than one value. The maps are
rectangles, one per grid cell, coloured by the field (viridis; light grey
where it is NaN), red where the pose is singular and hatched grey where it
is outside a stroke limit, as in the report's PNG maps. Hovering a cell
shows its value with its unit and the pose in degrees and metres, and moves
the readout under the maps there. The callback (``casing.plot.explore_js``)
slices the packed grid in the browser; Python computes nothing per slice.

Bokeh is imported when a page is built, never by ``import casing.plot``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.grid import ManipulabilityGrid
from casing.mechanism import MechanismGrid
from casing.plot.explore_data import (
    AXIS_UNITS,
    GRID_FIELDS,
    NAN_CODE,
    FieldSpec,
    categories,
    field_values,
    flags,
    grid_axes,
    quantise,
    start_index,
)
from casing.plot.explore_js import CALLBACK
from casing.plot.maps import cell_edges

#: Colour of singular cells and of the hatching of cells outside a stroke
#: limit (the PNG maps' tab:red and 0.45 grey); light grey where a value is NaN.
SINGULAR_COLOUR = "#d62728"
HATCH_COLOUR = "#737373"
NAN_COLOUR = "#d9d9d9"
#: The colour scales (``casing report --map-scale``).
SCALES: tuple[str, ...] = ("grid", "slice")
#: Size of one map (CSS pixels).
MAP_WIDTH, MAP_HEIGHT = 520, 440


@dataclass(frozen=True)
class MapView:
    """The maps' Bokeh layout, and the callback that draws them (to run when
    the page's document is ready)."""

    layout: Any
    callback: Any


def page_fields(
    grids: Sequence[ManipulabilityGrid | MechanismGrid], keys: Sequence[str] | None
) -> list[FieldSpec]:
    """The fields every panel has, in the menu's order (``keys`` to choose)."""
    known = {f.key: f for f in GRID_FIELDS}
    if keys is not None:
        if isinstance(keys, str):
            raise TypeError("fields must be a sequence of field names, not a str")
        unknown = [k for k in keys if k not in known]
        if unknown:
            raise ValueError(
                f"fields: unknown field {unknown[0]!r}; expected some of {list(known)}"
            )
        chosen = [known[k] for k in keys]
    else:
        chosen = list(GRID_FIELDS)
    out = [f for f in chosen if all(field_values(g, f.key) is not None for g in grids)]
    if not out:
        raise ValueError("the grid has none of the fields a page shows (compute them first)")
    return out


def _check_panels(
    panels: Mapping[str, ManipulabilityGrid | MechanismGrid],
) -> dict[str, NDArray[np.float64]]:
    if not panels:
        raise ValueError("explore needs at least one grid")
    for label, g in panels.items():
        if not isinstance(g, (ManipulabilityGrid, MechanismGrid)):
            raise TypeError(
                f"panel {label!r}: expected a ManipulabilityGrid, got {type(g).__name__}"
            )
    grids = list(panels.values())
    axes = grid_axes(grids[0])
    for label, g in panels.items():
        other = grid_axes(g)
        if list(other) != list(axes) or any(not np.array_equal(other[n], axes[n]) for n in axes):
            raise ValueError(f"panel {label!r}: every grid of one page must have the same axes")
    return axes


def packed(
    panels: Mapping[str, ManipulabilityGrid | MechanismGrid], keys: Sequence[str] | None = None
) -> tuple[
    dict[str, NDArray[np.float64]], list[FieldSpec], list[dict[str, Any]], list[dict[str, Any]]
]:
    """``(axes, fields, columns, field_meta)``: the packed panels.

    ``columns[p]`` maps each field's column name (and ``"flags"``) to panel
    ``p``'s codes; ``field_meta[k]`` says how to read field ``k`` back in
    each panel (``lo``, ``step``; the display ``factor``; ``glo``, ``ghi``:
    the finite range over every panel, in the display unit).
    """
    axes = _check_panels(panels)
    grids = list(panels.values())
    fields = page_fields(grids, keys)
    columns: list[dict[str, Any]] = [{"flags": flags(g)} for g in grids]
    metas = []
    for f in fields:
        col = f.key.replace(".", "_")
        los, steps, glo, ghi = [], [], np.inf, -np.inf
        for p, g in enumerate(grids):
            values = field_values(g, f.key)
            assert values is not None
            q = quantise(values)
            columns[p][col] = q.codes
            los.append(q.lo)
            steps.append(q.step)
            finite = (
                values[np.isfinite(values)] if values.dtype.kind == "f" else values[values >= 0]
            )
            if finite.size:
                glo = min(glo, float(finite.min()) * f.factor)
                ghi = max(ghi, float(finite.max()) * f.factor)
        names = categories(grids[0], f.key)
        metas.append(
            {
                "key": f.key,
                "col": col,
                "label": f.label,
                "unit": f.unit,
                "factor": f.factor,
                "lo": los,
                "step": steps,
                "glo": glo if np.isfinite(glo) else None,
                "ghi": ghi if np.isfinite(ghi) else None,
                "categories": names,
            }
        )
    return axes, fields, columns, metas


def axis_meta(axes: Mapping[str, NDArray[np.float64]]) -> list[dict[str, Any]]:
    """Each axis's display values, cell edges, unit, count and C-order stride."""
    shape = [len(v) for v in axes.values()]
    strides = [int(np.prod(shape[k + 1 :])) for k in range(len(shape))]
    out = []
    for (name, values), stride in zip(axes.items(), strides, strict=True):
        unit, factor = AXIS_UNITS[name]
        shown = values * factor
        out.append(
            {
                "name": name,
                "unit": unit,
                "n": len(values),
                "stride": stride,
                "values": shown.tolist(),
                "edges": cell_edges(shown).tolist(),
            }
        )
    return out


def map_view(
    panels: Mapping[str, ManipulabilityGrid | MechanismGrid],
    *,
    fields: Sequence[str] | None = None,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    scale: str = "grid",
    field: str | None = None,
) -> MapView:
    """The maps and their controls as one Bokeh layout (module docs).

    ``x``, ``y``: the map axes first shown; ``at``: where the sliders start
    (m, rad; default the neutral pose); ``scale``: the colour scale first
    chosen; ``field``: the field first shown (default the first).
    """
    from bokeh.layouts import column, row
    from bokeh.models import (
        ColorBar,
        ColumnDataSource,
        CustomJS,
        HoverTool,
        LinearColorMapper,
        Range1d,
        Select,
        Slider,
    )
    from bokeh.palettes import Category10_10, Viridis256
    from bokeh.plotting import figure

    if scale not in SCALES:
        raise ValueError(f"scale must be one of {SCALES}, got {scale!r}")
    axes, specs, columns, metas = packed(panels, fields)
    names = list(axes)
    for which, name in (("x", x), ("y", y)):
        if name not in axes:
            raise ValueError(f"{which}: {name!r} is not an axis of the grid ({', '.join(names)})")
    if x == y:
        raise ValueError(f"x and y must be two different axes, got {x!r} twice")
    keys = [f.key for f in specs]
    first = keys[0] if field is None else field
    if first not in keys:
        raise ValueError(f"field: {first!r} is not one of the page's fields {keys}")
    start = start_index(axes, at)
    ameta = axis_meta(axes)
    slider_axes = [a["name"] for a in ameta if a["n"] > 1]
    meta = {
        "axes": ameta,
        "fields": metas,
        "field_keys": keys,
        "panels": list(panels),
        "slider_axes": slider_axes,
        "nan_code": NAN_CODE,
        "palette": list(Viridis256),
        "category_palette": list(Category10_10),
    }
    xr, yr = Range1d(0, 1), Range1d(0, 1)
    mapper = LinearColorMapper(palette=Viridis256, nan_color=NAN_COLOUR, low=0, high=1)
    cols, maps, figs, hatches, singulars = [], [], [], [], []
    empty: dict[str, list[Any]] = {
        k: [] for k in ("x", "y", "w", "h", "v", "hatch", "sing", "vtext", "pose", "state")
    }
    for p, label in enumerate(panels):
        cols.append(ColumnDataSource(columns[p], name=f"casing-data-{p}"))
        src = ColumnDataSource(dict(empty), name=f"casing-map-{p}")
        maps.append(src)
        fig = figure(
            width=MAP_WIDTH,
            height=MAP_HEIGHT,
            x_range=xr,
            y_range=yr,
            title=label if len(panels) > 1 else None,
            tools="pan,wheel_zoom,box_zoom,reset,save",
            toolbar_location="above",
            name=f"casing-figure-{p}",
        )
        colour = {"field": "v", "transform": mapper}
        cells = fig.rect(
            x="x", y="y", width="w", height="h", source=src, fill_color=colour, line_color=colour
        )
        # one pattern and one colour per overlay: per-cell patterns are slow to draw
        box: dict[str, list[float]] = {"x": [], "y": [], "w": [], "h": []}
        sing = ColumnDataSource(dict(box), name=f"casing-singular-{p}")
        fig.rect(
            x="x",
            y="y",
            width="w",
            height="h",
            source=sing,
            fill_color=SINGULAR_COLOUR,
            line_color=SINGULAR_COLOUR,
        )
        hatch = ColumnDataSource(dict(box), name=f"casing-hatch-{p}")
        fig.rect(
            x="x",
            y="y",
            width="w",
            height="h",
            source=hatch,
            fill_alpha=0,
            line_alpha=0,
            hatch_pattern="/",
            hatch_color=HATCH_COLOUR,
            hatch_alpha=1.0,
            hatch_scale=8,
            hatch_weight=1,
        )
        hatches.append(hatch)
        singulars.append(sing)
        fig.grid.visible = False
        figs.append((fig, cells))
        maps[-1].tags = [label]
    bar = ColorBar(color_mapper=mapper, title="", width=14)
    figs[-1][0].add_layout(bar, "right")
    select_field = Select(
        title="field",
        value=first,
        options=[(f.key, f.label + ("" if f.unit in ("", "1") else f" ({f.unit})")) for f in specs],
        name="casing-field",
    )
    axis_options = [(a["name"], f"{a['name']} ({a['unit']})") for a in ameta]
    select_x = Select(title="horizontal axis", value=x, options=axis_options, name="casing-x")
    select_y = Select(title="vertical axis", value=y, options=axis_options, name="casing-y")
    select_scale = Select(
        title="colour scale",
        value=scale,
        options=[("grid", "the field's range over the grid"), ("slice", "the map's own range")],
        name="casing-scale",
    )
    sliders = [
        Slider(
            start=0,
            end=axes[name].size - 1,
            step=1,
            value=start[name],
            title=name,
            show_value=False,
            name=f"casing-slider-{name}",
            width=260,
        )
        for name in slider_axes
    ]
    callback = CustomJS(
        args={
            "meta_json": json.dumps(meta, allow_nan=False),
            "cols": cols,
            "maps": maps,
            "mapper": mapper,
            "bar": bar,
            "xr": xr,
            "yr": yr,
            "xaxes": [f.xaxis[0] for f, _ in figs],
            "yaxes": [f.yaxis[0] for f, _ in figs],
            "field_sel": select_field,
            "x_sel": select_x,
            "y_sel": select_y,
            "scale_sel": select_scale,
            "sliders": sliders,
            "hatches": hatches,
            "singulars": singulars,
        },
        code=CALLBACK,
    )
    for widget in (select_field, select_x, select_y, select_scale, *sliders):
        widget.js_on_change("value", callback)
    for fig, cells in figs:
        fig.add_tools(
            HoverTool(
                renderers=[cells],
                tooltips=[("", "@vtext"), ("pose", "@pose"), ("", "@state")],
                callback=callback,
            )
        )
    rows = [row(select_field, select_x, select_y, select_scale)]
    if sliders:
        rows.append(row(*sliders))
    rows.append(row(*[f for f, _ in figs]))
    layout = column(*rows, name="casing-maps")
    return MapView(layout, callback)
