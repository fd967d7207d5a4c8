"""An independent, plain-NumPy implementation of the oscillator's model (docs/model.md).

Written from the specification, deliberately in a different style from the
Rust core: explicit 6×4 matrices G built from the constraint equations, and
``numpy.linalg`` for inverses and singular values. Vectorised over a leading
batch axis. The tests compare the package against this module.
"""

from __future__ import annotations

import math

import numpy as np

SINGULAR_RCOND = 1e-12

DEFAULT_BASE = np.array([[1.5, 0.0, 0.3], [0.0, 1.1, 0.0], [0.0, -1.1, 0.0], [1.5, 0.0, 0.3]])
DEFAULT_PLATFORM = np.array([[0.9, 0.6, 0.0], [0.0, 1.1, 0.0], [0.0, -1.1, 0.0], [0.9, -0.6, 0.0]])
DEFAULT_STROKE = np.array([[0.65, 1.45], [0.45, 1.15], [0.45, 1.15], [0.65, 1.45]])
DEFAULT_MAX_RATE = np.array([0.10, 0.10, 0.10, 0.10])


def rotation(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), as a product of elementary rotations."""
    roll, pitch, yaw = np.broadcast_arrays(
        np.asarray(roll, float), np.asarray(pitch, float), np.asarray(yaw, float)
    )
    shape = roll.shape
    one, zero = np.ones(shape), np.zeros(shape)

    def mat(rows):
        return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)

    c, s = np.cos(roll), np.sin(roll)
    rx = mat([[one, zero, zero], [zero, c, -s], [zero, s, c]])
    c, s = np.cos(pitch), np.sin(pitch)
    ry = mat([[c, zero, s], [zero, one, zero], [-s, zero, c]])
    c, s = np.cos(yaw), np.sin(yaw)
    rz = mat([[c, -s, zero], [s, c, zero], [zero, zero, one]])
    return rz @ ry @ rx


def centre_from_rotation(z, rot):
    """C = (z / n_z) n with n = R e_z."""
    n = rot[..., :, 2]
    return (np.asarray(z)[..., None] / n[..., 2:3]) * n


def legs_from_rotation(base, platform, z, rot):
    """(l_i, R b_i, C): leg vectors (..., 4, 3), platform offsets, centre."""
    c = centre_from_rotation(z, rot)
    rb = np.einsum("...jk,ik->...ij", rot, platform)
    legs = c[..., None, :] + rb - base
    return legs, rb, c


def inverse_kinematics(base, platform, poses):
    poses = np.asarray(poses, float)
    rot = rotation(poses[..., 1], poses[..., 2], poses[..., 3])
    legs, _, _ = legs_from_rotation(base, platform, poses[..., 0], rot)
    return np.linalg.norm(legs, axis=-1)


def lengths_from_rotation(base, platform, z, rot):
    legs, _, _ = legs_from_rotation(base, platform, z, rot)
    return np.linalg.norm(legs, axis=-1)


def skew(v):
    """[v]x such that skew(v) @ w = v x w."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack(
        [np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], -2
    )


def g_matrix(c, n, constraint):
    """G (..., 6, 4) with [V; w] = G [zdot, wx, wy, wz].

    exact: V = sdot n + w x C, sdot = (zdot - (w x C)_z) / n_z.
    paper: xdot = z wy - y wz, ydot = x wz - z wx, V_z = zdot.
    """
    batch = c.shape[:-1]
    g = np.zeros(batch + (6, 4))
    g[..., 3:, 1:] = np.eye(3)
    w_cross_c = -skew(c)  # (w x C) = -[C]x w
    if constraint == "exact":
        # V = n / n_z * (zdot - e_z . (w x C)) + w x C
        nn = n / n[..., 2:3]
        g[..., :3, 0] = nn
        g[..., :3, 1:] = w_cross_c - nn[..., :, None] * w_cross_c[..., 2:3, :]
    elif constraint == "paper":
        x, y, z = c[..., 0], c[..., 1], c[..., 2]
        g[..., 0, 2], g[..., 0, 3] = z, -y  # xdot = z wy - y wz
        g[..., 1, 1], g[..., 1, 3] = -z, x  # ydot = x wz - z wx
        g[..., 2, 0] = 1.0  # zdot
    else:
        raise ValueError(constraint)
    return g


def jacobians(base, platform, poses, constraint="exact"):
    """Every Jacobian, by the matrix definitions."""
    poses = np.asarray(poses, float)
    rot = rotation(poses[..., 1], poses[..., 2], poses[..., 3])
    legs, rb, c = legs_from_rotation(base, platform, poses[..., 0], rot)
    lengths = np.linalg.norm(legs, axis=-1)
    j_b = np.concatenate([legs, np.cross(rb, legs)], axis=-1)
    g = g_matrix(c, rot[..., :, 2], constraint)
    j_omega = j_b @ g
    j_a = lengths[..., :, None] * np.eye(4)
    inv = _inverse_or_nan(j_omega)
    rcond = 1.0 / (
        np.linalg.norm(j_omega, 1, axis=(-2, -1)) * np.linalg.norm(inv, 1, axis=(-2, -1))
    )
    rcond = np.where(np.isnan(rcond), 0.0, rcond)
    good = rcond >= SINGULAR_RCOND
    j_v = np.full(j_omega.shape, np.nan)
    j_v[good] = np.linalg.solve(j_omega[good], j_a[good])
    j_t = g[..., :3, :] @ j_v
    j_r = j_v[..., 1:4, :]
    return {
        "J_b": j_b,
        "G": g,
        "J_omega": j_omega,
        "J_v": j_v,
        "J_T": j_t,
        "J_R": j_r,
        "lengths": lengths,
        "rcond": rcond,
    }


def _inverse_or_nan(a):
    """Inverses of a batch of square matrices, NaN where one is singular."""
    a = np.asarray(a, float)
    flat = a.reshape((-1,) + a.shape[-2:])
    out = np.full(flat.shape, np.nan)
    for i, m in enumerate(flat):
        try:
            out[i] = np.linalg.inv(m)
        except np.linalg.LinAlgError:
            pass
    return out.reshape(a.shape)


def unit_ball_volume(k):
    """C_k by the double-factorial formulas (not via Gamma)."""
    if k % 2 == 0:
        return (2 * math.pi) ** (k // 2) / math.prod(range(2, k + 1, 2))
    return 2 * (2 * math.pi) ** ((k - 1) // 2) / math.prod(range(1, k + 1, 2))


def part_measures(j, max_rate):
    """Singular values, volume and isotropy of J' = J W for J (..., 3, 4)."""
    jw = j * max_rate
    ok = np.all(np.isfinite(jw), axis=(-2, -1))
    sv = np.full(jw.shape[:-2] + (3,), np.nan)
    sv[ok] = np.linalg.svd(jw[ok], compute_uv=False)
    volume = unit_ball_volume(3) * np.prod(sv, axis=-1)
    isotropy = sv[..., -1] / sv[..., 0]
    return sv, volume, isotropy


def manipulability(base, platform, stroke, max_rate, poses, constraint="exact"):
    jac = jacobians(base, platform, poses, constraint)
    singular = ~(jac["rcond"] >= SINGULAR_RCOND)
    out = {"lengths": jac["lengths"], "singular": singular}
    lengths = jac["lengths"]
    out["reachable"] = np.all((lengths >= stroke[:, 0]) & (lengths <= stroke[:, 1]), axis=-1)
    for part, key in (("trans", "J_T"), ("rot", "J_R")):
        sv, vol, iso = part_measures(jac[key], max_rate)
        sv[singular] = np.nan
        vol = np.where(singular, np.nan, vol)
        iso = np.where(singular, np.nan, iso)
        out[part] = {"singular_values": sv, "volume": vol, "isotropy": iso}
    return out


def normalise(values, include):
    """(v - min) / (max - min) over finite values where ``include``; 1 if max = min.

    NaN outside ``include`` (and where ``values`` is NaN).
    """
    values = np.asarray(values, float)
    use = include & np.isfinite(values)
    out = np.full(values.shape, np.nan)
    if not use.any():
        return out
    lo, hi = values[use].min(), values[use].max()
    if hi == lo:
        out[use] = 1.0
    else:
        out[use] = (values[use] - lo) / (hi - lo)
    return out


def grid_poses(z, roll, pitch, yaw):
    """All poses of the Cartesian product, shape (nz, nr, np, ny, 4)."""
    zz, rr, pp, yy = np.meshgrid(z, roll, pitch, yaw, indexing="ij")
    return np.stack([zz, rr, pp, yy], axis=-1)


def manipulability_grid(
    base,
    platform,
    stroke,
    max_rate,
    z,
    roll,
    pitch,
    yaw,
    constraint="exact",
    normalize_over="reachable",
):
    poses = grid_poses(z, roll, pitch, yaw)
    m = manipulability(base, platform, stroke, max_rate, poses, constraint)
    include = ~m["singular"]
    if normalize_over == "reachable":
        include = include & m["reachable"]
    for part in ("trans", "rot"):
        d = m[part]
        d["volume_norm"] = normalise(d["volume"], include)
        d["isotropy_norm"] = normalise(d["isotropy"], include)
        d["index"] = d["volume_norm"] * d["isotropy_norm"]
    return m
