"""The summary as Markdown (``summary.md``), written from the same dict as ``summary.json``."""

from __future__ import annotations

from typing import Any

from casing.report.files import ELLIPSOIDS, FILES, MAPS

_PARTS = (("trans", "M_T (translational)"), ("rot", "M_R (rotational)"))


def _num(x: float | None, fmt: str = ".4g") -> str:
    return "n/a" if x is None else format(x, fmt)


def _pose(rec: dict[str, Any] | None) -> str:
    if rec is None:
        return "n/a (no pose in the normalisation set)"
    text = (
        f"**{_num(rec['index'])}** at z {rec['z_m']:.4g} m, roll {rec['roll_deg']:.4g}°, "
        f"pitch {rec['pitch_deg']:.4g}°, yaw {rec['yaw_deg']:.4g}°"
    )
    if rec.get("ties", 1) > 1:
        text += f" (first of {rec['ties']} tied poses)"
    return text


def _range(r: list[float] | None) -> str:
    return "n/a" if r is None else f"{r[0]:.4g} – {r[1]:.4g}"


def to_markdown(summary: dict[str, Any]) -> str:
    """``summary.md``: the summary dict of ``casing.report.summary.summarize`` as Markdown."""
    s = summary
    ws = s["workspace"]
    opts = s["options"]
    out = [
        "# casing report",
        "",
        f"casing {s['casing_version']} · geometry: {s['geometry']['source']} · "
        f"constraint `{opts['constraint']}` · normalised over `{opts['normalize_over']}` poses",
        "",
        "## Workspace",
        "",
        "| axis | start | stop | count | unit |",
        "|---|---|---|---|---|",
    ]
    for name, a in ws["axes"].items():
        out.append(f"| {name} | {a['start']:g} | {a['stop']:g} | {a['count']} | {a['unit']} |")
    shape = " × ".join(str(n) for n in ws["shape"])
    out += [
        "",
        f"`casing report {ws['flags']}`",
        "",
        f"{s['poses']:,} poses ({shape}); **{100 * s['reachable_fraction']:.1f} %** reachable "
        f"({s['reachable_count']:,} inside every stroke limit); {s['singular_count']:,} singular "
        f"({s['singular_reachable_count']:,} of them reachable).",
        "",
        "## Results",
        "",
        "| | " + " | ".join(label for _, label in _PARTS) + " |",
        "|---|---|---|",
    ]
    rows: list[tuple[str, Any]] = [
        ("best M", lambda p: _pose(p["best"])),
        ("worst M", lambda p: _pose(p["worst"])),
        ("mean M over reachable poses", lambda p: _num(p["mean_index"])),
        ("global conditioning index", lambda p: _num(p["gci"])),
        ("poses in the normalisation set", lambda p: f"{p['normalized_count']:,}"),
        ("Mev range (normalisation)", lambda p: _range(p["volume_range"])),
        ("σ3/σ1 range (normalisation)", lambda p: _range(p["isotropy_range"])),
    ]
    for label, cell in rows:
        out.append(f"| {label} | " + " | ".join(cell(s[part]) for part, _ in _PARTS) + " |")
    n = s["neutral"]
    state = "singular" if n["singular"] else ("reachable" if n["reachable"] else "unreachable")
    out += [
        "",
        f"Neutral pose (the grid pose nearest to (0.8 m, 0, 0, 0)): z {n['z_m']:.4g} m, "
        f"roll {n['roll_deg']:.4g}°, pitch {n['pitch_deg']:.4g}°, yaw {n['yaw_deg']:.4g}°, "
        f"{state}; M_T = {_num(n['trans']['index'])}, M_R = {_num(n['rot']['index'])}.",
        "",
        "## Maps (the paper's Fig. 2)",
        "",
        f"At z = {s['maps']['z_m']:.4g} m; roll × yaw at pitch "
        f"{s['maps']['roll_yaw_at_pitch_deg']:.4g}°, pitch × yaw at roll "
        f"{s['maps']['pitch_yaw_at_roll_deg']:.4g}°. The colours are the grid's M "
        "(normalised over the whole 4-D grid), one scale per part from 0 to its maximum; "
        "hatched grey: outside a stroke limit; red: singular.",
        "",
    ]
    out += [f"- {note}" for note in s["maps"]["notes"]]
    if s["maps"]["notes"]:
        out.append("")
    for m in MAPS:
        out += [f"![{FILES[m.file]}]({m.file})", ""]
    out += ["## Ellipsoids", ""]
    for file in ELLIPSOIDS.values():
        out += [f"![{FILES[file]}]({file})", ""]
    out += ["## Definitions", ""]
    out += [f"- **{k}**: {v}." for k, v in s["definitions"].items()]
    out += ["", "## Files", ""]
    out += [f"- `{f}`: {FILES.get(f, '')}" for f in s["files"]]
    return "\n".join(out) + "\n"
