"""Independent references for what any linear-actuator machine delivers
(docs/model.md, "What the machine delivers"): the generalised force of the
leg forces by virtual work on the legs' lines, linear programmes over the
force box (scipy.optimize.linprog) of any size, and the legs' joint angles
and distances from the joints. Imports nothing of casing."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from reference import mechanism as mref


def force_map(base, platform, r, p, g):
    """A (M x N): the generalised force Q = A f of leg forces f (positive
    pushing). Leg i pushes the platform with f_i u_i at its joint p + R b_i,
    a wrench at the platform origin of [u_i; (R b_i) x u_i] per unit force,
    whose power on the twist G e gives Q = G^T [u_i; R b_i x u_i]_i f."""
    rb = platform @ r.T
    legs = p + rb - base
    u = legs / np.linalg.norm(legs, axis=1)[:, None]
    return g.T @ np.hstack([u, np.cross(rb, u)]).T


def stewart_map(base, platform, q):
    """A of a hexapod at q = (x, y, z, roll, pitch, yaw): G = I."""
    r, p = mref.stewart_pose(q)
    return force_map(base, platform, r, p, np.eye(6))


def rps3_map(base, platform, axes, e):
    """A of a 3-RPS at e = (z, roll, pitch), G by central differences of
    the solved pose. The base revolute joints' reactions do no work on the
    task's velocities, so the legs alone hold the task's generalised force."""

    def pose_of(x):
        return mref.rps3_pose(base, platform, axes, x)

    r, p = pose_of(e)
    return force_map(base, platform, r, p, mref.twist_basis_fd(pose_of, e))


def lp_capability(a, push, pull, d):
    """max alpha s.t. A f = alpha d, -pull <= f <= push (linprog);
    inf when unbounded."""
    m, n = a.shape
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    a_eq = np.hstack([a, -np.asarray(d, float)[:, None]])
    bounds = [(-pull[i], push[i]) for i in range(n)] + [(0, None)]
    res = linprog(cost, A_eq=a_eq, b_eq=np.zeros(m), bounds=bounds, method="highs")
    if res.status == 3:
        return np.inf
    assert res.status == 0, res.message
    return res.x[-1]


def lp_load_factor(a, push, pull, w):
    """min t s.t. A f = w, -t pull <= f <= t push, t >= 0 (linprog)."""
    m, n = a.shape
    cost = np.zeros(n + 1)
    cost[-1] = 1.0
    a_ub = np.zeros((2 * n, n + 1))
    for i in range(n):
        a_ub[2 * i, i], a_ub[2 * i, -1] = 1.0, -push[i]
        a_ub[2 * i + 1, i], a_ub[2 * i + 1, -1] = -1.0, -pull[i]
    res = linprog(
        cost,
        A_ub=a_ub,
        b_ub=np.zeros(2 * n),
        A_eq=np.hstack([a, np.zeros((m, 1))]),
        b_eq=w,
        bounds=[(None, None)] * n + [(0, None)],
        method="highs",
    )
    assert res.status == 0, res.message
    return res.x[-1]


def joint_angles(base, platform, r, p, base_axes, platform_axes):
    """Per leg the angles (base, platform) between the leg and each joint's
    axis (the platform's turned by R), by arccos."""
    legs = p + platform @ r.T - base
    out = np.zeros((len(base), 2))
    for i, leg in enumerate(legs):
        for k, axis in enumerate((base_axes[i], r @ platform_axes[i])):
            c = leg @ axis / (np.linalg.norm(leg) * np.linalg.norm(axis))
            out[i, k] = np.arccos(np.clip(c, -1.0, 1.0))
    return out
