"""An independent reference for the parallel-drive arm, written from the
paper (Choi, Lee and Jeong, 1989), its corrections and the wrist convention
in docs/parallel_drive.md, not from the Rust code.

Where the package sums closed-form per-link terms (3-DOF) or builds link
Jacobians in the frame that turns with q1 and differentiates them with dual
numbers (six-axis), this reference works in the world frame: it composes
each link's pose from elementary rotations (``Rz(q1)``, turns about the arm
plane's normal, Rodrigues turns about the wrist axes), lets sympy
differentiate the centre-of-mass positions p(q) and principal-axis matrices
R(q) once and twice, and assembles everything else numerically in NumPy:

- centre-of-mass velocity ``v = Σ_k ∂p/∂q_k q̇_k``;
- body angular velocity ``ω_b = vee(Rᵀ Ṙ)``;
- ``T = ½ Σ (m |v|² + ω_bᵀ I_c ω_b) + ½ I1a q̇1²`` with moments about the
  centre of mass: the table's moments of links 2 and 3 are about O, so
  ``I_c = (I_a, I_t1 − m ρ², I_t2 − m ρ²)`` (parallel-axis theorem);
- ``P = g Σ m p_z``;
- D as the Hessian of T in q̇, its q-derivatives from the second derivatives
  of p and R, the Christoffel C, ``∂P/∂q`` and ``τ = D q̈ + C q̇ + ∂P/∂q``.

Everything is vectorised over a leading sample axis: joint arrays are
``(N, n)``; parameters are a link table ``(L, 6)`` (rows links 2, 3, …,
columns I_a, I_t1, I_t2, m, rho, a), ``I1a`` and ``g``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import sympy as sp
from numpy.typing import NDArray

F64 = NDArray[np.float64]

#: Table 1 of the paper, links 2–5: I_a, I_t1, I_t2 (kg·m²), m (kg), ρ, a (m).
TABLE1 = np.array(
    [
        [7.21, 5.04, 2.62, 50.0, -0.24, 0.55],
        [0.82, 0.61, 0.75, 15.0, -0.14, 0.35],
        [2.45, 0.61, 0.39, 6.0, 0.0, 0.55],
        [2.90, 4.69, 2.24, 22.0, 0.0, 0.80],
    ]
)

# ---------------------------------------------------------------- kinematics


def _rz(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _ry(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rx(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


@dataclass(frozen=True)
class _Link:
    """One link: its COM and principal axes (columns along, joint, transverse)."""

    row: int
    com: sp.Matrix
    axes: sp.Matrix
    about_o: bool


def _links(dof: int) -> tuple[tuple[sp.Symbol, ...], list[_Link], list[sp.Symbol]]:
    """Symbolic links of the 3-DOF (dof = 3) or six-axis (dof = 6) arm.

    World frame: x, y horizontal, z up; the arm plane is spanned by the
    radial ``e_r = Rz(q1) x̂`` and z. ``Rz(q1) Ry(−α)`` is the frame of a link
    lying in the plane at ``α`` from e_r towards z: its columns are the link
    direction, ``e_θ = Rz(q1) ŷ`` (the plane normal, up to sign: the joint
    axis) and the in-plane transverse (where the direction moves as α grows).
    """
    q = sp.symbols(f"q1:{dof + 1}", real=True)
    n_links = 4 if dof == 3 else 7
    rho = sp.symbols(f"rho2:{n_links + 2}", real=True)
    a = sp.symbols(f"a2:{n_links + 2}", real=True)

    def in_plane(alpha: sp.Expr) -> sp.Matrix:
        return _rz(q[0]) * _ry(-alpha)

    q2, q3 = q[1], q[2]
    f2 = in_plane(sp.pi / 2 - q2)  # u2 = (sin q2, cos q2) in (radial, height)
    f3 = in_plane(q3)  # u3 = (cos q3, sin q3)
    u2, u3 = f2[:, 0], f3[:, 0]
    p_point, q_point = a[1] * u3, a[0] * u2  # P = a3 u3, Q = a2 u2
    links = [
        _Link(0, rho[0] * u2, f2, True),
        _Link(1, rho[1] * u3, f3, True),
        _Link(2, p_point + rho[2] * u2, f2, False),  # parallel to link 2
        _Link(3, q_point - rho[3] * u3, in_plane(q3 + sp.pi), False),  # along −u3
    ]
    if dof == 6:
        q4, q5, q6 = q[3], q[4], q[5]
        r_point = q_point - a[3] * u3  # the end of link 5
        # Link 6 turns by q4 relative to link 5 (direction −u3), in the plane.
        f6 = in_plane(q3 + sp.pi + q4)
        u6 = f6[:, 0]
        # Link 7 turns by q5 about link 6's in-plane transverse axis (its
        # third column): a turn about a frame's own z axis.
        f7 = f6 * _rz(q5)
        u7 = f7[:, 0]
        # Link 8 turns by q6 about link 7's direction (its own x axis).
        f8 = f7 * _rx(q6)
        joint7 = r_point + a[4] * u6
        # Principal axes (along, joint, transverse): for links 7 and 8 the
        # joint axis is the third column (link 6's transverse axis at q6 = 0).
        swap = sp.Matrix([[1, 0, 0], [0, 0, 1], [0, 1, 0]])
        links += [
            _Link(4, r_point + rho[4] * u6, f6, False),
            _Link(5, joint7 + rho[5] * u7, f7 * swap, False),
            _Link(6, joint7 + (a[5] + rho[6]) * u7, f8 * swap, False),
        ]
    return q, links, [*rho, *a]


def _flat_lambdify(args: list[sp.Symbol], exprs: list[sp.Expr]) -> Callable[..., F64]:
    """``f(*arrays) -> (N, len(exprs))``, broadcasting constant entries."""
    f = sp.lambdify(args, exprs, modules="numpy", cse=True)

    def run(*values: F64) -> F64:
        n = np.broadcast(*values).shape
        out = f(*values)
        return np.stack([np.broadcast_to(np.asarray(x, dtype=float), n) for x in out], axis=-1)

    return run


@dataclass(frozen=True)
class _Compiled:
    """Lambdified p, R and their first and second q-derivatives, per link."""

    dof: int
    rows: tuple[int, ...]
    about_o: tuple[bool, ...]
    # each: f(q..., rho..., a...) -> (N, n_links, ...) flattened
    p: Callable[..., F64]
    dp: Callable[..., F64]
    ddp: Callable[..., F64]
    r: Callable[..., F64]
    dr: Callable[..., F64]
    ddr: Callable[..., F64]


@functools.cache
def _compiled(dof: int) -> _Compiled:
    q, links, params = _links(dof)
    args = [*q, *params]
    p, dp, ddp, r, dr, ddr = [], [], [], [], [], []
    for link in links:
        p += list(link.com)
        r += list(link.axes)
        for k in range(dof):
            dp += list(link.com.diff(q[k]))
            dr += list(link.axes.diff(q[k]))
            for m in range(dof):
                ddp += list(link.com.diff(q[k], q[m]))
                ddr += list(link.axes.diff(q[k], q[m]))
    return _Compiled(
        dof,
        tuple(link.row for link in links),
        tuple(link.about_o for link in links),
        *(_flat_lambdify(args, e) for e in (p, dp, ddp, r, dr, ddr)),
    )


# ---------------------------------------------------------------- dynamics


def _vee(skew: F64) -> F64:
    """The vector of (the skew part of) ``skew``, shape (..., 3, 3) -> (..., 3)."""
    return 0.5 * np.stack(
        [
            skew[..., 2, 1] - skew[..., 1, 2],
            skew[..., 0, 2] - skew[..., 2, 0],
            skew[..., 1, 0] - skew[..., 0, 1],
        ],
        axis=-1,
    )


@dataclass(frozen=True)
class Kinematics:
    """Per-link Jacobians at N samples (L links, n joints).

    ``jv[s, l, :, k] = ∂p_l/∂q_k``; ``jb[s, l, :, k]`` body angular velocity
    per unit q̇_k; ``djv``, ``djb`` their derivatives along q_m (last axis).
    """

    p: F64  # (N, L, 3)
    jv: F64  # (N, L, 3, n)
    jb: F64  # (N, L, 3, n)
    djv: F64 | None  # (N, L, 3, n, n); None unless asked for
    djb: F64 | None  # (N, L, 3, n, n); None unless asked for


def kinematics(table: F64, q: F64, slopes: bool = True) -> Kinematics:
    """Link kinematics of the arm of ``table`` at joint angles ``q`` (N, n);
    without ``slopes``, not the q-derivatives of the Jacobians (the energies
    and D need none, and they are most of the cost)."""
    n = q.shape[-1]
    c = _compiled(n)
    links = len(c.rows)
    params = [*table[:, 4], *table[:, 5]]
    args = [*q.T, *params]
    samples = q.shape[0]
    p = c.p(*args).reshape(samples, links, 3)
    jv = c.dp(*args).reshape(samples, links, n, 3).transpose(0, 1, 3, 2)
    r = c.r(*args).reshape(samples, links, 3, 3)
    dr = c.dr(*args).reshape(samples, links, n, 3, 3)
    rt = np.swapaxes(r, -1, -2)
    # ω_b per unit q̇_k = vee(Rᵀ ∂R/∂q_k); its q_m-derivative adds ∂Rᵀ/∂q_m ∂R/∂q_k.
    jb = _vee(rt[:, :, None] @ dr).transpose(0, 1, 3, 2)
    if not slopes:
        return Kinematics(p, jv, jb, None, None)
    djv = c.ddp(*args).reshape(samples, links, n, n, 3).transpose(0, 1, 4, 2, 3)
    ddr = c.ddr(*args).reshape(samples, links, n, n, 3, 3)
    drt = np.swapaxes(dr, -1, -2)
    djb = _vee(rt[:, :, None, None] @ ddr + drt[:, :, None, :] @ dr[:, :, :, None])
    djb = djb.transpose(0, 1, 4, 2, 3)  # (N, L, 3, k, m)
    return Kinematics(p, jv, jb, djv, djb)


def _com_moments(table: F64, about_o: tuple[bool, ...]) -> tuple[F64, F64]:
    """Masses (L,) and principal moments about the centres of mass (L, 3)."""
    m = table[:, 3]
    moments = table[:, :3].copy()
    for row, flag in enumerate(about_o):
        if flag:
            shift = m[row] * table[row, 4] ** 2
            moments[row, 1:] -= shift
    return m, moments


def _mass(table: F64, i1a: float, kin: Kinematics) -> F64:
    """D (N, n, n) from the link Jacobians."""
    m, moments = _com_moments(table, _compiled(kin.jv.shape[-1]).about_o)
    d = np.einsum("l,slik,slij->skj", m, kin.jv, kin.jv)
    d += np.einsum("la,slak,slaj->skj", moments, kin.jb, kin.jb)
    d[:, 0, 0] += i1a
    return d


def mass_matrix_and_slopes(table: F64, i1a: float, q: F64) -> tuple[F64, F64]:
    """D (N, n, n) and ``∂D_ij/∂q_m`` (N, n, n, m)."""
    kin = kinematics(table, q)
    assert kin.djv is not None and kin.djb is not None
    m, moments = _com_moments(table, _compiled(q.shape[-1]).about_o)
    dd = np.einsum("l,slikm,slij->skjm", m, kin.djv, kin.jv)
    dd += np.einsum("la,slakm,slaj->skjm", moments, kin.djb, kin.jb)
    dd = dd + np.swapaxes(dd, 1, 2)
    return _mass(table, i1a, kin), dd


def mass_matrix(table: F64, i1a: float, q: F64) -> F64:
    return _mass(table, i1a, kinematics(table, q, slopes=False))


def coriolis(table: F64, i1a: float, q: F64, qd: F64) -> F64:
    """``C_ij = Σ_k ½(∂_k D_ij + ∂_j D_ik − ∂_i D_jk) q̇_k``."""
    _, dd = mass_matrix_and_slopes(table, i1a, q)
    gamma = 0.5 * (dd + np.swapaxes(dd, 2, 3) - np.transpose(dd, (0, 3, 1, 2)))
    # gamma[s, i, j, k] = ½(∂_k D_ij + ∂_j D_ik − ∂_i D_jk)
    return np.einsum("sijk,sk->sij", gamma, qd)


def _potential(table: F64, g: float, kin: Kinematics) -> F64:
    return g * np.einsum("l,sl->s", table[:, 3], kin.p[:, :, 2])


def potential_energy(table: F64, g: float, q: F64) -> F64:
    return _potential(table, g, kinematics(table, q, slopes=False))


def gravity(table: F64, g: float, q: F64) -> F64:
    kin = kinematics(table, q, slopes=False)
    return g * np.einsum("l,slk->sk", table[:, 3], kin.jv[:, :, 2, :])


def _kinetic(table: F64, i1a: float, kin: Kinematics, qd: F64) -> F64:
    """T from the link velocities directly (not through D)."""
    m, moments = _com_moments(table, _compiled(kin.jv.shape[-1]).about_o)
    v = np.einsum("slik,sk->sli", kin.jv, qd)
    w = np.einsum("slik,sk->sli", kin.jb, qd)
    t = 0.5 * np.einsum("l,sli->s", m, v**2) + 0.5 * np.einsum("la,sla->s", moments, w**2)
    return t + 0.5 * i1a * qd[:, 0] ** 2


def kinetic_energy(table: F64, i1a: float, q: F64, qd: F64) -> F64:
    """T from the link velocities directly (not through D)."""
    return _kinetic(table, i1a, kinematics(table, q, slopes=False), qd)


def inverse_dynamics(table: F64, i1a: float, g: float, q: F64, qd: F64, qdd: F64) -> F64:
    d = mass_matrix(table, i1a, q)
    c = coriolis(table, i1a, q, qd)
    return np.einsum("sij,sj->si", d, qdd) + np.einsum("sij,sj->si", c, qd) + gravity(table, g, q)


def euler_lagrange(
    table: F64, i1a: float, g: float, q: F64, qd: F64, qdd: F64, h: float = 1e-5
) -> F64:
    """τ_i = d/dt ∂T/∂q̇_i − ∂T/∂q_i + ∂P/∂q_i by central differences of the
    energies along q(t) = q + q̇ t + ½ q̈ t².

    T is quadratic in q̇, so a central q̇-difference with any step is exact
    up to rounding: step 1 rad/s keeps that rounding at ~ε·T. The t- and
    q-differences (step ``h``) err by O(h²) (~1e-10 relative at h = 1e-5)
    plus rounding ~ε·T/h (~1e-11·T).
    """
    n = q.shape[-1]
    eye = np.eye(n)

    def kin(qq: F64) -> Kinematics:
        # each configuration's kinematics once, for every energy taken there
        return kinematics(table, qq, slopes=False)

    def momentum(qq: F64, vv: F64) -> F64:
        k = kin(qq)
        cols = [
            (_kinetic(table, i1a, k, vv + e) - _kinetic(table, i1a, k, vv - e)) / 2 for e in eye
        ]
        return np.stack(cols, axis=-1)

    def at(t: float) -> tuple[F64, F64]:
        return q + qd * t + 0.5 * qdd * t * t, qd + qdd * t

    dpdt = (momentum(*at(h)) - momentum(*at(-h))) / (2 * h)
    dtdq, dpdq = [], []
    for e in eye:
        up, down = kin(q + h * e), kin(q - h * e)
        dtdq.append((_kinetic(table, i1a, up, qd) - _kinetic(table, i1a, down, qd)) / (2 * h))
        dpdq.append((_potential(table, g, up) - _potential(table, g, down)) / (2 * h))
    return dpdt - np.stack(dtdq, axis=-1) + np.stack(dpdq, axis=-1)


# ---------------------------------------------------------------- test data


def random_table(rng: np.random.Generator, links: int) -> F64:
    """A physically consistent random link table, rows links 2, 3, ….

    Moments come from second moments ``(x, y, z) >= 0`` of the mass about
    the principal axes at the centre of mass (``I_a = y + z``,
    ``I_t1 = x + z``, ``I_t2 = x + y``), so they obey the triangle inequality;
    links 2 and 3 then get ``m ρ²`` added to ``I_t1`` and ``I_t2`` (moments
    about O). ``a4 = a2``.
    """
    table = np.empty((links, 6))
    second = rng.uniform(0.02, 1.0, (links, 3))
    table[:, 0] = second[:, 1] + second[:, 2]
    table[:, 1] = second[:, 0] + second[:, 2]
    table[:, 2] = second[:, 0] + second[:, 1]
    table[:, 3] = rng.uniform(0.5, 30.0, links)
    table[:, 4] = rng.uniform(-0.5, 0.5, links)
    table[:, 5] = rng.uniform(0.1, 1.0, links)
    table[2, 5] = table[0, 5]
    shift = table[:2, 3] * table[:2, 4] ** 2
    table[:2, 1] += shift
    table[:2, 2] += shift
    return table
