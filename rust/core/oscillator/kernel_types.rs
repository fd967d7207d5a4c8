//! The choices and records the oscillator's bridge to the general kernel
//! ([`super::general`]) shares with the files that call it
//! ([`super::jacobian`], [`super::measures`]): the casing constraint model,
//! the inputs, the one-pose Jacobians and the per-pose measures.

use nalgebra::{Matrix3x4, Matrix3x5, Matrix4, Matrix4x5, Matrix4x6, Matrix6x4};

use super::geometry::{Geometry, ACTUATORS};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::numerics::real::Real;

/// The casing constraint model (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Constraint {
    /// C stays on the casing line through O: the derivative of the inverse kinematics.
    #[default]
    Exact,
    /// The paper's two equations `ẋ = z ωy − y ωz`, `ẏ = x ωz − z ωx`.
    Paper,
}

impl Choice for Constraint {
    const ARGUMENT: &'static str = "constraint";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("exact", Constraint::Exact), ("paper", Constraint::Paper)];
}

/// All the Jacobians at one pose (docs/model.md).
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobians {
    /// `J_b` (4×6), row i = `[l_iᵀ, (R b_i × l_i)ᵀ]`.
    pub j_b: Matrix4x6<f64>,
    /// `G` (6×4): `[V; ω] = G·E`.
    pub g: Matrix6x4<f64>,
    /// `J_ω = J_b·G` (4×4).
    pub j_omega: Matrix4<f64>,
    /// `J_v = J_ω⁻¹·J_a` (4×4): `E = J_v·L̇`. NaN when singular.
    pub j_v: Matrix4<f64>,
    /// `J_T = G[0:3, :]·J_v` (3×4): `V = J_T·L̇`. NaN when singular.
    pub j_t: Matrix3x4<f64>,
    /// `J_R = J_v[1:4, :]` (3×4): `ω = J_R·L̇`. NaN when singular.
    pub j_r: Matrix3x4<f64>,
    /// Actuator lengths `L_i` (m), the diagonal of `J_a`.
    pub lengths: [f64; ACTUATORS],
    /// Reciprocal condition number of `J_ω` in the 1-norm.
    pub rcond: f64,
    /// `rcond < SINGULAR_RCOND` (or NaN).
    pub singular: bool,
    /// With an l5: `J_v5 = J_ω⁻¹ [J_a | a5]` (4×5), `E = J_v5 [L̇; l̇5]`. NaN
    /// when singular. Its first four columns are `J_v`.
    pub j_v5: Option<Matrix4x5<f64>>,
    /// With an l5: `J_T5 = G[0:3, :]·J_v5` (3×5). NaN when singular.
    pub j_t5: Option<Matrix3x5<f64>>,
    /// With an l5: `J_R5 = J_v5[1:4, :]` (3×5). NaN when singular.
    pub j_r5: Option<Matrix3x5<f64>>,
}

/// Which actuator rates the measures take as inputs (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Inputs {
    /// l1 … l4, with l5 held fixed: `J' = J W`, 3×4, `W = diag(w_1 … w_4)`.
    #[default]
    FixedL5,
    /// l1 … l4 and l5's rate: `J'5 = J5 W5`, 3×5, `W5 = diag(w_1 … w_4, w5)`.
    WithL5,
}

impl Choice for Inputs {
    const ARGUMENT: &'static str = "inputs";
    const CHOICES: &'static [(&'static str, Self)] =
        &[("fixed-l5", Inputs::FixedL5), ("with-l5", Inputs::WithL5)];
}

impl Inputs {
    /// Checks that the geometry has what the inputs need: `"with-l5"` needs an l5.
    pub fn check(self, geo: &Geometry) -> Result<Self> {
        match (self, geo.l5()) {
            (Inputs::WithL5, None) => Err(Error::Invalid {
                argument: "inputs",
                message: "'with-l5' needs a geometry with an l5 actuator".into(),
            }),
            _ => Ok(self),
        }
    }
}

/// Measures of one weighted Jacobian `J' = J W` (3×4, or 3×5 with l5's
/// rate): the general model's (`σ_1 ≥ σ_2 ≥ σ_3`, the ellipsoid's
/// semi-axes in m/s or rad/s per unit normalised input; `Mev = C_3 σ_1 σ_2
/// σ_3`; `σ_3 / σ_1` in [0, 1]).
pub use crate::core::mechanism::kernel::PartMeasures;

/// Everything a grid stores about one pose.
#[derive(Debug, Clone, Copy)]
pub struct PoseMeasures<T: Real> {
    /// Actuator lengths (m).
    pub lengths: [T; ACTUATORS],
    /// Every length within its stroke limits (and l5 within its own, where
    /// the geometry has one).
    pub reachable: T::Mask,
    /// `J_ω` singular (see [`super::jacobian::SINGULAR_RCOND`]); measures are NaN.
    pub singular: T::Mask,
    /// Some actuator is shorter than [`super::kinematics::ZERO_LENGTH`]: the pose is invalid.
    pub zero_length: T::Mask,
    /// Measures of `J'_T`.
    pub trans: PartMeasures<T>,
    /// Measures of `J'_R`.
    pub rot: PartMeasures<T>,
}
