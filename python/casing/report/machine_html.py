"""``report.html`` of a mechanism report: the whole report of a hexapod, a
3-RPS or any machine file as one interactive, self-contained page.

The page holds the maps of ``casing.plot.explorer`` over the report's grid
(any field over any two of the task's axes, a slider for every other axis
with several values, unreachable poses hatched and singular ones red as in
the PNG maps, hover readouts in the task's units: m and degrees), first
shown over the axes of the PNG maps at the report's slice; the summary
(every number of ``summary.json`` shown to four significant digits, the
exact value in the cell's ``data-value``); the machine's legs; and the
ellipsoid and guide-study pictures, inlined. It needs no network and no
server.

A page larger than ``casing.plot.page.MAX_PAGE_BYTES`` is refused before
the grid is computed (:func:`check_mechanism_page`).
"""

from __future__ import annotations

import base64
import html
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from casing.mechanism import MechanismGrid
from casing.plot.explore_data import CAPABILITY_FIELDS, MEASURE_FIELDS
from casing.plot.page import MAX_PAGE_BYTES, check_page, number_cell, readout_block, render_page
from casing.report.workspace import AxisSpec

REPORT_HTML = "report.html"
#: Memory the page needs per pose on top of the report (bytes), as the
#: oscillator's (``casing.report.HTML_BYTES_PER_POSE``).
HTML_BYTES_PER_POSE = 160
#: The pictures inlined, with their captions.
PICTURES: dict[str, str] = {
    "ellipsoids_trans.png": "translational ellipsoids (J'_T) at the slice, best and worst M_T pose",
    "ellipsoids_rot.png": "rotational ellipsoids (J'_R) at the slice, best and worst M_R pose",
    "guide_pitch.png": "the guide study: reachable pitch, GCI and mean M_R over the guide's "
    "position",
    "map_rot.png": "M_R over the maps' two axes at the slice",
    "map_trans.png": "M_T over the maps' two axes at the slice",
    "stroke_limits.png": "which leg's stroke limit binds, with the margin's contours (mm)",
}
#: The fields a mechanism's page can show (``casing.plot.explore_data``'s,
#: but the best l5, which such a grid has not).
FIELD_COUNT = sum(1 for f in MEASURE_FIELDS if f.key != "best_l5")


def check_mechanism_page(
    axes: Mapping[str, AxisSpec],
    max_bytes: int | None = MAX_PAGE_BYTES,
    *,
    capability: bool = False,
) -> None:
    """Refuses a workspace whose ``report.html`` could exceed ``max_bytes``
    (with the capability fields' maps when ``capability``).

    Raises
    ------
    casing.plot.page.PageTooLarge
        Naming the page's size bound and the flags to give fewer values
        (largest first), or ``--no-html``.
    """
    poses = 1
    for spec in axes.values():
        poses *= spec.count
    counts = sorted(((s.count, n) for n, s in axes.items()), reverse=True)
    largest = ", ".join(f"--{n} ({c:,})" for c, n in counts if c > 1)
    check_page(
        poses,
        FIELD_COUNT + (len(CAPABILITY_FIELDS) if capability else 0),
        1,
        max_bytes,
        f"give fewer values to {largest}, or pass --no-html",
    )


def _table(rows: list[tuple[str, str, Any]], table_id: str) -> str:
    body = "".join(
        f"<tr><th>{html.escape(label)}</th>{number_cell(key, v)}</tr>" for label, key, v in rows
    )
    return f'<table class="casing" id="{table_id}">{body}</table>'


def _record_rows(prefix: str, rec: Mapping[str, Any]) -> list[tuple[str, str, Any]]:
    """A record's numbers (lists one row per item, sub-records flattened)."""
    rows: list[tuple[str, str, Any]] = []
    for k, v in rec.items():
        key = f"{prefix}.{k}"
        if isinstance(v, Mapping):
            rows += _record_rows(key, v)
        elif isinstance(v, list):
            rows += [(f"{key}[{i}]", f"{key}.{i}", x) for i, x in enumerate(v)]
        else:
            rows.append((key, key, v))
    return rows


def summary_html(summary: Mapping[str, Any]) -> str:
    """The summary as tables: the machine and workspace, the reductions, the
    best and worst poses, the guide study (when made), what is not shown."""
    m, ws = summary["machine"], summary["workspace"]
    coords = ", ".join(
        f"{c} ({'°' if u == 'rad' else u})"
        for c, u in zip(m["coordinates"], m["units"], strict=True)
    )
    out = [
        "<h2>Summary</h2>",
        f"<p>A {html.escape(m['kind'])} machine ({len(m['legs'])} legs, {m['guides']} guides) "
        f"from <code>{html.escape(str(m['source']))}</code>; task {html.escape(coords)}; "
        f"workspace <code>{html.escape(ws['flags'])}</code>.</p>",
        _table(
            [
                (k, k, summary[k])
                for k in ("poses", "reachable_fraction", "singular_count", "unsolved_count")
            ],
            "casing-summary",
        ),
        "<h3>Reductions</h3>",
        _table([(k, f"reductions.{k}", v) for k, v in summary["reductions"].items()], "casing-red"),
    ]
    for part, heading in (
        ("trans", "M_T: translational (J'_T)"),
        ("rot", "M_R: rotational (J'_R)"),
    ):
        out.append(f"<h3>{html.escape(heading)}</h3>")
        rows = []
        for which in ("best", "worst"):
            rec = summary[part][which]
            rows += [] if rec is None else _record_rows(f"{part}.{which}", rec)
        out.append(_table(rows, f"casing-summary-{part}"))
    out.append("<h3>The slice</h3>")
    out.append(_table(_record_rows("workspace.slice", ws["slice"]), "casing-slice"))
    if summary.get("guide") is not None:
        out.append("<h3>Guide study</h3>")
        out.append(_table(_record_rows("guide", summary["guide"]), "casing-summary-guide"))
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in summary["not_shown"])
    out.append(f"<h3>Not shown for this machine</h3><ul>{notes}</ul>")
    return "\n".join(out)


def pictures_html(folder: Path) -> str:
    """The report's pictures found in ``folder``, inlined as PNG data."""
    out = ["<h2>Pictures</h2>"]
    for name, caption in PICTURES.items():
        path = folder / name
        if not path.exists():
            continue
        data = base64.b64encode(path.read_bytes()).decode("ascii")
        key = name.removesuffix(".png").replace("_", "-")
        out.append(
            f'<figure><img class="casing" id="casing-{key}" alt="{html.escape(name)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{html.escape(caption)}'
            "</figcaption></figure>"
        )
    return "\n".join(out)


def write_mechanism_html(
    path: Path,
    grid: MechanismGrid,
    summary: Mapping[str, Any],
    folder: Path,
    *,
    held: Mapping[str, float],
    scale: str = "grid",
) -> None:
    """Writes ``report.html`` for ``grid`` and its ``summary`` to ``path``
    (module docs), the maps first over the summary's map axes (else the
    grid's last two) at ``held`` (m, rad), the pictures found in ``folder``
    inlined."""
    from casing.plot.explore_view import map_view

    names = list(grid.axes)
    over = summary["workspace"]["maps_over"]
    x, y = (over[0], over[1]) if over is not None else (names[-1], names[-2])
    view = map_view({"grid": grid}, x=x, y=y, at=dict(held), scale=scale)
    title = (
        f"casing report: a {summary['machine']['kind']} machine, {summary['workspace']['flags']}"
    )
    blocks: list[Any] = [
        "<p>The manipulability of the machine over its whole workspace: pick a field and two "
        "axes, move the sliders for the others.</p>",
        view.layout,
        readout_block(),
        summary_html(summary),
        pictures_html(folder),
    ]
    path.write_text(render_page(title, blocks, [view.callback]), encoding="utf-8")
