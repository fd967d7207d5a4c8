//! What a task gives the kernel at one set of task coordinates: the
//! platform's rotation `R` and position `p`, the twist basis `G` (6×M,
//! `(v, ω) = G e`), the full pose `(x, y, z, roll, pitch, yaw)`, and
//! whether the pose was found (a task that solves parasitic components
//! may fail to).

use crate::core::error::Result;
use crate::core::numerics::real::{Pack, Real};
use crate::core::numerics::vec3::{M3, V3};

/// The platform at one point of the task, in lanes of `P`.
#[derive(Debug, Clone, Copy)]
pub struct Placement<P: Real, const M: usize> {
    /// Rotation of the platform frame (base frame).
    pub r: M3<P>,
    /// Position of the platform frame's origin (m, base frame).
    pub p: V3<P>,
    /// Twist basis: `(v, ω) = G e`, rows `v_x, v_y, v_z, ω_x, ω_y, ω_z`.
    pub g: [[P; M]; 6],
    /// `(x, y, z, roll, pitch, yaw)` with `R = Rz(yaw)·Ry(pitch)·Rx(roll)`.
    pub full: [P; 6],
    /// False where the task could not place the platform (NaN results).
    pub solved: P::Mask,
}

/// A task: `M` coordinates, their chart, and the map to the platform.
pub trait Task<const M: usize>: Sync {
    /// Checks one row of task coordinates (scalar); errors name `argument`
    /// and the flat index `M·row + k` of the bad value.
    fn check(&self, argument: &'static str, row: usize, e: &[f64; M]) -> Result<()>;
    /// The platform at task coordinates `e` (already checked).
    fn place<P: Pack>(&self, e: &[P; M]) -> Placement<P, M>;
}

/// `(sin x, cos x)` lane by lane, by the standard library (as the
/// oscillator's one-pose functions).
#[inline(always)]
pub fn sin_cos<P: Pack>(x: P) -> (P, P) {
    let a = x.store();
    let mut s = a;
    let mut c = a;
    for ((sk, ck), &xk) in s
        .as_mut()
        .iter_mut()
        .zip(c.as_mut().iter_mut())
        .zip(a.as_ref())
    {
        (*sk, *ck) = xk.sin_cos();
    }
    (P::load(&s), P::load(&c))
}

/// `atan2(y, x)` lane by lane.
#[inline(always)]
pub fn atan2<P: Pack>(y: P, x: P) -> P {
    let (a, b) = (y.store(), x.store());
    let mut out = a;
    for ((o, &yk), &xk) in out.as_mut().iter_mut().zip(a.as_ref()).zip(b.as_ref()) {
        *o = yk.atan2(xk);
    }
    P::load(&out)
}

/// Sines and cosines of roll, pitch and yaw.
#[derive(Debug, Clone, Copy)]
pub struct Angles<T> {
    pub sr: T,
    pub cr: T,
    pub sp: T,
    pub cp: T,
    pub sy: T,
    pub cy: T,
}

impl<P: Pack> Angles<P> {
    /// Of `roll`, `pitch`, `yaw` (rad).
    #[inline(always)]
    pub fn of(roll: P, pitch: P, yaw: P) -> Self {
        let (sr, cr) = sin_cos(roll);
        let (sp, cp) = sin_cos(pitch);
        let (sy, cy) = sin_cos(yaw);
        Self {
            sr,
            cr,
            sp,
            cp,
            sy,
            cy,
        }
    }
}

/// `R = Rz(yaw)·Ry(pitch)·Rx(roll)`, entry by entry (the oscillator's
/// operation order).
#[inline(always)]
pub fn rotation<T: Real>(t: &Angles<T>) -> M3<T> {
    let Angles {
        sr,
        cr,
        sp,
        cp,
        sy,
        cy,
    } = *t;
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// The angular velocity per unit rate of each angle, `ω = E (roll̇,
/// pitcḣ, yaẇ)`: `E_roll = Rz Ry e_x`, `E_pitch = Rz e_y`, `E_yaw = e_z`.
#[inline(always)]
pub fn euler_rates<T: Real>(t: &Angles<T>) -> [V3<T>; 3] {
    let zero = T::splat(0.0);
    [
        [t.cy * t.cp, t.sy * t.cp, -t.sp],
        [-t.sy, t.cy, zero],
        [zero, zero, T::splat(1.0)],
    ]
}

/// `R v`.
#[inline(always)]
pub fn rotate<T: Real>(r: &M3<T>, v: &V3<T>) -> V3<T> {
    let mut out = [T::splat(0.0); 3];
    for (o, row) in out.iter_mut().zip(r) {
        *o = row[0] * v[0] + row[1] * v[1] + row[2] * v[2];
    }
    out
}
