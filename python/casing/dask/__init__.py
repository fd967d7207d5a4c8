"""Scale-out on Dask: grids bigger than memory, designs on many machines.

Needs the optional dependencies ``pip install "casing[dask]"`` (dask,
distributed, zarr, xarray); ``import casing`` alone never imports them.

- ``manipulability_grid``: the grid as a lazy, Dask-backed
  ``xarray.Dataset``, block by block over the native kernel, normalised over
  the whole grid by a reduction, every value bitwise the in-memory grid's;
  ``to_zarr`` and ``open_zarr`` write it and read it back block by block,
  for grids larger than memory. A ``Mechanism`` (any kind) takes one axis
  per task coordinate (``casing.dask.mechanism``), bitwise its in-memory
  grid too.
- ``reachable_fraction``, ``gci``, ``worst_isotropy``, ``summary``: reductions
  that never hold the grid.
- ``map_batches``: batches of any function on a ``distributed.Client``'s
  workers, gathered in order, surviving a worker that dies;
  ``geometry_study``: many designs over one set of poses with it;
  ``ClientMap``: the same as the parallel map an optimiser takes.

How threads are shared between Dask's workers and the native pool is in
docs/architecture.md ("Scale-out on Dask").
"""

from __future__ import annotations

try:
    import dask.array  # noqa: F401
    import xarray  # noqa: F401
except ImportError as exc:  # pragma: no cover - depends on the environment
    raise ImportError(
        f"casing.dask needs dask and xarray ({exc}): pip install 'casing[dask]'"
    ) from None

from casing.dask.batches import ClientMap, geometry_study, map_batches
from casing.dask.grid import BLOCK_POSES, manipulability_grid
from casing.dask.reductions import gci, reachable_fraction, summary, worst_isotropy
from casing.dask.store import open_zarr, to_zarr

__all__ = [
    "BLOCK_POSES",
    "ClientMap",
    "gci",
    "geometry_study",
    "manipulability_grid",
    "map_batches",
    "open_zarr",
    "reachable_fraction",
    "summary",
    "to_zarr",
    "worst_isotropy",
]
