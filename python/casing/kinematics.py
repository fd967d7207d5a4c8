"""Rotation, inverse kinematics and Jacobians of the casing oscillator.

The model, its conventions and the corrections to the paper's printed
equations are in docs/model.md.

References
----------
Nam, Lee and Park, "Manipulability Analysis of the Casing Oscillator".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real
from casing.geometry import Geometry, check_geometry

#: The casing constraint model: ``"exact"`` (C on the casing line; agrees with
#: finite differences) or ``"paper"`` (the paper's two velocity equations).
Constraint = Literal["exact", "paper"]
CONSTRAINTS: tuple[str, ...] = tuple(_casing.CONSTRAINTS)

#: A pose is singular when the reciprocal condition number of ``J_omega`` in
#: the 1-norm is below this value: its velocity Jacobians and measures are
#: NaN and its ``singular`` flag is set.
SINGULAR_RCOND: float = _casing.SINGULAR_RCOND


def rotation(roll: ArrayLike, pitch: ArrayLike, yaw: ArrayLike) -> NDArray[np.float64]:
    """The rotation matrix ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``.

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
    """Actuator lengths ``L_i = |C + R b_i - B_i|``.

    Parameters
    ----------
    geometry : Geometry
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    threads : int, optional
        Worker threads, 1 to ``casing.MAX_THREADS`` (default: all cores, or
        ``RAYON_NUM_THREADS``).

    Returns
    -------
    ndarray, shape (..., 4)
        Lengths of l1..l4 (m).

    Raises
    ------
    ValueError
        For a wrong last axis, a non-finite pose, a tilt of 90° or more
        (``cos(roll)·cos(pitch) <= 0``) or a zero-length actuator; the
        message names ``poses`` and the first bad index. Also a bad
        ``threads``.
    TypeError
        For a non-numeric dtype or ``geometry`` not a ``Geometry``.
    MemoryError
        When the copy of ``poses`` or the output cannot be allocated (every
        batched function does the same).
    """
    geo = check_geometry(geometry)
    return _casing.inverse_kinematics(geo.arrays(), as_real("poses", poses), threads)


@dataclass(frozen=True)
class Jacobians:
    """The Jacobians (docs/model.md) for a batch of poses of leading shape ``...``.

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
    """The Jacobians (docs/model.md) at every pose.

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
    geo = check_geometry(geometry)
    d = _casing.jacobians(geo.arrays(), as_real("poses", poses), constraint, threads)
    return Jacobians(**d)
