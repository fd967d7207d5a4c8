"""The casing oscillator's geometry (docs/model.md) and its TOML file format.

A geometry file holds four ``[[actuator]]`` tables, in the order l1..l4::

    # casing oscillator geometry; metres and metres per second
    [[actuator]]
    name = "l1"                 # optional
    base = [1.5, 0.0, 0.3]      # B_i, base frame (m)
    platform = [0.9, 0.6, 0.0]  # b_i, upper-plate frame (m)
    stroke = [0.65, 1.45]       # [min_length, max_length] (m)
    max_rate = 0.10             # maximum rate, the weight w_i (m/s)

and, for a machine whose shared base joint of l1 and l4 is carried by the
fifth actuator l5, one ``[l5]`` table::

    [l5]
    anchor = [1.5, 0.0, 0.0]     # A, the guide's fixed point, base frame (m)
    direction = [0.0, 0.0, 1.0]  # u, the guide's unit direction, base frame
    stroke = [0.15, 0.45]        # [l5_min, l5_max] (m), E = A + l5 u
    max_rate = 0.05              # w5 (m/s)

The base points of l1 and l4 are then the joint at mid-stroke.

What the machine delivers (docs/model.md, "What the machine delivers")
needs six optional keys per actuator, each given for every actuator or for
none::

    max_force = [2.5e6, 1.4e6]     # [push, pull] force magnitudes (N)
    stiffness = 4.0e8              # axial stiffness (N/m)
    joint_limits = [0.6, 0.6]      # cone half-angles [base, platform] (rad)
    leg_diameter = 0.3             # the cylinder's outer diameter (m)
    base_axes = [0.0, 0.0, 1.0]    # the base joint's cone axis, base frame
    platform_axes = [0.0, 0.0, 1.0]  # the platform joint's, upper-plate frame

and two optional keys of ``[l5]``: ``max_force = [push, pull]`` (N) and
``stiffness`` (N/m). Files without them read as before.

The machine's neutral pose, where ``casing report`` draws its maps,
ellipsoids and l5 study, is an optional ``[neutral]`` table of some of the
four pose coordinates (m, rad)::

    [neutral]
    z = 1.2        # height of C (m)
    pitch = 0.0    # rad; roll, yaw likewise

An axis it does not name is at the middle of the report's workspace axis;
``casing report --at`` overrides it axis by axis (``casing.report.slices``).
"""

from __future__ import annotations

import html
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import (
    TILT_SUSPECT,
    TURN_SUSPECT,
    as_real,
    check_angle,
    check_length,
    parse_toml,
    short_repr,
)

#: The neutral pose ``(z, roll, pitch, yaw) = (0.8 m, 0, 0, 0)``, the middle
#: of the default workspace (defined in the Rust core).
NEUTRAL_POSE: tuple[float, float, float, float] = _casing.NEUTRAL_POSE

#: The largest geometry file :meth:`Geometry.from_file` reads (bytes); a
#: geometry file is well under a kilobyte.
MAX_FILE_BYTES = 1 << 20

_SHAPES = {"base": (4, 3), "platform": (4, 3), "stroke": (4, 2), "max_rate": (4,)}
_L5_SHAPES = {"anchor": (3,), "direction": (3,), "stroke": (2,)}
#: The optional actuator data: per field its shape, unit and the open or
#: closed interval its values must lie in ``(low, high, low_open, high_open)``.
_EXTRA: dict[str, tuple[tuple[int, ...], str, tuple[float, float, bool, bool]]] = {
    "max_force": ((4, 2), "N", (0.0, np.inf, False, True)),
    "stiffness": ((4,), "N/m", (0.0, np.inf, True, True)),
    "joint_limits": ((4, 2), "rad", (0.0, np.pi, True, False)),
    "leg_diameter": ((4,), "m", (0.0, np.inf, False, True)),
    "base_axes": ((4, 3), "", (-np.inf, np.inf, True, True)),
    "platform_axes": ((4, 3), "", (-np.inf, np.inf, True, True)),
}
_L5_EXTRA: dict[str, tuple[tuple[int, ...], str, tuple[float, float, bool, bool]]] = {
    "max_force": ((2,), "N", (0.0, np.inf, False, True)),
    "stiffness": ((), "N/m", (0.0, np.inf, True, True)),
}


def read_text_file(path: str | os.PathLike[str], what: str) -> tuple[Path, str]:
    """The path and text of a UTF-8 file of at most ``MAX_FILE_BYTES``
    (``what``: the kind of file, for the messages), as every machine-file
    reader takes it.

    Raises
    ------
    TypeError
        ``path`` not a path.
    ValueError
        Larger than ``MAX_FILE_BYTES`` or not UTF-8 (the message names the file).
    OSError
        The file cannot be read.
    """
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"path must be a str or os.PathLike, got {type(path).__name__}")
    p = Path(path)
    with p.open("rb") as f:
        data = f.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise ValueError(f"{p}: larger than {MAX_FILE_BYTES} bytes; not a {what}")
    try:
        return p, data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{p}: not UTF-8 text: {exc}") from None


def _frozen(
    name: str, value: ArrayLike, shape: tuple[int, ...] | None = None, *, broadcast: bool = False
) -> NDArray[np.float64]:
    """``value`` as a read-only float64 copy of shape ``shape`` (default the
    geometry field's). With ``broadcast``, a value of a shape that NumPy
    broadcasts to it (a scalar, one row for every actuator) is repeated."""
    arr = np.array(as_real(name, value), dtype=np.float64, copy=True)
    want = _SHAPES[name] if shape is None else shape
    if broadcast and arr.shape != want and arr.ndim < len(want):
        try:
            arr = np.array(np.broadcast_to(arr, want))
        except ValueError:
            pass
    if arr.shape != want:
        hint = " (or one that broadcasts to it)" if broadcast else ""
        raise ValueError(f"{name} must have shape {want}{hint}, got {arr.shape}")
    arr.setflags(write=False)
    return arr


def _optional(
    name: str,
    value: ArrayLike | None,
    spec: tuple[tuple[int, ...], str, tuple[float, float, bool, bool]],
) -> NDArray[np.float64] | None:
    """An optional actuator field (``_EXTRA``): None, or a read-only float64
    array of its shape (broadcast from a smaller one), every value finite
    and in its interval; errors name ``name`` and the index."""
    if value is None:
        return None
    shape, unit, (low, high, low_open, high_open) = spec
    arr = _frozen(name, value, shape, broadcast=True) if shape else _scalar(name, value)
    for index in np.ndindex(*arr.shape):
        x = float(arr[index])
        where = f"{name}[{', '.join(map(str, index))}]" if index else name
        if not np.isfinite(x):
            raise ValueError(f"{where} is {x}; it must be finite")
        below = x <= low if low_open else x < low
        above = x >= high if high_open else x > high
        if below or above:
            lo, hi = ("(" if low_open else "["), (")" if high_open else "]")
            raise ValueError(f"{where} is {x} {unit}; it must be in {lo}{low:g}, {high:g}{hi}")
    return arr


def _scalar(name: str, value: ArrayLike) -> NDArray[np.float64]:
    arr = np.array(as_real(name, value), dtype=np.float64, copy=True)
    if arr.shape != ():
        raise ValueError(f"{name} must be a number, got shape {arr.shape}")
    arr.setflags(write=False)
    return arr


def _same(a: NDArray[np.float64] | None, b: NDArray[np.float64] | None) -> bool:
    return (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))


def missing(what: str, field: str, owner: str = "Geometry") -> ValueError:
    """The error of a function that needs an optional field the geometry lacks."""
    return ValueError(
        f"{what} needs the geometry's {field}, which it does not have: "
        f"give {owner}(..., {field.rpartition('.')[2]}=...) or the key in its file"
    )


@dataclass(frozen=True, eq=False, init=False)
class L5:
    """The redundant actuator l5 (docs/model.md). Immutable.

    The shared base joint E of l1 and l4 slides on a straight guide through
    the fixed point A of the lower plate: ``E(l5) = A + l5 u``.

    Parameters
    ----------
    anchor : array_like, shape (3,)
        A, the guide's fixed point in the base frame (m).
    direction : array_like, shape (3,)
        u, the guide's direction in the base frame: a unit vector (to 1e-9),
        used as given.
    stroke : array_like, shape (2,)
        ``(l5_min, l5_max)`` (m), ``min < max``.
    max_rate : float
        The maximum rate ``w5`` (m/s), positive.
    max_force : array_like, shape (2,), optional
        The guide actuator's ``(push, pull)`` force magnitudes (N), at least
        0: push drives the joint along ``+u``. Needed for force capability
        and load factors with ``inputs="with-l5"``.
    stiffness : float, optional
        Its axial stiffness (N/m), positive; for the task stiffness with
        ``inputs="with-l5"``.

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite value, a direction that is not a unit
        vector, ``min >= max`` or a non-positive rate; the message names the
        field (``l5.direction``, ...).
    """

    anchor: NDArray[np.float64]
    direction: NDArray[np.float64]
    stroke: NDArray[np.float64]
    max_rate: float
    max_force: NDArray[np.float64] | None
    stiffness: float | None

    def __init__(
        self,
        anchor: ArrayLike,
        direction: ArrayLike,
        stroke: ArrayLike,
        max_rate: float,
        *,
        max_force: ArrayLike | None = None,
        stiffness: float | None = None,
    ) -> None:
        given = {"anchor": anchor, "direction": direction, "stroke": stroke}
        for name, value in given.items():
            object.__setattr__(self, name, _frozen(f"l5.{name}", value, _L5_SHAPES[name]))
        rate = as_real("l5.max_rate", max_rate)
        if rate.shape != ():
            raise ValueError(f"l5.max_rate must be a number, got shape {rate.shape}")
        object.__setattr__(self, "max_rate", float(rate))
        force = _optional("l5.max_force", max_force, _L5_EXTRA["max_force"])
        object.__setattr__(self, "max_force", force)
        k = _optional("l5.stiffness", stiffness, _L5_EXTRA["stiffness"])
        object.__setattr__(self, "stiffness", None if k is None else float(k))
        _casing.validate_l5(self.arrays())
        for name in ("anchor", "stroke"):
            check_length(f"l5.{name}", getattr(self, name))

    def arrays(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], float]:
        """``(anchor, direction, stroke, max_rate)``, as the native functions take them."""
        return (self.anchor, self.direction, self.stroke, self.max_rate)

    @property
    def mid(self) -> float:
        """Mid-stroke ``(l5_min + l5_max) / 2`` (m): the l5 of every call that gives none."""
        return float((self.stroke[0] + self.stroke[1]) / 2.0)

    def joint(self, l5: ArrayLike) -> NDArray[np.float64]:
        """The joint ``E(l5) = A + l5 u`` (m, base frame), shape ``np.shape(l5) + (3,)``."""
        x = as_real("l5", l5)
        return self.anchor + x[..., None] * self.direction

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, L5):
            return NotImplemented
        arrays = zip(self.arrays()[:3], other.arrays()[:3], strict=True)
        same = all(np.array_equal(a, b) for a, b in arrays) and self.max_rate == other.max_rate
        return same and _same(self.max_force, other.max_force) and self.stiffness == other.stiffness

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"L5(anchor={self.anchor.tolist()}, direction={self.direction.tolist()}, "
            f"stroke={self.stroke.tolist()}, max_rate={self.max_rate}"
            + ("" if self.max_force is None else f", max_force={self.max_force.tolist()}")
            + ("" if self.stiffness is None else f", stiffness={self.stiffness}")
            + ")"
        )


@dataclass(frozen=True, eq=False, init=False)
class Geometry:
    """A validated oscillator geometry (docs/model.md). Immutable.

    Parameters
    ----------
    base : array_like, shape (4, 3)
        Base points ``B_i`` in the base frame (m).
    platform : array_like, shape (4, 3)
        Platform points ``b_i`` in the upper-plate frame (m).
    stroke : array_like, shape (4, 2) or (2,)
        ``(min_length, max_length)`` per actuator (m), ``0 <= min < max``;
        one ``(2,)`` pair is every actuator's.
    max_rate : array_like, shape (4,) or scalar
        Maximum actuator rates (m/s), positive; the weights ``w_i`` of the
        manipulability measures. A scalar is every actuator's.
    l5 : L5, optional
        The fifth actuator carrying the shared base joint of l1 and l4. Their
        base points ``base[0]`` and ``base[3]`` must then be the joint at
        mid-stroke, ``l5.joint(l5.mid)`` (to 1e-9 m); every computation uses
        ``B_1 = B_4 = E(l5)``, with l5 at mid-stroke unless given. Without
        it, the base points are fixed (the machine the paper analyses).
    names : sequence of 4 str, optional
        The actuators' names (default ``("l1", "l2", "l3", "l4")``), kept
        by ``to_toml`` and shown in reprs, tables and ``grid.nc``. Labels
        only: two geometries that differ only in names are equal.
    max_force : array_like, shape (4, 2) or (2,), optional
        Per actuator the ``(push, pull)`` force magnitudes (N), at least 0:
        push extends it, pull retracts it (a hydraulic cylinder pushes with
        its bore and pulls with its annulus, see :func:`cylinder`); one pair
        is every actuator's. Needed by ``casing.force_capability`` and
        ``casing.load_factor``.
    stiffness : array_like, shape (4,) or scalar, optional
        Per actuator the axial stiffness (N/m), positive; for
        ``casing.stiffness``.
    joint_limits : array_like, shape (4, 2) or (2,), optional
        Per actuator the cone half-angles ``(base, platform)`` of its two
        passive joints (rad, in ``(0, π]``): the largest angle between the
        leg and the joint's axis (docs/model.md); for ``casing.limits``.
    leg_diameter : array_like, shape (4,) or scalar, optional
        Per actuator the outer diameter of the leg (m, at least 0), for the
        legs' clearance in ``casing.limits``.
    base_axes : array_like, shape (4, 3) or (3,), optional
        Per actuator the axis of its base joint's cone, in the base frame
        (any length but zero); default ``e_z``.
    platform_axes : array_like, shape (4, 3) or (3,), optional
        Per actuator the axis of its platform joint's cone, in the
        upper-plate frame (so it turns with the plate); default ``e_z``.
    neutral : mapping of str to float, optional
        The machine's neutral pose: values (m, rad) of some of ``z``,
        ``roll``, ``pitch``, ``yaw``, kept in the file's ``[neutral]``
        table (module docs). ``casing report`` draws its slice there; the
        axes not named are at the middle of the report's workspace. Read
        back as a dict in axis order; part of equality.

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite value, ``min >= max``, a
        non-positive rate, base points of l1 and l4 away from the l5
        joint, or a ``neutral`` naming another axis; the message names the
        field and the actuator.
    TypeError
        For a non-numeric dtype, or an ``l5`` that is not an :class:`L5`.
    """

    base: NDArray[np.float64]
    platform: NDArray[np.float64]
    stroke: NDArray[np.float64]
    max_rate: NDArray[np.float64]
    l5: L5 | None
    names: tuple[str, str, str, str]
    max_force: NDArray[np.float64] | None
    stiffness: NDArray[np.float64] | None
    joint_limits: NDArray[np.float64] | None
    leg_diameter: NDArray[np.float64] | None
    base_axes: NDArray[np.float64] | None
    platform_axes: NDArray[np.float64] | None
    #: ``neutral`` as ``(axis, value)`` pairs (a tuple, so that it pickles).
    _neutral_pose: tuple[tuple[str, float], ...] | None

    def __init__(
        self,
        base: ArrayLike,
        platform: ArrayLike,
        stroke: ArrayLike,
        max_rate: ArrayLike,
        l5: L5 | None = None,
        names: Sequence[str] | None = None,
        *,
        max_force: ArrayLike | None = None,
        stiffness: ArrayLike | None = None,
        joint_limits: ArrayLike | None = None,
        leg_diameter: ArrayLike | None = None,
        base_axes: ArrayLike | None = None,
        platform_axes: ArrayLike | None = None,
        neutral: Mapping[str, float] | None = None,
    ) -> None:
        given = {"base": base, "platform": platform, "stroke": stroke, "max_rate": max_rate}
        for name, value in given.items():
            broadcast = name in ("stroke", "max_rate")
            object.__setattr__(self, name, _frozen(name, value, broadcast=broadcast))
        if l5 is not None and not isinstance(l5, L5):
            raise TypeError(f"l5 must be a casing.L5 or None, got {type(l5).__name__}")
        object.__setattr__(self, "l5", l5)
        object.__setattr__(self, "names", _names(names))
        extra = {
            "max_force": max_force,
            "stiffness": stiffness,
            "joint_limits": joint_limits,
            "leg_diameter": leg_diameter,
        }
        extra["base_axes"] = base_axes
        extra["platform_axes"] = platform_axes
        for key, data in extra.items():
            arr = _optional(key, data, _EXTRA[key])
            if key.endswith("_axes") and arr is not None:
                zero = np.flatnonzero(np.all(arr == 0.0, axis=1))
                if zero.size:
                    raise ValueError(f"{key}[{zero[0]}] is zero; an axis needs a direction")
            object.__setattr__(self, key, arr)
        object.__setattr__(self, "_neutral_pose", _neutral(neutral))
        _casing.validate_geometry(self.native())
        for name in ("base", "platform", "stroke"):
            check_length(name, getattr(self, name))

    @property
    def neutral(self) -> dict[str, float] | None:
        """The neutral pose's values (m, rad) by axis, in axis order (a new
        dict), or None when the geometry gives none (``neutral=``)."""
        return None if self._neutral_pose is None else dict(self._neutral_pose)

    @classmethod
    def default(cls) -> Geometry:
        """The representative default geometry (casings of about 1.5–2 m; the
        table is in docs/model.md and defined once, in the Rust core), with
        its l5, whose mid-stroke is the fixed joint of the paper's machine."""
        d = dict(_casing.DEFAULT_GEOMETRY)
        l5 = d.pop("l5")
        return cls(**d, l5=L5(**l5))

    def arrays(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(base, platform, stroke, max_rate)``: the four actuators' arrays."""
        return (self.base, self.platform, self.stroke, self.max_rate)

    def native(
        self,
    ) -> tuple[
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
        NDArray[np.float64],
        tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], float] | None,
    ]:
        """``(*arrays(), l5.arrays() or None)``, what the native functions take."""
        return (*self.arrays(), None if self.l5 is None else self.l5.arrays())

    def without_l5(self) -> Geometry:
        """The same machine with l1 and l4 on a fixed joint (the ``base`` points)."""
        return Geometry(
            *self.arrays(), names=self.names, neutral=self.neutral, **self.actuator_data()
        )

    def actuator_data(self) -> dict[str, Any]:
        """The optional actuator data by keyword (``max_force``, ``stiffness``,
        ``joint_limits``, ``leg_diameter``, ``base_axes``, ``platform_axes``;
        None where not given), as the
        constructor takes it: ``Geometry(*g.arrays(), **g.actuator_data())``."""
        return {name: getattr(self, name) for name in _EXTRA}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Geometry):
            return NotImplemented
        same = all(np.array_equal(a, b) for a, b in zip(self.arrays(), other.arrays(), strict=True))
        data = all(_same(getattr(self, n), getattr(other, n)) for n in _EXTRA)
        same_l5 = self.l5 == other.l5
        return same and data and same_l5 and self._neutral_pose == other._neutral_pose

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        rows = ", ".join(
            f"{self.names[i]}: B={self.base[i].tolist()} b={self.platform[i].tolist()} "
            f"stroke={self.stroke[i].tolist()} max_rate={self.max_rate[i]}"
            + "".join(
                f" {n}={np.asarray(getattr(self, n)[i]).tolist()}"
                for n in _EXTRA
                if getattr(self, n) is not None
            )
            for i in range(4)
        )
        if self.l5 is not None:
            rows += f", l5: {self.l5!r}"
        if self.neutral is not None:
            rows += f", neutral: {self.neutral}"
        return f"Geometry({rows})"

    def _repr_html_(self) -> str:
        """The geometry as an HTML table (one row per actuator), for Jupyter."""

        def cells(values: list[str]) -> str:
            return "<tr>" + "".join(f"<td>{html.escape(v)}</td>" for v in values) + "</tr>"

        head = "<tr>" + "".join(
            f"<th>{h}</th>"
            for h in ("actuator", "B / A (m)", "b / u", "stroke (m)", "max rate (m/s)")
        )
        body = [
            cells(
                [
                    self.names[i],
                    str(self.base[i].tolist()),
                    str(self.platform[i].tolist()),
                    str(self.stroke[i].tolist()),
                    repr(float(self.max_rate[i])),
                ]
            )
            for i in range(4)
        ]
        if self.l5 is not None:
            x = self.l5
            body.append(
                cells(
                    [
                        "l5",
                        str(x.anchor.tolist()),
                        str(x.direction.tolist()),
                        str(x.stroke.tolist()),
                        repr(x.max_rate),
                    ]
                )
            )
        table = f"<table>{head}</tr>{''.join(body)}</table>"
        neutral = ""
        if self.neutral is not None:
            neutral = f"<p>neutral pose (m, rad): {html.escape(str(self.neutral))}</p>"
        return f"<div><strong>Geometry</strong>{table}{neutral}</div>"

    # ----------------------------------------------------------------- TOML

    def to_toml(self) -> str:
        """The geometry as TOML text (see the module docs); floats round-trip exactly.

        Written here rather than by tomli-w: tomli-w 1.x keeps the floats
        exact too (it writes ``repr``), but it puts every array element on a
        line of its own and writes no comments, so the file of the module
        docs would become some seventy lines without its units line.
        """
        out = ["# casing oscillator geometry; metres and metres per second"]
        if any(getattr(self, n) is not None for n in _EXTRA):
            out[0] += "; forces N, stiffnesses N/m, angles rad"
        for i in range(4):
            out += [
                "",
                "[[actuator]]",
                f"name = {_toml_string(self.names[i])}",
                f"base = {_toml_list(self.base[i])}",
                f"platform = {_toml_list(self.platform[i])}",
                f"stroke = {_toml_list(self.stroke[i])}",
                f"max_rate = {_toml_float(self.max_rate[i])}",
            ]
            for name in _EXTRA:
                value = getattr(self, name)
                if value is not None:
                    row = value[i]
                    text = _toml_list(row) if row.ndim else _toml_float(row)
                    out.append(f"{name} = {text}")
        if self.l5 is not None:
            out += ["", *_l5_to_toml(self.l5)]
        if self.neutral is not None:
            out += ["", "[neutral]  # the neutral pose (m, rad): casing report's slice"]
            out += [f"{k} = {_toml_float(v)}" for k, v in self.neutral.items()]
        return "\n".join(out) + "\n"

    def to_file(self, path: str | os.PathLike[str]) -> None:
        """Writes the geometry to a TOML file."""
        Path(path).write_text(self.to_toml(), encoding="utf-8")

    @classmethod
    def from_toml(cls, text: str, *, source: str = "<string>") -> Geometry:
        """Parses TOML text; errors name ``source`` and the offending key.

        Raises
        ------
        ValueError
            If the text is not valid TOML (nested too deeply included), or a
            key is missing or wrong; the message names the key, e.g.
            ``actuator[2].stroke``.
        TypeError
            If ``text`` is not a ``str``.
        """
        if not isinstance(text, str):
            raise TypeError(f"text must be a str of TOML, got {type(text).__name__}")
        return cls._from_mapping(parse_toml(text, source), source)

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Geometry:
        """Reads a TOML geometry file (see the module docs) of at most
        :data:`MAX_FILE_BYTES`.

        Raises
        ------
        ValueError
            If the file is larger than ``MAX_FILE_BYTES``, not UTF-8, not
            valid TOML, or a key is missing or wrong; the message names the
            file and the key, e.g. ``actuator[2].stroke``.
        TypeError
            If ``path`` is not a path.
        OSError
            If the file cannot be read.
        """
        p, text = read_text_file(path, "geometry file")
        return cls.from_toml(text, source=str(p))

    @classmethod
    def _from_mapping(cls, doc: dict[str, Any], source: str) -> Geometry:
        unknown = sorted(set(doc) - {"actuator", "l5", "neutral"})
        if unknown:
            raise ValueError(
                f"{source}: unknown key {unknown[0][:60]!r} "
                "(expected [[actuator]] tables, [l5] and [neutral])"
            )
        l5 = _l5_from_table(doc["l5"], source) if "l5" in doc else None
        neutral = _neutral_from_table(doc["neutral"], source) if "neutral" in doc else None
        acts = doc.get("actuator")
        if not isinstance(acts, list) or len(acts) != 4:
            if isinstance(acts, list):
                got = str(len(acts))
            elif isinstance(acts, dict):
                got = "one [actuator] table"
            else:
                got = "none" if acts is None else short_repr(acts)
            raise ValueError(f"{source}: actuator: expected 4 [[actuator]] tables, got {got}")
        fields: dict[str, list[Any]] = {k: [] for k in _SHAPES}
        names: list[str] = []
        for i, act in enumerate(acts):
            if not isinstance(act, dict):
                got = short_repr(act)
                raise ValueError(
                    f"{source}: actuator[{i}]: expected an [[actuator]] table, got {got}"
                )
            extra = sorted(set(act) - {"name", *_SHAPES, *_EXTRA})
            if extra:
                raise ValueError(f"{source}: actuator[{i}].{extra[0][:60]}: unknown key")
            name = act.get("name", f"l{i + 1}")
            if not isinstance(name, str):
                raise ValueError(f"{source}: actuator[{i}].name: expected a string")
            names.append(name)
            for key, n in (("base", 3), ("platform", 3), ("stroke", 2), ("max_rate", 0)):
                where = f"{source}: actuator[{i}].{key}"
                if key not in act:
                    raise ValueError(f"{where}: missing")
                fields[key].append(_number_list(where, act[key], n))
        data = _actuator_data(acts, source)
        try:
            arrays = {k: np.array(v, dtype=np.float64) for k, v in fields.items()}
            return cls(**arrays, l5=l5, names=names, neutral=neutral, **data)
        except ValueError as exc:
            raise ValueError(f"{source}: {_toml_key(str(exc))}") from None


def _actuator_data(acts: list[dict[str, Any]], source: str) -> dict[str, Any]:
    """The optional keys of the four ``[[actuator]]`` tables: each in every
    table or in none; errors name ``actuator[i].<key>``."""
    out: dict[str, Any] = {}
    for name, (shape, _, _) in _EXTRA.items():
        present = [name in act for act in acts]
        if not any(present):
            continue
        if not all(present):
            first = present.index(True)
            i = present.index(False)
            raise ValueError(
                f"{source}: actuator[{i}].{name}: missing (given for actuator[{first}]; "
                "give it for every actuator or for none)"
            )
        n = shape[1] if len(shape) > 1 else 0
        rows = [
            _number_list(f"{source}: actuator[{i}].{name}", a[name], n) for i, a in enumerate(acts)
        ]
        out[name] = np.array(rows, dtype=np.float64)
    return out


def _l5_from_table(table: object, source: str) -> L5:
    """The ``[l5]`` table of a geometry file; errors name ``l5.<key>``."""
    if not isinstance(table, dict):
        raise ValueError(f"{source}: l5: expected an [l5] table, got {short_repr(table)}")
    extra = sorted(set(table) - {*_L5_SHAPES, "max_rate", *_L5_EXTRA})
    if extra:
        raise ValueError(f"{source}: l5.{extra[0][:60]}: unknown key")
    values: dict[str, Any] = {}
    for key, (shape, _, _) in _L5_EXTRA.items():
        if key in table:
            values[key] = _number_list(f"{source}: l5.{key}", table[key], shape[0] if shape else 0)
    for key, n in (("anchor", 3), ("direction", 3), ("stroke", 2), ("max_rate", 0)):
        where = f"{source}: l5.{key}"
        if key not in table:
            raise ValueError(f"{where}: missing")
        values[key] = _number_list(where, table[key], n)
    try:
        return L5(**values)
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None


#: The pose coordinates of a neutral pose, in order, with their units.
_POSE_AXES = {"z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}


def _neutral(value: Mapping[str, float] | None) -> tuple[tuple[str, float], ...] | None:
    """``Geometry(neutral=...)``: None, or ``(axis, value)`` pairs of finite
    floats in axis order; a ``ValueError`` for another key or a non-finite value, a
    ``UnitWarning`` for a value plausible only in millimetres or degrees."""
    if value is None:
        return None
    if not isinstance(value, Mapping):
        raise TypeError(f"neutral must be a mapping of axis to value, got {type(value).__name__}")
    unknown = sorted(str(k) for k in value if k not in _POSE_AXES)
    if unknown:
        raise ValueError(
            f"neutral: {unknown[0][:60]!r} is not a pose coordinate ({', '.join(_POSE_AXES)})"
        )
    out: list[tuple[str, float]] = []
    for name in _POSE_AXES:
        if name not in value:
            continue
        x = as_real(f"neutral.{name}", value[name])
        if x.shape != ():
            raise ValueError(f"neutral.{name} must be a number, got shape {x.shape}")
        if not np.isfinite(x):
            raise ValueError(f"neutral.{name} is {float(x)}; it must be finite")
        if name == "z":
            check_length("neutral.z", x)
        else:
            check_angle(f"neutral.{name}", x, TURN_SUSPECT if name == "yaw" else TILT_SUSPECT)
        out.append((name, float(x)))
    return tuple(out)


def _neutral_from_table(table: object, source: str) -> dict[str, float]:
    """The ``[neutral]`` table of a geometry file; errors name ``neutral.<key>``."""
    if not isinstance(table, dict):
        raise ValueError(f"{source}: neutral: expected a [neutral] table, got {short_repr(table)}")
    extra = sorted(set(table) - set(_POSE_AXES))
    if extra:
        raise ValueError(
            f"{source}: neutral.{extra[0][:60]}: unknown key (z, roll, pitch or yaw, in m and rad)"
        )
    return {key: _number_list(f"{source}: neutral.{key}", v, 0) for key, v in table.items()}


def _l5_to_toml(l5: L5) -> list[str]:
    return [
        "[l5]",
        f"anchor = {_toml_list(l5.anchor)}",
        f"direction = {_toml_list(l5.direction)}",
        f"stroke = {_toml_list(l5.stroke)}",
        f"max_rate = {_toml_float(l5.max_rate)}",
        *([] if l5.max_force is None else [f"max_force = {_toml_list(l5.max_force)}"]),
        *([] if l5.stiffness is None else [f"stiffness = {_toml_float(l5.stiffness)}"]),
    ]


def _number_list(where: str, value: object, n: int) -> Any:
    def number(v: object) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where}: expected a number, got {short_repr(v)}")
        try:
            return float(v)
        except OverflowError:
            raise ValueError(f"{where}: {short_repr(v)} is too large for a float") from None

    if n == 0:
        return number(value)
    if not isinstance(value, list) or len(value) != n:
        raise ValueError(f"{where}: expected a list of {n} numbers, got {short_repr(value)}")
    return [number(v) for v in value]


def _toml_key(message: str) -> str:
    """Rewrites the core's ``stroke[2]: ...`` as ``actuator[2].stroke: ...``."""
    for key in (*_SHAPES, *_EXTRA):
        if message.startswith(f"{key}["):
            idx, _, rest = message[len(key) + 1 :].partition("]")
            actuator = idx.split(",")[0].strip()
            return f"actuator[{actuator}].{key}{rest}"
    return message


def _names(names: Sequence[str] | None) -> tuple[str, str, str, str]:
    """The four actuator names (default l1..l4), as a tuple of str."""
    if names is None:
        return ("l1", "l2", "l3", "l4")
    if isinstance(names, str) or len(names) != 4:
        raise ValueError(f"names must be a sequence of 4 strings, got {short_repr(names)}")
    for i, n in enumerate(names):
        if not isinstance(n, str):
            raise TypeError(f"names[{i}] must be a str, got {type(n).__name__}")
    return (names[0], names[1], names[2], names[3])


def _toml_string(s: str) -> str:
    """``s`` as a TOML basic string: quote, backslash and the control
    characters TOML forbids there (U+0000-U+001F but tab, U+007F) escaped."""
    out = []
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif (ord(ch) < 0x20 and ch != "\t") or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _toml_float(x: float) -> str:
    return repr(float(x))


def _toml_list(values: NDArray[np.float64]) -> str:
    return "[" + ", ".join(_toml_float(v) for v in values) + "]"


#: The bulk modulus of hydraulic oil that :func:`cylinder` takes unless told
#: (Pa): a mineral oil's is about 1.4–1.8 GPa; hoses and entrained air
#: lower the effective value, so 1.5 GPa is a middling choice.
BULK_MODULUS = 1.5e9


@dataclass(frozen=True)
class Cylinder:
    """A double-acting hydraulic cylinder's force limits and stiffness.

    Attributes
    ----------
    push : ndarray
        ``p·π·bore²/4`` (N): the pressure on the piston's full area.
    pull : ndarray
        ``p·π·(bore² − rod²)/4`` (N): the pressure on the annulus.
    stiffness : ndarray or None
        ``B·(π·bore²/4)/L`` (N/m) for an oil column of length ``L``, or None
        when no column length was given.
    max_force : ndarray, shape (..., 2)
        ``(push, pull)``, as ``Geometry(max_force=...)`` takes it.
    """

    push: NDArray[np.float64]
    pull: NDArray[np.float64]
    stiffness: NDArray[np.float64] | None

    @property
    def max_force(self) -> NDArray[np.float64]:
        return np.stack([self.push, self.pull], axis=-1)


def cylinder(
    *,
    bore: ArrayLike,
    rod: ArrayLike,
    pressure: ArrayLike,
    oil_column: ArrayLike | None = None,
    bulk_modulus: ArrayLike = BULK_MODULUS,
) -> Cylinder:
    """The force limits (and stiffness) of a double-acting hydraulic cylinder.

    The push force is the pressure on the piston, ``F_push = p·π·bore²/4``,
    the pull force the pressure on the annulus around the rod,
    ``F_pull = p·π·(bore² − rod²)/4``. Given the length ``L`` of the oil
    column under the piston, the axial stiffness is that of the column,
    ``k = B·A/L`` with ``A = π·bore²/4`` and ``B`` the oil's bulk modulus: a
    column compressed by ``δ`` loses volume ``A·δ`` and its pressure rises by
    ``B·δ/L``. The oil on the rod side, the rod, the tube and the hoses are
    left out (the rod side's oil is a second spring in parallel, so this is
    on the soft side; hoses are softer).

    Parameters
    ----------
    bore, rod : array_like
        The piston's and the rod's diameters (m), ``0 <= rod < bore``.
    pressure : array_like
        The working pressure (Pa), positive (25 MPa is 250 bar).
    oil_column : array_like, optional
        The length of the oil column under the piston (m), positive; about
        half the stroke at mid-stroke, plus the dead volume's length.
    bulk_modulus : array_like
        The oil's bulk modulus ``B`` (Pa), default :data:`BULK_MODULUS`.

    Every argument broadcasts against the others (four cylinders at once,
    say), and so do the results.

    Returns
    -------
    Cylinder
        ``.push``, ``.pull`` (N), ``.stiffness`` (N/m or None) and
        ``.max_force`` ``(..., 2)``.

    Raises
    ------
    ValueError
        For a non-finite or non-positive bore, pressure, oil column or bulk
        modulus, a negative rod, or a rod not thinner than the bore; the
        message names the argument.
    """
    given = {"bore": bore, "rod": rod, "pressure": pressure, "bulk_modulus": bulk_modulus}
    if oil_column is not None:
        given["oil_column"] = oil_column
    v = {name: as_real(name, value) for name, value in given.items()}
    for name, a in v.items():
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be finite, got {short_repr(a.tolist())}")
        bad = a < 0 if name == "rod" else a <= 0
        if np.any(bad):
            sign = "at least 0" if name == "rod" else "positive"
            raise ValueError(f"{name} must be {sign}, got {short_repr(a.tolist())}")
    try:
        b, r, p, k = np.broadcast_arrays(v["bore"], v["rod"], v["pressure"], v["bulk_modulus"])
    except ValueError:
        raise ValueError("bore, rod, pressure and bulk_modulus do not broadcast") from None
    if np.any(r >= b):
        raise ValueError("rod must be thinner than bore")
    area = np.pi * b * b / 4.0
    push = p * area
    pull = p * np.pi * (b * b - r * r) / 4.0
    stiffness = None if oil_column is None else k * area / v["oil_column"]
    return Cylinder(push=push, pull=pull, stiffness=stiffness)


def geometry_name(geometry: Geometry) -> str:
    """A few words for reprs: ``"default"`` or ``"custom"``, and whether it has an l5."""
    kind = "default" if geometry == Geometry.default() else "custom"
    return f"{kind} ({'with' if geometry.l5 is not None else 'no'} l5)"


def check_geometry(geometry: object) -> Geometry:
    """``geometry`` if it is a :class:`Geometry`, else a ``TypeError``."""
    if not isinstance(geometry, Geometry):
        raise TypeError(f"geometry must be a casing.Geometry, got {type(geometry).__name__}")
    return geometry
