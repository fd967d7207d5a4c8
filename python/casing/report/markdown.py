"""The summary as Markdown (``summary.md``), written from the same dict as ``summary.json``."""

from __future__ import annotations

from typing import Any

from casing.report.capability import CAPABILITY_FILES
from casing.report.files import ELLIPSOIDS, FILES, L5_FILES, L5_PNG, MAPS
from casing.report.slices import sources_text

_PARTS = (("trans", "M_T (translational)"), ("rot", "M_R (rotational)"))


def _num(x: float | None, fmt: str = ".4g") -> str:
    return "n/a" if x is None else format(x, fmt)


def _unit(text: str, part: dict[str, Any], power: int = 1) -> str:
    """``text`` with the unit of a part's σ (m/s or rad/s), or of its cube."""
    base = "m" if "J'_T" in part["measure"] else "rad"
    if text == "n/a":
        return text
    return f"{text} {base}/s" if power == 1 else f"{text} {base}³/s³"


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
        (
            "slowest speed σ3 (least over the reachable poses)",
            lambda p: _unit(_num(p["min_sigma3"]), p),
        ),
        ("Mev range (normalisation)", lambda p: _unit(_range(p["volume_range"]), p, 3)),
        ("σ3/σ1 range (normalisation)", lambda p: _range(p["isotropy_range"])),
    ]
    for label, cell in rows:
        out.append(f"| {label} | " + " | ".join(cell(s[part]) for part, _ in _PARTS) + " |")
    n = s["neutral"]
    state = "singular" if n["singular"] else ("reachable" if n["reachable"] else "unreachable")
    out += [
        "",
        f"Slice pose (the report's slice: {sources_text(s['maps'].get('sources', {}))}; "
        f"every map, ellipsoid and the l5 study use it): z {n['z_m']:.4g} m, "
        f"roll {n['roll_deg']:.4g}°, pitch {n['pitch_deg']:.4g}°, yaw {n['yaw_deg']:.4g}°, "
        f"{state}; M_T = {_num(n['trans']['index'])}, M_R = {_num(n['rot']['index'])}.",
        "",
        "## Maps (the paper's Fig. 2)",
        "",
        f"At z = {s['maps']['z_m']:.4g} m (the report's slice); roll × yaw at pitch "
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
    if "l5" in s:
        out += _l5_section(s["l5"])
    if "capability" in s:
        c = s["capability"]

        def kilo(x: float | None) -> str:
            return "n/a" if x is None else f"{x / 1e3:,.0f}"

        out += [
            "## What the machine delivers",
            "",
            f"Over the feasible poses ({c['feasible_fraction']:.1%} of the grid): smallest "
            f"torque held in both senses {kilo(c['min_torque'])} kN·m, smallest push "
            f"{kilo(c['min_push'])} kN, smallest pull {kilo(c['min_pull'])} kN.",
            "",
            f"![{CAPABILITY_FILES['capability.png']}](capability.png)",
            "",
        ]
    out += ["## Definitions", ""]
    out += [f"- **{k}**: {v}." for k, v in s["definitions"].items()]
    out += ["", "## Files", ""]
    described = {**FILES, **L5_FILES, **CAPABILITY_FILES}
    out += [f"- `{f}`: {described.get(f, '')}" for f in s["files"]]
    return "\n".join(out) + "\n"


def _l5_section(r: dict[str, Any]) -> list[str]:
    """The l5 study (``casing.report.l5``): a table over l5 and the verdict."""
    mid = r["at_mid_stroke"]
    best = r["largest_pitch_range"]
    verdict = (
        "Mid-stroke **does** give the largest pitch range of the values studied."
        if r["mid_maximises_pitch_range"]
        else "Mid-stroke does **not** give the largest pitch range: "
        + (
            "no value of l5 reaches the neutral pose."
            if best is None
            else f"l5 = {best['l5_m']:.4g} m gives {best['pitch_range_deg']:.4g}°."
        )
    )
    out = [
        "## l5: pitching motion over its stroke",
        "",
        f"At z = {r['z_m']:.4g} m (the report's slice) with l5 held fixed: the reachable "
        f"pitch interval around pitch {r.get('pitch_deg', 0.0):.4g}° at roll "
        f"{r.get('roll_deg', 0.0):.4g}°, yaw {r.get('yaw_deg', 0.0):.4g}° (searched to "
        "±89°, past the workspace's pitch axis: how far the machine pitches), and over the "
        "workspace at that height the GCI of J'_R, the mean M_R (normalised over every l5 "
        "together) and the reachable fraction.",
        "",
        f"At mid-stroke (l5 = {r['mid_stroke_m']:.4g} m) the pitch range is "
        f"{_num(mid['pitch_range_deg'])}° ({_num(mid['pitch_min_deg'])}° to "
        f"{_num(mid['pitch_max_deg'])}°), GCI of J'_R {_num(mid['gci_rot'])}. {verdict}",
        "",
        "| l5 (m) | pitch min (°) | pitch max (°) | range (°) | GCI J'_R | mean M_R | reachable |",
        "|---|---|---|---|---|---|---|",
    ]
    rows = zip(
        r["l5_m"],
        r["pitch_min_deg"],
        r["pitch_max_deg"],
        r["pitch_range_deg"],
        r["gci_rot"],
        r["mean_rot_index"],
        r["reachable_fraction"],
        strict=True,
    )
    for x, lo, hi, rng, g, m, f in rows:
        frac = "n/a" if f is None else f"{100 * f:.1f} %"
        out.append(
            f"| {x:.4g} | {_num(lo)} | {_num(hi)} | {_num(rng)} | {_num(g)} | {_num(m)} | {frac} |"
        )
    out += ["", f"![{L5_FILES[L5_PNG]}]({L5_PNG})", ""]
    return out
