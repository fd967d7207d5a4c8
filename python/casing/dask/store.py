"""Grids on disk in Zarr, written block by block (larger than memory).

``to_zarr`` writes each block as it is computed, so a grid of any size
needs the memory of a few blocks; ``open_zarr`` reads it back lazily, and
the reductions of ``casing.dask`` run on what it returns. Label coordinates
(``actuator``, ``bound``) are stored as variable-length strings, and the
store's metadata is not consolidated (Zarr format 3 has no consolidated
metadata yet).
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import xarray as xr


def to_zarr(ds: xr.Dataset, store: str | os.PathLike[str], **kwargs: Any) -> Any:
    """Writes ``ds`` (lazy or in memory) to the Zarr store ``store``.

    Parameters
    ----------
    ds : xarray.Dataset
        A grid of ``casing.dask.manipulability_grid`` or ``to_xarray()``.
    store : str or path
        A directory (created; an existing one needs ``mode="w"``).
    **kwargs
        Passed to ``xarray.Dataset.to_zarr`` (``mode``, ``compute``, ...).

    Returns
    -------
    What ``Dataset.to_zarr`` returns (a delayed write with ``compute=False``).
    """
    labels = {name: c.astype(object) for name, c in ds.coords.items() if c.dtype.kind == "U"}
    kwargs.setdefault("consolidated", False)
    return ds.assign_coords(labels).to_zarr(os.fspath(store), **kwargs)


def open_zarr(store: str | os.PathLike[str], **kwargs: Any) -> xr.Dataset:
    """The grid in ``store``, lazily (dask arrays, the store's chunks); label
    coordinates back as fixed-width strings."""
    kwargs.setdefault("consolidated", False)
    ds: xr.Dataset = xr.open_zarr(os.fspath(store), **kwargs)
    labels = {name: c.astype(str) for name, c in ds.coords.items() if c.dtype == np.dtype(object)}
    return ds.assign_coords(labels)
