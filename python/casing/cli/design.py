"""``casing design``: design studies on the command line (docs/model.md,
"Design studies").

A full-factorial sweep of ``--param NAME=LO:HI[:COUNT]`` (several; COUNT
default 11) over the workspace, or with ``--optimize`` differential
evolution over the same bounds (COUNT ignored); or, with several
``--geometry FILE`` and no ``--param``, the given designs side by side. The
objective (``--objective``, default ``rot.gci``) is maximised subject to
``--constraint NAME>=VALUE`` (several). Writes into ``--out DIR``:
``summary.json`` and ``summary.md`` (every design's reductions, the best),
``design.nc`` (the sweep with a ``design`` dimension; needs xarray and
netCDF4), ``geometry.toml`` (the best design) and, for one or two swept
parameters, ``objective.png`` (a line or a heat map with the constraint
boundary, the base and the best design marked), and ``compare_maps.png``:
the combined indices M_R and M_T over roll × yaw (at the middle of the z and
pitch axes, as ``casing report``) of the base (the first ``--geometry``)
and the best design side by side, with their difference, all on the base
design's ranges, poses outside a stroke limit hatched (needs matplotlib).
``summary.md``'s table has the base design's row first (a sweep), a column
per parameter (with its unit), the objective and each constrained
reduction, to four significant digits.
And ``design.html``, the study as one interactive page for a browser
(needs bokeh; not with ``--no-html``).

The files are written into a staging folder inside ``--out`` and moved in
with ``summary.json`` last (as ``casing report`` does): a folder with
``summary.json`` holds the whole study it describes, and an error or
Ctrl-C leaves ``--out`` as it was. A progress bar shows the sweep's pose
evaluations, or the optimiser's generations.

With ``--geometry`` a machine file of another kind (a hexapod, a 3-RPS:
``casing.load``), the parameters are named per leg and guide
(``B3.x``, ``b5.z``, ``l2.stroke.max``, a radial hexapod's
``platform_radius``...; docs/model.md), the axes are the machine's task
coordinates (``--x`` ... ``--yaw``; ``--z`` required, the others 0 by
default, as ``casing report``), and the study writes ``summary.json``,
``summary.md``, ``design.nc``, ``machine.toml`` (the best design) and
``objective.png``; it says what it does not write for such a machine
(``compare_maps.png``, ``design.html``). The capability reductions
(``min_torque``, ``min_push``, ...) are objectives and constraints of such a
machine too, from the actuator data of its file (``max_force``, ...).

Exit status 0 on success; 2 on a bad flag (the message names it) and on a
study that would not fit in the memory available (computed from the flags
before anything is allocated, see ``casing.cli.size``; the message gives the
GB needed and the flags to reduce); 1 when no design meets the constraints;
130 on Ctrl-C (the sweep stops between slabs).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from casing import MAX_THREADS
from casing._arrays import short_repr
from casing.capability import CAPABILITY_REDUCTIONS
from casing.cli.geometry import load_machine
from casing.cli.size import check_design
from casing.cli.usage import UsageError
from casing.design import DesignSweep, Family, design_sweep, optimize_geometry
from casing.geometry import Geometry
from casing.grid import REDUCTIONS, manipulability_grid, reduction_unit
from casing.mechanism import Mechanism
from casing.plot.maps import UNREACHABLE_FACE, UNREACHABLE_HATCH, cell_edges, cells
from casing.plot.page import MAX_PAGE_BYTES
from casing.report.atomic import Staging
from casing.report.progress import ProgressBar
from casing.report.slices import slice_of_axes
from casing.report.workspace import DEFAULT_FLAGS, Workspace

DEFAULT_OUT = "casing-design"
DEFAULT_COUNT = 11


def add_parser(sub: Any) -> None:
    """Adds ``design`` to the ``casing`` subcommands."""
    p = sub.add_parser(
        "design",
        help="design study: sweep or optimise geometry parameters over a workspace",
        description=__doc__.split("\n\n")[1].replace("\n", " "),
    )
    p.add_argument(
        "--geometry",
        metavar="FILE.toml",
        action="append",
        default=[],
        help="base geometry (default: the default geometry); several: compare them",
    )
    p.add_argument(
        "--param",
        metavar="NAME=LO:HI[:COUNT]",
        action="append",
        default=[],
        help="a parameter and its range (several; see docs/model.md for the names)",
    )
    p.add_argument("--objective", default="rot.gci", help="reduction to maximise")
    p.add_argument(
        "--constraint",
        metavar="NAME>=VALUE",
        action="append",
        default=[],
        help="lower bound on a reduction (several)",
    )
    p.add_argument("--optimize", action="store_true", help="differential evolution")
    p.add_argument("--seed", type=int, default=0, help="seed of --optimize (default 0)")
    p.add_argument("--generations", type=int, default=50, help="generations of --optimize")
    p.add_argument("--population", type=int, default=15, help="population per parameter")
    for name in ("x", "y", "z", "roll", "pitch", "yaw"):
        default = DEFAULT_FLAGS.get(name)
        p.add_argument(
            f"--{name}",
            metavar="START:STOP:COUNT",
            default=None,
            help=f"default {default or 0}" + ("" if default is None else "; 0 for another kind")
            if name != "z"
            else f"default {default}; required for a machine file of another kind",
        )
    p.add_argument("--out", metavar="DIR", default=DEFAULT_OUT)
    p.add_argument("--no-html", dest="html", action="store_false", help="do not write design.html")
    p.add_argument("--threads", metavar="N", type=int)
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")


def parse_param(text: str) -> tuple[str, float, float, int]:
    """``NAME=LO:HI[:COUNT]``; ValueError naming ``--param`` otherwise."""
    name, sep, rng = text.partition("=")
    parts = rng.split(":")
    try:
        if not sep or not name or len(parts) not in (2, 3):
            raise ValueError
        lo, hi = float(parts[0]), float(parts[1])
        count = int(parts[2]) if len(parts) == 3 else DEFAULT_COUNT
    except ValueError:
        raise UsageError(f"--param: expected NAME=LO:HI[:COUNT], got {short_repr(text)}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi) or count < 1:
        raise UsageError(
            f"--param {short_repr(name)[1:-1]}: need finite LO < HI and COUNT >= 1, "
            f"got {short_repr(rng)}"
        )
    return name.strip(), lo, hi, count


#: Every name --objective and --constraint take: the sweep's reductions and
#: what the machine delivers (computed when one of those is named).
_NAMES: tuple[str, ...] = REDUCTIONS + CAPABILITY_REDUCTIONS


def _reductions(sweep: DesignSweep, d: int) -> dict[str, Any]:
    names = REDUCTIONS if sweep.capability is None else _NAMES
    return {n: _json(sweep[n][d]) for n in names}


def parse_constraint(text: str) -> tuple[str, float]:
    """``NAME>=VALUE``; a usage error naming ``--constraint`` otherwise."""
    name, sep, value = text.partition(">=")
    try:
        bound = float(value)
    except ValueError:
        bound = math.nan
    if not sep or name.strip() not in _NAMES or not math.isfinite(bound):
        raise UsageError(
            f"--constraint: expected NAME>=VALUE with NAME one of {', '.join(_NAMES)}, got {text!r}"
        )
    return name.strip(), bound


def _feasible(sweep: DesignSweep, constraints: dict[str, float]) -> np.ndarray:
    ok = sweep.valid.copy()
    for name, bound in constraints.items():
        ok &= np.nan_to_num(sweep[name], nan=-np.inf) >= bound
    return ok


def param_unit(name: str) -> str:
    """The unit of design parameter ``name`` (a rate in m/s, a gap in rad,
    else a length in m)."""
    if name.endswith("_gap"):
        return "rad"
    return "m/s" if name.endswith("max_rate") else "m"


def _label(name: str) -> str:
    return f"{name} ({param_unit(name)})"


def _reduction_label(name: str) -> str:
    unit = reduction_unit(name)
    return name if unit == "1" else f"{name} ({unit})"


def objective_figure(
    sweep: DesignSweep,
    grids: list[np.ndarray],
    objective: str,
    constraints: dict[str, float],
    *,
    best: int | None,
) -> Any:
    """The objective over one swept parameter (a line) or two (a map), with
    the base design, the best feasible design and the constraints' boundary
    marked and named in the legend."""
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    params = sweep.family.params
    base = sweep.family.base_values
    shape = tuple(len(g) for g in grids)
    obj = sweep[objective].reshape(shape)
    ok = _feasible(sweep, constraints).reshape(shape)
    bounds = ", ".join(f"{n} >= {v:.4g}" for n, v in constraints.items())
    fig = Figure(figsize=(6.4, 4.6), layout="constrained")
    ax = fig.add_subplot()
    if len(grids) == 1:
        ax.plot(grids[0], obj, "-", color="0.6", label=objective)
        feasible = "feasible" + (f" ({bounds})" if bounds else "")
        ax.plot(grids[0][ok], obj[ok], "o", label=feasible)
        ax.axvline(base[0], color="k", linestyle="--", linewidth=1, label="base design")
        if best is not None:
            ax.plot(
                sweep.values[best, 0],
                sweep[objective][best],
                "*",
                color="tab:red",
                markersize=14,
                label="best feasible design",
            )
        ax.set_xlabel(_label(params[0]))
        ax.set_ylabel(_reduction_label(objective))
    else:
        x, y = np.meshgrid(grids[0], grids[1], indexing="ij")
        mesh = ax.pcolormesh(x, y, obj, shading="nearest")
        fig.colorbar(mesh, ax=ax, label=_reduction_label(objective))
        if constraints and ok.any() and not ok.all():
            ax.contour(x, y, ok.astype(float), levels=[0.5], colors="white")
        ax.plot(base[0], base[1], "X", color="k", markersize=11, markeredgecolor="white")
        if best is not None:
            ax.plot(
                *sweep.values[best, :2],
                "*",
                color="tab:red",
                markersize=15,
                markeredgecolor="white",
            )
        handles = [
            Line2D([], [], marker="X", color="k", linestyle="", label="base design"),
            Line2D(
                [],
                [],
                marker="*",
                color="tab:red",
                linestyle="",
                markersize=12,
                label="best feasible design",
            ),
        ]
        if constraints:
            handles.append(Line2D([], [], color="white", label=f"boundary of {bounds}"))
        ax.set_facecolor("0.5")
        ax.set_xlabel(_label(params[0]))
        ax.set_ylabel(_label(params[1]))
    legend_handles = handles if len(grids) == 2 else None
    leg = ax.legend(handles=legend_handles, fontsize=8, framealpha=0.8)
    if len(grids) == 2:
        leg.get_frame().set_facecolor("0.8")
    ax.set_title(f"{objective} over the designs")
    return fig


def _plot(
    path: Path,
    sweep: DesignSweep,
    grids: list[np.ndarray],
    objective: str,
    constraints: dict[str, float],
    best: int | None,
) -> None:
    objective_figure(sweep, grids, objective, constraints, best=best).savefig(path, dpi=110)


def compare_figure(base: Geometry, best: Geometry, axes: dict[str, np.ndarray]) -> Any:
    """M_R and M_T over roll × yaw of the base and the best design and their
    difference, on the base design's ranges, at the slice of the workspace
    (the base's neutral pose or the middle of z and pitch, as ``casing
    report``); poses outside a stroke limit hatched, named in the legend."""
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    iz, _, ip, _ = slice_of_axes(axes, neutral=base.neutral).neutral
    fields = ["trans.index", "rot.index", "reachable"]
    kw: dict[str, Any] = dict(axes)
    ref = manipulability_grid(base, fields=fields, **kw)
    grids = [ref, manipulability_grid(best, fields=fields, ranges=ref.ranges, **kw)]
    roll, yaw = np.rad2deg(cell_edges(axes["roll"])), np.rad2deg(cell_edges(axes["yaw"]))
    fig = Figure(figsize=(12, 7.4), layout="constrained")
    ax = fig.subplots(2, 3, squeeze=False)
    hatch = {"facecolor": "none", "edgecolor": UNREACHABLE_HATCH, "hatch": "///", "linewidth": 0}
    out = [~np.asarray(g.reachable)[iz, :, ip, :] for g in grids]
    for row, part in enumerate(("rot", "trans")):
        m = [getattr(g, part).index[iz, :, ip, :] for g in grids]
        top = (
            float(np.nanmax(np.concatenate([x.ravel() for x in m]))) if np.isfinite(m).any() else 1
        )
        for col, (data, title) in enumerate(
            ((m[0], "base"), (m[1], "best"), (m[1] - m[0], "best − base"))
        ):
            diff = col == 2
            lim = float(np.nanmax(np.abs(data))) if np.isfinite(data).any() else 1.0
            a = ax[row][col]
            a.set_facecolor(UNREACHABLE_FACE)
            mesh = a.pcolormesh(
                yaw,
                roll,
                data,
                cmap="RdBu_r" if diff else "viridis",
                vmin=-lim if diff else 0.0,
                vmax=lim if diff else top,
            )
            mask = out[0] | out[1] if diff else out[col]
            cells(a, mask, yaw, roll, **hatch)
            fig.colorbar(mesh, ax=a)
            a.set_title(f"M_{'R' if part == 'rot' else 'T'}, {title}")
            a.set_xlabel("yaw (deg)")
            a.set_ylabel("roll (deg)")
    fig.legend(
        handles=[
            Patch(
                facecolor=UNREACHABLE_FACE,
                edgecolor=UNREACHABLE_HATCH,
                hatch="///",
                label="outside a stroke limit (no index; in either design for the difference)",
            )
        ],
        loc="outside lower center",
        frameon=False,
    )
    fig.suptitle(
        f"z = {axes['z'][iz]:.4g} m, pitch = {np.rad2deg(axes['pitch'][ip]):.4g}° "
        "(the workspace's slice); indices on the base design's ranges"
    )
    return fig


def _compare(path: Path, base: Geometry, best: Geometry, axes: dict[str, np.ndarray]) -> None:
    compare_figure(base, best, axes).savefig(path, dpi=90)


def _cell(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.4g}"


def summary_table(
    designs: list[dict[str, Any]],
    names: list[str],
    params: tuple[str, ...],
    objective: str,
    constraints: dict[str, float],
    base: dict[str, Any] | None,
) -> list[str]:
    """The Markdown table of summary.md: one row per design (``names``), the
    base design's first when given, a column per parameter, feasible, the
    objective and each constrained reduction; four significant digits."""
    columns = [objective, *(n for n in constraints if n != objective)]
    head = ["design", *(_label(p) for p in params), "feasible"]
    head += [
        _reduction_label(c) + (f" ≥ {constraints[c]:.4g}" if c in constraints else "")
        for c in columns
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    rows = ([("base", base)] if base is not None else []) + list(zip(names, designs, strict=True))
    for name, rec in rows:
        cells_ = [name, *(f"{rec['values'][p]:.4g}" for p in params), str(rec["feasible"])]
        cells_ += [_cell(rec["reductions"][c]) for c in columns]
        lines.append("| " + " | ".join(cells_) + " |")
    return lines


def _check_run_options(args: argparse.Namespace) -> None:
    """The flags every design run shares: threads, objective, generations."""
    if args.threads is not None and not 1 <= args.threads <= MAX_THREADS:
        raise UsageError(f"--threads: must be 1 to {MAX_THREADS}, got {args.threads}")
    if args.objective not in _NAMES:
        raise UsageError(f"--objective: expected one of {', '.join(_NAMES)}")
    if args.generations < 1 or args.population < 1:
        raise UsageError("--generations and --population must be positive")


def _family_of(
    args: argparse.Namespace, machines: Sequence[Any], one: str
) -> tuple[list[Any], dict[str, Any], Path, Family[Any]]:
    """``--param``, ``--constraint`` and ``--out`` read and checked, and the
    family of the first machine over the parameters (``one``: what a run
    with ``--param`` takes one of, for the message)."""
    params = [parse_param(t) for t in args.param]
    constraints = dict(parse_constraint(t) for t in args.constraint)
    if len(machines) > 1 and params:
        raise UsageError(f"--geometry: give {one} with --param, several without")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    try:
        family = Family(machines[0], [p[0] for p in params])
    except ValueError as exc:
        raise UsageError(f"--param: {exc}") from None
    return params, constraints, out, family


def _optimise_or_sweep(
    args: argparse.Namespace,
    family: Family[Any],
    params: list[tuple[str, float, float, int]],
    grids: list[np.ndarray],
    constraints: dict[str, float],
    bar: ProgressBar | None,
    opts: dict[str, Any],
    sweep_opts: dict[str, Any],
) -> tuple[DesignSweep, int | None]:
    """``--optimize`` (the optimum's sweep and the designs evaluated) or the
    sweep of the ``--param`` grid (and None), for any kind of machine."""
    if args.optimize:
        if not params:
            raise UsageError("--optimize: give at least one --param")
        best = optimize_geometry(
            family,
            [(lo, hi) for _, lo, hi, _ in params],
            objective=args.objective,
            constraints=constraints,
            seed=args.seed,
            popsize=args.population,
            maxiter=args.generations,
            callback=None if bar is None else (lambda g, _: bar(g, args.generations)),
            **opts,
        )
        sweep = design_sweep(family, best.values[None, :], invalid="nan", **sweep_opts)
        return sweep, best.evaluations
    mesh = np.meshgrid(*grids, indexing="ij") if grids else []
    values = np.stack([m.ravel() for m in mesh], axis=-1) if grids else np.zeros((1, 0))
    return design_sweep(family, values, invalid="nan", progress=bar, **sweep_opts), None


def _check_page(ws: Workspace) -> None:
    """``design.html``'s two maps must fit a browser: a usage error naming the
    flags to give fewer values otherwise (before the sweep)."""
    from casing.plot.explore_data import MEASURE_FIELDS
    from casing.plot.page import PageTooLarge, check_page

    thin = "give fewer values to --z, --roll, --pitch or --yaw, or pass --no-html"
    try:
        check_page(ws.poses, len(MEASURE_FIELDS), 2, MAX_PAGE_BYTES, thin)
    except PageTooLarge as exc:
        raise UsageError(f"workspace {ws.flags()}: {exc}") from None


def _write_page(
    path: Path,
    sweep: DesignSweep,
    args: argparse.Namespace,
    constraints: dict[str, float],
    best_geo: Geometry | None,
    n_geometries: int,
) -> None:
    """``design.html`` (``casing.plot.explore_design``)."""
    from casing.plot.explore_design import design_page

    page = design_page(
        sweep,
        objective=args.objective,
        constraints=constraints,
        best_geometry=best_geo,
        labels=list(args.geometry) if n_geometries > 1 else None,
        title=f"casing design: {args.objective}",
        threads=args.threads,
    )
    page.save(path)


def _json(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def run(args: argparse.Namespace) -> int:
    """Runs ``casing design``; see the module docs for the exit status."""
    machines = [load_machine(p) for p in args.geometry]
    if any(isinstance(m, Mechanism) for m in machines):
        return run_mechanism(args, machines)
    for name in ("x", "y"):
        if getattr(args, name) is not None:
            raise UsageError(f"--{name}: the casing oscillator's task has no {name} axis")
    try:
        given = {n: getattr(args, n) for n in ("z", "roll", "pitch", "yaw")}
        ws = Workspace.parse(**{n: v for n, v in given.items() if v is not None})
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    _check_run_options(args)
    geos = [m for m in machines if isinstance(m, Geometry)] or [Geometry.default()]
    params, constraints, out, family = _family_of(args, geos, "one geometry")
    check_design(
        ws,
        params,
        optimize=args.optimize and len(geos) == 1,
        population=args.population,
        generations=args.generations,
        geometries=len(geos),
        figures=importlib.util.find_spec("matplotlib") is not None,
    )
    if args.html:
        _check_page(ws)
    axes = ws.axes()
    unit = "generations" if args.optimize and len(geos) == 1 else "poses"
    bar = None if args.quiet else ProgressBar(label="casing design", unit=unit)
    grids = [np.linspace(lo, hi, n) for _, lo, hi, n in params]
    opts: dict[str, Any] = {"threads": args.threads, **axes}
    delivered = args.objective in CAPABILITY_REDUCTIONS or any(
        n in CAPABILITY_REDUCTIONS for n in constraints
    )
    sweep_opts: dict[str, Any] = {**opts, "capability": delivered}
    evaluated = None
    try:
        if len(geos) > 1:
            sweeps = [design_sweep(Family(g, []), np.zeros((1, 0)), **sweep_opts) for g in geos]
            values = np.zeros((len(geos), 0))
            reductions = np.concatenate([s.reductions for s in sweeps])
            sweep = DesignSweep(
                family=family,
                values=values,
                reductions=reductions,
                valid=np.ones(len(geos), bool),
                errors=(None,) * len(geos),
                z=axes["z"],
                roll=axes["roll"],
                pitch=axes["pitch"],
                yaw=axes["yaw"],
                capability=(
                    np.concatenate([s.capability for s in sweeps if s.capability is not None])
                    if delivered
                    else None
                ),
            )
        else:
            sweep, evaluated = _optimise_or_sweep(
                args, family, params, grids, constraints, bar, opts, sweep_opts
            )
    finally:
        if bar is not None:
            bar.close()
    ok = _feasible(sweep, constraints)
    obj = np.where(ok, np.nan_to_num(sweep[args.objective], nan=-np.inf), -np.inf)
    base_record = None
    if len(geos) == 1 and params:  # the base design, for the table's first row
        base_sweep = design_sweep(family, family.base_values[None, :], invalid="nan", **sweep_opts)
        base_record = {
            "values": dict(zip(family.params, map(float, family.base_values), strict=True)),
            "feasible": bool(_feasible(base_sweep, constraints)[0]),
            "reductions": _reductions(base_sweep, 0),
        }
    # Written into a staging folder and moved in with summary.json last, as
    # casing report does: an error or Ctrl-C leaves --out as it was.
    with Staging(out) as stage:
        folder = stage.path
        files = []
        designs: list[dict[str, Any]] = [
            {
                "values": dict(zip(family.params, map(float, sweep.values[d]), strict=True)),
                "geometry": args.geometry[d] if len(geos) > 1 else None,
                "valid": bool(sweep.valid[d]),
                "feasible": bool(ok[d]),
                "reductions": _reductions(sweep, d),
            }
            for d in range(len(sweep.values))
        ]
        best_d = int(np.argmax(obj)) if ok.any() else None
        summary = {
            "workspace": ws.flags(),
            "params": [{"name": n, "low": lo, "high": hi, "count": c} for n, lo, hi, c in params],
            "objective": args.objective,
            "constraints": constraints,
            "mode": "compare" if len(geos) > 1 else "optimize" if args.optimize else "sweep",
            "best": None if best_d is None else designs[best_d],
            "designs": designs,
        }
        (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        files.append("summary.json")
        lines = [f"# casing design: {summary['mode']}", "", f"workspace: `{ws.flags()}`", ""]
        names = (
            [f"{d}: {Path(p).name}" for d, p in enumerate(args.geometry)]
            if len(geos) > 1
            else [str(d) for d in range(len(designs))]
        )
        lines += summary_table(
            designs, names, family.params, args.objective, constraints, base_record
        )
        (folder / "summary.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
        files.append("summary.md")
        if best_d is not None and len(geos) == 1:
            family.geometry(sweep.values[best_d]).to_file(folder / "geometry.toml")
            files.append("geometry.toml")
        if all(importlib.util.find_spec(m) for m in ("xarray", "netCDF4")):
            sweep.to_xarray().to_netcdf(folder / "design.nc")
            files.append("design.nc")
        if not args.optimize and len(geos) == 1 and 1 <= len(params) <= 2:
            if importlib.util.find_spec("matplotlib"):
                _plot(folder / "objective.png", sweep, grids, args.objective, constraints, best_d)
                files.append("objective.png")
        if best_d is not None and importlib.util.find_spec("matplotlib"):
            # the base (the first --geometry) against the best design
            best_geo = geos[best_d] if len(geos) > 1 else family.geometry(sweep.values[best_d])
            _compare(folder / "compare_maps.png", geos[0], best_geo, axes)
            files.append("compare_maps.png")
        if args.html and importlib.util.find_spec("bokeh"):
            shown = geos[best_d] if best_d is not None and len(geos) > 1 else None
            _write_page(folder / "design.html", sweep, args, constraints, shown, len(geos))
            files.append("design.html")
        stage.commit(files, marker="summary.json")
    if not args.quiet:
        best_text = (
            "none feasible"
            if best_d is None
            else (
                f"best {args.objective} {_cell(designs[best_d]['reductions'][args.objective])} at "
                f"{designs[best_d]['values'] or args.geometry[best_d]}"
            )
        )
        n = len(designs)
        counted = (
            f"optimised over {evaluated} designs ({args.generations} generations)"
            if evaluated is not None
            else f"{n} design{'' if n == 1 else 's'}"
        )
        print(f"casing design: {counted}; {best_text}; wrote {', '.join(files)} to {out}/")
    return 0 if best_d is not None else 1


#: What ``casing design`` does not write for a machine file of another kind.
MECHANISM_NOT_WRITTEN = (
    "compare_maps.png (the oscillator's maps of the base and best designs)",
    "design.html (the interactive page)",
)


def run_mechanism(args: argparse.Namespace, machines: list[Geometry | Mechanism]) -> int:
    """``casing design`` of machine files of another kind (module docs)."""
    from casing.cli.report import mechanism_axes

    if not all(isinstance(m, Mechanism) for m in machines):
        raise UsageError(
            "--geometry: give machine files of one kind, not an oscillator's with them"
        )
    mechs = [m for m in machines if isinstance(m, Mechanism)]
    kinds = {m.kind for m in mechs}
    if len(kinds) > 1:
        raise UsageError(f"--geometry: give machine files of one kind, got {sorted(kinds)}")
    _check_run_options(args)
    specs = mechanism_axes(args, mechs[0])
    params, constraints, out, family = _family_of(args, mechs, "one machine file")
    axes = {n: s.values() for n, s in specs.items()}
    flags = " ".join(f"--{n}={s.text()}" for n, s in specs.items())
    opts: dict[str, Any] = {"threads": args.threads, **axes}
    delivered = args.objective in CAPABILITY_REDUCTIONS or any(
        n in CAPABILITY_REDUCTIONS for n in constraints
    )
    sweep_opts: dict[str, Any] = {**opts, "capability": delivered}
    grids = [np.linspace(lo, hi, n) for _, lo, hi, n in params]
    bar = None if args.quiet else ProgressBar(label="casing design")
    evaluated = None
    try:
        if len(mechs) > 1:
            parts = [design_sweep(Family(m, []), np.zeros((1, 0)), **sweep_opts) for m in mechs]
            sweep = DesignSweep(
                family=family,
                values=np.zeros((len(mechs), 0)),
                reductions=np.concatenate([p.reductions for p in parts]),
                valid=np.ones(len(mechs), bool),
                errors=(None,) * len(mechs),
                z=parts[0].z,
                roll=parts[0].roll,
                pitch=parts[0].pitch,
                yaw=parts[0].yaw,
                axes=parts[0].axes,
                units=parts[0].units,
                capability=(
                    np.concatenate([p.capability for p in parts if p.capability is not None])
                    if delivered
                    else None
                ),
            )
        else:
            sweep, evaluated = _optimise_or_sweep(
                args, family, params, grids, constraints, bar, opts, sweep_opts
            )
    except MemoryError as exc:
        raise UsageError(f"the study is too large: {exc}") from None
    except ValueError as exc:
        raise UsageError(f"workspace {flags}: {exc}") from None
    finally:
        if bar is not None:
            bar.close()
    ok = _feasible(sweep, constraints)
    obj = np.where(ok, np.nan_to_num(sweep[args.objective], nan=-np.inf), -np.inf)
    best_d = int(np.argmax(obj)) if ok.any() else None
    base_record = None
    if len(mechs) == 1 and params:
        base_sweep = design_sweep(family, family.base_values[None, :], invalid="nan", **sweep_opts)
        base_record = {
            "values": dict(zip(family.params, map(float, family.base_values), strict=True)),
            "feasible": bool(_feasible(base_sweep, constraints)[0]),
            "reductions": _reductions(base_sweep, 0),
        }
    designs: list[dict[str, Any]] = [
        {
            "values": dict(zip(family.params, map(float, sweep.values[d]), strict=True)),
            "geometry": args.geometry[d] if len(mechs) > 1 else None,
            "valid": bool(sweep.valid[d]),
            "feasible": bool(ok[d]),
            "error": sweep.errors[d],
            "reductions": _reductions(sweep, d),
        }
        for d in range(len(sweep.values))
    ]
    mode = "compare" if len(mechs) > 1 else "optimize" if args.optimize else "sweep"
    summary = {
        "machine": {"kind": mechs[0].kind, "coordinates": list(mechs[0].coordinates)},
        "workspace": flags,
        "params": [{"name": n, "low": lo, "high": hi, "count": c} for n, lo, hi, c in params],
        "objective": args.objective,
        "constraints": constraints,
        "mode": mode,
        "best": None if best_d is None else designs[best_d],
        "designs": designs,
        "not_written": list(MECHANISM_NOT_WRITTEN),
    }
    with Staging(out) as stage:
        folder = stage.path
        files = ["summary.json", "summary.md"]
        (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
        names = (
            [f"{d}: {Path(p).name}" for d, p in enumerate(args.geometry)]
            if len(mechs) > 1
            else [str(d) for d in range(len(designs))]
        )
        lines = [f"# casing design: {mode} of a {mechs[0].kind} machine", ""]
        lines += [f"workspace: `{flags}`", ""]
        lines += summary_table(
            designs, names, family.params, args.objective, constraints, base_record
        )
        lines += ["", "Not written for this machine (yet): " + "; ".join(MECHANISM_NOT_WRITTEN)]
        (folder / "summary.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
        if best_d is not None and len(mechs) == 1:
            text = family.geometry(sweep.values[best_d]).to_toml()
            (folder / "machine.toml").write_text(text, encoding="utf-8")
            files.append("machine.toml")
        if all(importlib.util.find_spec(m) for m in ("xarray", "netCDF4")):
            sweep.to_xarray().to_netcdf(folder / "design.nc")
            files.append("design.nc")
        if not args.optimize and len(mechs) == 1 and 1 <= len(params) <= 2:
            if importlib.util.find_spec("matplotlib"):
                _plot(folder / "objective.png", sweep, grids, args.objective, constraints, best_d)
                files.append("objective.png")
        stage.commit(files, marker="summary.json")
    if not args.quiet:
        best_text = (
            "none feasible"
            if best_d is None
            else f"best {args.objective} {_cell(designs[best_d]['reductions'][args.objective])} "
            f"at {designs[best_d]['values'] or args.geometry[best_d]}"
        )
        n = len(designs)
        counted = (
            f"optimised over {evaluated} designs ({args.generations} generations)"
            if evaluated is not None
            else f"{n} design{'' if n == 1 else 's'}"
        )
        print(
            f"casing design: a {mechs[0].kind} machine, {counted}; {best_text}; "
            f"wrote {', '.join(files)} to {out}/"
        )
        print("  not written for this machine: " + "; ".join(MECHANISM_NOT_WRITTEN))
    return 0 if best_d is not None else 1
