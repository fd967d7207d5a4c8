//! The casing oscillator's task, "casing line": `(z, roll, pitch, yaw)`,
//! the height of the platform centre C and the angles of `R`, with C on the
//! casing line through the base origin along `n = R e_z`, `C = (z/n_z)·n`
//! (valid where `n_z > 0`). The task velocity is `e = (ż, ω)`, and
//! `v = d·ż + M·ω` with `M = −[C]× − d·c'ᵀ`, `c' = (C_y, −C_x, 0)`, and
//! `d = n/n_z` in the exact model (the derivative of C's definition) or
//! `d = e_z` in the paper's (docs/model.md), so `G = [[d, M], [0, I]]`.
//! The operations are the oscillator kernel's, in its order.

use super::check_finite;
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::mechanism::model::MAX_COORDINATE;
use crate::core::mechanism::place::{rotation, Angles, Placement, Task};
use crate::core::numerics::real::{Mask, Pack};

/// Coordinate names and units.
pub const NAMES: [&str; 4] = ["z", "roll", "pitch", "yaw"];
/// Units of [`NAMES`].
pub const UNITS: [&str; 4] = ["m", "rad", "rad", "rad"];

/// The velocity model of the casing line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LineModel {
    /// C stays on the casing line: the derivative of the inverse kinematics.
    #[default]
    Exact,
    /// The paper's `ẋ = z ωy − y ωz`, `ẏ = x ωz − z ωx`.
    Paper,
}

impl Choice for LineModel {
    const ARGUMENT: &'static str = "constraint";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("exact", LineModel::Exact), ("paper", LineModel::Paper)];
}

/// The casing-line task in one of its velocity models.
#[derive(Debug, Clone, Copy, Default)]
pub struct CasingLine {
    /// Exact or paper.
    pub model: LineModel,
}

impl Task<4> for CasingLine {
    fn check(&self, argument: &'static str, row: usize, e: &[f64; 4]) -> Result<()> {
        check_finite(argument, row, e)?;
        if e[0].abs() > MAX_COORDINATE {
            return Err(Error::OutOfRange {
                argument,
                index: 4 * row,
                value: e[0],
                limit: MAX_COORDINATE,
            });
        }
        let n_z = e[2].cos() * e[1].cos();
        if n_z <= 0.0 {
            return Err(Error::Tilted {
                argument,
                index: row,
                n_z,
            });
        }
        Ok(())
    }

    #[inline(always)]
    fn place<P: Pack>(&self, e: &[P; 4]) -> Placement<P, 4> {
        let t = Angles::of(e[1], e[2], e[3]);
        let r = rotation(&t);
        let n = [r[0][2], r[1][2], r[2][2]];
        let s = e[0] / n[2];
        let c = [s * n[0], s * n[1], s * n[2]];
        let zero = P::splat(0.0);
        let one = P::splat(1.0);
        let d = match self.model {
            LineModel::Exact => {
                let k = one / n[2];
                [n[0] * k, n[1] * k, one]
            }
            LineModel::Paper => [zero, zero, one],
        };
        let [cx, cy, cz] = c;
        let neg_cross = [[zero, cz, -cy], [-cz, zero, cx], [cy, -cx, zero]];
        let c_prime = [cy, -cx, zero];
        let mut g = [[zero; 4]; 6];
        for (row, (&dr, nc)) in g.iter_mut().zip(d.iter().zip(&neg_cross)) {
            row[0] = dr;
            for ((x, &a), &cp) in row[1..].iter_mut().zip(nc).zip(&c_prime) {
                *x = a - dr * cp;
            }
        }
        for k in 0..3 {
            g[3 + k][1 + k] = one;
        }
        Placement {
            r,
            p: c,
            g,
            full: [cx, cy, cz, e[1], e[2], e[3]],
            solved: <P::Mask as Mask>::splat(true),
        }
    }
}
