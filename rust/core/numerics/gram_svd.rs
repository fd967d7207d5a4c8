//! Singular values of a 3×C matrix without Jacobi sweeps: σ1 and σ2 from
//! the two largest eigenvalues of the 3×3 Gram matrix `S = A Aᵀ`, the
//! volume `σ1 σ2 σ3` from the 3×3 minors of `A` itself (never from
//! `det S`), and `σ3 = vol / (σ1 σ2)`.
//!
//! Written once over [`Real`], branch-free, so that every lane and every
//! instruction-set path runs the same IEEE-754 operations in the same order
//! (no fused multiply-add). The result is trusted only where `σ1 < 4 σ2`
//! ([`GRAM_MAX_KAPPA12`]); the caller (`linalg::svd3_gram_scaled_many`)
//! takes the Jacobi SVD for the other lanes.
//!
//! Not used by the kernels: in the grid's kernel it was measured no faster
//! than the Jacobi SVD on an AVX2 Zen 1 core (BENCHMARKS.md, issue 24), so
//! the simpler code stays. It is kept, with its tests, for a faster CPU.
//!
//! # Why it is accurate (first order in ε, worst case)
//!
//! - `Ŝ = S + E` with `|E_ij| ≤ C ε |a_i| |a_j|`, so `‖E‖₂ ≤ C ε ‖A‖_F²`.
//! - The eigenvalues of `Ŝ` are found backward stably, within about
//!   `15 ε σ1²` of those of `Ŝ`: the well separated eigenvalue of
//!   `B = (Ŝ − qI)/p` (the largest if `det B ≥ 0`, else the smallest; at
//!   least `√3` from both others) is located by a fixed polynomial in
//!   `det B / 2` to within 6·10⁻¹⁰, its eigenvector is the largest cross
//!   product of two rows of `B − βI`, and the eigenvalue and the other two
//!   (of `B` compressed to the orthogonal complement, a 2×2 problem whose
//!   discriminant is a sum of squares) are then second order in the
//!   vector's error (Rayleigh quotients). No polynomial's roots are taken
//!   near a double root, which is where the closed-form cubic loses
//!   `√ε` (σ1 = σ2 or σ2 = σ3).
//! - So `|δσ1| ≲ (3C + 15) ε σ1 / 2` and `|δσ2| ≲ (C (κ + 2/κ) + 15 κ) ε σ1 / 2`
//!   with `κ = σ1/σ2`.
//! - Each 3×3 minor is within `5 ε · per(|M|) ≤ 5.8 ε Π_r |M_r|` of its
//!   value, so the volume `√Σ minor²` is within
//!   `5.8 √((C−1)(C−2)/2) ε Π_r |a_r|`, with
//!   `Π_r |a_r| ≤ (‖A‖_F²/3)^{3/2}`: `|δvol|/(σ1 σ2) ≤ 10 ε σ1` for C = 4,
//!   `18 ε σ1` for C = 6 (κ < 4). Then
//!   `|δσ3| ≲ |δvol|/(σ1σ2) + |δσ1| + |δσ2|` (σ3 ≤ σ2 ≤ σ1).
//!
//! With `κ < 4` every singular value is within about `60 ε σ1` (C = 4)
//! and `80 ε σ1` (C = 6) absolute; the tests measure the worst over
//! random, clustered and rank-deficient matrices against a
//! high-precision reference.

use super::real::Real;

/// Lanes whose computed `σ1/σ2` is below this use the Gram values; the
/// others (and NaN lanes) take the Jacobi SVD. On the default workspace
/// σ1/σ2 is at most 2.4 (translation) and 2.0 (rotation).
pub const GRAM_MAX_KAPPA12: f64 = 4.0;

/// `2^-60`: where the spread of the eigenvalues, `p`, is below `2^-60 q`
/// (q their mean) all three are taken as `q` (an error of at most
/// `2^-59 σ1²`).
const FLAT: f64 = 1.0 / (1u64 << 60) as f64;

/// Coefficients (constant first) of a degree-9 polynomial in `r ∈ [0, 1]`
/// within 5.4·10⁻¹⁰ of `2 cos(acos(r)/3)`, the largest root of
/// `β³ − 3β − 2r` (Chebyshev interpolation; checked in the tests).
const ROOT: [f64; 10] = [
    1.732_050_808_101_330_4,
    0.333_333_226_402_662_1,
    -0.096_221_442_294_609_98,
    0.049_334_755_569_866_1,
    -0.030_851_972_901_964_033,
    0.020_581_165_551_633_224,
    -0.012_900_457_547_466_437,
    0.006_505_493_361_280_503,
    -0.002_178_211_295_198_596_7,
    0.000_346_635_345_329_973_63,
];

/// `a · b`, summed left to right (as the Jacobi SVD's).
#[inline(always)]
fn dot<T: Real, const C: usize>(a: &[T; C], b: &[T; C]) -> T {
    let mut s = a[0] * b[0];
    for k in 1..C {
        s = s + a[k] * b[k];
    }
    s
}

/// `a × b`.
#[inline(always)]
fn cross<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a · b` of 3-vectors.
#[inline(always)]
fn dot3<T: Real>(a: [T; 3], b: [T; 3]) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `2 cos(acos(r)/3)` for `r ∈ [0, 1]`, to 5.4·10⁻¹⁰ (`ROOT`, Horner).
#[inline(always)]
pub fn largest_root<T: Real>(r: T) -> T {
    let mut b = T::splat(ROOT[9]);
    for &c in ROOT[..9].iter().rev() {
        b = b * r + T::splat(c);
    }
    b
}

/// The two largest eigenvalues `λ1 ≥ λ2` of the symmetric 3×3 matrix
/// `[[s00, s01, s02], [s01, s11, s12], [s02, s12, s22]]`, backward stably
/// (see the module's notes), clamped at 0.
#[inline(always)]
pub fn two_largest_eigenvalues<T: Real>(s: [T; 6]) -> (T, T) {
    let [s00, s11, s22, s01, s02, s12] = s;
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let half = T::splat(0.5);
    let q = (s00 + s11 + s22) * T::splat(1.0 / 3.0);
    let (d0, d1, d2) = (s00 - q, s11 - q, s22 - q);
    let off2 = s01 * s01 + s02 * s02 + s12 * s12;
    let p = ((d0 * d0 + d1 * d1 + d2 * d2 + off2 + off2) * T::splat(1.0 / 6.0)).sqrt();
    // B = (S − qI)/p: traceless, tr B² = 6, eigenvalues 2 cos(θ) in [−2, 2].
    let flat = !(T::splat(FLAT) * q).lt(p);
    let inv_p = T::select(flat, zero, one / p);
    let (b00, b11, b22) = (d0 * inv_p, d1 * inv_p, d2 * inv_p);
    let (b01, b02, b12) = (s01 * inv_p, s02 * inv_p, s12 * inv_p);
    let det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02)
        + b02 * (b01 * b12 - b11 * b02);
    let r = det * half;
    // The most separated eigenvalue: the largest where r ≥ 0, else the
    // smallest (−β(−r)); only a shift for the eigenvector below.
    let negative = r.lt(zero);
    let beta = largest_root(r.abs().min(one));
    let x = T::select(negative, -beta, beta);
    let m0 = [b00 - x, b01, b02];
    let m1 = [b01, b11 - x, b12];
    let m2 = [b02, b12, b22 - x];
    // Its eigenvector: the largest cross product of two rows of B − xI
    // (each row is orthogonal to it), of squared norm at least 1 here.
    let (c01, c02, c12) = (cross(m0, m1), cross(m0, m2), cross(m1, m2));
    let (n01, n02, n12) = (dot3(c01, c01), dot3(c02, c02), dot3(c12, c12));
    let mut v = c01;
    let mut n = n01;
    let take = n.lt(n02);
    for (a, &b) in v.iter_mut().zip(&c02) {
        *a = T::select(take, b, *a);
    }
    n = T::select(take, n02, n);
    let take = n.lt(n12);
    for (a, &b) in v.iter_mut().zip(&c12) {
        *a = T::select(take, b, *a);
    }
    n = T::select(take, n12, n);
    // All zero (a triple eigenvalue, or the flat case): any vector will do.
    let none = !zero.lt(n);
    v = [
        T::select(none, one, v[0]),
        T::select(none, zero, v[1]),
        T::select(none, zero, v[2]),
    ];
    n = T::select(none, one, n);
    let inv_n = one / n;
    // The Rayleigh quotient of v, and B compressed to v⊥ (P B P with
    // P = I − v vᵀ/n), shifted by the mean μ of its two eigenvalues: its
    // Frobenius norm squared is (λa − λb)²/2, a sum of squares.
    let u = [
        b00 * v[0] + b01 * v[1] + b02 * v[2],
        b01 * v[0] + b11 * v[1] + b12 * v[2],
        b02 * v[0] + b12 * v[1] + b22 * v[2],
    ];
    let sep = dot3(v, u) * inv_n;
    let mu = (b00 + b11 + b22 - sep) * half;
    let w = [u[0] - mu * v[0], u[1] - mu * v[1], u[2] - mu * v[2]];
    let k = dot3(v, w) * inv_n * inv_n;
    // A macro, not a closure: a closure left out of line would lose the
    // caller's SIMD target features.
    macro_rules! d {
        ($i:expr, $j:expr, $nij:expr) => {
            $nij - (v[$i] * w[$j] + w[$i] * v[$j]) * inv_n + v[$i] * v[$j] * k
        };
    }
    let (e00, e11, e22) = (d!(0, 0, b00 - mu), d!(1, 1, b11 - mu), d!(2, 2, b22 - mu));
    let (e01, e02, e12) = (d!(0, 1, b01), d!(0, 2, b02), d!(1, 2, b12));
    let off = e01 * e01 + e02 * e02 + e12 * e12;
    let rad = ((e00 * e00 + e11 * e11 + e22 * e22 + off + off) * half).sqrt();
    let (ea, eb) = (mu + rad, mu - rad);
    let l1 = T::select(negative, ea, sep);
    let l2 = T::select(negative, eb, ea);
    let lambda1 = (q + p * l1).max(zero);
    let lambda2 = (q + p * l2).max(zero).min(lambda1);
    (lambda1, lambda2)
}

/// `|det|` of the 3×3 minors of `a`, as `√Σ minor²` (Cauchy–Binet: the
/// product of the singular values), the minors in lexicographic order of
/// their columns.
#[inline(always)]
pub fn volume<T: Real, const C: usize>(a: &[[T; C]; 3]) -> T {
    let [a0, a1, a2] = a;
    let mut sum = T::splat(0.0);
    for i in 0..C {
        for j in i + 1..C {
            let m_ij = a1[i] * a2[j] - a1[j] * a2[i];
            for k in j + 1..C {
                let m_ik = a1[i] * a2[k] - a1[k] * a2[i];
                let m_jk = a1[j] * a2[k] - a1[k] * a2[j];
                let minor = a0[i] * m_jk - a0[j] * m_ik + a0[k] * m_ij;
                sum = sum + minor * minor;
            }
        }
    }
    sum.sqrt()
}

/// Singular values `σ1 ≥ σ2 ≥ σ3` of `a` (3×C, already in the range where
/// no product of four entries over- or underflows: the caller scales), and
/// where they are to be used: `σ1 < 4 σ2` ([`GRAM_MAX_KAPPA12`]), false
/// for NaN, zero and rank-one lanes.
#[inline(always)]
pub fn gram_values<T: Real, const C: usize>(a: &[[T; C]; 3]) -> ([T; 3], T::Mask) {
    let [a0, a1, a2] = a;
    let s = [
        dot(a0, a0),
        dot(a1, a1),
        dot(a2, a2),
        dot(a0, a1),
        dot(a0, a2),
        dot(a1, a2),
    ];
    let (lambda1, lambda2) = two_largest_eigenvalues(s);
    let sigma1 = lambda1.sqrt();
    let sigma2 = lambda2.sqrt();
    let sigma3 = (volume(a) / (sigma1 * sigma2)).min(sigma2);
    // Lanes not used may hold NaN or inf here (zero or rank-one matrices):
    // the caller replaces them.
    let use_it = sigma1.lt(T::splat(GRAM_MAX_KAPPA12) * sigma2);
    ([sigma1, sigma2, sigma3], use_it)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::linalg::{svd3, svd3_gram_scaled_many, svd3_jacobi_scaled_many};
    use crate::core::numerics::real::Lanes;

    /// A deterministic generator of uniform numbers in [-1, 1).
    fn rng(mut seed: u64) -> impl FnMut() -> f64 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// A random orthogonal n×n matrix (Q of a QR).
    fn orthogonal(n: usize, rnd: &mut impl FnMut() -> f64) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(n, n, |_, _| rnd()).qr().q()
    }

    /// `U diag(σ) Vᵀ` (3×C) with random orthogonal U, V.
    fn with_values<const C: usize>(s: [f64; 3], rnd: &mut impl FnMut() -> f64) -> [[f64; C]; 3] {
        let u = orthogonal(3, rnd);
        let v = orthogonal(C, rnd);
        std::array::from_fn(|r| {
            std::array::from_fn(|c| (0..3).map(|k| u[(r, k)] * s[k] * v[(c, k)]).sum())
        })
    }

    /// The singular values of `a` by nalgebra (LAPACK's algorithm), descending.
    fn reference<const C: usize>(a: &[[f64; C]; 3]) -> [f64; 3] {
        let m = nalgebra::DMatrix::from_fn(3, C, |r, c| a[r][c]);
        let mut s: Vec<f64> = m.singular_values().iter().copied().collect();
        s.sort_by(|x, y| y.total_cmp(x));
        [s[0], s[1], s[2]]
    }

    #[test]
    fn the_polynomial_is_the_cubics_largest_root() {
        let mut worst = 0.0f64;
        for i in 0..=100_000 {
            let r = i as f64 / 100_000.0;
            let b = largest_root(r);
            worst = worst.max((b - 2.0 * (r.acos() / 3.0).cos()).abs());
        }
        assert!(worst <= 5.5e-10, "{worst:e}");
    }

    /// Singular value spectra of the tests: clustered, repeated,
    /// rank-deficient and graded up to κ = 1e12.
    fn spectra(rnd: &mut impl FnMut() -> f64) -> Vec<[f64; 3]> {
        let mut out = vec![
            [1.0, 1.0, 1.0],
            [1.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 1e-12],
            [1.0, 1e-8, 1e-8],
            [1.0, 0.5, 0.5],
            [1.0, 1.0 - 1e-9, 1.0 - 2e-9],
            [1.0, 1.0 - 1e-15, 0.3],
            [1.0, 0.3, 0.3 * (1.0 - 1e-14)],
            [1.0, 0.26, 0.0],
            [1.0, 0.24, 0.1],
            [2.0, 0.51, 0.5],
            [1.0, 1e-6, 0.0],
        ];
        for k in 0..400 {
            let kappa = 10f64.powf(12.0 * (k as f64 / 399.0));
            let s2 = 1.0 - (1.0 - 1.0 / kappa) * (0.5 + 0.5 * rnd());
            out.push([1.0, s2.max(1.0 / kappa), 1.0 / kappa]);
            let s2 = 1.0 / (1.0 + 4.0 * (0.5 + 0.5 * rnd()));
            out.push([1.0, s2, s2 * (0.5 + 0.5 * rnd()) / kappa]);
        }
        out
    }

    /// Every singular value within 100 ε σ1 of the reference, for 3 to 6
    /// columns; returns the worst error in units of ε σ1 and how many
    /// matrices took the Gram values.
    fn accuracy<const C: usize>(seed: u64) -> (f64, usize) {
        let mut rnd = rng(seed);
        let mut worst = 0.0f64;
        let mut gram = 0;
        for s in spectra(&mut rnd) {
            for scale in [1.0, 3.0e-20, 7.0e40] {
                let a = with_values::<C>(s.map(|x| x * scale), &mut rnd);
                let want = reference(&a);
                let [(got, _, f)] = svd3_gram_scaled_many::<f64, C, 1, false>([a]);
                let got = got.map(|x| x * f);
                let (_, ok) = gram_values(&a);
                gram += ok as usize;
                for k in 0..3 {
                    let err = (got[k] - want[k]).abs() / (f64::EPSILON * want[0]);
                    assert!(
                        err <= 100.0,
                        "C = {C}, σ = {s:?}·{scale:e}: σ{k} off by {err} ε σ1"
                    );
                    worst = worst.max(err);
                }
                assert!(got[0] >= got[1] && got[1] >= got[2] && got[2] >= 0.0);
            }
        }
        (worst, gram)
    }

    #[test]
    fn every_singular_value_within_100_eps_sigma1() {
        let (w3, g3) = accuracy::<3>(1);
        let (w4, g4) = accuracy::<4>(2);
        let (w5, g5) = accuracy::<5>(3);
        let (w6, g6) = accuracy::<6>(4);
        // Both methods ran: about half the spectra have σ1/σ2 < 4.
        for g in [g3, g4, g5, g6] {
            assert!(g > 300 && g < 2200, "{g}");
        }
        // The reference itself is good to a few ε σ1: the bound is far.
        assert!(w3.max(w4).max(w5).max(w6) < 30.0, "{w3} {w4} {w5} {w6}");
    }

    /// On matrices the Gram values accept, they agree with the Jacobi SVD
    /// to within the bound, and they accept exactly where `σ1 < 4 σ2`.
    #[test]
    fn gram_values_agree_with_jacobi_where_used() {
        let mut rnd = rng(7);
        for _ in 0..5000 {
            let s2 = 0.2 + 0.8 * (0.5 + 0.5 * rnd());
            let s3 = s2 * (0.5 + 0.5 * rnd()).powi(8);
            let a = with_values::<4>([1.0, s2, s3], &mut rnd);
            let (g, ok) = gram_values(&a);
            let [(j, _, f)] = svd3_jacobi_scaled_many::<f64, 4, 1, false>([a]);
            assert_eq!(f, 1.0);
            assert_eq!(ok, g[0] < GRAM_MAX_KAPPA12 * g[1]);
            if ok {
                for k in 0..3 {
                    assert!((g[k] - j[k]).abs() <= 100.0 * f64::EPSILON * j[0]);
                }
            }
        }
    }

    /// A block mixing Gram lanes, Jacobi lanes (σ1/σ2 ≥ 4), a zero and a
    /// NaN matrix gives each lane the bits of its matrix alone, and the
    /// Gram lanes' bits do not depend on a Jacobi lane beside them.
    #[test]
    #[allow(clippy::needless_range_loop)] // indices name rows, columns and lanes
    fn the_choice_is_per_lane() {
        let mut rnd = rng(11);
        let mats: [[[f64; 4]; 3]; 8] = [
            with_values([1.0, 0.7, 0.2], &mut rnd),
            with_values([1.0, 0.1, 0.01], &mut rnd),
            [[0.0; 4]; 3],
            with_values([1.0, 0.9, 0.9], &mut rnd),
            [[f64::NAN; 4]; 3],
            with_values([1.0, 1.0, 0.0], &mut rnd),
            with_values([5.0, 1.0, 1e-9], &mut rnd),
            with_values([1.0, 0.3, 0.3], &mut rnd),
        ];
        let pack = |idx: [usize; 4]| -> [[Lanes<4>; 4]; 3] {
            std::array::from_fn(|r| {
                std::array::from_fn(|c| Lanes(std::array::from_fn(|l| mats[idx[l]][r][c])))
            })
        };
        for idx in [[0, 1, 2, 3], [4, 5, 6, 7], [0, 3, 5, 7], [7, 6, 0, 1]] {
            let [(s, _, f)] = svd3_gram_scaled_many::<Lanes<4>, 4, 1, false>([pack(idx)]);
            for l in 0..4 {
                let [(want, _, wf)] = svd3_gram_scaled_many::<f64, 4, 1, false>([mats[idx[l]]]);
                assert_eq!(f.0[l].to_bits(), wf.to_bits());
                for k in 0..3 {
                    assert_eq!(s[k].0[l].to_bits(), want[k].to_bits(), "lane {l} σ{k}");
                }
            }
        }
        // The NaN matrix stays NaN, the zero one zero.
        assert!(svd3::<f64, 4, false>(&mats[4]).0.iter().all(|x| x.is_nan()));
        assert_eq!(svd3::<f64, 4, false>(&mats[2]).0, [0.0; 3]);
        // The Gram lanes here are those with σ1/σ2 < 4.
        let used: Vec<bool> = mats.iter().map(|m| gram_values(m).1).collect();
        assert_eq!(used, [true, false, false, true, false, true, false, true]);
    }

    /// Rows of a 3×C with exactly known values: a power-of-two diagonal
    /// times rows of a 4×4 Hadamard matrix over 2 (orthonormal, exact),
    /// permuted and signed: σ are exactly the diagonal.
    #[test]
    fn exactly_known_singular_values() {
        let h = [
            [1.0, 1.0, 1.0, 1.0],
            [1.0, -1.0, 1.0, -1.0],
            [1.0, 1.0, -1.0, -1.0],
            [1.0, -1.0, -1.0, 1.0],
        ];
        for (s, rows) in [
            ([4.0, 2.0, 1.0], [0, 1, 2]),
            ([1.0, 1.0, 1.0], [3, 1, 0]),
            ([2.0, 2.0, 0.5], [2, 3, 1]),
            ([1.0, 0.5, 0.5], [1, 0, 3]),
        ] {
            let a: [[f64; 4]; 3] =
                std::array::from_fn(|r| h[rows[r]].map(|x| x * 0.5 * s[(r + 1) % 3]));
            let mut want = s;
            want.sort_by(|x, y| y.total_cmp(x));
            let (got, ok) = gram_values(&a);
            assert!(ok);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() <= 4.0 * f64::EPSILON * want[0],
                    "{got:?}"
                );
            }
        }
    }
}
