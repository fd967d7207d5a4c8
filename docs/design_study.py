"""Draws docs/design_study.png, the README's design study: where should the
shared base joint E of l1 and l4 be?

    python docs/design_study.py

rot.gci of the default geometry's family (E.x, E.z) over the default
workspace, the boundary where the reachable fraction falls below the
reference design's, the reference design and the optimum of
``casing.optimize_geometry``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import casing  # noqa: E402
from casing.design import Family, design_sweep, optimize_geometry  # noqa: E402

geo = casing.Geometry.default()
family = Family(geo, ["E.x", "E.z"])
ref = casing.manipulability_grid(geo).summary()
x = np.linspace(1.3, 1.8, 26)
z = np.linspace(0.15, 0.45, 16)
X, Z = np.meshgrid(x, z, indexing="ij")
sweep = design_sweep(family, np.c_[X.ravel(), Z.ravel()])
gci = sweep["rot.gci"].reshape(X.shape)
reach = sweep["reachable_fraction"].reshape(X.shape)
floor = ref["reachable_fraction"]
best = optimize_geometry(
    family,
    [(1.3, 1.8), (0.15, 0.45)],
    objective="rot.gci",
    constraints={"reachable_fraction": floor},
    seed=0,
)
fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
mesh = ax.pcolormesh(X, Z, gci, shading="nearest", cmap="viridis")
fig.colorbar(mesh, ax=ax, label="GCI of J'_R (rot.gci)")
cs = ax.contour(X, Z, reach, levels=[floor], colors="white", linewidths=1.5)
ax.clabel(cs, fmt={floor: f"reachable = {floor:.3f}"}, fontsize=8)
ax.plot(*family.base_values, "o", color="white", label="default design")
ax.plot(*best.values, "*", color="red", markersize=12, label=f"optimum, GCI {best.objective:.3f}")
ax.set_xlabel("E.x (m)")
ax.set_ylabel("E.z at mid-stroke (m)")
ax.set_title("Where should the shared base joint of l1 and l4 be?")
ax.legend(loc="lower left", fontsize=8)
out = Path(__file__).with_name("design_study.png")
fig.savefig(out, dpi=110)
print(out, best.values, best.objective, best.reductions["reachable_fraction"])
