"""Forward kinematics of any :class:`~casing.mechanism.Mechanism`: the task
coordinates whose leg lengths are the measured ones (docs/model.md).

The pose is the root of ``F(q) = L(q) − L_measured``, solved by damped
Newton vectorised over the batch, every evaluation one call of the native
batch (lengths and Jacobians at once). The derivative comes from the
machine's own Jacobians: the task velocity is ``e = J_v L̇`` (legs as
inputs, guides held), and ``e = C(q) q̇`` relates it to the rates of the
task coordinates: ``C = I`` for a 3-RPS (its ``e`` is ``(ż, roll̇,
pitcḣ)``), and for the hexapod ``(v, ω)`` and the casing line ``(ż, ω)``
the identity on the positions and, on the angles, ``ω = E (roll̇, pitcḣ,
yaẇ)`` with ``E``'s columns ``Rz Ry e_x``, ``Rz e_y``, ``e_z``. So
``∂q/∂L = C⁻¹ J_v`` and the Newton step is ``δ = −C⁻¹ J_v F``.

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
position per guide and pose) every distinct row of positions is solved as
a machine of its own, so a batch is fastest when the positions take few
distinct values.
"""

from __future__ import annotations

import dataclasses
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
#: oscillator's).
HALVINGS = 40
#: Task coordinates beyond this magnitude are refused by the native batch;
#: a trial pose beyond it counts as no decrease.
_MAX_COORDINATE = 1e30

#: Where each kind's task holds (roll, pitch, yaw): the columns whose rates
#: ``E`` maps to ``ω`` (module docs); None where ``e`` is ``q̇`` itself.
_ANGLES: dict[str, slice | None] = {
    "stewart": slice(3, 6),
    "casing-oscillator": slice(1, 4),
    "rps3": None,
}


def bytes_per_pose(legs: int) -> int:
    """About the bytes a pose of a batch holds at once: the broadcast
    inputs, the result, the iterate and a trial (each with ``J_v``), and
    the native batch's fields of the trial (every Jacobian)."""
    state = 8 * (legs * legs + 2 * legs + 3)
    native = 8 * (3 * legs * legs + 19 * legs + 2)
    return 8 * (4 * legs + 8) + 2 * state + native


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


def _euler_rates(angles: NDArray[np.float64]) -> NDArray[np.float64]:
    """``E`` at rows of (roll, pitch, yaw): ``ω = E (roll̇, pitcḣ, yaẇ)``."""
    sp, cp = np.sin(angles[:, 1]), np.cos(angles[:, 1])
    sy, cy = np.sin(angles[:, 2]), np.cos(angles[:, 2])
    e = np.zeros((len(angles), 3, 3))
    e[:, 0, 0], e[:, 1, 0], e[:, 2, 0] = cy * cp, sy * cp, -sp
    e[:, 0, 1], e[:, 1, 1] = -sy, cy
    e[:, 2, 2] = 1.0
    return e


def _newton_steps(
    kind: str, poses: NDArray[np.float64], j_v: NDArray[np.float64], f: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``−C⁻¹ J_v F`` row by row (module docs)."""
    de: NDArray[np.float64] = -np.einsum("nij,nj->ni", j_v, f)
    angles = _ANGLES[kind]
    if angles is None or len(poses) == 0:
        return de
    e = _euler_rates(poses[:, angles])
    with np.errstate(invalid="ignore", divide="ignore"):
        # det E = cos(pitch): the chart's own singularity gives no step.
        ok = np.abs(np.cos(poses[:, angles][:, 1])) > 1e-12
        ok &= np.isfinite(de).all(axis=1)
    step: NDArray[np.float64] = np.full_like(de, np.nan)
    step[ok] = de[ok]
    if ok.any():
        step[ok, angles] = np.linalg.solve(e[ok], de[ok, angles][..., None])[..., 0]
    return step


class _State:
    """The iterates of a batch of rows: poses, residuals, their largest
    magnitudes (inf where the pose could not be evaluated), ``J_v`` (NaN
    where singular), ``rcond`` and the sign of ``det J_omega``."""

    def __init__(self, n: int, legs: int) -> None:
        self.pose = np.full((n, legs), np.nan)
        self.f = np.full((n, legs), np.nan)
        self.norm = np.full(n, np.inf)
        self.j_v = np.full((n, legs, legs), np.nan)
        self.rcond = np.full(n, np.nan)
        self.sign = np.zeros(n)

    def take(self, mask: NDArray[np.bool_], other: _State, rows: NDArray[np.intp]) -> None:
        """Rows ``rows[mask]`` from ``other``'s rows ``mask``."""
        at = rows[mask]
        for name in ("pose", "f", "norm", "j_v", "rcond", "sign"):
            getattr(self, name)[at] = getattr(other, name)[mask]


def _placeable(kind: str, poses: NDArray[np.float64]) -> NDArray[np.bool_]:
    """Rows the native batch accepts: finite, within range, and for the
    casing line tilted by less than 90°."""
    ok: NDArray[np.bool_]
    with np.errstate(invalid="ignore", over="ignore"):
        ok = np.asarray(
            np.isfinite(poses).all(axis=1) & (np.abs(poses) <= _MAX_COORDINATE).all(axis=1)
        )
        if kind == "casing-oscillator":
            ok &= np.cos(poses[:, 1]) * np.cos(poses[:, 2]) > 0
    return ok


def _jacobians(
    m: Mechanism, poses: NDArray[np.float64], threads: int | None
) -> dict[str, NDArray[Any]] | None:
    """The native Jacobians at ``poses``, or None where a row is refused (a
    zero-length leg)."""
    try:
        d: dict[str, NDArray[Any]] = _casing.mechanism_batch(
            m.native(), "jacobians", poses, "legs", "exact", threads
        )
    except ValueError:
        return None
    return d


def _evaluate(
    m: Mechanism,
    poses: NDArray[np.float64],
    target: NDArray[np.float64],
    threads: int | None,
) -> _State:
    """The state at ``poses`` against ``target`` (module docs)."""
    n = len(poses)
    s = _State(n, m.legs)
    s.pose[:] = poses
    ok = _placeable(m.kind, poses)
    _fill(m, s, np.flatnonzero(ok), target, threads)
    return s


def _fill(
    m: Mechanism,
    s: _State,
    rows: NDArray[np.intp],
    target: NDArray[np.float64],
    threads: int | None,
) -> None:
    """Evaluates ``rows`` of ``s``; a batch the native layer refuses (one
    row with a zero-length leg) is split in halves until the refused rows
    are alone (they stay at an infinite residual)."""
    if rows.size == 0:
        return
    d = _jacobians(m, s.pose[rows], threads)
    if d is None:
        if rows.size > 1:
            half = rows.size // 2
            _fill(m, s, rows[:half], target, threads)
            _fill(m, s, rows[half:], target, threads)
        return
    f = d["lengths"] - target[rows]
    with np.errstate(invalid="ignore"):
        norm = np.max(np.abs(f), axis=1)
    good = d["solved"] & np.isfinite(f).all(axis=1)
    s.f[rows] = f
    s.norm[rows] = np.where(good, norm, np.inf)
    s.j_v[rows] = d["J_v"]
    s.rcond[rows] = d["rcond"]
    with np.errstate(invalid="ignore"):
        # 0 where J_omega is not defined (an unsolved pose): no mode to compare
        s.sign[rows] = np.nan_to_num(np.sign(np.linalg.det(d["J_omega"])), nan=0.0)


def _solve(
    m: Mechanism,
    target: NDArray[np.float64],
    start: NDArray[np.float64],
    tol: float,
    max_iter: int,
    threads: int | None,
) -> dict[str, NDArray[Any]]:
    """Damped Newton from ``start`` over rows of ``target`` (module docs)."""
    n = len(target)
    state = _evaluate(m, start, target, threads)
    sign0 = state.sign.copy()
    converged = state.norm <= tol
    done = np.zeros(n, dtype=np.bool_)
    iterations = np.zeros(n, dtype=np.int64)
    for _ in range(max_iter):
        if done.all():
            break
        polishing = converged & ~done
        live = np.flatnonzero(~done)
        step = np.zeros_like(state.pose)
        step[live] = _newton_steps(m.kind, state.pose[live], state.j_v[live], state.f[live])
        accepted = np.zeros(n, dtype=np.bool_)
        alpha = 1.0
        for halving in range(HALVINGS):
            trying = ~done & ~accepted & (~polishing | (halving == 0))
            rows = np.flatnonzero(trying)
            with np.errstate(invalid="ignore"):
                t = _evaluate(m, state.pose[rows] + alpha * step[rows], target[rows], threads)
            base = state.norm[rows]
            if halving == 0:
                ok = np.where(polishing[rows], t.norm <= base, t.norm < base)
            else:
                ok = t.norm < base
            state.take(ok, t, rows)
            accepted[rows[ok]] = True
            if not (~done & ~accepted & ~polishing).any():
                break
            alpha *= 0.5
        failed = ~done & ~accepted & ~polishing
        iterations += accepted
        done |= failed | polishing
        converged |= state.norm <= tol
    converged = state.norm <= tol
    poses = np.where(converged[:, None], state.pose, np.nan)
    mode_changed = converged & (state.sign != sign0) & (sign0 != 0)
    rcond = np.where(converged, state.rcond, np.nan)
    return {
        "poses": poses,
        "converged": converged,
        "iterations": iterations,
        "residual": state.norm,
        "mode_changed": mode_changed,
        "rcond": rcond,
    }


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


def _with_positions(m: Mechanism, positions: NDArray[np.float64]) -> Mechanism:
    """``m`` with its guides held at ``positions``. A position outside its
    guide's stroke is solved all the same (as the oscillator's l5): the
    stroke is widened to hold it, which changes no length (only
    ``within_stroke`` reads the strokes, from ``m``)."""
    guides = []
    for g, s in zip(m.guides, positions, strict=True):
        x = float(s)
        stroke = (min(g.stroke[0], x), max(g.stroke[1], x))
        guides.append(dataclasses.replace(g, position=x, stroke=stroke))
    return Mechanism(
        m.kind,
        m.base,
        m.platform,
        m.stroke,
        m.max_rate,
        axes=m.axes,
        guides=guides,
        names=m.names,
    )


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
    # ``threads`` checked by the native layer on an empty batch: the solver
    # reads a refused batch as poses it cannot evaluate (``_fill``).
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
        fits(count, bytes_per_pose(n))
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
    out: dict[str, NDArray[Any]] = {
        "poses": np.full((count, n), np.nan),
        "converged": np.zeros(count, dtype=np.bool_),
        "iterations": np.zeros(count, dtype=np.int64),
        "residual": np.full(count, np.inf),
        "within_stroke": _within_stroke(m, t, positions),
        "mode_changed": np.zeros(count, dtype=np.bool_),
        "rcond": np.full(count, np.nan),
    }
    if count == 0:
        groups = []
    elif g is None:
        groups = [(m, np.arange(count))]
    else:
        values, back = np.unique(positions, axis=0, return_inverse=True)
        back = back.reshape(-1)
        order = np.argsort(back, kind="stable")
        cuts = np.searchsorted(back[order], np.arange(1, len(values)))
        groups = [
            (_with_positions(m, v), rows)
            for v, rows in zip(values, np.split(order, cuts), strict=True)
        ]
    for machine_g, rows in groups:
        if start is None:
            s0 = np.broadcast_to(neutral_pose(machine_g), (len(rows), n))
        else:
            s0 = np.broadcast_to(start, (*lead, n)).reshape(count, n)[rows]
        d = _solve(machine_g, t[rows], np.array(s0), tol_, iters, threads)
        for k, v in d.items():
            out[k][rows] = v
    return {k: v.reshape((*lead, n) if k == "poses" else lead) for k, v in out.items()}
