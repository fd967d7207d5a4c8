"""An independent, plain-NumPy model of linear-actuator parallel machines
(docs/model.md, "One model for linear-actuator machines").

Written from the model's equations in a different style from the Rust core:
rotations as products of elementary rotations, the 3-RPS's parasitic motion
by scipy's root finder (and the symmetric machine's closed form), its twist
basis by central differences of the solved pose, and ``numpy.linalg`` for
inverses and singular values. One pose at a time; the tests compare the
package against this module.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import root

SINGULAR_RCOND = 1e-12


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    c, s = math.cos(roll), math.sin(roll)
    rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    c, s = math.cos(pitch), math.sin(pitch)
    ry = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    c, s = math.cos(yaw), math.sin(yaw)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    return rz @ ry @ rx


def lengths(base, platform, r, p) -> np.ndarray:
    """|p + R b_i - B_i| per leg."""
    return np.linalg.norm(p + platform @ r.T - base, axis=1)


def stewart_pose(q) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) of a hexapod pose (x, y, z, roll, pitch, yaw)."""
    return rotation(q[3], q[4], q[5]), np.asarray(q[:3], float)


def radial_joints(rb, rp, gap_b, gap_p) -> tuple[np.ndarray, np.ndarray]:
    """The radial hexapod's joints, leg by leg (pairs of base joints at
    0, 120, 240 degrees; of platform joints at 60, 180, 300)."""
    base, plat = [], []
    for i in range(6):
        centre = 2 * math.pi / 3 * (i // 2)
        sign = -1 if i % 2 == 0 else 1
        tb = centre + sign * gap_b / 2
        tp = centre + sign * (math.pi / 3 - gap_p / 2)
        base.append([rb * math.cos(tb), rb * math.sin(tb), 0])
        plat.append([rp * math.cos(tp), rp * math.sin(tp), 0])
    return np.array(base), np.array(plat)


def rps3_joints(rb, rp) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The symmetric 3-RPS: base joints, platform joints, revolute axes."""
    t = np.array([0.0, 2 * math.pi / 3, 4 * math.pi / 3])
    circle = np.stack([np.cos(t), np.sin(t), np.zeros(3)], 1)
    axes = np.stack([-np.sin(t), np.cos(t), np.zeros(3)], 1)
    return rb * circle, rp * circle, axes


def rps3_residual(base, platform, axes, z, roll, pitch, u) -> np.ndarray:
    """(p + R b_i - B_i)·a_i for parasitic u = (x, y, yaw)."""
    r = rotation(roll, pitch, u[2])
    p = np.array([u[0], u[1], z])
    return np.einsum("ij,ij->i", p + platform @ r.T - base, axes)


def rps3_parasitic(base, platform, axes, z, roll, pitch) -> np.ndarray:
    """(x, y, yaw) by scipy's hybrid root finder from (0, 0, 0)."""
    sol = root(
        lambda u: rps3_residual(base, platform, axes, z, roll, pitch, u),
        np.zeros(3),
        method="hybr",
        tol=1e-14,
    )
    # At the root hybr may stop on "no further improvement": the residual decides.
    residual = rps3_residual(base, platform, axes, z, roll, pitch, sol.x)
    assert np.abs(residual).max() < 1e-13, (sol.message, residual)
    return sol.x


def rps3_closed_form(rp, roll, pitch) -> np.ndarray:
    """The symmetric 3-RPS's parasitic motion in closed form: each platform
    joint in the vertical plane through its base joint gives
    ``R[1,0] = R[0,1]`` (so ``tan yaw = sin(pitch) sin(roll) / (cos(pitch)
    + cos(roll))`` for R = Rz Ry Rx), ``x = rp/2 (R[0,0] - R[1,1])`` and
    ``y = -rp/2 (R[0,1] + R[1,0])`` (the form of Lee and Shah's symmetric
    3-RPS, here in fixed-axis angles)."""
    yaw = math.atan2(math.sin(pitch) * math.sin(roll), math.cos(pitch) + math.cos(roll))
    r = rotation(roll, pitch, yaw)
    return np.array([rp / 2 * (r[0, 0] - r[1, 1]), -rp / 2 * (r[0, 1] + r[1, 0]), yaw])


def rps3_pose(base, platform, axes, e) -> tuple[np.ndarray, np.ndarray]:
    """(R, p) at task coordinates e = (z, roll, pitch)."""
    z, roll, pitch = e
    x, y, yaw = rps3_parasitic(base, platform, axes, z, roll, pitch)
    return rotation(roll, pitch, yaw), np.array([x, y, z])


def twist_basis_fd(pose_of, e, h=1e-6) -> np.ndarray:
    """G (6 x M) by central differences of (R, p) = pose_of(e): v = dp/de,
    [ω]x = dR/de R^T."""
    e = np.asarray(e, float)
    r0, _ = pose_of(e)
    g = np.zeros((6, e.size))
    for k in range(e.size):
        d = np.zeros(e.size)
        d[k] = h
        (ra, pa), (rm, pm) = pose_of(e + d), pose_of(e - d)
        w = (ra - rm) / (2 * h) @ r0.T
        g[:3, k] = (pa - pm) / (2 * h)
        g[3:, k] = [w[2, 1], w[0, 2], w[1, 0]]
    return g


def jacobians(base, platform, r, p, g) -> dict[str, np.ndarray]:
    """J_b, J_omega = J_b G, J_v = J_omega^-1 diag(L), T = G J_v, J_T, J_R."""
    rb = platform @ r.T
    legs = p + rb - base
    length = np.linalg.norm(legs, axis=1)
    j_b = np.hstack([legs, np.cross(rb, legs)])
    j_omega = j_b @ g
    inv = np.linalg.inv(j_omega)
    rcond = 1 / (np.linalg.norm(j_omega, 1) * np.linalg.norm(inv, 1))
    j_v = inv @ np.diag(length)
    t = g @ j_v
    return {
        "J_b": j_b,
        "J_omega": j_omega,
        "J_v": j_v,
        "J_T": t[:3],
        "J_R": t[3:],
        "lengths": length,
        "rcond": rcond,
        "singular": rcond < SINGULAR_RCOND,
    }


def measures(j: np.ndarray, rates: np.ndarray) -> dict[str, np.ndarray]:
    """Singular values, volume (4π/3 σ1σ2σ3) and isotropy σ3/σ1 of J W."""
    s = np.linalg.svd(j @ np.diag(rates), compute_uv=False)
    return {
        "singular_values": s,
        "volume": 4 * math.pi / 3 * np.prod(s),
        "isotropy": s[2] / s[0],
    }
