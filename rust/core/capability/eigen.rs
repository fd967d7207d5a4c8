//! The largest eigenvalue of small symmetric blocks (a part's compliance
//! `C_SS`), one kernel for the lanes of the grid's pass and for a single
//! pose (`P = f64`), so both give the same bits.
//!
//! Order 1 is the entry itself; order 2 the closed form `(a + d)/2 +
//! √(((a − d)/2)² + b²)` (a sum of two non-negative terms for the
//! positive semi-definite blocks of a compliance: no cancellation);
//! order 3 and up cyclic Jacobi to convergence, several blocks sharing the
//! sweeps ([`largest_eigenvalues`]) so that their chains of square roots
//! and divisions overlap. Each rotation takes two square roots and one
//! division: `d = s_qq − s_pp`, `h = 2 s_pq`, `r = √(d² + h²)`, `u = |d| +
//! r`, `n = √(u² + h²)`, `c = u / n`, `s = sign(d) h / n` (`tan θ = h /
//! (sign(d) u)`, the smaller rotation angle). Blocks whose largest entry
//! lies outside `[2⁻²⁰⁰, 2²⁰⁰)` are first scaled by a power of two
//! (exact), so that no square overflows or underflows to a wrong answer.
//!
//! Accuracy (tested against the previous Jacobi eigen solve, three
//! divisions per rotation): within `20 ε λ_max` over random, clustered,
//! rank-deficient and scaled blocks.

use super::MAX_DIM;
use crate::core::numerics::linalg::pow2_scale;
use crate::core::numerics::real::{Mask, Real};

/// Largest squared entry's bounds of a block decomposed as given (see the
/// module docs).
const SAFE_MIN: f64 = pow2(-200);
const SAFE_MAX: f64 = pow2(200);

/// `2^k` for `-1022 <= k <= 1023`.
const fn pow2(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// Upper bound on the Jacobi sweeps (order 3 converges in 3–5).
const MAX_SWEEPS: usize = 64;

/// `x == 0` lane by lane (both zeros).
#[inline(always)]
fn is_zero<P: Real>(x: P) -> P::Mask {
    let zero = P::splat(0.0);
    x.le(zero) & zero.le(x)
}

/// `x` is NaN, lane by lane.
#[inline(always)]
fn is_nan<P: Real>(x: P) -> P::Mask {
    !x.le(x)
}

/// The largest eigenvalue of each of the `N` symmetric blocks `s` (their
/// leading `k × k`, `k <= K`), NaN where a block holds a NaN. A lane's
/// result depends on its own block alone (not on the other blocks or
/// lanes), so the blocks of one pose may be solved together or apart.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // p, q, r name the blocks' rows and columns
pub fn largest_eigenvalues<P: Real, const K: usize, const N: usize>(
    mut s: [[[P; K]; K]; N],
    k: usize,
) -> [P; N] {
    let k = k.min(K);
    let zero = P::splat(0.0);
    let one = P::splat(1.0);
    let mut nan = [<P::Mask as Mask>::splat(false); N];
    let mut factor = [one; N];
    for ((b, bad), f) in s.iter_mut().zip(nan.iter_mut()).zip(factor.iter_mut()) {
        let mut m = zero;
        for r in 0..k {
            for c in 0..k {
                *bad = *bad | is_nan(b[r][c]);
                m = m.max(b[r][c].abs());
            }
        }
        if k == 1 {
            continue;
        }
        let safe = P::splat(SAFE_MIN).le(m) & m.lt(P::splat(SAFE_MAX));
        if (!safe).any() {
            // Rare: scale the lanes outside by a power of two (exact).
            let scale = !safe & zero.lt(m) & m.is_finite();
            let (up, down) = pow2_scale(m);
            let up = P::select(scale, up, one);
            *f = P::select(scale, down, one);
            for row in b.iter_mut().take(k) {
                for x in row.iter_mut().take(k) {
                    *x = *x * up;
                }
            }
        }
    }
    let mut out = [zero; N];
    match k {
        0 => {}
        1 => {
            for (o, b) in out.iter_mut().zip(&s) {
                *o = b[0][0];
            }
        }
        2 => {
            let half = P::splat(0.5);
            for (o, b) in out.iter_mut().zip(&s) {
                let (a, d, c) = (b[0][0], b[1][1], b[0][1]);
                let mean = (a + d) * half;
                let diff = (a - d) * half;
                *o = mean + (diff * diff + c * c).sqrt();
            }
        }
        _ => {
            jacobi(&mut s, k);
            for (o, b) in out.iter_mut().zip(&s) {
                let mut best = P::splat(f64::NEG_INFINITY);
                for (i, row) in b.iter().enumerate().take(k) {
                    best = best.max(row[i]);
                }
                *o = best;
            }
        }
    }
    let mut result = [zero; N];
    for (((r, o), f), bad) in result.iter_mut().zip(out).zip(factor).zip(nan) {
        *r = P::select(bad, P::splat(f64::NAN), o * f);
    }
    result
}

/// Cyclic Jacobi on the leading `k × k` of every block, each lane until its
/// own convergence (`Σ_{p<q} s_pq² <= ε² Σ s_pp²`), a converged lane frozen.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // p, q, r name the blocks' rows and columns
fn jacobi<P: Real, const K: usize, const N: usize>(s: &mut [[[P; K]; K]; N], k: usize) {
    let zero = P::splat(0.0);
    let one = P::splat(1.0);
    let tol = P::splat(f64::EPSILON);
    let mut active = [<P::Mask as Mask>::splat(true); N];
    for (on, b) in active.iter_mut().zip(s.iter()) {
        for row in b.iter().take(k) {
            for &x in row.iter().take(k) {
                *on = *on & !is_nan(x);
            }
        }
    }
    for _sweep in 0..MAX_SWEEPS {
        let mut any = false;
        for (b, on) in s.iter().zip(active.iter_mut()) {
            let mut off = zero;
            let mut diag = zero;
            for p in 0..k {
                diag = diag + b[p][p] * b[p][p];
                for q in p + 1..k {
                    off = off + b[p][q] * b[p][q];
                }
            }
            let done = off.le(diag * tol * tol) | is_zero(off);
            *on = *on & !done;
            any |= on.any();
        }
        if !any {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                for (b, &on) in s.iter_mut().zip(&active) {
                    let apq = b[p][q];
                    let h = apq + apq;
                    let d = b[q][q] - b[p][p];
                    let hh = h * h;
                    // a pair too small to square is negligible (module docs)
                    let turn = on & zero.lt(hh);
                    if !turn.any() {
                        continue;
                    }
                    let r = (d * d + hh).sqrt();
                    let u = d.abs() + r;
                    let inv = one / (u * u + hh).sqrt();
                    let c = u * inv;
                    let sn = P::select(d.lt(zero), -h, h) * inv;
                    for row in b.iter_mut().take(k) {
                        let (srp, srq) = (row[p], row[q]);
                        row[p] = P::select(turn, c * srp - sn * srq, srp);
                        row[q] = P::select(turn, sn * srp + c * srq, srq);
                    }
                    for r in 0..k {
                        let (spr, sqr) = (b[p][r], b[q][r]);
                        b[p][r] = P::select(turn, c * spr - sn * sqr, spr);
                        b[q][r] = P::select(turn, sn * spr + c * sqr, sqr);
                    }
                }
            }
        }
    }
}

/// The block of `a` (symmetric, order `M`) at rows and columns `idx`.
#[inline(always)]
pub fn block<P: Real, const M: usize, const K: usize>(
    a: &[[P; M]; M],
    idx: &[usize],
) -> [[P; K]; K] {
    let mut s = [[P::splat(0.0); K]; K];
    for (row, &i) in s.iter_mut().zip(idx) {
        for (x, &j) in row.iter_mut().zip(idx) {
            *x = a[i][j];
        }
    }
    s
}

/// The largest eigenvalue of the symmetric `a` (order `M`) restricted to
/// the rows and columns `idx` (at most `MAX_DIM` of them).
#[inline(always)]
pub fn largest_eigenvalue<P: Real, const M: usize>(a: &[[P; M]; M], idx: &[usize]) -> P {
    let k = idx.len().min(MAX_DIM).min(M);
    match k {
        1 => largest_eigenvalues::<P, 1, 1>([block(a, idx)], 1)[0],
        2 => largest_eigenvalues::<P, 2, 1>([block(a, idx)], 2)[0],
        3 => largest_eigenvalues::<P, 3, 1>([block(a, idx)], 3)[0],
        _ => largest_eigenvalues::<P, M, 1>([block(a, idx)], k)[0],
    }
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // the indices name rows and columns
mod tests {
    use super::*;
    use crate::core::numerics::real::{Lanes, Pack};

    fn numbers(seed: u64, n: usize) -> Vec<f64> {
        let mut x = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    /// The previous kernel (cyclic Jacobi, three divisions per rotation),
    /// the reference.
    fn reference(a: &[[f64; 3]; 3], k: usize) -> f64 {
        let mut s = *a;
        for _sweep in 0..64 {
            let mut off = 0.0;
            let mut diag = 0.0;
            for p in 0..k {
                diag += s[p][p] * s[p][p];
                for q in p + 1..k {
                    off += s[p][q] * s[p][q];
                }
            }
            if off <= diag * f64::EPSILON * f64::EPSILON || off == 0.0 {
                break;
            }
            for p in 0..k {
                for q in p + 1..k {
                    let apq = s[p][q];
                    if apq == 0.0 {
                        continue;
                    }
                    let theta = (s[q][q] - s[p][p]) / (2.0 * apq);
                    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                    let t = if theta == 0.0 { 1.0 } else { t };
                    let c = 1.0 / (t * t + 1.0).sqrt();
                    let sn = t * c;
                    for row in s.iter_mut().take(k) {
                        let (srp, srq) = (row[p], row[q]);
                        row[p] = c * srp - sn * srq;
                        row[q] = sn * srp + c * srq;
                    }
                    for r in 0..k {
                        let (spr, sqr) = (s[p][r], s[q][r]);
                        s[p][r] = c * spr - sn * sqr;
                        s[q][r] = sn * spr + c * sqr;
                    }
                }
            }
        }
        (0..k).map(|i| s[i][i]).fold(f64::NEG_INFINITY, f64::max)
    }

    /// `Q diag(λ) Qᵀ` with `Q` a rotation from `seed` (order 3).
    fn spd(seed: u64, lambda: [f64; 3]) -> [[f64; 3]; 3] {
        let v = numbers(seed, 3);
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        let u = [v[0] / n, v[1] / n, v[2] / n];
        let angle = 3.0 * numbers(seed + 1, 1)[0];
        let (s, c) = angle.sin_cos();
        // Rodrigues: the rotation by `angle` about `u`
        let mut q = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let cross = match (i, j) {
                    (0, 1) => -u[2],
                    (0, 2) => u[1],
                    (1, 0) => u[2],
                    (1, 2) => -u[0],
                    (2, 0) => -u[1],
                    (2, 1) => u[0],
                    _ => 0.0,
                };
                let id = if i == j { 1.0 } else { 0.0 };
                q[i][j] = c * id + s * cross + (1.0 - c) * u[i] * u[j];
            }
        }
        let mut a = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..=i {
                let x: f64 = (0..3).map(|t| q[i][t] * lambda[t] * q[j][t]).sum();
                a[i][j] = x;
                a[j][i] = x;
            }
        }
        a
    }

    fn one(a: &[[f64; 3]; 3], k: usize) -> f64 {
        let idx = [0, 1, 2];
        largest_eigenvalue(a, &idx[..k])
    }

    /// Random, clustered, rank-deficient and scaled blocks of order 1 to 3:
    /// within `20 ε λ_max` of the previous Jacobi solve.
    #[test]
    fn within_twenty_epsilon_of_the_previous_jacobi() {
        let mut worst: f64 = 0.0;
        for seed in 0..4000u64 {
            let r: Vec<f64> = numbers(seed + 17, 3).iter().map(|x| x.abs()).collect();
            let spectrum = match seed % 6 {
                0 => [r[0], r[1], r[2]],
                1 => [1.0, 1.0 + 1e-12 * r[0], r[1]],
                2 => [1.0, 1.0, 1.0 + 1e-15 * r[0]],
                3 => [r[0], 0.0, 0.0],
                4 => [1e-9 * r[0], 1.0, 1e-9 * r[1]],
                _ => [1.0, 1.0 - 1e-8 * r[0], 1.0 - 2e-8 * r[1]],
            };
            let scale = [1.0, 1e-9, 1e-200, 1e250, 1e-310, 3e-5][(seed / 6 % 6) as usize];
            let base = spd(seed, spectrum);
            let mut a = base;
            for x in a.iter_mut().flatten() {
                *x *= scale;
            }
            for k in 1..=3 {
                // the reference at scale 1 (its squares under- or overflow
                // at the extreme scales), scaled: within 1 ε of exact
                let (got, want) = (one(&a, k), reference(&base, k) * scale);
                if want.is_normal() {
                    let err = (got - want).abs() / want;
                    worst = worst.max(err / f64::EPSILON);
                    assert!(err <= 20.0 * f64::EPSILON, "{seed} {k}: {got:e} {want:e}");
                } else {
                    // subnormal blocks: their entries hold few bits
                    assert!((got - want).abs() <= 1e-321, "{seed} {k}: {got:e} {want:e}");
                }
            }
        }
        println!("worst error: {worst:.2} ε λ_max");
        assert!(worst > 0.0);
    }

    #[test]
    fn every_lane_and_block_is_the_scalar_kernel_bit_for_bit() {
        type L = Lanes<4>;
        for seed in 0..300u64 {
            let blocks: Vec<[[f64; 3]; 3]> = (0..8)
                .map(|b| {
                    let r: Vec<f64> = numbers(seed * 8 + b, 3).iter().map(|x| x.abs()).collect();
                    let mut a = spd(seed * 8 + b, [r[0], r[1], r[2]]);
                    if (seed + b) % 7 == 0 {
                        a[1][2] = f64::NAN;
                    }
                    a
                })
                .collect();
            let lanes = |first: usize| {
                let mut out = [[L::splat(0.0); 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        let v: [f64; 4] = std::array::from_fn(|l| blocks[first + l][i][j]);
                        out[i][j] = L::load(&v);
                    }
                }
                out
            };
            let [x, y] = largest_eigenvalues::<L, 3, 2>([lanes(0), lanes(4)], 3);
            for (l, b) in blocks.iter().enumerate() {
                let want = one(b, 3);
                let got = if l < 4 { x.0[l] } else { y.0[l - 4] };
                assert!(
                    got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
                    "{seed} {l}"
                );
            }
        }
    }

    #[test]
    fn known_values() {
        let a = [[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 9.0]];
        assert_eq!(one(&a, 1), 2.0);
        assert!((one(&a, 2) - 3.0).abs() <= 4.0 * f64::EPSILON);
        assert_eq!(one(&a, 3), 9.0);
        let d = [[1.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 2.0]];
        assert_eq!(one(&d, 3), 5.0);
        let z = [[0.0; 3]; 3];
        assert_eq!(one(&z, 3), 0.0);
        let mut n = d;
        n[2][2] = f64::NAN;
        assert!(one(&n, 3).is_nan() && one(&n, 2) == 5.0);
    }
}
