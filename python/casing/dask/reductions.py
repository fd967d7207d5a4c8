"""Reductions of a grid Dataset that never hold the grid in memory.

They take the Dataset of ``casing.dask.manipulability_grid`` (lazy), one
read back from Zarr, or ``ManipulabilityGrid.to_xarray()`` (in memory), and
return 0-d ``xarray.DataArray`` values, lazy for a lazy Dataset. Each block
is reduced, in the task that reads it, to a few numbers (its reachable
count and, per part, the sum and the least of its isotropies), and only
those travel: the grid's blocks are dropped as soon as they are read, so
memory does not grow with the grid. ``summary`` computes every reduction
of ``ManipulabilityGrid.summary`` in one pass, bit for bit the same: each
task reduces whole z slices in the native reduction's blocks and order.

Definitions (those of ``casing report``'s summary):

- reachable fraction: reachable poses / poses;
- GCI of a part, the global conditioning index of Gosselin and Angeles: the
  mean of the isotropy ``σ3/σ1`` over the reachable poses, each pose weighted
  equally, a reachable singular pose counting as 0 (NaN when no pose is
  reachable);
- worst isotropy of a part: the least isotropy over the reachable poses,
  singular ones counting as 0 (NaN when no pose is reachable).

The GCI is a sum: its last bits depend on the order of summation, so the
lazy ``gci`` (blocks of the grid's chunks) equals the in-memory summary's to
rounding (relative ~1e-15), not bit for bit; ``summary`` sums in the native
order and is bitwise equal; the fraction and the worst isotropy are exact.

References
----------
C. Gosselin and J. Angeles, "A global performance index for the kinematic
optimization of robotic manipulators", J. Mech. Des. 113(3), 220-226, 1991.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import dask.array as da
import numpy as np
import xarray as xr
from numpy.typing import NDArray

from casing.capability_mechanism import REDUCTIONS as REDUCTIONS_DELIVERED
from casing.grid import REDUCTIONS, GridSummary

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
        token="casing-grid-summary",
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


#: Poses per block of the native grid reduction (``ManipulabilityGrid.summary``):
#: blocks of at most this many poses of one z value, summed in pose order
#: and merged in grid order. ``summary`` reduces in the same blocks and the
#: same order, so that its sums are the same bits (the tests check it on
#: z slices of more than one block).
SUMMARY_BLOCK = 4096

#: Per block: poses, reachable, reachable singular; then per part the
#: count, sum and least of the isotropy, of σ3 and of the volume (least
#: unused), and the count and sum of the finite index.
_WIDTH = 3 + 2 * 11


def _segment_sums(values: NDArray[np.float64], mask: NDArray[np.bool_]) -> Any:
    """Per row (one block), the count, the sum in pose order (as the native
    tally pushes them: +0.0 where not pushed leaves a sum unchanged) and
    the least of ``values`` where ``mask``."""
    pushed = np.where(mask, values, 0.0)
    sums = np.cumsum(pushed, axis=1)[:, -1] if pushed.shape[1] else np.zeros(len(pushed))
    # fmin, as Rust's f64::min: a NaN is passed over, not propagated
    least = np.fmin.reduce(np.where(mask, values, np.inf), axis=1, initial=np.inf)
    return mask.sum(axis=1), sums, least


def _summary_blocks(
    reach: NDArray[np.bool_], sing: NDArray[np.bool_], *parts: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The tallies of every native block of whole z slices: ``reach``,
    ``sing`` of shape ``(nz, ...)``; per part ``sigma3``, ``volume``,
    ``isotropy``, ``index`` (NaN where not computed) of the same shape.
    Returns ``(nz * blocks_per_slice, _WIDTH)`` in grid order."""
    nz = reach.shape[0]
    per = int(np.prod(reach.shape[1:], dtype=np.int64))
    nb = -(-per // SUMMARY_BLOCK) if per else 0
    pad = nb * SUMMARY_BLOCK - per

    def blocks(a: NDArray[Any], fill: Any) -> NDArray[Any]:
        flat = np.asarray(a).reshape(nz, per)
        flat = np.pad(flat, ((0, 0), (0, pad)), constant_values=fill)
        return flat.reshape(nz * nb, SUMMARY_BLOCK)

    r = blocks(reach, False)
    sg = blocks(sing, False)
    ok = r & ~sg
    cols = [
        np.concatenate([np.full(nb - 1, SUMMARY_BLOCK), [per - SUMMARY_BLOCK * (nb - 1)]] * nz)
        if nb
        else np.zeros(0),
        r.sum(axis=1),
        (r & sg).sum(axis=1),
    ]
    for k in range(0, len(parts), 4):
        s3, vol, iso, idx = (blocks(a, np.nan) for a in parts[k : k + 4])
        n, total, least = _segment_sums(np.where(sg, 0.0, iso), r)
        cols += [n, total, least]
        n, total, least = _segment_sums(s3, ok)
        cols += [n, total, least]
        n, total, least = _segment_sums(vol, ok)
        cols += [n, total, least]
        n, total, _ = _segment_sums(idx, ok & np.isfinite(idx))
        cols += [n, total]
    return np.stack([np.asarray(c, dtype=np.float64) for c in cols], axis=-1)


def _merge(blocks: NDArray[np.float64], per_slice: int) -> GridSummary:
    """The blocks' tallies merged as the native reduction merges them: the
    blocks of each z slice in order into that slice's tally, then the
    slices in order into the grid's (``per_slice`` blocks per slice)."""
    nz = len(blocks) // per_slice if per_slice else 0

    def sequential(values: NDArray[np.float64], axis: int = 0) -> NDArray[np.float64]:
        # from 0.0, each value added in turn: np.cumsum adds in order
        start = np.zeros(values.shape[:axis] + (1,) + values.shape[axis + 1 :])
        out: NDArray[np.float64] = np.cumsum(np.concatenate([start, values], axis=axis), axis=axis)
        last: NDArray[np.float64] = np.take(out, -1, axis=axis)
        return last

    def total(column: int) -> float:
        if nz == 0:
            return 0.0
        slices = sequential(blocks[:, column].reshape(nz, per_slice), axis=1)
        return float(sequential(slices))

    def count(column: int) -> int:
        return int(blocks[:, column].sum())

    def least(column: int) -> float:
        return float(np.fmin.reduce(blocks[:, column], initial=np.inf))

    poses, reach, sing = count(0), count(1), count(2)
    values: dict[str, float] = {"reachable_fraction": reach / poses if poses else float("nan")}
    for p, part in enumerate(_PARTS):
        c = 3 + 11 * p
        n_iso, n_s3, n_vol, n_idx = count(c), count(c + 3), count(c + 6), count(c + 9)

        def mean(column: int, n: int) -> float:
            return total(column) / n if n else float("nan")

        values[f"{part}.gci"] = mean(c + 1, n_iso)
        values[f"{part}.worst_isotropy"] = least(c + 2) if n_iso else float("nan")
        values[f"{part}.min_sigma3"] = least(c + 5) if n_s3 else float("nan")
        values[f"{part}.mean_volume"] = mean(c + 7, n_vol)
        values[f"{part}.mean_index"] = mean(c + 10, n_idx)
    return GridSummary(
        reductions={name: values[name] for name in REDUCTIONS},
        poses=poses,
        reachable_count=reach,
        reachable_singular_count=sing,
    )


def summary(ds: xr.Dataset) -> GridSummary:
    """Every reduction of ``ManipulabilityGrid.summary``, bit for bit, in one
    pass over the grid: the same keys (``summary["rot.gci"]``, ...), the
    same counts, the same bits.

    Each task reduces whole z slices (the variables are rechunked to whole
    slices along roll, pitch, yaw and l5, so a task holds one z slice's
    fields) in the native reduction's blocks of ``SUMMARY_BLOCK`` poses,
    summed in pose order; the blocks' tallies are merged in grid order, as
    the native reduction merges them. Needs ``reachable``, ``singular`` and,
    per part, ``singular_values``, ``volume`` and ``isotropy`` (``index``
    for ``mean_index``, NaN without).

    A grid with capability fields (``fields=[..., "torque", ...]``) adds
    their reductions, as ``ManipulabilityGrid.summary`` does
    (``feasible_fraction``, ``min_torque``, ``min_push``, ``min_pull``,
    ``trans.min_stiffness``, ``rot.min_stiffness``, each where its field is
    in the Dataset), over the feasible poses (the reachable ones without
    ``feasible``): counts and minima, bitwise the in-memory values.

    A Mechanism's grid (``casing.dask.manipulability_grid`` of a Mechanism,
    or ``MechanismGrid.to_xarray()``) is reduced alike, in slices of its
    first task coordinate: the lazy and the in-memory Dataset give the
    same bits.
    """
    reach = _need(ds, "reachable")
    dims = reach.dims
    arrays = [reach, _need(ds, "singular").transpose(*dims)]
    for part in _PARTS:
        sv = _need(ds, f"{part}_singular_values")
        # σ3: the singular values' own dim ("sigma"; a Mechanism grid's "k")
        (sigma,) = [d for d in sv.dims if d not in dims]
        arrays.append(sv.isel({sigma: 2}).transpose(*dims))
        arrays += [_need(ds, f"{part}_{f}").transpose(*dims) for f in ("volume", "isotropy")]
        index = ds[f"{part}_index"].transpose(*dims) if f"{part}_index" in ds else None
        arrays.append(xr.full_like(arrays[-1], np.nan) if index is None else index)
    if not any(isinstance(a.data, da.Array) for a in arrays):
        per = int(np.prod(reach.shape[1:], dtype=np.int64))
        nb = -(-per // SUMMARY_BLOCK) if per else 0
        found = _merge(_summary_blocks(*(np.asarray(a.values) for a in arrays)), nb)
        return _with_capability(found, ds, reach)
    z_chunks = None
    for a in arrays:
        if isinstance(a.data, da.Array):
            z_chunks = a.data.chunks[0]
            break
    whole = [(z_chunks, *((n,) for n in a.shape[1:])) for a in arrays]
    lazy = [da.asarray(a.data).rechunk(c) for a, c in zip(arrays, whole, strict=True)]
    per = int(np.prod(reach.shape[1:], dtype=np.int64))
    nb = -(-per // SUMMARY_BLOCK) if per else 0
    assert z_chunks is not None
    out = da.map_blocks(
        _summary_blocks,
        *lazy,
        drop_axis=list(range(1, reach.ndim)),
        new_axis=1,
        chunks=(tuple(c * nb for c in z_chunks), (_WIDTH,)),
        dtype=np.float64,
        meta=np.empty((0, 0)),
        token="casing-grid-summary-blocks",
    )
    return _with_capability(_merge(np.asarray(out.compute()), nb), ds, reach)


def _with_capability(found: GridSummary, ds: xr.Dataset, reach: xr.DataArray) -> GridSummary:
    """``found`` with the reductions of the Dataset's capability fields (as
    ``ManipulabilityGrid.summary``: over the feasible poses, or the
    reachable ones without ``feasible``; the smallest value of each field
    there, a NaN counting 0; ``feasible_fraction`` with ``feasible``).
    Each is a count or a minimum, exact whatever the blocks."""
    present = [
        (name, field)
        for name, field, _ in REDUCTIONS_DELIVERED
        if (field is None and "feasible" in ds) or (field is not None and field in ds)
    ]
    if not present:
        return found
    dims = reach.dims
    ok = (ds["feasible"] if "feasible" in ds else reach).transpose(*dims).data
    lazy: dict[str, Any] = {"count": da.count_nonzero(ok) if isinstance(ok, da.Array) else None}
    if lazy["count"] is None:
        lazy["count"] = np.count_nonzero(ok)
    for name, field in present:
        if field is None:
            continue
        v = ds[field].transpose(*dims).data
        lib: Any = da if isinstance(v, da.Array) or isinstance(ok, da.Array) else np
        lazy[name] = lib.where(ok, lib.where(lib.isnan(v), 0.0, v), np.inf).min()
    values = dict(zip(lazy, da.compute(*lazy.values()), strict=True))
    count, poses = int(values["count"]), int(reach.size)
    extra: dict[str, float] = {}
    for name, field in present:
        if field is None:
            extra[name] = count / poses if poses else float("nan")
        else:
            extra[name] = float(values[name]) if count else float("nan")
    return replace(found, reductions={**found.reductions, **extra})
