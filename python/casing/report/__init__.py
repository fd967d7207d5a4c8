"""``casing report``: where in its workspace an oscillator is good, and where poor.

``write_report`` computes the manipulability grid of a geometry over a
workspace and writes into one folder (names in ``casing.report.files``):

- the four maps of the paper's Fig. 2 (M_R and M_T over roll × yaw at pitch 0
  and over pitch × yaw at roll 0, at the report's slice: the middle of each
  axis, or ``at=``; ``casing.report.slices``), PNG, and
  ``stroke_limits.png``: which actuator's stroke limit binds, with the
  margin (``casing.report.maps``; the figures are ``casing.plot``'s);
- the translational and rotational ellipsoids at the slice's pose and at the
  best and worst pose, PNG;
- ``summary.json`` and ``summary.md`` (see ``casing.report.summary``);
- ``grid.nc``, the whole grid as NetCDF (see ``casing.report.dataset``);
- ``geometry.toml``, the geometry used;
- with ``l5=``, ``l5_pitch.png`` and the summary's ``l5`` section: the
  reachable pitch range, GCI and mean M_R over l5 (``casing.report.l5``);
- ``report.html``, the whole report as one interactive, self-contained page
  (``casing.report.html``; not with ``html=False``).

The folder is written atomically (``casing.report.atomic``): every file goes
into a staging folder first, and the commit moves ``summary.json`` in last.
A folder with ``summary.json`` holds the whole report it describes; an error
or Ctrl-C before the commit leaves the folder as it was. The workspace's
size is checked before anything is allocated: a report needs about
``REPORT_BYTES_PER_POSE`` bytes per pose (and ``HTML_BYTES_PER_POSE`` more
with ``report.html``), and one that would not fit in the
memory available (``casing.available_memory``) is refused with
``MemoryError``.

Needs the optional dependencies matplotlib, xarray, netCDF4 and bokeh
(``pip install "casing[report]"``); they are imported only when a report is
written, so ``import casing`` does not need them.
"""

from __future__ import annotations

import json
import os
import signal
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from casing._display import ShortRepr
from casing._memory import available_memory, check_fits, fewer_values
from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid, NormalizeOver, grid_bytes_per_pose, manipulability_grid
from casing.kinematics import Constraint
from casing.report import capability as report_capability
from casing.report import files
from casing.report.atomic import Staging, signals_held
from casing.report.dataset import report_dataset, write_netcdf
from casing.report.ellipsoids import panels, plot_ellipsoids
from casing.report.html import check_page_size, write_report_html
from casing.report.l5 import (
    PITCH_LIMIT,
    PITCH_STEP,
    L5Study,
    l5_record,
    l5_study,
    l5_values,
    plot_l5,
)
from casing.report.maps import MapScale, plot_maps
from casing.report.markdown import to_markdown
from casing.report.slices import Slices, check_at, choose_slices, slice_values
from casing.report.summary import summarize
from casing.report.workspace import AXES, AxisSpec, Workspace, parse_axis

__all__ = [
    "HTML_BYTES_PER_POSE",
    "REPORT_BYTES_PER_POSE",
    "REQUIRES",
    "AxisSpec",
    "GridError",
    "Report",
    "Workspace",
    "check_size",
    "parse_axis",
    "write_report",
]

#: Import names of the optional dependencies a report needs.
REQUIRES: tuple[str, ...] = ("matplotlib", "xarray", "netCDF4", "bokeh")


#: Memory a report needs per grid pose (bytes): the grid with every field,
#: and about 64 for the summary's masks and the NetCDF writer (measured:
#: 200-220 bytes per pose at peak over 1-3 million poses).
REPORT_BYTES_PER_POSE: int = grid_bytes_per_pose() + 64


#: The fields of the l5 study's grid (``casing.report.l5``).
_L5_FIELDS = ("reachable", "rot.isotropy", "rot.index")

#: Memory the l5 study needs per grid pose (roll × pitch × yaw at one
#: height) and l5 value: its grid, and the isotropy with singular poses as 0.
L5_BYTES_PER_POSE: int = grid_bytes_per_pose(_L5_FIELDS) + 16

#: Memory the l5 study needs per l5 value besides its grid: the pitch range
#: is searched over ``PITCH_LIMIT / PITCH_STEP`` pitches (poses, lengths and
#: masks, about 160 bytes each).
L5_BYTES_PER_VALUE: int = 160 * int(np.ceil(PITCH_LIMIT / PITCH_STEP))

#: Memory ``report.html`` needs per pose on top (bytes): the packed codes and
#: Bokeh's gzipped, base64 and JSON copies of them while the page is built
#: (measured: 138 bytes per pose at peak for a million poses).
HTML_BYTES_PER_POSE: int = 160

#: Memory the capability fields need per pose on top, for a geometry with
#: ``max_force`` (bytes): their native pass (every measure beside them, as
#: ``manipulability_grid`` counts it, and the fields' own arrays), and with
#: ``report.html`` their packed maps (the measures' share per field, for
#: seven more fields).
CAPABILITY_BYTES_PER_POSE: int = grid_bytes_per_pose(None, "all") + 8 * 14
HTML_CAPABILITY_BYTES_PER_POSE: int = 100


def check_size(
    workspace: Workspace,
    limit: int | None,
    *,
    l5: AxisSpec | None = None,
    per_pose: int = REPORT_BYTES_PER_POSE,
) -> None:
    """Refuses a workspace whose report would need more than ``limit`` bytes
    (``casing.available_memory()`` when written; None: unknown, never
    refused): ``per_pose`` bytes per pose (with ``report.html``, add
    ``HTML_BYTES_PER_POSE``), and the l5 study over ``l5``'s values if given.

    Raises
    ------
    MemoryError
        Naming the workspace's flags, its poses, the GB needed and
        ``limit``, and the flags to give fewer values, largest first.
    """
    poses = workspace.poses
    counts = [(f"--{name}", getattr(workspace, name).count) for name in AXES]
    parts = {"report": poses * per_pose}
    advice = {"report": fewer_values(counts)}
    if l5 is not None:
        slice_poses = poses // workspace.z.count
        parts["l5 study"] = l5.count * (slice_poses * L5_BYTES_PER_POSE + L5_BYTES_PER_VALUE)
        advice["l5 study"] = fewer_values([("--l5", l5.count), *counts[1:]])
    check_fits(
        f"the workspace {workspace.flags()} has {poses:,} poses; its report", parts, advice, limit
    )


class GridError(ValueError):
    """``manipulability_grid`` refused the geometry and workspace (its message says why)."""


@dataclass(frozen=True, repr=False)
class Report(ShortRepr):
    """A written report.

    Attributes
    ----------
    out : Path
        The folder.
    files : tuple of str
        The files written, relative to ``out``.
    summary : dict
        The contents of ``summary.json``.
    grid : ManipulabilityGrid
        The grid the report is made from.
    """

    out: Path
    files: tuple[str, ...]
    summary: dict[str, Any]
    grid: ManipulabilityGrid


def write_report(
    out: str | os.PathLike[str],
    geometry: Geometry | None = None,
    workspace: Workspace | None = None,
    *,
    geometry_source: str | None = None,
    constraint: Constraint = "exact",
    normalize_over: NormalizeOver = "reachable",
    threads: int | None = None,
    progress: Callable[[int, int], object] | None = None,
    l5: AxisSpec | None = None,
    map_scale: MapScale = "grid",
    html: bool = True,
    at: Mapping[str, float] | None = None,
) -> Report:
    """Computes the grid and writes the report into the folder ``out``.

    Parameters
    ----------
    out : path
        The folder; created if missing. It is written atomically (see the
        module docs): files of an earlier report there are replaced, other
        files are left alone, and ``summary.json`` is moved in last, so a
        folder without it holds no report.
    geometry : Geometry, optional
        Default ``Geometry.default()``.
    workspace : Workspace, optional
        Default ``Workspace.default()`` (the same as ``casing.default_axes()``).
    geometry_source : str, optional
        How the summary names the geometry (default ``"default"`` for the
        default geometry, else ``"custom"``); the CLI passes the file name.
    constraint : {"exact", "paper"}
    normalize_over : {"reachable", "all"}
        See ``casing.manipulability_grid``.
    threads : int, optional
        Worker threads for the grid (default: all cores; at most
        ``casing.MAX_THREADS``).
    progress : callable(done, total), optional
        Passed to ``manipulability_grid``.
    l5 : AxisSpec, optional
        Values of l5 (m, within its stroke; the geometry must have an l5) for
        the study of ``casing.report.l5``: adds ``l5_pitch.png`` and the
        summary's ``l5`` section.
    map_scale : {"grid", "slice"}
        The colour scale of the Fig. 2 maps: the part's range over the whole
        grid (maps compare) or each map's own range (see
        ``casing.report.maps``); also the one ``report.html`` first shows.
    html : bool
        Write ``report.html`` (default True).
    at : dict of str to float, optional
        The slice every picture and the l5 study are drawn at: values (m,
        rad) of some of ``z``, ``roll``, ``pitch``, ``yaw``, each within its
        axis (the nearest grid value is taken); the others at the
        geometry's neutral pose (``Geometry.neutral``) where it lies within
        the axis, else at the middle of their axis (``casing.report.slices``).

    Returns
    -------
    Report

    Raises
    ------
    GridError
        A ``ValueError`` of ``manipulability_grid`` (e.g. a zero-length
        actuator at a grid pose, an unknown option, a bad thread count).
    ValueError
        ``l5`` for a geometry without an l5, or values outside its stroke;
        ``at`` naming an unknown axis or a value outside its axis.
    MemoryError
        The report would not fit in the memory available (checked from the
        workspace's counts before anything is allocated), or an allocation
        failed.
    casing.report.html.PageTooLarge
        ``report.html`` could be larger than a browser opens comfortably
        (checked from the workspace's counts before anything is computed; a
        ``ValueError``).
    KeyboardInterrupt
        On Ctrl-C; the folder is left as it was. Ctrl-C while ``grid.nc``
        is written is raised once the file is written (see
        ``casing.report.atomic``).
    OSError
        If the folder or a file cannot be written; the folder is left as it
        was.
    TypeError
        ``geometry`` is not a ``Geometry``, ``workspace`` not a ``Workspace``,
        ``geometry_source`` not a ``str`` or ``progress`` not callable.
    """
    t0 = time.perf_counter()
    geo = Geometry.default() if geometry is None else geometry
    ws = Workspace.default() if workspace is None else workspace
    if not isinstance(geo, Geometry):
        raise TypeError(f"geometry must be a casing.Geometry, got {type(geo).__name__}")
    if not isinstance(ws, Workspace):
        raise TypeError(f"workspace must be a Workspace, got {type(ws).__name__}")
    if geometry_source is not None and not isinstance(geometry_source, str):
        raise TypeError(f"geometry_source must be a str, got {type(geometry_source).__name__}")
    if geometry_source is None:
        geometry_source = "default" if geo == Geometry.default() else "custom"
    if l5 is not None and geo.l5 is None:
        raise ValueError("the geometry has no l5 actuator")
    per_pose = REPORT_BYTES_PER_POSE + (HTML_BYTES_PER_POSE if html else 0)
    if geo.max_force is not None:
        per_pose += CAPABILITY_BYTES_PER_POSE + (HTML_CAPABILITY_BYTES_PER_POSE if html else 0)
    check_size(ws, available_memory(), l5=l5, per_pose=per_pose)
    if html:
        check_page_size(ws, capability=geo.max_force is not None)
    l5_axis = None if l5 is None else l5_values(geo, l5.values())
    check_at(ws, at)  # a bad at= fails before the grid is computed
    folder = Path(out)

    with Staging(folder) as stage:
        axes = ws.axes()
        try:
            grid = manipulability_grid(
                geo,
                z=axes["z"],
                roll=axes["roll"],
                pitch=axes["pitch"],
                yaw=axes["yaw"],
                constraint=constraint,
                normalize_over=normalize_over,
                threads=threads,
                progress=progress,
            )
        except ValueError as exc:
            raise GridError(str(exc)) from exc
        t_grid = time.perf_counter() - t0
        slices = choose_slices(grid, at, geo.neutral)
        study = None
        if l5_axis is not None:
            axes_rad = {name: axes[name] for name in ("roll", "pitch", "yaw")}
            pose = slice_values(grid, slices)
            study = l5_study(geo, l5_axis, axes_rad, **pose, constraint=constraint, threads=threads)
        written, summary = _write_files(
            stage.path,
            grid,
            geo,
            ws,
            geometry_source,
            constraint,
            t0,
            t_grid,
            study,
            map_scale,
            slices,
            html,
        )
        stage.commit(written, marker=files.SUMMARY_JSON)
    return Report(out=folder, files=tuple(written), summary=summary, grid=grid)


def _write_files(
    folder: Path,
    grid: ManipulabilityGrid,
    geo: Geometry,
    ws: Workspace,
    geometry_source: str,
    constraint: Constraint,
    t0: float,
    t_grid: float,
    study: L5Study | None,
    map_scale: MapScale,
    slices: Slices,
    html: bool = True,
) -> tuple[list[str], dict[str, Any]]:
    """Writes every file of the report into ``folder``; returns their names
    and the summary."""
    written = plot_maps(grid, slices, folder, scale=map_scale)
    for part, name in files.ELLIPSOIDS.items():
        shown = panels(grid, part, slices.neutral)
        plot_ellipsoids(geo, part, shown, folder / name, constraint=constraint)
        written.append(name)
    geo.to_file(folder / files.GEOMETRY_TOML)
    written.append(files.GEOMETRY_TOML)
    ds = report_dataset(grid, geometry_source=geometry_source, workspace=ws)
    # A KeyboardInterrupt inside xarray's writer can leave its file lock held
    # and hang the clean-up: hold Ctrl-C until the file is written.
    with signals_held((signal.SIGINT,), only_if_raising=True):
        write_netcdf(ds, folder / files.GRID_NC)
    written.append(files.GRID_NC)
    if study is not None:
        plot_l5(study, folder / files.L5_PNG)
        written.append(files.L5_PNG)
    delivered = report_capability.compute(geo, grid, constraint, None)
    if delivered is not None:
        report_capability.plot(delivered, grid, slices, folder / report_capability.CAPABILITY_PNG)
        written.append(report_capability.CAPABILITY_PNG)
        torque_png = report_capability.TORQUE_ELLIPSOIDS_PNG
        report_capability.plot_torque_ellipsoids(
            geo, delivered, grid, slices, folder / torque_png, constraint
        )
        written.append(torque_png)
    written += [files.SUMMARY_JSON, files.SUMMARY_MD]
    if html:
        written.append(files.REPORT_HTML)

    summary = summarize(
        grid,
        geo,
        geometry_source=geometry_source,
        workspace=ws,
        slices=slices,
        files=written,
        seconds={"grid": t_grid, "total": time.perf_counter() - t0},
    )
    if study is not None:
        summary["l5"] = l5_record(study)
    if delivered is not None:
        summary["capability"] = report_capability.record(delivered)
    text = json.dumps(summary, indent=2, ensure_ascii=False, allow_nan=False)
    (folder / files.SUMMARY_JSON).write_text(text + "\n", encoding="utf-8")
    (folder / files.SUMMARY_MD).write_text(to_markdown(summary), encoding="utf-8")
    if html:
        on_page = grid if delivered is None else report_capability.attached(grid, delivered)
        write_report_html(folder / files.REPORT_HTML, on_page, summary, folder, scale=map_scale)
    return written, summary
