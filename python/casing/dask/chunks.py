"""Blocks of a lazy grid: how each axis is cut (casing.dask.grid and
casing.dask.mechanism)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np


def auto_chunks(shape: Sequence[int], poses: int) -> tuple[int, ...]:
    """Block sizes along each axis: trailing axes whole while a block stays
    within ``poses``, the first axis that does not fit split, leading axes 1."""
    out = [1] * len(shape)
    size = 1
    for k in range(len(shape) - 1, -1, -1):
        if size * shape[k] <= poses:
            out[k] = shape[k]
            size *= shape[k]
        else:
            out[k] = max(1, poses // size)
            break
    return tuple(out)


def chunk_sizes(
    names: Sequence[str], shape: Sequence[int], chunks: Mapping[str, int] | None, poses: int
) -> tuple[int, ...]:
    """Block sizes along the axes ``names`` of ``shape``: ``chunks`` (axis
    name to size, an axis left out whole) checked, or without it
    ``auto_chunks`` within ``poses`` poses per block.

    Raises
    ------
    ValueError
        An axis without values (the lazy grid has no empty blocks; the
        in-memory grid takes one), or a block size that is not a positive int.
    """
    for name, n in zip(names, shape, strict=True):
        if n == 0:
            raise ValueError(
                f"{name}: the lazy grid needs at least one value on each axis, got none"
            )
    if chunks is None:
        return auto_chunks(shape, poses)
    if not isinstance(chunks, Mapping):
        raise TypeError(f"chunks must be a mapping of axis name to block size, got {chunks!r}")
    unknown = sorted(set(chunks) - set(names))
    if unknown:
        raise ValueError(f"chunks names unknown axes {unknown}; the axes are {list(names)}")
    out = []
    for name, n in zip(names, shape, strict=True):
        c = chunks.get(name, n)
        if not isinstance(c, (int, np.integer)) or isinstance(c, bool) or c < 1:
            raise ValueError(f"chunks[{name!r}] must be a positive int, got {c!r}")
        out.append(min(int(c), n))
    return tuple(out)


def split(n: int, c: int) -> tuple[int, ...]:
    """An axis of ``n`` points in blocks of ``c`` (the last one shorter)."""
    return (c,) * (n // c) + ((n % c,) if n % c else ())
