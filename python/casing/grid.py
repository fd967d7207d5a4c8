"""Manipulability over a grid of poses (docs/model.md).

The grid is the Cartesian product ``z × roll × pitch × yaw``; every array has
shape ``(len(z), len(roll), len(pitch), len(yaw))`` (plus a trailing axis for
lengths and singular values). It is evaluated in Rust, in parallel, with the
GIL released, straight into the arrays returned (or into the caller's:
``out=``, to reuse the arrays of a previous grid).

With an l5 (docs/model.md), ``l5=`` sets where it is: omitted, at
mid-stroke; a scalar, every pose there; a 1-D array, a fifth axis, last:
every array then has shape ``(len(z), len(roll), len(pitch), len(yaw),
len(l5))``, and each ``[..., k]`` slice holds the measures at ``l5[k]``
(normalised over the whole 5-D grid). ``l5="best"`` evaluates each pose at
its own best l5 for ``objective`` (see ``casing.best_l5``), returned as
``best_l5``; where no l5 reaches a pose, it is evaluated at mid-stroke and
is not reachable.

Normalisation: over the poses of the normalisation set (``"reachable"``:
non-singular poses inside every stroke limit; ``"all"``: every non-singular
pose) and their finite values, ``Π = (Mev − min) / (max − min)``,
``Ω = (iso − min) / (max − min)`` (1 where ``max == min``) and ``M = Π·Ω``.
Outside the normalisation set ``Π``, ``Ω`` and ``M`` are NaN. Those min
and max depend on the grid, so ``M`` of two grids cannot be compared:
``ranges=`` fixes them instead (``grid_ref.ranges`` of a reference grid, say),
and values outside ``[0, 1]`` are kept, not clipped.

``ManipulabilityGrid.summary()`` reduces a grid to the numbers a designer
compares (reachable fraction; per part the global conditioning index, the
worst isotropy, the smallest σ3, the mean volume and the mean index), with
the same code as ``casing.design_sweep`` (docs/model.md, "Design studies").

Memory: each field costs a fixed number of bytes per pose (below; a pose of
a 5-D grid is one point of ``z × roll × pitch × yaw × l5``); every field
together is 162 bytes per pose, so 10⁸ poses need 16.2 GB. Ask only for the
fields you need (``fields=``); a grid whose outputs would not fit in
``max_bytes`` (default: the memory available now) is refused with
``MemoryError`` before anything is allocated.

    =========================  =============  ==============================
    field                      bytes / pose   note
    =========================  =============  ==============================
    lengths                    32             (..., 4)
    reachable, singular        1 each
    <part>.singular_values     24             (..., 3)
    <part>.volume, .isotropy   8 each         also needed, temporarily, by
                                              the normalised fields below
    <part>.volume_norm (Π)     8
    <part>.isotropy_norm (Ω)   8
    <part>.index (M = Π·Ω)     8              with ``normalize_over=
                                              "reachable"`` also 1 (flags)
    best_l5 (``l5="best"``)    8              always, with ``l5="best"``
    =========================  =============  ==============================

``<part>`` is ``trans`` or ``rot``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, cast, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing import capability_mechanism as _capability
from casing import mechanism as _mechanism_module
from casing._arrays import (
    TILT_SUSPECT,
    TURN_SUSPECT,
    as_real,
    check_angle,
    check_length,
    short_repr,
)
from casing._display import ShortRepr, describe_array
from casing._memory import available_memory
from casing._out import checked_out, fill_out, out_arrays
from casing.geometry import Geometry, check_geometry, geometry_name
from casing.kinematics import Constraint
from casing.manipulability import Inputs, condition, mechanism_inputs, yoshikawa
from casing.mechanism import GRID_FIELDS as MECHANISM_GRID_FIELDS
from casing.mechanism import Mechanism, MechanismGrid, field_shapes, with_buffers
from casing.mechanism.compute import grid_axes as mechanism_axes
from casing.mechanism.summary import PART_UNITS, check_by_z, summarize
from casing.mechanism.summary import REDUCTIONS as REDUCTIONS
from casing.mechanism.summary import GridSummary as GridSummary
from casing.mechanism.summary import reduction_rows as reduction_rows
from casing.mechanism.summary import reduction_unit as reduction_unit
from casing.redundancy import Objective

if TYPE_CHECKING:  # pragma: no cover
    import xarray

NormalizeOver = Literal["reachable", "all"]
NORMALIZE_OVER: tuple[str, ...] = tuple(_casing.NORMALIZE_OVER)

#: Every field name ``manipulability_grid(fields=...)`` accepts (the
#: capability fields, :data:`CAPABILITY_FIELDS`, besides).
FIELDS: tuple[str, ...] = tuple(_casing.FIELDS)
#: What the machine delivers, as grid fields (``fields=``; see
#: ``casing.capability_grid``): computed in the same native pass, only when
#: asked for, and returned in ``ManipulabilityGrid.capability``.
CAPABILITY_FIELDS: tuple[str, ...] = tuple(_capability.OSCILLATOR_FIELDS)
#: The fields of one part (``trans.<field>``, ``rot.<field>``).
PART_FIELDS: tuple[str, ...] = tuple(f.split(".")[1] for f in FIELDS if f.startswith("trans."))

#: The CF conventions ``to_xarray`` follows (its ``Conventions`` attribute).
CF_CONVENTIONS = "CF-1.10"

_PART_NAME = {"trans": "translational (J'_T)", "rot": "rotational (J'_R)"}
_PART_FIELD = {
    "singular_values": ("singular values σ1 ≥ σ2 ≥ σ3 of the weighted Jacobian", "{s}"),
    "volume": ("ellipsoid volume Mev = (4π/3) σ1 σ2 σ3", "{v}"),
    "isotropy": ("isotropy σ3/σ1", "1"),
    "volume_norm": ("normalised volume Π", "1"),
    "isotropy_norm": ("normalised isotropy Ω", "1"),
    "index": ("combined index M = Π·Ω", "1"),
}

#: ``units`` and ``long_name`` of every variable of ``ManipulabilityGrid.to_xarray``
#: (the grid fields and the stroke limits): UDUNITS strings, ``"1"`` for a
#: dimensionless quantity, none for a flag.
FIELD_ATTRS: dict[str, dict[str, str]] = {
    "lengths": {"units": "m", "long_name": "actuator lengths"},
    "reachable": {"long_name": "every actuator length within its stroke limits"},
    "singular": {"long_name": "J_omega singular (the measures are NaN)"},
    "best_l5": {"units": "m", "long_name": "the best l5 of the pose"},
    "stroke_margin": {
        "units": "m",
        "long_name": "least stroke margin min(L - L_min, L_max - L) over the actuators",
    },
    "stroke_binding": {
        "long_name": "the actuator whose stroke limit binds (least margin), -1 if none",
    },
    **{
        f"{p}.{f}": {
            "units": unit.format(s=PART_UNITS[p][0], v=PART_UNITS[p][1]),
            "long_name": f"{_PART_NAME[p]} {text}",
        }
        for p in _PART_NAME
        for f, (text, unit) in _PART_FIELD.items()
    },
}

#: The CF flag attributes of a boolean variable in NetCDF.
FLAG_ATTRS: dict[str, Any] = {
    "flag_values": np.array([0, 1], dtype=np.int8),
    "flag_meanings": "false true",
}

#: The default workspace as ``(name, start, stop, count, unit)`` per axis,
#: unit ``"m"`` or ``"deg"`` (defined once, in the Rust core).
DEFAULT_AXES: tuple[tuple[str, float, float, int, str], ...] = tuple(_casing.DEFAULT_AXES)

#: Fixed normalisation ranges: ``(Mev_min, Mev_max, iso_min, iso_max)`` of
#: trans, then of rot.
Ranges = tuple[tuple[float, float, float, float], tuple[float, float, float, float]]


def axis_values(start: float, stop: float, count: int, unit: str) -> NDArray[np.float64]:
    """``count`` evenly spaced values from ``start`` to ``stop`` (both
    included), in SI units: metres as given, degrees converted to radians."""
    v = np.linspace(start, stop, count)
    return np.deg2rad(v) if unit == "deg" else v


def default_axes() -> dict[str, NDArray[np.float64]]:
    """The default workspace as grid axes (docs/model.md): z in [0.6, 1.0] m
    (9 points), roll and pitch in [−10°, 10°] (21 points), yaw in
    [−15°, 15°] (31 points); angles in radians."""
    return {name: axis_values(start, stop, n, unit) for name, start, stop, n, unit in DEFAULT_AXES}


def grid_bytes_per_pose(
    fields: Sequence[str] | None = None,
    normalize_over: NormalizeOver = "reachable",
    *,
    best_l5: bool = False,
) -> int:
    """Bytes per pose that ``manipulability_grid`` needs for ``fields`` (all if
    None), with ``l5="best"`` if ``best_l5``."""
    chosen = FIELDS if fields is None else fields
    return int(_casing.grid_bytes_per_pose(chosen, normalize_over, best_l5))


@dataclass(frozen=True, repr=False)
class PartGrid(ShortRepr):
    """One part's grid arrays; a field not asked for is None.

    Attributes
    ----------
    volume, isotropy : ndarray or None
        ``Mev`` and ``σ3/σ1`` (NaN where singular).
    volume_norm, isotropy_norm, index : ndarray or None
        ``Π``, ``Ω`` and ``M = Π·Ω`` (NaN outside the normalisation set).
    singular_values : ndarray or None, shape (..., 3)
    volume_range, isotropy_range : (float, float) or None
        The ``(min, max)`` used for ``Π`` and ``Ω`` (None if no pose qualified
        or the field was not computed).
    """

    volume: NDArray[np.float64] | None = None
    isotropy: NDArray[np.float64] | None = None
    volume_norm: NDArray[np.float64] | None = None
    isotropy_norm: NDArray[np.float64] | None = None
    index: NDArray[np.float64] | None = None
    singular_values: NDArray[np.float64] | None = None
    volume_range: tuple[float, float] | None = None
    isotropy_range: tuple[float, float] | None = None

    _repr_nested = True

    @property
    def yoshikawa(self) -> NDArray[np.float64] | None:
        """Yoshikawa's ``√det(J' J'ᵀ) = σ1 σ2 σ3`` (``Mev / (4π/3)``), from
        ``singular_values`` (None if they were not computed)."""
        return None if self.singular_values is None else yoshikawa(self.singular_values)

    @property
    def condition(self) -> NDArray[np.float64] | None:
        """The condition number ``σ1 / σ3``, from ``singular_values`` (None
        if they were not computed)."""
        return None if self.singular_values is None else condition(self.singular_values)


@dataclass(frozen=True, repr=False)
class StrokeLimits(ShortRepr):
    """Which actuator's stroke limit binds at each pose, and by how much.

    The margin of an actuator is the distance of its length to the nearer
    of its two limits, ``min(L − L_min, L_max − L)`` (m): positive inside
    the stroke, negative outside. The binding actuator is the one of least
    margin: the nearest to a limit (on a tie, the first of ``names``).

    Attributes
    ----------
    margin : ndarray, shape ``grid.shape``
        The least margin over the actuators (m); ``>= 0`` exactly where every
        actuator counted is within its stroke.
    binding : ndarray of int8, shape ``grid.shape``
        Index into ``names`` of the actuator with that margin (−1 where the
        margin is NaN: ``l5="best"`` found no l5, and the lengths are NaN).
    names : tuple of str
        The actuators: the geometry's four names, and ``"l5"`` where l5
        moves with the pose (an l5 axis, or ``l5="best"``). An l5 held at
        one value (mid-stroke, or a scalar ``l5=``) is left out: its margin
        would be one constant, shown wherever the four have more, which
        says nothing about the poses.
    """

    margin: NDArray[np.float64]
    binding: NDArray[np.int8]
    names: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.margin.shape)


def stroke_margins(
    geometry: Geometry, lengths: ArrayLike, l5: ArrayLike | None = None, *, with_l5: bool = True
) -> StrokeLimits:
    """The stroke margins of ``lengths`` (..., 4) and, for a geometry with
    an l5 and ``with_l5``, of ``l5`` (broadcast against the leading shape;
    default mid-stroke). See :class:`StrokeLimits`."""
    geo = check_geometry(geometry)
    length = as_real("lengths", lengths)
    if length.ndim == 0 or length.shape[-1] != 4:
        raise ValueError(f"lengths must have shape (..., 4), got {length.shape}")
    columns = [(length[..., i], geo.stroke[i, 0], geo.stroke[i, 1]) for i in range(4)]
    names: tuple[str, ...] = geo.names
    if geo.l5 is not None and with_l5:
        at = np.broadcast_to(as_real("l5", geo.l5.mid if l5 is None else l5), length.shape[:-1])
        columns.append((at, geo.l5.stroke[0], geo.l5.stroke[1]))
        names = (*names, "l5")
    # one actuator at a time: a few bytes per pose, not one array per actuator
    margin = np.full(length.shape[:-1], np.inf)
    binding = np.zeros(length.shape[:-1], dtype=np.int8)
    for k, (x, lo, hi) in enumerate(columns):
        m = np.minimum(x - lo, hi - x)
        less = m < margin
        margin[less] = m[less]
        binding[less] = k
    unset = np.isinf(margin)  # only where every margin is NaN
    margin[unset] = np.nan
    binding[unset] = -1
    return StrokeLimits(margin=margin, binding=binding, names=names)


@dataclass(frozen=True, repr=False)
class ManipulabilityGrid(ShortRepr):
    """Manipulability over the grid ``z × roll × pitch × yaw`` (``× l5``).

    Attributes
    ----------
    z, roll, pitch, yaw : ndarray, 1-D
        The axes as given (m, rad); scalars become length 1.
    trans, rot : PartGrid
    lengths : ndarray or None, shape ``shape + (4,)``
    reachable, singular : ndarray of bool or None, shape ``shape``
    constraint, normalize_over : str
        The options the grid was computed with.
    l5 : ndarray or None
        l5 as given (m): None (mid-stroke, or no l5), 0-d (every pose
        there) or 1-D (the fifth axis).
    best_l5 : ndarray or None, shape ``shape``
        With ``l5="best"``: each pose's best l5 (m), NaN where none reaches it.
    inputs : str
        ``"fixed-l5"`` or ``"with-l5"``.
    objective : str or None
        The objective of ``l5="best"``.
    geometry : Geometry or None
        The geometry the grid was computed for (None for a grid built by
        hand).
    capability : dict of str to ndarray, or None
        The capability fields asked for (``CAPABILITY_FIELDS``), each of
        shape ``shape``; None when none was.
    """

    z: NDArray[np.float64]
    roll: NDArray[np.float64]
    pitch: NDArray[np.float64]
    yaw: NDArray[np.float64]
    trans: PartGrid
    rot: PartGrid
    lengths: NDArray[np.float64] | None
    reachable: NDArray[np.bool_] | None
    singular: NDArray[np.bool_] | None
    constraint: str
    normalize_over: str
    l5: NDArray[np.float64] | None = None
    best_l5: NDArray[np.float64] | None = None
    inputs: str = "fixed-l5"
    objective: str | None = None
    geometry: Geometry | None = None
    capability: dict[str, NDArray[Any]] | None = None

    def _repr_title(self) -> str:
        n = int(np.prod(self.shape))
        return f"ManipulabilityGrid {self.shape} ({n:,} poses)"

    def _repr_rows(self) -> list[tuple[str, str]]:
        out = [
            (n, d)
            for n, d in super()._repr_rows()
            if n
            not in ("geometry", "constraint", "normalize_over", "inputs", "objective", "capability")
        ]
        for name, a in (self.capability or {}).items():
            out.append((f"capability.{name}", describe_array(a)))
        options = f"constraint={self.constraint!r}, normalize_over={self.normalize_over!r}"
        options += f", inputs={self.inputs!r}"
        if self.objective is not None:
            options += f", objective={self.objective!r}"
        if self.geometry is not None:
            out.insert(0, ("geometry", geometry_name(self.geometry)))
        return [("options", options), *out]

    @property
    def shape(self) -> tuple[int, ...]:
        """``(len(z), len(roll), len(pitch), len(yaw))``, and ``len(l5)``
        when l5 is an axis."""
        four = (len(self.z), len(self.roll), len(self.pitch), len(self.yaw))
        return four + (len(self.l5),) if self.l5 is not None and self.l5.ndim == 1 else four

    def stroke_limits(self) -> StrokeLimits:
        """Which actuator's stroke limit binds at each pose, and the margin (m).

        From ``lengths`` and the geometry's strokes, and l5's where it moves
        with the pose (an l5 axis, or ``l5="best"``: where no l5 reaches the
        pose, at mid-stroke, where the pose was evaluated); see
        :class:`StrokeLimits`.

        Raises
        ------
        ValueError
            If the grid has no ``lengths`` (not asked for in ``fields``) or no
            geometry.
        """
        if self.lengths is None or self.geometry is None:
            raise ValueError(
                "stroke_limits() needs the grid's lengths and geometry: compute the grid "
                "with 'lengths' in fields"
            )
        l5: ArrayLike | None
        if self.best_l5 is not None and self.geometry.l5 is not None:
            # where no l5 reaches the pose it was evaluated at mid-stroke
            l5 = np.where(np.isnan(self.best_l5), self.geometry.l5.mid, self.best_l5)
        else:
            l5 = self.l5  # None (mid-stroke), a scalar, or the last axis: broadcasts
        moves = self.best_l5 is not None or (self.l5 is not None and self.l5.ndim == 1)
        return stroke_margins(self.geometry, self.lengths, l5, with_l5=moves)

    @property
    def ranges(self) -> Ranges | None:
        """The normalisation ranges ``((Mev_min, Mev_max, iso_min, iso_max)``
        of trans, of rot), to pass as ``ranges=`` to another grid or design
        sweep; None where a part has none (no pose qualified, or the fields
        were not computed)."""
        out = []
        for part in (self.trans, self.rot):
            if part.volume_range is None or part.isotropy_range is None:
                return None
            v, i = part.volume_range, part.isotropy_range
            out.append((float(v[0]), float(v[1]), float(i[0]), float(i[1])))
        return (out[0], out[1])

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The grid's arrays by field name (those computed), as
        ``manipulability_grid(out=...)`` takes them: the arrays themselves,
        not copies."""
        found: dict[str, Any] = {
            "lengths": self.lengths,
            "reachable": self.reachable,
            "singular": self.singular,
        }
        for part in ("trans", "rot"):
            p: PartGrid = getattr(self, part)
            found.update({f"{part}.{f}": getattr(p, f) for f in PART_FIELDS})
        return {name: a for name, a in found.items() if a is not None}

    def summary(self, *, by_z: bool = False, threads: int | None = None) -> GridSummary:
        """The grid's reductions (see :class:`GridSummary`), computed natively.

        Needs the fields ``reachable``, ``singular`` and, per part,
        ``singular_values``, ``volume`` and ``isotropy`` (``index`` for
        ``mean_index``, NaN without); ``by_z=True`` adds them per z value.

        Raises
        ------
        ValueError
            A field it needs was not computed (the message names it).
        TypeError
            ``by_z`` is not a boolean.
        """
        missing = [n for n in ("reachable", "singular") if getattr(self, n) is None]
        arrays = []
        for name in ("trans", "rot"):
            part: PartGrid = getattr(self, name)
            fs = (part.singular_values, part.volume, part.isotropy)
            missing += [
                f"{name}.{f}"
                for f, a in zip(("singular_values", "volume", "isotropy"), fs, strict=True)
                if a is None
            ]
            arrays.append(fs)
        if missing or self.reachable is None or self.singular is None:
            raise ValueError(
                f"summary() needs the grid fields {', '.join(missing)}; "
                "compute them with fields=... (or every field)"
            )
        parts = [
            (_given(sv), _given(v), _given(i), p.index)
            for (sv, v, i), p in zip(arrays, (self.trans, self.rot), strict=True)
        ]
        return summarize(
            self.reachable,
            self.singular,
            parts,
            self.capability,
            z_axis=0 if check_by_z(by_z) else None,
            threads=threads,
        )

    def pose(self, index: tuple[int, ...]) -> NDArray[np.float64]:
        """The pose ``(z, roll, pitch, yaw)`` at a grid multi-index (of 4, or
        5 with an l5 axis; the pose's l5 is ``l5[index[4]]``)."""
        iz, ir, ip, iy = index[:4]
        return np.array([self.z[iz], self.roll[ir], self.pitch[ip], self.yaw[iy]])

    def to_xarray(self) -> xarray.Dataset:
        """The grid as a labelled ``xarray.Dataset``.

        Dims ``("z", "roll", "pitch", "yaw")`` (and ``"l5"`` last, when l5
        is an axis); variables ``lengths`` (with an ``actuator`` dim named
        by the geometry), ``reachable``, ``singular``, ``best_l5`` and
        ``<part>_<field>`` (e.g. ``trans_index``), each with ``units`` and
        ``long_name`` (``FIELD_ATTRS``); angles in radians. The flags are
        bool, with the CF flag attributes (``flag_values``,
        ``flag_meanings``) that keep them readable as flags where netCDF has
        no boolean type. Each part's normalisation ranges are variables
        ``<part>_volume_range`` and ``<part>_isotropy_range`` over the
        dimension ``bound`` (``min``, ``max``), as ``casing.dask`` stores
        them, and global attributes as well. Global attributes:
        ``Conventions`` (CF), the options, the ranges, a scalar ``l5`` and, for
        a grid computed by ``manipulability_grid``, the geometry as TOML
        (``geometry_toml``). Needs the optional dependency xarray
        (``pip install "casing[xarray]"``).
        """
        try:
            import xarray as xr
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_xarray() needs xarray: pip install 'casing[xarray]' (or pip install xarray)"
            ) from None
        five = self.l5 is not None and self.l5.ndim == 1
        dims: tuple[str, ...] = (
            ("z", "roll", "pitch", "yaw", "l5") if five else ("z", "roll", "pitch", "yaw")
        )
        data: dict[str, Any] = {}
        if self.lengths is not None:
            data["lengths"] = ((*dims, "actuator"), self.lengths, dict(FIELD_ATTRS["lengths"]))
        for flag in ("reachable", "singular"):
            value = getattr(self, flag)
            if value is not None:
                data[flag] = (dims, value, {**FIELD_ATTRS[flag], **FLAG_ATTRS})
        if self.best_l5 is not None:
            data["best_l5"] = (dims, self.best_l5, dict(FIELD_ATTRS["best_l5"]))
        if self.lengths is not None and self.geometry is not None:
            limits = self.stroke_limits()
            data["stroke_margin"] = (dims, limits.margin, dict(FIELD_ATTRS["stroke_margin"]))
            binding = {
                **FIELD_ATTRS["stroke_binding"],
                "flag_values": np.arange(len(limits.names), dtype=np.int8),
                "flag_meanings": " ".join(n.replace(" ", "_") or "_" for n in limits.names),
            }
            data["stroke_binding"] = (dims, limits.binding, binding)
        attrs: dict[str, Any] = {
            "Conventions": CF_CONVENTIONS,
            "title": "casing oscillator manipulability grid",
            "source": f"casing {_casing.__version__} (casing.manipulability_grid)",
            "casing_version": _casing.__version__,
            "constraint": self.constraint,
            "normalize_over": self.normalize_over,
            "inputs": self.inputs,
        }
        if self.objective is not None:
            attrs["objective"] = self.objective
        if self.l5 is not None and self.l5.ndim == 0:
            attrs["l5"] = float(self.l5)
        if self.geometry is not None:
            attrs["geometry_toml"] = self.geometry.to_toml()
        for name in ("trans", "rot"):
            part: PartGrid = getattr(self, name)
            for f in PART_FIELDS:
                v = getattr(part, f)
                if v is None:
                    continue
                vdims = (*dims, "sigma") if f == "singular_values" else dims
                data[f"{name}_{f}"] = (vdims, v, dict(FIELD_ATTRS[f"{name}.{f}"]))
            for r in ("volume_range", "isotropy_range"):
                rng = getattr(part, r)
                if rng is not None:
                    # A variable over ``bound``, as casing.dask's lazy grid
                    # stores it, and the attribute earlier files had.
                    what = r.split("_")[0]
                    data[f"{name}_{r}"] = (
                        ("bound",),
                        np.array(rng, dtype=np.float64),
                        {
                            "long_name": f"{_PART_NAME[name]} {what} normalisation range",
                            "units": PART_UNITS[name][1] if what == "volume" else "1",
                        },
                    )
                    attrs[f"{name}_{r}"] = list(rng)
        coords: dict[str, Any] = {
            "z": ("z", self.z, {"units": "m", "long_name": "height of the upper plate's centre"}),
            "roll": ("roll", self.roll, {"units": "rad", "long_name": "roll (about x)"}),
            "pitch": ("pitch", self.pitch, {"units": "rad", "long_name": "pitch (about y)"}),
            "yaw": ("yaw", self.yaw, {"units": "rad", "long_name": "yaw (about z)"}),
        }
        if five:
            coords["l5"] = ("l5", self.l5, {"units": "m", "long_name": "l5, the fifth actuator"})
        if self.lengths is not None:
            names = ("l1", "l2", "l3", "l4") if self.geometry is None else self.geometry.names
            coords["actuator"] = ("actuator", np.array(names), {"long_name": "actuator name"})
        if any(f.endswith("singular_values") for f in data):
            coords["sigma"] = (
                "sigma",
                np.array([1, 2, 3], dtype=np.int8),
                {"long_name": "index k of the singular value σk (σ1 ≥ σ2 ≥ σ3)", "units": "1"},
            )
        for name, a in (self.capability or {}).items():
            extra = FLAG_ATTRS if a.dtype == np.bool_ else {}
            data[name] = (dims, a, {**_capability.FIELD_ATTRS[name], **extra})
        if any(n.endswith("_range") for n in data):
            coords["bound"] = ("bound", np.array(["min", "max"]), {"long_name": "end of a range"})
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _axis(name: str, value: ArrayLike) -> NDArray[np.float64]:
    a = as_real(name, value)
    if a.ndim > 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {a.shape}")
    out = np.array(np.atleast_1d(a), dtype=np.float64)
    out.setflags(write=False)
    return out


def workspace_axes(
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
) -> dict[str, NDArray[np.float64]]:
    """The grid axes ``z``, ``roll``, ``pitch``, ``yaw`` as read-only 1-D
    float64 arrays (m, rad); an axis left out is the default workspace's.
    A bad axis is an error naming it."""
    defaults = default_axes()
    axes = {
        name: _axis(name, defaults[name] if value is None else value)
        for name, value in (("z", z), ("roll", roll), ("pitch", pitch), ("yaw", yaw))
    }
    check_length("z", axes["z"])
    check_angle("yaw", axes["yaw"], TURN_SUSPECT)
    with np.errstate(invalid="ignore"):
        cos_r, cos_p = np.cos(axes["roll"]), np.cos(axes["pitch"])
        tilted = cos_r.size and cos_p.size and np.any(np.multiply.outer(cos_r, cos_p) <= 0)
    if not tilted:  # a tilted grid is refused, with a word about units (with_unit_hint)
        check_angle("roll", axes["roll"], TILT_SUSPECT)
        check_angle("pitch", axes["pitch"], TILT_SUSPECT)
    return axes


def with_unit_hint(exc: ValueError, axes: Mapping[str, NDArray[np.float64]]) -> ValueError:
    """``exc`` with a word about units when it is a tilt of 90° or more and
    an axis holds angles beyond 90° (degrees given for radians?)."""
    tilted = "tilts the casing" in str(exc)
    big = any(np.any(np.abs(axes[n]) > TILT_SUSPECT) for n in ("roll", "pitch"))
    if not (tilted and big):
        return exc
    return ValueError(
        f"{exc}; the roll and pitch axes are in radians and hold values beyond 90 degrees: "
        "were degrees given? (numpy.deg2rad converts)"
    )


#: The largest ``max_bytes`` the native module takes; larger limits are
#: the same as no limit.
_MAX_BYTES_CAP = 2**128 - 1


def _byte_limit(max_bytes: object) -> int | None:
    """The byte limit of ``max_bytes=`` (see ``manipulability_grid``)."""
    if isinstance(max_bytes, str) and max_bytes == "available":
        return available_memory()
    if max_bytes is None:
        return None
    if isinstance(max_bytes, (int, np.integer)) and not isinstance(max_bytes, bool):
        if max_bytes >= 0:
            return min(int(max_bytes), _MAX_BYTES_CAP)
    raise ValueError(
        f"max_bytes must be a non-negative int, None or 'available', got {short_repr(max_bytes)}"
    )


@overload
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
    threads: int | None = None,
    chunk: int | None = None,
    max_bytes: int | None | Literal["available"] = "available",
    progress: Callable[[int, int], object] | None = None,
    ranges: Ranges | None = None,
    out: Mapping[str, NDArray[Any]] | ManipulabilityGrid | None = None,
) -> ManipulabilityGrid: ...
@overload
def manipulability_grid(
    geometry: Mechanism,
    *,
    constraint: Constraint = "exact",
    normalize_over: NormalizeOver = "reachable",
    inputs: str = "legs",
    fields: Sequence[str] | None = None,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | MechanismGrid | None = None,
    **task_axes: ArrayLike,
) -> MechanismGrid: ...
def manipulability_grid(  # type: ignore[misc]  # the Mechanism overload's axes are keywords
    geometry: Geometry | Mechanism,
    *,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: ArrayLike | Literal["best"] | None = None,
    constraint: Constraint = "exact",
    normalize_over: NormalizeOver = "reachable",
    inputs: str = "fixed-l5",
    objective: Objective = "margin",
    samples: int | None = None,
    fields: Sequence[str] | None = None,
    threads: int | None = None,
    chunk: int | None = None,
    max_bytes: int | None | Literal["available"] = "available",
    progress: Callable[[int, int], object] | None = None,
    ranges: Ranges | None = None,
    out: Mapping[str, NDArray[Any]] | ManipulabilityGrid | MechanismGrid | None = None,
    **task_axes: ArrayLike,
) -> ManipulabilityGrid | MechanismGrid:
    """Manipulability over the Cartesian product of four axes.

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism``, the axes are its task coordinates (``x``, ``y``,
        ``z``, ``roll``, ``pitch``, ``yaw`` for a hexapod; ``z``, ``roll``,
        ``pitch`` for a 3-RPS), every one required and a scalar an axis of
        one value, in the task's order; the result is a
        ``casing.mechanism.MechanismGrid``. Only ``constraint``,
        ``normalize_over``, ``inputs`` (``"legs"`` or ``"with-guides"``),
        ``fields``, ``threads`` and ``out`` apply to it; its grid holds every
        measure, and ``fields`` adds the capability fields named in it
        (``MechanismGrid.capability``; a 3-RPS has no ``torque``; not with
        ``out``); its ``out`` holds every one of
        ``casing.mechanism.GRID_FIELDS`` (``solved`` too; or a previous
        ``MechanismGrid``), each of the grid's shape and the field's tail,
        checked as below before the grid is computed; the results are
        copied in (the kernel's arrays are new: no memory saved there yet).
    z, roll, pitch, yaw : array_like, scalar or 1-D, optional
        Grid axes in metres and radians (roll and pitch within ±90°). An axis
        left out is the default workspace's (see ``default_axes``).
    l5 : float, array_like (1-D) or "best", optional
        Only for a geometry with an l5 (module docs): omitted, mid-stroke; a
        scalar (m), every pose there; a 1-D array (m), a fifth grid axis,
        last; ``"best"``, each pose at its best l5 for ``objective``.
    constraint : {"exact", "paper"}
    normalize_over : {"reachable", "all"}
        Poses over which ``Π`` and ``Ω`` take min and max.
    inputs : {"fixed-l5", "with-l5"}
        The measures' inputs (see ``casing.manipulability``).
    objective : str
        With ``l5="best"``: what the best l5 maximises (``casing.best_l5``).
    samples : int, optional
        With ``l5="best"``: samples of l5's stroke (default 33).
    fields : sequence of str, optional
        Fields to compute and return (see ``FIELDS`` and the module docs for
        their sizes); default every field. Others are None in the result.
        The capability fields (``CAPABILITY_FIELDS``: ``torque``, ``push``,
        ``pull`` and their ``_binding``, ``trans_stiffness``,
        ``rot_stiffness``, ``feasible``, ``limit_margin``,
        ``limit_binding``) are computed only when named here, in the same
        native pass, each needing the machine's actuator data
        (``max_force``, ``stiffness``, ``joint_limits`` and
        ``leg_diameter``), and returned in ``grid.capability``.
    threads : int, optional
        Worker threads, 1 to ``casing.MAX_THREADS`` (default: all cores, or
        ``RAYON_NUM_THREADS``). Results do not depend on it.
    chunk : int, optional
        Poses per parallel task (default 4096). Results do not depend on it.
    max_bytes : int, None or "available"
        Refuse a grid needing more memory than this; ``"available"`` (default)
        is the memory available now (``casing.available_memory``: the least of
        the system's, the memory cgroup's and the ``RLIMIT_AS`` headroom),
        None disables the check (an allocation that fails is still a
        ``MemoryError``).
    progress : callable(done, total), optional
        Called between slabs of about a million poses. Ctrl-C interrupts the
        computation there (``KeyboardInterrupt``); an exception raised by
        ``progress`` stops it and propagates.
    ranges : ((float, float, float, float), (float, float, float, float)), optional
        Fixed ``(Mev_min, Mev_max, iso_min, iso_max)`` of trans and of rot in
        place of the grid's own min and max (``grid_ref.ranges``, say), so
        that Π, Ω and M compare between grids; values outside ``[0, 1]``
        are kept. The grid's ``volume_range`` and ``isotropy_range`` are
        then these. Finite, min <= max.
    out : mapping of field name to ndarray, or ManipulabilityGrid, optional
        Arrays to write the fields into, as NumPy's ``out=``: one per field
        computed (``fields`` defaults to out's names), each of the field's
        shape (``grid.shape``, ``+ (4,)`` for lengths, ``+ (3,)`` for
        singular values), float64 (bool for ``reachable`` and ``singular``),
        C-contiguous, writeable, and sharing no memory with another. A
        previous grid of the same shape and fields (or its ``buffers()``)
        can be passed: a study of many grids then reuses its memory instead
        of taking fresh pages for every grid. Every value is overwritten;
        the returned grid holds these arrays. Only what the normalisation
        needs but ``out`` does not hold is allocated (and counted against
        ``max_bytes``). If the computation stops (an error, Ctrl-C), the
        arrays are left partly written. The worker threads write them with
        the GIL released: do not read, write or resize them from another
        thread or from ``progress`` until the call returns.

    Returns
    -------
    ManipulabilityGrid

    Raises
    ------
    ValueError
        Bad axes (non-finite, not 1-D, tilt of 90° or more), a zero-length
        actuator at a grid point, an unknown option or field, an l5 or
        ``inputs="with-l5"`` for a geometry without an l5, or an ``out``
        array of the wrong field, shape or dtype, not C-contiguous, read-only
        or sharing memory with another.
    TypeError
        ``geometry`` is not a ``Geometry``, ``fields`` not a sequence of
        names, ``progress`` not callable, an axis not numeric, or ``out``
        not a mapping of arrays.
    MemoryError
        The outputs would not fit in ``max_bytes``, or cannot be allocated.
    """
    if isinstance(geometry, Mechanism):
        oscillator_only: dict[str, object] = {
            "l5": l5,
            "samples": samples,
            "chunk": chunk,
            "progress": progress,
            "ranges": ranges,
        }
        for name, value in oscillator_only.items():
            if value is not None:
                raise ValueError(f"{name}: only for a casing.Geometry, not a Mechanism")
        named = {"z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
        given = {k: v for k, v in named.items() if v is not None}
        asked = mechanism_fields(fields)
        if asked:
            if out is not None:
                raise ValueError(f"out: not with the capability fields {asked}")
            return _capability.mechanism_grid(
                geometry,
                asked,
                {**given, **task_axes},
                inputs=mechanism_inputs(inputs),
                constraint=constraint,
                normalize_over=normalize_over,
                threads=threads,
            )
        if isinstance(out, ManipulabilityGrid):
            raise TypeError("out: a Mechanism's grid takes a MechanismGrid or a mapping of arrays")
        return _mechanism_grid(
            geometry, constraint, normalize_over, inputs, threads, out, {**given, **task_axes}
        )
    if task_axes:
        raise TypeError(
            f"manipulability_grid() got an unexpected keyword argument {next(iter(task_axes))!r}"
        )
    geo = check_geometry(geometry)
    asked = _capability_asked(fields)
    if asked:
        for name, value in (
            ("l5='best' or an l5 axis", None if l5 is None or np.ndim(l5) == 0 else l5),
            ("progress", progress),
            ("ranges", ranges),
            ("out", out),
        ):
            if value is not None:
                raise ValueError(f"{name}: not with the capability fields {asked}")
        return _with_capability(
            geo,
            fields,
            asked,
            z,
            roll,
            pitch,
            yaw,
            l5,
            constraint,
            normalize_over,
            inputs,
            threads,
            max_bytes,
        )
    best = isinstance(l5, str)
    if best and l5 != "best":
        raise ValueError(f"l5 must be a number, a 1-D array, 'best' or None, got {l5!r}")
    l5_axis = None if l5 is None or best else _l5_axis(l5)
    axes = workspace_axes(z, roll, pitch, yaw)
    limit = _byte_limit(max_bytes)
    if progress is not None and not callable(progress):
        raise TypeError("progress must be callable as progress(done, total)")
    buffers = None if out is None else out_arrays(out, FIELDS, ManipulabilityGrid)
    if buffers is not None:
        fields = _fields_of_out(fields, buffers)
    try:
        d = _casing.manipulability_grid(
            geo.native(),
            axes["z"],
            axes["roll"],
            axes["pitch"],
            axes["yaw"],
            l5_axis,
            constraint,
            normalize_over,
            cast(Inputs, inputs),
            objective if best else None,
            samples,
            fields,
            threads,
            chunk,
            limit,
            progress,
            check_ranges(ranges),
            buffers,
        )
    except ValueError as exc:
        hinted = with_unit_hint(exc, axes)
        if hinted is exc:
            raise
        raise hinted from None
    return ManipulabilityGrid(
        **axes,
        trans=PartGrid(**d["trans"]),
        rot=PartGrid(**d["rot"]),
        lengths=d.get("lengths"),
        reachable=d.get("reachable"),
        singular=d.get("singular"),
        constraint=constraint,
        normalize_over=normalize_over,
        l5=l5_axis,
        best_l5=d.get("best_l5"),
        inputs=inputs,
        objective=objective if best else None,
        geometry=geo,
        capability=None,
    )


def mechanism_fields(fields: object) -> list[str]:
    """The capability fields among a Mechanism grid's ``fields`` (its
    measures are computed whatever ``fields`` says); TypeError or
    ValueError naming ``fields`` for anything but a sequence of known names."""
    if fields is None:
        return []
    if isinstance(fields, str) or not isinstance(fields, Sequence):
        raise TypeError(f"fields must be a sequence of field names, got {short_repr(fields)}")
    for f in fields:
        if not isinstance(f, str) or (f not in FIELDS and f not in CAPABILITY_FIELDS):
            raise ValueError(
                f"fields: unknown field {short_repr(f)}; expected some of "
                f"{', '.join(FIELDS + CAPABILITY_FIELDS)}"
            )
    return [f for f in fields if f in CAPABILITY_FIELDS]


def _mechanism_grid(
    machine: Mechanism,
    constraint: str,
    normalize_over: str,
    inputs: str,
    threads: int | None,
    out: Mapping[str, NDArray[Any]] | MechanismGrid | None,
    axes: Mapping[str, ArrayLike],
) -> MechanismGrid:
    """A Mechanism's grid; ``out=``'s arrays (every field of
    ``casing.mechanism.GRID_FIELDS``, of the grid's shape and the field's
    tail) checked before the grid is computed, then filled with it."""
    buffers = None
    if out is not None:
        given = mechanism_axes(machine, axes)
        shape = tuple(len(a) for a in given.values())
        buffers = checked_out(
            out,
            MECHANISM_GRID_FIELDS,
            MechanismGrid,
            "the grid",
            {},
            field_shapes(machine, "grid", shape),
        )
        axes = given
    grid = _mechanism_module.manipulability_grid(
        machine,
        constraint=constraint,
        normalize_over=normalize_over,
        inputs=mechanism_inputs(inputs),
        threads=threads,
        **axes,
    )
    if buffers is None:
        return grid
    d = grid.buffers()
    fill_out(buffers, d)
    return cast(MechanismGrid, with_buffers(grid, d))


def _capability_asked(fields: object) -> list[str]:
    """The capability fields among ``fields`` (a sequence of names)."""
    if fields is None or isinstance(fields, str) or not isinstance(fields, Sequence):
        return []
    return [f for f in fields if isinstance(f, str) and f in CAPABILITY_FIELDS]


def _with_capability(
    geo: Geometry,
    fields: Sequence[str] | None,
    asked: list[str],
    z: ArrayLike | None,
    roll: ArrayLike | None,
    pitch: ArrayLike | None,
    yaw: ArrayLike | None,
    l5: ArrayLike | str | None,
    constraint: str,
    normalize_over: str,
    inputs: str,
    threads: int | None,
    max_bytes: object,
) -> ManipulabilityGrid:
    """The grid with capability fields: one native pass of the general
    kernel over the oscillator as a Mechanism (the same measures, bit for
    bit), the measure fields asked for kept."""
    assert fields is not None
    unknown = [f for f in fields if f not in FIELDS and f not in CAPABILITY_FIELDS]
    if unknown:
        raise ValueError(
            f"unknown field {short_repr(unknown[0])}; expected some of "
            f"{', '.join(FIELDS + CAPABILITY_FIELDS)}"
        )
    if inputs not in ("fixed-l5", "with-l5"):
        raise ValueError(f"inputs must be one of 'fixed-l5', 'with-l5'; got {short_repr(inputs)}")
    if inputs == "with-l5" and geo.l5 is None:
        raise ValueError("inputs='with-l5' needs a geometry with an l5")
    at = None if l5 is None else float(as_real("l5", l5))
    if at is not None and geo.l5 is None:
        raise ValueError("l5: the geometry has no l5")
    axes = workspace_axes(z, roll, pitch, yaw)
    machine = _capability.oscillator_mechanism(geo, at)
    plan = _capability.check_fields(asked, machine)
    inp = mechanism_inputs(inputs)
    opts = _capability.spec(machine, inputs=inp, what="the grid's capability fields", **plan)
    limit = _byte_limit(max_bytes)
    poses = int(np.prod([len(a) for a in axes.values()]))
    per_pose = grid_bytes_per_pose(None, "all") + 8 * (2 * len(plan["named"]) + 2 + 6)
    if limit is not None and poses * per_pose > limit:
        raise MemoryError(
            f"the grid of {poses:,} poses with capability fields needs about "
            f"{poses * per_pose:,} bytes, more than max_bytes={limit:,}"
        )
    try:
        d = _capability.grid(
            machine, list(axes.values()), opts, inp, constraint, normalize_over, threads
        )
    except ValueError as exc:
        hinted = with_unit_hint(exc, axes)
        if hinted is exc:
            raise
        raise hinted from None

    def kept(name: str) -> Any:
        return d[name] if name in fields else None

    def part(p: str) -> PartGrid:
        found = {f: kept(f"{p}.{f}") for f in PART_FIELDS}
        vol, iso = d[f"{p}.volume"], d[f"{p}.isotropy"]
        inside = ~np.isnan(d[f"{p}.volume_norm"])
        ranges: dict[str, Any] = {"volume_range": None, "isotropy_range": None}
        if np.any(inside):
            ranges = {
                "volume_range": (float(np.min(vol[inside])), float(np.max(vol[inside]))),
                "isotropy_range": (float(np.min(iso[inside])), float(np.max(iso[inside]))),
            }
        return PartGrid(**found, **ranges)

    return ManipulabilityGrid(
        z=axes["z"],
        roll=axes["roll"],
        pitch=axes["pitch"],
        yaw=axes["yaw"],
        trans=part("trans"),
        rot=part("rot"),
        lengths=kept("lengths"),
        reachable=kept("reachable"),
        singular=kept("singular"),
        constraint=constraint,
        normalize_over=normalize_over,
        l5=None if l5 is None else np.array(at),
        inputs=inputs,
        objective=None,
        geometry=geo,
        capability=_capability.named_fields(d, plan["named"], asked),
    )


def _fields_of_out(
    fields: Sequence[str] | None, buffers: Mapping[str, NDArray[Any]]
) -> Sequence[str]:
    """``fields=`` given ``out=``: out's names, or the same names (a
    ``fields`` that is not a sequence of names is left for the usual check)."""
    if fields is None:
        return list(buffers)
    names = fields if isinstance(fields, Sequence) and not isinstance(fields, str) else None
    if names is not None and all(isinstance(f, str) for f in names):
        if set(names) != set(buffers):
            raise ValueError(
                "out must hold exactly the fields computed: "
                f"fields {sorted(names)}, out {sorted(buffers)}"
            )
    return fields


def _given(a: NDArray[np.float64] | None) -> NDArray[np.float64]:
    if a is None:  # pragma: no cover - checked by the caller
        raise ValueError("a field summary() needs is missing")
    return a


def check_ranges(ranges: object) -> Ranges | None:
    """``ranges=`` as two 4-tuples of floats (or None); TypeError or
    ValueError naming ``ranges`` otherwise (the values are checked natively)."""
    if ranges is None:
        return None
    try:
        a = np.asarray(ranges, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(
            f"ranges must be two (Mev_min, Mev_max, iso_min, iso_max) tuples, got "
            f"{short_repr(ranges)}"
        ) from None
    if a.shape != (2, 4):
        raise ValueError(
            f"ranges must have shape (2, 4): (Mev_min, Mev_max, iso_min, iso_max) of trans and "
            f"rot, got shape {a.shape}"
        )
    t, r = (tuple(float(x) for x in row) for row in a)
    return ((t[0], t[1], t[2], t[3]), (r[0], r[1], r[2], r[3]))


def _l5_axis(value: ArrayLike) -> NDArray[np.float64]:
    a = as_real("l5", value)
    if a.ndim > 1:
        raise ValueError(f"l5 must be a scalar, a 1-D array or 'best', got shape {a.shape}")
    out = np.array(a, dtype=np.float64)
    out.setflags(write=False)
    return out
