//! The six-axis parallel-drive arm (the paper's Fig. 4, section 4 and
//! appendix A1–A2): the 3-DOF arm plus wrist links 6, 7 and 8, with the
//! dynamics summed over the links from their kinematics.
//!
//! # The wrist, in the convention of docs/parallel_drive.md
//!
//! Vectors are in the frame that turns with q1: `(radial, tangential,
//! vertical)`, `e_θ = (0, 1, 0)` the direction a point moves when q1 grows
//! and `e_n = −e_θ` the normal of the arm plane (the axis of joints 2, 3, 4;
//! a positive turn about `e_n` takes radial towards vertical).
//!
//! - Link 5 ends at `R = Q − a5 u3` (it points along `−u3`).
//! - Link 6 starts at R and turns in the arm plane by q4 relative to link 5:
//!   `u6 = −(cos φ, 0, sin φ)` with `φ = q3 + q4` (so `u6 = −u3` at q4 = 0).
//!   The paper's angle of link 6 is `θ4 − θ3` because its θ3 is `π − q3`:
//!   the one substitution that turns the paper's (6) and (7) into this
//!   convention also turns its (A1) and (A2) into this model. Centre of mass
//!   at `R + ρ6 u6`; principal axes `(u6, e_n, w6)`, `w6 = ∂u6/∂φ`.
//! - Joint 5 turns link 7 about `w6`, link 6's in-plane transverse axis
//!   (A1's `I7t1 (C_{4−3} θ̇1 + θ̇5)²` is the rate about that axis):
//!   `u7 = cos q5 u6 + sin q5 e_θ`. Link 7's joint sits at the end of link 6,
//!   `R + a6 u6`; its centre of mass at `R + a6 u6 + ρ7 u7`; principal axes
//!   `(u7, w6, u7 × w6)`.
//! - Joint 6 turns link 8 about `u7`. Link 8 starts at the end of link 7,
//!   `R + a6 u6 + a7 u7`, and lies along `u7`: centre of mass at
//!   `R + a6 u6 + (a7 + ρ8) u7`; its transverse principal axes turn with q6.
//!
//! The wrist moments are about each link's centre of mass.

use nalgebra::{Matrix6, Vector6};

use super::forward::Terms;
use super::params::{Link, Params};
use super::wide::{Tangent, Wide};
use crate::core::numerics::dual::{Angle, Dual};
use crate::core::numerics::real::Real;
use crate::core::numerics::vec3::{add, cross, dot, scale, V3};

/// Degrees of freedom of the six-axis arm.
pub const DOF6: usize = 6;

/// One rigid body of the model at one configuration. Columns of the
/// Jacobians are joints 1–6; only those in `cols` can be non-zero.
struct Body<T> {
    /// Mass in the translational kinetic energy: zero for links 2 and 3,
    /// whose kinetic energy is rotation about O with moments about O.
    kinetic_mass: f64,
    /// Mass whose weight acts at `x`.
    mass: f64,
    /// Principal moments `(I_a, I_t1, I_t2)` about `axes`.
    inertia: [f64; 3],
    /// Joints that move the body.
    cols: &'static [usize],
    /// Centre of mass.
    x: V3<T>,
    /// Centre-of-mass velocity per unit joint rate (inertial velocity,
    /// components in the turning frame).
    jv: [V3<T>; DOF6],
    /// Principal axes (along, joint, transverse).
    axes: [V3<T>; 3],
    /// Angular velocity per unit joint rate.
    jw: [V3<T>; DOF6],
}

impl<T: Real> Body<T> {
    /// A body of link `l` (its weight acting at `x`); `kinetic`: its mass
    /// translates (false for links 2 and 3, whose kinetic energy is rotation
    /// about O). `jv[0]` is set here: the velocity of `x` per unit q̇1.
    #[inline(always)]
    fn new(
        kinetic: bool,
        l: &Link,
        cols: &'static [usize],
        x: V3<T>,
        mut jv: [V3<T>; DOF6],
        axes: [V3<T>; 3],
        jw: [V3<T>; DOF6],
    ) -> Self {
        jv[0] = swing(x);
        Body {
            kinetic_mass: if kinetic { l.m } else { 0.0 },
            mass: l.m,
            inertia: [l.ia, l.it1, l.it2],
            cols,
            x,
            jv,
            axes,
            jw,
        }
    }
}

/// The end R of link 5 and its velocity per unit q̇2 and q̇3.
struct Wrist<T> {
    r: V3<T>,
    r2: V3<T>,
    r3: V3<T>,
}

impl<T: Real> Wrist<T> {
    /// The point `R + s u6 + t u7` (s, t constant).
    #[inline(always)]
    fn x(&self, f: &Frames<T>, s: f64, t: f64) -> V3<T> {
        add(
            add(self.r, scale(T::splat(s), f.u6)),
            scale(T::splat(t), f.u7),
        )
    }

    /// The velocity of `R + s u6 + t u7` per unit joint rate (but q̇1).
    #[inline(always)]
    fn jv(&self, f: &Frames<T>, s: f64, t: f64) -> [V3<T>; DOF6] {
        let zero = constant([0.0; 3]);
        let along = scale(T::splat(s) + T::splat(t) * f.c5, f.w6);
        [
            zero,
            self.r2,
            add(self.r3, along),
            along,
            scale(T::splat(t), f.v7),
            zero,
        ]
    }
}

/// The unit vectors of the arm at one configuration.
struct Frames<T> {
    u2: V3<T>,
    u2d: V3<T>,
    u3: V3<T>,
    u3d: V3<T>,
    u6: V3<T>,
    w6: V3<T>,
    u7: V3<T>,
    v7: V3<T>,
    t7: V3<T>,
    b1: V3<T>,
    b2: V3<T>,
    c5: T,
}

#[inline(always)]
fn constant<T: Real>(v: [f64; 3]) -> V3<T> {
    v.map(T::splat)
}

/// `e_z × x`: the velocity of x per unit q̇1.
#[inline(always)]
fn swing<T: Real>(x: V3<T>) -> V3<T> {
    [-x[1], x[0], T::splat(0.0)]
}

impl<T: Angle> Frames<T> {
    #[inline(always)]
    fn of(q: &[T; DOF6]) -> Self {
        let z = T::splat(0.0);
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (sp, cp) = (q[2] + q[3]).sin_cos();
        let (s5, c5) = q[4].sin_cos();
        let (s6, c6) = q[5].sin_cos();
        let u6 = [-cp, z, -sp];
        let w6 = [sp, z, -cp];
        let u7 = [c5 * u6[0], s5, c5 * u6[2]];
        let t7 = cross(&u7, &w6);
        Frames {
            u2: [s2, z, c2],
            u2d: [c2, z, -s2],
            u3: [c3, z, s3],
            u3d: [-s3, z, c3],
            u6,
            w6,
            u7,
            v7: [-s5 * u6[0], c5, -s5 * u6[2]],
            t7,
            b1: add(scale(c6, w6), scale(s6, t7)),
            b2: add(scale(c6, t7), scale(-s6, w6)),
            c5,
        }
    }
}

/// The six-axis arm: validated parameters of links 2–8.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SixAxisArm {
    params: Params<7>,
}

impl SixAxisArm {
    /// The arm of `params` (links 2–8).
    pub const fn new(params: Params<7>) -> Self {
        SixAxisArm { params }
    }

    /// The parameters.
    pub const fn params(&self) -> &Params<7> {
        &self.params
    }

    /// Links 2–8 at configuration `q`.
    #[inline(always)]
    fn bodies<T: Angle>(&self, q: &[T; DOF6]) -> [Body<T>; 7] {
        let f = Frames::of(q);
        let p = &self.params;
        let k = T::splat;
        let zero = constant([0.0; 3]);
        let e_z = constant([0.0, 0.0, 1.0]);
        let e_theta = constant([0.0, 1.0, 0.0]);
        let e_n = constant([0.0, -1.0, 0.0]);
        let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
        let (l6, l7, l8) = (p.link(6), p.link(7), p.link(8));
        // Links turning with u2 (2 and 4) and with u3 (3 and 5).
        let jw2 = [e_z, e_theta, zero, zero, zero, zero];
        let jw3 = [e_z, zero, e_n, zero, zero, zero];
        let axes2 = [f.u2, e_n, f.u2d];
        let axes3 = [f.u3, e_n, f.u3d];
        // The end of link 5 and its velocity per unit q̇2, q̇3.
        let wrist = Wrist {
            r: add(scale(k(l2.a), f.u2), scale(k(-l5.a), f.u3)),
            r2: scale(k(l2.a), f.u2d),
            r3: scale(k(-l5.a), f.u3d),
        };
        // The wrist: links 6, 7, 8 turn with φ = q3 + q4 about e_n.
        let jw6 = [e_z, zero, e_n, e_n, zero, zero];
        let jw7 = [e_z, zero, e_n, e_n, f.w6, zero];
        let jw8 = [e_z, zero, e_n, e_n, f.w6, f.u7];
        let l8_offset = l7.a + l8.rho;
        [
            Body::new(
                false,
                l2,
                &[0, 1],
                scale(k(l2.rho), f.u2),
                [zero, scale(k(l2.rho), f.u2d), zero, zero, zero, zero],
                axes2,
                jw2,
            ),
            Body::new(
                false,
                l3,
                &[0, 2],
                scale(k(l3.rho), f.u3),
                [zero, zero, scale(k(l3.rho), f.u3d), zero, zero, zero],
                axes3,
                jw3,
            ),
            Body::new(
                true,
                l4,
                &[0, 1, 2],
                add(scale(k(l3.a), f.u3), scale(k(l4.rho), f.u2)),
                [
                    zero,
                    scale(k(l4.rho), f.u2d),
                    scale(k(l3.a), f.u3d),
                    zero,
                    zero,
                    zero,
                ],
                axes2,
                jw2,
            ),
            Body::new(
                true,
                l5,
                &[0, 1, 2],
                add(scale(k(l2.a), f.u2), scale(k(-l5.rho), f.u3)),
                [
                    zero,
                    scale(k(l2.a), f.u2d),
                    scale(k(-l5.rho), f.u3d),
                    zero,
                    zero,
                    zero,
                ],
                axes3,
                jw3,
            ),
            Body::new(
                true,
                l6,
                &[0, 1, 2, 3],
                wrist.x(&f, l6.rho, 0.0),
                wrist.jv(&f, l6.rho, 0.0),
                [f.u6, e_n, f.w6],
                jw6,
            ),
            Body::new(
                true,
                l7,
                &[0, 1, 2, 3, 4],
                wrist.x(&f, l6.a, l7.rho),
                wrist.jv(&f, l6.a, l7.rho),
                [f.u7, f.w6, f.t7],
                jw7,
            ),
            Body::new(
                true,
                l8,
                &[0, 1, 2, 3, 4, 5],
                wrist.x(&f, l6.a, l8_offset),
                wrist.jv(&f, l6.a, l8_offset),
                [f.u7, f.b1, f.b2],
                jw8,
            ),
        ]
    }

    /// `D = I1a e1 e1ᵀ + Σ_links (m Jvᵀ Jv + Jωᵀ R I Rᵀ Jω)`, row-major.
    fn mass_matrix_of<T: Angle>(&self, bodies: &[Body<T>; 7]) -> [[T; DOF6]; DOF6] {
        let mut d = [[T::splat(0.0); DOF6]; DOF6];
        d[0][0] = T::splat(self.params.i1a);
        for b in bodies {
            let m = T::splat(b.kinetic_mass);
            // Angular velocity per unit joint rate on the principal axes.
            let mut wb = [[T::splat(0.0); DOF6]; 3];
            for (row, axis) in wb.iter_mut().zip(&b.axes) {
                for &c in b.cols {
                    row[c] = dot(axis, &b.jw[c]);
                }
            }
            for (n, &i) in b.cols.iter().enumerate() {
                for &j in &b.cols[n..] {
                    let mut s = d[i][j];
                    if b.kinetic_mass != 0.0 {
                        s = s + m * dot(&b.jv[i], &b.jv[j]);
                    }
                    for (moment, row) in b.inertia.iter().zip(&wb) {
                        s = s + T::splat(*moment) * row[i] * row[j];
                    }
                    d[i][j] = s;
                }
            }
        }
        Self::mirror(&mut d);
        d
    }

    /// Copies the upper triangle of `d` into its lower triangle.
    fn mirror<T: Copy>(d: &mut [[T; DOF6]; DOF6]) {
        for i in 1..DOF6 {
            let (upper, lower) = d.split_at_mut(i);
            for (j, row) in upper.iter().enumerate() {
                lower[0][j] = row[i];
            }
        }
    }

    /// `∂P/∂q = g Σ m (∂x/∂q)_z` from the bodies' values.
    fn gravity_of<T: Angle>(&self, bodies: &[Body<T>; 7], value: impl Fn(T) -> f64) -> [f64; 6] {
        let mut out = [0.0; DOF6];
        for b in bodies {
            for &c in b.cols {
                out[c] += b.mass * value(b.jv[c][2]);
            }
        }
        out.map(|x| self.params.g * x)
    }

    /// D(q) and its partial derivatives `∂D_ij/∂q_k = d[i][j].eps[k]`.
    fn mass_matrix_dual(&self, q: &[f64; DOF6]) -> ([[Dual<DOF6>; DOF6]; DOF6], [f64; DOF6]) {
        let mut qd = [Dual::constant(0.0); DOF6];
        for (k, x) in qd.iter_mut().enumerate() {
            *x = Dual::variable(q[k], k);
        }
        let bodies = self.bodies(&qd);
        (
            self.mass_matrix_of(&bodies),
            self.gravity_of(&bodies, |x| x.re),
        )
    }

    /// The mass matrix D(q) (kg·m²): `2K = q̇ᵀ D q̇`.
    pub fn mass_matrix(&self, q: &[f64; DOF6]) -> Matrix6<f64> {
        let d = self.mass_matrix_of(&self.bodies(q));
        Matrix6::from_fn(|i, j| d[i][j])
    }

    /// The Coriolis matrix `C_ij = Σ_k Γ_ijk q̇_k` from the Christoffel
    /// symbols `Γ_ijk = ½(∂_k D_ij + ∂_j D_ik − ∂_i D_jk)` (N·m·s), the
    /// derivatives of D exact (dual numbers).
    pub fn coriolis(&self, q: &[f64; DOF6], qd: &[f64; DOF6]) -> Matrix6<f64> {
        let (d, _) = self.mass_matrix_dual(q);
        Matrix6::from_fn(|i, j| christoffel_row(&d, i, j, qd))
    }

    /// The gravity torque `∂P/∂q` (N·m).
    pub fn gravity(&self, q: &[f64; DOF6]) -> Vector6<f64> {
        let g = self.gravity_of(&self.bodies(q), |x| x);
        Vector6::from_fn(|i, _| g[i])
    }

    /// The potential energy `P = g Σ m z` (J), zero with every centre of
    /// mass at the height of O.
    pub fn potential_energy(&self, q: &[f64; DOF6]) -> f64 {
        let bodies = self.bodies(q);
        self.params.g * bodies.iter().map(|b| b.mass * b.x[2]).sum::<f64>()
    }

    /// Joint torques `τ = D q̈ + C q̇ + ∂P/∂q` (N·m).
    pub fn inverse_dynamics(
        &self,
        q: &[f64; DOF6],
        qd: &[f64; DOF6],
        qdd: &[f64; DOF6],
    ) -> [f64; DOF6] {
        let (d, g) = self.mass_matrix_dual(q);
        let mut tau = g;
        for (i, t) in tau.iter_mut().enumerate() {
            for j in 0..DOF6 {
                *t += d[i][j].re * qdd[j] + christoffel_row(&d, i, j, qd) * qd[j];
            }
        }
        tau
    }
}

impl SixAxisArm {
    /// D(q) and the bias torque `h = C(q, q̇) q̇ + ∂P/∂q` in one pass over
    /// the links (Kane's form of the equations of motion), of one state or
    /// of a block of states: the link kinematics run on [`Tangent`]s that
    /// carry the time derivative along q̇ instead of all six partial
    /// derivatives.
    ///
    /// Per body, with `v = Σ_c Jv_c q̇_c`, `ω = Σ_c Jω_c q̇_c`, principal
    /// axes `e_a`, moments `I_a`, `ω_a = e_a · ω` and `L = Σ_a I_a ω_a e_a`:
    /// at `q̈ = 0` the centre of mass accelerates by `J̇v q̇ + Ω × v` (the
    /// components are in the frame turning at `Ω = q̇1 e_z`) and the body's
    /// angular momentum changes at `Σ_a I_a ω̇_a e_a + ω × L`, with
    /// `ω̇_a = Σ_c d/dt(e_a · Jω_c) q̇_c`. Projected on the partial
    /// velocities `Jv_i`, `Jω_i` and summed over the bodies, these are
    /// `(C q̇)_i`; the weights add `g Σ m (Jv_i)_z`.
    #[inline(always)]
    pub fn terms_wide<T: Wide>(&self, q: &[T; DOF6], qd: &[T; DOF6]) -> Terms<DOF6, T> {
        let z = T::splat(0.0);
        let mut along = [Tangent { re: z, dt: z }; DOF6];
        for ((x, &q), &w) in along.iter_mut().zip(q).zip(qd) {
            *x = Tangent { re: q, dt: w };
        }
        let bodies = self.bodies(&along);
        let mut d = [[z; DOF6]; DOF6];
        d[0][0] = T::splat(self.params.i1a);
        let mut h = [z; DOF6];
        for b in &bodies {
            // Body rates on the principal axes per unit joint rate, and their
            // time derivatives.
            let mut wb = [[z; DOF6]; 3];
            let mut wb_dot = [[z; DOF6]; 3];
            for ((row, row_dot), axis) in wb.iter_mut().zip(wb_dot.iter_mut()).zip(&b.axes) {
                for &c in b.cols {
                    let x = dot(axis, &b.jw[c]);
                    row[c] = x.re;
                    row_dot[c] = x.dt;
                }
            }
            let (mut v, mut acc, mut omega) = ([z; 3], [z; 3], [z; 3]);
            let (mut omega_b, mut omega_b_dot) = ([z; 3], [z; 3]);
            for &c in b.cols {
                let w = qd[c];
                v = add(v, scale(w, value(&b.jv[c])));
                acc = add(acc, scale(w, rate(&b.jv[c])));
                omega = add(omega, scale(w, value(&b.jw[c])));
                omega_b = add(omega_b, scale(w, [wb[0][c], wb[1][c], wb[2][c]]));
                omega_b_dot = add(
                    omega_b_dot,
                    scale(w, [wb_dot[0][c], wb_dot[1][c], wb_dot[2][c]]),
                );
            }
            // Ω × v with Ω = q̇1 e_z.
            acc = add(acc, [-(qd[0] * v[1]), qd[0] * v[0], z]);
            let mut momentum = [z; 3];
            for ((&moment, rate), axis) in b.inertia.iter().zip(omega_b).zip(&b.axes) {
                momentum = add(momentum, scale(T::splat(moment) * rate, value(axis)));
            }
            let gyro = cross(&omega, &momentum);
            let m = T::splat(b.kinetic_mass);
            let weight = T::splat(self.params.g * b.mass);
            for (n, &i) in b.cols.iter().enumerate() {
                let jvi = value(&b.jv[i]);
                let mut s = weight * jvi[2] + dot(&value(&b.jw[i]), &gyro);
                if b.kinetic_mass != 0.0 {
                    s = s + m * dot(&jvi, &acc);
                }
                for ((&moment, rate), row) in b.inertia.iter().zip(omega_b_dot).zip(&wb) {
                    s = s + T::splat(moment) * rate * row[i];
                }
                h[i] = h[i] + s;
                for &j in &b.cols[n..] {
                    let mut s = d[i][j];
                    if b.kinetic_mass != 0.0 {
                        s = s + m * dot(&jvi, &value(&b.jv[j]));
                    }
                    for (&moment, row) in b.inertia.iter().zip(&wb) {
                        s = s + T::splat(moment) * row[i] * row[j];
                    }
                    d[i][j] = s;
                }
            }
        }
        Self::mirror(&mut d);
        Terms { d, h }
    }
}

/// The values of a vector of tangents.
#[inline(always)]
fn value<T: Copy>(v: &V3<Tangent<T>>) -> V3<T> {
    [v[0].re, v[1].re, v[2].re]
}

/// The rates of a vector of tangents.
#[inline(always)]
fn rate<T: Copy>(v: &V3<Tangent<T>>) -> V3<T> {
    [v[0].dt, v[1].dt, v[2].dt]
}

/// `C_ij = ½ Σ_k (∂_k D_ij + ∂_j D_ik − ∂_i D_jk) q̇_k`.
#[inline(always)]
fn christoffel_row(d: &[[Dual<DOF6>; DOF6]; DOF6], i: usize, j: usize, qd: &[f64; DOF6]) -> f64 {
    let mut s = 0.0;
    for (k, w) in qd.iter().enumerate() {
        s += (d[i][j].eps[k] + d[i][k].eps[j] - d[j][k].eps[i]) * w;
    }
    0.5 * s
}
