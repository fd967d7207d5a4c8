//! The 3-RPS task: `(z, roll, pitch)`. Each leg turns about a revolute
//! joint at its base, so leg i stays in the plane through `B_i` normal to
//! the joint's axis `a_i`: `f_i = (p + R b_i − B_i)·a_i = 0`. Given
//! `(z, roll, pitch)`, these three equations fix the parasitic `x`, `y`
//! and `yaw` (with `R = Rz(yaw)·Ry(pitch)·Rx(roll)` and `p = (x, y, z)`).
//!
//! They are solved per pose by Newton's method from `x = y = yaw = 0` (the
//! level pose's solution for a symmetric machine), a fixed budget of
//! [`NEWTON_STEPS`] steps in every lane, so the root found is the one
//! continuous with the level pose wherever Newton's basin reaches it. A
//! pose whose residual is then above [`TOLERANCE`] (relative to the
//! machine's size) or whose yaw is not within ±π/2 is not solved: NaN
//! results and its `solved` flag false.
//!
//! The task velocity is `e = (ż, roll̇, pitcḣ)`. With `u = (x, y, yaw)`,
//! `A = ∂f/∂u` and `B = ∂f/∂e`, the implicit function theorem gives
//! `u̇ = D ė`, `D = −A⁻¹ B`; so the twist per unit `e_k` is
//! `v = (D_xk, D_yk, δ_k0)` and `ω = δ_k1 E_roll + δ_k2 E_pitch + D_yaw,k e_z`
//! (`E` the angular velocity per unit angle rate): the columns of `G`.

use super::check_finite;
use crate::core::error::Result;
use crate::core::mechanism::place::{
    euler_rates, rotate, rotation, sin_cos, Angles, Coords, Placement, Task,
};
use crate::core::numerics::real::Pack;
use crate::core::numerics::square::inverse_pivoted;
use crate::core::numerics::vec3::{cross, dot, V3};

/// Coordinate names and units.
pub const NAMES: [&str; 3] = ["z", "roll", "pitch"];
/// Units of [`NAMES`].
pub const UNITS: [&str; 3] = ["m", "rad", "rad"];

/// Newton steps per pose (each lane runs all of them; converged lanes
/// stay put).
pub const NEWTON_STEPS: usize = 12;

/// A pose is solved when `max_i |f_i| <= TOLERANCE · size`, `size` the
/// machine's largest joint coordinate (at least 1 m).
pub const TOLERANCE: f64 = 1e-12;

/// The 3-RPS task: the legs' joints and the revolute axes.
#[derive(Debug, Clone, Copy)]
pub struct Rps3 {
    /// Base joints `B_i` (m), after any guide's position.
    pub base: [[f64; 3]; 3],
    /// Platform joints `b_i` (m, platform frame).
    pub platform: [[f64; 3]; 3],
    /// Unit revolute axes `a_i` (base frame).
    pub axes: [[f64; 3]; 3],
    /// `B_i · a_i`.
    offset: [f64; 3],
    /// The absolute tolerance on the residual (m).
    tolerance: f64,
}

impl Rps3 {
    /// The task of legs with these joints and (unit) axes.
    pub fn new(base: [[f64; 3]; 3], platform: [[f64; 3]; 3], axes: [[f64; 3]; 3]) -> Self {
        let mut offset = [0.0; 3];
        let mut size: f64 = 1.0;
        for i in 0..3 {
            offset[i] = dot(&base[i], &axes[i]);
            for k in 0..3 {
                size = size.max(base[i][k].abs()).max(platform[i][k].abs());
            }
        }
        Self {
            base,
            platform,
            axes,
            offset,
            tolerance: TOLERANCE * size,
        }
    }

    /// The residuals `f`, `A = ∂f/∂(x, y, yaw)` and `R b_i` at `u` for the
    /// given roll and pitch sines and cosines.
    #[inline(always)]
    fn residual<P: Pack>(&self, z: P, u: &[P; 3], t: &Angles<P>) -> Residual<P> {
        let r = rotation(t);
        let mut f = [P::splat(0.0); 3];
        let mut a = [[P::splat(0.0); 3]; 3];
        let mut rb = [[P::splat(0.0); 3]; 3];
        for i in 0..3 {
            let ax: V3<P> = [
                P::splat(self.axes[i][0]),
                P::splat(self.axes[i][1]),
                P::splat(self.axes[i][2]),
            ];
            let b: V3<P> = [
                P::splat(self.platform[i][0]),
                P::splat(self.platform[i][1]),
                P::splat(self.platform[i][2]),
            ];
            rb[i] = rotate(&r, &b);
            let q = [u[0] + rb[i][0], u[1] + rb[i][1], z + rb[i][2]];
            f[i] = dot(&q, &ax) - P::splat(self.offset[i]);
            // ∂(R b)/∂yaw = e_z × R b.
            a[i] = [ax[0], ax[1], ax[1] * rb[i][0] - ax[0] * rb[i][1]];
        }
        Residual { r, f, a, rb }
    }
}

struct Residual<P> {
    r: [[P; 3]; 3],
    f: [P; 3],
    a: [[P; 3]; 3],
    rb: [[P; 3]; 3],
}

impl Task<3> for Rps3 {
    const ANGLES: [bool; 3] = [false, true, true];

    fn check(&self, argument: &'static str, row: usize, e: &Coords<f64, 3>) -> Result<()> {
        check_finite(argument, row, &e.value)
    }

    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // indices name legs and components
    fn place<P: Pack>(&self, c: &Coords<P, 3>) -> Placement<P, 3> {
        let zero = P::splat(0.0);
        let e = &c.value;
        let z = e[0];
        let (sr, cr) = (c.sin[1], c.cos[1]);
        let (sp, cp) = (c.sin[2], c.cos[2]);
        let mut u = [zero; 3];
        for _ in 0..NEWTON_STEPS {
            let (sy, cy) = sin_cos(u[2]);
            let t = Angles {
                sr,
                cr,
                sp,
                cp,
                sy,
                cy,
            };
            let res = self.residual(z, &u, &t);
            let inv = inverse_pivoted(&res.a);
            for (x, row) in u.iter_mut().zip(&inv) {
                let step = row[0] * res.f[0] + row[1] * res.f[1] + row[2] * res.f[2];
                // A lane whose step is not finite keeps its value (and
                // fails the residual test below).
                *x = P::select(step.is_finite(), *x - step, *x);
            }
        }
        let (sy, cy) = sin_cos(u[2]);
        let t = Angles {
            sr,
            cr,
            sp,
            cp,
            sy,
            cy,
        };
        let res = self.residual(z, &u, &t);
        let tol = P::splat(self.tolerance);
        let mut solved = u[2].abs().lt(P::splat(std::f64::consts::FRAC_PI_2));
        for &f in &res.f {
            solved = solved & f.abs().le(tol);
        }
        // D = −A⁻¹ B, B = ∂f/∂(z, roll, pitch).
        let rates = euler_rates(&t);
        let mut b = [[zero; 3]; 3];
        for i in 0..3 {
            let ax: V3<P> = [
                P::splat(self.axes[i][0]),
                P::splat(self.axes[i][1]),
                P::splat(self.axes[i][2]),
            ];
            b[i][0] = ax[2];
            b[i][1] = dot(&cross(&rates[0], &res.rb[i]), &ax);
            b[i][2] = dot(&cross(&rates[1], &res.rb[i]), &ax);
        }
        let inv = inverse_pivoted(&res.a);
        let mut d = [[zero; 3]; 3];
        for (r, row) in d.iter_mut().enumerate() {
            for (k, x) in row.iter_mut().enumerate() {
                *x = -(inv[r][0] * b[0][k] + inv[r][1] * b[1][k] + inv[r][2] * b[2][k]);
            }
        }
        let mut g = [[zero; 3]; 6];
        for k in 0..3 {
            g[0][k] = d[0][k];
            g[1][k] = d[1][k];
            g[2][k] = if k == 0 { P::splat(1.0) } else { zero };
            for j in 0..3 {
                let roll = if k == 1 { rates[0][j] } else { zero };
                let pitch = if k == 2 { rates[1][j] } else { zero };
                g[3 + j][k] = roll + pitch + d[2][k] * rates[2][j];
            }
        }
        let nan = P::splat(f64::NAN);
        let keep = |x: P| P::select(solved, x, nan);
        let mut r = res.r;
        for x in r.iter_mut().flatten() {
            *x = keep(*x);
        }
        for x in g.iter_mut().flatten() {
            *x = keep(*x);
        }
        let p = [keep(u[0]), keep(u[1]), keep(z)];
        Placement {
            r,
            p,
            g,
            full: [p[0], p[1], p[2], keep(e[1]), keep(e[2]), keep(u[2])],
            solved,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::real::Lanes;

    fn symmetric(rb: f64, rp: f64) -> Rps3 {
        let mut base = [[0.0; 3]; 3];
        let mut platform = base;
        let mut axes = base;
        for i in 0..3 {
            let th = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
            let (s, c) = th.sin_cos();
            base[i] = [rb * c, rb * s, 0.0];
            platform[i] = [rp * c, rp * s, 0.0];
            axes[i] = [-s, c, 0.0];
        }
        Rps3::new(base, platform, axes)
    }

    fn place1(task: &Rps3, e: [f64; 3]) -> Placement<Lanes<1>, 3> {
        let c = Coords::of(e, &Rps3::ANGLES);
        task.place(&Coords {
            value: c.value.map(|x| Lanes([x])),
            sin: c.sin.map(|x| Lanes([x])),
            cos: c.cos.map(|x| Lanes([x])),
        })
    }

    /// The symmetric machine's closed form: `x = r/2 (R00 − R11)`,
    /// `y = −r/2 (R01 + R10)`, `tan yaw = sin(pitch) sin(roll) / (cos(pitch)
    /// + cos(roll))` (docs/model.md).
    #[test]
    fn symmetric_machine_matches_its_closed_form() {
        let rp = 0.35;
        let task = symmetric(0.6, rp);
        for &(z, roll, pitch) in &[(0.8, 0.1, -0.2), (0.5, -0.3, 0.25), (1.0, 0.0, 0.0)] {
            let pl = place1(&task, [z, roll, pitch]);
            assert!(pl.solved.lane(0));
            let yaw = (pitch.sin() * roll.sin()).atan2(pitch.cos() + roll.cos());
            let f = pl.full.map(|x| x.0[0]);
            assert!((f[5] - yaw).abs() < 1e-14, "{} {yaw}", f[5]);
            let r = pl.r.map(|row| row.map(|x| x.0[0]));
            assert!((f[0] - rp / 2.0 * (r[0][0] - r[1][1])).abs() < 1e-14);
            assert!((f[1] + rp / 2.0 * (r[0][1] + r[1][0])).abs() < 1e-14);
        }
    }

    /// `G` against central differences of the placement.
    #[test]
    #[allow(clippy::needless_range_loop)] // indices name rows and columns
    fn twist_basis_matches_finite_differences() {
        let task = symmetric(0.6, 0.35);
        let e0 = [0.8, 0.12, -0.17];
        let pl = place1(&task, e0);
        let h = 1e-6;
        for k in 0..3 {
            let (mut ep, mut em) = (e0, e0);
            ep[k] += h;
            em[k] -= h;
            let (a, b) = (place1(&task, ep), place1(&task, em));
            let ra = a.r.map(|row| row.map(|x| x.0[0]));
            let rm = b.r.map(|row| row.map(|x| x.0[0]));
            let r0 = pl.r.map(|row| row.map(|x| x.0[0]));
            // dR R^T = [ω]× for a change of 2h.
            let mut w = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    w[i][j] = (0..3)
                        .map(|l| (ra[i][l] - rm[i][l]) * r0[j][l])
                        .sum::<f64>()
                        / (2.0 * h);
                }
            }
            let omega = [w[2][1], w[0][2], w[1][0]];
            for j in 0..3 {
                let v = (a.p[j].0[0] - b.p[j].0[0]) / (2.0 * h);
                assert!((v - pl.g[j][k].0[0]).abs() < 1e-7, "v{j} e{k}");
                assert!((omega[j] - pl.g[3 + j][k].0[0]).abs() < 1e-7, "w{j} e{k}");
            }
        }
    }

    #[test]
    fn a_pose_newton_cannot_solve_is_nan_and_flagged() {
        let task = symmetric(0.6, 0.35);
        let pl = place1(&task, [0.8, f64::NAN, 0.0]);
        assert!(!pl.solved.lane(0));
        assert!(pl.g[0][0].0[0].is_nan());
    }
}
