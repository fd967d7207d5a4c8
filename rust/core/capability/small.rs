//! Small dense symmetric matrices (at most `MAX_DIM` square), on the stack:
//! Cholesky inverse and the largest eigenvalue (cyclic Jacobi).

use super::MAX_DIM;

/// A square matrix of order at most `MAX_DIM`, row-major in `a[..n*n]`.
pub type Square = [f64; MAX_DIM * MAX_DIM];

/// The inverse of the symmetric positive definite `a` (order `n`) into
/// `out`, by Cholesky; false (and `out` NaN) when `a` is not positive
/// definite to working precision or holds a NaN.
pub fn spd_inverse(a: &[f64], n: usize, out: &mut [f64]) -> bool {
    let mut l: Square = [0.0; MAX_DIM * MAX_DIM];
    // the largest diagonal sets the precision below which a pivot is zero
    let scale = (0..n).map(|i| a[i * n + i]).fold(0.0_f64, f64::max);
    let tiny = scale * (n as f64) * f64::EPSILON * 16.0;
    let fail = |out: &mut [f64]| {
        out[..n * n].iter_mut().for_each(|x| *x = f64::NAN);
        false
    };
    if scale.is_nan() {
        return fail(out);
    }
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d.is_nan() || d <= tiny {
            return fail(out);
        }
        let djj = d.sqrt();
        l[j * n + j] = djj;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / djj;
        }
    }
    // inverse of L (lower triangular), then inv(A) = inv(L)ᵀ inv(L)
    let mut li: Square = [0.0; MAX_DIM * MAX_DIM];
    for i in 0..n {
        li[i * n + i] = 1.0 / l[i * n + i];
        for j in 0..i {
            let mut s = 0.0;
            for k in j..i {
                s -= l[i * n + k] * li[k * n + j];
            }
            li[i * n + j] = s / l[i * n + i];
        }
    }
    for i in 0..n {
        for j in 0..=i {
            let mut s = 0.0;
            for k in i..n {
                s += li[k * n + i] * li[k * n + j];
            }
            out[i * n + j] = s;
            out[j * n + i] = s;
        }
    }
    true
}

/// The largest eigenvalue of the symmetric `a` (order `n`, row-major)
/// restricted to the rows and columns `idx` ([`eigen`](super::eigen), the
/// grid's kernel on one pose); NaN if it holds a NaN.
pub fn largest_eigenvalue(a: &[f64], n: usize, idx: &[usize]) -> f64 {
    let mut m = [[0.0; MAX_DIM]; MAX_DIM];
    for (i, row) in m.iter_mut().enumerate().take(n) {
        row[..n].copy_from_slice(&a[i * n..(i + 1) * n]);
    }
    super::eigen::largest_eigenvalue(&m, idx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_of_an_spd_matrix() {
        let a = [4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0];
        let mut inv = [0.0; 9];
        assert!(spd_inverse(&a, 3, &mut inv));
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| a[i * 3 + k] * inv[k * 3 + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p - want).abs() < 1e-14, "{i} {j} {p}");
            }
        }
        let singular = [1.0, 1.0, 1.0, 1.0];
        assert!(!spd_inverse(&singular, 2, &mut inv));
        assert!(inv[..4].iter().all(|x| x.is_nan()));
    }

    #[test]
    fn largest_eigenvalue_of_a_known_matrix() {
        // eigenvalues of [[2, 1], [1, 2]] are 1 and 3; embedded in a 3x3
        let a = [2.0, 1.0, 9.0, 1.0, 2.0, 9.0, 9.0, 9.0, 9.0];
        assert!((largest_eigenvalue(&a, 3, &[0, 1]) - 3.0).abs() < 1e-14);
        assert_eq!(largest_eigenvalue(&a, 3, &[2]), 9.0);
        let d = [1.0, 0.0, 0.0, 0.0, 5.0, 0.0, 0.0, 0.0, 2.0];
        assert_eq!(largest_eigenvalue(&d, 3, &[0, 1, 2]), 5.0);
    }
}
