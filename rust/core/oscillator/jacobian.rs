//! The oscillator's Jacobians (docs/model.md).
//!
//! With `p_i = C + R b_i` and the task vector `E = [ż, ωx, ωy, ωz]`, both
//! constraint models give the platform velocity as
//!
//! ```text
//! V = d·ż + M·ω,   M = −[C]× − d·c'ᵀ,   c' = (C_y, −C_x, 0)
//! ```
//!
//! with `d = n / n_z` for the exact model (C stays on the casing line) and
//! `d = e_z` for the paper's model. So `G = [[d, M], [0, I]]` (6×4) and row
//! `i` of `J_ω = J_b·G` is `[l_i·d, l_iᵀM + (R b_i × l_i)ᵀ]`; for the paper's
//! model this is the corrected formula of docs/model.md.
//!
//! With an l5, the shared joint moves at `u·l̇5`, so for l1 and l4
//! `L_i L̇_i = J_b,i [V; ω] − (l_i·u) l̇5`: `J_a L̇ + a5 l̇5 = J_ω E` with
//! `a5 = (l_1·u, 0, 0, l_4·u)`, and `J_v5 = J_ω⁻¹ [J_a | a5]` (4×5).

use super::general;
use super::geometry::{Geometry, ACTUATORS};
pub use super::kernel_types::{Constraint, Jacobians};
use super::kinematics::{check_l5, check_lengths, check_pose};
use super::pose::Pose;
use crate::core::error::Result;
use crate::core::mechanism::frame::Frame;

/// A pose is singular when the reciprocal condition number of `J_ω` in the
/// 1-norm, `1 / (‖J_ω‖₁ ‖J_ω⁻¹‖₁)`, is below this (or not a number). Its
/// velocity Jacobians and measures are then NaN and its `singular` flag set.
pub const SINGULAR_RCOND: f64 = 1e-12;

/// The Jacobians at one validated pose, with l5 at `l5` (not used without
/// an l5), by the general kernel ([`general::one_jacobians`]).
///
/// `argument` and `index` name the pose in errors; `l5` is named `"l5"` at
/// the same index.
pub fn jacobians_at(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    constraint: Constraint,
    argument: &'static str,
    index: usize,
) -> Result<Jacobians> {
    let frame = general::jacobian_frame(geo)?;
    jacobians_with(geo, &frame, constraint, pose, l5, argument, index)
}

/// [`jacobians_at`] with the frame of [`general::jacobian_frame`] built
/// once (by a batch).
pub fn jacobians_with(
    geo: &Geometry,
    frame: &Frame<ACTUATORS>,
    constraint: Constraint,
    pose: &Pose,
    l5: f64,
    argument: &'static str,
    index: usize,
) -> Result<Jacobians> {
    let t = check_pose(argument, index, pose)?;
    let l5 = check_l5("l5", index, l5)?;
    let j = general::one_jacobians(geo, frame, &general::line(constraint), &t, l5);
    check_lengths(argument, index, &j.lengths)?;
    Ok(j)
}

/// The Jacobians at one pose, l5 at mid-stroke (errors name `"pose"`).
pub fn jacobians(geo: &Geometry, pose: &Pose, constraint: Constraint) -> Result<Jacobians> {
    jacobians_at(geo, pose, geo.default_l5(), constraint, "pose", 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::choice::Choice;
    use nalgebra::Matrix4;

    #[test]
    fn j_omega_is_j_b_times_g() {
        let geo = Geometry::default_oscillator();
        let pose = Pose::new(0.85, 0.05, -0.08, 0.2);
        for constraint in [Constraint::Exact, Constraint::Paper] {
            let j = jacobians(&geo, &pose, constraint).unwrap();
            assert!((j.j_b * j.g - j.j_omega).abs().max() < 1e-14);
            let ja = Matrix4::from_diagonal(&nalgebra::Vector4::from(j.lengths));
            assert!(
                (j.j_omega * j.j_v - ja).abs().max() < 1e-12,
                "J_ω·J_v = J_a"
            );
            assert!(!j.singular);
        }
    }

    /// `J_ω J_v5 = [J_a | a5]`, and `a5` against central differences of the
    /// IK in l5 at a fixed pose (`L_i ∂L_i/∂l5 = −a5_i`). The Python tests
    /// check the whole of `J_v5` against finite differences of the IK.
    #[test]
    fn j_v5_solves_its_defining_relation() {
        let geo = Geometry::default_oscillator();
        let pose = Pose::new(0.85, 0.05, -0.08, 0.2);
        let l5 = 0.27;
        let j = jacobians_at(&geo, &pose, l5, Constraint::Exact, "pose", 0).unwrap();
        let j_v5 = j.j_v5.unwrap();
        let lhs = j.j_omega * j_v5;
        let h = 1e-6;
        let ik = |x: f64| super::super::kinematics::inverse_kinematics_at(&geo, &pose, x).unwrap();
        let dl = (ik(l5 + h) - ik(l5 - h)) / (2.0 * h);
        for r in 0..4 {
            for c in 0..4 {
                let want = if r == c { j.lengths[r] } else { 0.0 };
                assert!((lhs[(r, c)] - want).abs() < 1e-12);
            }
            // L_i ∂L_i/∂l5 = −a5_i at a fixed pose.
            assert!((lhs[(r, 4)] + j.lengths[r] * dl[r]).abs() < 1e-8, "row {r}");
        }
        assert_eq!(j_v5.fixed_columns::<4>(0), j.j_v);
        assert_eq!(j.j_r5.unwrap().fixed_columns::<4>(0), j.j_r);
    }

    #[test]
    fn models_agree_when_level() {
        let geo = Geometry::default_oscillator();
        let pose = Pose::new(0.7, 0.0, 0.0, 0.3);
        let a = jacobians(&geo, &pose, Constraint::Exact).unwrap();
        let b = jacobians(&geo, &pose, Constraint::Paper).unwrap();
        assert!((a.j_omega - b.j_omega).abs().max() < 1e-15);
    }

    #[test]
    fn unknown_constraint_names_the_argument() {
        let e = Constraint::parse("exactly").unwrap_err();
        assert!(e
            .to_string()
            .starts_with("constraint must be one of 'exact', 'paper'"));
    }
}
