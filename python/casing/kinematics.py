"""Rotation, inverse kinematics and Jacobians of the casing oscillator (SPEC 1.1–1.4).

References
----------
Nam, Lee and Park, "Manipulability Analysis of the Casing Oscillator"
(the seed paper 001); SPEC.md corrects its typos.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, check_option, check_threads
from casing.geometry import Geometry

#: The casing constraint model: ``"exact"`` (C on the casing line; agrees with
#: finite differences) or ``"paper"`` (the paper's two velocity equations).
Constraint = Literal["exact", "paper"]
CONSTRAINTS: tuple[str, ...] = ("exact", "paper")

#: A pose is singular when the reciprocal condition number of ``J_omega`` in
#: the 1-norm is below this value: its velocity Jacobians and measures are
#: NaN and its ``singular`` flag is set.
SINGULAR_RCOND: float = _casing.SINGULAR_RCOND


def _check_geometry(geometry: object) -> Geometry:
    if not isinstance(geometry, Geometry):
        raise TypeError(f"geometry must be a casing.Geometry, got {type(geometry).__name__}")
    return geometry


def rotation(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> NDArray[np.float64]:
    """The rotation matrix ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (SPEC 1.1).

    Parameters
    ----------
    roll, pitch, yaw : array_like
        Fixed-axis angles (rad), broadcast together to a shape ``S``.

    Returns
    -------
    ndarray, shape ``S + (3, 3)``
    """
    r, p, y = (as_real(n, v) for n, v in (("roll", roll), ("pitch", pitch), ("yaw", yaw)))
    try:
        r, p, y = np.broadcast_arrays(r, p, y)
    except ValueError:
        raise ValueError(
            f"roll, pitch and yaw do not broadcast: shapes {r.shape}, {p.shape}, {y.shape}"
        ) from None
    return _casing.rotation(r, p, y)


def inverse_kinematics(
    geometry: Geometry, poses: ArrayLike, *, threads: int | None = None
) -> NDArray[np.float64]:
    """Actuator lengths ``L_i = |C + R b_i - B_i|`` (SPEC 1.3).

    Parameters
    ----------
    geometry : Geometry
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    threads : int, optional
        Worker threads (default: all cores, or ``RAYON_NUM_THREADS``).

    Returns
    -------
    ndarray, shape (..., 4)
        Lengths of l1..l4 (m).

    Raises
    ------
    ValueError
        For a wrong last axis, a non-finite pose, a tilt of 90° or more
        (``cos(roll)·cos(pitch) <= 0``) or a zero-length actuator; the
        message names ``poses`` and the first bad index.
    """
    geo = _check_geometry(geometry)
    return _casing.inverse_kinematics(
        geo._arrays(), as_real("poses", poses), check_threads(threads)
    )


@dataclass(frozen=True)
class Jacobians:
    """The Jacobians of SPEC 1.4 for a batch of poses of leading shape ``...``.

    ``E = [ż, ωx, ωy, ωz]`` is the task velocity, ``L̇`` the actuator rates.
    ``J_v``, ``J_T`` and ``J_R`` are NaN where ``singular``; ``J_b``, ``G``
    and ``J_omega`` are kept there, since they show why.

    Attributes
    ----------
    J_b : ndarray, shape (..., 4, 6)
        Row i: ``[l_iᵀ, (R b_i × l_i)ᵀ]`` (m, m²).
    G : ndarray, shape (..., 6, 4)
        ``[V; ω] = G E`` for the chosen constraint model.
    J_omega : ndarray, shape (..., 4, 4)
        ``J_b G``.
    J_v : ndarray, shape (..., 4, 4)
        ``J_omega⁻¹ J_a``, ``J_a = diag(L)``: ``E = J_v L̇``.
    J_T : ndarray, shape (..., 3, 4)
        ``G[0:3] J_v``: ``V = J_T L̇`` (dimensionless).
    J_R : ndarray, shape (..., 3, 4)
        ``J_v[1:4]``: ``ω = J_R L̇`` (rad/m).
    lengths : ndarray, shape (..., 4)
        Actuator lengths (m).
    rcond : ndarray, shape (...)
        Reciprocal condition number of ``J_omega`` in the 1-norm.
    singular : ndarray of bool, shape (...)
        ``rcond < SINGULAR_RCOND``.
    """

    J_b: NDArray[np.float64]
    G: NDArray[np.float64]
    J_omega: NDArray[np.float64]
    J_v: NDArray[np.float64]
    J_T: NDArray[np.float64]
    J_R: NDArray[np.float64]
    lengths: NDArray[np.float64]
    rcond: NDArray[np.float64]
    singular: NDArray[np.bool_]


def jacobians(
    geometry: Geometry,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    threads: int | None = None,
) -> Jacobians:
    """The Jacobians of SPEC 1.4 at every pose.

    Parameters
    ----------
    geometry : Geometry
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    constraint : {"exact", "paper"}
        ``"exact"`` keeps C on the casing line (the derivative of the inverse
        kinematics); ``"paper"`` uses the paper's ``ẋ = z ωy − y ωz``,
        ``ẏ = x ωz − z ωx``.
    threads : int, optional
        Worker threads (default: all cores).

    Returns
    -------
    Jacobians
        Arrays with the leading shape of ``poses``.
    """
    geo = _check_geometry(geometry)
    check_option("constraint", constraint, CONSTRAINTS)
    d = _casing.jacobians(
        geo._arrays(), as_real("poses", poses), constraint, check_threads(threads)
    )
    return Jacobians(**d)
