"""The grid data of an interactive page, packed compactly (``casing.plot.explore``).

Every field is stored as one ``uint16`` code per pose, quantised linearly
between the field's finite minimum and maximum over the grid (``LEVELS``
steps; ``NAN_CODE`` for NaN): a value is read back as ``lo + code * step``,
within half a step, ``(max - min) / 131068``, of the grid's float64 value:
far below what a colour map shows, and below the fifth significant digit
of the readout for values above a tenth of the range. Integer fields (the
binding actuator) are stored exactly. The flags ``reachable`` and
``singular`` are one ``uint8`` per pose (bit 0, bit 1). Bokeh gzips every
array before base64-encoding it into the page, so smooth fields take less
than the bound of ``casing.plot.page.page_bytes``.

The capability fields (``CAPABILITY_FIELDS``: torque, push and pull in kN·m
and kN, stiffness in MN/m and MN·m/rad, the limit margin in %, the binding
actuator or limit by name) are offered when the grid has them
(``manipulability_grid(..., fields=[..., "torque", ...])``); their maps hatch
the poses outside a stroke limit, as every map of the page does (the page
packs that one flag), not those past a joint or clearance limit.

Nothing here imports bokeh.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from casing.capability_mechanism import labels_of
from casing.geometry import NEUTRAL_POSE
from casing.grid import ManipulabilityGrid
from casing.mechanism import MechanismGrid
from casing.plot.explore_mechanism import mechanism_field

#: Codes of a quantised value: ``0 .. LEVELS``; ``NAN_CODE`` stands for NaN.
LEVELS = 65534
NAN_CODE = 65535

#: The page's axes, in the grid's order, with their display unit and the
#: factor from the grid's SI value to it.
AXIS_UNITS: dict[str, tuple[str, float]] = {
    "x": ("m", 1.0),  # a mechanism's task coordinates (MechanismGrid)
    "y": ("m", 1.0),
    "z": ("m", 1.0),
    "roll": ("°", 180.0 / np.pi),
    "pitch": ("°", 180.0 / np.pi),
    "yaw": ("°", 180.0 / np.pi),
    "l5": ("m", 1.0),
}
_NEUTRAL = dict(zip(("z", "roll", "pitch", "yaw"), NEUTRAL_POSE, strict=True))


@dataclass(frozen=True)
class FieldSpec:
    """One field a page can show.

    Attributes
    ----------
    key : str
        The grid's name (``"rot.index"``, ``"trans.sigma3"``, ``"stroke_margin"``).
    label : str
        What the page calls it.
    unit : str
        Its display unit (``"1"`` when dimensionless).
    factor : float
        From the grid's SI value to the display unit (1000 for mm).
    """

    key: str
    label: str
    unit: str
    factor: float = 1.0


#: The measures a grid page shows (those the grid has), in the menu's order.
MEASURE_FIELDS: tuple[FieldSpec, ...] = (
    FieldSpec("rot.index", "M_R = Π·Ω (rotational index)", "1"),
    FieldSpec("trans.index", "M_T = Π·Ω (translational index)", "1"),
    FieldSpec("rot.volume", "rotational ellipsoid volume Mev", "rad³/s³"),
    FieldSpec("trans.volume", "translational ellipsoid volume Mev", "m³/s³"),
    FieldSpec("rot.isotropy", "rotational isotropy σ3/σ1", "1"),
    FieldSpec("trans.isotropy", "translational isotropy σ3/σ1", "1"),
    FieldSpec("rot.sigma3", "rotational σ3 (slowest direction)", "rad/s"),
    FieldSpec("trans.sigma3", "translational σ3 (slowest direction)", "m/s"),
    FieldSpec("stroke_margin", "least stroke margin", "mm", 1000.0),
    FieldSpec("stroke_binding", "binding stroke limit (actuator)", ""),
    FieldSpec("best_l5", "best l5", "m"),
)
#: What the machine delivers, shown when the grid has it (its capability
#: fields: ``manipulability_grid(..., fields=[..., "torque", ...])``).
CAPABILITY_FIELDS: tuple[FieldSpec, ...] = (
    FieldSpec("torque", "torque held in both senses", "kN·m", 1e-3),
    FieldSpec("push", "push capability", "kN", 1e-3),
    FieldSpec("pull", "pull capability", "kN", 1e-3),
    FieldSpec("torque_binding", "actuator binding the torque", ""),
    FieldSpec("push_binding", "actuator binding the push", ""),
    FieldSpec("pull_binding", "actuator binding the pull", ""),
    FieldSpec("trans_stiffness", "smallest stiffness against a force", "MN/m", 1e-6),
    FieldSpec("rot_stiffness", "smallest stiffness against a torque", "MN·m/rad", 1e-6),
    FieldSpec("limit_margin", "least margin to a limit (stroke, joint, clearance)", "%", 100.0),
    FieldSpec("limit_binding", "limit of least margin", ""),
)
#: Every field a grid page shows (those the grid has), in the menu's order.
GRID_FIELDS: tuple[FieldSpec, ...] = MEASURE_FIELDS + CAPABILITY_FIELDS
FIELD_KEYS: tuple[str, ...] = tuple(f.key for f in GRID_FIELDS)
_CAPABILITY_KEYS = frozenset(f.key for f in CAPABILITY_FIELDS)


def field_values(grid: ManipulabilityGrid | MechanismGrid, key: str) -> NDArray[Any] | None:
    """The grid's array of the page field ``key`` (None if the grid lacks it)."""
    if key in _CAPABILITY_KEYS:
        return (grid.capability or {}).get(key)
    if isinstance(grid, MechanismGrid):
        return mechanism_field(grid, key)
    if key in ("stroke_margin", "stroke_binding"):
        if grid.lengths is None or grid.geometry is None:
            return None
        limits = grid.stroke_limits()
        return limits.margin if key == "stroke_margin" else limits.binding
    if key == "best_l5":
        return grid.best_l5
    part, _, name = key.partition(".")
    pg = getattr(grid, part)
    if name == "sigma3":
        sv = pg.singular_values
        return None if sv is None else sv[..., 2]
    value: NDArray[Any] | None = getattr(pg, name)
    return value


def actuator_names(grid: ManipulabilityGrid | MechanismGrid) -> tuple[str, ...]:
    """The actuators ``stroke_binding`` indexes (``StrokeLimits.names``; a
    mechanism's legs)."""
    if isinstance(grid, MechanismGrid):
        return () if grid.machine is None else grid.machine.names
    return grid.stroke_limits().names


def categories(grid: ManipulabilityGrid | MechanismGrid, key: str) -> list[str] | None:
    """The names an integer page field's values index (None for a real
    field): the actuators of ``stroke_binding``; the inputs of a capability
    ``_binding`` field (the geometry's actuators, and l5 with
    ``inputs="with-l5"``; a mechanism's legs, and its guide when one was an
    input); the limits of ``limit_binding`` (each actuator's stroke, its
    base and platform joints, the clearance)."""
    if key == "stroke_binding":
        return list(actuator_names(grid))
    if key not in _CAPABILITY_KEYS or not key.endswith("_binding"):
        return None
    if isinstance(grid, MechanismGrid):
        names: tuple[str, ...] = () if grid.machine is None else grid.machine.names
        if key == "limit_binding":
            return list(labels_of(names))
        values = (grid.capability or {}).get(key)
        beyond = values is not None and values.size and int(values.max()) >= len(names)
        return [*names, "guide"] if beyond else list(names)
    names = ("l1", "l2", "l3", "l4") if grid.geometry is None else grid.geometry.names
    if key == "limit_binding":
        return list(labels_of(names))
    return [*names, "l5"] if grid.inputs == "with-l5" else list(names)


def page_field_count(with_capability: bool) -> int:
    """The most fields a page of a grid holds: the measures, and the
    capability fields when its grid has them."""
    return len(GRID_FIELDS) if with_capability else len(MEASURE_FIELDS)


def grid_axes(grid: ManipulabilityGrid | MechanismGrid) -> dict[str, NDArray[np.float64]]:
    """The grid's axes in order (m, rad): z, roll, pitch, yaw and an l5
    axis; a mechanism's task coordinates."""
    if isinstance(grid, MechanismGrid):
        return {n: np.asarray(a, dtype=np.float64) for n, a in grid.axes.items()}
    axes = {name: np.asarray(getattr(grid, name), dtype=np.float64) for name in _NEUTRAL}
    if grid.l5 is not None and grid.l5.ndim == 1:
        axes["l5"] = np.asarray(grid.l5, dtype=np.float64)
    return axes


@dataclass(frozen=True)
class Quantised:
    """A field's codes and how to read them back: ``lo + code * step``
    (``NAN_CODE`` for NaN), in the grid's SI unit."""

    codes: NDArray[np.uint16]
    lo: float
    step: float


def quantise(values: NDArray[Any]) -> Quantised:
    """``values`` (any shape) as ``uint16`` codes, flattened in C order.

    Integer arrays are stored exactly (``step`` 1, negative values as NaN);
    real arrays linearly over their finite range (module docs).
    """
    v = np.asarray(values).ravel()
    if v.dtype.kind in "iub":
        ints = v.astype(np.int64)
        ok = ints >= 0
        if ok.any() and int(ints[ok].max()) >= NAN_CODE:
            raise ValueError("integer field values must be below 65535")
        codes = np.where(ok, ints, NAN_CODE).astype(np.uint16)
        return Quantised(codes, 0.0, 1.0)
    x = v.astype(np.float64)
    finite = np.isfinite(x)
    if not finite.any():
        return Quantised(np.full(x.shape, NAN_CODE, np.uint16), 0.0, 0.0)
    lo, hi = float(x[finite].min()), float(x[finite].max())
    step = (hi - lo) / LEVELS
    codes = np.full(x.shape, NAN_CODE, np.uint16)
    if step > 0:
        codes[finite] = np.rint((x[finite] - lo) / step).astype(np.uint16)
    else:
        codes[finite] = 0
    return Quantised(codes, lo, step)


def dequantise(q: Quantised) -> NDArray[np.float64]:
    """The values ``q`` stands for (NaN for ``NAN_CODE``)."""
    out = q.lo + q.codes.astype(np.float64) * q.step
    out[q.codes == NAN_CODE] = np.nan
    return out


def flags(grid: ManipulabilityGrid | MechanismGrid) -> NDArray[np.uint8]:
    """``reachable`` (bit 0; set everywhere when the grid lacks it) and
    ``singular`` (bit 1), one byte per pose in C order."""
    n = int(np.prod(grid.shape))
    reach = np.ones(n, bool) if grid.reachable is None else np.asarray(grid.reachable).ravel()
    sing = np.zeros(n, bool) if grid.singular is None else np.asarray(grid.singular).ravel()
    return (reach.astype(np.uint8) | (sing.astype(np.uint8) << 1)).astype(np.uint8)


def start_index(
    axes: Mapping[str, NDArray[np.float64]], at: Mapping[str, float] | None
) -> dict[str, int]:
    """The index each slider starts at: nearest to ``at[name]`` (m, rad),
    else to the neutral pose (the middle of an l5 axis)."""
    given = dict(at or {})
    unknown = sorted(set(given) - set(axes))
    if unknown:
        raise ValueError(f"at: {unknown[0]!r} is not an axis of the grid ({', '.join(axes)})")
    out = {}
    for name, values in axes.items():
        want = given.get(name, _NEUTRAL.get(name))
        if want is None:
            out[name] = len(values) // 2
        else:
            out[name] = int(np.argmin(np.abs(values - float(want))))
    return out
