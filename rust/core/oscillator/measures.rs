//! Weighted Jacobians and manipulability measures (docs/model.md) at one pose.
//!
//! The per-pose kernel of every batch and grid is the general model's
//! ([`super::general`]): one pose or several in SIMD lanes with
//! bitwise-identical results, with 4 inputs (l5 held fixed, the paper's
//! machine) or 5 (l5's rate as a fifth input).

use nalgebra::{Matrix3, Vector3};

use super::general;
use super::geometry::{Geometry, ACTUATORS};
use super::jacobian::Constraint;
use super::kinematics::{check_l5, check_lengths, check_pose};
use super::pose::Pose;
use crate::core::choice::Choice;
use crate::core::error::Result;

/// Volume of the unit ball in `k` dimensions, `C_k` (docs/model.md):
/// `(2π)^(k/2) / (2·4⋯k)` for even `k`, `2 (2π)^((k−1)/2) / (1·3⋯k)` for odd
/// `k` (the paper's `(2π)^(k−1)` for even `k` is a typo). `C_0 = 1`.
pub fn unit_ball_volume(k: usize) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let double_factorial = |start: usize| (start..=k).step_by(2).map(|j| j as f64).product::<f64>();
    if k.is_multiple_of(2) {
        two_pi.powi((k / 2) as i32) / double_factorial(2)
    } else {
        2.0 * two_pi.powi(((k - 1) / 2) as i32) / double_factorial(1)
    }
}

/// `C_3 = 4π/3`, the constant of both ellipsoids here (k = 3).
#[cfg(test)]
const C3: f64 = 4.0 * std::f64::consts::PI / 3.0;

/// Which weighted Jacobian: translational `J'_T` or rotational `J'_R`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// `V = J_T L̇`: translation of C.
    Trans,
    /// `ω = J_R L̇`: rotation of the upper plate.
    Rot,
}

impl Choice for Part {
    const ARGUMENT: &'static str = "part";
    const CHOICES: &'static [(&'static str, Self)] = &[("trans", Part::Trans), ("rot", Part::Rot)];
}

pub use super::kernel_types::{Inputs, PartMeasures, PoseMeasures};

/// The measures at one pose, l5 fixed at mid-stroke (errors name `"pose"`).
pub fn manipulability(
    geo: &Geometry,
    pose: &Pose,
    constraint: Constraint,
) -> Result<PoseMeasures<f64>> {
    manipulability_at(geo, pose, geo.default_l5(), constraint, Inputs::FixedL5)
}

/// The measures at one pose with l5 at `l5` (not used without an l5) and
/// the given inputs.
pub fn manipulability_at(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    constraint: Constraint,
    inputs: Inputs,
) -> Result<PoseMeasures<f64>> {
    let t = check_pose("pose", 0, pose)?;
    let l5 = check_l5("l5", 0, l5)?;
    let m = general::one_pose_measures(geo, &t, l5, constraint, inputs.check(geo)?)?;
    check_lengths("pose", 0, &m.lengths)?;
    Ok(m)
}

/// The manipulability ellipsoid `{ J' q' : |q'| ≤ 1 }` of one part at a pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipsoid {
    /// Where to draw it: the centre C of the upper plate (m, base frame).
    pub centre: Vector3<f64>,
    /// Semi-axes `σ_1 ≥ σ_2 ≥ σ_3` (m/s or rad/s).
    pub semi_axes: Vector3<f64>,
    /// Unit directions of the semi-axes: column `j` is the left singular
    /// vector `U_j` of `J'`.
    pub directions: Matrix3<f64>,
    /// `J_ω` singular: semi-axes and directions are NaN.
    pub singular: bool,
}

/// The ellipsoid of `part` at one pose, l5 fixed at mid-stroke (errors name
/// `"pose"`).
pub fn ellipsoid(
    geo: &Geometry,
    pose: &Pose,
    part: Part,
    constraint: Constraint,
) -> Result<Ellipsoid> {
    ellipsoid_at(
        geo,
        pose,
        geo.default_l5(),
        part,
        constraint,
        Inputs::FixedL5,
    )
}

/// [`ellipsoid`] with l5 at `l5` and the given inputs.
pub fn ellipsoid_at(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    part: Part,
    constraint: Constraint,
    inputs: Inputs,
) -> Result<Ellipsoid> {
    match inputs.check(geo)? {
        Inputs::FixedL5 => ellipsoid_of::<4>(geo, pose, l5, part, constraint),
        Inputs::WithL5 => ellipsoid_of::<5>(geo, pose, l5, part, constraint),
    }
}

fn ellipsoid_of<const C: usize>(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    part: Part,
    constraint: Constraint,
) -> Result<Ellipsoid> {
    let t = check_pose("pose", 0, pose)?;
    let l5 = check_l5("l5", 0, l5)?;
    let inputs = if C > ACTUATORS {
        Inputs::WithL5
    } else {
        Inputs::FixedL5
    };
    let frame = general::frame(geo, inputs)?;
    let line = general::line(constraint);
    let e = general::one_ellipsoid::<C>(&frame, &line, &t, l5, part == Part::Rot);
    check_lengths("pose", 0, &e.lengths)?;
    Ok(Ellipsoid {
        centre: Vector3::from(e.centre),
        semi_axes: Vector3::from(e.semi_axes),
        directions: Matrix3::from_fn(|r, c| e.directions[r][c]),
        singular: e.singular,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::oscillator::jacobian::jacobians;

    #[test]
    fn unit_ball_volumes_match_the_gamma_formula() {
        // π^(k/2) / Γ(k/2 + 1), with Γ(1/2) = √π and Γ(x + 1) = x Γ(x).
        let pi = std::f64::consts::PI;
        let gamma_half = |m: usize| {
            // Γ(m/2) for m ≥ 1
            let mut g = if m.is_multiple_of(2) { 1.0 } else { pi.sqrt() };
            let mut x = if m.is_multiple_of(2) { 1.0 } else { 0.5 };
            while x < m as f64 / 2.0 {
                g *= x;
                x += 1.0;
            }
            g
        };
        for k in 1..=6 {
            let want = pi.powf(k as f64 / 2.0) / gamma_half(k + 2);
            let got = unit_ball_volume(k);
            assert!(
                (got - want).abs() < 1e-14 * want,
                "k = {k}: {got} vs {want}"
            );
        }
        assert!((unit_ball_volume(3) - C3).abs() < 1e-15);
        assert_eq!(unit_ball_volume(0), 1.0);
    }

    #[test]
    fn measures_agree_with_the_jacobians() {
        let geo = Geometry::default_oscillator();
        let pose = Pose::new(0.75, 0.04, -0.06, 0.2);
        let j = jacobians(&geo, &pose, Constraint::Exact).unwrap();
        let m = manipulability(&geo, &pose, Constraint::Exact).unwrap();
        let w = nalgebra::Matrix4::from_diagonal(&nalgebra::Vector4::from(*geo.max_rate()));
        let sv = (j.j_t * w).singular_values();
        let mut sv: Vec<f64> = sv.iter().copied().collect();
        sv.sort_by(|a, b| b.total_cmp(a));
        for k in 0..3 {
            assert!((m.trans.singular_values[k] - sv[k]).abs() < 1e-13 * sv[0]);
        }
        assert!((m.trans.volume - C3 * sv[0] * sv[1] * sv[2]).abs() < 1e-12 * m.trans.volume);
        let e = ellipsoid(&geo, &pose, Part::Trans, Constraint::Exact).unwrap();
        assert_eq!(e.semi_axes[0], m.trans.singular_values[0]);
        let d = e.directions;
        assert!((d.transpose() * d - Matrix3::identity()).abs().max() < 1e-14);
    }

    #[test]
    fn five_inputs_are_the_svd_of_the_weighted_j_t5_and_j_r5() {
        let geo = Geometry::default_oscillator();
        let pose = Pose::new(0.8, 0.03, 0.07, -0.1);
        let l5 = 0.21;
        let c = Constraint::Exact;
        let j = super::super::jacobian::jacobians_at(&geo, &pose, l5, c, "pose", 0).unwrap();
        let m = manipulability_at(&geo, &pose, l5, c, Inputs::WithL5).unwrap();
        let mut w = [0.0; 5];
        w[..4].copy_from_slice(geo.max_rate());
        w[4] = 0.05;
        let w = nalgebra::Matrix5::from_diagonal(&nalgebra::Vector5::from(w));
        for (jac, part) in [(j.j_t5.unwrap(), m.trans), (j.j_r5.unwrap(), m.rot)] {
            let mut sv: Vec<f64> = (jac * w).singular_values().iter().copied().collect();
            sv.sort_by(|a, b| b.total_cmp(a));
            for k in 0..3 {
                assert!((part.singular_values[k] - sv[k]).abs() < 1e-13 * sv[0]);
            }
        }
        // A fifth input can only add speed: every σ is at least the 4-input one.
        let m4 = manipulability_at(&geo, &pose, l5, c, Inputs::FixedL5).unwrap();
        for k in 0..3 {
            assert!(m.rot.singular_values[k] >= m4.rot.singular_values[k] * (1.0 - 1e-12));
        }
        let no_l5 = Geometry::new(
            geo.base().map(|v| v.into()),
            geo.platform().map(|v| v.into()),
            *geo.stroke(),
            *geo.max_rate(),
        )
        .unwrap();
        assert!(manipulability_at(&no_l5, &pose, 0.0, c, Inputs::WithL5).is_err());
    }
}
