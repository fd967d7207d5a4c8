"""Interactive maps of a grid, in one self-contained HTML page.

``explore(grid)`` returns an :class:`Explorer`: the page as a string, shown
in Jupyter (inside an ``iframe``) and written by ``.save(path)``. The page
shows the maps of any field of the grid (M_R, M_T, the ellipsoid volumes,
the isotropies, σ3 in m/s and rad/s, the least stroke margin and the
binding actuator, the best l5) over any two of its axes, with a slider for
every other axis (l5 too, on a grid with an l5 axis); poses outside a
stroke limit are hatched grey and singular poses red, as in the report's
PNG maps; hovering a cell shows its value with its unit and the pose in
degrees and metres (the readout under the maps keeps the last cell); the
colour scale is the field's range over the whole grid (``"grid"``, so
slices compare) or each map's own range (``"slice"``). A mapping of labels
to grids (of the same axes) shows their maps side by side on one colour
scale; ``explore(sweep)`` of a ``casing.DesignSweep`` gives the design
study's page (``casing.plot.explore_design``).

The page needs no network and no server: Bokeh's JavaScript and every
number are inside it. The grid is stored quantised to 16 bits per field
and pose (``casing.plot.explore_data``: within 1/131,068 of each field's
range of the grid's value) and gzipped, so the default workspace's page
(123,039 poses) is about 5 MB and a 10⁶-pose grid's under 30 MB; a page
over ``max_bytes`` (default ``MAX_PAGE_BYTES``, 64 MB, beyond which a
browser is slow to open it, if it can) is refused with
:class:`PageTooLarge` before anything is packed.

Needs bokeh (``pip install "casing[report]"``), imported only when a page is
built.
"""

from __future__ import annotations

import html
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from casing.grid import REDUCTIONS, ManipulabilityGrid
from casing.plot.explore_data import GRID_FIELDS

if TYPE_CHECKING:  # pragma: no cover
    from casing.design import DesignSweep

#: The largest page ``explore`` writes (bytes).
MAX_PAGE_BYTES: int = 64_000_000
#: Bokeh's JavaScript inside a page, at most (bytes; about 1.95 MB for
#: bokeh 3.9 with its widgets and tables), and the page's own text around
#: the data: the upper bound of ``page_bytes`` counts them.
SCRIPT_BYTES: int = 2_600_000
#: Bytes per pose, panel and field in the page at most: a ``uint16`` code,
#: base64-encoded (4/3), with gzip's worst-case growth.
FIELD_BYTES_PER_POSE: float = 2 * 4 / 3 * 1.001
#: The flags and the binding actuator, likewise (one byte each, uncompressed).
FLAG_BYTES_PER_POSE: float = 4 / 3 * 1.001

_CSS = """
body { font-family: system-ui, sans-serif; margin: 1.2em 2em; color: #222; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
#casing-readout { font-family: ui-monospace, monospace; font-size: 0.92em;
  background: #f4f4f4; padding: 0.5em 0.8em; margin: 0.4em 0; min-height: 3em; }
#casing-counts { font-size: 0.9em; color: #555; }
table.casing { border-collapse: collapse; font-size: 0.92em; margin: 0.4em 0; }
table.casing td, table.casing th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
table.casing td.num { text-align: right; font-variant-numeric: tabular-nums; }
.legend { font-size: 0.9em; color: #444; }
img.casing { max-width: 100%; }
"""


class PageTooLarge(ValueError):
    """The page would be larger than a browser opens comfortably (the
    message says how large, and what to thin)."""


def page_bytes(poses: int, fields: int = len(GRID_FIELDS), panels: int = 1) -> int:
    """An upper bound of a page's size (bytes): ``panels`` grids of ``poses``
    poses with ``fields`` fields, whatever their values (gzip gains nothing
    on noise)."""
    data = poses * panels * (fields * FIELD_BYTES_PER_POSE + 2 * FLAG_BYTES_PER_POSE)
    return SCRIPT_BYTES + math.ceil(data)


def number_cell(key: str, value: object) -> str:
    """A table cell of a summary number: shown to 4 significant digits, the
    exact value in ``data-value`` and its name in ``data-key`` (``n/a`` for
    None or NaN)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return f'<td class="num" data-key="{html.escape(key)}" data-value="null">n/a</td>'
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        return f'<td data-key="{html.escape(key)}">{html.escape(str(value))}</td>'
    shown = f"{value:,}" if isinstance(value, (int, np.integer)) else f"{float(value):.4g}"
    return (
        f'<td class="num" data-key="{html.escape(key)}" data-value="{value!r}">'
        f"{html.escape(shown)}</td>"
    )


def render_page(title: str, blocks: Sequence[Any], ready: Sequence[Any] = ()) -> str:
    """The page: ``blocks`` in order (HTML strings, or Bokeh models, all of
    one document), Bokeh's JavaScript inline; the ``ready`` callbacks run
    when the document is ready."""
    from bokeh.document import Document
    from bokeh.embed import components
    from bokeh.events import DocumentReady
    from bokeh.resources import Resources

    models = [b for b in blocks if not isinstance(b, str)]
    doc = Document()
    for m in models:
        doc.add_root(m)
    for cb in ready:
        doc.js_on_event(DocumentReady, cb)
    wanted = ["bokeh", "bokeh-widgets"]
    if any(type(m).__name__ == "DataTable" for m in doc.models):
        wanted.append("bokeh-tables")
    resources = Resources(mode="inline", components=wanted)
    script, divs = components(models, wrap_script=True)
    parts = iter(divs)
    body = [b if isinstance(b, str) else next(parts) for b in blocks]
    return "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en">',
            "<head>",
            '<meta charset="utf-8">',
            f"<title>{html.escape(title)}</title>",
            f"<style>{_CSS}</style>",
            resources.render_js(),
            resources.render_css(),
            "</head>",
            "<body>",
            f"<h1>{html.escape(title)}</h1>",
            *body,
            script,
            "</body>",
            "</html>",
            "",
        ]
    )


def readout_block() -> str:
    """The readout and the slice's counts under the maps, with the legend."""
    return (
        '<div id="casing-readout" aria-live="polite"></div>'
        '<div id="casing-counts"></div>'
        '<p class="legend">Hatched grey: outside a stroke limit; red: singular; light grey: '
        "no value. Hover a cell for its value and pose; the readout keeps the last cell.</p>"
    )


class Explorer:
    """An interactive page (``explore``): shown in Jupyter, saved by ``save``.

    Attributes
    ----------
    html : str
        The whole page.
    title : str
    """

    def __init__(self, page: str, title: str) -> None:
        self.html = page
        self.title = title

    @property
    def nbytes(self) -> int:
        """The page's size in bytes (UTF-8)."""
        return len(self.html.encode("utf-8"))

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Writes the page to ``path`` (UTF-8; overwritten); returns the path."""
        out = Path(path)
        out.write_text(self.html, encoding="utf-8")
        return out

    def __repr__(self) -> str:
        return f"Explorer({self.title!r}, {self.nbytes / 1e6:.3g} MB)"

    def _repr_html_(self) -> str:
        return (
            f'<iframe srcdoc="{html.escape(self.html, quote=True)}" '
            'style="width: 100%; height: 980px; border: 0;" '
            f'title="{html.escape(self.title)}"></iframe>'
        )


def check_page(poses: int, fields: int, panels: int, max_bytes: int | None, thin: str) -> None:
    """Raises :class:`PageTooLarge` when ``page_bytes`` exceeds ``max_bytes``;
    ``thin`` says how to make it smaller."""
    need = page_bytes(poses, fields, panels)
    if max_bytes is not None and need > max_bytes:
        raise PageTooLarge(
            f"the interactive page of {poses:,} poses would take up to {need / 1e6:.3g} MB, "
            f"more than the {max_bytes / 1e6:.3g} MB a browser opens comfortably: {thin}"
        )


def _reductions_table(grid: ManipulabilityGrid) -> str:
    s = grid.summary()
    rows = "".join(
        f"<tr><th>{html.escape(name)}</th>{number_cell(name, float(s[name]))}</tr>"
        for name in REDUCTIONS
    )
    return f'<h2>Summary</h2><table class="casing" id="casing-summary">{rows}</table>'


def explore(
    data: ManipulabilityGrid | Mapping[str, ManipulabilityGrid] | DesignSweep,
    *,
    fields: Sequence[str] | None = None,
    field: str | None = None,
    x: str = "yaw",
    y: str = "roll",
    at: Mapping[str, float] | None = None,
    scale: str = "grid",
    title: str | None = None,
    max_bytes: int | None = MAX_PAGE_BYTES,
    objective: str = "rot.gci",
    constraints: Mapping[str, float] | None = None,
) -> Explorer:
    """The interactive page of a grid, of grids side by side, or of a design sweep.

    Parameters
    ----------
    data : ManipulabilityGrid, mapping of str to ManipulabilityGrid, or DesignSweep
        A grid; several grids of the same axes, by label (shown side by
        side); or a ``casing.design_sweep`` result (the design page of
        ``casing.plot.explore_design``, which computes the base and best
        designs' grids over the sweep's workspace).
    fields : sequence of str, optional
        The fields to offer (default every one the grid has, of
        ``casing.plot.explore_data.FIELD_KEYS``).
    field : str, optional
        The field shown first (default the first, M_R).
    x, y : str
        The map's horizontal and vertical axes first shown (``z``, ``roll``,
        ``pitch``, ``yaw``, ``l5``).
    at : dict, optional
        Where the sliders start (m, rad; nearest grid value); default the
        neutral pose, and the middle of an l5 axis.
    scale : {"grid", "slice"}
        The colour scale first chosen (the page can switch it).
    title : str, optional
        The page's title.
    max_bytes : int or None
        Refuse a page that could be larger (None: no limit).
    objective, constraints
        For a design sweep: the reduction maximised and the lower bounds on
        reductions (``casing.optimize_geometry``'s).

    Returns
    -------
    Explorer

    Raises
    ------
    PageTooLarge
        The page could be larger than ``max_bytes``.
    ValueError
        An unknown field or axis, ``x == y``, a bad ``scale``, grids of
        different axes.
    TypeError
        ``data`` is none of the above.
    """
    if not isinstance(data, (ManipulabilityGrid, Mapping)):
        from casing.design import DesignSweep
        from casing.plot.explore_design import design_page

        if isinstance(data, DesignSweep):
            return design_page(
                data,
                objective=objective,
                constraints=constraints or {},
                scale=scale,
                title=title,
                max_bytes=max_bytes,
            )
        raise TypeError(
            "data must be a ManipulabilityGrid, a mapping of labels to grids or a "
            f"DesignSweep, got {type(data).__name__}"
        )
    panels = {"grid": data} if isinstance(data, ManipulabilityGrid) else dict(data)
    grids = list(panels.values())
    if grids and all(isinstance(g, ManipulabilityGrid) for g in grids):
        thin = "explore a grid of fewer poses (fewer values on its largest axes)"
        n_fields = len(GRID_FIELDS) if fields is None else len(fields)
        check_page(int(np.prod(grids[0].shape)), n_fields, len(grids), max_bytes, thin)
    from casing.plot.explore_view import map_view

    view = map_view(panels, fields=fields, x=x, y=y, at=at, scale=scale, field=field)
    name = title or "casing: manipulability explorer"
    blocks: list[Any] = [view.layout, readout_block()]
    if len(grids) == 1:
        blocks.append(_reductions_table(grids[0]))
    return Explorer(render_page(name, blocks, [view.callback]), name)
