"""The page fields of a :class:`~casing.mechanism.MechanismGrid` (a
hexapod's, a 3-RPS's, any machine file's), for ``casing.plot.explore_data``:
the parts' fields as the oscillator's grid names them, and the stroke
margin and binding leg from its lengths and its machine's strokes
(``casing.plot.maps.grid_data``, as the PNG stroke map draws them).
There is no best l5 in such a grid.

Nothing here imports bokeh.
"""

from __future__ import annotations

from typing import Any

from numpy.typing import NDArray

from casing.mechanism import MechanismGrid
from casing.plot.maps import grid_data


def mechanism_field(grid: MechanismGrid, key: str) -> NDArray[Any] | None:
    """The grid's array of the page field ``key`` (None if it has none)."""
    if key in ("stroke_margin", "stroke_binding"):
        if grid.machine is None:
            return None
        values: NDArray[Any] = grid_data(grid, key).values[key]
        return values
    part, _, name = key.partition(".")
    if part not in ("trans", "rot"):
        return None
    pg = getattr(grid, part)
    if name == "sigma3":
        sv: NDArray[Any] = pg.singular_values[..., 2]
        return sv
    found: NDArray[Any] | None = getattr(pg, name, None)
    return found
