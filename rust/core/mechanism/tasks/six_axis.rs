//! The six-axis task of a Stewart–Gough hexapod: `(x, y, z, roll, pitch,
//! yaw)`, the platform origin's position and the fixed-axis angles of
//! `R = Rz(yaw)·Ry(pitch)·Rx(roll)`. The task velocity is the twist itself,
//! `e = (v, ω)` with `v` the velocity of the platform origin, so `G = I`.

use super::check_finite;
use crate::core::error::Result;
use crate::core::mechanism::place::{rotation, Angles, Coords, Placement, Task};
use crate::core::numerics::real::{Mask, Pack};

/// The hexapod's task (no parameters).
#[derive(Debug, Clone, Copy, Default)]
pub struct SixAxis;

/// Coordinate names and units.
pub const NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];
/// Units of [`NAMES`].
pub const UNITS: [&str; 6] = ["m", "m", "m", "rad", "rad", "rad"];

impl Task<6> for SixAxis {
    const ANGLES: [bool; 6] = [false, false, false, true, true, true];

    fn check(&self, argument: &'static str, row: usize, e: &Coords<f64, 6>) -> Result<()> {
        check_finite(argument, row, &e.value)
    }

    #[inline(always)]
    fn place<P: Pack>(&self, c: &Coords<P, 6>) -> Placement<P, 6> {
        let e = &c.value;
        let t = Angles::at(c, 3, 4, 5);
        let mut g = [[P::splat(0.0); 6]; 6];
        for (k, row) in g.iter_mut().enumerate() {
            row[k] = P::splat(1.0);
        }
        Placement {
            r: rotation(&t),
            p: [e[0], e[1], e[2]],
            g,
            full: *e,
            solved: <P::Mask as Mask>::splat(true),
        }
    }

    /// `J_ω = J_b`: `G = I`, so the product is skipped (its terms are
    /// exact zeros and ones; it would change at most the sign of a zero).
    #[inline(always)]
    fn j_omega<P: Pack>(&self, j_b: &[[P; 6]; 6], _pl: &Placement<P, 6>) -> [[P; 6]; 6] {
        *j_b
    }

    /// Rows `first..first + 3` of `J` itself (`G = I`).
    #[inline(always)]
    fn g_rows<P: Pack, const C: usize>(
        &self,
        _pl: &Placement<P, 6>,
        first: usize,
        j: &[[P; C]; 6],
    ) -> [[P; C]; 3] {
        [j[first], j[first + 1], j[first + 2]]
    }
}
