"""Reductions of a grid Dataset that never hold the grid in memory.

They take the Dataset of ``casing.dask.manipulability_grid`` (lazy), one
read back from Zarr, or ``ManipulabilityGrid.to_xarray()`` (in memory), and
return 0-d ``xarray.DataArray`` values, lazy for a lazy Dataset. Each block
is reduced, in the task that reads it, to a few numbers (its reachable
count and, per part, the sum and the least of its isotropies), and only
those travel: the grid's blocks are dropped as soon as they are read, so
memory does not grow with the grid. ``summary`` computes every reduction
in that one pass.

Definitions (those of ``casing report``'s summary):

- reachable fraction: reachable poses / poses;
- GCI of a part, the global conditioning index of Gosselin and Angeles: the
  mean of the isotropy ``σ3/σ1`` over the reachable poses, each pose weighted
  equally, a reachable singular pose counting as 0 (NaN when no pose is
  reachable);
- worst isotropy of a part: the least isotropy over the reachable poses,
  singular ones counting as 0 (NaN when no pose is reachable).

The GCI is a sum: its last bits depend on the order of summation, so it
equals the in-memory summary's to rounding (relative ~1e-15), not bit for
bit; the fraction and the worst isotropy are exact.

References
----------
C. Gosselin and J. Angeles, "A global performance index for the kinematic
optimization of robotic manipulators", J. Mech. Des. 113(3), 220-226, 1991.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import dask.array as da
import numpy as np
import xarray as xr
from numpy.typing import NDArray

_PARTS = ("trans", "rot")


def _need(ds: xr.Dataset, name: str) -> xr.DataArray:
    if name not in ds:
        raise ValueError(f"the Dataset has no variable {name!r}: compute the grid with that field")
    return ds[name]


def _part(part: str) -> str:
    if part not in _PARTS:
        raise ValueError(f"part must be one of {list(_PARTS)}, got {part!r}")
    return part


def _block_stats(reach: NDArray[np.bool_], *isotropies: NDArray[np.float64]) -> NDArray[np.float64]:
    """One block's reachable count, then per part the sum and the least of
    the isotropy over the reachable poses (singular ones as 0)."""
    out = [float(np.count_nonzero(reach))]
    for iso in isotropies:
        v = np.where(np.isfinite(iso), iso, 0.0)
        out += [float(v.sum(where=reach)), float(v.min(where=reach, initial=np.inf))]
    return np.array(out).reshape((1,) * reach.ndim + (len(out),))


def _stats(ds: xr.Dataset, parts: Sequence[str]) -> tuple[Any, Any, Any, int]:
    """The grid's reachable count, per-part isotropy sums and minima (dask
    arrays, or NumPy for an in-memory Dataset) and its number of poses."""
    reach = _need(ds, "reachable")
    isos = [_need(ds, f"{_part(p)}_isotropy").transpose(*reach.dims) for p in parts]
    if not any(isinstance(v.data, da.Array) for v in (reach, *isos)):
        # In memory: the grid is one block, reduced here.
        flat = _block_stats(np.asarray(reach), *(np.asarray(i) for i in isos)).ravel()
        return flat[0], flat[1::2], flat[2::2], int(reach.size)
    arrays = [da.asarray(reach.data)]
    arrays += [da.asarray(i.data).rechunk(arrays[0].chunks) for i in isos]
    width = 1 + 2 * len(parts)
    blocks = da.map_blocks(
        _block_stats,
        *arrays,
        new_axis=reach.ndim,
        chunks=(*((1,) * len(c) for c in arrays[0].chunks), (width,)),
        dtype=np.float64,
        meta=np.empty((0,) * (reach.ndim + 1)),
        name="casing-grid-summary",
    )
    axes = tuple(range(reach.ndim))
    return (
        blocks[..., 0].sum(axis=axes),
        blocks[..., 1::2].sum(axis=axes),
        blocks[..., 2::2].min(axis=axes),
        int(reach.size),
    )


def _value(x: Any) -> xr.DataArray:
    return xr.DataArray(x)


def _gci(count: Any, total: Any) -> Any:
    return np.where(count > 0, total / np.maximum(count, 1), np.nan)


def _worst(least: Any) -> Any:
    return np.where(np.isinf(least), np.nan, least)


def reachable_fraction(ds: xr.Dataset) -> xr.DataArray:
    """Reachable poses / poses (0-d; needs the field ``reachable``)."""
    count, _, _, n = _stats(ds, ())
    return _value(count / n)


def gci(ds: xr.Dataset, part: str) -> xr.DataArray:
    """Global conditioning index of ``part`` (module docs; 0-d, NaN when no
    pose is reachable; needs ``reachable`` and ``<part>_isotropy``)."""
    count, total, _, _ = _stats(ds, (part,))
    return _value(_gci(count, total[0]))


def worst_isotropy(ds: xr.Dataset, part: str) -> xr.DataArray:
    """Least isotropy of ``part`` over the reachable poses (module docs; 0-d,
    NaN when no pose is reachable)."""
    _, _, least, _ = _stats(ds, (part,))
    return _value(_worst(least[0]))


def summary(ds: xr.Dataset) -> dict[str, Any]:
    """Every reduction of both parts, in one pass over the grid:
    ``{"poses", "reachable_fraction", "trans": {"gci", "worst_isotropy"},
    "rot": {...}}`` as Python numbers (NaN where undefined)."""
    count, total, least, n = _stats(ds, _PARTS)
    c, t, m = da.compute(count, total, least)  # one pass (NumPy values pass through)
    out: dict[str, Any] = {"poses": n, "reachable_fraction": float(c) / n}
    for k, p in enumerate(_PARTS):
        out[p] = {
            "gci": float(t[k] / c) if c > 0 else float("nan"),
            "worst_isotropy": float(m[k]) if np.isfinite(m[k]) else float("nan"),
        }
    return out
