"""Constructors of the shipped machines as :class:`casing.Mechanism` values.

* :func:`stewart`: a Stewart–Gough 6-UPS hexapod from any six legs.
* :func:`stewart_radial`: the usual hexapod, its joints in three pairs on
  a base circle and three on a platform circle.
* :func:`rps3`: the symmetric 3-RPS tripod.

Angles are radians; lengths metres; rates metres per second.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing._arrays import as_real
from casing.mechanism.model import Mechanism

__all__ = ["rps3", "stewart", "stewart_radial"]


def stewart(
    base: ArrayLike,
    platform: ArrayLike,
    *,
    stroke: ArrayLike,
    max_rate: ArrayLike,
    names: Sequence[str] | None = None,
    max_force: ArrayLike | None = None,
    stiffness: ArrayLike | None = None,
    joint_limits: ArrayLike | None = None,
    leg_diameter: ArrayLike | None = None,
    base_axes: ArrayLike | None = None,
    platform_axes: ArrayLike | None = None,
) -> Mechanism:
    """A Stewart–Gough 6-UPS hexapod: leg i from ``base[i]`` to ``platform[i]``.

    Its task is ``(x, y, z, roll, pitch, yaw)``: the platform frame's origin
    (m, base frame) and the angles of ``R = Rz(yaw) Ry(pitch) Rx(roll)``;
    its task velocity is the twist ``(v, ω)`` of the platform origin.

    Parameters
    ----------
    base : array_like, shape (6, 3)
        Base joints ``B_i`` (m, base frame).
    platform : array_like, shape (6, 3)
        Platform joints ``b_i`` (m, platform frame).
    stroke : array_like, shape (2,) or (6, 2)
        ``(min_length, max_length)`` (m); one pair serves every leg.
    max_rate : float or array_like, shape (6,)
        The largest leg rates (m/s), the weights of the measures.
    names : sequence of 6 str, optional
        The legs' names (default ``l1`` … ``l6``).
    max_force, stiffness, joint_limits, leg_diameter, base_axes, platform_axes : optional
        The legs' actuator data (``casing.mechanism.actuators``; one leg's
        value serves every leg): ``(push, pull)`` (N), axial stiffness
        (N/m), joint cone half-angles ``(base, platform)`` (rad), diameter
        (m), joint axes.

    Returns
    -------
    Mechanism

    Raises
    ------
    ValueError
        A wrong shape or bad value; the message names the argument.
    """
    return Mechanism(
        "stewart",
        base,
        platform,
        stroke,
        max_rate,
        names=names,
        max_force=max_force,
        stiffness=stiffness,
        joint_limits=joint_limits,
        leg_diameter=leg_diameter,
        base_axes=base_axes,
        platform_axes=platform_axes,
    )


def _scalar(name: str, value: ArrayLike) -> float:
    a = as_real(name, value)
    if a.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got shape {a.shape}")
    x = float(a)
    if not np.isfinite(x):
        raise ValueError(f"{name} is {x}; it must be finite")
    return x


def _radii(base_radius: ArrayLike, platform_radius: ArrayLike) -> tuple[float, float]:
    """The two joint circles' radii (m), each a positive finite scalar."""
    rb = _scalar("base_radius", base_radius)
    rp = _scalar("platform_radius", platform_radius)
    for name, r in (("base_radius", rb), ("platform_radius", rp)):
        if r <= 0:
            raise ValueError(f"{name} must be positive, got {r}")
    return rb, rp


def _circle(radius: float, angles: NDArray[Any]) -> NDArray[np.float64]:
    return np.stack([radius * np.cos(angles), radius * np.sin(angles), np.zeros_like(angles)], -1)


def stewart_radial(
    base_radius: float,
    platform_radius: float,
    base_gap: float,
    platform_gap: float,
    *,
    stroke: ArrayLike,
    max_rate: ArrayLike,
    max_force: ArrayLike | None = None,
    stiffness: ArrayLike | None = None,
    joint_limits: ArrayLike | None = None,
    leg_diameter: ArrayLike | None = None,
    base_axes: ArrayLike | None = None,
    platform_axes: ArrayLike | None = None,
) -> Mechanism:
    """The usual hexapod: joints in pairs on two circles (z = 0 in each frame).

    The base joints are three pairs centred at 0, 120° and 240° about z, the
    joints of a pair ``base_gap`` apart (angle at the centre); the platform
    joints are three pairs centred at 60°, 180° and 300°, ``platform_gap``
    apart. Leg ``2k`` runs from the first joint of base pair ``k`` (at
    ``120°·k − base_gap/2``) to the nearer joint of the platform pair before
    it (``120°·k − 60° + platform_gap/2``), leg ``2k + 1`` from the second
    (``120°·k + base_gap/2``) to the nearer joint of the pair after it
    (``120°·k + 60° − platform_gap/2``). Gaps of 0 give the 3-3 hexapod
    (pairs meet in one point); a ``platform_gap`` of 120° less a small gap
    puts each platform joint beside its neighbours'.

    Parameters
    ----------
    base_radius, platform_radius : float
        Radii of the joint circles (m), positive.
    base_gap, platform_gap : float
        Angles between the joints of a pair (rad), in ``[0, 2π/3)``.
    stroke : array_like, shape (2,) or (6, 2)
        ``(min_length, max_length)`` (m).
    max_rate : float or array_like, shape (6,)
        Leg rates (m/s).
    max_force, stiffness, joint_limits, leg_diameter, base_axes, platform_axes : optional
        The legs' actuator data (``casing.mechanism.actuators``; one leg's
        value serves every leg): ``(push, pull)`` (N), axial stiffness
        (N/m), joint cone half-angles ``(base, platform)`` (rad), diameter
        (m), joint axes.

    Returns
    -------
    Mechanism
    """
    rb, rp = _radii(base_radius, platform_radius)
    gb = _scalar("base_gap", base_gap)
    gp = _scalar("platform_gap", platform_gap)
    for name, g in (("base_gap", gb), ("platform_gap", gp)):
        if not 0 <= g < 2 * np.pi / 3:
            raise ValueError(f"{name} must lie in [0, 2π/3) rad, got {g}")
    k = np.repeat(np.arange(3), 2) * (2 * np.pi / 3)
    sign = np.tile([-1.0, 1.0], 3)
    base = _circle(rb, k + sign * gb / 2)
    platform = _circle(rp, k + sign * (np.pi / 3 - gp / 2))
    return stewart(
        base,
        platform,
        stroke=stroke,
        max_rate=max_rate,
        max_force=max_force,
        stiffness=stiffness,
        joint_limits=joint_limits,
        leg_diameter=leg_diameter,
        base_axes=base_axes,
        platform_axes=platform_axes,
    )


def rps3(
    base_radius: float,
    platform_radius: float,
    *,
    stroke: ArrayLike,
    max_rate: ArrayLike,
    max_force: ArrayLike | None = None,
    stiffness: ArrayLike | None = None,
    joint_limits: ArrayLike | None = None,
    leg_diameter: ArrayLike | None = None,
    base_axes: ArrayLike | None = None,
    platform_axes: ArrayLike | None = None,
) -> Mechanism:
    """The symmetric 3-RPS: three legs on base revolute joints.

    Base joints at 0, 120° and 240° about z on the base circle, each
    revolute axis tangent to that circle; platform (spherical) joints at the
    same angles on the platform circle. The task is ``(z, roll, pitch)``;
    the parasitic ``x``, ``y`` and ``yaw`` follow from the joints (each leg
    stays in the vertical plane through its base joint and the centre) and
    are solved at every pose (docs/model.md). Its task velocity is
    ``(ż, roll̇, pitcḣ)``.

    Parameters
    ----------
    base_radius, platform_radius : float
        Radii (m), positive.
    stroke : array_like, shape (2,) or (3, 2)
        ``(min_length, max_length)`` (m).
    max_rate : float or array_like, shape (3,)
        Leg rates (m/s).
    max_force, stiffness, joint_limits, leg_diameter, base_axes, platform_axes : optional
        As for :func:`stewart` (per leg, or one for every leg).

    Returns
    -------
    Mechanism
    """
    rb, rp = _radii(base_radius, platform_radius)
    t = np.arange(3) * (2 * np.pi / 3)
    axes = np.stack([-np.sin(t), np.cos(t), np.zeros(3)], -1)
    return Mechanism(
        "rps3",
        _circle(rb, t),
        _circle(rp, t),
        stroke,
        max_rate,
        axes=axes,
        max_force=max_force,
        stiffness=stiffness,
        joint_limits=joint_limits,
        leg_diameter=leg_diameter,
        base_axes=base_axes,
        platform_axes=platform_axes,
    )
