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
use crate::core::mechanism::place::{rotation, Angles, Coords, Placement, Task};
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
    const ANGLES: [bool; 4] = [false, true, true, true];

    fn check(&self, argument: &'static str, row: usize, c: &Coords<f64, 4>) -> Result<()> {
        let e = &c.value;
        check_finite(argument, row, e)?;
        if e[0].abs() > MAX_COORDINATE {
            return Err(Error::OutOfRange {
                argument,
                index: 4 * row,
                value: e[0],
                limit: MAX_COORDINATE,
            });
        }
        let n_z = c.cos[2] * c.cos[1];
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
    fn place<P: Pack>(&self, coords: &Coords<P, 4>) -> Placement<P, 4> {
        let e = &coords.value;
        let t = Angles::at(coords, 1, 2, 3);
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

    /// Row i: `[l_i·d, l_iᵀM + (R b_i × l_i)ᵀ]` (`G`'s zeros and ones
    /// skipped).
    #[inline(always)]
    fn j_omega<P: Pack>(&self, j_b: &[[P; 6]; 4], pl: &Placement<P, 4>) -> [[P; 4]; 4] {
        let g = &pl.g;
        let mut j = [[P::splat(0.0); 4]; 4];
        for (row, b) in j.iter_mut().zip(j_b) {
            row[0] = b[0] * g[0][0] + b[1] * g[1][0] + b[2] * g[2][0];
            for k in 0..3 {
                row[k + 1] =
                    b[0] * g[0][k + 1] + b[1] * g[1][k + 1] + b[2] * g[2][k + 1] + b[3 + k];
            }
        }
        j
    }

    /// `J_T = d ⊗ J[0] + M·J[1..4]`, `J_R = J[1..4]`.
    #[inline(always)]
    fn g_rows<P: Pack, const C: usize>(
        &self,
        pl: &Placement<P, 4>,
        first: usize,
        j: &[[P; C]; 4],
    ) -> [[P; C]; 3] {
        if first == 3 {
            return [j[1], j[2], j[3]];
        }
        let g = &pl.g;
        let mut out = [[P::splat(0.0); C]; 3];
        for (r, row) in out.iter_mut().enumerate() {
            let gr = &g[first + r];
            for (c, x) in row.iter_mut().enumerate() {
                *x = gr[0] * j[0][c] + gr[1] * j[1][c] + gr[2] * j[2][c] + gr[3] * j[3][c];
            }
        }
        out
    }
}
