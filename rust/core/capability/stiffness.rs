//! Task compliance and stiffness (module docs): with axial stiffnesses
//! `k_j` (N/m) of the inputs, a load `w` on the task displaces it by
//! `δe = C w`, `C = J_v diag(1/k) J_vᵀ` (M × M, any C ≥ M inputs), and the
//! task stiffness is `K = C⁻¹`.
//!
//! The smallest stiffness of a part (a set `S` of task coordinates, say the
//! rotations) is the least `1 / (dᵀ C d)` over unit loads `d` in `S` (the
//! other load components zero): `1 / λ_max(C_SS)`.

use rayon::prelude::*;

use super::small::{largest_eigenvalue, spd_inverse};
use super::{check_finite, check_values, Shape, CHUNK};
use crate::core::error::{Error, Result};

/// `C = J_v diag(1/k) J_vᵀ` into `out` (`m × m`, row-major).
pub fn compliance(jv: &[f64], shape: Shape, inv_k: &[f64], out: &mut [f64]) {
    let (m, c) = (shape.m, shape.c);
    for i in 0..m {
        for j in 0..=i {
            let mut s = 0.0;
            for (t, ik) in inv_k.iter().enumerate().take(c) {
                s += jv[i * c + t] * ik * jv[j * c + t];
            }
            out[i * m + j] = s;
            out[j * m + i] = s;
        }
    }
}

/// `dᵀ C d / dᵀ d`: the displacement along `d` per unit load along `d`.
pub fn compliance_along(cm: &[f64], m: usize, d: &[f64]) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..m {
        den += d[i] * d[i];
        for j in 0..m {
            num += d[i] * cm[i * m + j] * d[j];
        }
    }
    num / den
}

/// The outputs of [`stiffness_batch`], each with one entry (or block) per pose.
pub struct StiffnessBuffers<'a> {
    /// `C`, `m × m` per pose.
    pub compliance: &'a mut [f64],
    /// `K = C⁻¹`, `m × m` per pose (NaN where `C` is not positive definite).
    pub stiffness: &'a mut [f64],
    /// The smallest stiffness of each part, `parts.len()` per pose.
    pub smallest: &'a mut [f64],
    /// With directions: `dᵀ C d / dᵀ d`, one per pose.
    pub along: Option<&'a mut [f64]>,
}

/// The compliance, the stiffness and the smallest stiffness per part at
/// every pose (`jv` as in the force batches, `k` the inputs' stiffnesses,
/// `parts` sets of task coordinate indices), and with `directions` (one
/// `m`-vector per pose, not zero) the compliance along each.
pub fn stiffness_batch(
    jv: &[f64],
    m: usize,
    c: usize,
    k: &[f64],
    parts: &[Vec<usize>],
    directions: Option<&[f64]>,
    out: StiffnessBuffers<'_>,
) -> Result<()> {
    let (shape, poses) = Shape::checked(m, c, jv)?;
    check_values("stiffness", k, c, 0.0, true)?;
    if parts.is_empty() {
        return Err(Error::Invalid {
            argument: "parts",
            message: "at least one part is needed".into(),
        });
    }
    for part in parts {
        if part.is_empty() || part.iter().any(|&i| i >= m) {
            return Err(Error::Invalid {
                argument: "parts",
                message: format!("{part:?} is not a set of task coordinates below {m}"),
            });
        }
    }
    if let Some(d) = directions {
        if d.len() != poses * m {
            return Err(Error::Shape {
                argument: "direction",
                expected: format!("{poses} poses of {m} values"),
                got: d.len().to_string(),
            });
        }
        check_finite("direction", d)?;
        if let Some(p) = d.chunks(m).position(|r| r.iter().all(|&x| x == 0.0)) {
            return Err(Error::Invalid {
                argument: "direction",
                message: format!("direction [{p}] is zero"),
            });
        }
    }
    let np = parts.len();
    let sizes = [
        out.compliance.len(),
        out.stiffness.len(),
        out.smallest.len(),
    ];
    let along_ok = match (&out.along, directions) {
        (Some(a), Some(_)) => a.len() == poses,
        (None, None) => true,
        _ => false,
    };
    if sizes != [poses * m * m, poses * m * m, poses * np] || !along_ok {
        return Err(Error::Shape {
            argument: "out",
            expected: format!("{poses} poses"),
            got: "another size".into(),
        });
    }
    let inv_k: Vec<f64> = k.iter().map(|x| 1.0 / x).collect();
    let mm = m * m;
    // without directions, a scratch buffer keeps one chunking for every output
    let mut scratch: Vec<f64>;
    let along = match out.along {
        Some(a) => a,
        None => {
            scratch = vec![0.0; poses];
            &mut scratch[..]
        }
    };
    out.compliance
        .par_chunks_mut(CHUNK * mm)
        .zip(out.stiffness.par_chunks_mut(CHUNK * mm))
        .zip(out.smallest.par_chunks_mut(CHUNK * np))
        .zip(along.par_chunks_mut(CHUNK))
        .enumerate()
        .for_each(|(kc, (((cm, km), sm), al))| {
            let rows = cm.len() / mm;
            for r in 0..rows {
                let p = kc * CHUNK + r;
                let j = &jv[p * shape.size()..(p + 1) * shape.size()];
                let cr = &mut cm[r * mm..(r + 1) * mm];
                compliance(j, shape, &inv_k, cr);
                spd_inverse(cr, m, &mut km[r * mm..(r + 1) * mm]);
                for (q, part) in parts.iter().enumerate() {
                    sm[r * np + q] = 1.0 / largest_eigenvalue(cr, m, part);
                }
                if let Some(d) = directions {
                    al[r] = compliance_along(cr, m, &d[p * m..(p + 1) * m]);
                }
            }
        });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagonal_machine() {
        // e = diag(2, 1) q̇ with k = (4, 10): C = diag(4/4, 1/10)
        let jv = [2.0, 0.0, 0.0, 1.0];
        let (mut cm, mut km, mut sm, mut al) = ([0.0; 4], [0.0; 4], [0.0; 2], [0.0; 1]);
        let out = StiffnessBuffers {
            compliance: &mut cm,
            stiffness: &mut km,
            smallest: &mut sm,
            along: Some(&mut al),
        };
        let parts = [vec![0], vec![0, 1]];
        stiffness_batch(&jv, 2, 2, &[4.0, 10.0], &parts, Some(&[1.0, 1.0]), out).unwrap();
        assert_eq!(cm, [1.0, 0.0, 0.0, 0.1]);
        let want = [1.0, 0.0, 0.0, 10.0];
        assert!(km
            .iter()
            .zip(want)
            .all(|(a, b)| (a - b).abs() <= 1e-14 * b.abs()));
        assert_eq!(sm, [1.0, 1.0]);
        // C = [[1, 0.5], [0.5, 1]] has eigenvalues 0.5 and 1.5
        let jv = [1.0, 0.0, 0.5, 0.75_f64.sqrt()];
        let (mut cm, mut km, mut sm) = ([0.0; 4], [0.0; 4], [0.0; 1]);
        let out = StiffnessBuffers {
            compliance: &mut cm,
            stiffness: &mut km,
            smallest: &mut sm,
            along: None,
        };
        stiffness_batch(&jv, 2, 2, &[1.0, 1.0], &[vec![0, 1]], None, out).unwrap();
        assert!((sm[0] - 1.0 / 1.5).abs() < 1e-15, "{sm:?}");
        assert!((al[0] - 0.55).abs() < 1e-15);
    }

    #[test]
    fn bad_arguments() {
        let jv = [2.0, 0.0, 0.0, 1.0];
        let (mut cm, mut km, mut sm) = ([0.0; 4], [0.0; 4], [0.0; 1]);
        let mut run = |k: &[f64], parts: &[Vec<usize>], d: Option<&[f64]>| {
            let out = StiffnessBuffers {
                compliance: &mut cm,
                stiffness: &mut km,
                smallest: &mut sm,
                along: None,
            };
            stiffness_batch(&jv, 2, 2, k, parts, d, out)
        };
        assert!(run(&[0.0, 1.0], &[vec![0]], None).is_err());
        assert!(run(&[1.0, 1.0], &[vec![2]], None).is_err());
        assert!(run(&[1.0, 1.0], &[vec![0]], Some(&[0.0, 0.0])).is_err());
        assert!(run(&[1.0, 1.0], &[], None).is_err());
        assert!(run(&[1.0, 1.0], &[vec![0]], None).is_ok());
    }
}
