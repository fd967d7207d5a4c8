"""A grid reduced to the numbers a designer compares (docs/model.md): the
result type :class:`GridSummary`, the names and units of the reductions,
and the one reduction every grid calls (``ManipulabilityGrid.summary``,
``MechanismGrid.summary``, a Mechanism's design sweep): the native
``grid_summary`` over the measures, then what the machine delivers over its
capability fields (:func:`reduce_fields`).

It lives with the mechanism model because a :class:`MechanismGrid` reduces
itself and ``casing.mechanism`` imports no oscillator module; the
oscillator's ``casing.grid`` and ``casing.capability_mechanism`` name these
objects too.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing import _casing
from casing._arrays import short_repr
from casing._display import ShortRepr, describe_array, number

#: Per part: the unit of a singular value and of a volume (UDUNITS).
PART_UNITS = {"trans": ("m/s", "m3/s3"), "rot": ("rad/s", "rad3/s3")}

#: The names of the grid's reductions, in the order of ``GridSummary.by_z``'s
#: columns and of a design sweep's: ``reachable_fraction``, then per part
#: ``gci``, ``worst_isotropy``, ``min_sigma3``, ``mean_volume``,
#: ``mean_index`` (defined once, in the Rust core).
REDUCTIONS: tuple[str, ...] = tuple(_casing.REDUCTIONS)

#: What the machine delivers, reduced over its feasible poses: name, the
#: capability field it reduces (None: the fraction), its unit (UDUNITS).
DELIVERED: tuple[tuple[str, str | None, str], ...] = (
    ("feasible_fraction", None, "1"),
    ("min_torque", "torque", "N m"),
    ("min_push", "push", "N"),
    ("min_pull", "pull", "N"),
    ("trans.min_stiffness", "trans_stiffness", "N/m"),
    ("rot.min_stiffness", "rot_stiffness", "N m/rad"),
)

#: One part's arrays for the native reduction: singular values, volume,
#: isotropy and the index M (None: ``mean_index`` is NaN).
PartArrays = tuple[
    NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None
]


def reduce_fields(
    fields: Mapping[str, NDArray[Any] | None], ok: NDArray[np.bool_]
) -> dict[str, float]:
    """The capability reductions over the poses ``ok`` (the feasible ones,
    or the reachable ones without limits), each pose weighted equally: the
    fraction of ``ok``, and the smallest of each field over it (a singular
    pose counting 0: it holds nothing); NaN for a field not given or an
    empty ``ok``."""
    out = {name: float("nan") for name, _, _ in DELIVERED}
    out["feasible_fraction"] = float(np.mean(ok)) if ok.size else float("nan")
    if not np.any(ok):
        return out
    for name, field, _ in DELIVERED:
        values = None if field is None else fields.get(field)
        if values is not None:
            inside = values[ok]
            out[name] = float(np.min(np.where(np.isnan(inside), 0.0, inside)))
    return out


def reduction_unit(name: str) -> str:
    """The UDUNITS unit of reduction ``name`` (``"1"``: dimensionless), as
    ``grid.nc`` spells the fields': ``m/s`` and ``m3/s3`` for ``trans``,
    ``rad/s`` and ``rad3/s3`` for ``rot``."""
    for reduction, _, unit in DELIVERED:
        if name == reduction:
            return unit
    part, _, what = name.partition(".")
    if what == "min_sigma3":
        return PART_UNITS[part][0]
    if what == "mean_volume":
        return PART_UNITS[part][1]
    return "1"


def reduction_rows(values: Mapping[str, float]) -> list[tuple[str, str]]:
    """``(name, "value unit")`` per reduction, for reprs."""
    out = []
    for name, v in values.items():
        unit = reduction_unit(name)
        out.append((name, number(float(v)) + ("" if unit == "1" else f" {unit}")))
    return out


@dataclass(frozen=True, repr=False)
class GridSummary(ShortRepr):
    """A grid reduced to the numbers a designer compares (docs/model.md).

    Over the reachable poses W (every length inside its stroke), each grid
    pose weighted equally:

    - ``reachable_fraction``: ``|W|`` over the grid's poses;
    - ``<part>.gci``: the global conditioning index (Gosselin and Angeles),
      the mean of the isotropy σ3/σ1 over W, a reachable singular pose
      counting 0; ``<part>.worst_isotropy``: its minimum over W, likewise;
    - ``<part>.min_sigma3``: the smallest σ3 over the non-singular poses of
      W, the slowest direction (m/s for ``trans``, rad/s for ``rot``);
    - ``<part>.mean_volume``: the mean volume over them;
    - ``<part>.mean_index``: the mean of the finite index M over them (NaN
      when M was not computed).

    A grid with capability fields (``fields=``) adds what the machine
    delivers over its feasible poses F (``feasible``; the reachable ones
    without it), as ``casing.capability_summary``: ``feasible_fraction``
    (with ``feasible``), and the smallest torque, push and pull capability
    and stiffness per part over F (``min_torque``, ``min_push``,
    ``min_pull``, ``trans.min_stiffness``, ``rot.min_stiffness``), each
    where its field was computed (a singular pose of F counting 0).

    An empty set gives NaN.

    Attributes
    ----------
    reductions : dict of str to float
        Every name of ``REDUCTIONS``; also ``summary[name]``.
    by_z : ndarray or None, shape (len(z), len(REDUCTIONS))
        The same per z value, with ``summary(by_z=True)``.
    poses, reachable_count, reachable_singular_count : int
    """

    reductions: dict[str, float]
    poses: int
    reachable_count: int
    reachable_singular_count: int
    by_z: NDArray[np.float64] | None = None

    def _repr_title(self) -> str:
        return (
            f"GridSummary of {self.poses:,} poses ({self.reachable_count:,} reachable, "
            f"{self.reachable_singular_count:,} of them singular)"
        )

    def _repr_rows(self) -> list[tuple[str, str]]:
        out = reduction_rows(self.reductions)
        if self.by_z is not None:
            out.append(("by_z", describe_array(self.by_z)))
        return out

    def __getitem__(self, name: str) -> float:
        try:
            return self.reductions[name]
        except KeyError:
            raise KeyError(f"unknown reduction {name!r}; expected one of {REDUCTIONS}") from None


def check_by_z(by_z: object) -> bool:
    """``by_z`` as a bool; TypeError naming it for anything but a boolean."""
    if not isinstance(by_z, bool | np.bool_):
        raise TypeError(f"by_z must be True or False, got {short_repr(by_z)}")
    return bool(by_z)


def _z_first(a: NDArray[Any], z_axis: int) -> NDArray[Any]:
    # a contiguous copy: the native reduction reads a strided view far slower
    # (element by element) than it copies
    return np.ascontiguousarray(np.moveaxis(a, z_axis, 0))


def _part_z_first(part: PartArrays, z_axis: int) -> PartArrays:
    sv, v, i, m = part
    return (
        _z_first(sv, z_axis),
        _z_first(v, z_axis),
        _z_first(i, z_axis),
        None if m is None else _z_first(m, z_axis),
    )


def native_reductions(
    reachable: NDArray[np.bool_],
    singular: NDArray[np.bool_],
    parts: Sequence[PartArrays],
    *,
    z_axis: int | None,
    threads: int | None,
) -> dict[str, Any]:
    """The native ``grid_summary`` of a grid's flags and its two parts'
    arrays (trans, then rot), in a fixed order whatever ``threads``;
    ``z_axis`` (the grid axis of z) adds the reductions per z value
    (``by_z``, from contiguous copies of the arrays with that axis moved
    first, when it is not already). The totals are
    always those of the grid's own order, the same bits with or without
    ``by_z``."""
    if z_axis is None or z_axis == 0:
        d: dict[str, Any] = _casing.grid_summary(
            reachable, singular, parts[0], parts[1], by_z=z_axis == 0, threads=threads
        )
        return d
    d = _casing.grid_summary(reachable, singular, parts[0], parts[1], by_z=False, threads=threads)
    moved = [_part_z_first(part, z_axis) for part in parts]
    per_z = _casing.grid_summary(
        _z_first(reachable, z_axis),
        _z_first(singular, z_axis),
        moved[0],
        moved[1],
        by_z=True,
        threads=threads,
    )
    d["by_z"] = per_z["by_z"]
    return d


def summarize(
    reachable: NDArray[np.bool_],
    singular: NDArray[np.bool_],
    parts: Sequence[PartArrays],
    capability: Mapping[str, NDArray[Any]] | None,
    *,
    z_axis: int | None,
    threads: int | None,
) -> GridSummary:
    """The :class:`GridSummary` of a grid: :func:`native_reductions`, then
    the capability reductions of the fields given (over ``feasible`` where
    it was computed, else over ``reachable``)."""
    d = native_reductions(reachable, singular, parts, z_axis=z_axis, threads=threads)
    reductions = dict(zip(REDUCTIONS, (float(v) for v in d["values"]), strict=True))
    if capability:
        delivered = reduce_fields(capability, np.asarray(capability.get("feasible", reachable)))
        for name, field, _ in DELIVERED:
            asked = "feasible" if field is None else field
            if asked in capability:
                reductions[name] = delivered[name]
    return GridSummary(
        reductions=reductions,
        poses=int(d["poses"]),
        reachable_count=int(d["reachable"]),
        reachable_singular_count=int(d["reachable_singular"]),
        by_z=d.get("by_z"),
    )
