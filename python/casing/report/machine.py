"""``casing report`` for a machine file of any kind (a hexapod, a 3-RPS, a
casing oscillator written as a mechanism): what the report shows of it.

``write_mechanism_report`` computes the machine's grid over its task's axes
(``casing.manipulability_grid(machine, **axes)``) and writes into one folder,
atomically as the oscillator's report (``casing.report.atomic``):

- ``map_rot.png``, ``map_trans.png``: M_R and M_T over the two task axes
  with the most values (the first two in the task's order on a tie), the
  others held at the report's slice (by default 0, and ``z`` at the middle
  of its axis; ``at=``), and ``stroke_limits.png``: which leg's stroke
  limit binds there, with the margin's contours (``casing.plot.grid_map``,
  ``casing.plot.stroke_map``); none when fewer than two axes have several
  values;
- ``summary.json`` and ``summary.md``: the machine, the workspace, the
  design-study reductions (reachable fraction; per part GCI, worst
  isotropy, smallest σ3, mean volume), the best and worst pose of each
  index, and what the report does not show for this machine;
- ``capability.png`` for a machine with ``max_force``: its torque (where
  the kind has one) and push capability and the binding actuator over the
  same axes (``casing.plot.capability_map``; the fields computed in the
  grid's pass), and the capability reductions in the summary
  (``casing.report.capability``);
- ``grid.nc``: ``MechanismGrid.to_xarray()`` as NetCDF;
- ``machine.toml``: the machine, as a mechanism file.

- ``ellipsoids_trans.png``, ``ellipsoids_rot.png``: the ellipsoids of
  ``J'_T`` and ``J'_R`` at the slice pose and the best and worst pose of
  each index, the poses in the task's coordinates
  (``casing.report.machine_ellipsoids``);
- with ``l5=`` (``--l5``) for a machine with a guide, ``guide_pitch.png``
  and the summary's ``guide`` section: the reachable pitch range through
  the slice, GCI and mean M_R over the first guide's positions
  (``casing.report.machine_guide``, the oscillator's l5 study over any
  task); for a machine without a guide the summary says there is none;
- ``report.html``: the whole report as one self-contained page, the
  interactive maps over the task's axes, the summary and the pictures
  (``casing.report.machine_html``; not with ``html=False``).

What the report does not show for this machine, and why, is listed in the
summary (``not_shown``): the maps when fewer than two axes have several
values; the guide study of a machine without a guide, or when not asked
for; what the machine delivers when it has no ``max_force`` (with it:
``capability.png``, the summary's ``capability`` and the page's capability
maps).
"""

from __future__ import annotations

import json
import math
import signal
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing._display import ShortRepr
from casing._memory import available_memory, check_fits, fewer_values
from casing.design.machine_sweep import MECHANISM_POSE_BYTES
from casing.grid import REDUCTIONS, reduction_unit
from casing.grid import manipulability_grid as any_grid
from casing.mechanism import Mechanism, MechanismGrid, manipulability_grid
from casing.plot import grid_map, stroke_map
from casing.report import capability as delivered
from casing.report.atomic import Staging, signals_held
from casing.report.dataset import write_netcdf
from casing.report.machine_ellipsoids import (
    ELLIPSOID_FILES,
    mechanism_panels,
    plot_mechanism_ellipsoids,
)
from casing.report.machine_guide import (
    GUIDE_PNG,
    guide_positions,
    guide_record,
    guide_study,
    plot_guide,
)
from casing.report.machine_html import (
    HTML_BYTES_PER_POSE,
    REPORT_HTML,
    check_mechanism_page,
    write_mechanism_html,
)
from casing.report.workspace import AxisSpec

MAP_FILES = {"rot": "map_rot.png", "trans": "map_trans.png"}
STROKE_PNG = "stroke_limits.png"
SUMMARY_JSON = "summary.json"
SUMMARY_MD = "summary.md"
GRID_NC = "grid.nc"
MACHINE_TOML = "machine.toml"

_grid: Any = manipulability_grid  # its axes are keywords, as its options are
grid_with_fields: Any = any_grid  # the same, with the capability fields

#: What the report of a mechanism does not show (yet), as its summary says.
NOT_SHOWN: tuple[str, ...] = ()
#: The note for a machine without actuator data.
NO_CAPABILITY = "what the machine delivers (capability.png): the machine has no max_force"
#: The note for a machine without a guide.
NO_GUIDE = "the guide study (--l5): this machine has no guide"
#: The note for a machine with a guide when no study was asked for.
GUIDE_NOT_ASKED = "the guide study: not asked for (--l5 START:STOP:COUNT or --l5 stroke)"

#: Bytes per pose a mechanism report holds besides the grid (the summary's
#: masks, the map planes and the NetCDF writer's copies).
EXTRA_BYTES_PER_POSE = 96


class MechanismGridError(ValueError):
    """``manipulability_grid`` refused the machine and workspace (its message says why)."""


@dataclass(frozen=True, repr=False)
class MechanismReport(ShortRepr):
    """A written report of a mechanism.

    Attributes
    ----------
    out : Path
    files : tuple of str
    summary : dict
        The contents of ``summary.json``.
    grid : MechanismGrid
    """

    out: Path
    files: tuple[str, ...]
    summary: dict[str, Any]
    grid: MechanismGrid


def flags(specs: Mapping[str, AxisSpec]) -> str:
    """The workspace as command-line flags."""
    return " ".join(f"--{n}={s.text()}" for n, s in specs.items())


def _float(x: Any) -> float | None:
    v = float(x)
    return v if np.isfinite(v) else None


def _pose(grid: MechanismGrid, index: tuple[int, ...]) -> dict[str, Any]:
    """A pose's task coordinates in the summary's units (m, degrees)."""
    out: dict[str, Any] = {}
    for (name, axis), i in zip(grid.axes.items(), index, strict=True):
        v = float(axis[i])
        out[f"{name}_deg" if grid.units[name] == "rad" else f"{name}_m"] = (
            float(np.rad2deg(v)) if grid.units[name] == "rad" else v
        )
    return out


def _extreme(grid: MechanismGrid, part: str, best: bool) -> dict[str, Any] | None:
    index: NDArray[np.float64] = getattr(grid, part).index
    finite = np.isfinite(index)
    if not finite.any():
        return None
    flat = np.where(finite, index, -np.inf if best else np.inf)
    k = int(np.argmax(flat) if best else np.argmin(flat))
    at = tuple(int(i) for i in np.unravel_index(k, index.shape))
    return {"index": float(index[at]), **_pose(grid, at)}


def map_axes(grid: MechanismGrid) -> tuple[str, str] | None:
    """The two axes with the most values (the task's order on a tie),
    horizontal first; None when fewer than two have several."""
    ranked = sorted(grid.axes, key=lambda n: -len(grid.axes[n]))
    if len(ranked) < 2 or len(grid.axes[ranked[1]]) < 2:
        return None
    a, b = ranked[0], ranked[1]
    order = list(grid.axes)
    return (a, b) if order.index(a) > order.index(b) else (b, a)


def _held(grid: MechanismGrid, at: Mapping[str, float] | None) -> dict[str, float]:
    """The slice: ``at``'s values, else 0 (``z``: the middle of its axis),
    each taken at the nearest grid value (m, rad)."""
    out = {}
    for name, axis in grid.axes.items():
        want = (at or {}).get(name, float(axis[len(axis) // 2]) if name == "z" else 0.0)
        out[name] = float(axis[int(np.argmin(np.abs(axis - want)))])
    return out


def write_mechanism_report(
    out: str | Path,
    machine: Mechanism,
    axes: Mapping[str, AxisSpec],
    *,
    source: str,
    constraint: str = "exact",
    normalize_over: str = "reachable",
    threads: int | None = None,
    at: Mapping[str, float] | None = None,
    progress: Callable[[int, int], object] | None = None,
    map_scale: str = "grid",
    l5: AxisSpec | None = None,
    html: bool = True,
) -> MechanismReport:
    """Computes the grid of ``machine`` over ``axes`` (one ``AxisSpec`` per
    task coordinate, m or degrees) and writes the report into ``out``
    (module docs).

    ``l5``: positions of the machine's first guide (m, within its stroke)
    for the guide study (module docs); ``html``: write ``report.html``.

    Raises
    ------
    MechanismGridError
        The grid refused the machine or workspace.
    ValueError
        ``at`` naming an axis that is not the task's, or a value outside
        its axis; ``l5`` for a machine without a guide or outside its
        stroke (the message starts ``l5:``).
    casing.report.html.PageTooLarge
        ``report.html`` could be too large for a browser (checked before
        anything is computed).
    MemoryError
        The report would not fit in the memory available (checked from the
        counts before anything is allocated).
    OSError
        A file cannot be written; the folder is left as it was.
    """
    t0 = time.perf_counter()
    unknown = sorted(set(at or {}) - set(machine.coordinates))
    if unknown:
        raise ValueError(
            f"at: {unknown[0]!r} is not a task coordinate ({', '.join(machine.coordinates)})"
        )
    values = {n: s.values() for n, s in axes.items()}
    for name, v in (at or {}).items():
        lo, hi = float(values[name].min()), float(values[name].max())
        pad = 1e-9 * max(1.0, abs(lo), abs(hi))
        if not lo - pad <= v <= hi + pad:
            raise ValueError(f"at: {name} = {v:.6g} lies outside its axis [{lo:.6g}, {hi:.6g}]")
    positions = None if l5 is None else guide_positions(machine, l5.values())
    counts = [(f"--{n}", s.count) for n, s in axes.items()]
    poses = math.prod(s.count for s in axes.values())
    per_pose = MECHANISM_POSE_BYTES + 8 * machine.legs + EXTRA_BYTES_PER_POSE
    fields = delivered.machine_fields(machine)  # what it delivers, in the same pass
    per_pose += 8 * len(fields)
    if html:
        per_pose += HTML_BYTES_PER_POSE
        check_mechanism_page(axes, capability=bool(fields))
    check_fits(
        f"the workspace {flags(axes)} has {poses:,} poses; its report",
        {"report": poses * per_pose},
        {"report": fewer_values(counts)},
        available_memory(),
    )
    folder = Path(out)
    with Staging(folder) as stage:
        try:
            grid = (_grid if not fields else grid_with_fields)(
                machine,
                constraint=None if machine.kind != "casing-oscillator" else constraint,
                normalize_over=normalize_over,
                threads=threads,
                **({"fields": fields} if fields else {}),
                **values,
            )
        except ValueError as exc:
            raise MechanismGridError(str(exc)) from exc
        if progress is not None:
            progress(poses, poses)
        t_grid = time.perf_counter() - t0
        written: list[str] = []
        held = _held(grid, at)
        shown = map_axes(grid)
        notes = list(NOT_SHOWN) + ([] if fields else [NO_CAPABILITY])
        if not machine.guides:
            notes.insert(0, NO_GUIDE)
        elif positions is None:
            notes.insert(0, GUIDE_NOT_ASKED)
        if shown is None:
            notes.insert(0, "the maps (fewer than two axes have several values)")
        else:
            x, y = shown
            for part, name in MAP_FILES.items():
                symbol = "M_R" if part == "rot" else "M_T"
                p = grid_map(
                    grid,
                    f"{part}.index",
                    x=x,
                    y=y,
                    at=held,
                    contours=True,
                    label=symbol,
                    scale="slice" if map_scale == "slice" else "grid",
                )
                p.figure.savefig(stage.path / name, dpi=100)
                written.append(name)
            p = stroke_map(grid, x=x, y=y, at=held)
            p.figure.savefig(stage.path / STROKE_PNG, dpi=100)
            written.append(STROKE_PNG)
        for part, name in ELLIPSOID_FILES.items():
            plot_mechanism_ellipsoids(
                machine,
                part,
                mechanism_panels(grid, part, held),
                stage.path / name,
                constraint=None if machine.kind != "casing-oscillator" else constraint,
            )
            written.append(name)
        study = None
        if positions is not None:
            study = guide_study(
                machine,
                positions,
                grid.axes,
                held,
                constraint=None if machine.kind != "casing-oscillator" else constraint,
                threads=threads,
            )
            plot_guide(study, stage.path / GUIDE_PNG)
            written.append(GUIDE_PNG)
        drawn, capability = delivered.machine_files(grid, shown, held, stage.path)
        written += drawn
        (stage.path / MACHINE_TOML).write_text(machine.to_toml(), encoding="utf-8")
        written.append(MACHINE_TOML)
        ds = grid.to_xarray()
        ds.attrs.update({"machine_source": source, "workspace_flags": flags(axes)})
        with signals_held((signal.SIGINT,), only_if_raising=True):
            write_netcdf(ds, stage.path / GRID_NC)
        written.append(GRID_NC)
        written += [SUMMARY_JSON, SUMMARY_MD]
        if html:
            written.append(REPORT_HTML)
        reduced = grid.summary(threads=threads)
        summary: dict[str, Any] = {
            "machine": {
                "kind": machine.kind,
                "legs": list(machine.names),
                "guides": len(machine.guides),
                "source": source,
                "coordinates": list(machine.coordinates),
                "units": list(machine.units),
            },
            "workspace": {
                "flags": flags(axes),
                "shape": list(grid.shape),
                "maps_over": None if shown is None else list(shown),
                "slice": {n: _float(v) for n, v in held.items()},
            },
            "poses": poses,
            "reachable_fraction": _float(np.mean(grid.reachable)),
            "singular_count": int(grid.singular.sum()),
            "unsolved_count": int((~grid.solved).sum()),
            "reductions": {
                n: _float(reduced[n]) for n in REDUCTIONS if not n.endswith("mean_index")
            },
            "trans": {
                "best": _extreme(grid, "trans", True),
                "worst": _extreme(grid, "trans", False),
            },
            "rot": {"best": _extreme(grid, "rot", True), "worst": _extreme(grid, "rot", False)},
            "guide": None if study is None else guide_record(study),
            "not_shown": notes,
            **({} if capability is None else {"capability": capability}),
            "files": written,
            "seconds": {"grid": t_grid, "total": time.perf_counter() - t0},
        }
        text = json.dumps(summary, indent=2, ensure_ascii=False, allow_nan=False)
        (stage.path / SUMMARY_JSON).write_text(text + "\n", encoding="utf-8")
        (stage.path / SUMMARY_MD).write_text(to_markdown(summary), encoding="utf-8")
        if html:
            write_mechanism_html(
                stage.path / REPORT_HTML, grid, summary, stage.path, held=held, scale=map_scale
            )
        stage.commit(written, marker=SUMMARY_JSON)
    return MechanismReport(out=folder, files=tuple(written), summary=summary, grid=grid)


def pose_text(rec: dict[str, Any] | None) -> str:
    """``0.512 at x 0 m, yaw 5°`` (four significant digits), or n/a."""
    if rec is None:
        return "n/a"
    coords = ", ".join(
        f"{k[:-4]} {v:.4g}°" if k.endswith("_deg") else f"{k[:-2]} {v:.4g} m"
        for k, v in rec.items()
        if k != "index"
    )
    return f"{rec['index']:.4g} at {coords}"


def to_markdown(s: dict[str, Any]) -> str:
    """``summary.md`` of a mechanism report."""
    m, ws = s["machine"], s["workspace"]
    coords = ", ".join(
        f"{c} ({'°' if u == 'rad' else u})"
        for c, u in zip(m["coordinates"], m["units"], strict=True)
    )
    lines = [
        f"# casing report: a {m['kind']} machine",
        "",
        f"- machine: {m['source']} ({len(m['legs'])} legs, {m['guides']} guides); task {coords}",
        f"- workspace: `{ws['flags']}` ({s['poses']:,} poses)",
        f"- reachable: {100 * (s['reachable_fraction'] or 0):.1f} %; singular poses: "
        f"{s['singular_count']:,}; poses the task could not place: {s['unsolved_count']:,}",
        "",
        "| reduction | value |",
        "|---|---|",
    ]
    for name, v in s["reductions"].items():
        unit = reduction_unit(name)
        text = "n/a" if v is None else f"{v:.4g}" + ("" if unit == "1" else f" {unit}")
        lines.append(f"| {name} | {text} |")
    lines.append("")
    for part, label in (("trans", "M_T"), ("rot", "M_R")):
        lines.append(
            f"- {label}: best {pose_text(s[part]['best'])}; worst {pose_text(s[part]['worst'])}"
        )
    if ws["maps_over"] is not None:
        lines.append(f"- maps over {ws['maps_over'][1]} × {ws['maps_over'][0]}")
    for name, v in s.get("capability", {}).items():  # what it delivers (max_force)
        unit = reduction_unit(name)
        text = "n/a" if v is None else f"{v:.4g}" + ("" if unit == "1" else f" {unit}")
        lines.append(f"- {name}: {text}")
    g = s.get("guide")
    if g is not None:
        mid = g["at_mid_stroke"]["pitch_range_deg"]
        best = g["largest_pitch_range"]
        most = (
            "n/a"
            if best is None
            else f"{best['pitch_range_deg']:.4g}° at {best['position_m']:.4g} m"
        )
        lines += [
            "",
            f"Guide {g['guide']} study ({len(g['positions_m'])} positions): pitch range at "
            f"mid-stroke ({g['mid_stroke_m']:.4g} m) {'n/a' if mid is None else f'{mid:.4g}°'}, "
            f"largest {most}; mid-stroke maximises it: {g['mid_maximises_pitch_range']}.",
        ]
    lines += ["", "Not shown for this machine (yet): " + "; ".join(s["not_shown"]) + "."]
    return "\n".join(lines) + "\n"
