"""casing's grid of a Stewart–Gough hexapod (and a 3-RPS) against what a
careful user would write instead: the same pipeline in one Numba kernel,
parallel over rows of the grid, scratch arrays allocated once per row.

Per pose, as casing's general kernel (docs/model.md, "One model for
linear-actuator machines"): the platform's ``R = Rz(yaw) Ry(pitch)
Rx(roll)`` and ``p``, the inverse kinematics ``l_i = p + R b_i − B_i``,
``L_i = |l_i|``, ``J_b`` (rows ``[l_iᵀ, (R b_i × l_i)ᵀ]``), ``J_ω = J_b G``,
its inverse by Gauss–Jordan with partial pivoting and ``rcond`` in the
1-norm (NaN measures below 1e-12), ``J_v = J_ω⁻¹ diag(L)``, ``T = G J_v``,
``J'_T = T[0:3] W`` and ``J'_R = T[3:6] W``, their singular values by
one-sided Jacobi on the three rows (as benches/numba_grid.py), the volumes
``(4π/3) σ1 σ2 σ3`` and isotropies ``σ3/σ1``, and ``reachable`` (every
length within its stroke). For the hexapod ``G = I``, which the kernel
uses (``J_ω = J_b``, ``T = J_v``): the careful user's shortcut. The 3-RPS
solves its parasitic ``x, y, yaw`` per pose by twelve Newton steps from
zero and builds ``G`` by the implicit function theorem, as casing does.

The script first checks that Numba's numbers agree with casing's
(``casing.manipulability_grid``: lengths, singular values, volumes,
isotropies, reachable) to ~1e-12, then times both on the same grid, the
same number of threads, interleaved run by run; best and median. The
machines and grids are ``workloads.py``'s, those of ``mechanism_grid.py``.

    nice python benches/numba_hexapod.py --poses 250000 --repeats 7 --threads 2

Numba is not a dependency of casing.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numba
import numpy as np
import workloads

import casing

C3 = 4.0 * math.pi / 3.0
SINGULAR_RCOND = 1e-12
TOL2 = (4.0 * np.finfo(np.float64).eps) ** 2


@numba.njit(cache=True)
def _svd_rows(a, out, k):  # pragma: no cover - compiled
    """Singular values of the 3×C matrix ``a`` (overwritten) by one-sided
    Jacobi on its rows, into ``out[k:k+3]`` (descending), the volume into
    ``out[k+3]`` and the isotropy into ``out[k+4]``."""
    cols = a.shape[1]
    for _ in range(16):
        rotated = False
        for p, q in ((0, 1), (0, 2), (1, 2)):
            alpha = beta = gamma = 0.0
            for c in range(cols):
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
            for c in range(cols):
                x, y = a[p, c], a[q, c]
                a[p, c] = cs * x - sn * y
                a[q, c] = sn * x + cs * y
        if not rotated:
            break
    s = np.empty(3)
    for r in range(3):
        acc = 0.0
        for c in range(cols):
            acc += a[r, c] * a[r, c]
        s[r] = math.sqrt(acc)
    # descending
    if s[0] < s[1]:
        s[0], s[1] = s[1], s[0]
    if s[1] < s[2]:
        s[1], s[2] = s[2], s[1]
    if s[0] < s[1]:
        s[0], s[1] = s[1], s[0]
    out[k], out[k + 1], out[k + 2] = s[0], s[1], s[2]
    out[k + 3] = C3 * s[0] * s[1] * s[2]
    out[k + 4] = s[2] / s[0]


@numba.njit(cache=True)
def _invert(a, inv):  # pragma: no cover - compiled
    """``inv = a⁻¹`` by Gauss–Jordan with partial pivoting (``a`` is
    overwritten); False where a pivot is exactly zero."""
    n = a.shape[0]
    for i in range(n):
        for j in range(n):
            inv[i, j] = 1.0 if i == j else 0.0
    for col in range(n):
        piv = col
        big = abs(a[col, col])
        for r in range(col + 1, n):
            if abs(a[r, col]) > big:
                big = abs(a[r, col])
                piv = r
        if big == 0.0:
            return False
        if piv != col:
            for j in range(n):
                a[col, j], a[piv, j] = a[piv, j], a[col, j]
                inv[col, j], inv[piv, j] = inv[piv, j], inv[col, j]
        d = 1.0 / a[col, col]
        for j in range(n):
            a[col, j] *= d
            inv[col, j] *= d
        for r in range(n):
            if r != col:
                f = a[r, col]
                if f != 0.0:
                    for j in range(n):
                        a[r, j] -= f * a[col, j]
                        inv[r, j] -= f * inv[col, j]
    return True


@numba.njit(cache=True)
def _norm1(a):  # pragma: no cover - compiled
    n = a.shape[0]
    best = 0.0
    for j in range(a.shape[1]):
        s = 0.0
        for i in range(n):
            s += abs(a[i, j])
        best = max(best, s)
    return best


@numba.njit(cache=True)
def _rotation(roll, pitch, yaw, r):  # pragma: no cover - compiled
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    r[0, 0], r[0, 1], r[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    r[1, 0], r[1, 1], r[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    r[2, 0], r[2, 1], r[2, 2] = -sp, cp * sr, cp * cr


#: Per pose: lengths (N), then per part σ1 σ2 σ3, volume, isotropy, then
#: reachable (0/1).
def width(n):
    return n + 10 + 1


@numba.njit(parallel=True, cache=True)
def hexapod_grid(base, platform, stroke, max_rate, x, y, z, roll, pitch, yaw):  # pragma: no cover
    """The grid's measures, ``(poses, 17)`` in C order of the axes."""
    nx, ny, nz, nr, np_, nw = len(x), len(y), len(z), len(roll), len(pitch), len(yaw)
    rows = nx * ny * nz * nr
    out = np.empty((rows * np_ * nw, 17))
    for row in numba.prange(rows):
        ir = row % nr
        iz = (row // nr) % nz
        iy = (row // (nr * nz)) % ny
        ix = row // (nr * nz * ny)
        r = np.empty((3, 3))
        jb = np.empty((6, 6))
        inv = np.empty((6, 6))
        length = np.empty(6)
        jt = np.empty((3, 6))
        jr = np.empty((3, 6))
        for ip in range(np_):
            for iw in range(nw):
                i = (row * np_ + ip) * nw + iw
                o = out[i]
                _rotation(roll[ir], pitch[ip], yaw[iw], r)
                px, py, pz = x[ix], y[iy], z[iz]
                reach = True
                for leg in range(6):
                    b0, b1, b2 = platform[leg, 0], platform[leg, 1], platform[leg, 2]
                    rb0 = r[0, 0] * b0 + r[0, 1] * b1 + r[0, 2] * b2
                    rb1 = r[1, 0] * b0 + r[1, 1] * b1 + r[1, 2] * b2
                    rb2 = r[2, 0] * b0 + r[2, 1] * b1 + r[2, 2] * b2
                    l0 = px + rb0 - base[leg, 0]
                    l1 = py + rb1 - base[leg, 1]
                    l2 = pz + rb2 - base[leg, 2]
                    ll = math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)
                    length[leg] = ll
                    o[leg] = ll
                    reach = reach and stroke[leg, 0] <= ll <= stroke[leg, 1]
                    # J_omega = J_b (G = I)
                    jb[leg, 0], jb[leg, 1], jb[leg, 2] = l0, l1, l2
                    jb[leg, 3] = rb1 * l2 - rb2 * l1
                    jb[leg, 4] = rb2 * l0 - rb0 * l2
                    jb[leg, 5] = rb0 * l1 - rb1 * l0
                n1 = _norm1(jb)
                ok = _invert(jb, inv)
                o[16] = 1.0 if reach else 0.0
                if not ok or not 1.0 / (n1 * _norm1(inv)) >= SINGULAR_RCOND:
                    o[6:16] = np.nan
                    continue
                # J_v = J_omega^-1 diag(L); T = J_v; weighted by the rates
                for c in range(6):
                    w = length[c] * max_rate[c]
                    for a in range(3):
                        jt[a, c] = inv[a, c] * w
                        jr[a, c] = inv[a + 3, c] * w
                _svd_rows(jt, o, 6)
                _svd_rows(jr, o, 11)
    return out


@numba.njit(cache=True)
def _rps3_place(base, platform, axes, offset, tol, z, roll, pitch, r, g, rb):  # pragma: no cover
    """The 3-RPS's parasitic (x, y, yaw) by twelve Newton steps from zero,
    ``R`` and ``G`` (6×3) for it; returns (x, y, solved)."""
    u0 = u1 = u2 = 0.0
    f = np.empty(3)
    am = np.empty((3, 3))
    ainv = np.empty((3, 3))
    work = np.empty((3, 3))
    for _ in range(12):
        _rotation(roll, pitch, u2, r)
        for i in range(3):
            for k in range(3):
                rb[i, k] = (
                    r[k, 0] * platform[i, 0] + r[k, 1] * platform[i, 1] + r[k, 2] * platform[i, 2]
                )
            q0, q1, q2 = u0 + rb[i, 0], u1 + rb[i, 1], z + rb[i, 2]
            f[i] = q0 * axes[i, 0] + q1 * axes[i, 1] + q2 * axes[i, 2] - offset[i]
            am[i, 0], am[i, 1] = axes[i, 0], axes[i, 1]
            am[i, 2] = axes[i, 1] * rb[i, 0] - axes[i, 0] * rb[i, 1]
        for i in range(3):
            for k in range(3):
                work[i, k] = am[i, k]
        if not _invert(work, ainv):
            return u0, u1, False
        d0 = ainv[0, 0] * f[0] + ainv[0, 1] * f[1] + ainv[0, 2] * f[2]
        d1 = ainv[1, 0] * f[0] + ainv[1, 1] * f[1] + ainv[1, 2] * f[2]
        d2 = ainv[2, 0] * f[0] + ainv[2, 1] * f[1] + ainv[2, 2] * f[2]
        u0, u1, u2 = u0 - d0, u1 - d1, u2 - d2
    # residual, A and B = ∂f/∂(z, roll, pitch) at the solution
    _rotation(roll, pitch, u2, r)
    sp, cp = math.sin(pitch), math.cos(pitch)
    sy, cy = math.sin(u2), math.cos(u2)
    e_roll = (cy * cp, sy * cp, -sp)
    e_pitch = (-sy, cy, 0.0)
    worst = 0.0
    bm = np.empty((3, 3))
    for i in range(3):
        for k in range(3):
            rb[i, k] = (
                r[k, 0] * platform[i, 0] + r[k, 1] * platform[i, 1] + r[k, 2] * platform[i, 2]
            )
        ax0, ax1, ax2 = axes[i, 0], axes[i, 1], axes[i, 2]
        q0, q1, q2 = u0 + rb[i, 0], u1 + rb[i, 1], z + rb[i, 2]
        worst = max(worst, abs(q0 * ax0 + q1 * ax1 + q2 * ax2 - offset[i]))
        am[i, 0], am[i, 1] = ax0, ax1
        am[i, 2] = ax1 * rb[i, 0] - ax0 * rb[i, 1]
        # d(R b)/d angle = E_angle × R b
        bm[i, 0] = ax2
        c0 = e_roll[1] * rb[i, 2] - e_roll[2] * rb[i, 1]
        c1 = e_roll[2] * rb[i, 0] - e_roll[0] * rb[i, 2]
        c2 = e_roll[0] * rb[i, 1] - e_roll[1] * rb[i, 0]
        bm[i, 1] = c0 * ax0 + c1 * ax1 + c2 * ax2
        c0 = e_pitch[1] * rb[i, 2] - e_pitch[2] * rb[i, 1]
        c1 = e_pitch[2] * rb[i, 0] - e_pitch[0] * rb[i, 2]
        c2 = e_pitch[0] * rb[i, 1] - e_pitch[1] * rb[i, 0]
        bm[i, 2] = c0 * ax0 + c1 * ax1 + c2 * ax2
    if not (worst <= tol and abs(u2) <= math.pi / 2):
        return u0, u1, False
    for i in range(3):
        for k in range(3):
            work[i, k] = am[i, k]
    if not _invert(work, ainv):
        return u0, u1, False
    # D = -A^-1 B; columns of G: v = (D_x, D_y, δ_k0), ω = δ_k1 E_roll + δ_k2 E_pitch + D_yaw e_z
    for k in range(3):
        dx = -(ainv[0, 0] * bm[0, k] + ainv[0, 1] * bm[1, k] + ainv[0, 2] * bm[2, k])
        dy = -(ainv[1, 0] * bm[0, k] + ainv[1, 1] * bm[1, k] + ainv[1, 2] * bm[2, k])
        dw = -(ainv[2, 0] * bm[0, k] + ainv[2, 1] * bm[1, k] + ainv[2, 2] * bm[2, k])
        g[0, k], g[1, k], g[2, k] = dx, dy, 1.0 if k == 0 else 0.0
        wr = 1.0 if k == 1 else 0.0
        wp = 1.0 if k == 2 else 0.0
        g[3, k] = wr * e_roll[0] + wp * e_pitch[0]
        g[4, k] = wr * e_roll[1] + wp * e_pitch[1]
        g[5, k] = wr * e_roll[2] + wp * e_pitch[2] + dw
    return u0, u1, True


@numba.njit(parallel=True, cache=True)
def rps3_grid(base, platform, axes, stroke, max_rate, tol, z, roll, pitch):  # pragma: no cover
    """The 3-RPS grid's measures, ``(poses, 14)`` in C order of the axes."""
    nz, nr, np_ = len(z), len(roll), len(pitch)
    offset = np.empty(3)
    for i in range(3):
        offset[i] = base[i, 0] * axes[i, 0] + base[i, 1] * axes[i, 1] + base[i, 2] * axes[i, 2]
    out = np.empty((nz * nr * np_, 14))
    for row in numba.prange(nz * nr):
        iz, ir = row // nr, row % nr
        r = np.empty((3, 3))
        g = np.empty((6, 3))
        rb = np.empty((3, 3))
        jb = np.empty((3, 6))
        jw = np.empty((3, 3))
        inv = np.empty((3, 3))
        jv = np.empty((3, 3))
        length = np.empty(3)
        jt = np.empty((3, 3))
        jr = np.empty((3, 3))
        for ip in range(np_):
            i = row * np_ + ip
            o = out[i]
            px, py, solved = _rps3_place(
                base, platform, axes, offset, tol, z[iz], roll[ir], pitch[ip], r, g, rb
            )
            if not solved:
                o[:] = np.nan
                o[13] = 0.0
                continue
            reach = True
            for leg in range(3):
                l0 = px + rb[leg, 0] - base[leg, 0]
                l1 = py + rb[leg, 1] - base[leg, 1]
                l2 = z[iz] + rb[leg, 2] - base[leg, 2]
                ll = math.sqrt(l0 * l0 + l1 * l1 + l2 * l2)
                length[leg] = ll
                o[leg] = ll
                reach = reach and stroke[leg, 0] <= ll <= stroke[leg, 1]
                jb[leg, 0], jb[leg, 1], jb[leg, 2] = l0, l1, l2
                jb[leg, 3] = rb[leg, 1] * l2 - rb[leg, 2] * l1
                jb[leg, 4] = rb[leg, 2] * l0 - rb[leg, 0] * l2
                jb[leg, 5] = rb[leg, 0] * l1 - rb[leg, 1] * l0
            o[13] = 1.0 if reach else 0.0
            # J_omega = J_b G
            for a in range(3):
                for c in range(3):
                    s = 0.0
                    for k in range(6):
                        s += jb[a, k] * g[k, c]
                    jw[a, c] = s
            n1 = _norm1(jw)
            if not _invert(jw, inv) or not 1.0 / (n1 * _norm1(inv)) >= SINGULAR_RCOND:
                o[3:13] = np.nan
                continue
            for a in range(3):
                for c in range(3):
                    jv[a, c] = inv[a, c] * length[c]
            # T = G J_v, weighted
            for a in range(3):
                for c in range(3):
                    st = 0.0
                    sr_ = 0.0
                    for k in range(3):
                        st += g[a, k] * jv[k, c]
                        sr_ += g[a + 3, k] * jv[k, c]
                    jt[a, c] = st * max_rate[c]
                    jr[a, c] = sr_ * max_rate[c]
            _svd_rows(jt, o, 3)
            _svd_rows(jr, o, 8)
    return out


def _casing_fields(g: casing.mechanism.MechanismGrid, n: int) -> np.ndarray:
    """casing's grid in the Numba kernel's layout."""
    cols = [g.lengths.reshape(-1, n)]
    for part in (g.trans, g.rot):
        cols += [
            part.singular_values.reshape(-1, 3),
            part.volume.reshape(-1, 1),
            part.isotropy.reshape(-1, 1),
        ]
    cols.append(g.reachable.reshape(-1, 1).astype(np.float64))
    return np.concatenate(cols, axis=1)


def agree(name: str, ours: np.ndarray, theirs: np.ndarray, scale: np.ndarray) -> None:
    """Prints and checks the largest ``|Δ| / scale`` per pose (NaN where both
    are NaN; ``scale`` NaN or 0 leaves a pose out)."""
    same_nan = np.isnan(ours) == np.isnan(theirs)
    assert same_nan.all(), f"{name}: NaN in different places ({(~same_nan).sum()} values)"
    d = np.abs(ours - theirs).reshape(len(scale), -1).max(axis=1)
    ok = np.isfinite(d) & (scale > 0)
    worst = float(np.max(d[ok] / scale[ok])) if ok.any() else 0.0
    left = int((~ok & ~np.isnan(theirs).reshape(len(scale), -1).all(axis=1)).sum())
    extra = f" ({left} poses left out)" if left else ""
    print(f"  {name}: max |Δ| / scale = {worst:.2e}{extra}")
    assert worst < 1e-12, name


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--poses", type=int, default=250_000)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    numba.set_num_threads(args.threads)
    n6 = max(2, round(args.poses ** (1 / 6)))
    n3 = max(2, round(args.poses ** (1 / 3)))
    hexapod, hex_axes = workloads.hexapod(), workloads.hexapod_axes(n6)
    tripod, tri_axes = workloads.tripod(), workloads.tripod_axes(n3)
    size = float(max(1.0, np.abs(tripod.base).max(), np.abs(tripod.platform).max()))
    tol = casing._casing.RPS3_TOLERANCE * size
    assert tripod.axes is not None
    tri_axes_unit = tripod.axes / np.linalg.norm(tripod.axes, axis=1, keepdims=True)

    def run_numba_hex() -> np.ndarray:
        a = [hex_axes[c] for c in hexapod.coordinates]
        return hexapod_grid(hexapod.base, hexapod.platform, hexapod.stroke, hexapod.max_rate, *a)

    def run_numba_tri() -> np.ndarray:
        a = [tri_axes[c] for c in tripod.coordinates]
        return rps3_grid(
            tripod.base, tripod.platform, tri_axes_unit, tripod.stroke, tripod.max_rate, tol, *a
        )

    def run_casing(machine: casing.Mechanism, axes: dict[str, np.ndarray]) -> object:
        return casing.manipulability_grid(machine, threads=args.threads, **axes)

    contenders = {
        "hexapod": (
            lambda: run_casing(hexapod, hex_axes),
            run_numba_hex,
            hexapod.legs,
            int(np.prod([len(v) for v in hex_axes.values()])),
        ),
        "3-RPS": (
            lambda: run_casing(tripod, tri_axes),
            run_numba_tri,
            tripod.legs,
            int(np.prod([len(v) for v in tri_axes.values()])),
        ),
    }
    print(
        f"casing {casing.__version__}, ISA {casing.ISA}, numba {numba.__version__}, "
        f"{args.threads} threads"
    )
    for name, (ours, theirs, n, poses) in contenders.items():
        print(f"{name}: {poses} poses; agreement of Numba with casing")
        got, want = theirs(), _casing_fields(ours(), n)  # type: ignore[arg-type]
        # Lengths relative to themselves; singular values relative to σ1 of
        # their matrix (what a backward-stable SVD guarantees); volumes and
        # isotropies relative to themselves where σ3 > 1e-3 σ1 (a flat
        # ellipsoid's σ3, such as the 3-RPS's rotations', is rounding noise
        # in both: the poses left out are counted).
        agree("lengths", got[:, :n], want[:, :n], np.abs(want[:, :n]).max(axis=1))
        for k, part in enumerate(("trans", "rot")):
            b = n + 5 * k
            sv = want[:, b : b + 3]
            agree(f"{part}.singular_values", got[:, b : b + 3], sv, sv[:, 0])
            round_ = np.where(sv[:, 2] > 1e-3 * sv[:, 0], 1.0, np.nan)
            for j, label in ((3, "volume"), (4, "isotropy")):
                w = want[:, b + j]
                agree(f"{part}.{label}", got[:, b + j], w, np.abs(w) * round_)
        assert (got[:, -1] == want[:, -1]).all(), "reachable"
        print(f"  reachable: equal ({int(want[:, -1].sum())} of {poses})")
    for name, (ours, theirs, _, poses) in contenders.items():
        times: dict[str, list[float]] = {"casing": [], "numba": []}
        for _ in range(args.repeats):
            for label, fn in (("casing", ours), ("numba", theirs)):
                t0 = time.perf_counter()
                fn()
                times[label].append(time.perf_counter() - t0)
        ratios = [b / a for a, b in zip(times["casing"], times["numba"], strict=True)]
        print(f"{name}, {poses} poses, {args.repeats} interleaved rounds (poses per second):")
        for label, t in times.items():
            best, median = poses / min(t), poses / statistics.median(t)
            print(f"  {label:7s} best {best:12.4g}  median {median:12.4g}")
        best_ratio = min(times["numba"]) / min(times["casing"])
        print(
            f"  numba time / casing time: best-to-best {best_ratio:.2f}, "
            f"median of per-round ratios {statistics.median(ratios):.2f}"
        )


if __name__ == "__main__":
    main()
