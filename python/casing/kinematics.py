"""Rotation, inverse kinematics and Jacobians of the casing oscillator.

The model, its conventions and the corrections to the paper's printed
equations are in docs/model.md.

References
----------
Nam, Lee and Park, "Manipulability Analysis of the Casing Oscillator".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing import mechanism as _mechanism_module
from casing._arrays import as_real, broadcast_rows, check_pose_units
from casing._display import ShortRepr
from casing._out import (
    apart_from_inputs,
    check_array_out,
    checked_out,
    every_field,
    fill_out,
    out_arrays,
)
from casing.geometry import Geometry, check_geometry
from casing.mechanism import JACOBIAN_FIELDS as MECHANISM_JACOBIAN_FIELDS
from casing.mechanism import Mechanism, MechanismJacobians, field_shapes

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


def poses_and_l5(
    poses: ArrayLike, l5: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
    """``poses`` (..., 4) and ``l5`` broadcast against their leading shape."""
    p, other = broadcast_rows("poses", poses, {"l5": l5})
    check_pose_units("poses", p)
    return p, other["l5"]


def inverse_kinematics(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    l5: ArrayLike | None = None,
    *,
    threads: int | None = None,
    out: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Actuator lengths ``L_i = |C + R b_i - B_i|``.

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism`` (any kind), ``poses`` are rows of its task
        coordinates ``(..., N)`` and the result is ``(..., N)`` (see
        ``casing.mechanism.inverse_kinematics``); ``l5`` is the
        oscillator's own, and ``out`` is checked the same way, of shape
        ``(..., N)``, the results copied into it (the kernel's arrays are
        new, so it saves no memory there yet).
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    l5 : array_like, optional
        l5 (m), broadcast against the leading shape of ``poses``; with it the
        base joint of l1 and l4 is ``E(l5)``. Default: mid-stroke. Only for a
        geometry with an l5; values outside l5's stroke are allowed.
    threads : int, optional
        Worker threads, 1 to ``casing.MAX_THREADS`` (default: all cores, or
        ``RAYON_NUM_THREADS``).
    out : ndarray, optional
        An array to write the lengths into instead of a new one (NumPy's
        convention): float64, of the result's shape ``(..., 4)``, C-contiguous,
        writeable, and sharing no memory with ``poses`` or ``l5``. Every
        value is overwritten and ``out`` itself is returned. A contiguous
        slice of a larger array (a whole study's lengths, filled batch by
        batch) is written in place, without the copy of a new result. The
        workers write it with the GIL released: do not touch it from another
        thread until the call returns. After an error its contents are
        unspecified.

    Returns
    -------
    ndarray, shape (..., 4)
        Lengths of l1..l4 (m); ``...`` is the broadcast leading shape.
        ``out`` when given.

    Raises
    ------
    ValueError
        For a wrong last axis, a non-finite pose or l5, a tilt of 90° or more
        (``cos(roll)·cos(pitch) <= 0``), a zero-length actuator, or an l5
        for a geometry without one; the message names ``poses`` or ``l5``
        and the first bad index. Also a bad ``threads``, and an ``out`` of
        the wrong dtype, shape or layout, read-only, or sharing memory with
        an input (the message names ``out``).
    TypeError
        For a non-numeric dtype, ``geometry`` not a ``Geometry``, or
        ``out`` not a NumPy array.
    MemoryError
        When the copy of ``poses`` or the output cannot be allocated (every
        batched function does the same).
    """
    if isinstance(geometry, Mechanism):
        _only_for_geometry({"l5": l5})
        if out is None:
            return _mechanism_module.inverse_kinematics(geometry, poses, threads=threads)
        p = as_real("poses", poses)
        if p.ndim >= 1 and p.shape[-1] == geometry.legs:
            check_array_out(out, p.shape, {"poses": p})
        out[...] = _mechanism_module.inverse_kinematics(geometry, p, threads=threads)
        return out
    geo = check_geometry(geometry)
    p, at = poses_and_l5(poses, l5)
    if out is not None and p.ndim >= 1 and p.shape[-1] == 4:
        # (A poses array of the wrong shape is reported by the native layer.)
        check_array_out(out, p.shape, {"poses": p, "l5": at})
    return _casing.inverse_kinematics(geo.native(), p, at, threads, out)


@dataclass(frozen=True, repr=False)
class Jacobians(ShortRepr):
    """The Jacobians (docs/model.md) for a batch of poses of leading shape ``...``.

    ``E = [ż, ωx, ωy, ωz]`` is the task velocity, ``L̇`` the actuator rates.
    ``J_v``, ``J_T`` and ``J_R`` are NaN where ``singular``; ``J_b``, ``G``
    and ``J_omega`` are kept there, since they show why. They are the
    four-input Jacobians, l5 held fixed; with an l5, ``J_v5``, ``J_T5`` and
    ``J_R5`` take l5's rate ``l̇5`` as a fifth input (docs/model.md).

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
    J_v5 : ndarray or None, shape (..., 4, 5)
        With an l5: ``J_omega⁻¹ [J_a | a5]``, ``a5 = (l_1·u, 0, 0, l_4·u)``:
        ``E = J_v5 [L̇; l̇5]``. Its first four columns are ``J_v``.
    J_T5 : ndarray or None, shape (..., 3, 5)
        With an l5: ``G[0:3] J_v5`` (dimensionless).
    J_R5 : ndarray or None, shape (..., 3, 5)
        With an l5: ``J_v5[1:4]`` (rad/m).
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
    J_v5: NDArray[np.float64] | None = None
    J_T5: NDArray[np.float64] | None = None
    J_R5: NDArray[np.float64] | None = None

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``JACOBIAN_FIELDS``, and the l5
        Jacobians when present), as ``jacobians(out=...)`` takes them: the
        arrays themselves."""
        found = {name: getattr(self, name) for name in JACOBIAN_FIELDS + JACOBIAN5_FIELDS}
        return {name: a for name, a in found.items() if a is not None}


#: The fields of ``jacobians``, by the names ``out=`` uses (every geometry).
JACOBIAN_FIELDS: tuple[str, ...] = (
    "J_b",
    "G",
    "J_omega",
    "J_v",
    "J_T",
    "J_R",
    "lengths",
    "rcond",
    "singular",
)
#: The fields of ``jacobians`` of a geometry with an l5 only.
JACOBIAN5_FIELDS: tuple[str, ...] = ("J_v5", "J_T5", "J_R5")


@overload
def jacobians(
    geometry: Geometry,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    l5: ArrayLike | None = None,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | Jacobians | None = None,
) -> Jacobians: ...
@overload
def jacobians(
    geometry: Mechanism,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    threads: int | None = None,
    inputs: str = "legs",
    out: Mapping[str, NDArray[Any]] | MechanismJacobians | None = None,
) -> MechanismJacobians: ...
def jacobians(
    geometry: Geometry | Mechanism,
    poses: ArrayLike,
    constraint: Constraint = "exact",
    *,
    l5: ArrayLike | None = None,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | Jacobians | MechanismJacobians | None = None,
    inputs: str = "legs",
) -> Jacobians | MechanismJacobians:
    """The Jacobians (docs/model.md) at every pose.

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism``, ``poses`` are rows of its task coordinates and
        the result a ``casing.mechanism.MechanismJacobians`` (the same
        fields, sized by its legs ``N`` and inputs ``C``, and ``solved``);
        ``inputs="with-guides"`` adds its guide's rate as an input (``l5``
        is the oscillator's own). Its ``out`` holds every one of
        ``casing.mechanism.JACOBIAN_FIELDS`` (``solved`` too) in the shapes
        ``casing.mechanism.field_shapes`` gives, checked as below; the
        results are copied in (no memory saved there yet).
    poses : array_like, shape (..., 4)
        ``(z, roll, pitch, yaw)`` in metres and radians.
    constraint : {"exact", "paper"}
        ``"exact"`` keeps C on the casing line (the derivative of the inverse
        kinematics); ``"paper"`` uses the paper's ``ẋ = z ωy − y ωz``,
        ``ẏ = x ωz − z ωx``.
    l5 : array_like, optional
        l5 (m), broadcast against the leading shape of ``poses`` (default
        mid-stroke; only for a geometry with an l5).
    threads : int, optional
        Worker threads (default: all cores).
    out : mapping of field name to ndarray, or Jacobians, optional
        Arrays to write into, as NumPy's ``out=``: one for each of
        ``JACOBIAN_FIELDS`` and, for a geometry with an l5, of
        ``JACOBIAN5_FIELDS``, each of the shape it has in the result
        (the broadcast leading shape of ``poses`` and the field's own tail,
        ``(4, 6)`` for ``J_b``), float64 (bool for ``singular``),
        C-contiguous, writeable and sharing no memory with another or with
        ``poses`` or ``l5``; or a previous result of that shape. Every value
        is overwritten and the result holds these arrays. With about 110
        values per pose (160 with an l5), reusing them saves the new arrays'
        first-touch page faults, which cost more than the Jacobians
        themselves (2.3–2.6× faster on 10⁶ poses). The workers write them
        with the GIL released: do not touch them from another thread until
        the call returns. After an error their contents are unspecified.

    Returns
    -------
    Jacobians
        Arrays with the (broadcast) leading shape of ``poses``; ``out``'s
        arrays when given.

    Raises
    ------
    ValueError
        Bad poses or l5 (the message names them and the first bad index), or
        an ``out`` array missing, unknown (``J_v5`` for a geometry without an
        l5), of the wrong dtype or shape, not C-contiguous, read-only or
        sharing memory with another or with an input (the message names
        ``out`` and the field).
    TypeError
        ``geometry`` not a ``Geometry``, or ``out`` not a mapping of arrays
        or a ``Jacobians``.
    """
    if isinstance(geometry, Mechanism):
        _only_for_geometry({"l5": l5})
        if out is None:
            return _mechanism_module.jacobians(
                geometry, poses, constraint, inputs=inputs, threads=threads
            )
        p = as_real("poses", poses)
        shapes = None
        if p.ndim >= 1 and p.shape[-1] == geometry.legs:
            shapes = field_shapes(geometry, "jacobians", p.shape[:-1], inputs)
        arrays = checked_out(
            out,
            MECHANISM_JACOBIAN_FIELDS,
            MechanismJacobians,
            "the Jacobians",
            {"poses": p},
            shapes,
        )
        found = _mechanism_module.jacobians(
            geometry, p, constraint, inputs=inputs, threads=threads
        ).buffers()
        fill_out(arrays, found)
        return MechanismJacobians(**found)
    if inputs != "legs":
        raise ValueError("inputs: only for a Mechanism (a Geometry's l5 Jacobians are J_v5 ...)")
    geo = check_geometry(geometry)
    p, at = poses_and_l5(poses, l5)
    buffers = None
    if out is not None:
        expected = JACOBIAN_FIELDS + (JACOBIAN5_FIELDS if geo.l5 is not None else ())
        buffers = out_arrays(out, JACOBIAN_FIELDS + JACOBIAN5_FIELDS, Jacobians)
        extra = [f for f in buffers if f not in expected]
        if extra:
            raise ValueError(f"out: {extra} only for a geometry with an l5")
        every_field(buffers, expected, "the Jacobians")
        apart_from_inputs(buffers, {"poses": p, "l5": at})
    d = _casing.jacobians(geo.native(), p, at, constraint, threads, buffers)
    return Jacobians(**d)


def _only_for_geometry(options: Mapping[str, object]) -> None:
    """A ValueError naming the first oscillator-only option given for a
    Mechanism."""
    for name, value in options.items():
        if value is not None:
            raise ValueError(f"{name}: only for a casing.Geometry, not a Mechanism")
