//! Singular values of a batch of 3×C matrices, each by the SVD the kernels
//! use ([`svd3_many`] without vectors), on the dispatched lanes: for the
//! tests of its accuracy and of its bits on every instruction-set path.

use super::dispatch::{dispatch, run_on, Isa, Kernel};
use super::linalg::svd3_many;
use super::real::Pack;

/// The kernel: `out[i]` is `σ1 ≥ σ2 ≥ σ3` of `matrices[i]`.
struct Values<'a, const C: usize> {
    matrices: &'a [[[f64; C]; 3]],
    out: &'a mut [[f64; 3]],
}

impl<const C: usize> Kernel for Values<'_, C> {
    type Output = ();
    #[inline(always)]
    fn run<P: Pack>(self) {
        let width = P::splat(0.0).store().as_ref().len();
        for (mats, outs) in self.matrices.chunks(width).zip(self.out.chunks_mut(width)) {
            // Lanes past the end of the last block hold zero matrices.
            let mut a = [[P::splat(0.0); C]; 3];
            for (r, row) in a.iter_mut().enumerate() {
                for (c, x) in row.iter_mut().enumerate() {
                    let mut lanes = P::splat(0.0).store();
                    for (l, m) in lanes.as_mut().iter_mut().zip(mats) {
                        *l = m[r][c];
                    }
                    *x = P::load(&lanes);
                }
            }
            let [(s, _)] = svd3_many::<P, C, 1, false>([a]);
            for (k, sk) in s.iter().enumerate() {
                let v = sk.store();
                for (o, &x) in outs.iter_mut().zip(v.as_ref()) {
                    o[k] = x;
                }
            }
        }
    }
}

/// Singular values (descending) of each matrix, on the path [`dispatch`]
/// chooses. `out` must be as long as `matrices` (extra entries are left).
pub fn singular_values<const C: usize>(matrices: &[[[f64; C]; 3]], out: &mut [[f64; 3]]) {
    dispatch(Values { matrices, out })
}

/// [`singular_values`] on path `isa`; false (and `out` untouched) if this
/// CPU lacks it.
pub fn singular_values_on<const C: usize>(
    isa: Isa,
    matrices: &[[[f64; C]; 3]],
    out: &mut [[f64; 3]],
) -> bool {
    run_on(isa, Values { matrices, out }).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every path this CPU has gives the bits of the scalar SVD, Gram and
    /// Jacobi lanes mixed in one block, a partial last block included.
    #[test]
    fn every_path_gives_the_scalar_bits() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let matrices: Vec<[[f64; 5]; 3]> = (0..203)
            .map(|i| {
                // Row 2 shrunk by up to 10⁶ in some: σ1/σ2 on both sides of 4.
                let g = [1.0, 1.0, 10f64.powi(-(i % 7))];
                std::array::from_fn(|r| std::array::from_fn(|_| rnd() * g[r]))
            })
            .collect();
        let want: Vec<[f64; 3]> = matrices
            .iter()
            .map(|m| crate::core::numerics::linalg::svd3::<f64, 5, false>(m).0)
            .collect();
        let mut ran = 0;
        for isa in Isa::ALL {
            let mut out = vec![[0.0; 3]; matrices.len()];
            if singular_values_on(isa, &matrices, &mut out) {
                ran += 1;
                for (o, w) in out.iter().zip(&want) {
                    assert_eq!(o.map(f64::to_bits), w.map(f64::to_bits), "{}", isa.name());
                }
            }
        }
        assert!(ran >= 1);
        let mut out = vec![[0.0; 3]; matrices.len()];
        singular_values(&matrices, &mut out);
        assert_eq!(out, want);
    }
}
