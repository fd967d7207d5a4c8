"""What a careful user would write instead of casing: the four measures
(``trans``/``rot`` ``volume`` and ``isotropy``, exact constraint, l5 held
fixed) of a grid in one Numba kernel, parallel over poses (docs/model.md):
scratch arrays allocated once per row of the grid, a one-sided Jacobi SVD
written out in the textbook form (``rotation="classic"``: ζ = (β − α)/2γ,
t, c = 1/√(1 + t²)) or in casing's own Jacobi form (``rotation="casing"``:
rows presorted by norm, Rutishauser's rotation with two square roots and one
division, and the rotations that cannot move a norm by an ulp skipped, as in
numerics/linalg.rs).

Timed against ``casing.manipulability_grid`` by ``benches/compare.py``; Numba
is not a dependency of casing (the script skips this contender without it).
"""

from __future__ import annotations

import math

import numba
import numpy as np

C3 = 4.0 * math.pi / 3.0
SINGULAR_RCOND = 1e-12
EPS = float(np.finfo(np.float64).eps)
TOL2 = (4.0 * EPS) ** 2


@numba.njit(cache=True, fastmath=False)
def _measures(a, out, k):  # pragma: no cover - compiled
    """Volume and isotropy of the 3×4 matrix `a` (overwritten): one-sided
    Jacobi on its rows, as in casing's numerics/linalg.rs."""
    for _ in range(16):
        rotated = False
        for p, q in ((0, 1), (0, 2), (1, 2)):
            alpha = beta = gamma = 0.0
            for c in range(4):
                alpha += a[p, c] * a[p, c]
                beta += a[q, c] * a[q, c]
                gamma += a[p, c] * a[q, c]
            if not TOL2 * alpha * beta < gamma * gamma:
                continue
            rotated = True
            zeta = (beta - alpha) / (2.0 * gamma)
            t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
            cs = 1.0 / math.sqrt(1.0 + t * t)
            sn = cs * t
            for c in range(4):
                x, y = a[p, c], a[q, c]
                a[p, c] = cs * x - sn * y
                a[q, c] = sn * x + cs * y
        if not rotated:
            break
    s0 = math.sqrt(a[0, 0] ** 2 + a[0, 1] ** 2 + a[0, 2] ** 2 + a[0, 3] ** 2)
    s1 = math.sqrt(a[1, 0] ** 2 + a[1, 1] ** 2 + a[1, 2] ** 2 + a[1, 3] ** 2)
    s2 = math.sqrt(a[2, 0] ** 2 + a[2, 1] ** 2 + a[2, 2] ** 2 + a[2, 3] ** 2)
    out[k] = C3 * s0 * s1 * s2
    out[k + 1] = min(s0, s1, s2) / max(s0, s1, s2)


@numba.njit(cache=True, fastmath=False)
def _measures_casing(a, out, k):  # pragma: no cover - compiled
    """`_measures` with casing's Jacobi: rows sorted by decreasing norm,
    Rutishauser's rotation (r = √(d² + 4γ²), m = |d| + r, k = 1/√(2rm)) and
    the values-only skip of settled pairs (γ² < ε |β − α| min(α, β))."""
    n = np.empty(3)
    for p in range(3):
        n[p] = a[p, 0] ** 2 + a[p, 1] ** 2 + a[p, 2] ** 2 + a[p, 3] ** 2
    for p, q in ((0, 1), (1, 2), (0, 1)):
        if n[p] < n[q]:
            n[p], n[q] = n[q], n[p]
            for c in range(4):
                a[p, c], a[q, c] = a[q, c], a[p, c]
    for _ in range(16):
        rotated = False
        for p, q in ((0, 1), (0, 2), (1, 2)):
            alpha = beta = gamma = 0.0
            for c in range(4):
                alpha += a[p, c] * a[p, c]
                beta += a[q, c] * a[q, c]
                gamma += a[p, c] * a[q, c]
            d = beta - alpha
            if not TOL2 * alpha * beta < gamma * gamma:
                continue
            if gamma * gamma < EPS * abs(d) * min(alpha, beta):
                continue
            rotated = True
            two_gamma = gamma + gamma
            r = math.sqrt(d * d + two_gamma * two_gamma)
            m = abs(d) + r
            kk = 1.0 / math.sqrt((r + r) * m)
            cs = m * kk
            sn = (two_gamma if d >= 0.0 else -two_gamma) * kk
            for c in range(4):
                x, y = a[p, c], a[q, c]
                a[p, c] = cs * x - sn * y
                a[q, c] = sn * x + cs * y
        if not rotated:
            break
    s0 = math.sqrt(a[0, 0] ** 2 + a[0, 1] ** 2 + a[0, 2] ** 2 + a[0, 3] ** 2)
    s1 = math.sqrt(a[1, 0] ** 2 + a[1, 1] ** 2 + a[1, 2] ** 2 + a[1, 3] ** 2)
    s2 = math.sqrt(a[2, 0] ** 2 + a[2, 1] ** 2 + a[2, 2] ** 2 + a[2, 3] ** 2)
    out[k] = C3 * s0 * s1 * s2
    out[k + 1] = min(s0, s1, s2) / max(s0, s1, s2)


@numba.njit(parallel=True, cache=True)
def grid_measures(base, platform, max_rate, z, roll, pitch, yaw, careful=False):  # pragma: no cover
    """(n, 4) array: trans volume, trans isotropy, rot volume, rot isotropy;
    `careful`: casing's Jacobi form (`_measures_casing`)."""
    nz, nr, np_, ny = len(z), len(roll), len(pitch), len(yaw)
    out = np.empty((nz * nr * np_ * ny, 4))
    for row in numba.prange(nz * nr):
        iz, ir = row // nr, row % nr
        r = np.empty((3, 3))
        m = np.empty((3, 3))
        jw = np.empty((4, 4))
        length = np.empty(4)
        jt = np.empty((3, 4))
        jr = np.empty((3, 4))
        c = np.empty(3)
        d = np.empty(3)
        ell = np.empty(3)
        rb = np.empty(3)
        cr, sr = math.cos(roll[ir]), math.sin(roll[ir])
        for ip in range(np_):
            cp, sp = math.cos(pitch[ip]), math.sin(pitch[ip])
            for iy in range(ny):
                i = (row * np_ + ip) * ny + iy
                cy, sy = math.cos(yaw[iy]), math.sin(yaw[iy])
                # R = Rz(yaw) Ry(pitch) Rx(roll)
                r[0, 0], r[0, 1], r[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
                r[1, 0], r[1, 1], r[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
                r[2, 0], r[2, 1], r[2, 2] = -sp, cp * sr, cp * cr
                k = z[iz] / r[2, 2]
                for a in range(3):
                    c[a] = k * r[a, 2]
                    d[a] = r[a, 2] / r[2, 2]
                # M = -[C]x - d c'^T with c' = (Cy, -Cx, 0)
                m[0, 0], m[0, 1], m[0, 2] = 0.0, c[2], -c[1]
                m[1, 0], m[1, 1], m[1, 2] = -c[2], 0.0, c[0]
                m[2, 0], m[2, 1], m[2, 2] = c[1], -c[0], 0.0
                for a in range(3):
                    m[a, 0] -= d[a] * c[1]
                    m[a, 1] += d[a] * c[0]
                for leg in range(4):
                    for a in range(3):
                        rb[a] = (
                            r[a, 0] * platform[leg, 0]
                            + r[a, 1] * platform[leg, 1]
                            + r[a, 2] * platform[leg, 2]
                        )
                        ell[a] = c[a] + rb[a] - base[leg, a]
                    length[leg] = math.sqrt(ell[0] ** 2 + ell[1] ** 2 + ell[2] ** 2)
                    jw[leg, 0] = ell[0] * d[0] + ell[1] * d[1] + ell[2] * d[2]
                    mom = (
                        rb[1] * ell[2] - rb[2] * ell[1],
                        rb[2] * ell[0] - rb[0] * ell[2],
                        rb[0] * ell[1] - rb[1] * ell[0],
                    )
                    for q in range(3):
                        jw[leg, q + 1] = (
                            ell[0] * m[0, q] + ell[1] * m[1, q] + ell[2] * m[2, q] + mom[q]
                        )
                inv = np.linalg.inv(jw)
                n1 = 0.0
                ni = 0.0
                for q in range(4):
                    n1 = max(n1, abs(jw[0, q]) + abs(jw[1, q]) + abs(jw[2, q]) + abs(jw[3, q]))
                    ni = max(ni, abs(inv[0, q]) + abs(inv[1, q]) + abs(inv[2, q]) + abs(inv[3, q]))
                if not 1.0 / (n1 * ni) >= SINGULAR_RCOND:
                    out[i, :] = np.nan
                    continue
                for q in range(4):
                    w = length[q] * max_rate[q]
                    for a in range(3):
                        jr[a, q] = inv[a + 1, q] * w
                    v0 = inv[0, q] * w
                    for a in range(3):
                        jt[a, q] = d[a] * v0 + m[a, 0] * jr[0, q] + m[a, 1] * jr[1, q]
                        jt[a, q] += m[a, 2] * jr[2, q]
                if careful:
                    _measures_casing(jt, out[i], 0)
                    _measures_casing(jr, out[i], 2)
                else:
                    _measures(jt, out[i], 0)
                    _measures(jr, out[i], 2)
    return out
