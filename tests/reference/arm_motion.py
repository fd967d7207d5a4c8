"""An independent reference for the arm in motion and its realisable design,
written from docs/parallel_drive.md, not from the Rust code.

- The closed loop of ``simulate`` as a right-hand side for
  ``scipy.integrate.solve_ivp``: the desired trajectory between samples is
  SciPy's piecewise quintic Hermite interpolant
  (``BPoly.from_derivatives``), D, C and g come from
  ``reference/parallel_drive.py`` (link kinematics by sympy), and q̈ from
  ``numpy.linalg.solve``.
- The design conditions (9)–(15) and (19)–(28) as printed, the constant
  inertias of eqs. (18) and (29), and the rigid-body triangle inequalities
  about each link's centre of mass, in NumPy.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import BPoly

from reference import parallel_drive as arm_ref

F64 = NDArray[np.float64]


def hermite(t: F64, q: F64, qd: F64, qdd: F64) -> Callable[[float], tuple[F64, F64, F64]]:
    """The C² piecewise quintic through samples ``(T, n)`` of q, q̇, q̈ at ``t``:
    a function of time giving ``(q, q̇, q̈)``, each ``(n,)``."""
    n = q.shape[-1]
    polys = [
        BPoly.from_derivatives(t, np.stack([q[:, i], qd[:, i], qdd[:, i]], axis=-1))
        for i in range(n)
    ]
    rates = [p.derivative() for p in polys]
    accelerations = [p.derivative(2) for p in polys]

    def at(time: float) -> tuple[F64, F64, F64]:
        return (
            np.array([float(p(time)) for p in polys]),
            np.array([float(p(time)) for p in rates]),
            np.array([float(p(time)) for p in accelerations]),
        )

    return at


def linearized_inertias(table: F64, i1a: float) -> F64:
    """Eq. (18) (4 links) or the corrected (29) diagonal (7 links), kg·m²."""
    ia, it1, it2 = table[:, 0], table[:, 1], table[:, 2]
    j2 = it1[0] + it1[2] + ia[0] + ia[2] - it2[0] - it2[2]
    j3 = it1[1] + it1[3] + ia[1] + ia[3] - it2[1] - it2[3]
    if len(table) == 4:
        return np.array([i1a + ia.sum(), j2, j3])
    d44 = ia[4] + 2 * ia[5] + 2 * ia[6] + it1[4] - it1[5] - it1[6] - it2[4]
    return np.array([i1a + ia.sum(), j2, j3 + d44, d44, it1[5] + it1[6], ia[6]])


def controller_torque(
    controller: str,
    gains: tuple[F64, F64],
    inertia: F64,
    model: tuple[F64, F64],
    state: tuple[F64, F64],
    desired: tuple[F64, F64, F64],
) -> F64:
    """The controllers of docs/parallel_drive.md, unclipped: ``model`` is
    ``(D, h = C q̇ + g)`` at ``state = (q, q̇)``."""
    (kp, kd), (d, h), (q, qd) = gains, model, state
    q_d, qd_d, qdd_d = desired
    feedback = kp * (q_d - q) + kd * (qd_d - qd)
    if controller == "pd":
        return feedback
    if controller == "pd+ff":
        return inertia * qdd_d + feedback
    if controller == "computed_torque":
        return d @ (qdd_d + feedback / inertia) + h
    raise ValueError(controller)


Model = Callable[[F64, F64], tuple[F64, F64]]


def reference_model(table: F64, i1a: float, g: float) -> Model:
    """``(q, q̇) -> (D, h = C q̇ + g)`` of ``reference/parallel_drive.py``."""

    def model(q: F64, qd: F64) -> tuple[F64, F64]:
        d, dd = arm_ref.mass_matrix_and_slopes(table, i1a, q[None])
        # (C q̇)_i = Σ_jk Γ_ijk q̇_j q̇_k, Γ_ijk = ½(∂_k D_ij + ∂_j D_ik − ∂_i D_jk).
        gamma = 0.5 * (dd[0] + np.swapaxes(dd[0], 1, 2) - np.transpose(dd[0], (2, 0, 1)))
        h = np.einsum("ijk,j,k->i", gamma, qd, qd)
        return d[0], h + arm_ref.gravity(table, g, q[None])[0]

    return model


def closed_loop(
    table: F64,
    i1a: float,
    g: float,
    controller: str,
    kp: F64,
    kd: F64,
    desired: Callable[[float], tuple[F64, F64, F64]],
    tau_max: F64 | None = None,
    model: Model | None = None,
) -> Callable[[float, F64], F64]:
    """``f(t, y)`` with ``y = (q, q̇)`` for ``solve_ivp``: the arm under the
    controller, tracking ``desired(t)``; torques clipped to ``±tau_max``.
    ``model`` gives D and h (default: :func:`reference_model`)."""
    inertia = linearized_inertias(table, i1a)
    n = len(kp)
    dynamics = model or reference_model(table, i1a, g)

    def rhs(time: float, y: F64) -> F64:
        q, qd = y[:n], y[n:]
        d, h = dynamics(q, qd)
        tau = controller_torque(controller, (kp, kd), inertia, (d, h), (q, qd), desired(time))
        if tau_max is not None:
            tau = np.clip(tau, -tau_max, tau_max)
        return np.concatenate([qd, np.linalg.solve(d, tau - h)])

    return rhs


# ---------------------------------------------------------------- the design


def residuals(table: F64) -> F64:
    """``left − right`` of (9), (11), (12), (14), (15) (4 links) or of
    (19)–(28) and ``I8t1 − I8t2`` (7 links), as printed."""
    ia, it1, it2, m, rho, a = table.T
    if len(table) == 4:
        return np.array(
            [
                m[3] * a[0] * rho[3] - m[2] * a[1] * rho[2],
                it2[0] + it2[2] + m[2] * rho[2] ** 2 + m[3] * a[0] ** 2 - ia[0] - ia[2],
                it2[1] + it2[3] + m[2] * a[1] ** 2 + m[3] * rho[3] ** 2 - ia[1] - ia[3],
                m[0] * rho[0] + m[2] * rho[2] + m[3] * a[0],
                m[1] * rho[1] + m[2] * a[1] - m[3] * rho[3],
            ]
        )
    # Rows 0..6 are links 2..8.
    m678, m78 = m[4] + m[5] + m[6], m[5] + m[6]
    m5678 = m[3] + m678
    return np.array(
        [
            it2[5] + it2[6] - ia[5] - ia[6],
            it2[4] + it1[5] + it1[6] + m[4] * rho[4] ** 2 + m78 * a[4] ** 2 - ia[4] - ia[5] - ia[6],
            it2[0] + it2[2] + m[2] * rho[2] ** 2 + m5678 * a[0] ** 2 - ia[0] - ia[2],
            it2[1]
            + it2[3]
            + m[2] * a[1] ** 2
            + m[3] * rho[3] ** 2
            + m678 * a[3] ** 2
            - ia[1]
            - ia[3],
            m[3] * a[0] * rho[3] - m[2] * a[1] * rho[2] + m678 * a[0] * a[3],
            m[4] * rho[4] + m78 * a[4],
            rho[5],
            a[5] + rho[6],
            m[0] * rho[0] + m[2] * rho[2] + m5678 * a[0],
            m[1] * rho[1] + m[2] * a[1] - m[3] * rho[3] - m678 * a[3],
            it1[6] - it2[6],
        ]
    )


def triangle_margins(table: F64) -> F64:
    """``(L, 3)``: ``I_t1 + I_t2 − I_a``, ``I_a + I_t2 − I_t1``,
    ``I_a + I_t1 − I_t2`` about each link's centre of mass (links 2 and 3's
    table moments are about O: less ``m ρ²`` on I_t1 and I_t2)."""
    ia, it1, it2, m, rho = (table[:, k].copy() for k in range(5))
    shift = m[:2] * rho[:2] ** 2
    it1[:2] -= shift
    it2[:2] -= shift
    return np.stack([it1 + it2 - ia, ia + it2 - it1, ia + it1 - it2], axis=-1)
