//! Force capability and load factors (module docs): input forces
//! `f = J_vᵀ w` within `−pull ≤ f ≤ push`.

use rayon::prelude::*;

use super::{check_finite, check_values, Shape, CHUNK};
use crate::core::error::{Error, Result};

/// Per input, the largest push (extending) and pull (retracting) force
/// magnitudes (N), each at least 0.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceLimits {
    push: Vec<f64>,
    pull: Vec<f64>,
}

impl ForceLimits {
    /// Checks that both are `c` finite values at least 0; errors name
    /// `max_force`.
    pub fn new(push: Vec<f64>, pull: Vec<f64>) -> Result<Self> {
        check_values("max_force", &push, push.len(), 0.0, false)?;
        check_values("max_force", &pull, push.len(), 0.0, false)?;
        Ok(Self { push, pull })
    }

    /// The number of inputs C.
    pub fn len(&self) -> usize {
        self.push.len()
    }

    /// True when there is no input.
    pub fn is_empty(&self) -> bool {
        self.push.is_empty()
    }

    fn check(&self, shape: Shape) -> Result<()> {
        if self.len() != shape.c {
            return Err(Error::Shape {
                argument: "max_force",
                expected: format!("{} inputs (the Jacobian's columns)", shape.c),
                got: self.len().to_string(),
            });
        }
        Ok(())
    }

    /// The share of input `j`'s limit that force `f` takes: `f / push`
    /// for `f > 0`, `−f / pull` for `f < 0`, 0 for `f = 0` (inf when the
    /// limit of that sense is 0).
    pub fn share(&self, j: usize, f: f64) -> f64 {
        if f > 0.0 {
            f / self.push[j]
        } else if f < 0.0 {
            -f / self.pull[j]
        } else if f == 0.0 {
            0.0
        } else {
            f64::NAN
        }
    }
}

/// `out[j] = Σ_i jv[i][j] w[i]`: the input forces that hold `w`.
pub fn input_forces(jv: &[f64], shape: Shape, w: &[f64], out: &mut [f64]) {
    for (j, o) in out.iter_mut().enumerate().take(shape.c) {
        let mut s = 0.0;
        for (i, wi) in w.iter().enumerate().take(shape.m) {
            s += jv[i * shape.c + j] * wi;
        }
        *o = s;
    }
}

/// The largest `α >= 0` for which `α d` is held within the limits, and the
/// input that binds (−1 when none is loaded, `α` then infinite). NaN and
/// −1 where `jv` holds a NaN.
pub fn capability(jv: &[f64], shape: Shape, limits: &ForceLimits, d: &[f64]) -> (f64, i32) {
    let mut c = [0.0; super::MAX_DIM];
    input_forces(jv, shape, d, &mut c);
    let mut alpha = f64::INFINITY;
    let mut binding = -1;
    for (j, &cj) in c.iter().enumerate().take(shape.c) {
        let a = if cj > 0.0 {
            limits.push[j] / cj
        } else if cj < 0.0 {
            limits.pull[j] / -cj
        } else if cj == 0.0 {
            continue;
        } else {
            return (f64::NAN, -1);
        };
        if a < alpha {
            alpha = a;
            binding = j as i32;
        }
    }
    (alpha, binding)
}

/// The largest share of any input's limit that holding `w` takes (≤ 1: the
/// machine holds it), and that input (−1 when no input is loaded); the
/// input forces into `forces`. NaN and −1 where `jv` holds a NaN.
pub fn load_factor(
    jv: &[f64],
    shape: Shape,
    limits: &ForceLimits,
    w: &[f64],
    forces: &mut [f64],
) -> (f64, i32) {
    input_forces(jv, shape, w, forces);
    let mut factor = 0.0;
    let mut binding = -1;
    for (j, &f) in forces.iter().enumerate().take(shape.c) {
        let s = limits.share(j, f);
        if s.is_nan() {
            return (f64::NAN, -1);
        }
        if s > factor {
            factor = s;
            binding = j as i32;
        }
    }
    (factor, binding)
}

fn check_rows(argument: &'static str, v: &[f64], poses: usize, m: usize) -> Result<()> {
    if v.len() != poses * m {
        return Err(Error::Shape {
            argument,
            expected: format!("{poses} poses of {m} values"),
            got: v.len().to_string(),
        });
    }
    check_finite(argument, v)
}

/// [`capability`] at every pose: `jv` holds the poses' Jacobians (each
/// `m × c`, row-major), `directions` one `m`-vector per pose; into `alpha`
/// and `binding` (one per pose). Errors name `direction`.
pub fn capability_batch(
    jv: &[f64],
    m: usize,
    c: usize,
    limits: &ForceLimits,
    directions: &[f64],
    alpha: &mut [f64],
    binding: &mut [i32],
) -> Result<()> {
    let (shape, poses) = Shape::checked(m, c, jv)?;
    limits.check(shape)?;
    check_rows("direction", directions, poses, m)?;
    if alpha.len() != poses || binding.len() != poses {
        return Err(out_shape(poses));
    }
    alpha
        .par_chunks_mut(CHUNK)
        .zip(binding.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(k, (a, b))| {
            for (r, (a, b)) in a.iter_mut().zip(b.iter_mut()).enumerate() {
                let p = k * CHUNK + r;
                let j = &jv[p * shape.size()..(p + 1) * shape.size()];
                (*a, *b) = capability(j, shape, limits, &directions[p * m..(p + 1) * m]);
            }
        });
    Ok(())
}

/// [`load_factor`] at every pose (`wrenches` one `m`-vector per pose), into
/// `factor`, `binding` and `forces` (`c` per pose). Errors name `wrench`.
#[allow(clippy::too_many_arguments)]
pub fn load_factor_batch(
    jv: &[f64],
    m: usize,
    c: usize,
    limits: &ForceLimits,
    wrenches: &[f64],
    factor: &mut [f64],
    binding: &mut [i32],
    forces: &mut [f64],
) -> Result<()> {
    let (shape, poses) = Shape::checked(m, c, jv)?;
    limits.check(shape)?;
    check_rows("wrench", wrenches, poses, m)?;
    if factor.len() != poses || binding.len() != poses || forces.len() != poses * c {
        return Err(out_shape(poses));
    }
    factor
        .par_chunks_mut(CHUNK)
        .zip(binding.par_chunks_mut(CHUNK))
        .zip(forces.par_chunks_mut(CHUNK * c))
        .enumerate()
        .for_each(|(k, ((fa, b), fo))| {
            for (r, (fa, b)) in fa.iter_mut().zip(b.iter_mut()).enumerate() {
                let p = k * CHUNK + r;
                let j = &jv[p * shape.size()..(p + 1) * shape.size()];
                let w = &wrenches[p * m..(p + 1) * m];
                (*fa, *b) = load_factor(j, shape, limits, w, &mut fo[r * c..(r + 1) * c]);
            }
        });
    Ok(())
}

fn out_shape(poses: usize) -> Error {
    Error::Shape {
        argument: "out",
        expected: format!("{poses} poses"),
        got: "another size".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> ForceLimits {
        ForceLimits::new(vec![10.0, 20.0], vec![5.0, 8.0]).unwrap()
    }

    #[test]
    fn capability_of_a_diagonal_machine() {
        // e = diag(2, 1) q̇: f = J_vᵀ w = (2 w0, w1)
        let jv = [2.0, 0.0, 0.0, 1.0];
        let s = Shape { m: 2, c: 2 };
        assert_eq!(capability(&jv, s, &limits(), &[1.0, 0.0]), (5.0, 0));
        assert_eq!(capability(&jv, s, &limits(), &[-1.0, 0.0]), (2.5, 0));
        assert_eq!(capability(&jv, s, &limits(), &[0.0, 1.0]), (20.0, 1));
        assert_eq!(capability(&jv, s, &limits(), &[1.0, -1.0]), (5.0, 0));
        assert_eq!(
            capability(&jv, s, &limits(), &[0.0, 0.0]),
            (f64::INFINITY, -1)
        );
        let nan = [f64::NAN; 4];
        let (a, b) = capability(&nan, s, &limits(), &[1.0, 0.0]);
        assert!(a.is_nan() && b == -1);
    }

    #[test]
    fn load_factor_of_a_diagonal_machine() {
        let jv = [2.0, 0.0, 0.0, 1.0];
        let s = Shape { m: 2, c: 2 };
        let mut f = [0.0; 2];
        assert_eq!(
            load_factor(&jv, s, &limits(), &[2.0, -4.0], &mut f),
            (0.5, 1)
        );
        assert_eq!(f, [4.0, -4.0]);
        assert_eq!(
            load_factor(&jv, s, &limits(), &[0.0, 0.0], &mut f),
            (0.0, -1)
        );
    }

    /// A small deterministic generator (xorshift) for the property test.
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

    #[test]
    fn the_capability_takes_the_binding_input_to_its_limit_exactly() {
        // for random 4x5 Jacobians, limits and directions: the load alpha d
        // has load factor 1, bound by the same input, and no input is past
        // its limit
        for seed in 1..200u64 {
            let v = numbers(seed, 20 + 10 + 4);
            let shape = Shape { m: 4, c: 5 };
            let push: Vec<f64> = v[20..25].iter().map(|x| 1.0 + x.abs()).collect();
            let pull: Vec<f64> = v[25..30].iter().map(|x| 0.5 + x.abs()).collect();
            let lim = ForceLimits::new(push.clone(), pull.clone()).unwrap();
            let d = &v[30..34];
            let (alpha, b) = capability(&v[..20], shape, &lim, d);
            assert!(alpha.is_finite() && alpha >= 0.0 && b >= 0);
            let w: Vec<f64> = d.iter().map(|x| alpha * x).collect();
            let mut f = [0.0; 5];
            let (factor, b2) = load_factor(&v[..20], shape, &lim, &w, &mut f);
            assert!((factor - 1.0).abs() < 1e-12, "{factor}");
            assert_eq!(b, b2);
            for j in 0..5 {
                assert!(f[j] <= push[j] * (1.0 + 1e-12) && -f[j] <= pull[j] * (1.0 + 1e-12));
            }
        }
    }

    #[test]
    fn batches_check_their_arguments() {
        let l = limits();
        let mut a = [0.0; 1];
        let mut b = [0; 1];
        let jv = [2.0, 0.0, 0.0, 1.0];
        assert!(capability_batch(&jv, 2, 2, &l, &[1.0, f64::NAN], &mut a, &mut b).is_err());
        assert!(capability_batch(&jv, 2, 3, &l, &[1.0, 0.0], &mut a, &mut b).is_err());
        assert!(capability_batch(&jv, 0, 2, &l, &[], &mut a, &mut b).is_err());
        capability_batch(&jv, 2, 2, &l, &[1.0, 0.0], &mut a, &mut b).unwrap();
        assert_eq!((a[0], b[0]), (5.0, 0));
        assert!(ForceLimits::new(vec![-1.0], vec![1.0]).is_err());
        assert!(ForceLimits::new(vec![1.0], vec![1.0, 2.0]).is_err());
    }
}
