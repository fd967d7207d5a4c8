//! Inverses of small square matrices of any size `N`, written over
//! [`Real`] and branch-free so that they run lane-parallel: Gaussian
//! elimination with partial pivoting (as LAPACK's `dgesv` on the identity)
//! and the reciprocal condition number in the 1-norm. For `N = 4` the
//! kernels' inverse ([`inverse4_rcond`]: the adjugate, pivoted where it is
//! ill) is used, so that a 4×4 machine gets the bits of the oscillator's.

use super::linalg::{inverse4_rcond, norm1, M4};
use super::real::{Mask, Real};

/// A row-major `N×N` matrix: `m[row][col]`.
pub type Square<T, const N: usize> = [[T; N]; N];

/// Steps written out by [`unrolled!`].
const UNROLLED: usize = 8;

/// `$body` with `$k` each literal `0..UNROLLED` below `$n`.
macro_rules! unrolled {
    ($n:expr, $k:ident => $body:expr) => {
        unrolled!(@ $n, $k, $body; 0 1 2 3 4 5 6 7)
    };
    (@ $n:expr, $k:ident, $body:expr; $($i:literal)*) => {
        $(
            if $i < $n {
                let $k: usize = $i;
                $body;
            }
        )*
    };
}

/// Inverse by Gaussian elimination with partial pivoting. Branch-free: at
/// each step the pivot is the first row (in the current order) holding the
/// largest `|a[i][k]|`, found by comparisons down the column; it is moved
/// to row `k`, the row it displaces to its place, and the rows below are
/// eliminated, all in one pass of selects and plain stores, so every lane
/// runs the same operations. (Swapping with a select per pair of rows, as
/// before, was compiled to masked stores, which were a fifth of a
/// hexapod's pose.) Entries are inf or NaN where a pivot is 0.
#[inline(always)]
pub fn inverse_pivoted<T: Real, const N: usize>(m: &Square<T, N>) -> Square<T, N> {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let mut a = *m;
    let mut b = [[zero; N]; N];
    for (k, row) in b.iter_mut().enumerate() {
        row[k] = one;
    }
    let mut recip = [one; N];
    // The steps are written out for the sizes of the machines (a literal
    // k lets every inner loop unroll and the matrices stay in registers);
    // larger sizes loop.
    unrolled!(N, k => eliminate(k, &mut a, &mut b, &mut recip));
    for k in UNROLLED.min(N)..N {
        eliminate(k, &mut a, &mut b, &mut recip);
    }
    let mut x = b;
    unrolled!(N, m => substitute(N - 1 - m, &a, &b, &recip, &mut x));
    for m in UNROLLED.min(N)..N {
        substitute(N - 1 - m, &a, &b, &recip, &mut x);
    }
    x
}

/// Step `k` of the elimination: the pivot moved to row `k`, the row it
/// displaces to its place, the rows below eliminated.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // indices name rows and columns
fn eliminate<T: Real, const N: usize>(
    k: usize,
    a: &mut Square<T, N>,
    b: &mut Square<T, N>,
    recip: &mut [T; N],
) {
    let one = T::splat(1.0);
    let no = <T::Mask as Mask>::splat(false);
    // raised[i]: row i beats every row before it; the pivot is the last
    // row that did (row k where none did).
    let mut best = a[k][k].abs();
    let mut raised = [no; N];
    for i in k + 1..N {
        let v = a[i][k].abs();
        raised[i] = best.lt(v);
        best = T::select(raised[i], v, best);
    }
    let mut pivot = [no; N];
    let mut later = no;
    for i in (k + 1..N).rev() {
        pivot[i] = raised[i] & !later;
        later = later | raised[i];
    }
    let (mut pa, mut pb) = (a[k], b[k]);
    for i in k + 1..N {
        for j in k..N {
            pa[j] = T::select(pivot[i], a[i][j], pa[j]);
        }
        for j in 0..N {
            pb[j] = T::select(pivot[i], b[i][j], pb[j]);
        }
    }
    recip[k] = one / pa[k];
    for i in k + 1..N {
        // The row now at i: row k's where row i was the pivot.
        let f = T::select(pivot[i], a[k][k], a[i][k]) * recip[k];
        for j in k + 1..N {
            let r = T::select(pivot[i], a[k][j], a[i][j]);
            a[i][j] = r - f * pa[j];
        }
        for j in 0..N {
            let r = T::select(pivot[i], b[k][j], b[i][j]);
            b[i][j] = r - f * pb[j];
        }
    }
    // Row k's entries left of the diagonal are never read again.
    a[k] = pa;
    b[k] = pb;
}

/// Row `k` of the inverse by back-substitution (rows below `k` done).
#[inline(always)]
fn substitute<T: Real, const N: usize>(
    k: usize,
    a: &Square<T, N>,
    b: &Square<T, N>,
    recip: &[T; N],
    x: &mut Square<T, N>,
) {
    for j in 0..N {
        let mut s = b[k][j];
        for l in k + 1..N {
            s = s - a[k][l] * x[l][j];
        }
        x[k][j] = s * recip[k];
    }
}

/// `1 / (‖A‖₁ ‖A⁻¹‖₁)` from an already computed inverse; 0 where the
/// inverse is not finite.
#[inline(always)]
pub fn rcond_of<T: Real, const N: usize>(a: &Square<T, N>, inv: &Square<T, N>) -> T {
    let mut total = T::splat(0.0);
    for x in inv.iter().flatten() {
        total = total + x.abs();
    }
    let r = T::splat(1.0) / (norm1(a) * norm1(inv));
    T::select(total.is_finite() & r.is_finite(), r, T::splat(0.0))
}

/// `A⁻¹` and its reciprocal condition number in the 1-norm. For `N = 4`,
/// exactly [`inverse4_rcond`]; otherwise [`inverse_pivoted`] and
/// [`rcond_of`].
#[inline(always)]
pub fn inverse_rcond<T: Real, const N: usize>(a: &Square<T, N>) -> (Square<T, N>, T) {
    if N == 4 {
        let mut m4: M4<T> = [[T::splat(0.0); 4]; 4];
        for (r, row) in m4.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = a[r][c];
            }
        }
        let (inv4, rcond) = inverse4_rcond(&m4);
        let mut inv = [[T::splat(0.0); N]; N];
        for (r, row) in inv.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = inv4[r][c];
            }
        }
        return (inv, rcond);
    }
    let inv = inverse_pivoted(a);
    (inv, rcond_of(a, &inv))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(clippy::needless_range_loop)] // indices name rows and columns
    fn product<const N: usize>(a: &Square<f64, N>, b: &Square<f64, N>) -> Square<f64, N> {
        let mut out = [[0.0; N]; N];
        for r in 0..N {
            for c in 0..N {
                out[r][c] = (0..N).map(|k| a[r][k] * b[k][c]).sum();
            }
        }
        out
    }

    #[allow(clippy::needless_range_loop)] // indices name rows and columns
    fn check<const N: usize>(seed: f64) {
        let mut a = [[0.0; N]; N];
        for (r, row) in a.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = ((r * 7 + c * 3) as f64 * seed).sin() + if r == c { 0.5 } else { 0.0 };
            }
        }
        let (inv, rcond) = inverse_rcond(&a);
        let i = product(&a, &inv);
        for r in 0..N {
            for c in 0..N {
                let want = if r == c { 1.0 } else { 0.0 };
                assert!(
                    (i[r][c] - want).abs() < 1e-12,
                    "N={N} ({r},{c}) {}",
                    i[r][c]
                );
            }
        }
        assert!(rcond > 0.0 && rcond <= 1.0);
    }

    #[test]
    fn inverses_of_every_size() {
        for seed in [0.3, 1.1, 2.7] {
            check::<1>(seed);
            check::<2>(seed);
            check::<3>(seed);
            check::<4>(seed);
            check::<5>(seed);
            check::<6>(seed);
        }
    }

    /// Textbook Gaussian elimination with partial pivoting, scalar and
    /// branching: at step k the first row holding the largest `|a[i][k]|`
    /// is swapped with row k (as LAPACK's `dgetrf`), then the rows below
    /// are eliminated and the triangular system solved for the identity.
    #[allow(clippy::needless_range_loop)] // indices name rows and columns
    fn textbook<const N: usize>(m: &Square<f64, N>) -> Square<f64, N> {
        let mut a = *m;
        let mut b = [[0.0; N]; N];
        for k in 0..N {
            b[k][k] = 1.0;
        }
        for k in 0..N {
            let mut p = k;
            for i in k + 1..N {
                if a[p][k].abs() < a[i][k].abs() {
                    p = i;
                }
            }
            a.swap(k, p);
            b.swap(k, p);
            let recip = 1.0 / a[k][k];
            for i in k + 1..N {
                let f = a[i][k] * recip;
                for j in k + 1..N {
                    a[i][j] -= f * a[k][j];
                }
                for j in 0..N {
                    b[i][j] -= f * b[k][j];
                }
            }
        }
        let mut x = b;
        for k in (0..N).rev() {
            let recip = 1.0 / a[k][k];
            for j in 0..N {
                let mut s = b[k][j];
                for l in k + 1..N {
                    s -= a[k][l] * x[l][j];
                }
                x[k][j] = s * recip;
            }
        }
        x
    }

    /// The branch-free inverse is the textbook one bit for bit, on
    /// matrices that need row exchanges at every step and on small-integer
    /// ones full of ties (where the first of the largest rows must win).
    #[test]
    fn the_pivoted_inverse_is_the_textbook_one_bit_for_bit() {
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for trial in 0..400 {
            let mut a = [[0.0; 6]; 6];
            for row in a.iter_mut() {
                for x in row.iter_mut() {
                    let r = next();
                    *x = if trial % 2 == 0 {
                        (r % 7) as f64 - 3.0
                    } else {
                        (r >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
                    };
                }
            }
            // a small leading column: every step exchanges rows
            if trial % 3 == 0 {
                for (i, row) in a.iter_mut().enumerate() {
                    row[0] = row[0] * 1e-3 * i as f64;
                }
            }
            let got = inverse_pivoted(&a);
            let want = textbook(&a);
            for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
                assert!(
                    g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()),
                    "trial {trial}: {got:?} against {want:?}"
                );
            }
            let mut a3 = [[0.0; 3]; 3];
            for (r, row) in a3.iter_mut().enumerate() {
                row.copy_from_slice(&a[r + 3][3..]);
            }
            let (g3, w3) = (inverse_pivoted(&a3), textbook(&a3));
            for (g, w) in g3.iter().flatten().zip(w3.iter().flatten()) {
                assert!(g.to_bits() == w.to_bits() || (g.is_nan() && w.is_nan()));
            }
        }
        // Every column's largest entry off the diagonal: a permutation.
        let p = [[0.0, 2.0, 0.0], [0.0, 0.0, 4.0], [-1.0, 0.0, 0.0]];
        let want = [[0.0, 0.0, -1.0], [0.5, 0.0, 0.0], [0.0, 0.25, 0.0]];
        assert_eq!(inverse_pivoted(&p), want);
    }

    #[test]
    fn a_singular_matrix_has_rcond_zero_or_tiny() {
        let a = [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]];
        let (_, rcond) = inverse_rcond(&a);
        assert!(rcond < 1e-15, "{rcond}");
    }

    /// `rcond` is `1 / (‖A‖₁ ‖A⁻¹‖₁)`, the largest column sums written out
    /// by hand: `[[1, 2], [3, 4]]` has column sums 4 and 6, its inverse
    /// `[[-2, 1], [1.5, -0.5]]` 3.5 and 1.5, so 1/21; `diag(2, 0.5, 1)` has
    /// 2 and its inverse `diag(0.5, 2, 1)` 2, so 1/4; `diag(2, 0.5, 1, 4)`
    /// (the 4×4 kernel's path) 4 and 2, so 1/8.
    #[test]
    fn rcond_is_the_reciprocal_one_norm_condition_number() {
        let (inv, rcond) = inverse_rcond(&[[1.0, 2.0], [3.0, 4.0]]);
        let want = [[-2.0, 1.0], [1.5, -0.5]];
        for (row, want_row) in inv.iter().zip(&want) {
            for (x, w) in row.iter().zip(want_row) {
                assert!((x - w).abs() < 1e-14, "{inv:?}");
            }
        }
        assert!((rcond - 1.0 / 21.0).abs() < 1e-15, "{rcond}");
        let (_, rcond) = inverse_rcond(&[[2.0, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.0]]);
        assert_eq!(rcond, 0.25);
        let d4 = [
            [2.0, 0.0, 0.0, 0.0],
            [0.0, 0.5, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 4.0],
        ];
        let (inv, rcond) = inverse_rcond(&d4);
        assert_eq!(rcond, 0.125);
        assert_eq!(inv[3][3], 0.25);
        // The 4×4 path is the kernel's, bit for bit.
        let (inv4, rcond4) = inverse4_rcond(&d4);
        assert_eq!((inv, rcond), (inv4, rcond4));
    }

    /// An inverse with an entry that is not finite has `rcond` 0, even
    /// where its 1-norm is finite (`f64::max` drops a NaN column sum).
    #[test]
    fn a_non_finite_inverse_has_rcond_zero() {
        let a = [[1.0, 0.0], [0.0, 1.0]];
        assert_eq!(rcond_of(&a, &a), 1.0);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let inv = [[1.0, 0.0], [0.0, bad]];
            assert_eq!(rcond_of(&a, &inv), 0.0, "{bad}");
        }
    }

    /// Row swaps needed (a zero leading entry) still give the inverse.
    #[test]
    fn pivoting_handles_a_zero_pivot() {
        let a = [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 2.0]];
        let (inv, _) = inverse_rcond(&a);
        assert_eq!(inv, [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.5]]);
    }
}
