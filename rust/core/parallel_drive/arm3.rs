//! The 3-DOF parallel-drive arm in closed form (docs/parallel_drive.md).
//!
//! The kinetic and potential energy are summed link by link from the link
//! kinematics; every configuration-dependent term is one of a few
//! trigonometric shapes, so the model is a handful of constants
//! ([`Coefficients`]) and the per-sample kernels are a few dozen flops after
//! two `sin_cos` calls. Nothing here is read off the paper's printed
//! matrix (8), which has typos (docs/parallel_drive.md).
//!
//! Kinematics (arm plane, coordinates (radial, height)):
//! `u2 = (sin q2, cos q2)`, `u3 = (cos q3, sin q3)`; the plane turns with
//! `q1` about the vertical. A link turning with `u2` has angular velocity
//! `q̇1 e_z − q̇2 e_n` (`e_n` the plane normal, its joint axis), with
//! components `(q̇1 cos q2, −q̇2, q̇1 sin q2)` on its principal axes
//! (along, joint, transverse); a link turning with `u3` has
//! `(q̇1 sin q3, q̇3, q̇1 cos q3)`. A point `α u2 + β u3` (α, β constant) has
//! radius `α sin q2 + β cos q3` from the vertical axis and in-plane velocity
//! `α q̇2 u2' + β q̇3 u3'` with `u2'·u3' = −sin(q2 + q3)`.

use nalgebra::{Matrix3, Vector3};

use super::forward::Terms;
use super::params::Params;
use super::wide::{gather, scatter, Wide, LANES};

/// The 3-DOF model as constants: with `s2 = sin q2`, `c3 = cos q3`,
///
/// ```text
/// D11 = d11 + d11_s2·s2² + d11_c3·c3² + d11_x·s2·c3
/// D22 = d22,   D33 = d33,   D23 = a23·sin(q2 + q3),   D12 = D13 = 0
/// P   = g·(p2·cos q2 + p3·sin q3)
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    /// Constant part of D11 (kg·m²).
    pub d11: f64,
    /// Coefficient of `sin² q2` in D11 (kg·m²).
    pub d11_s2: f64,
    /// Coefficient of `cos² q3` in D11 (kg·m²).
    pub d11_c3: f64,
    /// Coefficient of `sin q2 · cos q3` in D11 (kg·m²).
    pub d11_x: f64,
    /// D22 (kg·m²).
    pub d22: f64,
    /// D33 (kg·m²).
    pub d33: f64,
    /// Amplitude `A` of `D23 = A sin(q2 + q3)` (kg·m²).
    pub a23: f64,
    /// First moment of mass multiplying `cos q2` in P (kg·m).
    pub p2: f64,
    /// First moment of mass multiplying `sin q3` in P (kg·m).
    pub p3: f64,
}

impl Coefficients {
    /// A body turning with link 2 (`ia`, `it1`, `it2` about the point of
    /// the body on the joint-1 axis or about its centre of mass):
    /// `2K += ia (q̇1 c2)² + it1 q̇2² + it2 (q̇1 s2)²`, with `c2² = 1 − s2²`.
    fn turning_with_u2(&mut self, ia: f64, it1: f64, it2: f64) {
        self.d11 += ia;
        self.d11_s2 += it2 - ia;
        self.d22 += it1;
    }

    /// A body turning with link 3: `2K += ia (q̇1 s3)² + it1 q̇3² + it2 (q̇1 c3)²`.
    fn turning_with_u3(&mut self, ia: f64, it1: f64, it2: f64) {
        self.d11 += ia;
        self.d11_c3 += it2 - ia;
        self.d33 += it1;
    }

    /// Translation of a mass `m` at `α u2 + β u3`:
    /// `2K += m[(α s2 + β c3)² q̇1² + α² q̇2² + β² q̇3² − 2αβ sin(q2+q3) q̇2 q̇3]`.
    fn moving_mass(&mut self, m: f64, alpha: f64, beta: f64) {
        self.d11_s2 += m * alpha * alpha;
        self.d11_c3 += m * beta * beta;
        self.d11_x += 2.0 * m * alpha * beta;
        self.d22 += m * alpha * alpha;
        self.d33 += m * beta * beta;
        self.a23 -= m * alpha * beta;
    }

    /// Weight of a mass `m` at `α u2 + β u3`: height `α cos q2 + β sin q3`.
    fn weight(&mut self, m: f64, alpha: f64, beta: f64) {
        self.p2 += m * alpha;
        self.p3 += m * beta;
    }

    /// The model of links 2–5 and the joint-1 inertia, link by link.
    pub fn of_links(p: &Params<4>) -> Self {
        let (l2, l3, l4, l5) = (p.link(2), p.link(3), p.link(4), p.link(5));
        let mut k = Coefficients {
            d11: p.i1a,
            ..Coefficients::default()
        };
        // Links 2 and 3 pivot at the fixed point O: their kinetic energy is
        // rotation about O with the table's moments about O; their weight
        // acts at ρ u.
        k.turning_with_u2(l2.ia, l2.it1, l2.it2);
        k.weight(l2.m, l2.rho, 0.0);
        k.turning_with_u3(l3.ia, l3.it1, l3.it2);
        k.weight(l3.m, 0.0, l3.rho);
        // Link 4: parallel to link 2, hinged at P = a3 u3, centre of mass at
        // P + ρ4 u2; moments about its centre of mass.
        k.turning_with_u2(l4.ia, l4.it1, l4.it2);
        k.moving_mass(l4.m, l4.rho, l3.a);
        k.weight(l4.m, l4.rho, l3.a);
        // Link 5: parallel to link 3 pointing the other way, hinged at
        // Q = a2 u2, centre of mass at Q − ρ5 u3.
        k.turning_with_u3(l5.ia, l5.it1, l5.it2);
        k.moving_mass(l5.m, l2.a, -l5.rho);
        k.weight(l5.m, l2.a, -l5.rho);
        k
    }
}

/// Sines and cosines of one configuration (or of a block of them).
#[derive(Debug, Clone, Copy)]
struct Trig<T> {
    s2: T,
    c2: T,
    s3: T,
    c3: T,
}

impl<T: Wide> Trig<T> {
    #[inline(always)]
    fn of(q: &[T; 3]) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        Trig { s2, c2, s3, c3 }
    }
    /// `sin(q2 + q3)`, `cos(q2 + q3)`.
    #[inline(always)]
    fn sum23(&self) -> (T, T) {
        (
            self.s2 * self.c3 + self.c2 * self.s3,
            self.c2 * self.c3 - self.s2 * self.s3,
        )
    }
}

/// The 3-DOF parallel-drive arm: validated parameters and their model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arm3 {
    params: Params<4>,
    k: Coefficients,
}

impl Arm3 {
    /// The arm of `params` (links 2–5).
    pub fn new(params: Params<4>) -> Self {
        Arm3 {
            params,
            k: Coefficients::of_links(&params),
        }
    }

    /// The parameters.
    pub const fn params(&self) -> &Params<4> {
        &self.params
    }

    /// The model constants.
    pub const fn coefficients(&self) -> &Coefficients {
        &self.k
    }

    #[inline(always)]
    fn d11<T: Wide>(&self, t: &Trig<T>) -> T {
        let k = &self.k;
        T::splat(k.d11)
            + T::splat(k.d11_s2) * t.s2 * t.s2
            + T::splat(k.d11_c3) * t.c3 * t.c3
            + T::splat(k.d11_x) * t.s2 * t.c3
    }

    /// `(∂D11/∂q2, ∂D11/∂q3, ∂D23/∂q2 = ∂D23/∂q3)`.
    #[inline(always)]
    fn slopes<T: Wide>(&self, t: &Trig<T>) -> (T, T, T) {
        let k = &self.k;
        let (_, c23) = t.sum23();
        let two = T::splat(2.0);
        (
            (two * T::splat(k.d11_s2) * t.s2 + T::splat(k.d11_x) * t.c3) * t.c2,
            -((two * T::splat(k.d11_c3) * t.c3 + T::splat(k.d11_x) * t.s2) * t.s3),
            T::splat(k.a23) * c23,
        )
    }

    /// The mass matrix D(q) (kg·m²): `2K = q̇ᵀ D q̇`.
    pub fn mass_matrix(&self, q: &[f64; 3]) -> Matrix3<f64> {
        let d = self.terms_wide(q, &[0.0; 3]).d;
        Matrix3::from_fn(|i, j| d[i][j])
    }

    /// The Coriolis matrix `C_ij = Σ_k Γ_ijk q̇_k` from the Christoffel
    /// symbols `Γ_ijk = ½(∂_k D_ij + ∂_j D_ik − ∂_i D_jk)` (N·m·s).
    pub fn coriolis(&self, q: &[f64; 3], qd: &[f64; 3]) -> Matrix3<f64> {
        let t = Trig::of(q);
        let (d2, d3, e) = self.slopes(&t);
        let [w1, w2, w3] = *qd;
        Matrix3::new(
            0.5 * (d2 * w2 + d3 * w3),
            0.5 * d2 * w1,
            0.5 * d3 * w1,
            -0.5 * d2 * w1,
            0.0,
            e * w3,
            -0.5 * d3 * w1,
            e * w2,
            0.0,
        )
    }

    /// The gravity torque `∂P/∂q` (N·m).
    pub fn gravity(&self, q: &[f64; 3]) -> Vector3<f64> {
        let t = Trig::of(q);
        let g = self.params.g;
        Vector3::new(0.0, -g * self.k.p2 * t.s2, g * self.k.p3 * t.c3)
    }

    /// The potential energy P(q) (J), zero with every centre of mass at the
    /// height of O.
    pub fn potential_energy(&self, q: &[f64; 3]) -> f64 {
        let t = Trig::of(q);
        self.params.g * (self.k.p2 * t.c2 + self.k.p3 * t.s3)
    }

    /// Joint torques `τ = D q̈ + C q̇ + ∂P/∂q` (N·m), in closed form.
    #[inline(always)]
    pub fn inverse_dynamics(&self, q: &[f64; 3], qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 3] {
        self.terms_wide(q, qd).torque(qdd)
    }

    /// D(q) and the bias torque `h = C(q, q̇) q̇ + ∂P/∂q`, in closed form,
    /// of one state or of a block of states (bitwise the same lane by lane).
    #[inline(always)]
    pub fn terms_wide<T: Wide>(&self, q: &[T; 3], qd: &[T; 3]) -> Terms<3, T> {
        let t = Trig::of(q);
        let k = &self.k;
        let (s23, _) = t.sum23();
        let d23 = T::splat(k.a23) * s23;
        let zero = T::splat(0.0);
        Terms {
            d: [
                [self.d11(&t), zero, zero],
                [zero, T::splat(k.d22), d23],
                [zero, d23, T::splat(k.d33)],
            ],
            h: self.bias(&t, qd),
        }
    }

    /// [`Self::inverse_dynamics`] of every sample into `out` (3 values per
    /// sample), [`LANES`] samples at a time in SIMD lanes; bitwise the same
    /// as one sample at a time. `qd`, `qdd` and `out` must hold as many
    /// samples as `q`.
    #[inline(always)]
    pub fn inverse_dynamics_rows(
        &self,
        q: &[[f64; 3]],
        qd: &[[f64; 3]],
        qdd: &[[f64; 3]],
        out: &mut [f64],
    ) {
        let mut out = out.chunks_exact_mut(3 * LANES);
        let mut q = q.chunks_exact(LANES);
        let mut qd = qd.chunks_exact(LANES);
        let mut qdd = qdd.chunks_exact(LANES);
        for (((o, q), qd), qdd) in (&mut out).zip(&mut q).zip(&mut qd).zip(&mut qdd) {
            let tau = self
                .terms_wide(&gather(q), &gather(qd))
                .torque(&gather(qdd));
            scatter(&tau, o);
        }
        let rest = out.into_remainder().chunks_exact_mut(3);
        for (((o, q), qd), qdd) in rest
            .zip(q.remainder())
            .zip(qd.remainder())
            .zip(qdd.remainder())
        {
            o.copy_from_slice(&self.inverse_dynamics(q, qd, qdd));
        }
    }

    /// `C(q, q̇) q̇ + ∂P/∂q`.
    #[inline(always)]
    fn bias<T: Wide>(&self, t: &Trig<T>, qd: &[T; 3]) -> [T; 3] {
        let k = &self.k;
        let g = self.params.g;
        let (_, c23) = t.sum23();
        let (d2, d3, _) = self.slopes(t);
        let e = T::splat(k.a23) * c23;
        let half = T::splat(0.5);
        let [w1, w2, w3] = *qd;
        [
            (d2 * w2 + d3 * w3) * w1,
            e * w3 * w3 - half * d2 * w1 * w1 - T::splat(g * k.p2) * t.s2,
            e * w2 * w2 - half * d3 * w1 * w1 + T::splat(g * k.p3) * t.c3,
        ]
    }
}
