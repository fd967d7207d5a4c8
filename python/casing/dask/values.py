"""The capability fields of a lazy grid from their slots of a block's stack
(``casing.dask.grid``, ``casing.dask.mechanism``): every value is stored
exactly as float64 (flags as 0/1, binding indices as small integers) and
given back in the in-memory grid's dtype."""

from __future__ import annotations

import dask.array as da
import numpy as np


def capability_values(name: str, stacked: da.Array) -> da.Array:
    """A capability field from its slot of a block stack (float64, exact):
    ``feasible`` as bool, a ``_binding`` field as int8, the others as they are."""
    out: da.Array = stacked
    if name == "feasible":
        out = stacked != 0
    elif name.endswith("_binding"):
        out = stacked.astype(np.int8)
    return out
