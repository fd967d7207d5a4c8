"""One self-contained HTML page: Bokeh's JavaScript inline, the blocks in
order, the size bound and its check, and the :class:`Explorer` that holds a
page (``casing.plot.explorer``, ``casing.plot.explore_design``,
``casing.report.html``).

Sizes: a page holds Bokeh's JavaScript (about 2 MB) and, per grid it shows,
16 bits per field and pose, gzipped by Bokeh and base64-encoded (4/3);
``page_bytes`` bounds it whatever the values (gzip gains nothing on noise).
Bokeh is imported only when a page is rendered.
"""

from __future__ import annotations

import html
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from casing.plot.explore_data import MEASURE_FIELDS

#: The largest page written by default (bytes): beyond it a browser is slow
#: to open a page, if it can.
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


def page_bytes(poses: int, fields: int = len(MEASURE_FIELDS), panels: int = 1) -> int:
    """An upper bound of a page's size (bytes): ``panels`` grids of ``poses``
    poses with ``fields`` fields, whatever their values (gzip gains nothing
    on noise)."""
    data = poses * panels * (fields * FIELD_BYTES_PER_POSE + 2 * FLAG_BYTES_PER_POSE)
    return SCRIPT_BYTES + math.ceil(data)


def number_cell(key: str, value: object, tag: str = "td") -> str:
    """A table cell (or another element, ``tag``) of a summary number: shown
    to 4 significant digits (integers in full), the exact value in
    ``data-value`` and its name in ``data-key`` (``n/a`` and ``null`` for
    None or NaN)."""
    k = html.escape(key)
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        if value is None:
            return f'<{tag} class="num" data-key="{k}" data-value="null">n/a</{tag}>'
        return f'<{tag} data-key="{k}">{html.escape(str(value))}</{tag}>'
    if isinstance(value, (int, np.integer)):
        n = int(value)
        return f'<{tag} class="num" data-key="{k}" data-value="{n}">{n:,}</{tag}>'
    x = float(value)
    if not math.isfinite(x):
        return f'<{tag} class="num" data-key="{k}" data-value="null">n/a</{tag}>'
    return f'<{tag} class="num" data-key="{k}" data-value="{x!r}">{x:.4g}</{tag}>'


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
