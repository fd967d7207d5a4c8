"""A Mechanism's grid as lazy Dask arrays, normalised over the whole grid.

The same scheme as the oscillator's lazy grid (casing.dask.grid): the
grid over one axis per task coordinate is cut into blocks of whole
sub-grids, each one ``casing.mechanism.manipulability_grid`` call on
slices of the axes, so every raw field (lengths, flags, singular values,
volumes, isotropies) is bitwise the in-memory grid's; the normalised
fields ``Π``, ``Ω`` and ``M = Π·Ω`` are a two-pass reduction (each block's
exact min and max over the normalisation set, reduced over the grid, then
each block evaluated again and normalised with the native formula), also
bitwise the in-memory grid's. The Dataset is ``MechanismGrid.to_xarray()``'s:
the task coordinates as dims (in the task's order, with their units),
``k`` the singular values' and ``leg`` the lengths' trailing dims.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import dask.array as da
import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from casing.dask.blocks import PARTS, STATS, normalised, stats_block
from casing.dask.chunks import chunk_sizes, split
from casing.dask.values import capability_values
from casing.grid import manipulability_grid as with_fields
from casing.grid import mechanism_fields
from casing.mechanism import Mechanism, MechanismGrid
from casing.mechanism import manipulability_grid as in_memory
from casing.mechanism.compute import check_mechanism, grid_axes

#: Poses per block when ``chunks`` is not given (as the oscillator's).
BLOCK_POSES = 1 << 20

#: The raw fields of a block, in the order of its stack.
_RAW = ("singular_values", "volume", "isotropy")
_FLAGS = ("reachable", "singular", "solved")
_NORMALISED = ("volume_norm", "isotropy_norm", "index")


@dataclass(frozen=True)
class MechanismStudy:
    """What every block needs: the machine, its axes and the options."""

    machine: Mechanism
    axes: tuple[NDArray[np.float64], ...]
    options: Mapping[str, Any]
    #: The capability fields asked for (``CAPABILITY_FIELDS``), in order.
    capability: tuple[str, ...] = ()

    def block(self, location: Sequence[tuple[int, int]]) -> MechanismGrid:
        """The grid of one block: the axes sliced at ``location``."""
        sub: dict[str, Any] = {
            name: a[lo:hi]
            for name, a, (lo, hi) in zip(self.machine.coordinates, self.axes, location, strict=True)
        }
        if self.capability:
            return with_fields(self.machine, fields=list(self.capability), **self.options, **sub)
        return in_memory(self.machine, **self.options, **sub)


def _slots(n: int, capability: Sequence[str] = ()) -> dict[str, tuple[int, int]]:
    """Each raw field's slots in a block's stack (``n`` legs; the
    capability fields last, one slot each)."""
    out: dict[str, tuple[int, int]] = {"lengths": (0, n)}
    k = n
    for part in PARTS:
        for f in _RAW:
            w = 3 if f == "singular_values" else 1
            out[f"{part}.{f}"] = (k, k + w)
            k += w
    for f in (*_FLAGS, *capability):
        out[f] = (k, k + 1)
        k += 1
    return out


def raw_block(study: MechanismStudy, block_info: Any = None) -> NDArray[np.float64]:
    """The raw fields of the block at ``block_info``'s location, stacked
    along a trailing axis of slots (flags as 0/1, exactly)."""
    ndim = len(study.axes)
    g = study.block(block_info[None]["array-location"][:ndim])
    shape = g.shape
    pieces: list[NDArray[Any]] = [g.lengths]
    for part in PARTS:
        pg = getattr(g, part)
        pieces += [getattr(pg, f) for f in _RAW]
    pieces += [getattr(g, f) for f in _FLAGS]
    pieces += [(g.capability or {})[f] for f in study.capability]
    flat = [np.asarray(p).reshape(*shape, -1) for p in pieces]
    return np.concatenate([p.astype(np.float64) for p in flat], axis=-1)


def norm_block(
    study: MechanismStudy, ranges: NDArray[np.float64], block_info: Any = None
) -> NDArray[np.float64]:
    """Per part ``volume_norm``, ``isotropy_norm`` and ``index`` of the block
    at ``block_info``'s location, with the grid's ``ranges`` (the layout of
    ``casing.dask.blocks.stats_block``, reduced)."""
    ndim = len(study.axes)
    g = study.block(block_info[None]["array-location"][:ndim])
    over_reachable = study.options["normalize_over"] == "reachable"
    include = np.asarray(g.reachable) if over_reachable else None
    out: list[NDArray[np.float64]] = []
    for p, part in enumerate(PARTS):
        pg = getattr(g, part)
        pi = normalised(pg.volume, include, ranges[4 * p], ranges[4 * p + 1])
        omega = normalised(pg.isotropy, include, ranges[4 * p + 2], ranges[4 * p + 3])
        out += [pi, omega, pi * omega]
    return np.stack(out, axis=-1)


def manipulability_grid(
    machine: Mechanism,
    *,
    constraint: str = "exact",
    normalize_over: str = "reachable",
    inputs: str = "legs",
    fields: Sequence[str] | None = None,
    chunks: Mapping[str, int] | None = None,
    threads: int | None = None,
    **axes: ArrayLike,
) -> xr.Dataset:
    """``casing.manipulability_grid`` of a Mechanism as a lazy, Dask-backed
    ``xarray.Dataset`` (module docs); ``casing.dask.manipulability_grid``
    calls it for a Mechanism.

    Parameters
    ----------
    machine : Mechanism
    **axes : array_like
        One axis per task coordinate, named as ``machine.coordinates``
        (a scalar is an axis of one value).
    constraint, normalize_over, inputs
        As in ``casing.mechanism.manipulability_grid``.
    fields : sequence of str, optional
        As in ``casing.manipulability_grid(machine, fields=...)``: the
        capability fields named (``casing.CAPABILITY_FIELDS``) are added,
        bitwise the in-memory grid's (the measures are always there).
    chunks : mapping of str to int, optional
        Block size (grid points) along each task axis; an axis left out is
        whole. Default: the trailing axes whole and the leading ones split
        so that a block has at most ``BLOCK_POSES`` poses. Results do not
        depend on it.
    threads : int, optional
        Native worker threads per block (docs/architecture.md). Results do
        not depend on it.

    Returns
    -------
    xarray.Dataset
        The variables, coordinates and attributes of
        ``MechanismGrid.to_xarray()``, every array a dask array;
        ``attrs["source"]`` is ``"casing.dask.manipulability_grid"``.

    Raises
    ------
    ValueError, TypeError
        As ``casing.mechanism.manipulability_grid`` for its arguments
        (checked now, on a one-pose grid); bad ``chunks``.
    """
    m = check_mechanism(machine)
    options = {
        "constraint": constraint,
        "normalize_over": normalize_over,
        "inputs": inputs,
        "threads": threads,
    }
    capability = tuple(dict.fromkeys(mechanism_fields(fields)))
    study = MechanismStudy(m, tuple(grid_axes(m, axes).values()), options, capability)
    # The options checked (and the poses, as far as a few show) by the
    # in-memory grid: each axis whole against the first point of the others.
    for k in range(len(study.axes)):
        loc = [(0, 1)] * len(study.axes)
        loc[k] = (0, len(study.axes[k]))
        template = study.block(loc)
    shape = tuple(len(a) for a in study.axes)
    sizes = chunk_sizes(m.coordinates, shape, chunks, BLOCK_POSES)
    block_chunks = tuple(split(n, c) for n, c in zip(shape, sizes, strict=True))
    return _dataset(study, template, block_chunks)


def _dataset(
    study: MechanismStudy,
    template: MechanismGrid,
    block_chunks: tuple[tuple[int, ...], ...],
) -> xr.Dataset:
    m = study.machine
    n = m.legs
    dims = m.coordinates
    slots = _slots(n, study.capability)
    width = max(hi for _, hi in slots.values())
    meta = np.empty((0,) * (len(dims) + 1))
    raw = da.map_blocks(
        raw_block,
        study,
        chunks=(*block_chunks, (width,)),
        dtype=np.float64,
        meta=meta,
        token="casing-mechanism-grid-raw",
    )
    one = {name: lo for name, (lo, _) in slots.items()}
    over_reachable = study.options["normalize_over"] == "reachable"
    stats = da.map_blocks(
        stats_block,
        raw,
        one,
        one["reachable"] if over_reachable else None,
        chunks=(*((1,) * len(c) for c in block_chunks), (STATS,)),
        dtype=np.float64,
        meta=meta,
        token="casing-mechanism-grid-stats",
    )
    ranges = stats.min(axis=tuple(range(len(dims)))).to_delayed().ravel()[0]
    norm = da.map_blocks(
        norm_block,
        study,
        ranges,
        chunks=(*block_chunks, (len(PARTS) * len(_NORMALISED),)),
        dtype=np.float64,
        meta=meta,
        token="casing-mechanism-grid-norm",
    )
    data: dict[str, Any] = {}
    for p, part in enumerate(PARTS):
        for f in ("volume", "isotropy"):
            data[f"{part}_{f}"] = (dims, raw[..., slots[f"{part}.{f}"][0]])
        for j, f in enumerate(_NORMALISED):
            data[f"{part}_{f}"] = (dims, norm[..., len(_NORMALISED) * p + j])
        lo, hi = slots[f"{part}.singular_values"]
        data[f"{part}_singular_values"] = ((*dims, "k"), raw[..., lo:hi])
    data["lengths"] = ((*dims, "leg"), raw[..., 0:n])
    for f in _FLAGS:
        data[f] = (dims, raw[..., slots[f][0]] != 0)
    for f in study.capability:
        data[f] = (dims, capability_values(f, raw[..., slots[f][0]]))
    # The variables in the in-memory Dataset's order, with its labels.
    labels = template.to_xarray()
    ordered = {str(name): (*data[str(name)], dict(labels[name].attrs)) for name in labels.data_vars}
    coords: dict[str, Any] = {
        c: (c, a, dict(labels[c].attrs)) for c, a in zip(dims, study.axes, strict=True)
    }
    # The coordinates that are not task axes (the legs' names) as they are.
    coords.update({str(c): labels[c] for c in labels.coords if c not in dims})
    attrs = {**labels.attrs, "source": "casing.dask.manipulability_grid"}
    return xr.Dataset(ordered, coords=coords, attrs=attrs)
