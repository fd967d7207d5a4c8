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
(docs/model.md lists the others), for poses near it. From far away (tilts
of tens of degrees) Newton's iteration may converge, to the tolerance, to
another mode: ``mode_changed`` says so. It compares the sign of
``det J_omega`` at the solution with that at the starting pose (the
Jacobian ``J_v = J_omega⁻¹ J_a`` has the same sign, as ``J_a = diag(L)``
is positive): the modes are separated by the singular poses where
``det J_omega = 0``, so a change of sign means a change of mode. ``rcond``
is the conditioning of ``J_omega`` at the solution.

What the flag cannot say: a wanted pose that itself lies across a singular
pose from the start is found only where Newton happens to cross, and a
pose of the start's mode with the same lengths is found otherwise, with
``mode_changed`` False. Measured on 4000 random poses with z in
[0.6, 1.0] m and every angle within ±40° of the default geometry, from the
neutral pose: every pose converges, 7.6 % to another pose than the one
whose lengths were given, nearly all of them outside the strokes (only
6.5 % of such poses are reachable); a low ``rcond`` (median 0.025 against
0.067 for the poses found right) marks them better than the flag. Poses
near the working region (the default workspace) all come back (the
tests). To follow a moving machine, start each solve at the previous
solution (``initial=``).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import UnitWarning, broadcast_rows, check_length, check_pose_units, short_repr
from casing._display import ShortRepr
from casing._memory import check_fits
from casing._out import apart_from_inputs, every_field, out_arrays
from casing.geometry import NEUTRAL_POSE, Geometry, check_geometry
from casing.kinematics import jacobians
from casing.mechanism import Mechanism
from casing.mechanism import forward as _mechanism_forward

#: Default largest residual of a converged pose (m).
FK_TOL: float = _casing.FK_TOL
#: Default most Newton steps per pose.
FK_MAX_ITER: int = _casing.FK_MAX_ITER


@dataclass(frozen=True, repr=False)
class ForwardKinematics(ShortRepr):
    """Poses found from lengths, over a batch of leading shape ``...``.

    For a ``Mechanism`` the poses are rows of its ``N`` task coordinates
    and ``within_stroke`` covers its guides' positions.

    Attributes
    ----------
    poses : ndarray, shape (..., 4)
        ``(z, roll, pitch, yaw)`` (m, rad), NaN where not converged (a
        Mechanism's ``(..., N)`` task coordinates). The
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
    mode_changed : ndarray of bool, shape (...)
        The converged pose lies across a singular pose from the starting
        pose: the sign of ``det J_omega`` differs between the two (module
        docs). A machine that moved from the start without passing through
        a singular pose cannot be there, so when ``initial`` is the last
        known pose such a solution is not the machine's. False where not
        converged.
    rcond : ndarray, shape (...)
        The conditioning at the solution: the reciprocal condition number of
        ``J_omega`` in the 1-norm (as ``casing.jacobians``); near 0 the
        solution is close to a singularity, and small length errors move it
        far. NaN where not converged.
    """

    poses: NDArray[np.float64]
    converged: NDArray[np.bool_]
    iterations: NDArray[np.int64]
    residual: NDArray[np.float64]
    within_stroke: NDArray[np.bool_]
    mode_changed: NDArray[np.bool_]
    rcond: NDArray[np.float64]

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
    geometry: Geometry | Mechanism,
    lengths: ArrayLike,
    l5: ArrayLike | None = None,
    initial: ArrayLike | None = None,
    tol: float = FK_TOL,
    max_iter: int = FK_MAX_ITER,
    *,
    guides: ArrayLike | None = None,
    threads: int | None = None,
    out: Mapping[str, NDArray[Any]] | ForwardKinematics | None = None,
) -> ForwardKinematics:
    """The poses whose actuator lengths are ``lengths`` (module docs).

    Parameters
    ----------
    geometry : Geometry or Mechanism
        For a ``Mechanism`` (any kind: the hexapod, the 3-RPS, the casing
        oscillator as a mechanism), ``lengths`` are its ``N`` legs',
        ``initial`` and the poses its task coordinates ``(..., N)``, the
        default start its ``casing.mechanism.neutral_pose``, and ``l5`` the
        position of its one guide; the solver is the same damped Newton,
        written over the machine's Jacobians (``casing.mechanism.forward``).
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
    guides : array_like, shape (..., G), optional
        A Mechanism's guide positions (m), one per guide and pose, broadcast
        alike (default where the machine holds them; ``l5`` for one guide).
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
        overwritten and the result holds these arrays (``mode_changed`` and
        ``rcond``, computed after the solve, are new arrays). The workers write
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
    if isinstance(geometry, Mechanism):
        return _mechanism(geometry, lengths, l5, initial, tol, max_iter, guides, threads, out)
    if guides is not None:
        raise ValueError("guides: only for a Mechanism (a Geometry's l5 is l5=)")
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
    mode_changed, rcond = _modes(geo, d["poses"], d["converged"], other, threads)
    return ForwardKinematics(**d, mode_changed=mode_changed, rcond=rcond)


def _mechanism(
    machine: Mechanism,
    lengths: ArrayLike,
    l5: ArrayLike | None,
    initial: ArrayLike | None,
    tol: float,
    max_iter: int,
    guides: ArrayLike | None,
    threads: int | None,
    out: Mapping[str, NDArray[Any]] | ForwardKinematics | None,
) -> ForwardKinematics:
    """A Mechanism's forward kinematics; ``out=``'s arrays checked as the
    oscillator's and filled with the results."""
    buffers = None
    if out is not None:
        buffers = out_arrays(out, list(FK_FIELDS), ForwardKinematics, FK_FIELDS)
        every_field(buffers, list(FK_FIELDS), "the forward kinematics")
        inputs = {"lengths": lengths, "l5": l5, "initial": initial, "guides": guides}
        apart_from_inputs(buffers, {k: v for k, v in inputs.items() if isinstance(v, np.ndarray)})

    def fits(poses: int, per_pose: int) -> None:
        check_fits(
            f"the forward kinematics of {poses:,} poses",
            {"poses": poses * per_pose},
            "solve fewer poses per call (in batches)",
        )

    d = _mechanism_forward.forward_kinematics(
        machine, lengths, l5, initial, tol, max_iter, guides=guides, threads=threads, fits=fits
    )
    if buffers is not None:
        for name, a in buffers.items():
            if a.shape != d[name].shape:
                raise ValueError(f"out[{name!r}] has shape {a.shape}, expected {d[name].shape}")
            if not a.flags.c_contiguous:
                raise ValueError(f"out[{name!r}] must be C-contiguous")
        for name, a in buffers.items():
            a[...] = d[name]
            d[name] = a
    return ForwardKinematics(**d)


def _modes(
    geo: Geometry,
    poses: NDArray[np.float64],
    converged: NDArray[np.bool_],
    given: Mapping[str, NDArray[np.float64] | None],
    threads: int | None,
) -> tuple[NDArray[np.bool_], NDArray[np.float64]]:
    """``mode_changed`` and ``rcond`` of the solutions (see ``ForwardKinematics``)."""
    lead = converged.shape
    changed = np.zeros(lead, dtype=np.bool_)
    rcond = np.full(lead, np.nan)
    ok = converged.copy()
    with np.errstate(invalid="ignore"):
        ok &= np.cos(poses[..., 1]) * np.cos(poses[..., 2]) > 0
    if not ok.any():
        return changed, rcond
    l5 = given.get("l5")
    at = None if l5 is None else np.broadcast_to(l5, lead)[ok]
    start = given.get("initial")
    with warnings.catch_warnings():
        # Solved angles are not wrapped: no unit is in doubt here.
        warnings.simplefilter("ignore", UnitWarning)
        here = jacobians(geo, poses[ok], l5=at, threads=threads)
        if start is None:  # the neutral pose: once per value of l5
            values, back = (None, None) if at is None else np.unique(at, return_inverse=True)
            n = 1 if values is None else len(values)
            neutral = np.broadcast_to(NEUTRAL_POSE, (n, 4))
            there = jacobians(geo, neutral, l5=values, threads=threads)
            sign0 = np.sign(np.linalg.det(there.J_omega))
            sign0 = sign0[0] if back is None else sign0[back.reshape(-1)]
        else:
            starts = np.broadcast_to(start, (*lead, 4))[ok]
            there = jacobians(geo, starts, l5=at, threads=threads)
            sign0 = np.sign(np.linalg.det(there.J_omega))
    sign = np.sign(np.linalg.det(here.J_omega))
    changed[ok] = (sign != sign0) & (sign0 != 0)
    rcond[ok] = here.rcond
    return changed, rcond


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
