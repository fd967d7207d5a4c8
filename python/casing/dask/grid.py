"""A manipulability grid as lazy Dask arrays, normalised over the whole grid.

The grid is cut into blocks of whole sub-grids (slices of the axes); each
block is one ``casing.manipulability_grid`` call, the native kernel, run by
``dask.array.map_blocks`` wherever Dask schedules it. A pose's measures do
not depend on the other poses of its block, so every raw field (lengths,
flags, singular values, volumes, isotropies, best l5) is bitwise the
in-memory grid's.

The normalised fields ``Π``, ``Ω`` and ``M = Π·Ω`` need the min and max over
the whole normalisation set, so they are a reduction in two passes: the
first computes each block's min and max (tiny results, the blocks are then
dropped) and reduces them over the grid, exactly (min and max do not round);
the second evaluates the blocks again and normalises each with the global
ranges. The formula is the native one, ``(x − min) / (max − min)`` (1 where
``max == min``, NaN outside the normalisation set), one IEEE-754
subtraction, subtraction and division per value, each correctly rounded in
NumPy as in Rust (no fused or extended-precision step can enter a chain of
single operations), and ``M = Π·Ω`` is one multiplication: every field
equals ``manipulability_grid``'s bit for bit. Memory stays bounded by a few
blocks per worker, however large the grid; the price of the normalised
fields is a second pass of the kernel.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Literal

import dask.array as da
import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from casing._arrays import as_real
from casing.dask.blocks import (
    AXES,
    NORMALISED,
    PARTS,
    STATS,
    STROKE_FIELDS,
    WIDTH,
    Study,
    norm_block,
    raw_block,
    stats_block,
)
from casing.dask.chunks import chunk_sizes, split
from casing.dask.mechanism import manipulability_grid as mechanism_grid
from casing.dask.values import capability_values
from casing.geometry import Geometry, check_geometry
from casing.grid import CAPABILITY_FIELDS, FIELDS, NormalizeOver, workspace_axes
from casing.kinematics import Constraint
from casing.manipulability import Inputs, mechanism_inputs
from casing.mechanism import Mechanism
from casing.redundancy import Objective

#: Poses per block when ``chunks`` is not given (about 160 MB of fields).
BLOCK_POSES = 1 << 20


def manipulability_grid(
    geometry: Geometry,
    *,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: ArrayLike | Literal["best"] | None = None,
    constraint: Constraint = "exact",
    normalize_over: NormalizeOver = "reachable",
    inputs: Inputs = "fixed-l5",
    objective: Objective = "margin",
    samples: int | None = None,
    fields: Sequence[str] | None = None,
    chunks: Mapping[str, int] | None = None,
    threads: int | None = None,
    **task_axes: ArrayLike,
) -> xr.Dataset:
    """``casing.manipulability_grid`` as a lazy, Dask-backed ``xarray.Dataset``.

    A ``Mechanism`` (any kind) takes one axis per task coordinate, by name
    (``x``, ``y``, ... beside ``z``, ``roll``, ``pitch``, ``yaw``), and
    ``constraint``, ``normalize_over``, ``inputs``, ``fields`` (its
    capability fields), ``chunks`` and ``threads``:
    ``casing.dask.mechanism.manipulability_grid``, whose Dataset is
    ``MechanismGrid.to_xarray()``'s.

    The capability fields (``casing.CAPABILITY_FIELDS``: ``torque``,
    ``push``, ..., ``feasible``) are variables of their own name when named
    in ``fields``, every value bitwise the in-memory grid's (they are
    per-pose quantities, computed in the blocks' native pass);
    ``casing.dask.summary`` then adds their reductions.

    Nothing is computed but a few poses that check the arguments; the
    fields are computed block by block when asked for (``.compute()``,
    ``.to_zarr(...)``, a reduction of ``casing.dask``), on the threads of
    the current Dask scheduler or on a ``dask.distributed`` cluster when a
    ``Client`` is active. Each computed value is bitwise the in-memory
    grid's (module docs).

    Parameters
    ----------
    geometry, z, roll, pitch, yaw, l5, constraint, normalize_over
        As in ``casing.manipulability_grid``.
    inputs, objective, samples, fields
        As in ``casing.manipulability_grid``.
    chunks : mapping of str to int, optional
        Block size (grid points) along each axis (``"z"``, ``"roll"``,
        ``"pitch"``, ``"yaw"``, and ``"l5"`` when l5 is an axis); an axis
        left out is whole. Default: the trailing axes whole and the leading
        ones split so that a block has at most ``BLOCK_POSES`` poses.
        Results do not depend on it.
    threads : int, optional
        Native worker threads per block (the Rust pool's ``threads=``,
        default all cores); see docs/architecture.md for how they share the
        cores with Dask's own workers and threads. Results do not depend on
        it.

    Returns
    -------
    xarray.Dataset
        The variables, coordinates and attributes of
        ``ManipulabilityGrid.to_xarray()`` (every array a dask array), except
        that the normalisation ranges, computed by the reduction, are lazy
        variables ``<part>_volume_range`` and ``<part>_isotropy_range`` of
        dimension ``bound`` (``min``, ``max``; NaN where no pose qualified)
        instead of attributes. ``attrs["source"]`` is
        ``"casing.dask.manipulability_grid"``.

    Raises
    ------
    ValueError, TypeError
        As ``casing.manipulability_grid`` for its arguments (checked now);
        bad ``chunks``; an axis without values (the in-memory grid takes
        one, the lazy grid has no empty blocks). A zero-length actuator at a grid point is reported
        when its block is computed.
    """
    if isinstance(geometry, Mechanism):
        for name, value in {"l5": l5, "samples": samples}.items():
            if value is not None:
                raise ValueError(f"{name}: only for a casing.Geometry, not a Mechanism")
        if objective != "margin":
            raise ValueError("objective: only for a casing.Geometry, not a Mechanism")
        named = {"z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
        return mechanism_grid(
            geometry,
            constraint=constraint,
            normalize_over=normalize_over,
            inputs=mechanism_inputs(inputs),
            fields=fields,
            chunks=chunks,
            threads=threads,
            **{k: v for k, v in named.items() if v is not None},
            **task_axes,
        )
    if task_axes:
        raise TypeError(
            f"manipulability_grid() got an unexpected keyword argument {next(iter(task_axes))!r}"
        )
    geo = check_geometry(geometry)
    given = workspace_axes(z, roll, pitch, yaw)
    axes = tuple(given[name] for name in AXES)
    best = isinstance(l5, str)
    l5v: NDArray[np.float64] | Literal["best"] | None
    if l5 is None or best:
        l5v = l5  # type: ignore[assignment]
    else:
        l5v = np.array(as_real("l5", l5), dtype=np.float64)
    options = {
        "constraint": constraint,
        "normalize_over": normalize_over,
        "inputs": inputs,
        "objective": objective,
        "samples": samples,
        "threads": threads,
    }
    study = Study(geo, axes, l5v, options)
    if isinstance(fields, str):
        raise TypeError(f"fields must be a sequence of field names, got {fields!r}")
    chosen = tuple(FIELDS if fields is None else fields)
    _check(study, chosen)
    five = study.five
    names = AXES + ("l5",) if five else AXES
    shape = tuple(len(a) for a in axes) + ((len(l5v),) if five else ())  # type: ignore[arg-type]
    sizes = chunk_sizes(names, shape, chunks, BLOCK_POSES)
    block_chunks = tuple(split(n, c) for n, c in zip(shape, sizes, strict=True))
    return _dataset(study, chosen, names, block_chunks, best)


def _check(study: Study, fields: Sequence[str]) -> None:
    """Every argument checked by the native grid on a few poses: each axis
    whole against the first point of the others."""
    for k in range(len(AXES)):
        loc = [(0, min(1, len(a))) for a in study.axes]
        loc[k] = (0, len(study.axes[k]))
        if study.five:
            loc.append((0, min(1, len(study.l5))))  # type: ignore[arg-type]
        study.block(loc, fields)
    if study.five:
        loc = [(0, min(1, len(a))) for a in study.axes] + [(0, len(study.l5))]  # type: ignore[arg-type]
        study.block(loc, fields)


def _dataset(
    study: Study,
    fields: Sequence[str],
    names: tuple[str, ...],
    block_chunks: tuple[tuple[int, ...], ...],
    best: bool,
) -> xr.Dataset:
    over_reachable = study.options["normalize_over"] == "reachable"
    wanted_norm = tuple(f for f in fields if f.split(".")[-1] in NORMALISED)
    needs: set[str] = set()
    for f in wanted_norm:
        part, what = f.split(".")
        if what in ("volume_norm", "index"):
            needs.add(f"{part}.volume")
        if what in ("isotropy_norm", "index"):
            needs.add(f"{part}.isotropy")
    norm_native = tuple(sorted(needs)) + (("reachable",) if over_reachable else ())
    raw_wanted = [f for f in fields if f.split(".")[-1] not in NORMALISED]
    stacked = tuple(dict.fromkeys([*raw_wanted, *norm_native]))
    if best:
        stacked += ("best_l5",)
    raw_native = tuple(f for f in stacked if f != "best_l5")
    if "lengths" in raw_wanted:
        stacked += STROKE_FIELDS

    slots: dict[str, tuple[int, int]] = {}
    k = 0
    for name in stacked:
        w = WIDTH.get(name.split(".")[-1], 1)
        slots[name] = (k, k + w)
        k += w
    raw = (
        da.map_blocks(
            raw_block,
            study,
            raw_native,
            stacked,
            chunks=(*block_chunks, (k,)),
            dtype=np.float64,
            meta=np.empty((0,) * (len(names) + 1)),
            token="casing-grid-raw",
        )
        if stacked
        else None
    )

    dims = names
    data: dict[str, Any] = {}
    for name in (
        raw_wanted + (["best_l5"] if best else []) + [n for n in STROKE_FIELDS if n in slots]
    ):
        lo, hi = slots[name]
        if name == "lengths":
            data["lengths"] = ((*dims, "actuator"), raw[..., lo:hi], {"units": "m"})  # type: ignore[index]
        elif name in ("reachable", "singular"):
            data[name] = (dims, raw[..., lo] != 0)  # type: ignore[index]
        elif name == "stroke_margin":
            data[name] = (dims, raw[..., lo])  # type: ignore[index]
        elif name == "stroke_binding":
            data[name] = (dims, raw[..., lo].astype(np.int8))  # type: ignore[index]
        elif name == "best_l5":
            data[name] = (dims, raw[..., lo], {"units": "m"})  # type: ignore[index]
        elif name in CAPABILITY_FIELDS:
            data[name] = (dims, capability_values(name, raw[..., lo]))  # type: ignore[index]
        else:
            part, f = name.split(".")
            vdims = (*dims, "sigma") if f == "singular_values" else dims
            v = raw[..., lo:hi] if f == "singular_values" else raw[..., lo]  # type: ignore[index]
            data[f"{part}_{f}"] = (vdims, v)

    if wanted_norm:
        one = {n: s[0] for n, s in slots.items()}
        include_slot = one["reachable"] if over_reachable else None
        stats = da.map_blocks(
            stats_block,
            raw,
            one,
            include_slot,
            chunks=(*((1,) * len(c) for c in block_chunks), (STATS,)),
            dtype=np.float64,
            meta=np.empty((0,) * (len(names) + 1)),
            token="casing-grid-stats",
        )
        ranges = stats.min(axis=tuple(range(len(names))))
        ranges_value = ranges.to_delayed().ravel()[0]
        norm = da.map_blocks(
            norm_block,
            study,
            norm_native,
            wanted_norm,
            ranges_value,
            chunks=(*block_chunks, (len(wanted_norm),)),
            dtype=np.float64,
            meta=np.empty((0,) * (len(names) + 1)),
            token="casing-grid-norm",
        )
        for j, name in enumerate(wanted_norm):
            part, f = name.split(".")
            data[f"{part}_{f}"] = (dims, norm[..., j])
        for p, part in enumerate(PARTS):
            if not any(f.startswith(f"{part}.") for f in wanted_norm):
                continue
            for q, what in enumerate(("volume", "isotropy")):
                lo_, neg_hi = ranges[4 * p + 2 * q], ranges[4 * p + 2 * q + 1]
                bound = da.stack([lo_, -neg_hi])
                data[f"{part}_{what}_range"] = (
                    ("bound",),
                    da.where(da.isinf(bound), np.nan, bound),
                )

    # Labels (units, long names, flags, global attributes) as the in-memory
    # grid gives them: from the Dataset of a one-pose grid of the same study.
    template = study.block(
        [(0, min(1, n)) for n in (len(a) for a in study.axes)]
        + (
            [(0, min(1, len(study.l5)))] if study.five else []  # type: ignore[arg-type]
        ),
        fields,
    ).to_xarray()
    for name, (vdims, value, *rest) in list(data.items()):
        labels = dict(template[name].attrs) if name in template.data_vars else {}
        data[name] = (vdims, value, {**(rest[0] if rest else {}), **labels})
    attrs = {k: v for k, v in template.attrs.items() if not k.endswith("_range")}
    attrs["source"] = "casing.dask.manipulability_grid"
    coords: dict[str, Any] = {
        n: (n, a, dict(template[n].attrs)) for n, a in zip(AXES, study.axes, strict=True)
    }
    if study.five:
        coords["l5"] = ("l5", study.l5, dict(template["l5"].attrs))
    for extra in ("actuator", "sigma"):
        if extra in template.coords:
            coords[extra] = (extra, template[extra].values, dict(template[extra].attrs))
    if any(name.endswith("_range") for name in data):
        coords["bound"] = ("bound", np.array(["min", "max"]))
    return xr.Dataset(data, coords=coords, attrs=attrs)
