"""What a command will hold, computed from its flags before anything is allocated.

Every command that can be asked for more than fits refuses it at once with
exit status 2, naming the size in GB and the flags to reduce: ``casing
report`` through ``casing.report.check_size``, ``casing design`` and
``casing dynamics`` through ``refuse_too_large`` here; all three compare
their need with ``casing.available_memory()`` in one place,
``casing._memory.check_fits``.

The estimates count what grows with the flags (designs × parameters, the
design arrays, the per-design reductions and records, the workspace axes,
the comparison grids and maps, the trajectories × steps kept) and a fixed
allowance for the figures; the libraries' own code (matplotlib, xarray,
netCDF4, scipy, loaded once) is not counted.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from casing._memory import check_fits, fewer_values, format_count
from casing.cli.usage import UsageError
from casing.design.optimize import OPTIMIZER_BYTES
from casing.design.sweep import sweep_bytes
from casing.grid import grid_bytes_per_pose
from casing.parallel_drive.motion import simulation_bytes
from casing.report.workspace import AXES, Workspace

#: Bytes ``casing design`` holds besides its sweep (``casing.design.sweep_bytes``):
#: per axis value (the axes built from the flags, and the comparison grids'
#: copies), per design (its record in summary.json, summary.md, design.nc
#: and objective.png; measured 3.3-3.6 kB), per design and parameter (the
#: mesh of the parameter grids and the records' values), per cell of the
#: comparison maps (six panels of roll × yaw; measured about 340), and for
#: the figures whatever their size.
DESIGN_BYTES: dict[str, int] = {
    "axis value": 128,
    "design": 4096,
    "parameter": 272,
    "map cell": 512,
    "figures": 32 << 20,
}

#: The fields of the comparison maps (``compare_maps.png``).
COMPARE_FIELDS: tuple[str, ...] = ("trans.index", "rot.index")


def refuse_too_large(what: str, parts: Mapping[str, int], advice: Mapping[str, str]) -> int:
    """``casing._memory.check_fits`` against the memory available, as a
    usage error (exit status 2): ``too large: WHAT needs about N GB ...``;
    returns the bytes needed."""
    try:
        return check_fits(what, parts, advice)
    except MemoryError as exc:
        raise UsageError(f"too large: {exc}") from None


def _plural(n: int, one: str, many: str = "") -> str:
    return f"{format_count(n)} {one if n == 1 else many or one + 's'}"


def check_design(
    workspace: Workspace,
    params: Sequence[tuple[str, float, float, int]],
    *,
    optimize: bool,
    population: int,
    generations: int,
    geometries: int,
    figures: bool,
) -> int:
    """Refuses (``UsageError``) a ``casing design`` study that would not fit;
    returns the bytes it needs.

    Parameters
    ----------
    workspace : Workspace
        ``--z``, ``--roll``, ``--pitch``, ``--yaw``.
    params : sequence of (name, low, high, count)
        The ``--param`` flags (the counts unused with ``optimize``).
    optimize : bool
        ``--optimize``: one generation of ``population × len(params)``
        designs (at least 5) at a time, and ``generations`` of history.
    population, generations : int
        ``--population``, ``--generations``.
    geometries : int
        The ``--geometry`` files (several: compared side by side).
    figures : bool
        Whether the figures are drawn (matplotlib is installed): the
        comparison maps evaluate two grids over the workspace.

    Returns
    -------
    int
        The bytes the study needs.
    """
    counts = {name: getattr(workspace, name).count for name in AXES}
    axis_flags = {f"--{name}": n for name, n in counts.items()}
    p = len(params)
    if geometries > 1:
        designs, what = geometries, f"the comparison of {geometries} geometries"
    elif optimize:
        designs = max(5, population * p)
        what = f"the optimisation of {_plural(designs, 'design')} per generation"
    else:
        designs = math.prod(n for *_, n in params)
        what = f"the sweep of {_plural(designs, 'design')}"
    parts = sweep_bytes(designs, p, counts)
    parts["workspace axes"] += sum(counts.values()) * DESIGN_BYTES["axis value"]
    recorded = designs if not optimize else 1
    parts["design records"] = recorded * (DESIGN_BYTES["design"] + p * DESIGN_BYTES["parameter"])
    if optimize:
        parts["population"] = designs * (
            OPTIMIZER_BYTES["member"] + p * OPTIMIZER_BYTES["parameter"]
        )
        parts["history"] = (generations + 1) * OPTIMIZER_BYTES["generation"]
    if figures:
        parts["figures"] = DESIGN_BYTES["figures"]
        parts["comparison grids"] = 2 * workspace.poses * grid_bytes_per_pose(COMPARE_FIELDS)
        cells = counts["roll"] * counts["yaw"]
        parts["comparison maps"] = cells * DESIGN_BYTES["map cell"]
    if optimize:
        smaller = (
            f"give a smaller --population ({format_count(population)} × {_plural(p, 'parameter')}"
            f" = {format_count(designs)} designs per generation)"
        )
        by_designs = {"designs": smaller, "population": smaller, "design records": smaller}
    else:
        fewer = fewer_values((f"--param {name}", n) for name, *_, n in params)
        if geometries > 1:
            fewer = "give fewer --geometry files"
        by_designs = {"designs": fewer, "design records": fewer, "per-z reductions": fewer}
    advice = {
        **by_designs,
        "history": f"give fewer --generations ({format_count(generations)})",
        "workspace axes": fewer_values(axis_flags.items()),
        "comparison grids": fewer_values(axis_flags.items()),
        "comparison maps": fewer_values(axis_flags.items()),
        "figures": "free some memory (the figures need about this whatever the flags)",
    }
    return refuse_too_large(what, parts, advice)


#: Bytes ``casing dynamics`` holds per random pose of the Table 1 check (the
#: poses and their native copy, D and its deviation from diag(eq. 18), the
#: gravity torques; measured about 320 at peak), and for the figures
#: whatever their size.
DYNAMICS_BYTES: dict[str, int] = {"check pose": 448, "figures": 32 << 20}


def check_dynamics(
    *, runs: int, samples: int, joints: int, check_poses: int, plot: bool, controllers: int
) -> int:
    """Refuses (``UsageError``) a ``casing dynamics`` run that would not fit:
    ``runs`` simulations (arms × ``--controller``) of ``samples`` steps of
    ``joints`` joints, each held while it runs (``simulation_bytes``) and its
    result kept (angles, rates, torques, errors and saturation flags), and
    ``check_poses`` random poses of the Table 1 check; returns the bytes
    needed."""
    one = 8 * samples * joints
    parts = {
        "trajectories": runs * int(4.125 * one) + 3 * one,
        "simulation": sum(simulation_bytes((samples, joints)).values()),
        "check poses": check_poses * DYNAMICS_BYTES["check pose"],
        "figures": DYNAMICS_BYTES["figures"] if plot else 0,
    }
    fewer = f"give fewer --controller ({controllers} of them)"
    advice = {
        "trajectories": fewer,
        "simulation": fewer,
        "check poses": "free some memory (the check's poses are fixed)",
        "figures": "give --no-plot",
    }
    return refuse_too_large(
        f"the study of {_plural(runs, 'trajectory', 'trajectories')} of "
        f"{format_count(samples)} steps and {_plural(check_poses, 'check pose')}",
        parts,
        advice,
    )
