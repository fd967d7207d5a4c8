//! The per-pose kernels of [`force`](super::force) and
//! [`stiffness`](super::stiffness) over lanes `P` of poses, for a kernel
//! that has the task Jacobian in lanes already (the grid's native pass).
//!
//! Each performs the scalar kernel's IEEE operations in its order, lane by
//! lane, with masks where the scalar one branches (a lane that the scalar
//! loop would have left stays frozen), so every lane equals the scalar
//! kernel's result bit for bit (tested against it below).

use crate::core::numerics::real::{Mask, Real};

/// `x` is NaN, lane by lane.
#[inline(always)]
fn is_nan<P: Real>(x: P) -> P::Mask {
    !x.le(x)
}

/// [`force::capability`](super::force::capability) in lanes: `jv` the
/// `M × C` task Jacobian, `push`/`pull` the C limits, `d` the direction.
/// Returns `α` and the binding input as a float (−1 where none).
#[inline(always)]
pub fn capability<P: Real, const M: usize, const C: usize>(
    jv: &[[P; C]; M],
    push: &[f64],
    pull: &[f64],
    d: &[P; M],
) -> (P, P) {
    capability_of(&projections(jv, d), push, pull, false)
}

/// The input forces per unit generalised force along `d`: `c_j = Σ_i
/// J_v[i][j] d_i` (the scalar kernel's sums, in its order).
#[inline(always)]
pub fn projections<P: Real, const M: usize, const C: usize>(
    jv: &[[P; C]; M],
    d: &[P; M],
) -> [P; C] {
    let mut out = [P::splat(0.0); C];
    for (j, c) in out.iter_mut().enumerate() {
        for i in 0..M {
            *c = *c + jv[i][j] * d[i];
        }
    }
    out
}

/// [`capability`] from the [`projections`] `c` of the direction, or with
/// `negate` of its opposite (`−c`: the same bits as projecting `−d`, but
/// for the sign of a zero, which counts for neither sense). One division
/// per input: `select(c > 0, push, pull) / |c|` (the scalar kernel's
/// `push / c` or `pull / −c`, the same bits).
#[inline(always)]
pub fn capability_of<P: Real, const C: usize>(
    c: &[P; C],
    push: &[f64],
    pull: &[f64],
    negate: bool,
) -> (P, P) {
    let zero = P::splat(0.0);
    let mut alpha = P::splat(f64::INFINITY);
    let mut binding = P::splat(-1.0);
    let mut nan = <P::Mask as Mask>::splat(false);
    for (j, ((&c, &push), &pull)) in c.iter().zip(push).zip(pull).enumerate() {
        let (pos, neg) = if negate {
            (c.lt(zero), zero.lt(c))
        } else {
            (zero.lt(c), c.lt(zero))
        };
        let a = P::select(pos, P::splat(push), P::splat(pull)) / c.abs();
        nan = nan | is_nan(c);
        let better = (pos | neg) & a.lt(alpha) & !nan;
        alpha = P::select(better, a, alpha);
        binding = P::select(better, P::splat(j as f64), binding);
    }
    (
        P::select(nan, P::splat(f64::NAN), alpha),
        P::select(nan, P::splat(-1.0), binding),
    )
}

/// [`force::load_factor`](super::force::load_factor) in lanes (without the
/// forces): the largest share of a limit that holding `w` takes, and the
/// binding input as a float (−1 where none).
#[inline(always)]
pub fn load_factor<P: Real, const M: usize, const C: usize>(
    jv: &[[P; C]; M],
    push: &[f64],
    pull: &[f64],
    w: &[P; M],
) -> (P, P) {
    let zero = P::splat(0.0);
    let mut factor = zero;
    let mut binding = P::splat(-1.0);
    let mut nan = <P::Mask as Mask>::splat(false);
    for j in 0..C {
        let mut f = zero;
        for i in 0..M {
            f = f + jv[i][j] * w[i];
        }
        // ForceLimits::share: f / push (f > 0), −f / pull (f < 0), 0 (f = 0)
        let pos = zero.lt(f);
        let neg = f.lt(zero);
        let s = P::select(
            pos,
            f / P::splat(push[j]),
            P::select(neg, -f / P::splat(pull[j]), zero),
        );
        let s = P::select(is_nan(f), P::splat(f64::NAN), s);
        nan = nan | is_nan(s);
        let better = factor.lt(s) & !nan;
        factor = P::select(better, s, factor);
        binding = P::select(better, P::splat(j as f64), binding);
    }
    (
        P::select(nan, P::splat(f64::NAN), factor),
        P::select(nan, P::splat(-1.0), binding),
    )
}

/// [`stiffness::compliance`](super::stiffness::compliance) in lanes:
/// `J_v diag(1/k) J_vᵀ` (`inv_k` the C reciprocals).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // i, j name the matrix's rows and columns
pub fn compliance<P: Real, const M: usize, const C: usize>(
    jv: &[[P; C]; M],
    inv_k: &[f64],
) -> [[P; M]; M] {
    let mut out = [[P::splat(0.0); M]; M];
    for i in 0..M {
        for j in 0..=i {
            let s = compliance_entry(jv, inv_k, i, j);
            out[i][j] = s;
            out[j][i] = s;
        }
    }
    out
}

/// Entry `(i, j)` of [`compliance`] (the same bits either way round).
#[inline(always)]
fn compliance_entry<P: Real, const M: usize, const C: usize>(
    jv: &[[P; C]; M],
    inv_k: &[f64],
    i: usize,
    j: usize,
) -> P {
    let (i, j) = (i.max(j), i.min(j));
    let mut s = P::splat(0.0);
    for (t, &ik) in inv_k.iter().enumerate().take(C) {
        s = s + jv[i][t] * P::splat(ik) * jv[j][t];
    }
    s
}

/// The block of [`compliance`] at rows and columns `idx` (`K` of them),
/// without the rest.
#[inline(always)]
pub fn compliance_block<P: Real, const M: usize, const C: usize, const K: usize>(
    jv: &[[P; C]; M],
    inv_k: &[f64],
    idx: &[usize],
) -> [[P; K]; K] {
    let mut out = [[P::splat(0.0); K]; K];
    for (r, &i) in idx.iter().enumerate().take(K) {
        for (c, &j) in idx.iter().enumerate().take(r + 1) {
            let s = compliance_entry(jv, inv_k, i, j);
            out[r][c] = s;
            out[c][r] = s;
        }
    }
    out
}

/// [`small::largest_eigenvalue`](super::small::largest_eigenvalue) in
/// lanes: of the symmetric `a` restricted to `idx` (the kernel of
/// [`eigen`](super::eigen), bitwise the scalar one); NaN where it holds a
/// NaN.
#[inline(always)]
pub fn largest_eigenvalue<P: Real, const M: usize>(a: &[[P; M]; M], idx: &[usize]) -> P {
    super::eigen::largest_eigenvalue(a, idx)
}

#[cfg(test)]
mod tests {
    use super::super::force::{self, ForceLimits};
    use super::super::small;
    use super::super::stiffness;
    use super::super::Shape;
    use super::*;
    use crate::core::numerics::real::{Lanes, Pack};

    fn numbers(seed: u64, n: usize) -> Vec<f64> {
        let mut x = seed;
        (0..n)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    type L = Lanes<4>;

    fn lanes<const M: usize, const C: usize>(v: &[Vec<f64>]) -> [[L; C]; M] {
        let mut out = [[L::splat(0.0); C]; M];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                let mut a = [0.0; 4];
                for (lane, p) in v.iter().enumerate() {
                    a[lane] = p[i * C + j];
                }
                *x = L::load(&a);
            }
        }
        out
    }

    fn vector<const M: usize>(v: &[Vec<f64>]) -> [L; M] {
        let mut out = [L::splat(0.0); M];
        for (i, x) in out.iter_mut().enumerate() {
            let mut a = [0.0; 4];
            for (lane, p) in v.iter().enumerate() {
                a[lane] = p[i];
            }
            *x = L::load(&a);
        }
        out
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // lane and j index the scalar copies
    fn every_lane_is_the_scalar_kernel_bit_for_bit() {
        const M: usize = 4;
        const C: usize = 5;
        let shape = Shape { m: M, c: C };
        for seed in 1..120u64 {
            let mut jvs: Vec<Vec<f64>> = (0..4).map(|k| numbers(seed * 7 + k, M * C)).collect();
            // a NaN lane (a singular pose), and a lane with zero entries
            if seed % 5 == 0 {
                jvs[1][3] = f64::NAN;
            }
            if seed % 3 == 0 {
                for j in 0..C {
                    jvs[2][j] = 0.0;
                }
            }
            let ds: Vec<Vec<f64>> = (0..4).map(|k| numbers(seed * 13 + k, M)).collect();
            let lim = numbers(seed + 999, 2 * C);
            let push: Vec<f64> = lim[..C].iter().map(|x| 1.0 + x.abs()).collect();
            let pull: Vec<f64> = lim[C..].iter().map(|x| 0.5 + x.abs()).collect();
            let limits = ForceLimits::new(push.clone(), pull.clone()).unwrap();
            let k: Vec<f64> = lim.iter().take(C).map(|x| 2.0 + x).collect();
            let inv_k: Vec<f64> = k.iter().map(|x| 1.0 / x).collect();
            let jv = lanes::<M, C>(&jvs);
            let d = vector::<M>(&ds);
            let (a, b) = capability(&jv, &push, &pull, &d);
            let (lf, lb) = load_factor(&jv, &push, &pull, &d);
            let cm = compliance(&jv, &inv_k);
            let parts: [&[usize]; 3] = [&[0], &[1, 2, 3], &[0, 1, 2, 3]];
            let eig: Vec<L> = parts.iter().map(|p| largest_eigenvalue(&cm, p)).collect();
            for lane in 0..4 {
                let (sa, sb) = force::capability(&jvs[lane], shape, &limits, &ds[lane]);
                assert!(same(a.0[lane], sa), "{seed} {lane}: {} {sa}", a.0[lane]);
                assert_eq!(b.0[lane], f64::from(sb));
                let mut f = [0.0; C];
                let (sf, sfb) = force::load_factor(&jvs[lane], shape, &limits, &ds[lane], &mut f);
                assert!(same(lf.0[lane], sf), "{seed} {lane}: {} {sf}", lf.0[lane]);
                assert_eq!(lb.0[lane], f64::from(sfb));
                let mut c = [0.0; M * M];
                stiffness::compliance(&jvs[lane], shape, &inv_k, &mut c);
                for i in 0..M {
                    for j in 0..M {
                        assert!(same(cm[i][j].0[lane], c[i * M + j]));
                    }
                }
                for (p, e) in parts.iter().zip(&eig) {
                    let want = small::largest_eigenvalue(&c, M, p);
                    assert!(
                        same(e.0[lane], want),
                        "{seed} {lane} {p:?}: {} {want}",
                        e.0[lane]
                    );
                }
            }
        }
    }
}
