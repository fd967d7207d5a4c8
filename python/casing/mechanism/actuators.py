"""A mechanism's optional actuator data: what its legs can push and pull,
how stiff they are, their joints' cone limits and their diameters.

Every field is optional and per leg (a single value, or pair, serves every
leg); the functions that need one refuse clearly when it is absent
(``casing.force_capability``, ``casing.stiffness``, ``casing.limits``).

==============  ======  =====  ============================================
field           shape   unit   meaning
==============  ======  =====  ============================================
max_force       (N, 2)  N      ``(push, pull)`` magnitudes, each >= 0
stiffness       (N,)    N/m    axial stiffness, > 0
joint_limits    (N, 2)  rad    cone half-angles ``(base, platform)``, (0, π]
leg_diameter    (N,)    m      the leg's outer diameter, >= 0
base_axes       (N, 3)         each base joint's cone axis (base frame);
                               default ``e_z``
platform_axes   (N, 3)         each platform joint's (platform frame);
                               default ``e_z``
==============  ======  =====  ============================================

In a mechanism file they are keys of each ``[[leg]]`` (``max_force = [push,
pull]``, ``stiffness``, ``joint_limits = [base, platform]``,
``leg_diameter``, ``base_axis``, ``platform_axis``), given for every leg or
for none; a ``[[guide]]`` may have ``max_force`` and ``stiffness``, its
data as an input (``inputs="with-guides"``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing._arrays import as_real, short_repr

#: Per field: shape per leg, unit, ``(low, high, low_open, high_open)``.
FIELDS: dict[str, tuple[tuple[int, ...], str, tuple[float, float, bool, bool]]] = {
    "max_force": ((2,), "N", (0.0, np.inf, False, True)),
    "stiffness": ((), "N/m", (0.0, np.inf, True, True)),
    "joint_limits": ((2,), "rad", (0.0, np.pi, True, False)),
    "leg_diameter": ((), "m", (0.0, np.inf, False, True)),
    "base_axes": ((3,), "", (-np.inf, np.inf, True, True)),
    "platform_axes": ((3,), "", (-np.inf, np.inf, True, True)),
}

#: ``units`` and ``long_name`` of each capability field of a grid (CF/UDUNITS):
#: ``MechanismGrid.to_xarray`` and ``ManipulabilityGrid.to_xarray`` label them so.
CAPABILITY_ATTRS: dict[str, dict[str, str]] = {
    "torque": {
        "units": "N m",
        "long_name": "twisting torque held in both senses about the platform's z axis",
    },
    "torque_binding": {"long_name": "the actuator at its limit under that torque, -1 if none"},
    "push": {"units": "N", "long_name": "largest force driving the platform down"},
    "push_binding": {"long_name": "the actuator at its limit under that push, -1 if none"},
    "pull": {"units": "N", "long_name": "largest force lifting the platform"},
    "pull_binding": {"long_name": "the actuator at its limit under that pull, -1 if none"},
    "trans_stiffness": {"units": "N m-1", "long_name": "smallest stiffness against a force"},
    "rot_stiffness": {"units": "N m rad-1", "long_name": "smallest stiffness against a torque"},
    "feasible": {"long_name": "reachable, every joint within its cone, no two legs touching"},
    "limit_margin": {"units": "1", "long_name": "least margin to a limit, as a share of it"},
    "limit_binding": {"long_name": "the limit with that margin (stroke, joint or clearance)"},
    "load_factor": {
        "units": "1",
        "long_name": "largest share of an actuator's limit the load takes",
    },
    "load_binding": {"long_name": "the actuator with that share, -1 if none"},
}

#: The TOML key of each field in a ``[[leg]]`` table.
TOML_KEYS: dict[str, str] = {
    "max_force": "max_force",
    "stiffness": "stiffness",
    "joint_limits": "joint_limits",
    "leg_diameter": "leg_diameter",
    "base_axes": "base_axis",
    "platform_axes": "platform_axis",
}


def checked(name: str, value: ArrayLike | None, n: int) -> NDArray[np.float64] | None:
    """Field ``name`` for ``n`` legs: None, or a read-only float64 array of
    shape ``(n,) + per-leg shape`` (broadcast from one leg's), every value
    finite and in its interval (axes not zero); errors name the field and
    the index."""
    if value is None:
        return None
    tail, unit, (low, high, low_open, high_open) = FIELDS[name]
    shape = (n, *tail)
    a = as_real(name, value)
    try:
        a = np.broadcast_to(a, shape)
    except ValueError:
        raise ValueError(
            f"{name} must have shape {shape} or broadcast to it, got {a.shape}"
        ) from None
    out = np.array(a, dtype=np.float64, copy=True)
    for index in np.ndindex(*out.shape):
        x = float(out[index])
        where = f"{name}[{', '.join(map(str, index))}]"
        if not np.isfinite(x):
            raise ValueError(f"{where} is {x}; it must be finite")
        below = x <= low if low_open else x < low
        above = x >= high if high_open else x > high
        if below or above:
            lo, hi = ("(" if low_open else "["), (")" if high_open else "]")
            raise ValueError(f"{where} is {x} {unit}; it must be in {lo}{low:g}, {high:g}{hi}")
    if tail == (3,):
        zero = np.flatnonzero(np.all(out == 0.0, axis=-1))
        if zero.size:
            raise ValueError(f"{name}[{zero[0]}] is zero; an axis needs a direction")
    out.setflags(write=False)
    return out


def guide_data(name: str, value: ArrayLike | None, shape: tuple[int, ...]) -> Any:
    """A guide's ``max_force`` (a ``(push, pull)`` pair) or ``stiffness``
    (a number): None, a tuple or a float; errors name ``name``."""
    if value is None:
        return None
    a = as_real(name, value)
    if a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)) or np.any(a < 0) or (shape == () and float(a) <= 0):
        bound = "positive" if shape == () else "at least 0"
        raise ValueError(f"{name} must be finite and {bound}, got {short_repr(value)}")
    return float(a) if shape == () else tuple(float(x) for x in a)


def toml_lines(fields: dict[str, NDArray[np.float64] | None], i: int) -> list[str]:
    """The ``[[leg]]`` lines of leg ``i``'s data (floats by ``repr``)."""
    out = []
    for name, key in TOML_KEYS.items():
        a = fields.get(name)
        if a is None:
            continue
        v = a[i]
        text = (
            repr(float(v))
            if v.ndim == 0
            else "[" + ", ".join(repr(float(x)) for x in v.reshape(-1)) + "]"
        )
        out.append(f"{key} = {text}")
    return out


def from_legs(legs: list[dict[str, Any]], source: str) -> dict[str, Any]:
    """The fields given in ``[[leg]]`` tables (every leg or none)."""
    out: dict[str, Any] = {}
    for name, key in TOML_KEYS.items():
        have = [key in leg for leg in legs]
        if not any(have):
            continue
        if not all(have):
            i = have.index(False)
            raise ValueError(f"{source}: leg[{i}].{key}: missing (give it for every leg or none)")
        values = []
        for i, leg in enumerate(legs):
            v = leg[key]
            tail = FIELDS[name][0]
            ok = (
                isinstance(v, (int, float)) and not isinstance(v, bool)
                if tail == ()
                else isinstance(v, list)
                and len(v) == tail[0]
                and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            )
            if not ok:
                want = "a number" if tail == () else f"a list of {tail[0]} numbers"
                raise ValueError(f"{source}: leg[{i}].{key}: expected {want}, got {short_repr(v)}")
            values.append(v)
        out[name] = np.array(values, dtype=np.float64)
    return out
