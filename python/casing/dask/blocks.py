"""The blocks of a lazy grid: what one Dask task computes (casing.dask.grid).

A block is one ``casing.manipulability_grid`` call on slices of the axes.
``raw_block`` returns its raw fields stacked along a trailing axis of slots,
``stats_block`` reduces a raw block to its min and max of the volumes and
isotropies over the normalisation set, and ``norm_block`` evaluates a block
again and normalises it with the grid's ranges (the native formula, see
casing.dask.grid).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from casing import grid as in_memory
from casing.geometry import Geometry
from casing.grid import CAPABILITY_FIELDS, ManipulabilityGrid

AXES = ("z", "roll", "pitch", "yaw")
PARTS = ("trans", "rot")
NORMALISED = ("volume_norm", "isotropy_norm", "index")
#: Values per pose of each raw field in a block's stack.
WIDTH = {"lengths": 4, "singular_values": 3}
#: The per-block statistics: per part, min of volume, −max of volume, min
#: of isotropy, −max of isotropy (so one ``min`` reduces them all).
STATS = 4 * len(PARTS)


@dataclass(frozen=True)
class Study:
    """What every block needs: the design, the axes and the options."""

    geometry: Geometry
    axes: tuple[NDArray[np.float64], ...]
    l5: NDArray[np.float64] | Literal["best"] | None
    options: Mapping[str, Any]

    @property
    def five(self) -> bool:
        return isinstance(self.l5, np.ndarray) and self.l5.ndim == 1

    def block(
        self, location: Sequence[tuple[int, int]], fields: Sequence[str]
    ) -> ManipulabilityGrid:
        """The grid of one block: the axes sliced at ``location``."""
        sub = [a[lo:hi] for a, (lo, hi) in zip(self.axes, location, strict=False)]
        l5: Any = self.l5
        if self.five:
            lo, hi = location[4]
            l5 = self.l5[lo:hi]  # type: ignore[index]
        return in_memory.manipulability_grid(
            self.geometry,
            z=sub[0],
            roll=sub[1],
            pitch=sub[2],
            yaw=sub[3],
            l5=l5,
            fields=list(fields),
            **self.options,
        )


#: Fields of the Dataset that a block derives from its lengths, not the
#: native call (``ManipulabilityGrid.stroke_limits``).
STROKE_FIELDS = ("stroke_margin", "stroke_binding")


def _field(g: ManipulabilityGrid, name: str) -> NDArray[Any]:
    if name in STROKE_FIELDS:
        limits = g.stroke_limits()
        return limits.margin if name == "stroke_margin" else limits.binding
    if name in CAPABILITY_FIELDS:
        v = None if g.capability is None else g.capability.get(name)
    elif "." in name:
        part, f = name.split(".")
        v = getattr(getattr(g, part), f)
    else:
        v = getattr(g, name)
    if v is None:  # pragma: no cover - every block asks for what it reads
        raise RuntimeError(f"the block did not compute {name}")
    return np.asarray(v)


def _stack(g: ManipulabilityGrid, names: Sequence[str]) -> NDArray[np.float64]:
    """The named fields of a block as one float64 array, a trailing axis of
    slots (flags become 0/1, exactly)."""
    shape = g.shape
    pieces = [_field(g, n).reshape(*shape, -1) for n in names]
    out = np.empty((*shape, sum(p.shape[-1] for p in pieces)))
    k = 0
    for p in pieces:
        out[..., k : k + p.shape[-1]] = p
        k += p.shape[-1]
    return out


def _location(block_info: Any, ndim: int) -> list[tuple[int, int]]:
    loc: list[tuple[int, int]] = block_info[None]["array-location"]
    return loc[:ndim]


def raw_block(
    study: Study, native: tuple[str, ...], stacked: tuple[str, ...], block_info: Any = None
) -> NDArray[np.float64]:
    """The raw fields ``stacked`` of the block at ``block_info``'s location
    (``native``: the fields the native call computes)."""
    ndim = 5 if study.five else 4
    g = study.block(_location(block_info, ndim), native)
    return _stack(g, stacked)


def _finite_min(x: NDArray[np.float64], include: NDArray[np.bool_] | None) -> float:
    ok = np.isfinite(x) if include is None else np.isfinite(x) & include
    return float(x[ok].min()) if ok.any() else np.inf


def stats_block(
    raw: NDArray[np.float64], slots: Mapping[str, int], include_slot: int | None
) -> NDArray[np.float64]:
    """Per part, min and −max of the volumes and isotropies of a raw block
    over the normalisation set (+inf where none), shape ``(1, ..., STATS)``."""
    include = None if include_slot is None else raw[..., include_slot] != 0
    out = np.full(STATS, np.inf)
    for p, part in enumerate(PARTS):
        for q, f in enumerate(("volume", "isotropy")):
            k = slots.get(f"{part}.{f}")
            if k is None:
                continue
            x = raw[..., k]
            out[4 * p + 2 * q] = _finite_min(x, include)
            out[4 * p + 2 * q + 1] = _finite_min(-x, include)
    return out.reshape((1,) * (raw.ndim - 1) + (STATS,))


def normalised(
    x: NDArray[np.float64], include: NDArray[np.bool_] | None, lo: float, neg_hi: float
) -> NDArray[np.float64]:
    """The native min–max normalisation of ``x`` with the grid's range."""
    out = np.full(x.shape, np.nan)
    if lo == np.inf:  # no pose of the normalisation set has a finite value
        return out
    hi = -neg_hi
    ok = np.isfinite(x) if include is None else np.isfinite(x) & include
    if hi == lo:
        out[ok] = 1.0
    else:
        out[ok] = (x[ok] - lo) / (hi - lo)
    return out


def norm_block(
    study: Study,
    native: tuple[str, ...],
    wanted: tuple[str, ...],
    ranges: NDArray[np.float64],
    block_info: Any = None,
) -> NDArray[np.float64]:
    """The normalised fields ``wanted`` of the block at ``block_info``'s
    location, with the grid's ``ranges`` (``stats_block``'s layout, reduced)."""
    ndim = 5 if study.five else 4
    g = study.block(_location(block_info, ndim), native)
    over_reachable = study.options["normalize_over"] == "reachable"
    include = np.asarray(g.reachable) if over_reachable else None
    out: list[NDArray[np.float64]] = []
    for name in wanted:
        part, f = name.split(".")
        p = PARTS.index(part)
        pg = getattr(g, part)
        if f in ("volume_norm", "index"):
            pi = normalised(pg.volume, include, ranges[4 * p], ranges[4 * p + 1])
        if f in ("isotropy_norm", "index"):
            omega = normalised(pg.isotropy, include, ranges[4 * p + 2], ranges[4 * p + 3])
        out.append(pi if f == "volume_norm" else omega if f == "isotropy_norm" else pi * omega)
    return np.stack(out, axis=-1)
