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
"""

from __future__ import annotations

import html
import os
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, check_length, short_repr

#: The neutral pose ``(z, roll, pitch, yaw) = (0.8 m, 0, 0, 0)``, the middle
#: of the default workspace (defined in the Rust core).
NEUTRAL_POSE: tuple[float, float, float, float] = _casing.NEUTRAL_POSE

#: The largest geometry file :meth:`Geometry.from_file` reads (bytes); a
#: geometry file is well under a kilobyte.
MAX_FILE_BYTES = 1 << 20

_SHAPES = {"base": (4, 3), "platform": (4, 3), "stroke": (4, 2), "max_rate": (4,)}
_L5_SHAPES = {"anchor": (3,), "direction": (3,), "stroke": (2,)}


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

    def __init__(
        self, anchor: ArrayLike, direction: ArrayLike, stroke: ArrayLike, max_rate: float
    ) -> None:
        given = {"anchor": anchor, "direction": direction, "stroke": stroke}
        for name, value in given.items():
            object.__setattr__(self, name, _frozen(f"l5.{name}", value, _L5_SHAPES[name]))
        rate = as_real("l5.max_rate", max_rate)
        if rate.shape != ():
            raise ValueError(f"l5.max_rate must be a number, got shape {rate.shape}")
        object.__setattr__(self, "max_rate", float(rate))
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
        return all(np.array_equal(a, b) for a, b in arrays) and self.max_rate == other.max_rate

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return (
            f"L5(anchor={self.anchor.tolist()}, direction={self.direction.tolist()}, "
            f"stroke={self.stroke.tolist()}, max_rate={self.max_rate})"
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

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite value, ``min >= max``, a
        non-positive rate, or base points of l1 and l4 away from the l5
        joint; the message names the field and the actuator.
    TypeError
        For a non-numeric dtype, or an ``l5`` that is not an :class:`L5`.
    """

    base: NDArray[np.float64]
    platform: NDArray[np.float64]
    stroke: NDArray[np.float64]
    max_rate: NDArray[np.float64]
    l5: L5 | None
    names: tuple[str, str, str, str]

    def __init__(
        self,
        base: ArrayLike,
        platform: ArrayLike,
        stroke: ArrayLike,
        max_rate: ArrayLike,
        l5: L5 | None = None,
        names: Sequence[str] | None = None,
    ) -> None:
        given = {"base": base, "platform": platform, "stroke": stroke, "max_rate": max_rate}
        for name, value in given.items():
            broadcast = name in ("stroke", "max_rate")
            object.__setattr__(self, name, _frozen(name, value, broadcast=broadcast))
        if l5 is not None and not isinstance(l5, L5):
            raise TypeError(f"l5 must be a casing.L5 or None, got {type(l5).__name__}")
        object.__setattr__(self, "l5", l5)
        object.__setattr__(self, "names", _names(names))
        _casing.validate_geometry(self.native())
        for name in ("base", "platform", "stroke"):
            check_length(name, getattr(self, name))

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
        return Geometry(*self.arrays(), names=self.names)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Geometry):
            return NotImplemented
        same = all(np.array_equal(a, b) for a, b in zip(self.arrays(), other.arrays(), strict=True))
        return same and self.l5 == other.l5

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        rows = ", ".join(
            f"{self.names[i]}: B={self.base[i].tolist()} b={self.platform[i].tolist()} "
            f"stroke={self.stroke[i].tolist()} max_rate={self.max_rate[i]}"
            for i in range(4)
        )
        if self.l5 is not None:
            rows += f", l5: {self.l5!r}"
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
        return f"<div><strong>Geometry</strong><table>{head}</tr>{''.join(body)}</table></div>"

    # ----------------------------------------------------------------- TOML

    def to_toml(self) -> str:
        """The geometry as TOML text (see the module docs); floats round-trip exactly.

        Written here rather than by tomli-w: tomli-w 1.x keeps the floats
        exact too (it writes ``repr``), but it puts every array element on a
        line of its own and writes no comments, so the file of the module
        docs would become some seventy lines without its units line.
        """
        out = ["# casing oscillator geometry; metres and metres per second"]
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
        if self.l5 is not None:
            out += ["", *_l5_to_toml(self.l5)]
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
        try:
            doc = tomllib.loads(text)
        except RecursionError:
            raise ValueError(f"{source}: not valid TOML: nested too deeply") from None
        except ValueError as exc:  # TOMLDecodeError, or an integer too long to read
            raise ValueError(f"{source}: not valid TOML: {exc}") from None
        return cls._from_mapping(doc, source)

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
        if not isinstance(path, (str, os.PathLike)):
            raise TypeError(f"path must be a str or os.PathLike, got {type(path).__name__}")
        p = Path(path)
        with p.open("rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            raise ValueError(f"{p}: larger than {MAX_FILE_BYTES} bytes; not a geometry file")
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ValueError(f"{p}: not UTF-8 text: {exc}") from None
        return cls.from_toml(text, source=str(p))

    @classmethod
    def _from_mapping(cls, doc: dict[str, Any], source: str) -> Geometry:
        unknown = sorted(set(doc) - {"actuator", "l5"})
        if unknown:
            raise ValueError(
                f"{source}: unknown key {unknown[0][:60]!r} (expected [[actuator]] tables and [l5])"
            )
        l5 = _l5_from_table(doc["l5"], source) if "l5" in doc else None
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
            extra = sorted(set(act) - {"name", *_SHAPES})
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
        try:
            arrays = {k: np.array(v, dtype=np.float64) for k, v in fields.items()}
            return cls(**arrays, l5=l5, names=names)
        except ValueError as exc:
            raise ValueError(f"{source}: {_toml_key(str(exc))}") from None


def _l5_from_table(table: object, source: str) -> L5:
    """The ``[l5]`` table of a geometry file; errors name ``l5.<key>``."""
    if not isinstance(table, dict):
        raise ValueError(f"{source}: l5: expected an [l5] table, got {short_repr(table)}")
    extra = sorted(set(table) - {*_L5_SHAPES, "max_rate"})
    if extra:
        raise ValueError(f"{source}: l5.{extra[0][:60]}: unknown key")
    values = {}
    for key, n in (("anchor", 3), ("direction", 3), ("stroke", 2), ("max_rate", 0)):
        where = f"{source}: l5.{key}"
        if key not in table:
            raise ValueError(f"{where}: missing")
        values[key] = _number_list(where, table[key], n)
    try:
        return L5(**values)
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None


def _l5_to_toml(l5: L5) -> list[str]:
    return [
        "[l5]",
        f"anchor = {_toml_list(l5.anchor)}",
        f"direction = {_toml_list(l5.direction)}",
        f"stroke = {_toml_list(l5.stroke)}",
        f"max_rate = {_toml_float(l5.max_rate)}",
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
    for key in _SHAPES:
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


def geometry_name(geometry: Geometry) -> str:
    """A few words for reprs: ``"default"`` or ``"custom"``, and whether it has an l5."""
    kind = "default" if geometry == Geometry.default() else "custom"
    return f"{kind} ({'with' if geometry.l5 is not None else 'no'} l5)"


def check_geometry(geometry: object) -> Geometry:
    """``geometry`` if it is a :class:`Geometry`, else a ``TypeError``."""
    if not isinstance(geometry, Geometry):
        raise TypeError(f"geometry must be a casing.Geometry, got {type(geometry).__name__}")
    return geometry
