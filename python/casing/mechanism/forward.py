"""Forward kinematics of any :class:`~casing.mechanism.Mechanism`: the task
coordinates whose leg lengths are the measured ones (docs/model.md).

The pose is the root of ``F(q) = L(q) − L_measured``, solved by damped
Newton, natively (``rust/core/mechanism/forward.rs``): one pose at a time,
the poses in parallel. The derivative comes from the machine's own
Jacobians: the task velocity is ``e = J_v L̇`` (legs as inputs, guides
held), and ``e = C(q) q̇`` relates it to the rates of the task coordinates:
``C = I`` for a 3-RPS (its ``e`` is ``(ż, roll̇, pitcḣ)``), and for the
hexapod ``(v, ω)`` and the casing line ``(ż, ω)`` the identity on the
positions and, on the angles, ``ω = E (roll̇, pitcḣ, yaẇ)`` with ``E``'s
columns ``Rz Ry e_x``, ``Rz e_y``, ``e_z``. So ``∂q/∂L = C⁻¹ J_v`` and the
Newton step is ``δ = −C⁻¹ J_v F``.

The iteration is the oscillator's (``casing.forward``): each step is
halved until the largest residual ``max_i |F_i|`` decreases (at most
``HALVINGS`` times); a trial pose the task cannot place (a 3-RPS whose
parasitic motion is not found, a casing line tilted by 90° or more, a
zero-length leg) counts as no decrease. A pose has converged when its
largest residual is at most ``tol``; it then takes one more full step,
kept if the residual does not grow. A pose that does not converge within
``max_iter`` steps, whose line search finds no decrease, or whose iterate
meets a singular pose before converging (``J_v`` undefined: ``rcond`` of
``J_omega`` below ``casing.SINGULAR_RCOND``) is NaN with ``converged``
False.

The start is ``initial`` or the machine's :func:`neutral_pose`.
``mode_changed`` compares the sign of ``det J_omega`` at the solution with
that at the start; ``rcond`` is ``J_omega``'s at the solution.

Guides: the base joints of a guide's legs ride on ``A + s·u``. Without
``guides`` each is held where the machine holds it; with ``guides`` (one
position per guide and pose) each pose is solved with its own positions
(a position outside its guide's stroke is solved all the same, as the
oscillator's l5; only ``within_stroke`` reads the strokes).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from casing import _casing
from casing._arrays import as_real, short_repr
from casing.mechanism.compute import check_mechanism
from casing.mechanism.model import Mechanism

#: Default largest residual of a converged pose (m), the oscillator's.
FK_TOL: float = _casing.FK_TOL
#: Default most Newton steps per pose.
FK_MAX_ITER: int = _casing.FK_MAX_ITER
#: Most halvings of a Newton step before the line search gives up (the
#: oscillator's; the native solver's ``HALVINGS``).
HALVINGS = 40


def bytes_per_pose(legs: int, guides: int = 1) -> int:
    """About the bytes a pose of a batch holds at once: the broadcast
    lengths, starts and guide positions, the native layer's copies of
    them, its solutions and table, and the result."""
    inputs = 8 * (2 * legs + guides)
    result = 8 * (legs + 3) + 3
    return 2 * inputs + 3 * result


def neutral_pose(machine: Mechanism) -> NDArray[np.float64]:
    """The machine's neutral pose: the default start of forward kinematics.

    For a casing oscillator ``casing.NEUTRAL_POSE`` (as the oscillator's
    own ``forward_kinematics``). For the others the platform level and
    centred (every angle 0, a hexapod's ``x = y = 0``) at the height ``z``
    that is the mean over the legs of the height putting each leg at
    mid-stroke, its base joint where its guide holds it:
    ``z_i = √max(m_i² − h_i², 0) − (b_iz − B_iz)`` with ``m_i`` the
    mid-stroke and ``h_i`` the horizontal distance of ``b_i`` from ``B_i``.

    Parameters
    ----------
    machine : Mechanism

    Returns
    -------
    ndarray, shape (N,)
        Task coordinates (m, rad), in the order ``machine.coordinates``.
    """
    m = check_mechanism(machine)
    if m.kind == "casing-oscillator":
        return np.array(_casing.NEUTRAL_POSE, dtype=np.float64)
    base = _held_base(m)
    d = m.platform - base
    mid = 0.5 * (m.stroke[:, 0] + m.stroke[:, 1])
    h2 = d[:, 0] ** 2 + d[:, 1] ** 2
    z = float(np.mean(np.sqrt(np.maximum(mid**2 - h2, 0.0)) - d[:, 2]))
    out = np.zeros(m.legs)
    out[m.coordinates.index("z")] = z
    return out


def _held_base(m: Mechanism) -> NDArray[np.float64]:
    """The base joints with every guide's legs at ``A + s·u``, ``s`` held."""
    base = np.array(m.base, dtype=np.float64, copy=True)
    for g in m.guides:
        u = np.asarray(g.direction, dtype=np.float64)
        u = u / np.linalg.norm(u)
        base[list(g.legs)] = np.asarray(g.anchor) + g.held() * u
    return base


def _neutral_rows(m: Mechanism, positions: NDArray[np.float64]) -> NDArray[np.float64]:
    """:func:`neutral_pose` of ``m`` with its guides held at each row of
    ``positions (count, G)``: ``(count, N)``."""
    count = len(positions)
    if m.kind == "casing-oscillator":
        return np.broadcast_to(np.array(_casing.NEUTRAL_POSE, dtype=np.float64), (count, m.legs))
    base = np.repeat(np.asarray(m.base, dtype=np.float64)[None], count, axis=0)
    for k, g in enumerate(m.guides):
        u = np.asarray(g.direction, dtype=np.float64)
        u = u / np.linalg.norm(u)
        base[:, list(g.legs)] = (np.asarray(g.anchor) + positions[:, k, None] * u)[:, None]
    d = m.platform[None] - base
    mid = 0.5 * (m.stroke[:, 0] + m.stroke[:, 1])
    h2 = d[..., 0] ** 2 + d[..., 1] ** 2
    out = np.zeros((count, m.legs))
    out[:, m.coordinates.index("z")] = np.mean(
        np.sqrt(np.maximum(mid**2 - h2, 0.0)) - d[..., 2], axis=-1
    )
    return out


def _finite(name: str, a: NDArray[np.float64]) -> None:
    """A ValueError naming ``name`` and the first (C order) non-finite
    value's flat index. A broadcast view is read once per distinct value:
    its first non-finite value has index 0 along every broadcast axis."""
    compact = a[tuple(slice(0, 1) if st == 0 else slice(None) for st in a.strides)]
    bad = np.argwhere(~np.isfinite(compact))
    if len(bad):
        at = tuple(int(i) for i in bad[0])
        k = int(np.ravel_multi_index(at, a.shape)) if a.ndim else 0
        raise ValueError(f"{name}[{k}] is {compact[at]}; it must be finite")


def _tolerance(tol: object) -> float:
    if isinstance(tol, bool) or not isinstance(tol, (int, float, np.floating, np.integer)):
        raise TypeError(f"tol must be a number (m), got {short_repr(tol)}")
    try:
        t = float(tol)
    except OverflowError:
        t = float("inf")
    if not (t > 0 and np.isfinite(t)):
        raise ValueError(f"tol: must be a positive finite number (m), got {short_repr(tol)}")
    return t


def _max_iter(max_iter: object) -> int:
    if isinstance(max_iter, (int, np.integer)) and not isinstance(max_iter, bool):
        count = int(max_iter)
        if 1 <= count <= 1_000_000:
            return count
    raise ValueError(
        f"max_iter must be a positive integer (at most 1000000), got {short_repr(max_iter)}"
    )


def _guides(
    m: Mechanism, guides: ArrayLike | None, l5: ArrayLike | None
) -> NDArray[np.float64] | None:
    """The guide positions as an array ``(..., G)``, or None (held)."""
    if guides is not None and l5 is not None:
        raise ValueError("l5 and guides: give one (l5 is a one-guide machine's guides)")
    if guides is None and l5 is None:
        return None
    name = "guides" if guides is not None else "l5"
    if not m.guides:
        raise ValueError(f"{name}: this {m.kind} machine has no guides")
    if l5 is not None:
        if len(m.guides) != 1:
            raise ValueError(
                f"l5: only for a machine with one guide; this one has {len(m.guides)}: "
                "give guides=(..., G)"
            )
        g = as_real("l5", l5)[..., None]
    elif guides is not None:
        g = as_real("guides", guides)
        if g.ndim == 0 or g.shape[-1] != len(m.guides):
            raise ValueError(
                f"guides must have shape (..., {len(m.guides)}), one position per guide, "
                f"got {g.shape}"
            )
    _finite(name, g)
    return g


def _within_stroke(
    m: Mechanism, lengths: NDArray[np.float64], guides: NDArray[np.float64]
) -> NDArray[np.bool_]:
    lo, hi = m.stroke[:, 0], m.stroke[:, 1]
    ok: NDArray[np.bool_] = np.asarray(((lengths >= lo) & (lengths <= hi)).all(axis=-1))
    for k, g in enumerate(m.guides):
        ok &= (guides[..., k] >= g.stroke[0]) & (guides[..., k] <= g.stroke[1])
    return ok


def forward_kinematics(
    machine: Mechanism,
    lengths: ArrayLike,
    l5: ArrayLike | None = None,
    initial: ArrayLike | None = None,
    tol: float = FK_TOL,
    max_iter: int = FK_MAX_ITER,
    *,
    guides: ArrayLike | None = None,
    threads: int | None = None,
    fits: Callable[[int, int], object] | None = None,
) -> dict[str, NDArray[Any]]:
    """The task coordinates whose leg lengths are ``lengths`` (module docs),
    as the arrays of ``casing.ForwardKinematics`` by field name
    (``casing.forward_kinematics`` is the public face).

    Parameters
    ----------
    machine : Mechanism
    lengths : array_like, shape (..., N)
        Measured leg lengths (m), finite.
    l5 : array_like, optional
        For a machine with one guide, its position (m), broadcast against
        the leading shape (as the oscillator's l5).
    initial : array_like, shape (..., N), optional
        Starting task coordinates, broadcast alike (default
        :func:`neutral_pose`); finite, and for a casing line tilted by less
        than 90°.
    tol : float
        Largest residual of a converged pose (m), positive.
    max_iter : int
        Most Newton steps per pose, 1 to 1000000.
    guides : array_like, shape (..., G), optional
        The position of every guide (m), one row per pose (default: where
        the machine holds them).
    threads : int, optional
        Worker threads of each native call (default: all cores).
    fits : callable, optional
        Called as ``fits(poses, bytes_per_pose)`` once the batch's size is
        known, before anything of that size is allocated: a size check
        (``casing.forward_kinematics`` passes the package's), which raises
        to refuse.

    Returns
    -------
    dict of str to ndarray
        ``poses (..., N)``, ``converged``, ``iterations``, ``residual``,
        ``within_stroke``, ``mode_changed``, ``rcond`` (each ``(...)``).

    Raises
    ------
    ValueError
        A wrong last axis, a non-finite length, guide position or start, a
        casing-line start tilted by 90° or more (the message names the
        argument and the first bad index), leading shapes that do not
        broadcast, guide positions for a machine without guides, a bad
        ``tol`` or ``max_iter``.
    TypeError
        ``machine`` not a Mechanism, ``tol`` not a number, non-numeric
        arrays.
    """
    m = check_mechanism(machine)
    n = m.legs
    names = ", ".join(m.coordinates)
    target = as_real("lengths", lengths)
    if target.ndim == 0 or target.shape[-1] != n:
        raise ValueError(f"lengths must have shape (..., {n}), one per leg, got {target.shape}")
    _finite("lengths", target)
    g = _guides(m, guides, l5)
    start = None if initial is None else as_real("initial", initial)
    if start is not None:
        if start.ndim == 0 or start.shape[-1] != n:
            raise ValueError(f"initial must have shape (..., {n}) as ({names}), got {start.shape}")
        _finite("initial", start)
    tol_ = _tolerance(tol)
    iters = _max_iter(max_iter)
    # ``threads`` checked by the native layer on an empty batch, before the
    # broadcast and the size check (the order of the errors).
    _casing.mechanism_batch(m.native(), "jacobians", np.zeros((0, n)), "legs", "exact", threads)
    leads = {"lengths": target.shape[:-1]}
    if g is not None:
        leads["guides" if guides is not None else "l5"] = g.shape[:-1]
    if start is not None:
        leads["initial"] = start.shape[:-1]
    try:
        lead = np.broadcast_shapes(*leads.values())
    except ValueError:
        shapes = ", ".join(f"{k} {s}" for k, s in leads.items())
        raise ValueError(f"the leading shapes do not broadcast: {shapes}") from None
    count = int(np.prod(lead, dtype=np.int64))
    if fits is not None:
        fits(count, bytes_per_pose(n, len(m.guides)))
    if start is not None and m.kind == "casing-oscillator":
        flat = start.reshape(-1, n)
        tilted = np.flatnonzero(np.cos(flat[:, 1]) * np.cos(flat[:, 2]) <= 0)
        if tilted.size:
            raise ValueError(
                f"initial[{tilted[0]}] tilts the casing by 90° or more (cos(roll)·cos(pitch) <= 0)"
            )
    t = np.broadcast_to(target, (*lead, n)).reshape(count, n)
    held = np.array([gd.held() for gd in m.guides], dtype=np.float64)
    positions = (
        np.broadcast_to(held, (count, len(held)))
        if g is None
        else np.broadcast_to(g, (*lead, g.shape[-1])).reshape(count, g.shape[-1])
    )
    if start is None:
        s0 = (
            np.broadcast_to(neutral_pose(m), (count, n))
            if g is None
            else _neutral_rows(m, positions)
        )
    else:
        s0 = np.broadcast_to(start, (*lead, n)).reshape(count, n)
    d = _casing.mechanism_forward(
        m.native(),
        np.ascontiguousarray(t),
        np.ascontiguousarray(s0),
        None if g is None else np.ascontiguousarray(positions),
        tol_,
        iters,
        threads,
    )
    out: dict[str, NDArray[Any]] = {
        "poses": d["poses"],
        "converged": d["converged"],
        "iterations": d["iterations"].astype(np.int64),
        "residual": d["residual"],
        "within_stroke": _within_stroke(m, t, positions),
        "mode_changed": d["mode_changed"],
        "rcond": d["rcond"],
    }
    return {k: v.reshape((*lead, n) if k == "poses" else lead) for k, v in out.items()}
