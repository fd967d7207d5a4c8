//! Rotation and inverse kinematics (docs/model.md).
//!
//! The `*_of` kernels are generic over [`Real`] (one pose or a group of
//! lanes); the plain functions are the one-pose, validated, nalgebra-typed API.

use nalgebra::{Matrix3, Vector4};

use super::geometry::{check_length, Geometry, ACTUATORS, ON_L5};
use super::pose::{Pose, Trig};
use crate::core::error::{Error, Result};
use crate::core::numerics::linalg::M4;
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

/// The base points `B_i` (m): the geometry's, except that with an l5 the
/// base joint of l1 and l4 is `E(l5) = A + l5·u` (docs/model.md). Without
/// an l5, `l5` is not used.
#[inline(always)]
pub fn bases_of<T: Real>(geo: &Geometry, l5: T) -> [V3<T>; ACTUATORS] {
    let mut bases = [[T::splat(0.0); 3]; ACTUATORS];
    for (b, g) in bases.iter_mut().zip(geo.base()) {
        *b = splat((*g).into());
    }
    if let Some(j) = geo.l5() {
        let a: V3<T> = splat((*j.anchor()).into());
        let u: V3<T> = splat((*j.direction()).into());
        let e = [a[0] + l5 * u[0], a[1] + l5 * u[1], a[2] + l5 * u[2]];
        for i in ON_L5 {
            bases[i] = e;
        }
    }
    bases
}

/// Leg vectors and lengths at pose `t`, with l5 at `l5` (unused without an
/// l5). Requires `n_z > 0`.
#[inline(always)]
pub fn legs_of<T: Real>(geo: &Geometry, t: &Trig<T>, l5: T) -> Legs<T> {
    let r = rotation_of(t);
    let n = [r[0][2], r[1][2], r[2][2]];
    let s = t.z / n[2];
    let c = [s * n[0], s * n[1], s * n[2]];
    let bases = bases_of(geo, l5);
    let mut rb = [[T::splat(0.0); 3]; ACTUATORS];
    let mut l = rb;
    let mut length = [T::splat(0.0); ACTUATORS];
    for i in 0..ACTUATORS {
        let b: V3<T> = splat(geo.platform()[i].into());
        let base = bases[i];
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

/// `∂R/∂roll`, `∂R/∂pitch` and `∂R/∂yaw`, entry by entry.
#[inline(always)]
pub fn rotation_derivatives_of<T: Real>(t: &Trig<T>) -> [M3<T>; 3] {
    let Trig {
        sr,
        cr,
        sp,
        cp,
        sy,
        cy,
        ..
    } = *t;
    let zero = T::splat(0.0);
    [
        [
            [zero, cy * sp * cr + sy * sr, sy * cr - cy * sp * sr],
            [zero, sy * sp * cr - cy * sr, -(sy * sp * sr) - cy * cr],
            [zero, cp * cr, -(cp * sr)],
        ],
        [
            [-(cy * sp), cy * cp * sr, cy * cp * cr],
            [-(sy * sp), sy * cp * sr, sy * cp * cr],
            [-cp, -(sp * sr), -(sp * cr)],
        ],
        [
            [
                -(sy * cp),
                -(sy * sp * sr) - cy * cr,
                cy * sr - sy * sp * cr,
            ],
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [zero, zero, zero],
        ],
    ]
}

/// The analytic derivative of the inverse kinematics, `∂L_i/∂(z, roll,
/// pitch, yaw)` (4×4; row i is actuator i; m/m and m/rad), at pose `t`
/// with its `legs` (docs/model.md). With `s = z/n_z` and `C = s·n`:
/// `∂C/∂z = n/n_z`, `∂C/∂θ = s·(∂n/∂θ − (∂n_z/∂θ / n_z)·n)`, and
/// `∂L_i/∂q = l_i·(∂C/∂q + (∂R/∂q) b_i) / L_i`. l5 is held fixed.
#[inline(always)]
pub fn length_derivative_of<T: Real>(geo: &Geometry, t: &Trig<T>, legs: &Legs<T>) -> M4<T> {
    let zero = T::splat(0.0);
    let n = legs.n;
    let k = T::splat(1.0) / n[2];
    let s = t.z * k;
    let dr = rotation_derivatives_of(t);
    let mut out = [[zero; 4]; ACTUATORS];
    // One division per leg: the divider is the kernels' bottleneck.
    let mut inv_length = [zero; ACTUATORS];
    for (x, &l) in inv_length.iter_mut().zip(&legs.length) {
        *x = T::splat(1.0) / l;
    }
    // Column 0: z moves C along n/n_z; R does not change.
    let dc_z = [n[0] * k, n[1] * k, n[2] * k];
    for (i, row) in out.iter_mut().enumerate() {
        row[0] = dot(&legs.l[i], &dc_z) * inv_length[i];
    }
    for (q, d) in dr.iter().enumerate() {
        let dn = [d[0][2], d[1][2], d[2][2]];
        let ratio = dn[2] * k;
        let dc = [
            s * (dn[0] - ratio * n[0]),
            s * (dn[1] - ratio * n[1]),
            s * (dn[2] - ratio * n[2]),
        ];
        for (i, row) in out.iter_mut().enumerate() {
            let b: V3<T> = splat(geo.platform()[i].into());
            let mut dl = [zero; 3];
            for (x, (dcx, dr_row)) in dl.iter_mut().zip(dc.iter().zip(d)) {
                *x = *dcx + (dr_row[0] * b[0] + dr_row[1] * b[1] + dr_row[2] * b[2]);
            }
            row[q + 1] = dot(&legs.l[i], &dl) * inv_length[i];
        }
    }
    out
}

/// Checks one pose: finite, `|z| <= MAX_LENGTH`, and `n_z > 0`. `index` is its row in `argument`.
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
    // z is a length: within the accepted range (docs/model.md).
    check_length(argument, 4 * index, pose.z)?;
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

/// Checks one value of l5 given per pose: finite, at most
/// [`MAX_LENGTH`](super::geometry::MAX_LENGTH) in magnitude. `index` is its flat
/// position in `argument`.
pub fn check_l5(argument: &'static str, index: usize, l5: f64) -> Result<f64> {
    check_length(argument, index, l5)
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

/// Actuator lengths `L_i` (m) at one pose, validated (docs/model.md); l5 at
/// mid-stroke.
pub fn inverse_kinematics(geo: &Geometry, pose: &Pose) -> Result<Vector4<f64>> {
    inverse_kinematics_at(geo, pose, geo.default_l5())
}

/// [`inverse_kinematics`] with l5 at `l5` (m; not used without an l5).
pub fn inverse_kinematics_at(geo: &Geometry, pose: &Pose, l5: f64) -> Result<Vector4<f64>> {
    let t = check_pose("pose", 0, pose)?;
    let l5 = check_l5("l5", 0, l5)?;
    let legs = legs_of(geo, &t, l5);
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

    /// The analytic `∂L/∂(z, roll, pitch, yaw)` against central differences.
    #[test]
    fn length_derivative_matches_finite_differences() {
        let geo = Geometry::default_oscillator();
        for (p, l5) in [
            ([0.8, 0.0, 0.0, 0.0], 0.3),
            ([0.72, 0.11, -0.07, 0.23], 0.2),
            ([0.95, -0.2, 0.15, -2.5], 0.41),
        ] {
            let pose = Pose::from_array(p);
            let t = pose.trig();
            let d = length_derivative_of(&geo, &t, &legs_of(&geo, &t, l5));
            let h = 1e-6;
            for q in 0..4 {
                let (mut up, mut down) = (p, p);
                up[q] += h;
                down[q] -= h;
                let lu = inverse_kinematics_at(&geo, &Pose::from_array(up), l5).unwrap();
                let ld = inverse_kinematics_at(&geo, &Pose::from_array(down), l5).unwrap();
                for i in 0..4 {
                    let fd = (lu[i] - ld[i]) / (2.0 * h);
                    assert!(
                        (d[i][q] - fd).abs() < 1e-8,
                        "{p:?} dL{}/dq{q}: {} vs {fd}",
                        i + 1,
                        d[i][q]
                    );
                }
            }
        }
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
