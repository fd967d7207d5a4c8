"""What the machine delivers, in ``casing report``: for a geometry with
``max_force``, ``capability.png`` holds the twisting torque held in both
senses (kN·m) and the push capability (kN) over roll × yaw at the report's
slice (``casing.report.slices``), and which actuator binds the torque; the
summary gets the smallest torque and push over the grid's feasible poses
(``casing.capability_summary``'s numbers, from the same grid).

The fields come from one native pass (``casing.capability_grid``).
Unreachable poses are hatched grey, as in the other maps.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from casing.capability import CapabilityGrid, capability_grid
from casing.geometry import Geometry
from casing.grid import ManipulabilityGrid
from casing.kinematics import Constraint
from casing.report.slices import Slices, slice_text, slice_values

#: The report file and its one-line description.
CAPABILITY_PNG = "capability.png"
CAPABILITY_FILES: dict[str, str] = {
    CAPABILITY_PNG: "torque (kN·m, both senses) and push (kN) capability over roll × yaw at the "
    "slice, and the actuator binding the torque",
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


def figure(cap: CapabilityGrid, grid: ManipulabilityGrid, slices: Slices) -> Any:
    """The three panels over roll × yaw at the slice's z and pitch."""
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.figure import Figure

    at = slice_values(grid, slices)
    iz, ip = slices.iz, slices.neutral[2]
    yaw, roll = np.degrees(cap.yaw), np.degrees(cap.roll)
    reach = cap.reachable[iz, :, ip, :]
    fig = Figure(figsize=(15.0, 4.6), layout="constrained")
    axes = fig.subplots(1, 3)
    where = slice_text(at, ("z", "pitch"))
    panels = [
        (cap.torque, 1e-3, "torque held in both senses (kN·m)"),
        (cap.push, 1e-3, "push capability (kN)"),
    ]
    for ax, (values, scale, label) in zip(axes[:2], panels, strict=False):
        assert values is not None
        v = values[iz, :, ip, :] * scale
        mesh = ax.pcolormesh(yaw, roll, np.where(np.isfinite(v), v, np.nan), shading="nearest")
        fig.colorbar(mesh, ax=ax, label=label)
        if np.any(np.isfinite(v)) and np.nanmax(v) > np.nanmin(v):
            ax.contour(yaw, roll, v, colors="k", linewidths=0.6, levels=6)
        _hatch(ax, yaw, roll, reach)
        ax.set_title(f"{label}\nat {where}")
    b = cap.torque_binding
    assert b is not None
    k = len(cap.names)
    cmap = ListedColormap(["0.85", *[f"C{i}" for i in range(k)]])
    norm = BoundaryNorm(np.arange(-1.5, k), cmap.N)
    mesh = axes[2].pcolormesh(yaw, roll, b[iz, :, ip, :], cmap=cmap, norm=norm, shading="nearest")
    bar = fig.colorbar(mesh, ax=axes[2], ticks=np.arange(-1, k))
    bar.ax.set_yticklabels(["none", *cap.names])
    _hatch(axes[2], yaw, roll, reach)
    axes[2].set_title(f"actuator binding the torque\nat {where}")
    for ax in axes:
        ax.set_xlabel("yaw (deg)")
        ax.set_ylabel("roll (deg)")
    return fig


def _hatch(ax: Any, yaw: Any, roll: Any, reach: Any) -> None:
    if not np.all(reach):
        ax.contourf(
            yaw,
            roll,
            (~reach).astype(float),
            levels=[0.5, 1.5],
            colors="none",
            hatches=["///"],
        )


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
