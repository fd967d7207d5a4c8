//! Rotation and inverse kinematics (docs/model.md).
//!
//! The `*_of` kernels are generic over [`Real`] (one pose or a group of
//! lanes); the plain functions are the one-pose, validated, nalgebra-typed API.

use nalgebra::{Matrix3, Vector4};

use super::geometry::{Geometry, ACTUATORS};
use super::pose::{Pose, Trig};
use crate::core::error::{Error, Result};
use crate::core::numerics::real::Real;
use crate::core::numerics::vec3::{dot, splat, M3, V3};

/// Actuators shorter than this (m) count as zero-length: the pose is rejected.
pub const ZERO_LENGTH: f64 = 1e-9;

/// Everything the Jacobians need about the four legs at one pose.
#[derive(Debug, Clone, Copy)]
pub struct Legs<T> {
    /// Casing axis `n = R e_z` (unit vector, base frame).
    pub n: V3<T>,
    /// Centre C of the upper plate, `(z / n_z)·n` (m).
    pub c: V3<T>,
    /// `R b_i`: platform points relative to C, in the base frame (m).
    pub rb: [V3<T>; ACTUATORS],
    /// Leg vectors `l_i = C + R b_i - B_i` (m).
    pub l: [V3<T>; ACTUATORS],
    /// Actuator lengths `L_i = |l_i|` (m).
    pub length: [T; ACTUATORS],
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, entry by entry (docs/model.md).
#[inline(always)]
pub fn rotation_of<T: Real>(t: &Trig<T>) -> M3<T> {
    let Trig {
        sr,
        cr,
        sp,
        cp,
        sy,
        cy,
        ..
    } = *t;
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Leg vectors and lengths at pose `t`. Requires `n_z > 0`.
#[inline(always)]
pub fn legs_of<T: Real>(geo: &Geometry, t: &Trig<T>) -> Legs<T> {
    let r = rotation_of(t);
    let n = [r[0][2], r[1][2], r[2][2]];
    let s = t.z / n[2];
    let c = [s * n[0], s * n[1], s * n[2]];
    let mut rb = [[T::splat(0.0); 3]; ACTUATORS];
    let mut l = rb;
    let mut length = [T::splat(0.0); ACTUATORS];
    for i in 0..ACTUATORS {
        let b: V3<T> = splat(geo.platform()[i].into());
        let base: V3<T> = splat(geo.base()[i].into());
        for k in 0..3 {
            rb[i][k] = r[k][0] * b[0] + r[k][1] * b[1] + r[k][2] * b[2];
            l[i][k] = c[k] + rb[i][k] - base[k];
        }
        length[i] = dot(&l[i], &l[i]).sqrt();
    }
    Legs {
        n,
        c,
        rb,
        l,
        length,
    }
}

/// Checks one pose: finite, and `n_z > 0`. `index` is its row in `argument`.
pub fn check_pose(argument: &'static str, index: usize, pose: &Pose) -> Result<Trig<f64>> {
    for (k, v) in pose.to_array().into_iter().enumerate() {
        if !v.is_finite() {
            return Err(Error::NonFinite {
                argument,
                index: 4 * index + k,
                value: v,
            });
        }
    }
    let t = pose.trig();
    let n_z = t.n_z();
    if n_z <= 0.0 {
        return Err(Error::Tilted {
            argument,
            index,
            n_z,
        });
    }
    Ok(t)
}

/// Checks that no actuator is (numerically) of zero length.
pub fn check_lengths(
    argument: &'static str,
    index: usize,
    length: &[f64; ACTUATORS],
) -> Result<()> {
    match length.iter().position(|&l| l < ZERO_LENGTH) {
        None => Ok(()),
        Some(actuator) => Err(Error::ZeroLength {
            argument,
            index,
            actuator,
            length: length[actuator],
        }),
    }
}

/// The rotation matrix for one set of angles (rad).
pub fn rotation(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let t = Pose::new(0.0, roll, pitch, yaw).trig();
    let r = rotation_of(&t);
    Matrix3::from_fn(|i, j| r[i][j])
}

/// Actuator lengths `L_i` (m) at one pose, validated (docs/model.md).
pub fn inverse_kinematics(geo: &Geometry, pose: &Pose) -> Result<Vector4<f64>> {
    let t = check_pose("pose", 0, pose)?;
    let legs = legs_of(geo, &t);
    check_lengths("pose", 0, &legs.length)?;
    Ok(Vector4::from(legs.length))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_is_the_product_of_elementary_rotations() {
        let (roll, pitch, yaw) = (0.3, -0.2, 1.1);
        let rx = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::x_axis(), roll);
        let ry = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::y_axis(), pitch);
        let rz = nalgebra::Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), yaw);
        let want = (rz * ry * rx).into_inner();
        assert!((rotation(roll, pitch, yaw) - want).abs().max() < 1e-15);
    }

    #[test]
    fn neutral_pose_lengths_by_hand() {
        // At (z, 0, 0, 0): C = (0, 0, z) and l_i = (0,0,z) + b_i - B_i.
        let geo = Geometry::default_oscillator();
        let l = inverse_kinematics(&geo, &Pose::new(0.8, 0.0, 0.0, 0.0)).unwrap();
        let l1 = (0.6f64 * 0.6 + 0.6 * 0.6 + 0.5 * 0.5).sqrt();
        assert!((l[0] - l1).abs() < 1e-15 && (l[3] - l1).abs() < 1e-15);
        assert!((l[1] - 0.8).abs() < 1e-15 && (l[2] - 0.8).abs() < 1e-15);
    }

    #[test]
    fn bad_poses_are_errors() {
        let geo = Geometry::default_oscillator();
        let tilted = Pose::new(0.8, 1.6, 0.0, 0.0);
        assert!(matches!(
            inverse_kinematics(&geo, &tilted),
            Err(Error::Tilted { .. })
        ));
        let nan = Pose::new(0.8, 0.0, f64::NAN, 0.0);
        assert!(matches!(
            inverse_kinematics(&geo, &nan),
            Err(Error::NonFinite { index: 2, .. })
        ));
    }
}
