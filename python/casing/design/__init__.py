"""Design studies (docs/model.md, "Design studies"): the geometry becomes a
dimension.

- :class:`Family`: a base geometry and named scalar parameters
  (``E.x``, ``b2.y``, ``l3.stroke.max``, ``l5.max_rate``, …; see
  :mod:`casing.design.family` for the naming scheme);
- :func:`design_sweep`: a ``(D, n_params)`` batch of designs over a
  workspace grid, reduced natively and streamed (reachable fraction, and per
  part the GCI, worst isotropy, smallest σ3, mean volume and, with fixed
  ``ranges``, the comparable mean index);
- :func:`optimize_geometry`: the best design by differential evolution
  (scipy), one native batch per generation.

``ManipulabilityGrid.summary()`` gives the same reductions for one grid.

A family's base may be a ``casing.Mechanism`` of any kind (a hexapod, a
3-RPS): its parameters are named per leg and guide (``B3.x``, ``b5.z``,
``l2.stroke.max``) with each machine's linked ones (a radial hexapod's
radii and gaps; :mod:`casing.design.machine`), and its sweeps and the
optimiser take the grid's axes by the task's names
(:mod:`casing.design.machine_sweep`).
"""

from __future__ import annotations

from casing.design.family import Family, parameter_names
from casing.design.optimize import Optimum, optimize_geometry
from casing.design.sweep import DesignSweep, design_sweep, design_values

__all__ = [
    "DesignSweep",
    "Family",
    "Optimum",
    "design_sweep",
    "design_values",
    "optimize_geometry",
    "parameter_names",
]
