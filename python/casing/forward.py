"""Forward kinematics of the casing oscillator (docs/model.md).

Given the four measured lengths (and l5, where the geometry has one), the
pose is the root of ``L(p) − L_measured = 0``, solved in the Rust core by
damped Newton on the analytic derivative of the inverse kinematics with
respect to ``(z, roll, pitch, yaw)``: each Newton step is halved until the
largest residual decreases. A pose has converged when its largest residual
``max_i |L_i(p) − L_i|`` is at most ``tol``; one that has not is NaN, with
``converged`` False, never a wrong pose. A parallel machine may have
several poses with the same lengths (assembly modes): from the neutral pose
the solver finds the mode of the working machine, plate above the base
(docs/model.md lists the others).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import broadcast_rows, check_length, check_pose_units, short_repr
from casing._display import ShortRepr
from casing._out import apart_from_inputs, every_field, out_arrays
from casing.geometry import Geometry, check_geometry

#: Default largest residual of a converged pose (m).
FK_TOL: float = _casing.FK_TOL
#: Default most Newton steps per pose.
FK_MAX_ITER: int = _casing.FK_MAX_ITER


@dataclass(frozen=True, repr=False)
class ForwardKinematics(ShortRepr):
    """Poses found from lengths, over a batch of leading shape ``...``.

    Attributes
    ----------
    poses : ndarray, shape (..., 4)
        ``(z, roll, pitch, yaw)`` (m, rad), NaN where not converged. The
        angles are where the iteration ends, not wrapped to (−π, π].
    converged : ndarray of bool, shape (...)
        The largest residual is at most ``tol``.
    iterations : ndarray of int64, shape (...)
        Newton steps taken (0 when the start already fits).
    residual : ndarray, shape (...)
        ``max_i |L_i(p) − L_i|`` at the last iterate (m), converged or not
        (inf where the iteration could not start).
    within_stroke : ndarray of bool, shape (...)
        The given lengths (and l5) lie within their strokes. Lengths outside
        are solved all the same.
    """

    poses: NDArray[np.float64]
    converged: NDArray[np.bool_]
    iterations: NDArray[np.int64]
    residual: NDArray[np.float64]
    within_stroke: NDArray[np.bool_]

    def buffers(self) -> dict[str, NDArray[Any]]:
        """The arrays by field name (``FK_FIELDS``), as
        ``forward_kinematics(out=...)`` takes them: the arrays themselves."""
        return {name: getattr(self, name) for name in FK_FIELDS}


#: The fields of ``forward_kinematics``, by the names ``out=`` uses, with
#: their dtypes (read-only).
FK_FIELDS: Mapping[str, type[np.generic]] = MappingProxyType(
    {
        "poses": np.float64,
        "converged": np.bool_,
        "iterations": np.int64,
        "residual": np.float64,
        "within_stroke": np.bool_,
    }
)


def forward_kinematics(
    geometry: Geometry,
    lengths: ArrayLike,
    l5: ArrayLike | None = None,
    initial: ArrayLike | None = None,
    tol: float = FK_TOL,
    max_iter: int = FK_MAX_ITER,
    *,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | ForwardKinematics | None = None,
) -> ForwardKinematics:
    """The poses whose actuator lengths are ``lengths`` (module docs).

    Parameters
    ----------
    geometry : Geometry
    lengths : array_like, shape (..., 4)
        Measured lengths of l1..l4 (m), finite.
    l5 : array_like, optional
        l5 (m), broadcast against the leading shape of ``lengths`` (default
        mid-stroke; only for a geometry with an l5).
    initial : array_like, shape (..., 4), optional
        Starting poses, broadcast alike (default the neutral pose
        ``casing.NEUTRAL_POSE``); each must be finite and tilted by less
        than 90°.
    tol : float
        Largest residual of a converged pose (m), positive (default 1e-12).
    max_iter : int
        Most Newton steps per pose (default 50).
    threads : int, optional
        Worker threads (default: all cores). Results do not depend on it.
    out : mapping of field name to ndarray, or ForwardKinematics, optional
        Arrays to write into, as NumPy's ``out=``: one for each of
        ``FK_FIELDS`` (``poses`` of the lengths' broadcast shape
        ``(..., 4)``, the others of its leading shape), of the dtype
        ``FK_FIELDS`` gives, C-contiguous, writeable and sharing no memory
        with another or with an input; or a previous result of that shape.
        A stream of measured lengths solved batch by batch can so fill
        contiguous slices of arrays for the whole record. Every value is
        overwritten and the result holds these arrays. The workers write
        them with the GIL released: do not touch them from another thread
        until the call returns. After an error their contents are
        unspecified.

    Returns
    -------
    ForwardKinematics
        Arrays with the broadcast leading shape; ``out``'s arrays when given.

    Raises
    ------
    ValueError
        A wrong last axis, a non-finite length, l5 or starting pose (the
        message names the argument and the first bad index), a bad ``tol``
        or ``max_iter``, an l5 for a geometry without one; an ``out`` array
        missing, unknown, of the wrong dtype or shape, not C-contiguous,
        read-only or sharing memory with another or with an input (the
        message names ``out`` and the field).
    TypeError
        ``tol`` not a number, non-numeric arrays, ``geometry`` not a
        ``Geometry``, ``out`` not a mapping of arrays or a
        ``ForwardKinematics``.
    """
    geo = check_geometry(geometry)
    lengths_b, other = broadcast_rows("lengths", lengths, {"l5": l5}, {"initial": initial})
    check_length("lengths", lengths_b)
    if other["initial"] is not None:
        check_pose_units("initial", other["initial"])
    buffers = None
    if out is not None:
        buffers = out_arrays(out, list(FK_FIELDS), ForwardKinematics, FK_FIELDS)
        every_field(buffers, list(FK_FIELDS), "the forward kinematics")
        apart_from_inputs(buffers, {"lengths": lengths_b, **other})
    d = _casing.forward_kinematics(
        geo.native(),
        lengths_b,
        other["l5"],
        other["initial"],
        _tolerance(tol),
        max_iter,
        threads,
        buffers,
    )
    return ForwardKinematics(**d)


def _tolerance(tol: object) -> float:
    """``tol`` as a float; the native layer checks that it is positive and finite."""
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating, np.integer)):
        raise TypeError(f"tol must be a number (m), got {short_repr(tol)}")
    try:
        return float(tol)
    except OverflowError:
        raise ValueError(
            f"tol: must be a positive finite number (m), got {short_repr(tol)}"
        ) from None
