"""Figures of the casing oscillator, as a library.

Each function takes a grid (or its Dataset) or an ellipsoid, draws on a
matplotlib ``Axes`` you pass or on a new figure, and returns what it drew
(the figure, the axes and the artists), so a notebook or a script can
combine, restyle and save them; ``casing report`` is built from them.

- :func:`grid_map`: a field over any two of the grid's axes at chosen
  values of the others (the paper's Fig. 2 maps), with a whole-grid or
  per-slice colour scale and optional contours;
- :func:`stroke_map`: which actuator's stroke limit binds, with the margin;
- :func:`capability_map`: what the machine delivers (torque and push
  capability in kN·m and kN, stiffness, the binding actuator or limit)
  over two axes of a grid computed with capability ``fields=``;
- :func:`plot_ellipsoid` (also ``Ellipsoid.plot``): an ellipsoid on 3-D
  axes fitted to it;
- :func:`explore`: the interactive page of a grid (or of a design sweep)
  for a browser or Jupyter, one self-contained HTML file
  (``casing.plot.explorer``; bokeh).

matplotlib (``pip install "casing[report]"``) is imported only when a
figure is drawn, and bokeh only when a page is built: ``import casing``
and ``import casing.plot`` need neither. Figures made here use no pyplot,
so the caller's backend is left alone.
"""

from __future__ import annotations

from casing.plot.capability import capability_map
from casing.plot.ellipsoid import EllipsoidPlot, fitted_limits, plot_ellipsoid
from casing.plot.explorer import Explorer, PageTooLarge, explore
from casing.plot.maps import MapPlot, grid_map
from casing.plot.stroke import stroke_map

__all__ = [
    "EllipsoidPlot",
    "Explorer",
    "MapPlot",
    "PageTooLarge",
    "capability_map",
    "explore",
    "fitted_limits",
    "grid_map",
    "plot_ellipsoid",
    "stroke_map",
]
