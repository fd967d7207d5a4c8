//! Poses of the upper plate (docs/model.md): `(z, roll, pitch, yaw)`.

use crate::core::numerics::real::Real;

/// A pose: the height `z` of C (m) and the fixed-axis roll, pitch and yaw of
/// the upper plate (rad), with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Height of C above O (m).
    pub z: f64,
    /// Rotation about the base x axis (rad).
    pub roll: f64,
    /// Rotation about the base y axis (rad).
    pub pitch: f64,
    /// Rotation about the base z axis (rad).
    pub yaw: f64,
}

impl Pose {
    /// A pose from `(z, roll, pitch, yaw)`.
    pub const fn new(z: f64, roll: f64, pitch: f64, yaw: f64) -> Self {
        Self {
            z,
            roll,
            pitch,
            yaw,
        }
    }

    /// A pose from the array `[z, roll, pitch, yaw]`.
    pub const fn from_array(p: [f64; 4]) -> Self {
        Self::new(p[0], p[1], p[2], p[3])
    }

    /// The pose as `[z, roll, pitch, yaw]`.
    pub const fn to_array(self) -> [f64; 4] {
        [self.z, self.roll, self.pitch, self.yaw]
    }

    /// The sines and cosines the kernels work from.
    pub fn trig(self) -> Trig<f64> {
        let (sr, cr) = self.roll.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        Trig {
            z: self.z,
            sr,
            cr,
            sp,
            cp,
            sy,
            cy,
        }
    }
}

/// A pose given by `z` and the sines and cosines of its angles; with
/// `T = Lanes<W>`, `W` poses at once. Grids precompute these per axis.
#[derive(Debug, Clone, Copy)]
pub struct Trig<T> {
    pub z: T,
    pub sr: T,
    pub cr: T,
    pub sp: T,
    pub cp: T,
    pub sy: T,
    pub cy: T,
}

impl<T: Real> Trig<T> {
    /// `n_z = cos(roll)·cos(pitch)`, the vertical component of the casing axis.
    #[inline(always)]
    pub fn n_z(&self) -> T {
        self.cp * self.cr
    }
}

/// `n` deterministic poses spread over the default workspace, for tests:
/// z in [0.6, 1.0] m, roll and pitch within ±0.17 rad, yaw within ±0.26 rad.
#[cfg(test)]
pub fn test_poses(n: usize) -> Vec<[f64; 4]> {
    (0..n)
        .map(|i| {
            let x = i as f64;
            [
                0.6 + 0.4 * (x * 0.37).sin().abs(),
                0.17 * (x * 1.3).sin(),
                0.17 * (x * 0.7).cos(),
                0.26 * (x * 0.11).sin(),
            ]
        })
        .collect()
}
