"""What the casing oscillator delivers (docs/model.md, "What the machine delivers").

Force and torque capability, load factors, task stiffness and the legs'
joint and collision limits. The arithmetic is the machine-independent
native kernels' (``rust/core/capability``), which take per pose the task
Jacobian ``J_v`` (task velocities ``ė = J_v q̇`` for input rates ``q̇``) or
the legs as segments; this module computes those for the oscillator.

Generalised force
-----------------
The task velocity is ``ė = (ż, ωx, ωy, ωz)``; the generalised force
conjugate to it is ``w = (F_z, τx, τy, τz)`` (N, N·m), the force and the
torque (about the base frame's axes, at C) that the machine exerts on the
casing through the upper plate. By virtual work the actuator forces that
hold it are ``f = J_vᵀ w``, positive pushing (extending). ``F_z > 0`` lifts
the casing (pulls it out of the ground), ``F_z < 0`` drives it down.

Named directions (unit generalised forces, per pose):

- ``"push"``: ``(−1, 0, 0, 0)``, driving the casing down into the ground
  (capability in N);
- ``"pull"``: ``(+1, 0, 0, 0)``, pulling it out (N);
- ``"torque+"``, ``"torque-"``: ``(0, ±n)``, twisting it about its own axis
  ``n = R e_z`` in the right-handed and the opposite sense (N·m);
- ``"torque"``: the twisting torque held in both senses, the smaller of the
  two (an oscillator twists the casing back and forth).

A physical load, a force ``F`` at C and a torque ``T`` (base frame), is the
generalised force ``w = Gᵀ [F; T]`` (``G`` of ``casing.jacobians``): a
vertical force and a pure torque are their own components, so push and pull
are vertical; a force along a tilted casing's axis is not (docs/model.md).

Inputs: ``inputs="fixed-l5"`` (default) takes the four actuators l1..l4
with l5 locked; ``"with-l5"`` adds l5 as a fifth input (``J_v5``, 4 × 5),
so its guide actuator carries a share of the load and needs its own
``L5(max_force=..., stiffness=...)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing import capability_mechanism as cm
from casing._arrays import as_real, short_repr
from casing._display import ShortRepr
from casing.geometry import Geometry, check_geometry, missing
from casing.grid import stroke_margins, workspace_axes
from casing.kinematics import Constraint, inverse_kinematics, jacobians, poses_and_l5, rotation
from casing.manipulability import Ellipsoid, Inputs, mechanism_inputs
from casing.mechanism import Mechanism, platform_pose
from casing.mechanism import jacobians as mechanism_jacobians

#: A named direction (module docs).
Direction = Literal["push", "pull", "torque", "torque+", "torque-"]
#: The named directions of ``force_capability`` (module docs).
DIRECTIONS: tuple[str, ...] = ("push", "pull", "torque", "torque+", "torque-")

#: The oscillator's task coordinates by part: the casing's height z (N/m
#: for a stiffness) and the rotation ω (N·m/rad).
PARTS: dict[str, tuple[int, ...]] = {"trans": (0,), "rot": (1, 2, 3)}

INPUTS: tuple[str, ...] = ("fixed-l5", "with-l5")


def _inputs(inputs: object, geo: Geometry) -> bool:
    """True for ``"with-l5"``; errors name ``inputs``."""
    if not isinstance(inputs, str) or inputs not in INPUTS:
        raise ValueError(f"inputs must be one of 'fixed-l5', 'with-l5'; got {short_repr(inputs)}")
    if inputs == "with-l5" and geo.l5 is None:
        raise ValueError("inputs='with-l5' needs a geometry with an l5")
    return inputs == "with-l5"


def _task_jacobian(
    geo: Geometry,
    poses: ArrayLike,
    l5: ArrayLike | None,
    constraint: Constraint,
    with_l5: bool,
    threads: int | None,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """``(poses, J_v or J_v5, singular)`` at the (broadcast) poses."""
    p, at = poses_and_l5(poses, l5)
    jac = jacobians(geo, p, constraint, l5=at, threads=threads)
    jv = jac.J_v5 if with_l5 else jac.J_v
    assert jv is not None  # J_v5 exists for a geometry with an l5
    return np.broadcast_to(p, jac.J_v.shape[:-2] + (4,)), jv, jac.singular


def _names(geo: Geometry, with_l5: bool) -> tuple[str, ...]:
    return (*geo.names, "l5") if with_l5 else geo.names


def _force_limits(geo: Geometry, with_l5: bool, what: str) -> NDArray[np.float64]:
    if geo.max_force is None:
        raise missing(what, "max_force")
    if not with_l5:
        return geo.max_force
    assert geo.l5 is not None
    if geo.l5.max_force is None:
        raise missing(f"{what} with inputs='with-l5'", "l5.max_force", "L5")
    return np.vstack([geo.max_force, geo.l5.max_force[None, :]])


def casing_axis(poses: NDArray[np.float64]) -> NDArray[np.float64]:
    """``n = R e_z`` (..., 3) at poses (..., 4): the casing's axis, base frame."""
    r = rotation(poses[..., 1], poses[..., 2], poses[..., 3])
    return np.ascontiguousarray(r[..., :, 2])


def _unit(poses: NDArray[np.float64], name: str) -> NDArray[np.float64]:
    lead = poses.shape[:-1]
    d = np.zeros(lead + (4,))
    if name in ("push", "pull"):
        d[..., 0] = -1.0 if name == "push" else 1.0
    else:
        d[..., 1:] = casing_axis(poses) * (-1.0 if name == "torque-" else 1.0)
    return d


def _vector(
    name: str, value: ArrayLike, jv: NDArray[np.float64], singular: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """A generalised force ``(..., 4)`` and the Jacobians and flags, broadcast
    to one leading shape (C-contiguous); errors name ``name``."""
    d = as_real(name, value)
    m = jv.shape[-2]
    if d.ndim == 0 or d.shape[-1] != m:
        raise ValueError(f"{name} must have shape ({m},) or (..., {m}), got {d.shape}")
    try:
        lead = np.broadcast_shapes(d.shape[:-1], jv.shape[:-2])
    except ValueError:
        raise ValueError(
            f"{name} of shape {d.shape} does not broadcast against the poses' {jv.shape[:-2]}"
        ) from None
    if not np.all(np.isfinite(d)):
        bad = np.argwhere(~np.isfinite(d))[0]
        raise ValueError(f"{name}[{', '.join(map(str, bad))}] must be finite")
    return (
        np.ascontiguousarray(np.broadcast_to(d, lead + (m,))),
        np.ascontiguousarray(np.broadcast_to(jv, lead + jv.shape[-2:])),
        np.broadcast_to(singular, lead).copy(),
    )


def _machine_poses(machine: Mechanism, poses: ArrayLike, l5: object) -> NDArray[np.float64]:
    """Poses ``(..., N)`` of a Mechanism; ``l5`` refused (its guide is held
    at the guide's position)."""
    if l5 is not None:
        raise ValueError(
            "l5: only for a casing.Geometry (a Mechanism's guide is held at its position)"
        )
    p = as_real("poses", poses)
    if p.ndim == 0 or p.shape[-1] != machine.legs:
        names = ", ".join(machine.coordinates)
        raise ValueError(f"poses must have shape (..., {machine.legs}) as ({names}), got {p.shape}")
    return p


def _machine_names(machine: Mechanism, inputs: str) -> tuple[str, ...]:
    return (*machine.names, "guide") if inputs == "with-guides" else machine.names


def _machine_jv(
    machine: Mechanism, p: NDArray[np.float64], inputs: str, constraint: str, threads: int | None
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    jac = mechanism_jacobians(machine, p, constraint, inputs=inputs, threads=threads)
    return np.ascontiguousarray(jac.J_v), jac.singular


def _platform_unit(
    machine: Mechanism, p: NDArray[np.float64], name: str, threads: int | None
) -> NDArray[np.float64]:
    """A named direction per pose (module docs of ``casing.capability_mechanism``)."""
    constant, turned, _ = cm.native_direction(machine, name)
    d = np.broadcast_to(np.array(constant), p.shape[:-1] + (machine.legs,)).copy()
    if turned is not None:
        slot, axis = turned
        full = platform_pose(machine, p, threads=threads)
        r = rotation(full[..., 3], full[..., 4], full[..., 5])
        d[..., slot : slot + 3] += r @ np.array(axis)
    return d


def _machine_force_capability(
    machine: Mechanism,
    poses: ArrayLike,
    direction: str | ArrayLike,
    l5: object,
    inputs: str,
    constraint: str,
    threads: int | None,
) -> dict[str, Any]:
    p = _machine_poses(machine, poses, l5)
    inp = mechanism_inputs(inputs)
    if isinstance(direction, str):
        cm.native_direction(machine, direction)  # the name checked first
        senses = ["torque+", "torque-"] if direction == "torque" else [direction]
        opts = cm.spec(machine, named=senses, inputs=inp, what="force_capability")
        out = cm.batch(machine, p, opts, inp, constraint, threads)
        alpha, binding = out["capability"][..., 0], out["capability_binding"][..., 0]
        d = _platform_unit(machine, p, senses[0], threads)
        if len(senses) == 2:
            # as the kernel's "both senses": the second where strictly smaller
            a2, b2 = out["capability"][..., 1], out["capability_binding"][..., 1]
            second = a2 < alpha
            alpha = np.where(second, a2, alpha)
            binding = np.where(second, b2, binding)
            d = np.where(second[..., None], -d, d)
        singular = out["singular"]
    else:
        limits = cm.force_limits(machine, inp, "force_capability")
        jv, singular = _machine_jv(machine, p, inp, constraint, threads)
        d, jv, singular = _vector("direction", direction, jv, singular)
        zero = np.all(d == 0.0, axis=-1)
        if np.any(zero):
            raise ValueError(
                f"direction must not be zero (at pose {np.argwhere(zero)[0].tolist()})"
            )
        alpha, binding = _casing.force_capability(jv, limits, d, threads)
    return {
        "capability": np.asarray(alpha),
        "binding": np.asarray(binding).astype(np.int8),
        "direction": d,
        "singular": np.asarray(singular),
        "names": _machine_names(machine, inp),
    }


@dataclass(frozen=True, repr=False)
class ForceCapability(ShortRepr):
    """The largest load held along a direction, at poses of leading shape ``...``.

    Attributes
    ----------
    capability : ndarray, shape (...)
        The largest ``α >= 0`` for which the generalised force ``α·d`` is held
        with every actuator force within ``−pull <= f <= push``: N for
        ``"push"``/``"pull"``, N·m for the torques, and for a vector ``d``
        the multiple of it. ``inf`` where no actuator is loaded, NaN where
        singular.
    binding : ndarray of int8, shape (...)
        Index into ``names`` of the actuator at its limit (−1 where
        ``capability`` is inf or NaN).
    direction : ndarray, shape (..., 4)
        ``d`` per pose (for ``"torque"``, the sense that binds).
    singular : ndarray of bool, shape (...)
    names : tuple of str
        The actuators (l1..l4, and ``"l5"`` with ``inputs="with-l5"``).
    """

    capability: NDArray[np.float64]
    binding: NDArray[np.int8]
    direction: NDArray[np.float64]
    singular: NDArray[np.bool_]
    names: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.capability.shape)


def force_capability(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    direction: str | ArrayLike = "torque",
    *,
    l5: ArrayLike | None = None,
    inputs: Inputs | Literal["legs", "with-guides"] = "fixed-l5",
    constraint: Constraint = "exact",
    threads: int | None = None,
) -> ForceCapability:
    """The largest generalised force held along ``direction`` (module docs).

    With ``c = J_vᵀ d`` the actuator forces per unit of ``d``,
    ``α* = min_i (push_i / c_i where c_i > 0, pull_i / (−c_i) where
    c_i < 0)``: exact, since the forces are linear in the load (no LP).

    Parameters
    ----------
    geometry : Geometry or Mechanism
        With ``max_force`` (and ``l5.max_force`` for ``inputs="with-l5"``).
        For a ``Mechanism`` the poses are its task coordinates ``(..., N)``,
        the generalised force is conjugate to its task velocities (``(F,
        τ)`` at the platform origin for a hexapod), the named directions
        are those of ``casing.capability_mechanism.DIRECTIONS`` (computed
        in the kernel's pass, as the grid's fields), ``inputs`` is
        ``"legs"`` or ``"with-guides"`` (the guide's ``max_force``) and
        ``l5`` does not apply.
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    direction : str or array_like, shape (4,) or (..., 4)
        One of :data:`DIRECTIONS`, or a generalised force
        ``(F_z, τx, τy, τz)`` (N, N·m; not zero), broadcast against the poses.
    l5 : array_like, optional
        l5 (m), broadcast against the poses (default mid-stroke).
    inputs : {"fixed-l5", "with-l5"}
        Whether l5 is a fifth input carrying load (module docs).
    constraint : {"exact", "paper"}
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    ForceCapability

    Raises
    ------
    ValueError
        A geometry without ``max_force``; an unknown direction name, a zero,
        non-finite or wrongly shaped direction; bad poses, l5 or ``inputs``.
    """
    if isinstance(geometry, Mechanism):
        return ForceCapability(
            **_machine_force_capability(geometry, poses, direction, l5, inputs, constraint, threads)
        )
    geo = check_geometry(geometry)
    with_l5 = _inputs(inputs, geo)
    limits = _force_limits(geo, with_l5, "force_capability")
    p, jv, singular = _task_jacobian(geo, poses, l5, constraint, with_l5, threads)
    jv = np.ascontiguousarray(jv)
    if isinstance(direction, str):
        if direction not in DIRECTIONS:
            raise ValueError(
                f"direction must be one of {', '.join(map(repr, DIRECTIONS))} or a "
                f"4-vector; got {short_repr(direction)}"
            )
        senses = ["torque+", "torque-"] if direction == "torque" else [direction]
        results = []
        for s in senses:
            d = _unit(p, s)
            alpha, binding = _casing.force_capability(jv, limits, d, threads)
            results.append((alpha, binding, d))
        alpha, binding, d = results[0]
        if len(results) == 2:
            alpha2, binding2, d2 = results[1]
            # the smaller sense; NaN (singular) stays NaN
            second = alpha2 < alpha
            alpha = np.where(second, alpha2, alpha)
            binding = np.where(second, binding2, binding)
            d = np.where(second[..., None], d2, d)
    else:
        d, jv, singular = _vector("direction", direction, jv, singular)
        zero = np.all(d == 0.0, axis=-1)
        if np.any(zero):
            raise ValueError(
                f"direction must not be zero (at pose {np.argwhere(zero)[0].tolist()})"
            )
        alpha, binding = _casing.force_capability(jv, limits, d, threads)
    return ForceCapability(
        capability=np.asarray(alpha),
        binding=np.asarray(binding, dtype=np.int8),
        direction=d,
        singular=singular,
        names=_names(geo, with_l5),
    )


@dataclass(frozen=True, repr=False)
class LoadFactor(ShortRepr):
    """The share of the actuators' limits a load takes, at poses of shape ``...``.

    Attributes
    ----------
    factor : ndarray, shape (...)
        ``max_i`` of ``f_i / push_i`` (``f_i > 0``) or ``−f_i / pull_i``
        (``f_i < 0``): the machine holds the load where ``factor <= 1``, and
        ``1 / factor`` is its margin as a multiple of the load. NaN where
        singular.
    binding : ndarray of int8, shape (...)
        Index into ``names`` of the actuator with that share (−1 where no
        actuator is loaded or the pose is singular).
    forces : ndarray, shape (..., C)
        The actuator forces ``f = J_vᵀ w`` (N, positive pushing).
    singular : ndarray of bool, shape (...)
    names : tuple of str
    """

    factor: NDArray[np.float64]
    binding: NDArray[np.int8]
    forces: NDArray[np.float64]
    singular: NDArray[np.bool_]
    names: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.factor.shape)

    @property
    def holds(self) -> NDArray[np.bool_]:
        """``factor <= 1``: every actuator within its limits (False where singular)."""
        return np.asarray(self.factor <= 1.0)


def load_factor(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    wrench: ArrayLike,
    *,
    l5: ArrayLike | None = None,
    inputs: Inputs | Literal["legs", "with-guides"] = "fixed-l5",
    constraint: Constraint = "exact",
    threads: int | None = None,
) -> LoadFactor:
    """How much of the actuators' limits holding ``wrench`` takes (module docs).

    Parameters
    ----------
    geometry : Geometry
        With ``max_force`` (and ``l5.max_force`` for ``inputs="with-l5"``).
    poses : array_like, shape (..., 4)
    wrench : array_like, shape (4,) or (..., 4)
        The required generalised force ``(F_z, τx, τy, τz)`` (N, N·m) the
        machine exerts on the casing, broadcast against the poses (1,500 kN·m
        of torque about z while pushing 500 kN: ``(-5e5, 0, 0, 1.5e6)``).
    l5, inputs, constraint, threads
        As for :func:`force_capability`.

    Returns
    -------
    LoadFactor

    Raises
    ------
    ValueError
        A geometry without ``max_force``; a non-finite or wrongly shaped
        wrench; bad poses, l5 or ``inputs``.
    """
    if isinstance(geometry, Mechanism):
        p = _machine_poses(geometry, poses, l5)
        inp = mechanism_inputs(inputs)
        limits = cm.force_limits(geometry, inp, "load_factor")
        jv, singular = _machine_jv(geometry, p, inp, constraint, threads)
        names = _machine_names(geometry, inp)
    else:
        geo = check_geometry(geometry)
        with_l5 = _inputs(inputs, geo)
        limits = _force_limits(geo, with_l5, "load_factor")
        _, jv, singular = _task_jacobian(geo, poses, l5, constraint, with_l5, threads)
        names = _names(geo, with_l5)
    w, jv, singular = _vector("wrench", wrench, jv, singular)
    factor, binding, forces = _casing.load_factor(jv, limits, w, threads)
    return LoadFactor(
        factor=np.asarray(factor),
        binding=np.asarray(binding, dtype=np.int8),
        forces=np.asarray(forces),
        singular=singular,
        names=names,
    )


@dataclass(frozen=True, repr=False)
class Stiffness(ShortRepr):
    """Task compliance and stiffness at poses of leading shape ``...``.

    A load ``w = (F_z, τ)`` on the casing moves it by ``δe = C w`` (``δz``
    in m, the rotation ``δθ`` in rad) with ``C = J_v diag(1/k) J_vᵀ``, the
    actuators yielding ``f_i / k_i``.

    Attributes
    ----------
    compliance : ndarray, shape (..., 4, 4)
        ``C``: m/N in the z block, rad/(N·m) in the rotation block, m/(N·m)
        = rad/N across.
    matrix : ndarray, shape (..., 4, 4)
        The stiffness ``K = C⁻¹`` (N/m, N·m/rad, N/rad across); NaN where
        ``C`` is not positive definite (singular).
    trans : ndarray, shape (...)
        The smallest stiffness against a vertical force, the torques held at
        zero: ``1 / C_zz`` (N/m).
    rot : ndarray, shape (...)
        The smallest stiffness against a torque of any direction, the
        vertical force held at zero: ``1 / λ_max(C_ωω)`` (N·m/rad).
    along : ndarray or None, shape (...)
        With a direction ``d``: ``dᵀ C d / dᵀ d``, the displacement along
        ``d`` per unit load along it.
    singular : ndarray of bool, shape (...)
    """

    compliance: NDArray[np.float64]
    matrix: NDArray[np.float64]
    trans: NDArray[np.float64]
    rot: NDArray[np.float64]
    along: NDArray[np.float64] | None
    singular: NDArray[np.bool_]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.trans.shape)


def stiffness(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    direction: str | ArrayLike | None = None,
    *,
    l5: ArrayLike | None = None,
    inputs: Inputs | Literal["legs", "with-guides"] = "fixed-l5",
    constraint: Constraint = "exact",
    threads: int | None = None,
) -> Stiffness:
    """The task compliance and stiffness of the actuators' axial stiffnesses.

    Parameters
    ----------
    geometry : Geometry
        With ``stiffness`` (and ``l5.stiffness`` for ``inputs="with-l5"``).
    poses : array_like, shape (..., 4)
    direction : str or array_like, optional
        A named direction of :data:`DIRECTIONS` but ``"torque"`` (whose two
        senses are one line here: use ``"torque+"``), or a generalised force
        ``(..., 4)``; gives ``along``.
    l5, inputs, constraint, threads
        As for :func:`force_capability`.

    Returns
    -------
    Stiffness

    Raises
    ------
    ValueError
        A geometry without ``stiffness``; a bad direction; bad poses, l5 or
        ``inputs``.
    """
    if isinstance(geometry, Mechanism):
        return _machine_stiffness(geometry, poses, direction, l5, inputs, constraint, threads)
    geo = check_geometry(geometry)
    with_l5 = _inputs(inputs, geo)
    if geo.stiffness is None:
        raise missing("stiffness", "stiffness")
    k = geo.stiffness
    if with_l5:
        assert geo.l5 is not None
        if geo.l5.stiffness is None:
            raise missing("stiffness with inputs='with-l5'", "l5.stiffness", "L5")
        k = np.append(k, geo.l5.stiffness)
    p, jv, singular = _task_jacobian(geo, poses, l5, constraint, with_l5, threads)
    d = None
    if direction is not None:
        if isinstance(direction, str):
            names = [n for n in DIRECTIONS if n != "torque"]
            if direction not in names:
                raise ValueError(
                    f"direction must be one of {', '.join(map(repr, names))} or a 4-vector; "
                    f"got {short_repr(direction)}"
                )
            d = _unit(p, direction)
        else:
            d, jv, singular = _vector("direction", direction, jv, singular)
    parts = [list(PARTS["trans"]), list(PARTS["rot"])]
    return _stiffness_of(
        np.ascontiguousarray(jv), np.ascontiguousarray(k), parts, d, singular, threads
    )


def _stiffness_of(
    jv: NDArray[np.float64],
    k: NDArray[np.float64],
    parts: list[list[int]],
    d: NDArray[np.float64] | None,
    singular: NDArray[np.bool_],
    threads: int | None,
) -> Stiffness:
    """The native task stiffness of ``J_v`` and ``k`` as a ``Stiffness``."""
    out: dict[str, Any] = _casing.task_stiffness(jv, k, parts, d, threads)
    smallest = out["smallest"]
    return Stiffness(
        compliance=out["compliance"],
        matrix=out["stiffness"],
        trans=np.array(smallest[..., 0]),
        rot=np.array(smallest[..., 1]),
        along=out.get("along"),
        singular=singular,
    )


def _machine_stiffness(
    machine: Mechanism,
    poses: ArrayLike,
    direction: str | ArrayLike | None,
    l5: object,
    inputs: str,
    constraint: str,
    threads: int | None,
) -> Stiffness:
    p = _machine_poses(machine, poses, l5)
    inp = mechanism_inputs(inputs)
    k = cm.stiffnesses(machine, inp, "stiffness")
    jv, singular = _machine_jv(machine, p, inp, constraint, threads)
    d = None
    if direction is not None:
        if isinstance(direction, str):
            if direction == "torque":
                raise ValueError("direction 'torque' has two senses; use 'torque+' or 'torque-'")
            d = _platform_unit(machine, p, direction, threads)
        else:
            d, jv, singular = _vector("direction", direction, jv, singular)
    by_part = cm.parts(machine)
    return _stiffness_of(jv, k, [list(v) for v in by_part.values()], d, singular, threads)


def force_ellipsoid(
    geometry: Geometry | Mechanism,
    pose: ArrayLike,
    *,
    part: str = "torque",
    l5: ArrayLike | None = None,
    inputs: str = "fixed-l5",
    constraint: Constraint = "exact",
) -> Ellipsoid:
    """The force or torque ellipsoid at one pose or a batch, beside the velocity ones.

    The generalised forces of one part of the task (the other part held at
    zero) whose actuator forces ``f = J_vᵀ w`` lie in the ball
    ``Σ (f_i / F_i)² <= 1``, ``F_i`` the smaller of each input's push and
    pull: with ``J_v[part] diag(1/F) = U S Vᵀ`` (the part's rows of
    ``J_v``) the ellipsoid has semi-axes ``1 / s_j`` along ``U_j``. It lies
    inside the loads the machine holds (the ball inside the box of forces)
    and touches their boundary where the box does; its shortest axis is the
    weakest direction.

    Parameters
    ----------
    geometry : Geometry or Mechanism
    pose : array_like, shape (..., N)
        The machine's task coordinates (``(z, roll, pitch, yaw)`` for the
        oscillator), m and rad.
    part : {"torque", "force"}
        ``"torque"``: the torques ``τ`` conjugate to the task's rotation
        coordinates (N·m: a hexapod's ``(τx, τy, τz)`` at the platform
        origin, the oscillator's about C; a 3-RPS's two, per rad of roll
        and pitch, in the first two axes with a third semi-axis 0);
        ``"force"``: the forces ``F`` conjugate to its translations (N; a
        hexapod's ``(Fx, Fy, Fz)``). A part of one coordinate (the
        oscillator's and a 3-RPS's ``F_z``) is refused: its range is the
        push and pull capability (``force_capability``).
    l5 : array_like, optional
        A Geometry's l5 (m; default mid-stroke).
    inputs : str
        ``"fixed-l5"`` or ``"with-l5"`` for a Geometry, ``"legs"`` or
        ``"with-guides"`` for a Mechanism.
    constraint : {"exact", "paper"}

    Returns
    -------
    Ellipsoid
        ``part="torque"`` or ``"force"``: centre (m; C for the oscillator,
        the platform origin for a Mechanism), semi-axes (N·m or N, longest
        first), directions (columns, in the part's coordinates), singular;
        NaN where singular or unsolved.

    Raises
    ------
    ValueError
        A machine without ``max_force``; an unknown part or one of a single
        coordinate; bad poses, l5 or ``inputs``.
    """
    if part not in ("torque", "force"):
        raise ValueError(f"part must be 'torque' or 'force', got {short_repr(part)}")
    if isinstance(geometry, Mechanism):
        return _machine_force_ellipsoid(geometry, pose, part, l5, inputs, constraint)
    geo = check_geometry(geometry)
    if part == "force":
        raise ValueError(
            "part 'force': the oscillator's translational part is the one coordinate z, whose "
            "range is the push and pull capability (force_capability)"
        )
    with_l5 = _inputs(inputs, geo)
    limits = _force_limits(geo, with_l5, "force_ellipsoid")
    p, jv, singular = _task_jacobian(geo, pose, l5, constraint, with_l5, None)
    n = casing_axis(p)
    centre = (p[..., 0] / n[..., 2])[..., None] * n
    return _ellipsoid(jv[..., 1:, :], limits.min(axis=1), centre, singular, part)


def _ellipsoid(
    rows: NDArray[np.float64],
    f: NDArray[np.float64],
    centre: NDArray[np.float64],
    singular: NDArray[np.bool_],
    part: str,
) -> Ellipsoid:
    """The ellipsoid of ``rows`` (..., k, C) of ``J_v`` (k = 2 or 3) and the
    inputs' force limits ``f`` (C,); a part of two coordinates is padded
    with a third semi-axis 0 along the third axis."""
    b = rows / f
    bad = ~np.all(np.isfinite(b), axis=(-2, -1))
    b = np.where(bad[..., None, None], 0.0, b)
    u, s, _ = np.linalg.svd(b)
    with np.errstate(divide="ignore"):
        semi = 1.0 / s[..., ::-1]
    directions = u[..., :, ::-1]
    k = rows.shape[-2]
    if k < 3:
        lead = rows.shape[:-2]
        semi = np.concatenate([semi, np.zeros(lead + (3 - k,))], axis=-1)
        full = np.zeros(lead + (3, 3))
        full[..., :k, :k] = directions
        full[..., k:, k:] = np.eye(3 - k)
        directions = full
    semi = np.where(bad[..., None], np.nan, semi)
    directions = np.where(bad[..., None, None], np.nan, directions)
    flags: bool | NDArray[np.bool_] = bool(singular) if singular.ndim == 0 else singular
    return Ellipsoid(np.ascontiguousarray(centre), semi, directions, flags, part=part)


def _machine_force_ellipsoid(
    machine: Mechanism,
    pose: ArrayLike,
    part: str,
    l5: object,
    inputs: str,
    constraint: str,
) -> Ellipsoid:
    """:func:`force_ellipsoid` of a Mechanism."""
    p = _machine_poses(machine, pose, l5)
    inp = mechanism_inputs(inputs)
    limits = cm.force_limits(machine, inp, "force_ellipsoid")
    rows = cm.parts(machine).get("rot" if part == "torque" else "trans", ())
    if len(rows) < 2:
        names = ", ".join(machine.coordinates[i] for i in rows) or "none"
        raise ValueError(
            f"part {part!r}: a {machine.kind} machine has one {part} coordinate ({names}) at "
            "most, whose range is the push and pull capability (force_capability)"
        )
    jv, singular = _machine_jv(machine, p, inp, constraint, None)
    centre = platform_pose(machine, p)[..., :3]
    return _ellipsoid(jv[..., list(rows), :], limits.min(axis=1), centre, singular, part)


@dataclass(frozen=True, repr=False)
class Limits(ShortRepr):
    """Every limit of a pose (docs/model.md), at poses of leading shape ``...``.

    A pose is reachable when every length is within its stroke, and
    feasible when also every joint is within its cone and no two legs
    (cylinders of their diameters) touch. Margins are positive inside a
    limit and negative past it, each in its own unit; ``margin`` compares
    them as shares (the stroke margin over the stroke, the joint margin
    over its cone angle, the clearance over the two legs' radii), so that
    ``binding`` names the limit nearest to binding.

    Attributes
    ----------
    reachable, feasible : ndarray of bool, shape (...)
    stroke_margin : ndarray, shape (...)
        ``min_i min(L_i − L_min, L_max − L_i)`` (m).
    joint_angles : ndarray, shape (..., 4, 2)
        Per leg the angles ``(base, platform)`` between the leg ``P_i − B_i``
        and its joints' axes (rad): ``base_axes`` (default ``e_z``) and
        ``R platform_axes`` (default ``R e_z``).
    joint_margin : ndarray, shape (...)
        The least ``θ_max − θ`` over the eight joints (rad).
    clearance : ndarray, shape (...)
        The least distance between two legs' axes less their radii (m); inf
        when no pair is checked. l1 and l4 share their base joint and are
        not checked against each other.
    clearance_pair : ndarray of int8, shape (..., 2)
        The two legs with that clearance (−1, −1 when none).
    margin : ndarray, shape (...)
        The least of the shares above (1 for a pose at no limit's edge).
    binding : ndarray of int8, shape (...)
        Index into ``labels`` of the limit with that share.
    labels : tuple of str
        ``"<name> stroke"`` per actuator (and ``"l5 stroke"`` where l5 was
        given per pose), ``"<name> base joint"``, ``"<name> platform
        joint"`` per actuator, and ``"clearance"``.
    """

    reachable: NDArray[np.bool_]
    feasible: NDArray[np.bool_]
    stroke_margin: NDArray[np.float64]
    joint_angles: NDArray[np.float64]
    joint_margin: NDArray[np.float64]
    clearance: NDArray[np.float64]
    clearance_pair: NDArray[np.int8]
    margin: NDArray[np.float64]
    binding: NDArray[np.int8]
    labels: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.feasible.shape)


def legs(
    geometry: Geometry, poses: ArrayLike, l5: ArrayLike | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The legs as segments: base joints, platform joints (m, base frame)
    and the casing axis ``n = R e_z``; shapes (..., 4, 3), (..., 4, 3), (..., 3)."""
    geo = check_geometry(geometry)
    p, at = poses_and_l5(poses, l5)
    p = as_real("poses", p)
    if p.ndim == 0 or p.shape[-1] != 4:
        raise ValueError(f"poses must have shape (..., 4), got {p.shape}")
    r = rotation(p[..., 1], p[..., 2], p[..., 3])
    n = r[..., :, 2]
    centre = (p[..., 0] / n[..., 2])[..., None] * n
    platform = centre[..., None, :] + np.einsum("...ij,kj->...ki", r, geo.platform)
    base = np.broadcast_to(geo.base, platform.shape).copy()
    if geo.l5 is not None and at is not None:
        joint = geo.l5.joint(at)
        base[..., 0, :] = joint
        base[..., 3, :] = joint
    return base, platform, n


def limits(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    *,
    l5: ArrayLike | None = None,
    threads: int | None = None,
) -> Limits:
    """Stroke, joint and collision limits at every pose (see :class:`Limits`).

    Parameters
    ----------
    geometry : Geometry
        With ``joint_limits`` and ``leg_diameter``.
    poses : array_like, shape (..., 4)
    l5 : array_like, optional
        l5 (m), broadcast against the poses; default mid-stroke (then l5's
        stroke is not one of the limits: it is always inside).
    threads : int, optional

    Raises
    ------
    ValueError
        A geometry without ``joint_limits`` or ``leg_diameter``; bad poses or l5.
    """
    if isinstance(geometry, Mechanism):
        return _machine_limits(geometry, poses, l5, threads)
    geo = check_geometry(geometry)
    for field in ("joint_limits", "leg_diameter"):
        if getattr(geo, field) is None:
            raise missing("limits", field)
    assert geo.joint_limits is not None and geo.leg_diameter is not None
    # the lengths check the poses (tilt, finiteness) with the native messages
    p, at = poses_and_l5(poses, l5)
    lengths = inverse_kinematics(geo, p, at, threads=threads)
    base, platform, _ = legs(geo, p, at)
    lead = lengths.shape[:-1]
    base = np.ascontiguousarray(np.broadcast_to(base, lead + (4, 3)))
    platform = np.ascontiguousarray(np.broadcast_to(platform, lead + (4, 3)))
    r = rotation(p[..., 1], p[..., 2], p[..., 3])
    up = np.array([0.0, 0.0, 1.0])
    in_base = up if geo.base_axes is None else geo.base_axes
    base_axes = np.ascontiguousarray(np.broadcast_to(in_base, lead + (4, 3)))
    on_plate = np.broadcast_to(up if geo.platform_axes is None else geo.platform_axes, (4, 3))
    turned = np.einsum("...ij,kj->...ki", r, on_plate)
    platform_axes = np.ascontiguousarray(np.broadcast_to(turned, lead + (4, 3)))
    angles, clearance, pair = _casing.leg_limits(
        base, platform, base_axes, platform_axes, geo.leg_diameter, threads
    )
    stroke = stroke_margins(geo, lengths, at, with_l5=at is not None)
    joint = geo.joint_limits - angles
    joint_margin = joint.min(axis=(-2, -1))
    # shares: stroke margins over the stroke, joints over their cones,
    # clearance over the two radii
    strokes = [(lengths[..., i], geo.stroke[i]) for i in range(4)]
    if at is not None and geo.l5 is not None:
        strokes.append((np.broadcast_to(at, lead), geo.l5.stroke))
    shares = [np.minimum(x - lo, hi - x) / (hi - lo) for x, (lo, hi) in strokes]
    shares += [joint[..., i, e] / geo.joint_limits[i, e] for i in range(4) for e in range(2)]
    radii = np.where(
        pair[..., 0] >= 0,
        0.5 * (geo.leg_diameter[np.maximum(pair[..., 0], 0)] + geo.leg_diameter[pair[..., 1]]),
        1.0,
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(
            radii > 0, clearance / np.where(radii > 0, radii, 1.0), np.sign(clearance) * np.inf
        )
    shares.append(np.where(np.isposinf(clearance), np.inf, share))
    stacked = np.stack(np.broadcast_arrays(*shares), axis=-1)
    binding = np.argmin(np.where(np.isnan(stacked), np.inf, stacked), axis=-1).astype(np.int8)
    margin = np.min(stacked, axis=-1)
    labels = [f"{name} stroke" for name in geo.names]
    if at is not None and geo.l5 is not None:
        labels.append("l5 stroke")
    labels += [f"{name} {end} joint" for name in geo.names for end in ("base", "platform")]
    labels.append("clearance")
    reachable = stroke.margin >= 0
    feasible = reachable & (joint_margin >= 0) & (clearance >= 0)
    return Limits(
        reachable=np.asarray(reachable),
        feasible=np.asarray(feasible),
        stroke_margin=stroke.margin,
        joint_angles=angles,
        joint_margin=np.asarray(joint_margin),
        clearance=np.asarray(clearance),
        clearance_pair=np.asarray(pair, dtype=np.int8),
        margin=np.asarray(margin),
        binding=binding,
        labels=tuple(labels),
    )


def _machine_limits(
    machine: Mechanism, poses: ArrayLike, l5: object, threads: int | None
) -> Limits:
    """A Mechanism's limits from the kernel: every leg's stroke, its two
    joints and the clearance (a guide held at its position is no limit)."""
    p = _machine_poses(machine, poses, l5)
    opts = cm.spec(machine, limits=True, detail=True, what="limits")
    out = cm.batch(machine, p, opts, "legs", None, threads)
    return Limits(
        reachable=out["reachable"],
        feasible=out["feasible"],
        stroke_margin=out["stroke_margin"],
        joint_angles=out["joint_angles"],
        joint_margin=out["joint_margin"],
        clearance=out["clearance"],
        clearance_pair=out["clearance_pair"].astype(np.int8),
        margin=out["limit_margin"],
        binding=out["limit_binding"].astype(np.int8),
        labels=cm.limit_labels(machine),
    )


def feasible(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    *,
    l5: ArrayLike | None = None,
    threads: int | None = None,
) -> NDArray[np.bool_]:
    """Whether each pose is feasible: within every stroke, every joint's
    cone, and no two legs touching (``limits(...).feasible``)."""
    return limits(geometry, poses, l5=l5, threads=threads).feasible


#: ``units`` and ``long_name`` of the variables of ``CapabilityGrid.to_xarray``.
CAPABILITY_ATTRS: dict[str, dict[str, str]] = {
    "torque": {
        "units": "N m",
        "long_name": "twisting torque held in both senses about the casing axis",
    },
    "torque_binding": {"long_name": "the actuator at its limit under that torque, -1 if none"},
    "push": {"units": "N", "long_name": "largest force driving the casing down"},
    "pull": {"units": "N", "long_name": "largest force pulling the casing out"},
    "trans_stiffness": {"units": "N m-1", "long_name": "stiffness against a vertical force"},
    "rot_stiffness": {"units": "N m rad-1", "long_name": "smallest stiffness against a torque"},
    "reachable": {"long_name": "every actuator length within its stroke limits"},
    "feasible": {"long_name": "reachable, every joint within its cone, no two legs touching"},
}


@dataclass(frozen=True, repr=False)
class CapabilityGrid(ShortRepr):
    """What the machine delivers over the grid ``z × roll × pitch × yaw``.

    Every array has shape ``(len(z), len(roll), len(pitch), len(yaw))``, the
    shape of ``manipulability_grid``'s fields on the same axes; a field whose
    data the geometry lacks is None.

    Attributes
    ----------
    z, roll, pitch, yaw : ndarray, 1-D
        The axes (m, rad).
    torque, push, pull : ndarray or None
        ``force_capability`` along ``"torque"``, ``"push"``, ``"pull"``
        (N·m, N; with ``max_force``).
    torque_binding : ndarray of int8 or None
        The actuator (index into ``names``) binding the torque.
    trans_stiffness, rot_stiffness : ndarray or None
        ``stiffness(...).trans``, ``.rot`` (N/m, N·m/rad; with ``stiffness``).
    reachable : ndarray of bool
    feasible : ndarray of bool or None
        With ``joint_limits`` and ``leg_diameter`` (``casing.limits``).
    names : tuple of str
    """

    z: NDArray[np.float64]
    roll: NDArray[np.float64]
    pitch: NDArray[np.float64]
    yaw: NDArray[np.float64]
    torque: NDArray[np.float64] | None
    torque_binding: NDArray[np.int8] | None
    push: NDArray[np.float64] | None
    pull: NDArray[np.float64] | None
    trans_stiffness: NDArray[np.float64] | None
    rot_stiffness: NDArray[np.float64] | None
    reachable: NDArray[np.bool_]
    feasible: NDArray[np.bool_] | None
    names: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.reachable.shape)

    def to_xarray(self) -> Any:
        """The grid as an ``xarray.Dataset``: dims ``("z", "roll", "pitch",
        "yaw")``, every field that was computed, with ``units`` and
        ``long_name`` (``CAPABILITY_ATTRS``). Needs xarray."""
        try:
            import xarray as xr
        except ImportError:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_xarray() needs xarray: pip install 'casing[xarray]' (or pip install xarray)"
            ) from None
        dims = ("z", "roll", "pitch", "yaw")
        data = {
            name: (dims, getattr(self, name), dict(attrs))
            for name, attrs in CAPABILITY_ATTRS.items()
            if getattr(self, name) is not None
        }
        coords = {
            "z": ("z", self.z, {"units": "m"}),
            "roll": ("roll", self.roll, {"units": "rad"}),
            "pitch": ("pitch", self.pitch, {"units": "rad"}),
            "yaw": ("yaw", self.yaw, {"units": "rad"}),
        }
        return xr.Dataset(data, coords=coords, attrs={"actuators": ", ".join(self.names)})


@dataclass(frozen=True, repr=False)
class MechanismCapabilityGrid(ShortRepr):
    """What a Mechanism delivers over the grid of its task coordinates.

    Attributes
    ----------
    axes : dict of str to ndarray
        One axis per task coordinate, in the task's order (m, rad).
    units : dict of str to str
    fields : dict of str to ndarray
        Each of shape ``shape``: ``push``, ``pull`` (and ``torque`` where
        the kind has it) with their ``_binding`` (with ``max_force``),
        ``load_factor`` and ``load_binding`` (with ``wrench``),
        ``trans_stiffness`` and ``rot_stiffness`` (with ``stiffness``),
        ``feasible``, ``limit_margin``, ``limit_binding`` (with
        ``joint_limits`` and ``leg_diameter``). Units in ``to_xarray()``.
    reachable : ndarray of bool
    names : tuple of str
        The inputs the ``_binding`` fields index.
    labels : tuple of str
        The limits ``limit_binding`` indexes.
    """

    axes: dict[str, NDArray[np.float64]]
    units: dict[str, str]
    fields: dict[str, NDArray[Any]]
    reachable: NDArray[np.bool_]
    names: tuple[str, ...]
    labels: tuple[str, ...]

    def _repr_shape(self) -> tuple[int, ...] | None:
        return tuple(self.reachable.shape)

    def to_xarray(self) -> Any:
        """The fields as an ``xarray.Dataset`` (dims the task coordinates,
        ``units`` and ``long_name`` per field). Needs xarray."""
        import xarray as xr

        dims = tuple(self.axes)
        data = {n: (dims, a, dict(cm.FIELD_ATTRS[n])) for n, a in self.fields.items()}
        data["reachable"] = (dims, self.reachable, {"long_name": "every leg within its stroke"})
        coords = {n: (n, a, {"units": self.units[n]}) for n, a in self.axes.items()}
        return xr.Dataset(data, coords=coords, attrs={"actuators": ", ".join(self.names)})


def mechanism_capability_grid(
    machine: Mechanism,
    *,
    wrench: ArrayLike | None = None,
    inputs: str = "legs",
    constraint: str | None = None,
    threads: int | None = None,
    **axes: ArrayLike,
) -> MechanismCapabilityGrid:
    """What ``machine`` delivers over the grid of ``axes`` (one per task
    coordinate, as ``manipulability_grid(machine, ...)``), in one native pass
    with the data the machine has (see :class:`MechanismCapabilityGrid`).

    Parameters
    ----------
    machine : Mechanism
    wrench : array_like, shape (N,), optional
        A generalised force for the load factor at every pose.
    inputs : {"legs", "with-guides"}
    constraint : {"exact", "paper"}, optional
        A casing-oscillator's velocity model.
    threads : int, optional
    **axes : array_like
        One axis per task coordinate (m, rad).

    Raises
    ------
    ValueError
        A missing or unknown axis, a bad wrench or option; ``wrench``
        without ``max_force``.
    """
    if not isinstance(machine, Mechanism):
        raise TypeError(f"machine must be a casing.Mechanism, got {type(machine).__name__}")
    unknown = sorted(set(axes) - set(machine.coordinates))
    absent = [c for c in machine.coordinates if c not in axes]
    if unknown or absent:
        what = f"unknown axis {unknown[0]!r}" if unknown else f"missing axis {absent[0]!r}"
        raise ValueError(f"{what}: one axis per coordinate ({', '.join(machine.coordinates)})")
    given = {}
    for c in machine.coordinates:
        a = np.atleast_1d(as_real(c, axes[c])).astype(np.float64)
        if a.ndim != 1:
            raise ValueError(f"{c} must be a scalar or 1-D, got shape {a.shape}")
        given[c] = a
    inp = mechanism_inputs(inputs)
    named = list(cm.DIRECTIONS[machine.kind][:3]) if machine.max_force is not None else []
    named = [n for n in ("torque", "push", "pull") if n in named]
    w = None
    if wrench is not None:
        w = as_real("wrench", wrench)
        if w.shape != (machine.legs,):
            raise ValueError(f"wrench must have shape ({machine.legs},), got {w.shape}")
    opts = cm.spec(
        machine,
        named=named,
        wrench=w,
        stiffness=machine.stiffness is not None,
        limits=machine.joint_limits is not None and machine.leg_diameter is not None,
        inputs=inp,
        what="capability_grid",
    )
    d = cm.grid(machine, list(given.values()), opts, inp, constraint, "reachable", threads)
    wanted = [f for f in cm.OSCILLATOR_FIELDS if f.split("_")[0] in named]
    wanted += [f for f in ("trans_stiffness", "rot_stiffness") if "min_stiffness" in d]
    wanted += [f for f in ("feasible", "limit_margin", "limit_binding") if "feasible" in d]
    fields = cm.named_fields(d, named, wanted)
    if w is not None:
        fields["load_factor"] = d["load_factor"]
        fields["load_binding"] = d["load_binding"].astype(np.int8)
    return MechanismCapabilityGrid(
        axes=given,
        units=dict(zip(machine.coordinates, machine.units, strict=True)),
        fields=fields,
        reachable=d["reachable"],
        names=_machine_names(machine, inp),
        labels=cm.limit_labels(machine),
    )


def capability_grid(
    geometry: Geometry,
    *,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: float | None = None,
    inputs: Inputs = "fixed-l5",
    constraint: Constraint = "exact",
    threads: int | None = None,
) -> CapabilityGrid:
    """Torque, push and pull capability, stiffness and feasibility over a grid.

    The per-pose quantities of ``force_capability``, ``stiffness`` and
    ``limits`` at every pose of ``z × roll × pitch × yaw`` (default: the
    default workspace), each with the data the geometry has: the maps of a
    report. They are computed in one native pass of the general kernel
    (the oscillator as a ``Mechanism``, ``J_v`` computed once per pose), as
    ``manipulability_grid(geometry, fields=[...])`` computes them beside
    the measures; the numbers are the per-pose functions' (the same
    operations: tested bit for bit). ``limits`` there counts l5's stroke
    when ``l5`` is given; the grid does not (l5 is held, its margin one
    constant over the grid).

    Parameters
    ----------
    geometry : Geometry
    z, roll, pitch, yaw : array_like, optional
        The grid's axes (m, rad), as for ``manipulability_grid``.
    l5 : float, optional
        Where l5 is (m; default mid-stroke).
    inputs, constraint, threads
        As for :func:`force_capability`.

    Returns
    -------
    CapabilityGrid
    """
    geo = check_geometry(geometry)
    axes = workspace_axes(z, roll, pitch, yaw)
    if l5 is not None and np.ndim(l5) != 0:
        raise ValueError("l5 must be None or one number (m)")
    with_l5 = _inputs(inputs, geo)
    machine = cm.oscillator_mechanism(geo, None if l5 is None else float(as_real("l5", l5)))
    wanted = [f for f, need in cm.OSCILLATOR_FIELDS.items() if _has(geo, need)]
    plan = cm.check_fields(wanted, machine)
    inp = "with-guides" if with_l5 else "legs"
    what = "capability_grid"
    opts = cm.spec(machine, inputs=inp, what=what, **plan)
    d = cm.grid(machine, list(axes.values()), opts, inp, constraint, "reachable", threads)
    fields: dict[str, Any] = dict.fromkeys(
        ("torque", "torque_binding", "push", "pull", "trans_stiffness", "rot_stiffness")
    )
    fields.update(
        {k: v for k, v in cm.named_fields(d, plan["named"], wanted).items() if k in fields}
    )
    return CapabilityGrid(
        z=axes["z"],
        roll=axes["roll"],
        pitch=axes["pitch"],
        yaw=axes["yaw"],
        **fields,
        reachable=d["reachable"],
        feasible=d.get("feasible"),
        names=_names(geo, with_l5),
    )


def _has(geo: Geometry | Mechanism, need: str) -> bool:
    return all(getattr(geo, x) is not None for x in need.split(" and "))


#: The reductions of :func:`capability_summary`, in its order.
CAPABILITY_REDUCTIONS: tuple[str, ...] = tuple(name for name, _, _ in cm.REDUCTIONS)


def capability_summary(
    geometry: Geometry | Mechanism,
    *,
    z: ArrayLike | None = None,
    roll: ArrayLike | None = None,
    pitch: ArrayLike | None = None,
    yaw: ArrayLike | None = None,
    l5: float | None = None,
    inputs: str = "fixed-l5",
    constraint: Constraint = "exact",
    threads: int | None = None,
    **task_axes: ArrayLike,
) -> dict[str, float]:
    """What the machine delivers everywhere in a workspace grid.

    A ``Mechanism`` takes one axis per task coordinate (every one, by name,
    as ``manipulability_grid(machine, ...)``), ``inputs`` ``"legs"`` or
    ``"with-guides"``; its torque is NaN for a kind without one (a 3-RPS).

    Over the grid ``z × roll × pitch × yaw`` (default: the default
    workspace) and its feasible poses F (``casing.limits``; the reachable
    poses when the geometry has no ``joint_limits`` or ``leg_diameter``),
    each pose weighted equally:

    - ``feasible_fraction``: ``|F|`` over the grid's poses;
    - ``min_torque``, ``min_push``, ``min_pull``: the smallest
      ``force_capability`` over F along ``"torque"``, ``"push"``, ``"pull"``
      (N·m, N; with ``max_force``);
    - ``trans.min_stiffness``, ``rot.min_stiffness``: the smallest
      ``stiffness(...).trans`` and ``.rot`` over F (N/m, N·m/rad; with
      ``stiffness``).

    A reduction whose data the geometry lacks, or over an empty F, is NaN; a
    singular feasible pose counts as 0 (it holds nothing). The same numbers
    as the reductions of :func:`capability_grid`'s fields.

    Parameters
    ----------
    geometry : Geometry
    z, roll, pitch, yaw : array_like, optional
        The grid's axes (m, rad), as for ``manipulability_grid``.
    l5 : float, optional
        Where l5 is (m; default mid-stroke).
    inputs, constraint, threads
        As for :func:`force_capability`.

    Returns
    -------
    dict of str to float
        Every name of :data:`CAPABILITY_REDUCTIONS`.
    """
    if isinstance(geometry, Mechanism):
        if l5 is not None:
            raise ValueError("l5: only for a casing.Geometry, not a Mechanism")
        named = {"z": z, "roll": roll, "pitch": pitch, "yaw": yaw}
        given = {k: v for k, v in named.items() if v is not None}
        return _machine_summary(geometry, {**given, **task_axes}, inputs, constraint, threads)
    if task_axes:
        raise TypeError(
            f"capability_summary() got an unexpected keyword argument {next(iter(task_axes))!r}"
        )
    grid = capability_grid(
        geometry,
        z=z,
        roll=roll,
        pitch=pitch,
        yaw=yaw,
        l5=l5,
        inputs=inputs,  # type: ignore[arg-type]  # checked there
        constraint=constraint,
        threads=threads,
    )
    ok = grid.reachable if grid.feasible is None else grid.feasible
    fields = {
        "torque": grid.torque,
        "push": grid.push,
        "pull": grid.pull,
        "trans_stiffness": grid.trans_stiffness,
        "rot_stiffness": grid.rot_stiffness,
    }
    return cm.reduce_fields(fields, ok)


def _machine_summary(
    machine: Mechanism,
    axes: dict[str, ArrayLike],
    inputs: str,
    constraint: str,
    threads: int | None,
) -> dict[str, float]:
    """:func:`capability_summary` of a Mechanism: its grid's capability
    fields (those its data gives) reduced as a geometry's."""
    inp = mechanism_inputs(inputs)
    wanted = [f for f, need in cm.OSCILLATOR_FIELDS.items() if _has(machine, need)]
    if "torque" not in cm.DIRECTIONS[machine.kind]:
        wanted = [f for f in wanted if not f.startswith("torque")]
    grid = cm.mechanism_grid(
        machine,
        wanted,
        axes,
        inputs=inp,
        constraint=constraint,
        normalize_over="reachable",
        threads=threads,
    )
    cap = grid.capability or {}
    return cm.reduce_fields(cap, np.asarray(cap.get("feasible", grid.reachable)))
