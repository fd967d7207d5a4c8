"""``casing report``: the command line of ``casing.report.write_report``.

Angles on the command line are degrees, z is metres; an axis is
``START:STOP:COUNT`` or a single value (``--pitch 0``). A negative value may
follow its flag directly (``--roll -10:10:41``).

With ``--geometry`` a machine file of another kind (a hexapod, a 3-RPS),
the axes are the machine's task coordinates, named so (``--x``, ``--y``,
``--z``, ``--roll``, ``--pitch``, ``--yaw``: the flags of coordinates it
lacks are refused), ``--z`` is required (such a machine has no default
workspace) and every other axis defaults to 0; the report is that of
``casing.report.machine`` (the maps, the summary, the NetCDF grid and the
machine file), and it says what it does not show for such a machine.

Exit status 0 on success; 2 on a bad flag or geometry file (the message names
the flag or the TOML key), on a workspace whose report would not fit in the
memory available (checked from the counts before anything is allocated; the
message names the flags to give fewer values) or whose ``report.html`` would
be too large for a browser (likewise; or ``--no-html``) and on ``--threads`` beyond
``casing.MAX_THREADS``; 1 if the optional dependencies are missing; 130 on
Ctrl-C (143 on SIGTERM). The first Ctrl-C ends the command at once in any
stage: the staging folder is removed and the output folder is left as it was
(see ``casing.report.atomic``); during the final moves of the files
(milliseconds) it is held until they are done, and the new report is then
whole.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import math
import os
import signal
import sys
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path
from types import FrameType
from typing import Any

from casing import MAX_THREADS
from casing.cli.geometry import GEOMETRY_HELP, TASK_COORDINATES, axis_unit, load_machine
from casing.cli.usage import UsageError
from casing.geometry import Geometry
from casing.grid import NORMALIZE_OVER
from casing.kinematics import CONSTRAINTS
from casing.mechanism import Mechanism
from casing.report import REQUIRES, GridError, write_report
from casing.report.atomic import discard_all
from casing.report.html import PageTooLarge
from casing.report.maps import MAP_SCALES
from casing.report.progress import ProgressBar
from casing.report.slices import check_at
from casing.report.workspace import DEFAULT_FLAGS, AxisSpec, Workspace, parse_axis

DEFAULT_OUT = "casing-report"

#: Values of l5 for ``--l5 stroke``.
L5_STROKE_COUNT = 31

_AXIS_HELP = {
    "x": "x of the platform origin, m (a machine file whose task has x)",
    "y": "y of the platform origin, m (likewise)",
    "z": "height of C, m",
    "roll": "roll, degrees",
    "pitch": "pitch, degrees",
    "yaw": "yaw, degrees",
}


def add_parser(sub: Any) -> None:
    """Adds ``report`` to the ``casing`` subcommands."""
    p = sub.add_parser(
        "report",
        help="manipulability report: Fig. 2 maps, ellipsoids, summary, NetCDF grid",
        description=(
            "Computes the manipulability grid of a geometry over a workspace and writes "
            "the paper's Fig. 2 maps, ellipsoid pictures, a summary (JSON and Markdown) "
            "and the whole grid (NetCDF) into a folder. Each axis is START:STOP:COUNT "
            "(COUNT evenly spaced values, both ends included) or a single value."
        ),
    )
    p.add_argument("--geometry", metavar="FILE.toml", help=GEOMETRY_HELP)
    for name, what in _AXIS_HELP.items():
        default = DEFAULT_FLAGS.get(name)
        shown = (
            f"default {default}; 0 for a machine file of another kind"
            if default is not None
            else "default 0"
        )
        if name == "z":
            shown = f"default {default}; required for a machine file of another kind"
        p.add_argument(
            f"--{name}",
            metavar="START:STOP:COUNT",
            default=None,
            help=f"{what} ({shown})",
        )
    p.add_argument(
        "--constraint", choices=CONSTRAINTS, default="exact", help="casing constraint model"
    )
    p.add_argument(
        "--normalize-over",
        choices=NORMALIZE_OVER,
        default="reachable",
        help="poses over which Π and Ω take min and max (default reachable)",
    )
    p.add_argument(
        "--l5",
        metavar="START:STOP:COUNT",
        help="also study l5 over these values (m, within its stroke; 'stroke': its whole "
        f"stroke, {L5_STROKE_COUNT} values): pitch range, GCI and mean M_R at the slice's "
        "height (--at), written to l5_pitch.png and the summary; for a machine file of "
        "another kind, the positions of its first guide (guide_pitch.png)",
    )
    p.add_argument(
        "--at",
        metavar="AXIS=VALUE,...",
        help="the slice every map, ellipsoid and the l5 study are drawn at, e.g. "
        "z=1.2,pitch=5 (z in m, angles in degrees; each within its axis, the nearest grid "
        "value is taken); default the geometry file's [neutral] pose where it lies within "
        "the axes, else the middle of each axis",
    )
    p.add_argument(
        "--map-scale",
        choices=MAP_SCALES,
        default="grid",
        help="colour scale of the Fig. 2 maps: the part's range over the whole grid "
        "(default; maps compare) or each map's own range (a slice's detail)",
    )
    p.add_argument(
        "--no-html",
        dest="html",
        action="store_false",
        help="do not write report.html, the interactive page",
    )
    p.add_argument(
        "--out", metavar="DIR", default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})"
    )
    p.add_argument(
        "--threads",
        metavar="N",
        type=int,
        help=f"worker threads, 1 to {MAX_THREADS} (default: all cores)",
    )
    p.add_argument("-q", "--quiet", action="store_true", help="no progress bar, no summary")


def _pose(rec: dict[str, Any] | None) -> str:
    # the digits of summary.md, so that the two agree
    if rec is None:
        return "n/a"
    return (
        f"{rec['index']:.4g} at z {rec['z_m']:.4g} m, roll {rec['roll_deg']:.4g}°, "
        f"pitch {rec['pitch_deg']:.4g}°, yaw {rec['yaw_deg']:.4g}°"
    )


def _deg(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.4g}°"


def parse_at(
    text: str | None, names: tuple[str, ...] = ("z", "roll", "pitch", "yaw")
) -> dict[str, float] | None:
    """``--at z=1.2,pitch=5`` (m, degrees) as the slice's values in m and
    rad; ``names`` are the axes (a machine's task coordinates)."""
    if text is None:
        return None
    out: dict[str, float] = {}
    for item in text.split(","):
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or name not in names:
            raise UsageError(
                f"--at: expected AXIS=VALUE,... with AXIS one of {', '.join(names)}, got {item!r}"
            )
        try:
            v = float(value)
        except ValueError:
            raise UsageError(f"--at: {name}={value!r} is not a number") from None
        if not math.isfinite(v):
            raise UsageError(f"--at: {name} must be finite, got {value!r}")
        if name in out:
            raise UsageError(f"--at: {name} is given twice")
        out[name] = v if axis_unit(name) == "m" else math.radians(v)
    return out


def _print_summary(s: dict[str, Any], out: Path) -> None:
    shape = " × ".join(str(n) for n in s["workspace"]["shape"])
    print(
        f"casing report: {s['poses']:,} poses ({shape}), "
        f"{100 * s['reachable_fraction']:.1f} % reachable, {s['singular_count']:,} singular; "
        f"grid {s['seconds']['grid']:.2f} s, report {s['seconds']['total']:.1f} s"
    )
    for part, label in (("trans", "M_T"), ("rot", "M_R")):
        p = s[part]
        gci = "n/a" if p["gci"] is None else f"{p['gci']:.4g}"
        print(f"  {label} best {_pose(p['best'])}; worst {_pose(p['worst'])}; GCI {gci}")
    for note in s["maps"]["notes"]:
        print(f"  note: {note}")
    if "l5" in s:
        r = s["l5"]
        mid = r["at_mid_stroke"]
        best = r["largest_pitch_range"]
        most = (
            "n/a" if best is None else f"{best['pitch_range_deg']:.4g}° at l5 {best['l5_m']:.4g} m"
        )
        verdict = "maximises" if r["mid_maximises_pitch_range"] else "does not maximise"
        print(
            f"  l5: pitch range at mid-stroke {_deg(mid['pitch_range_deg'])}, largest {most}; "
            f"mid-stroke {verdict} it"
        )
    print(f"wrote {len(s['files'])} files to {out}/ (read {out / 'summary.md'})")


#: Signals that end ``casing report`` at once, with their messages.
EXIT_SIGNALS: dict[int, str] = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated"}


@contextlib.contextmanager
def _exit_on_signals(bar: ProgressBar | None) -> Iterator[None]:
    """While the report is written, the first Ctrl-C (or SIGTERM) ends the
    process at once with status 128 + the signal's number (130, 143), after
    removing the staging folder.

    Unwinding with ``KeyboardInterrupt`` instead would not be prompt in every
    stage, and inside xarray's NetCDF writer it can hang (see
    ``casing.report.atomic``). Only the main thread can set a handler; in
    another thread, signals are left to Python.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def end(signum: int, frame: FrameType | None) -> None:
        discard_all()
        with contextlib.suppress(Exception):
            if bar is not None:
                bar.close()
            sys.stderr.write(f"casing report: {EXIT_SIGNALS[signum]}\n")
            sys.stderr.flush()
        os._exit(128 + signum)

    previous = {signum: signal.signal(signum, end) for signum in EXIT_SIGNALS}
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _l5_axis(text: str | None, geo: Geometry) -> AxisSpec | None:
    """``--l5``: None, ``stroke``, or START:STOP:COUNT (m) within l5's stroke."""
    if text is None:
        return None
    if geo.l5 is None:
        raise UsageError("--l5: the geometry has no l5 actuator (add an [l5] table)")
    return _within_stroke(text, geo.l5.stroke, "l5's stroke")


def _guide_axis(text: str | None, machine: Mechanism) -> AxisSpec | None:
    """``--l5`` for a machine file of another kind: the first guide's
    positions (``stroke``: its whole stroke, or START:STOP:COUNT in m
    within it) for the guide study; a machine without a guide refused."""
    if text is None:
        return None
    if not machine.guides:
        raise UsageError(
            f"--l5: this {machine.kind} machine has no guide, so no guide study "
            "(add a [[guide]] table)"
        )
    return _within_stroke(text, machine.guides[0].stroke, "guide 1's stroke")


def _within_stroke(text: str, stroke: Iterable[float], what: str) -> AxisSpec:
    """``--l5``'s ``stroke`` (``L5_STROKE_COUNT`` values over all of it) or
    START:STOP:COUNT (m) within ``stroke`` (``what`` names it)."""
    lo, hi = (float(v) for v in stroke)
    if text.strip() == "stroke":
        return AxisSpec(lo, hi, L5_STROKE_COUNT, "m")
    try:
        spec = parse_axis(text, "m")
    except ValueError as exc:
        raise UsageError(f"--l5: {exc}") from None
    if not (lo <= min(spec.start, spec.stop) and max(spec.start, spec.stop) <= hi):
        raise UsageError(f"--l5: values must lie within {what} [{lo:g}, {hi:g}] m")
    return spec


def run(args: argparse.Namespace) -> int:
    """Runs ``casing report``; see the module docs for the exit status."""
    needed = [m for m in REQUIRES if args.html or m != "bokeh"]  # bokeh: report.html
    missing = [m for m in needed if importlib.util.find_spec(m) is None]
    if missing:
        print(
            f"casing report: error: needs {', '.join(missing)}: pip install 'casing[report]'",
            file=sys.stderr,
        )
        return 1
    machine = load_machine(args.geometry)
    if isinstance(machine, Mechanism):
        return _run_mechanism(args, machine)
    for name in ("x", "y"):
        if getattr(args, name) is not None:
            raise UsageError(f"--{name}: the casing oscillator's task has no {name} axis")
    try:
        given = {n: getattr(args, n) for n in ("z", "roll", "pitch", "yaw")}
        ws = Workspace.parse(**{n: v for n, v in given.items() if v is not None})
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if args.threads is not None and not 1 <= args.threads <= MAX_THREADS:
        raise UsageError(
            f"--threads: must be a positive integer of at most {MAX_THREADS}, got {args.threads}"
        )
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    at = parse_at(args.at)
    try:
        check_at(ws, at)
    except ValueError as exc:
        raise UsageError(f"--at: {exc}") from None
    geo = machine
    l5 = _l5_axis(args.l5, geo)
    bar = None if args.quiet else ProgressBar(label="casing report: grid")
    try:
        with _exit_on_signals(bar):
            report = write_report(
                out,
                geo,
                ws,
                geometry_source="default" if args.geometry is None else str(args.geometry),
                constraint=args.constraint,
                normalize_over=args.normalize_over,
                threads=args.threads,
                progress=bar,
                l5=l5,
                map_scale=args.map_scale,
                html=args.html,
                at=at,
            )
    except GridError as exc:
        raise UsageError(f"workspace {ws.flags()}: {exc}") from None
    except PageTooLarge as exc:
        raise UsageError(f"workspace {ws.flags()}: {exc}") from None
    except MemoryError as exc:
        raise UsageError(
            f"workspace too large: {exc}; give fewer values to --z, --roll, --pitch "
            f"or --yaw (the workspace: {ws.flags()})"
        ) from None
    except KeyboardInterrupt:
        if bar is not None:
            bar.close()
        print("casing report: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        raise UsageError(f"--out: cannot write {out}: {exc}") from None
    if bar is not None:
        bar.close()
    if not args.quiet:
        _print_summary(report.summary, out)
    return 0


def mechanism_axes(args: argparse.Namespace, machine: Mechanism) -> dict[str, AxisSpec]:
    """The task's axes from the flags (m, degrees): ``--z`` required, the
    others 0 by default; a flag of a coordinate the task lacks refused."""
    kind = machine.kind
    for name in TASK_COORDINATES:
        if getattr(args, name) is not None and name not in machine.coordinates:
            raise UsageError(
                f"--{name}: a {kind} machine's task ({', '.join(machine.coordinates)}) has no "
                f"{name} axis"
            )
    if args.z is None and "z" in machine.coordinates:
        raise UsageError(
            f"--z: give the heights to study (START:STOP:COUNT, m): a {kind} machine has no "
            "default workspace"
        )
    out = {}
    for name in machine.coordinates:
        text = getattr(args, name) or "0"
        try:
            out[name] = parse_axis(text, axis_unit(name))
        except (ValueError, TypeError) as exc:
            raise UsageError(f"--{name}: {exc}") from None
    return out


def _run_mechanism(args: argparse.Namespace, machine: Mechanism) -> int:
    """``casing report`` of a machine file of another kind (module docs)."""
    from casing.report.machine import MechanismGridError, write_mechanism_report

    guide = _guide_axis(args.l5, machine)
    axes = mechanism_axes(args, machine)
    if args.threads is not None and not 1 <= args.threads <= MAX_THREADS:
        raise UsageError(
            f"--threads: must be a positive integer of at most {MAX_THREADS}, got {args.threads}"
        )
    at = parse_at(args.at, machine.coordinates)
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")
    text = " ".join(f"--{n}={s.text()}" for n, s in axes.items())
    try:
        with _exit_on_signals(None):
            report = write_mechanism_report(
                out,
                machine,
                axes,
                source=str(args.geometry),
                constraint=args.constraint,
                normalize_over=args.normalize_over,
                threads=args.threads,
                at=at,
                map_scale=args.map_scale,
                l5=guide,
                html=args.html,
            )
    except PageTooLarge as exc:
        raise UsageError(f"report.html: {exc}") from None
    except MechanismGridError as exc:
        raise UsageError(f"workspace {text}: {exc}") from None
    except MemoryError as exc:
        raise UsageError(f"workspace too large: {exc}") from None
    except OSError as exc:
        raise UsageError(f"--out: cannot write {out}: {exc}") from None
    except ValueError as exc:
        raise UsageError(f"--{str(exc)}") from None
    if not args.quiet:
        s = report.summary
        shape = " × ".join(str(n) for n in s["workspace"]["shape"])
        frac = s["reachable_fraction"] or 0.0
        print(
            f"casing report: a {machine.kind} machine, {s['poses']:,} poses ({shape}), "
            f"{100 * frac:.1f} % reachable, {s['singular_count']:,} singular"
        )
        for part, label in (("trans", "M_T"), ("rot", "M_R")):
            gci = s["reductions"][f"{part}.gci"]
            print(f"  {label} GCI {'n/a' if gci is None else f'{gci:.4g}'}")
        g = s.get("guide")
        if g is not None:
            mid = g["at_mid_stroke"]["pitch_range_deg"]
            print(
                f"  guide {g['guide']}: pitch range at mid-stroke "
                f"{'n/a' if mid is None else f'{mid:.4g}°'}; mid-stroke maximises it: "
                f"{g['mid_maximises_pitch_range']}"
            )
        print("  not shown for this machine: " + "; ".join(s["not_shown"]))
        print(f"wrote {len(s['files'])} files to {out}/ (read {out / 'summary.md'})")
    return 0
