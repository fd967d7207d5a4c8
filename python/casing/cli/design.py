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
boundary), and ``compare_maps.png``: the combined indices M_R and M_T over
roll × yaw (pitch nearest 0, z nearest the neutral height) of the base and
the best design side by side, with their difference, all on the base
design's ranges (needs matplotlib); and ``design.html``, the study as one
interactive page for a browser (needs bokeh; not with ``--no-html``).

The files are written into a staging folder inside ``--out`` and moved in
with ``summary.json`` last (as ``casing report`` does): a folder with
``summary.json`` holds the whole study it describes, and an error or
Ctrl-C leaves ``--out`` as it was. A progress bar shows the sweep's pose
evaluations, or the optimiser's generations.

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
from pathlib import Path
from typing import Any

import numpy as np

from casing import MAX_THREADS
from casing._arrays import short_repr
from casing.cli.size import check_design
from casing.cli.usage import UsageError
from casing.design import DesignSweep, Family, design_sweep, optimize_geometry
from casing.geometry import NEUTRAL_POSE, Geometry
from casing.grid import REDUCTIONS, manipulability_grid
from casing.plot.maps import cell_edges
from casing.plot.page import MAX_PAGE_BYTES
from casing.report.atomic import Staging
from casing.report.progress import ProgressBar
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
    for name in ("z", "roll", "pitch", "yaw"):
        p.add_argument(f"--{name}", metavar="START:STOP:COUNT", default=DEFAULT_FLAGS[name])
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


def parse_constraint(text: str) -> tuple[str, float]:
    """``NAME>=VALUE``; a usage error naming ``--constraint`` otherwise."""
    name, sep, value = text.partition(">=")
    try:
        bound = float(value)
    except ValueError:
        bound = math.nan
    if not sep or name.strip() not in REDUCTIONS or not math.isfinite(bound):
        raise UsageError(
            f"--constraint: expected NAME>=VALUE with NAME one of {', '.join(REDUCTIONS)}, "
            f"got {text!r}"
        )
    return name.strip(), bound


def _geometries(paths: list[str]) -> list[Geometry]:
    if not paths:
        return [Geometry.default()]
    out = []
    for p in paths:
        try:
            out.append(Geometry.from_file(p))
        except (OSError, ValueError, TypeError) as exc:
            raise UsageError(f"--geometry: {exc}") from None
    return out


def _feasible(sweep: DesignSweep, constraints: dict[str, float]) -> np.ndarray:
    ok = sweep.valid.copy()
    for name, bound in constraints.items():
        ok &= np.nan_to_num(sweep[name], nan=-np.inf) >= bound
    return ok


def _plot(
    path: Path,
    sweep: DesignSweep,
    grids: list[np.ndarray],
    objective: str,
    constraints: dict[str, float],
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    params = sweep.family.params
    shape = tuple(len(g) for g in grids)
    obj = sweep[objective].reshape(shape)
    ok = _feasible(sweep, constraints).reshape(shape)
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    if len(grids) == 1:
        ax.plot(grids[0], obj, "-", color="0.6", label=objective)
        ax.plot(grids[0][ok], obj[ok], "o", label="feasible")
        ax.set_xlabel(params[0])
        ax.set_ylabel(objective)
        ax.legend()
    else:
        x, y = np.meshgrid(grids[0], grids[1], indexing="ij")
        mesh = ax.pcolormesh(x, y, obj, shading="nearest")
        fig.colorbar(mesh, ax=ax, label=objective)
        if constraints and ok.any() and not ok.all():
            ax.contour(x, y, ok.astype(float), levels=[0.5], colors="white")
        ax.set_xlabel(params[0])
        ax.set_ylabel(params[1])
    ax.set_title(
        f"{objective}"
        + (
            f" (constraint boundary: {', '.join(constraints)})"
            if constraints and len(grids) == 2
            else ""
        )
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _compare(path: Path, base: Geometry, best: Geometry, axes: dict[str, np.ndarray]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    iz = int(np.argmin(np.abs(axes["z"] - NEUTRAL_POSE[0])))
    ip = int(np.argmin(np.abs(axes["pitch"])))
    fields = ["trans.index", "rot.index"]
    kw: dict[str, Any] = dict(axes)
    ref = manipulability_grid(base, fields=fields, **kw)
    grids = [ref, manipulability_grid(best, fields=fields, ranges=ref.ranges, **kw)]
    roll, yaw = np.rad2deg(cell_edges(axes["roll"])), np.rad2deg(cell_edges(axes["yaw"]))
    fig, ax = plt.subplots(2, 3, figsize=(12, 7), layout="constrained", squeeze=False)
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
            mesh = ax[row][col].pcolormesh(
                yaw,
                roll,
                data,
                cmap="RdBu_r" if diff else "viridis",
                vmin=-lim if diff else 0.0,
                vmax=lim if diff else top,
            )
            fig.colorbar(mesh, ax=ax[row][col])
            ax[row][col].set_title(f"M_{'R' if part == 'rot' else 'T'}, {title}")
            ax[row][col].set_xlabel("yaw (deg)")
            ax[row][col].set_ylabel("roll (deg)")
    fig.suptitle(
        f"z = {axes['z'][iz]:.3g} m, pitch = {np.rad2deg(axes['pitch'][ip]):.3g}°; "
        "indices on the base design's ranges"
    )
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _check_page(ws: Workspace) -> None:
    """``design.html``'s two maps must fit a browser: a usage error naming the
    flags to give fewer values otherwise (before the sweep)."""
    from casing.plot.explore_data import GRID_FIELDS
    from casing.plot.page import PageTooLarge, check_page

    thin = "give fewer values to --z, --roll, --pitch or --yaw, or pass --no-html"
    try:
        check_page(ws.poses, len(GRID_FIELDS), 2, MAX_PAGE_BYTES, thin)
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
    try:
        ws = Workspace.parse(z=args.z, roll=args.roll, pitch=args.pitch, yaw=args.yaw)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if args.threads is not None and not 1 <= args.threads <= MAX_THREADS:
        raise UsageError(f"--threads: must be 1 to {MAX_THREADS}, got {args.threads}")
    if args.objective not in REDUCTIONS:
        raise UsageError(f"--objective: expected one of {', '.join(REDUCTIONS)}")
    if args.generations < 1 or args.population < 1:
        raise UsageError("--generations and --population must be positive")
    params = [parse_param(t) for t in args.param]
    constraints = dict(parse_constraint(t) for t in args.constraint)
    geos = _geometries(args.geometry)
    if len(geos) > 1 and params:
        raise UsageError("--geometry: give one geometry with --param, several without")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    try:
        family = Family(geos[0], [p[0] for p in params])
    except ValueError as exc:
        raise UsageError(f"--param: {exc}") from None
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
    bar = None if args.quiet else ProgressBar(label="casing design")
    grids = [np.linspace(lo, hi, n) for _, lo, hi, n in params]
    opts: dict[str, Any] = {"threads": args.threads, **axes}
    try:
        if len(geos) > 1:
            sweeps = [design_sweep(Family(g, []), np.zeros((1, 0)), **opts) for g in geos]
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
            )
        elif args.optimize:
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
            sweep = design_sweep(family, best.values[None, :], invalid="nan", **opts)
        else:
            mesh = np.meshgrid(*grids, indexing="ij") if grids else []
            values = np.stack([m.ravel() for m in mesh], axis=-1) if grids else np.zeros((1, 0))
            sweep = design_sweep(family, values, invalid="nan", progress=bar, **opts)
    finally:
        if bar is not None:
            bar.close()
    ok = _feasible(sweep, constraints)
    obj = np.where(ok, np.nan_to_num(sweep[args.objective], nan=-np.inf), -np.inf)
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
                "reductions": {n: _json(sweep.reductions[d, k]) for k, n in enumerate(REDUCTIONS)},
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
        header = " | ".join(family.params)
        lines += [f"| design | {header} | feasible | {args.objective} |"]
        lines += ["|---" * (len(family.params) + 3) + "|"]
        for d, rec in enumerate(designs):
            v = " | ".join(f"{x:.6g}" for x in rec["values"].values())
            r = rec["reductions"][args.objective]
            lines.append(f"| {d} | {v}{' | ' if v else ''}{rec['feasible']} | {r} |")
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
                _plot(folder / "objective.png", sweep, grids, args.objective, constraints)
                files.append("objective.png")
        if best_d is not None and len(geos) == 1 and importlib.util.find_spec("matplotlib"):
            best_geo = family.geometry(sweep.values[best_d])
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
                f"best {args.objective} {designs[best_d]['reductions'][args.objective]} at "
                f"{designs[best_d]['values'] or args.geometry[best_d]}"
            )
        )
        print(
            f"casing design: {len(designs)} designs; {best_text}; wrote {', '.join(files)} "
            f"to {out}/"
        )
    return 0 if best_d is not None else 1
