"""The casing oscillator's geometry (docs/model.md) and its TOML file format.

A geometry file holds four ``[[actuator]]`` tables, in the order l1..l4::

    # casing oscillator geometry; metres and metres per second
    [[actuator]]
    name = "l1"                 # optional
    base = [1.5, 0.0, 0.3]      # B_i, base frame (m)
    platform = [0.9, 0.6, 0.0]  # b_i, upper-plate frame (m)
    stroke = [0.65, 1.45]       # [min_length, max_length] (m)
    max_rate = 0.10             # maximum rate, the weight w_i (m/s)
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, short_repr

#: The neutral pose ``(z, roll, pitch, yaw) = (0.8 m, 0, 0, 0)``, the middle
#: of the default workspace (defined in the Rust core).
NEUTRAL_POSE: tuple[float, float, float, float] = _casing.NEUTRAL_POSE

#: The largest geometry file :meth:`Geometry.from_file` reads (bytes); a
#: geometry file is well under a kilobyte.
MAX_FILE_BYTES = 1 << 20

_SHAPES = {"base": (4, 3), "platform": (4, 3), "stroke": (4, 2), "max_rate": (4,)}


def _frozen(name: str, value: ArrayLike) -> NDArray[np.float64]:
    arr = np.array(as_real(name, value), dtype=np.float64, copy=True)
    if arr.shape != _SHAPES[name]:
        raise ValueError(f"{name} must have shape {_SHAPES[name]}, got {arr.shape}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False, init=False)
class Geometry:
    """A validated oscillator geometry (docs/model.md). Immutable.

    Parameters
    ----------
    base : array_like, shape (4, 3)
        Base points ``B_i`` in the base frame (m).
    platform : array_like, shape (4, 3)
        Platform points ``b_i`` in the upper-plate frame (m).
    stroke : array_like, shape (4, 2)
        ``(min_length, max_length)`` per actuator (m), ``0 <= min < max``.
    max_rate : array_like, shape (4,)
        Maximum actuator rates (m/s), positive; the weights ``w_i`` of the
        manipulability measures.

    Raises
    ------
    ValueError
        For a wrong shape, a non-finite value, ``min >= max`` or a
        non-positive rate; the message names the field and the actuator.
    TypeError
        For a non-numeric dtype.
    """

    base: NDArray[np.float64]
    platform: NDArray[np.float64]
    stroke: NDArray[np.float64]
    max_rate: NDArray[np.float64]

    def __init__(
        self, base: ArrayLike, platform: ArrayLike, stroke: ArrayLike, max_rate: ArrayLike
    ) -> None:
        given = {"base": base, "platform": platform, "stroke": stroke, "max_rate": max_rate}
        for name, value in given.items():
            object.__setattr__(self, name, _frozen(name, value))
        _casing.validate_geometry(self.arrays())

    @classmethod
    def default(cls) -> Geometry:
        """The representative default geometry (casings of about 1.5–2 m; the
        table is in docs/model.md and defined once, in the Rust core)."""
        return cls(**_casing.DEFAULT_GEOMETRY)

    def arrays(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(base, platform, stroke, max_rate)``, the arrays the native functions take."""
        return (self.base, self.platform, self.stroke, self.max_rate)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Geometry):
            return NotImplemented
        return all(np.array_equal(a, b) for a, b in zip(self.arrays(), other.arrays(), strict=True))

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        rows = ", ".join(
            f"l{i + 1}: B={self.base[i].tolist()} b={self.platform[i].tolist()} "
            f"stroke={self.stroke[i].tolist()} max_rate={self.max_rate[i]}"
            for i in range(4)
        )
        return f"Geometry({rows})"

    # ----------------------------------------------------------------- TOML

    def to_toml(self) -> str:
        """The geometry as TOML text (see the module docs); floats round-trip exactly."""
        out = ["# casing oscillator geometry; metres and metres per second"]
        for i in range(4):
            out += [
                "",
                "[[actuator]]",
                f'name = "l{i + 1}"',
                f"base = {_toml_list(self.base[i])}",
                f"platform = {_toml_list(self.platform[i])}",
                f"stroke = {_toml_list(self.stroke[i])}",
                f"max_rate = {_toml_float(self.max_rate[i])}",
            ]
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
        unknown = sorted(set(doc) - {"actuator"})
        if unknown:
            raise ValueError(
                f"{source}: unknown key {unknown[0][:60]!r} (expected [[actuator]] tables)"
            )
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
        for i, act in enumerate(acts):
            if not isinstance(act, dict):
                got = short_repr(act)
                raise ValueError(
                    f"{source}: actuator[{i}]: expected an [[actuator]] table, got {got}"
                )
            extra = sorted(set(act) - {"name", *_SHAPES})
            if extra:
                raise ValueError(f"{source}: actuator[{i}].{extra[0][:60]}: unknown key")
            if not isinstance(act.get("name", ""), str):
                raise ValueError(f"{source}: actuator[{i}].name: expected a string")
            for key, n in (("base", 3), ("platform", 3), ("stroke", 2), ("max_rate", 0)):
                where = f"{source}: actuator[{i}].{key}"
                if key not in act:
                    raise ValueError(f"{where}: missing")
                fields[key].append(_number_list(where, act[key], n))
        try:
            return cls(**{k: np.array(v, dtype=np.float64) for k, v in fields.items()})
        except ValueError as exc:
            raise ValueError(f"{source}: {_toml_key(str(exc))}") from None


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


def _toml_float(x: float) -> str:
    return repr(float(x))


def _toml_list(values: NDArray[np.float64]) -> str:
    return "[" + ", ".join(_toml_float(v) for v in values) + "]"


def check_geometry(geometry: object) -> Geometry:
    """``geometry`` if it is a :class:`Geometry`, else a ``TypeError``."""
    if not isinstance(geometry, Geometry):
        raise TypeError(f"geometry must be a casing.Geometry, got {type(geometry).__name__}")
    return geometry
