"""The report's workspace: grid axes given on the command line.

An axis is ``start:stop:count`` (``count`` evenly spaced values from
``start`` to ``stop``, both included) or a single value. z is in metres;
roll, pitch and yaw are in degrees on the command line and become radians
here, as ``numpy.deg2rad(numpy.linspace(start, stop, count))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from casing._arrays import short_repr
from casing.grid import DEFAULT_AXES, axis_values

#: The grid axes, in the order of the grid's dimensions.
AXES: tuple[str, ...] = ("z", "roll", "pitch", "yaw")
#: The most values one axis may have (a hard cap, checked before any axis
#: is built; the memory a workspace needs is checked by ``write_report``).
MAX_COUNT: int = 10**9
#: Unit of each axis on the command line.
UNITS: dict[str, str] = {"z": "m", "roll": "deg", "pitch": "deg", "yaw": "deg"}


@dataclass(frozen=True)
class AxisSpec:
    """One axis as given: ``count`` values from ``start`` to ``stop``.

    Attributes
    ----------
    start, stop : float
        First and last value, in the command-line unit (m or degrees).
    count : int
        Number of values (1 for a single value, then ``start == stop``).
    unit : {"m", "deg"}
    """

    start: float
    stop: float
    count: int
    unit: str

    def __post_init__(self) -> None:
        for name in ("start", "stop"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
                raise TypeError(f"{name} must be a real number, got {type(v).__name__}")
            try:
                finite = math.isfinite(v)
            except OverflowError:  # an int beyond the float range
                finite = False
            if not finite:
                raise ValueError(f"{name} must be a finite number, got {short_repr(v)}")
        n = self.count
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"count must be an integer, got {type(n).__name__}")
        if n < 1:
            raise ValueError(f"count must be a positive integer, got {short_repr(n)}")
        if n > MAX_COUNT:
            raise ValueError(f"count must be at most {MAX_COUNT:,}, got {short_repr(n)}")
        if self.unit not in ("m", "deg"):
            raise ValueError(f"unit must be 'm' or 'deg', got {short_repr(self.unit)}")
        if n == 1 and self.start != self.stop:
            raise ValueError(
                f"count 1 needs start == stop (or give a single value), "
                f"got {self.start:g} and {self.stop:g}"
            )

    def values(self) -> NDArray[np.float64]:
        """The axis in SI units (metres or radians), shape ``(count,)``."""
        return axis_values(self.start, self.stop, self.count, self.unit)

    def text(self) -> str:
        """The axis as a flag value, ``start:stop:count`` or a single value."""
        if self.count == 1:
            return _fmt(self.start)
        return f"{_fmt(self.start)}:{_fmt(self.stop)}:{self.count}"


def _fmt(x: float) -> str:
    short = f"{x:g}"
    return short if float(short) == x else repr(x)


#: The default workspace as flag values (``casing.default_axes()``).
DEFAULT_FLAGS: dict[str, str] = {
    name: AxisSpec(start, stop, count, unit).text()
    for name, start, stop, count, unit in DEFAULT_AXES
}


def parse_axis(text: str, unit: str) -> AxisSpec:
    """Parses ``start:stop:count`` or a single value.

    Parameters
    ----------
    text : str
        The flag value, e.g. ``"-10:10:41"`` or ``"0"``.
    unit : {"m", "deg"}

    Returns
    -------
    AxisSpec

    Raises
    ------
    ValueError
        For anything else: a non-number, a non-finite value, a count that is
        not a positive integer or is above ``MAX_COUNT``, or ``count == 1``
        with ``start != stop``.
    TypeError
        ``text`` is not a ``str``.
    """
    if not isinstance(text, str):
        raise TypeError(f"an axis must be a str, got {type(text).__name__}")
    parts = text.split(":")
    if len(parts) not in (1, 3):
        raise ValueError(f"expected start:stop:count or a single value, got {short_repr(text)}")
    nums = [_number(p, text) for p in parts[:2]]
    if len(parts) == 1:
        return AxisSpec(nums[0], nums[0], 1, unit)
    try:
        count = int(parts[2])
    except ValueError:
        raise ValueError(f"count must be a positive integer, got {short_repr(parts[2])}") from None
    return AxisSpec(nums[0], nums[1], count, unit)  # checks the count


def _number(s: str, text: str) -> float:
    try:
        x = float(s)
    except ValueError:
        raise ValueError(f"not a number: {short_repr(s)} in {short_repr(text)}") from None
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {short_repr(s)} in {short_repr(text)}")
    return x


@dataclass(frozen=True)
class Workspace:
    """The four axes of a report's grid (see ``AXES``).

    Raises
    ------
    TypeError
        An axis is not an ``AxisSpec``.
    ValueError
        An axis in the wrong unit (see ``UNITS``), or roll or pitch reaching
        ±90°; the message names the flag, e.g. ``--roll: ...``.
    """

    z: AxisSpec
    roll: AxisSpec
    pitch: AxisSpec
    yaw: AxisSpec

    def __post_init__(self) -> None:
        for name in AXES:
            s = getattr(self, name)
            if not isinstance(s, AxisSpec):
                raise TypeError(f"--{name}: must be an AxisSpec, got {type(s).__name__}")
            if s.unit != UNITS[name]:
                raise ValueError(f"--{name}: the unit must be {UNITS[name]!r}, got {s.unit!r}")
        for name in ("roll", "pitch"):
            s = getattr(self, name)
            if max(abs(s.start), abs(s.stop)) >= 90.0:
                raise ValueError(f"--{name}: must lie strictly within ±90 degrees, got {s.text()}")

    @classmethod
    def default(cls) -> Workspace:
        """The default workspace, the same as ``casing.default_axes()``
        (``DEFAULT_FLAGS``)."""
        return cls.parse()

    @classmethod
    def parse(
        cls,
        *,
        z: str = DEFAULT_FLAGS["z"],
        roll: str = DEFAULT_FLAGS["roll"],
        pitch: str = DEFAULT_FLAGS["pitch"],
        yaw: str = DEFAULT_FLAGS["yaw"],
    ) -> Workspace:
        """Parses one flag value per axis (default ``DEFAULT_FLAGS``).

        Raises
        ------
        ValueError
            A bad value (see ``parse_axis``), or roll or pitch reaching ±90°;
            the message names the flag, e.g. ``--roll: ...``.
        TypeError
            A value is not a ``str``.
        """
        flags = {"z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
        specs = {}
        for name in AXES:
            try:
                specs[name] = parse_axis(flags[name], UNITS[name])
            except (ValueError, TypeError) as exc:
                raise type(exc)(f"--{name}: {exc}") from None
        return cls(**specs)

    def axes(self) -> dict[str, NDArray[np.float64]]:
        """The grid axes in SI units, keyed ``z``, ``roll``, ``pitch``, ``yaw``."""
        return {name: getattr(self, name).values() for name in AXES}

    @property
    def poses(self) -> int:
        """The number of grid poses, the product of the counts."""
        return self.z.count * self.roll.count * self.pitch.count * self.yaw.count

    @property
    def shape(self) -> tuple[int, int, int, int]:
        """The grid's shape ``(len(z), len(roll), len(pitch), len(yaw))``."""
        return (self.z.count, self.roll.count, self.pitch.count, self.yaw.count)

    def flags(self) -> str:
        """The workspace as command-line flags."""
        return " ".join(f"--{name}={getattr(self, name).text()}" for name in AXES)
