"""``report.html``: the whole report as one interactive page.

The page holds the maps of ``casing.plot.explorer`` over the report's grid
(any field over any two axes, a slider for every other one, unreachable
poses hatched and singular ones red as in the PNG maps, hover readouts in
degrees and metres; the colour scale first chosen is ``--map-scale``'s), the
summary (every number of ``summary.json`` shown there, to four significant
digits, with the exact value in the cell's ``data-value``), the geometry,
and the two ellipsoid pictures, inlined. It needs no network and no server,
and opens in any current browser.

A page larger than ``casing.plot.explorer.MAX_PAGE_BYTES`` is refused before
the grid is computed (:func:`check_page_size`): the message names the axes to
give fewer values, or ``--no-html``.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any

from casing.grid import ManipulabilityGrid
from casing.plot.explore_data import page_field_count
from casing.plot.page import (
    MAX_PAGE_BYTES,
    PageTooLarge,
    check_page,
    number_cell,
    readout_block,
    render_page,
)
from casing.report import files
from casing.report.workspace import AXES, Workspace

#: The summary's sections shown as tables, with their headings.
SECTIONS: tuple[tuple[str, str], ...] = (
    ("trans", "M_T: translational (J'_T)"),
    ("rot", "M_R: rotational (J'_R)"),
    ("neutral", "The neutral pose"),
    ("maps", "The PNG maps' slices"),
    ("l5", "l5 study"),
    ("capability", "What the machine delivers (N·m, N; over the feasible poses)"),
)
#: The top-level numbers of ``summary.json`` shown first.
OVERVIEW: tuple[str, ...] = (
    "poses",
    "reachable_count",
    "reachable_fraction",
    "singular_count",
    "singular_reachable_count",
)


def check_page_size(
    workspace: Workspace, max_bytes: int | None = MAX_PAGE_BYTES, *, capability: bool = False
) -> None:
    """Refuses a workspace whose ``report.html`` could exceed ``max_bytes``
    (with the capability fields' maps when ``capability``: a geometry with
    ``max_force``).

    Raises
    ------
    PageTooLarge
        Naming the workspace, the page's size bound, and the flags to give
        fewer values (largest first), or ``--no-html``.
    """
    counts = sorted(((getattr(workspace, name).count, name) for name in AXES), reverse=True)
    largest = ", ".join(f"--{name} ({count:,})" for count, name in counts if count > 1)
    check_page(
        workspace.poses,
        page_field_count(capability),
        1,
        max_bytes,
        f"give fewer values to {largest}, or pass --no-html",
    )


def _cells(key: str, value: Any) -> str:
    """One cell: a number, or a list of them (each its own element)."""
    if isinstance(value, list):
        inner = ", ".join(number_cell(f"{key}.{i}", v, "span") for i, v in enumerate(value))
        return f'<td class="list">{inner}</td>'
    return number_cell(key, value)


def _table(rows: list[tuple[str, str, Any]], table_id: str) -> str:
    """``(label, key, value)`` rows as a table of number cells."""
    body = "".join(
        f"<tr><th>{html.escape(label)}</th>{_cells(key, v)}</tr>" for label, key, v in rows
    )
    return f'<table class="casing" id="{table_id}">{body}</table>'


def _records(records: dict[str, dict[str, Any]], key: str, table_id: str) -> str:
    """Sub-records of a section (best, worst; trans, rot) as one table: a row
    per record, a column per field (lists in one cell)."""
    columns: list[str] = []
    for rec in records.values():
        columns += [c for c in rec if c not in columns and not isinstance(rec[c], (str, dict))]
    head = "<tr><th></th>" + "".join(f"<th>{html.escape(c)}</th>" for c in columns) + "</tr>"
    rows = []
    for name, rec in records.items():
        cells = "".join(
            _cells(f"{key}.{name}.{c}", rec[c]) if c in rec else "<td></td>" for c in columns
        )
        rows.append(f"<tr><th>{html.escape(name)}</th>{cells}</tr>")
    return f'<table class="casing" id="{table_id}">{head}{"".join(rows)}</table>'


def _section(summary: dict[str, Any], section: str) -> str:
    """A section: its records (dict values) in one table, its numbers in another."""
    data = summary[section]
    records = {k: v for k, v in data.items() if isinstance(v, dict)}
    scalars = [
        (k, f"{section}.{k}", v)
        for k, v in data.items()
        if not isinstance(v, (dict, str))
        and not (isinstance(v, list) and not v)
        and not (isinstance(v, list) and any(isinstance(x, (dict, str)) for x in v))
    ]
    out = [_table(scalars, f"casing-summary-{section}")] if scalars else []
    if records:
        out.append(_records(records, section, f"casing-summary-{section}-records"))
    return "\n".join(out)


def summary_html(summary: dict[str, Any]) -> str:
    """The summary as tables: the overview, each part, the neutral pose, the
    maps' slices, l5 (when studied), the options and the geometry."""
    out = ["<h2>Summary</h2>"]
    ws = summary["workspace"]
    opts = summary["options"]
    out.append(
        f"<p>Workspace <code>{html.escape(ws['flags'])}</code>; constraint "
        f"<code>{html.escape(opts['constraint'])}</code>, normalised over "
        f"<code>{html.escape(opts['normalize_over'])}</code>; geometry "
        f"<code>{html.escape(str(summary['geometry']['source']))}</code>; casing "
        f"{html.escape(str(summary['casing_version']))}.</p>"
    )
    out.append(_table([(k, k, summary[k]) for k in OVERVIEW], "casing-summary"))
    for section, heading in SECTIONS:
        if summary.get(section) is None:
            continue
        out.append(f"<h3>{html.escape(heading)}</h3>")
        out.append(_section(summary, section))
    notes = summary["maps"].get("notes") or []
    out += [f"<p>Note: {html.escape(n)}</p>" for n in notes]
    out.append("<h3>Geometry (m, m/s)</h3>")
    actuators = {a["name"]: a for a in summary["geometry"]["actuators"]}
    keyed = {str(i): a for i, a in enumerate(summary["geometry"]["actuators"])}
    table = _records(keyed, "geometry.actuators", "casing-geometry")
    for i, name in enumerate(actuators):
        table = table.replace(f"<tr><th>{i}</th>", f"<tr><th>{html.escape(name)}</th>", 1)
    out.append(table)
    l5 = summary["geometry"].get("l5")
    if l5 is not None:
        rows = [(k, f"geometry.l5.{k}", v) for k, v in l5.items()]
        out.append(_table(rows, "casing-geometry-l5"))
    defs = "".join(
        f"<li><b>{html.escape(k)}</b>: {html.escape(v)}</li>"
        for k, v in summary["definitions"].items()
    )
    out.append(f"<h3>Definitions</h3><ul>{defs}</ul>")
    return "\n".join(out)


def ellipsoids_html(folder: Path) -> str:
    """The ellipsoid pictures of the report folder, inlined as PNG data."""
    out = ["<h2>Ellipsoids</h2>"]
    for part, name in files.ELLIPSOIDS.items():
        path = folder / name
        if not path.exists():
            continue
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        out.append(
            f'<figure><img class="casing" id="casing-ellipsoids-{part}" alt="{html.escape(name)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{html.escape(files.FILES[name])}'
            "</figcaption></figure>"
        )
    return "\n".join(out)


def write_report_html(
    path: Path,
    grid: ManipulabilityGrid,
    summary: dict[str, Any],
    folder: Path,
    *,
    scale: str = "grid",
) -> None:
    """Writes ``report.html`` for ``grid`` and its ``summary`` to ``path``,
    inlining the ellipsoid pictures found in ``folder``."""
    from casing.plot.explore_view import map_view

    view = map_view({"grid": grid}, scale=scale)
    title = f"casing report: {summary['workspace']['flags']}"
    blocks: list[Any] = [
        "<p>The manipulability of the geometry over the whole workspace: pick a field and "
        "two axes, move the sliders for the others.</p>",
        view.layout,
        readout_block(),
        summary_html(summary),
        ellipsoids_html(folder),
    ]
    path.write_text(render_page(title, blocks, [view.callback]), encoding="utf-8")


__all__ = ["PageTooLarge", "check_page_size", "summary_html", "write_report_html"]
