"""What the machine delivers, in ``casing report``: for a geometry with
``max_force``, ``capability.png`` holds the twisting torque held in both
senses (kN·m) and the push capability (kN) over roll × yaw at the report's
slice (``casing.report.slices``), and which actuator binds the torque; the
summary gets the smallest torque and push over the grid's feasible poses
(``casing.capability_summary``'s numbers, from the same grid).

The fields come from one native pass (``casing.capability_grid``), drawn
by ``casing.plot.capability_map``; poses that are not feasible (or, without
the legs' joint limits and diameters, outside a stroke limit) are hatched
grey, as in the other maps. ``report.html`` offers the same fields (and
pull capability and stiffness, where the geometry has the data) among its
maps (``attached``), and its summary the smallest torque and push.

``ellipsoids_torque.png`` shows the torque ellipsoid (``casing.force_ellipsoid``)
beside the velocity ellipsoids' pictures: at the slice pose and at the
feasible poses of least and largest torque capability.

A machine file of another kind with ``max_force`` (``casing.report.machine``)
gets its capability fields in its grid's native pass (``machine_fields``),
``capability.png`` over its map axes (torque where the kind has one, push,
the binding actuator) and the capability reductions in its summary
(``machine_files``).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from casing import capability_mechanism as cm
from casing.capability import CapabilityGrid, capability_grid
from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid
from casing.kinematics import Constraint
from casing.plot import capability_map
from casing.report.slices import Slices, slice_text, slice_values

#: The report file and its one-line description.
CAPABILITY_PNG = "capability.png"
TORQUE_ELLIPSOIDS_PNG = "ellipsoids_torque.png"
CAPABILITY_FILES: dict[str, str] = {
    CAPABILITY_PNG: "torque (kN·m, both senses) and push (kN) capability over roll × yaw at the "
    "slice, and the actuator binding the torque",
    TORQUE_ELLIPSOIDS_PNG: "the torque ellipsoid (kN·m) at the slice pose and at the feasible "
    "poses of least and largest torque capability",
}


def compute(
    geo: Geometry, grid: ManipulabilityGrid, constraint: Constraint, threads: int | None
) -> CapabilityGrid | None:
    """The capability fields on the report's grid (None without ``max_force``)."""
    if geo.max_force is None:
        return None
    return capability_grid(
        geo,
        z=grid.z,
        roll=grid.roll,
        pitch=grid.pitch,
        yaw=grid.yaw,
        constraint=constraint,
        threads=threads,
    )


def attached(grid: ManipulabilityGrid, cap: CapabilityGrid) -> ManipulabilityGrid:
    """``grid`` with the capability fields of ``cap`` (those computed), as
    ``manipulability_grid(..., fields=[...])`` would hold them: the maps
    of ``capability.png`` and of ``report.html``."""
    names = ("torque", "torque_binding", "push", "pull", "trans_stiffness", "rot_stiffness")
    fields: dict[str, Any] = {n: getattr(cap, n) for n in names}
    fields["feasible"] = cap.feasible
    return replace(grid, capability={k: v for k, v in fields.items() if v is not None})


def figure(cap: CapabilityGrid, grid: ManipulabilityGrid, slices: Slices) -> Any:
    """The three panels over roll × yaw at the slice's z and pitch, drawn by
    ``casing.plot.capability_map`` (poses that are not feasible hatched,
    or those outside a stroke limit without the legs' limits)."""
    from matplotlib.figure import Figure

    at = slice_values(grid, slices)
    shown = attached(grid, cap)
    fig = Figure(figsize=(15.0, 4.6), layout="constrained")
    where = slice_text(at, ("z", "pitch"))
    panels = (
        ("torque", "torque held in both senses (kN·m)"),
        ("push", "push capability (kN)"),
        ("torque_binding", "actuator binding the torque"),
    )
    for ax, (name, label) in zip(fig.subplots(1, 3), panels, strict=True):
        capability_map(shown, name, x="yaw", y="roll", at=at, ax=ax, title=f"{label}\nat {where}")
    return fig


def plot(cap: CapabilityGrid, grid: ManipulabilityGrid, slices: Slices, path: Path) -> None:
    """Draws ``capability.png``."""
    figure(cap, grid, slices).savefig(path, dpi=100)


def record(cap: CapabilityGrid) -> dict[str, float | None]:
    """The summary's numbers: smallest torque and push over the feasible
    (or reachable) poses, N·m and N; None where no pose qualifies."""
    ok = cap.reachable if cap.feasible is None else cap.feasible
    out: dict[str, float | None] = {"feasible_fraction": float(np.mean(ok))}
    for name in ("torque", "push", "pull"):
        v = getattr(cap, name)
        inside = v[ok] if v is not None else np.array([])
        out[f"min_{name}"] = (
            float(np.min(np.where(np.isnan(inside), 0.0, inside))) if inside.size else None
        )
    return out


def machine_fields(machine: Any) -> list[str]:
    """The capability fields the report grid of a machine file of another
    kind (a ``Mechanism``) computes in its native pass: those its actuator
    data gives (none without ``max_force``; no torque for a 3-RPS)."""
    if machine.max_force is None:
        return []
    out = [
        f
        for f, need in cm.OSCILLATOR_FIELDS.items()
        if all(getattr(machine, x) is not None for x in need.split(" and "))
    ]
    if "torque" not in cm.DIRECTIONS[machine.kind]:
        out = [f for f in out if not f.startswith("torque")]
    return out


def machine_files(
    grid: Any, shown: tuple[str, str] | None, held: dict[str, float], folder: Path
) -> tuple[list[str], dict[str, float | None] | None]:
    """``capability.png`` of a machine's report grid (a ``MechanismGrid``
    with capability fields) over its map axes ``shown`` at ``held``: the
    torque (where the kind has one) and push capability and the actuator
    binding the first; and the summary's record (the capability
    reductions over the feasible poses, or the reachable ones without
    limits; None where no pose qualifies). Nothing without the fields."""
    cap = grid.capability
    if not cap:
        return [], None
    ok = np.asarray(cap.get("feasible", grid.reachable))
    record = {
        k: (None if not np.isfinite(v) else float(v)) for k, v in cm.reduce_fields(cap, ok).items()
    }
    if shown is None:
        return [], record
    from matplotlib.figure import Figure

    x, y = shown
    first = "torque" if "torque" in cap else "push"
    panels = [first, "push", f"{first}_binding"] if first == "torque" else ["push", "pull"]
    panels += [] if first == "torque" else ["push_binding"]
    fig = Figure(figsize=(5.0 * len(panels), 4.6), layout="constrained")
    for ax, name in zip(fig.subplots(1, len(panels)), panels, strict=True):
        capability_map(grid, name, x=x, y=y, at=held, ax=ax)
    fig.savefig(folder / CAPABILITY_PNG, dpi=100)
    return [CAPABILITY_PNG], record


def torque_panels(cap: CapabilityGrid, grid: ManipulabilityGrid, slices: Slices) -> list[Any]:
    """``(title, pose)`` of the torque ellipsoids' panels: the slice pose,
    and the feasible (or reachable) poses of least and largest torque
    capability (None where there is none)."""
    ok = cap.reachable if cap.feasible is None else cap.feasible
    assert cap.torque is not None
    t = np.where(ok & np.isfinite(cap.torque), cap.torque, np.nan)
    out: list[Any] = [("slice pose", grid.pose(slices.neutral))]
    for title, pick in (("least torque", np.nanargmin), ("largest torque", np.nanargmax)):
        if np.all(np.isnan(t)):
            out.append((title, None))
        else:
            index = np.unravel_index(int(pick(t)), t.shape)
            out.append((title, grid.pose(tuple(int(i) for i in index))))
    return out


def plot_torque_ellipsoids(
    geo: Geometry,
    cap: CapabilityGrid,
    grid: ManipulabilityGrid,
    slices: Slices,
    path: Path,
    constraint: Constraint,
) -> None:
    """Draws ``ellipsoids_torque.png``: the torque ellipsoid
    (``casing.force_ellipsoid``; N·m) at the slice pose and at the feasible
    poses of least and largest torque capability, on one set of limits,
    beside the velocity ellipsoids' pictures."""
    from matplotlib.figure import Figure

    from casing.capability import force_ellipsoid
    from casing.plot.ellipsoid import fitted_limits, plot_ellipsoid

    shown = torque_panels(cap, grid, slices)
    ells = [None if p is None else force_ellipsoid(geo, p, constraint=constraint) for _, p in shown]
    limits = fitted_limits([e for e in ells if e is not None])
    fig = Figure(figsize=(4.4 * len(shown), 5.0))
    fig.subplots_adjust(left=0.03, right=0.95, bottom=0.04, top=0.84, wspace=0.18)
    for k, ((title, pose), ell) in enumerate(zip(shown, ells, strict=True)):
        ax: Any = fig.add_subplot(1, len(shown), k + 1, projection="3d")
        if pose is None or ell is None:
            ax.set_title(f"{title}\nno feasible pose", fontsize=9)
            ax.set_axis_off()
            continue
        r, p, y = (float(a) for a in np.rad2deg(pose[1:]))
        head = f"{title}\nz {pose[0]:.3g} m, roll {r:.3g}°, pitch {p:.3g}°, yaw {y:.3g}°"
        if ell.singular:
            plot_ellipsoid(ell, ax, limits=limits, title=f"{head}\nsingular pose: no ellipsoid")
            continue
        semi = ", ".join(f"{s / 1e3:.4g}" for s in ell.semi_axes)
        plot_ellipsoid(ell, ax, limits=limits, title=f"{head}\nsemi-axes ({semi}) kN·m")
    fig.savefig(path, dpi=100)
