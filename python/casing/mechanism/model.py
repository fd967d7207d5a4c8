"""The :class:`Mechanism` value and its TOML file format.

A mechanism file names its kind and holds one ``[[leg]]`` table per leg,
in order, and any ``[[guide]]`` tables::

    kind = "stewart"            # "stewart", "rps3" or "casing-oscillator"
    [[leg]]
    name = "l1"                 # optional
    base = [1.0, 0.0, 0.0]      # B_i, base frame (m)
    platform = [0.6, 0.1, 0.0]  # b_i, platform frame (m)
    stroke = [0.8, 1.6]         # [min_length, max_length] (m)
    max_rate = 0.1              # the weight w_i (m/s)
    axis = [0.0, 1.0, 0.0]      # rps3 only: the base revolute axis
    max_force = [2.0e5, 1.2e5]  # optional actuator data (casing.mechanism.actuators):
    stiffness = 1.0e8           #   push and pull (N), axial stiffness (N/m),
    joint_limits = [0.6, 0.6]   #   cone half-angles (rad), diameter (m),
    leg_diameter = 0.08         #   base_axis, platform_axis; every leg or none
    ...
    [[guide]]
    anchor = [1.5, 0.0, 0.0]    # A (m)
    direction = [0.0, 0.0, 1.0] # u (normalised)
    stroke = [0.15, 0.45]       # [s_min, s_max] (m)
    max_rate = 0.05             # (m/s)
    legs = [1, 4]               # the legs it carries, 1-based
    position = 0.30             # optional: where it is held (default mid-stroke)

A stewart machine has 6 legs, an rps3 3 and a casing-oscillator 4.
:meth:`Mechanism.to_toml` writes one that reads back equal.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, parse_toml, short_repr
from casing.mechanism import actuators

#: The kinds of machine, by their TOML names.
KINDS: tuple[str, ...] = tuple(_casing.MECHANISM_KINDS)

_LEGS = {"stewart": 6, "rps3": 3, "casing-oscillator": 4}


@dataclass(frozen=True)
class Guide:
    """A guide: the base joints of ``legs`` ride on ``A + s·u``.

    Attributes
    ----------
    anchor : tuple of 3 float
        ``A`` (m, base frame).
    direction : tuple of 3 float
        ``u`` (normalised by the machine).
    stroke : tuple of 2 float
        ``(s_min, s_max)`` (m).
    max_rate : float
        The largest rate of ``s`` (m/s), its weight as an input.
    legs : tuple of int
        The legs it carries, 0-based.
    position : float or None
        Where it is held (m); None for mid-stroke.
    max_force : (float, float) or None
        ``(push, pull)`` of its actuator (N), for ``inputs="with-guides"``.
    stiffness : float or None
        Its actuator's axial stiffness (N/m), likewise.
    """

    anchor: tuple[float, float, float]
    direction: tuple[float, float, float]
    stroke: tuple[float, float]
    max_rate: float
    legs: tuple[int, ...]
    position: float | None = None
    max_force: tuple[float, float] | None = None
    stiffness: float | None = None

    def __post_init__(self) -> None:
        force = actuators.guide_data("guide.max_force", self.max_force, (2,))
        object.__setattr__(self, "max_force", force)
        object.__setattr__(
            self, "stiffness", actuators.guide_data("guide.stiffness", self.stiffness, ())
        )

    def held(self) -> float:
        """The position it is held at (m)."""
        return 0.5 * (self.stroke[0] + self.stroke[1]) if self.position is None else self.position


def _array(
    name: str, value: ArrayLike, shape: tuple[int, ...], broadcast: bool
) -> NDArray[np.float64]:
    a = as_real(name, value)
    if broadcast:
        try:
            a = np.broadcast_to(a, shape)
        except ValueError:
            raise ValueError(
                f"{name} must have shape {shape} or broadcast to it, got {a.shape}"
            ) from None
    if a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
    out = np.array(a, dtype=np.float64, copy=True)
    out.setflags(write=False)
    return out


class Mechanism:
    """A linear-actuator parallel machine: its kind, legs and guides,
    validated once (docs/model.md, "One model for linear-actuator
    machines").

    Parameters
    ----------
    kind : {"stewart", "rps3", "casing-oscillator"}
        Which task: the hexapod's ``(x, y, z, roll, pitch, yaw)``, the
        3-RPS's ``(z, roll, pitch)`` or the casing line's
        ``(z, roll, pitch, yaw)``.
    base, platform : array_like, shape (N, 3)
        Joints ``B_i`` (base frame) and ``b_i`` (platform frame), m.
    stroke : array_like, shape (N, 2) or (2,)
        ``(min_length, max_length)`` per leg (m); one pair serves every leg.
    max_rate : array_like, shape (N,) or scalar
        The largest rate per leg (m/s), the weights of the measures.
    axes : array_like, shape (N, 3), optional
        The 3-RPS's base revolute axes (required for it, refused otherwise).
    guides : sequence of Guide, optional
    names : sequence of str, optional
        The legs' names (default ``l1``, ``l2``, ...).
    max_force, stiffness, joint_limits, leg_diameter, base_axes, platform_axes : optional
        The legs' actuator data (``casing.mechanism.actuators``): push and
        pull limits (N), axial stiffness (N/m), joint cone half-angles
        (rad), diameters (m) and joint axes; one leg's value serves every
        leg. Each is an attribute (None when not given).

    Raises
    ------
    ValueError
        A wrong shape, non-finite value, ``min >= max`` stroke, a
        non-positive rate, a zero axis or direction, a guide carrying a
        leg that does not exist or that another carries; the message names
        the field and the 0-based leg or guide.
    """

    def __init__(
        self,
        kind: str,
        base: ArrayLike,
        platform: ArrayLike,
        stroke: ArrayLike,
        max_rate: ArrayLike,
        *,
        axes: ArrayLike | None = None,
        guides: Sequence[Guide] = (),
        names: Sequence[str] | None = None,
        max_force: ArrayLike | None = None,
        stiffness: ArrayLike | None = None,
        joint_limits: ArrayLike | None = None,
        leg_diameter: ArrayLike | None = None,
        base_axes: ArrayLike | None = None,
        platform_axes: ArrayLike | None = None,
    ) -> None:
        if not isinstance(kind, str) or kind not in _LEGS:
            raise ValueError(f"kind must be one of {', '.join(map(repr, KINDS))}; got {kind!r}")
        n = _LEGS[kind]
        self.kind: str = kind
        self.base = _array("base", base, (n, 3), False)
        self.platform = _array("platform", platform, (n, 3), False)
        self.stroke = _array("stroke", stroke, (n, 2), True)
        self.max_rate = _array("max_rate", max_rate, (n,), True)
        self.axes = None if axes is None else _array("axes", axes, (n, 3), False)
        for g in guides:
            if not isinstance(g, Guide):
                raise TypeError(
                    f"guides must hold casing.mechanism.Guide values, got {short_repr(g)}"
                )
        self.guides: tuple[Guide, ...] = tuple(guides)
        if names is None:
            names = [f"l{i + 1}" for i in range(n)]
        names = list(names)
        if len(names) != n or not all(isinstance(s, str) for s in names):
            raise ValueError(f"names must be {n} strings, got {short_repr(names)}")
        self.names: tuple[str, ...] = tuple(names)
        given = {
            "max_force": max_force,
            "stiffness": stiffness,
            "joint_limits": joint_limits,
            "leg_diameter": leg_diameter,
            "base_axes": base_axes,
            "platform_axes": platform_axes,
        }
        data = {k: actuators.checked(k, v, n) for k, v in given.items()}
        self.max_force: NDArray[np.float64] | None = data["max_force"]
        self.stiffness: NDArray[np.float64] | None = data["stiffness"]
        self.joint_limits: NDArray[np.float64] | None = data["joint_limits"]
        self.leg_diameter: NDArray[np.float64] | None = data["leg_diameter"]
        self.base_axes: NDArray[np.float64] | None = data["base_axes"]
        self.platform_axes: NDArray[np.float64] | None = data["platform_axes"]
        self._native = _casing.Machine(
            kind,
            self.base,
            self.platform,
            self.stroke,
            self.max_rate,
            self.axes,
            [
                (g.anchor, g.direction, g.stroke, g.max_rate, list(g.legs), g.held())
                for g in self.guides
            ],
        )
        #: The task coordinates' names, in order.
        self.coordinates: tuple[str, ...] = tuple(self._native.names)
        #: Their units.
        self.units: tuple[str, ...] = tuple(self._native.units)

    @property
    def legs(self) -> int:
        """The number of legs ``N`` (= task coordinates)."""
        return len(self.names)

    def native(self) -> Any:
        """The validated native handle (``casing._casing.Machine``)."""
        return self._native

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickled as its parts (the native handle is rebuilt): a Mechanism
        # travels to Dask's worker processes.
        # The actuator data with it (a field not given stays None).
        parts = (self.kind, self.base, self.platform, self.stroke, self.max_rate)
        data = {k: getattr(self, k) for k in actuators.FIELDS}
        return (_rebuild, (*parts, self.axes, self.guides, self.names, data))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mechanism):
            return NotImplemented
        same = [
            np.array_equal(getattr(self, k), getattr(other, k))
            for k in ("base", "platform", "stroke", "max_rate")
        ]
        axes = (self.axes is None and other.axes is None) or (
            self.axes is not None
            and other.axes is not None
            and np.array_equal(self.axes, other.axes)
        )
        extra = all(
            (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))
            for a, b in ((getattr(self, k), getattr(other, k)) for k in actuators.FIELDS)
        )
        return (
            self.kind == other.kind and all(same) and axes and extra and self.guides == other.guides
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        coords = ", ".join(f"{c} [{u}]" for c, u in zip(self.coordinates, self.units, strict=True))
        guides = f", {len(self.guides)} guide(s)" if self.guides else ""
        return f"<Mechanism {self.kind!r}: {self.legs} legs{guides}; task ({coords})>"

    def to_toml(self) -> str:
        """The machine as a mechanism file (see the module docs), read back
        equal by :meth:`from_toml` (floats written by ``repr``, exact)."""

        def vec(a: Any) -> str:
            return "[" + ", ".join(repr(float(x)) for x in a) + "]"

        lines = [f'kind = "{self.kind}"']
        for i in range(self.legs):
            lines += [
                "",
                "[[leg]]",
                f"name = {_toml_string(self.names[i])}",
                f"base = {vec(self.base[i])}",
                f"platform = {vec(self.platform[i])}",
                f"stroke = {vec(self.stroke[i])}",
                f"max_rate = {float(self.max_rate[i])!r}",
            ]
            if self.axes is not None:
                lines.append(f"axis = {vec(self.axes[i])}")
            lines += actuators.toml_lines({k: getattr(self, k) for k in actuators.FIELDS}, i)
        for g in self.guides:
            lines += [
                "",
                "[[guide]]",
                f"anchor = {vec(g.anchor)}",
                f"direction = {vec(g.direction)}",
                f"stroke = {vec(g.stroke)}",
                f"max_rate = {float(g.max_rate)!r}",
                "legs = [" + ", ".join(str(k + 1) for k in g.legs) + "]",
            ]
            if g.position is not None:
                lines.append(f"position = {float(g.position)!r}")
            if g.max_force is not None:
                lines.append(f"max_force = {vec(g.max_force)}")
            if g.stiffness is not None:
                lines.append(f"stiffness = {float(g.stiffness)!r}")
        return "\n".join(lines) + "\n"

    @classmethod
    def from_toml(cls, text: str, *, source: str = "<string>") -> Mechanism:
        """Parses a mechanism file (see the module docs).

        Raises
        ------
        ValueError
            Not valid TOML, or a key missing, unknown or wrong; the message
            names ``source`` and the key, e.g. ``leg[2].stroke``.
        TypeError
            If ``text`` is not a ``str``.
        """
        if not isinstance(text, str):
            raise TypeError(f"text must be a str of TOML, got {type(text).__name__}")
        return from_mapping(parse_toml(text, source), source)


def _rebuild(
    kind: str,
    base: Any,
    platform: Any,
    stroke: Any,
    max_rate: Any,
    axes: Any,
    guides: tuple[Guide, ...],
    names: tuple[str, ...],
    data: dict[str, Any] | None = None,
) -> Mechanism:
    """The Mechanism of these parts and actuator data (unpickling)."""
    return Mechanism(
        kind,
        base,
        platform,
        stroke,
        max_rate,
        axes=axes,
        guides=guides,
        names=names,
        **(data or {}),
    )


def _toml_string(text: str) -> str:
    """A TOML basic string."""
    out = text.replace("\\", "\\\\").replace('"', '\\"')
    out = "".join(c if c.isprintable() else f"\\U{ord(c):08x}" for c in out)
    return f'"{out}"'


def _numbers(where: str, value: object, n: int) -> Any:
    def number(v: object) -> float:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where}: expected a number, got {short_repr(v)}")
        return float(v)

    if n == 0:
        return number(value)
    if not isinstance(value, list) or len(value) != n:
        raise ValueError(f"{where}: expected a list of {n} numbers, got {short_repr(value)}")
    return [number(v) for v in value]


_LEG_KEYS = ("base", "platform", "stroke", "max_rate")
_GUIDE_KEYS = ("anchor", "direction", "stroke", "max_rate", "legs")


def _tables(doc: dict[str, Any], key: str, source: str) -> list[dict[str, Any]]:
    tables = doc.get(key, [])
    if not isinstance(tables, list) or not all(isinstance(t, dict) for t in tables):
        raise ValueError(f"{source}: {key}: expected [[{key}]] tables, got {short_repr(tables)}")
    return tables


def from_mapping(doc: dict[str, Any], source: str) -> Mechanism:
    """A mechanism from a parsed TOML document (see the module docs)."""
    unknown = sorted(set(doc) - {"kind", "leg", "guide"})
    if unknown:
        raise ValueError(
            f"{source}: unknown key {unknown[0][:60]!r} (expected kind, [[leg]], [[guide]])"
        )
    kind = doc.get("kind")
    if kind not in _LEGS:
        raise ValueError(
            f"{source}: kind: expected one of {', '.join(map(repr, KINDS))}, got {short_repr(kind)}"
        )
    legs = _tables(doc, "leg", source)
    n = _LEGS[kind]
    if len(legs) != n:
        raise ValueError(f"{source}: leg: a {kind} machine has {n} [[leg]] tables, got {len(legs)}")
    fields: dict[str, list[Any]] = {k: [] for k in _LEG_KEYS}
    axes: list[Any] = []
    names: list[str] = []
    allowed = {"name", *_LEG_KEYS, *actuators.TOML_KEYS.values()} | (
        {"axis"} if kind == "rps3" else set()
    )
    for i, leg in enumerate(legs):
        extra = sorted(set(leg) - allowed)
        if extra:
            raise ValueError(f"{source}: leg[{i}].{extra[0][:60]}: unknown key")
        name = leg.get("name", f"l{i + 1}")
        if not isinstance(name, str):
            raise ValueError(f"{source}: leg[{i}].name: expected a string")
        names.append(name)
        for key, count in (("base", 3), ("platform", 3), ("stroke", 2), ("max_rate", 0)):
            if key not in leg:
                raise ValueError(f"{source}: leg[{i}].{key}: missing")
            fields[key].append(_numbers(f"{source}: leg[{i}].{key}", leg[key], count))
        if kind == "rps3":
            if "axis" not in leg:
                raise ValueError(f"{source}: leg[{i}].axis: missing (a 3-RPS leg's revolute axis)")
            axes.append(_numbers(f"{source}: leg[{i}].axis", leg["axis"], 3))
    guides = []
    for j, g in enumerate(_tables(doc, "guide", source)):
        extra = sorted(set(g) - {*_GUIDE_KEYS, "position", "max_force", "stiffness"})
        if extra:
            raise ValueError(f"{source}: guide[{j}].{extra[0][:60]}: unknown key")
        for key in _GUIDE_KEYS:
            if key not in g:
                raise ValueError(f"{source}: guide[{j}].{key}: missing")
        carried = g["legs"]
        if (
            not isinstance(carried, list)
            or not carried
            or not all(isinstance(k, int) and not isinstance(k, bool) for k in carried)
        ):
            raise ValueError(f"{source}: guide[{j}].legs: expected a list of 1-based leg numbers")
        if any(not 1 <= k <= n for k in carried):
            raise ValueError(f"{source}: guide[{j}].legs: leg numbers run from 1 to {n}")
        guides.append(
            Guide(
                anchor=tuple(_numbers(f"{source}: guide[{j}].anchor", g["anchor"], 3)),
                direction=tuple(_numbers(f"{source}: guide[{j}].direction", g["direction"], 3)),
                stroke=tuple(_numbers(f"{source}: guide[{j}].stroke", g["stroke"], 2)),
                max_rate=_numbers(f"{source}: guide[{j}].max_rate", g["max_rate"], 0),
                legs=tuple(k - 1 for k in carried),
                position=(
                    None
                    if "position" not in g
                    else _numbers(f"{source}: guide[{j}].position", g["position"], 0)
                ),
                max_force=(
                    None
                    if "max_force" not in g
                    else tuple(_numbers(f"{source}: guide[{j}].max_force", g["max_force"], 2))
                ),
                stiffness=(
                    None
                    if "stiffness" not in g
                    else _numbers(f"{source}: guide[{j}].stiffness", g["stiffness"], 0)
                ),
            )
        )
    data = actuators.from_legs(legs, source)
    try:
        return Mechanism(
            kind,
            *(np.array(fields[k], dtype=np.float64) for k in _LEG_KEYS),
            axes=np.array(axes, dtype=np.float64) if kind == "rps3" else None,
            guides=guides,
            names=names,
            **data,
        )
    except ValueError as exc:
        raise ValueError(f"{source}: {exc}") from None
