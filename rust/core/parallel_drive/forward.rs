//! Forward dynamics: `q̈ = D(q)⁻¹ (τ − C(q, q̇) q̇ − ∂P/∂q)`, by an LDLᵀ
//! (square-root-free Cholesky) solve of the small symmetric system, never
//! by inverting D.
//!
//! D is positive definite for every physical arm, but a link table that is
//! not a set of rigid bodies (or has massless links) can make it singular
//! or indefinite at some q. The factorisation then reports it (`None`)
//! instead of returning a meaningless acceleration: a pivot at or below
//! [`PD_RTOL`] times the largest diagonal entry (or not a number) means "not
//! positive definite".

use super::wide::Wide;
use crate::core::numerics::real::Mask;

/// A pivot `d_k <= PD_RTOL · max_i D_ii` of the LDLᵀ factorisation means D
/// is not (numerically) positive definite: the solve would lose about
/// twelve digits or more, or D has a zero or negative direction.
pub const PD_RTOL: f64 = 1e-12;

/// The joint-space model at one state (or a block of states, `T` a
/// [`Block`](super::wide::Block)): `D(q)` and the bias torque
/// `h = C(q, q̇) q̇ + ∂P/∂q`, so that `τ = D q̈ + h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terms<const N: usize, T = f64> {
    /// D(q), row-major (kg·m²).
    pub d: [[T; N]; N],
    /// `C(q, q̇) q̇ + ∂P/∂q` (N·m).
    pub h: [T; N],
}

impl<const N: usize, T: Wide> Terms<N, T> {
    /// `D x + h` (N·m): the torque that gives acceleration `x`.
    #[inline(always)]
    pub fn torque(&self, x: &[T; N]) -> [T; N] {
        let mut out = self.h;
        for (o, row) in out.iter_mut().zip(&self.d) {
            let mut s = T::splat(0.0);
            for (&dij, &xj) in row.iter().zip(x) {
                s = s + dij * xj;
            }
            *o = *o + s;
        }
        out
    }

    /// The acceleration under torque `tau`, `D⁻¹ (τ − h)`, and where D is
    /// positive definite (see [`PD_RTOL`]); elsewhere the acceleration is
    /// meaningless.
    #[inline(always)]
    pub fn acceleration(&self, tau: &[T; N]) -> ([T; N], T::Mask) {
        let mut rhs = *tau;
        for (r, &h) in rhs.iter_mut().zip(&self.h) {
            *r = *r - h;
        }
        ldl_solve(&self.d, rhs)
    }
}

/// Solves `D x = b` for symmetric positive definite `D` (only its lower
/// triangle is read) by `D = L diag(p) Lᵀ`, L unit lower triangular; the
/// mask says where every pivot is above `PD_RTOL · max_i D_ii` (elsewhere
/// `x` is meaningless).
#[inline(always)]
pub fn ldl_solve<const N: usize, T: Wide>(d: &[[T; N]; N], mut b: [T; N]) -> ([T; N], T::Mask) {
    let mut scale = T::splat(0.0);
    for (k, row) in d.iter().enumerate() {
        scale = scale.max(row[k]);
    }
    let tol = T::splat(PD_RTOL) * scale;
    let mut ok = <T::Mask as Mask>::splat(true);
    let mut l = [[T::splat(0.0); N]; N];
    // The pivots and their reciprocals: one division per pivot.
    let mut p = [T::splat(0.0); N];
    let mut inv = [T::splat(0.0); N];
    for j in 0..N {
        let mut pj = d[j][j];
        for k in 0..j {
            pj = pj - l[j][k] * l[j][k] * p[k];
        }
        // A NaN pivot fails too.
        ok = ok & tol.lt(pj);
        p[j] = pj;
        inv[j] = T::splat(1.0) / pj;
        for i in j + 1..N {
            let mut s = d[i][j];
            for k in 0..j {
                s = s - l[i][k] * l[j][k] * p[k];
            }
            l[i][j] = s * inv[j];
        }
    }
    // L y = b, then diag(p) Lᵀ x = y.
    for i in 0..N {
        for k in 0..i {
            b[i] = b[i] - l[i][k] * b[k];
        }
    }
    for i in (0..N).rev() {
        b[i] = b[i] * inv[i];
        for k in i + 1..N {
            b[i] = b[i] - l[k][i] * b[k];
        }
    }
    (b, ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_positive_definite_system_and_refuses_others() {
        // D = A Aᵀ + I for a fixed A, and a known x.
        let a = [[1.0, 2.0, 0.5], [-0.3, 1.5, 2.0], [0.7, -1.1, 0.2]];
        let mut d = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                d[i][j] = (0..3).map(|k| a[i][k] * a[j][k]).sum::<f64>() + f64::from(i == j);
            }
        }
        let x = [0.25, -1.5, 3.0];
        let terms = Terms {
            d,
            h: [1.0, 2.0, -3.0],
        };
        let tau = terms.torque(&x);
        let (got, ok) = terms.acceleration(&tau);
        assert!(ok);
        for (g, w) in got.iter().zip(x) {
            assert!((g - w).abs() < 1e-14, "{got:?}");
        }
        // Indefinite, semidefinite and NaN matrices are refused.
        let refused = |d: [[f64; 2]; 2]| !ldl_solve(&d, [1.0, 1.0]).1;
        assert!(refused([[1.0, 2.0], [2.0, 1.0]])); // indefinite
        assert!(refused([[1.0, 1.0], [1.0, 1.0]])); // semidefinite
        assert!(refused([[f64::NAN, 0.0], [0.0, 1.0]]));
        assert!(refused([[0.0, 0.0], [0.0, 0.0]]));
        // One tiny pivot relative to the largest diagonal entry.
        assert!(refused([[1.0, 0.0], [0.0, 1e-13]]));
        assert_eq!(
            ldl_solve(&[[1.0, 0.0], [0.0, 1e-11]], [1.0, 1.0]),
            ([1.0, 1e11], true)
        );
    }
}
