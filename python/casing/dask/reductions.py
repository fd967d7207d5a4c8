"""Reductions of a grid Dataset that never hold the grid in memory.

They take the Dataset of ``casing.dask.manipulability_grid`` (lazy), one
read back from Zarr, or ``ManipulabilityGrid.to_xarray()`` (in memory), and
return 0-d ``xarray.DataArray`` values: lazy for a lazy Dataset, so that
several are computed in one pass with ``dask.compute`` (see ``summary``).
Each block is reduced where it is computed and only its partial sums,
counts and minima travel.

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

from typing import Any

import dask.base
import numpy as np
import xarray as xr

_PARTS = ("trans", "rot")


def _need(ds: xr.Dataset, name: str) -> xr.DataArray:
    if name not in ds:
        raise ValueError(f"the Dataset has no variable {name!r}: compute the grid with that field")
    return ds[name]


def _part(part: str) -> str:
    if part not in _PARTS:
        raise ValueError(f"part must be one of {list(_PARTS)}, got {part!r}")
    return part


def _reachable_isotropy(ds: xr.Dataset, part: str) -> tuple[xr.DataArray, xr.DataArray]:
    reach = _need(ds, "reachable")
    iso = _need(ds, f"{_part(part)}_isotropy")
    return reach, xr.where(np.isfinite(iso), iso, 0.0)


def reachable_fraction(ds: xr.Dataset) -> xr.DataArray:
    """Reachable poses / poses (0-d; needs the field ``reachable``)."""
    reach = _need(ds, "reachable")
    return reach.sum() / reach.size


def gci(ds: xr.Dataset, part: str) -> xr.DataArray:
    """Global conditioning index of ``part`` (module docs; 0-d, NaN when no
    pose is reachable; needs ``reachable`` and ``<part>_isotropy``)."""
    reach, iso = _reachable_isotropy(ds, part)
    total = xr.where(reach, iso, 0.0).sum()
    count = reach.sum()
    out: xr.DataArray = xr.where(count > 0, total / count.where(count > 0), np.nan)
    return out


def worst_isotropy(ds: xr.Dataset, part: str) -> xr.DataArray:
    """Least isotropy of ``part`` over the reachable poses (module docs; 0-d,
    NaN when no pose is reachable)."""
    reach, iso = _reachable_isotropy(ds, part)
    least = xr.where(reach, iso, np.inf).min()
    out: xr.DataArray = xr.where(np.isinf(least), np.nan, least)
    return out


def summary(ds: xr.Dataset) -> dict[str, Any]:
    """The reductions of both parts, computed together in one pass over the
    grid: ``{"poses", "reachable_fraction", "trans": {"gci",
    "worst_isotropy"}, "rot": {...}}`` as Python numbers (NaN where
    undefined)."""
    lazy = {
        "reachable_fraction": reachable_fraction(ds),
        **{f"{p}.gci": gci(ds, p) for p in _PARTS},
        **{f"{p}.worst_isotropy": worst_isotropy(ds, p) for p in _PARTS},
    }
    (values,) = dask.base.compute(lazy)
    out: dict[str, Any] = {
        "poses": int(ds["reachable"].size),
        "reachable_fraction": float(values["reachable_fraction"]),
    }
    for p in _PARTS:
        out[p] = {k: float(values[f"{p}.{k}"]) for k in ("gci", "worst_isotropy")}
    return out
