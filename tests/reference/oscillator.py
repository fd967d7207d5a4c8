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


# ----------------------------------------------------------------- l5

# The default l5: A, u, stroke, w5. At mid-stroke E(l5) is DEFAULT_BASE[0].
DEFAULT_L5 = {
    "anchor": np.array([1.5, 0.0, 0.0]),
    "direction": np.array([0.0, 0.0, 1.0]),
    "stroke": np.array([0.15, 0.45]),
    "max_rate": 0.05,
}


def bases_at(base, anchor, direction, l5):
    """B_i (..., 4, 3) with B_1 = B_4 = E(l5) = A + l5 u."""
    l5 = np.asarray(l5, float)
    e = np.asarray(anchor) + l5[..., None] * np.asarray(direction)
    out = np.broadcast_to(np.asarray(base, float), l5.shape + (4, 3)).copy()
    out[..., 0, :] = e
    out[..., 3, :] = e
    return out


def inverse_kinematics_l5(base, platform, anchor, direction, poses, l5):
    poses = np.asarray(poses, float)
    bases = bases_at(base, anchor, direction, l5)
    rot = rotation(poses[..., 1], poses[..., 2], poses[..., 3])
    legs, _, _ = legs_from_rotation(bases, platform, poses[..., 0], rot)
    return np.linalg.norm(legs, axis=-1)


def jacobians_l5(base, platform, anchor, direction, poses, l5, constraint="exact"):
    """J_v5 = J_omega^-1 [J_a | a5], a5 = (l_1.u, 0, 0, l_4.u), and J_T5, J_R5."""
    poses = np.asarray(poses, float)
    bases = bases_at(base, anchor, direction, l5)
    rot = rotation(poses[..., 1], poses[..., 2], poses[..., 3])
    legs, rb, c = legs_from_rotation(bases, platform, poses[..., 0], rot)
    lengths = np.linalg.norm(legs, axis=-1)
    j_b = np.concatenate([legs, np.cross(rb, legs)], axis=-1)
    g = g_matrix(c, rot[..., :, 2], constraint)
    j_omega = j_b @ g
    a5 = np.zeros(lengths.shape)
    a5[..., 0] = legs[..., 0, :] @ direction
    a5[..., 3] = legs[..., 3, :] @ direction
    rhs = np.concatenate([lengths[..., :, None] * np.eye(4), a5[..., :, None]], axis=-1)
    with np.errstate(invalid="ignore"):  # NaN where J_omega is singular
        j_v5 = _inverse_or_nan(j_omega) @ rhs
    return {
        "J_v5": j_v5,
        "J_T5": g[..., :3, :] @ j_v5,
        "J_R5": j_v5[..., 1:4, :],
        "lengths": lengths,
        "J_omega": j_omega,
    }


def margin(stroke, l5_stroke, lengths, l5):
    """The smallest stroke margin of l1..l4 and l5 (m)."""
    lengths = np.asarray(lengths, float)
    l5 = np.asarray(l5, float)
    m = np.minimum(lengths - stroke[:, 0], stroke[:, 1] - lengths).min(axis=-1)
    return np.minimum(m, np.minimum(l5 - l5_stroke[0], l5_stroke[1] - l5))


# ------------------------------------------------------- forward kinematics


def _rotation_derivatives(roll, pitch, yaw):
    """dR/droll, dR/dpitch, dR/dyaw as products with derivatives of the
    elementary rotations: Rz Ry Rx' , Rz Ry' Rx, Rz' Ry Rx."""
    shape = np.shape(roll)
    one, zero = np.ones(shape), np.zeros(shape)

    def mat(rows):
        return np.stack([np.stack(r, axis=-1) for r in rows], axis=-2)

    c, s = np.cos(roll), np.sin(roll)
    rx = mat([[one, zero, zero], [zero, c, -s], [zero, s, c]])
    drx = mat([[zero, zero, zero], [zero, -s, -c], [zero, c, -s]])
    c, s = np.cos(pitch), np.sin(pitch)
    ry = mat([[c, zero, s], [zero, one, zero], [-s, zero, c]])
    dry = mat([[-s, zero, c], [zero, zero, zero], [-c, zero, -s]])
    c, s = np.cos(yaw), np.sin(yaw)
    rz = mat([[c, -s, zero], [s, c, zero], [zero, zero, one]])
    drz = mat([[-s, -c, zero], [c, -s, zero], [zero, zero, zero]])
    return rz @ ry @ rx, (rz @ ry @ drx, rz @ dry @ rx, drz @ ry @ rx)


def lengths_and_derivative(bases, platform, poses):
    """L (..., 4) and dL/d(z, roll, pitch, yaw) (..., 4, 4), by the chain
    rule on C = z n / n_z and l_i = C + R b_i - B_i."""
    z = poses[..., 0]
    rot, drs = _rotation_derivatives(poses[..., 1], poses[..., 2], poses[..., 3])
    n = rot[..., :, 2]
    nz = n[..., 2]
    c = (z / nz)[..., None] * n
    legs = c[..., None, :] + np.einsum("...jk,ik->...ij", rot, platform) - bases
    lengths = np.linalg.norm(legs, axis=-1)
    cols = [n / nz[..., None]]  # dC/dz; R does not depend on z
    dls = [np.broadcast_to(cols[0][..., None, :], legs.shape)]
    for dr in drs:
        dn = dr[..., :, 2]
        # d(n / n_z) = dn / n_z - n dn_z / n_z^2
        dc = z[..., None] * (dn / nz[..., None] - n * (dn[..., 2] / nz**2)[..., None])
        dls.append(dc[..., None, :] + np.einsum("...jk,ik->...ij", dr, platform))
    deriv = np.stack([np.sum(legs * dl, axis=-1) / lengths for dl in dls], axis=-1)
    return lengths, deriv


def forward_kinematics(bases, platform, lengths, initial, tol=1e-12, max_iter=50, halvings=40):
    """Damped Newton, vectorised over poses: the step is halved until the
    largest residual decreases; after the residual first meets ``tol``, one
    more full step is kept if the residual does not grow. Returns (poses,
    converged, iterations, residual); poses NaN where not converged."""
    lengths = np.asarray(lengths, float)
    p = np.array(np.broadcast_to(initial, lengths.shape), float)
    bases = np.broadcast_to(bases, lengths.shape[:-1] + (4, 3))

    def evaluate(q, rows):
        length, d = lengths_and_derivative(bases[rows], platform, q)
        r = length - lengths[rows]
        norm = np.max(np.abs(r), axis=-1)
        bad = ~np.isfinite(norm) | ~(np.cos(q[..., 1]) * np.cos(q[..., 2]) > 0)
        return r, np.where(bad, np.inf, norm), d

    everything = np.arange(len(p))
    r, norm, d = evaluate(p, everything)
    converged = norm <= tol
    done = np.zeros(len(p), bool)
    iterations = np.zeros(len(p), np.int64)
    for _ in range(max_iter):
        rows = np.flatnonzero(~done)
        if rows.size == 0:
            break
        polishing = converged[rows]
        step = -np.linalg.solve(d[rows], r[rows][..., None])[..., 0]
        accepted = np.zeros(rows.size, bool)
        alpha = 1.0
        for halving in range(halvings):
            todo = ~accepted & (~polishing | (halving == 0))
            if not todo.any():
                break
            sub = rows[todo]
            trial = p[sub] + alpha * step[todo]
            tr, tn, td = evaluate(trial, sub)
            ok = np.where(polishing[todo], tn <= norm[sub], tn < norm[sub])
            take = sub[ok]
            p[take], r[take], norm[take], d[take] = trial[ok], tr[ok], tn[ok], td[ok]
            accepted[np.flatnonzero(todo)[ok]] = True
            alpha *= 0.5
        iterations[rows] += accepted
        done[rows] |= polishing | ~accepted
        converged |= norm <= tol
    ok = norm <= tol
    poses = np.where(ok[:, None], p, np.nan)
    return poses, ok, iterations, norm
