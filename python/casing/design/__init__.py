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
