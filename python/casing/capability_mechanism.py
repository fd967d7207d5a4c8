"""What any :class:`casing.Mechanism` delivers, per pose and over a grid:
the native kernels of the general model (``rust/core/mechanism``,
``capability_fields``), which compute the force capability, the load
factor, the smallest stiffness per part and the legs' limits in the same
pass as ``J_v`` (docs/model.md, "What the machine delivers").

``casing.capability``'s functions call these for a Mechanism and wrap the
arrays in their result types; the oscillator's ``Geometry`` comes here as a
Mechanism (:func:`oscillator_mechanism`) for the capability fields of its
grid.

Generalised forces are conjugate to the task velocities: ``(F, τ)`` at the
platform origin for a hexapod (N, N·m), ``(F_z, τ)`` for the casing line,
``(F_z, τ_roll, τ_pitch)`` for a 3-RPS (N, and N·m per rad of each angle).
Named directions per kind (:data:`DIRECTIONS`): ``"push"`` is
``F_z = −1`` (the machine drives the platform down), ``"pull"``
``F_z = +1`` (lifts it: what holding a payload's weight needs);
``"torque+"`` and ``"torque-"`` a unit torque about the platform's own z
axis ``R e_z`` in either sense, and ``"torque"`` the smaller of the two (a
hexapod and the casing line; a 3-RPS has no such task coordinate).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import short_repr
from casing.geometry import Geometry
from casing.mechanism import Guide, Mechanism, MechanismGrid
from casing.mechanism.actuators import CAPABILITY_ATTRS
from casing.mechanism.compute import grid_axes, grid_result
from casing.mechanism.summary import DELIVERED
from casing.mechanism.summary import reduce_fields as reduce_fields

#: A direction for the native kernel: ``(constant, (slot, axis) or None, both)``.
NativeDirection = tuple[list[float], tuple[int, tuple[float, float, float]] | None, bool]

#: The index of ``z`` and of the first rotation, per kind (None: no rotation
#: slot about the platform's z axis).
_SLOTS: dict[str, tuple[int, int | None]] = {
    "stewart": (2, 3),
    "casing-oscillator": (0, 1),
    "rps3": (0, None),
}


def directions(kind: str) -> tuple[str, ...]:
    """The named directions of a kind (module docs)."""
    return (
        ("push", "pull")
        if _SLOTS[kind][1] is None
        else (
            "push",
            "pull",
            "torque",
            "torque+",
            "torque-",
        )
    )


#: The named directions of every kind (module docs).
DIRECTIONS: dict[str, tuple[str, ...]] = {k: directions(k) for k in _SLOTS}


def native_direction(machine: Mechanism, name: str) -> NativeDirection:
    """The kernel's form of a named direction; ValueError naming the
    direction for an unknown one."""
    names = DIRECTIONS[machine.kind]
    if name not in names:
        raise ValueError(
            f"direction must be one of {', '.join(map(repr, names))} for a {machine.kind} "
            f"machine, or a vector of {machine.legs}; got {short_repr(name)}"
        )
    z, slot = _SLOTS[machine.kind]
    constant = [0.0] * machine.legs
    if name in ("push", "pull"):
        constant[z] = -1.0 if name == "push" else 1.0
        return (constant, None, False)
    assert slot is not None
    sign = -1.0 if name == "torque-" else 1.0
    return (constant, (slot, (0.0, 0.0, sign)), name == "torque")


def parts(machine: Mechanism) -> dict[str, tuple[int, ...]]:
    """The task coordinates by part: ``trans`` (in m) and ``rot`` (in rad)."""
    out = {
        "trans": tuple(i for i, u in enumerate(machine.units) if u == "m"),
        "rot": tuple(i for i, u in enumerate(machine.units) if u == "rad"),
    }
    return {k: v for k, v in out.items() if v}


def missing(what: str, field: str, owner: str = "Mechanism") -> ValueError:
    """The error of a function that needs actuator data the machine lacks."""
    return ValueError(
        f"{what} needs the machine's {field}, which it does not have: "
        f"give {owner}(..., {field.rpartition('.')[2]}=...) or the key in its file"
    )


def _guide(machine: Mechanism, what: str, field: str) -> Any:
    if len(machine.guides) != 1:
        raise ValueError(f"inputs='with-guides' needs a machine with one guide ({what})")
    value = getattr(machine.guides[0], field)
    if value is None:
        raise missing(f"{what} with inputs='with-guides'", f"guide.{field}", "Guide")
    return value


def force_limits(machine: Mechanism, inputs: str, what: str) -> NDArray[np.float64]:
    """``(C, 2)`` push and pull per input; ValueError when absent."""
    if machine.max_force is None:
        raise missing(what, "max_force")
    if inputs != "with-guides":
        return np.ascontiguousarray(machine.max_force)
    g = _guide(machine, what, "max_force")
    return np.vstack([machine.max_force, np.asarray(g, dtype=np.float64)[None, :]])


def stiffnesses(machine: Mechanism, inputs: str, what: str) -> NDArray[np.float64]:
    """``(C,)`` axial stiffness per input; ValueError when absent."""
    if machine.stiffness is None:
        raise missing(what, "stiffness")
    if inputs != "with-guides":
        return np.ascontiguousarray(machine.stiffness)
    return np.append(machine.stiffness, float(_guide(machine, what, "stiffness")))


def leg_limits(machine: Mechanism, what: str, detail: bool) -> tuple[Any, ...]:
    """The kernel's leg limits; ValueError when the data is absent."""
    for field in ("joint_limits", "leg_diameter"):
        if getattr(machine, field) is None:
            raise missing(what, field)
    assert machine.joint_limits is not None and machine.leg_diameter is not None
    up = np.array([0.0, 0.0, 1.0])
    n = machine.legs
    base_axes = np.broadcast_to(up if machine.base_axes is None else machine.base_axes, (n, 3))
    plat = np.broadcast_to(up if machine.platform_axes is None else machine.platform_axes, (n, 3))
    return (
        machine.joint_limits.tolist(),
        machine.leg_diameter.tolist(),
        base_axes.tolist(),
        plat.tolist(),
        detail,
    )


def limit_labels(machine: Mechanism) -> tuple[str, ...]:
    """The limits ``limit_binding`` indexes: each leg's stroke, each leg's
    base and platform joint, and the clearance."""
    return labels_of(machine.names)


def labels_of(names: Sequence[str]) -> tuple[str, ...]:
    """:func:`limit_labels` of legs named ``names``."""
    return (
        *(f"{n} stroke" for n in names),
        *(f"{n} {end} joint" for n in names for end in ("base", "platform")),
        "clearance",
    )


def spec(
    machine: Mechanism,
    *,
    named: Sequence[str] = (),
    wrench: ArrayLike | None = None,
    stiffness: bool = False,
    limits: bool = False,
    detail: bool = False,
    inputs: str = "legs",
    what: str = "capability",
) -> dict[str, Any]:
    """The keyword arguments of the native capability calls."""
    out: dict[str, Any] = {}
    if named or wrench is not None:
        out["max_force"] = force_limits(machine, inputs, what).tolist()
    if named:
        out["directions"] = [native_direction(machine, n) for n in named]
    if wrench is not None:
        out["wrench"] = [float(x) for x in np.asarray(wrench, dtype=np.float64).reshape(-1)]
    if stiffness:
        out["stiffness"] = stiffnesses(machine, inputs, what).tolist()
        out["parts"] = [list(p) for p in parts(machine).values()]
    if limits:
        out["limits"] = leg_limits(machine, what, detail)
    return out


def batch(
    machine: Mechanism,
    poses: NDArray[np.float64],
    options: Mapping[str, Any],
    inputs: str,
    constraint: str | None,
    threads: int | None,
) -> dict[str, NDArray[Any]]:
    """The native batch at ``poses (..., N)``."""
    d: dict[str, NDArray[Any]] = _casing.mechanism_capability(
        machine.native(),
        poses,
        **options,
        inputs=inputs,
        constraint="exact" if constraint is None else constraint,
        threads=threads,
    )
    return d


def grid(
    machine: Mechanism,
    axes: Sequence[NDArray[np.float64]],
    options: Mapping[str, Any],
    inputs: str,
    constraint: str | None,
    normalize_over: str,
    threads: int | None,
) -> dict[str, NDArray[Any]]:
    """The native grid (measures and capability fields) over ``axes``."""
    d: dict[str, NDArray[Any]] = _casing.mechanism_capability_grid(
        machine.native(),
        list(axes),
        **options,
        inputs=inputs,
        constraint="exact" if constraint is None else constraint,
        normalize_over=normalize_over,
        threads=threads,
    )
    return d


def oscillator_mechanism(geometry: Geometry, l5: float | None = None) -> Mechanism:
    """The oscillator as a Mechanism of kind ``"casing-oscillator"``, its
    actuator data with it; l5 as its guide, held at ``l5`` (m; default
    mid-stroke). The same numbers as the Geometry's (same operations)."""
    guides = []
    j = geometry.l5
    if j is not None:
        force = None if j.max_force is None else (float(j.max_force[0]), float(j.max_force[1]))
        guides.append(
            Guide(
                tuple(j.anchor),
                tuple(j.direction),
                tuple(j.stroke),
                j.max_rate,
                (0, 3),
                position=None if l5 is None else float(l5),
                max_force=force,
                stiffness=j.stiffness,
            )
        )
    return Mechanism(
        "casing-oscillator",
        geometry.base,
        geometry.platform,
        geometry.stroke,
        geometry.max_rate,
        guides=guides,
        names=geometry.names,
        max_force=geometry.max_force,
        stiffness=geometry.stiffness,
        joint_limits=geometry.joint_limits,
        leg_diameter=geometry.leg_diameter,
        base_axes=geometry.base_axes,
        platform_axes=geometry.platform_axes,
    )


#: The capability fields of the oscillator's grid (``manipulability_grid(
#: geometry, fields=...)`` and ``capability_grid``), with what each needs.
OSCILLATOR_FIELDS: dict[str, str] = {
    "torque": "max_force",
    "torque_binding": "max_force",
    "push": "max_force",
    "push_binding": "max_force",
    "pull": "max_force",
    "pull_binding": "max_force",
    "trans_stiffness": "stiffness",
    "rot_stiffness": "stiffness",
    "feasible": "joint_limits and leg_diameter",
    "limit_margin": "joint_limits and leg_diameter",
    "limit_binding": "joint_limits and leg_diameter",
}

#: ``units`` and ``long_name`` of each capability field (CF/UDUNITS).
FIELD_ATTRS: dict[str, dict[str, str]] = CAPABILITY_ATTRS


def check_fields(
    fields: Sequence[str], machine: Mechanism, owner: str = "geometry"
) -> dict[str, Any]:
    """What the native pass needs for the capability ``fields`` (names of
    :data:`OSCILLATOR_FIELDS`): the named directions in order, stiffness,
    limits; ValueError naming a field whose data the machine (the
    ``owner``: "geometry" or "machine") lacks, or a torque field of a kind
    without a torque direction (a 3-RPS)."""
    named = [n for n in ("torque", "push", "pull") if n in fields or f"{n}_binding" in fields]
    want_k = any(f in fields for f in ("trans_stiffness", "rot_stiffness"))
    want_l = any(f in fields for f in ("feasible", "limit_margin", "limit_binding"))
    for f in fields:
        need = OSCILLATOR_FIELDS[f]
        have = all(getattr(machine, x) is not None for x in need.split(" and "))
        if not have:
            raise ValueError(
                f"the grid field {f!r} needs the {owner}'s {need}, which it does not have"
            )
        if f.startswith("torque") and "torque" not in DIRECTIONS[machine.kind]:
            raise ValueError(
                f"the grid field {f!r}: a {machine.kind} machine has no rotation about the "
                f"platform's z axis to twist (its named directions: "
                f"{', '.join(DIRECTIONS[machine.kind])})"
            )
    return {"named": named, "stiffness": want_k, "limits": want_l}


def mechanism_grid(
    machine: Mechanism,
    fields: Sequence[str],
    axes: Mapping[str, ArrayLike],
    *,
    inputs: str,
    constraint: str | None,
    normalize_over: str,
    threads: int | None,
) -> MechanismGrid:
    """``manipulability_grid(machine, fields=[...])`` of a Mechanism with
    capability ``fields`` (names of :data:`OSCILLATOR_FIELDS`): its measures
    and those fields in one native pass (the measures bitwise those of the
    grid without them), as a :class:`~casing.mechanism.MechanismGrid` whose
    ``capability`` holds the fields."""
    given = grid_axes(machine, axes)
    plan = check_fields(fields, machine, "machine")
    opts = spec(machine, inputs=inputs, what="the grid's capability fields", **plan)
    d = grid(machine, list(given.values()), opts, inputs, constraint, normalize_over, threads)
    return grid_result(machine, given, d, normalize_over, named_fields(d, plan["named"], fields))


def named_fields(
    d: Mapping[str, NDArray[Any]], named: Sequence[str], fields: Sequence[str]
) -> dict[str, NDArray[Any]]:
    """The native grid's capability arrays by field name (those in ``fields``)."""
    out: dict[str, NDArray[Any]] = {}
    for k, n in enumerate(named):
        out[n] = d["capability"][..., k]
        out[f"{n}_binding"] = d["capability_binding"][..., k].astype(np.int8)
    if "min_stiffness" in d:
        out["trans_stiffness"] = d["min_stiffness"][..., 0]
        out["rot_stiffness"] = d["min_stiffness"][..., 1]
    if "feasible" in d:
        out["feasible"] = d["feasible"]
        out["limit_margin"] = d["limit_margin"]
        out["limit_binding"] = d["limit_binding"].astype(np.int8)
    return {f: np.ascontiguousarray(out[f]) for f in fields if f in out}


#: The capability reductions: name, the field it reduces, its unit (defined
#: with the grid's reductions, ``casing.mechanism.summary``).
REDUCTIONS = DELIVERED
