"""Independent references for what the oscillator delivers: the actuator
forces' generalised force by virtual work on the legs, linear programmes
over the force box (scipy.optimize.linprog), the loaded equilibrium by
forward kinematics, and the legs' distances by sampling. Imports nothing of
casing."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from reference import oscillator as ref


def force_map(bases, platform, pose, constraint="exact"):
    """A (4 x 4): the generalised force (F_z, tau) on the task of actuator
    forces f, Q = A f, by virtual work: leg i pushes the platform with
    f_i u_i at P_i = C + R b_i, whose power on the twist (V at C, omega) is
    f_i (u_i . V + (R b_i x u_i) . omega), and [V; omega] = G e, so
    Q = G^T [u_i ; R b_i x u_i]_i f. Also returns the legs' unit vectors."""
    pose = np.asarray(pose, float)
    rot = ref.rotation(pose[1], pose[2], pose[3])
    legs, rb, c = ref.legs_from_rotation(bases, platform, pose[0], rot)
    u = legs / np.linalg.norm(legs, axis=-1)[:, None]
    wrench_per_force = np.concatenate([u, np.cross(rb, u)], axis=-1)  # (4, 6)
    g = ref.g_matrix(c, rot[:, 2], constraint)
    return g.T @ wrench_per_force.T, u


def lp_capability(a, push, pull, d, guide=None):
    """max alpha s.t. A f = alpha d, -pull <= f <= push (linprog).

    ``guide=(u_legs, direction, push5, pull5)`` adds l5: its force f5 and
    the guide's reaction r (free, normal to the guide's direction) hold the
    shared joint of legs 1 and 4 in equilibrium,
    -f1 u1 - f4 u4 + f5 u + r = 0, r . u = 0. Returns (alpha, f); alpha is
    inf when unbounded."""
    n = len(push)
    extra = 0 if guide is None else 4  # f5 and r (3)
    nv = n + extra + 1
    cost = np.zeros(nv)
    cost[-1] = -1.0
    rows = [np.concatenate([a, np.zeros((4, extra)), -np.asarray(d, float)[:, None]], axis=1)]
    rhs = [np.zeros(4)]
    bounds = [(-pull[i], push[i]) for i in range(n)]
    if guide is not None:
        u_legs, u, push5, pull5 = guide
        eq = np.zeros((3, nv))
        eq[:, 0] = -u_legs[0]
        eq[:, 3] = -u_legs[3]
        eq[:, n] = u
        eq[:, n + 1 : n + 4] = np.eye(3)
        normal = np.zeros((1, nv))
        normal[0, n + 1 : n + 4] = u
        rows += [eq, normal]
        rhs += [np.zeros(3), np.zeros(1)]
        bounds += [(-pull5, push5)] + [(None, None)] * 3
    bounds.append((0, None))
    res = linprog(
        cost, A_eq=np.vstack(rows), b_eq=np.concatenate(rhs), bounds=bounds, method="highs"
    )
    if res.status == 3:
        return np.inf, None
    assert res.status == 0, res.message
    return res.x[-1], res.x[:-1]


def lp_load_factor(a, push, pull, w):
    """min t s.t. A f = w, -t pull <= f <= t push, t >= 0 (linprog)."""
    n = len(push)
    cost = np.zeros(n + 1)
    cost[-1] = 1.0
    a_eq = np.concatenate([a, np.zeros((4, 1))], axis=1)
    a_ub = np.zeros((2 * n, n + 1))
    for i in range(n):
        a_ub[2 * i, i], a_ub[2 * i, -1] = 1.0, -push[i]
        a_ub[2 * i + 1, i], a_ub[2 * i + 1, -1] = -1.0, -pull[i]
    bounds = [(None, None)] * n + [(0, None)]
    res = linprog(
        cost, A_ub=a_ub, b_ub=np.zeros(2 * n), A_eq=a_eq, b_eq=w, bounds=bounds, method="highs"
    )
    assert res.status == 0, res.message
    return res.x[-1], res.x[:-1]


def rotation_vector(r):
    """The rotation vector of a rotation matrix close to I (log map)."""
    angle = np.arccos(np.clip((np.trace(r) - 1.0) / 2.0, -1.0, 1.0))
    vee = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]]) / 2.0
    s = np.sin(angle)
    return vee if s < 1e-12 else vee * angle / s


def loaded_displacement(base, platform, pose, k, w_ext, guide=None):
    """The displacement (dz, dtheta) of the casing under the external load
    w_ext on the platform (generalised force conjugate to (zdot, omega)):
    the actuators hold it, A f + w_ext = 0, each shortens by f_i / k_i
    (push compresses it), and the new pose is the forward kinematics of the
    new lengths. ``guide=(anchor, direction, l5, k5)`` lets l5 yield too,
    f5 from the shared joint's equilibrium along the guide."""
    pose = np.asarray(pose, float)
    bases = base if guide is None else ref.bases_at(base, guide[0], guide[1], guide[2])
    a, u_legs = force_map(bases, platform, pose)
    f = np.linalg.solve(a, -np.asarray(w_ext, float))
    lengths = ref.lengths_from_rotation(
        bases, platform, pose[0], ref.rotation(pose[1], pose[2], pose[3])
    )
    new_lengths = lengths - f / np.asarray(k, float)[:4]
    new_bases = bases
    if guide is not None:
        anchor, direction, l5, k5 = guide
        f5 = (f[0] * u_legs[0] + f[3] * u_legs[3]) @ direction
        new_bases = ref.bases_at(base, anchor, direction, l5 - f5 / k5)
    p, ok, _, _ = ref.forward_kinematics(new_bases[None], platform, new_lengths[None], pose[None])
    assert ok[0]
    p = p[0]
    r0 = ref.rotation(pose[1], pose[2], pose[3])
    r1 = ref.rotation(p[1], p[2], p[3])
    return np.concatenate([[p[0] - pose[0]], rotation_vector(r1 @ r0.T)])


def sampled_distance(p1, q1, p2, q2, n=401):
    """min |x - y| over n points of each segment, and the sampling's bound
    on its error (a point is at most half a step from the closest)."""
    s = np.linspace(0.0, 1.0, n)
    x = p1 + s[:, None] * (q1 - p1)
    y = p2 + s[:, None] * (q2 - p2)
    d = np.linalg.norm(x[:, None, :] - y[None, :, :], axis=-1)
    step = (np.linalg.norm(q1 - p1) + np.linalg.norm(q2 - p2)) / (n - 1)
    return d.min(), step


def cone_angle(leg, axis):
    """The angle between a leg's direction and a joint's axis (rad), by acos."""
    c = leg @ axis / (np.linalg.norm(leg) * np.linalg.norm(axis))
    return np.arccos(np.clip(c, -1.0, 1.0))
