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

/// Task coordinates with the sines and cosines of the angles among them
/// ([`Task::ANGLES`]; the other entries of `sin` and `cos` are not read),
/// so that a grid computes them once per axis value, not per pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coords<T, const M: usize> {
    /// The coordinates.
    pub value: [T; M],
    /// `sin(value[k])` where `ANGLES[k]`.
    pub sin: [T; M],
    /// `cos(value[k])` where `ANGLES[k]`.
    pub cos: [T; M],
}

impl<const M: usize> Coords<f64, M> {
    /// `value` with the sines and cosines of the `angles` (by the standard
    /// library, as every kernel's).
    #[inline(always)]
    pub fn of(value: [f64; M], angles: &[bool; M]) -> Self {
        let mut sin = [0.0; M];
        let mut cos = [1.0; M];
        for k in 0..M {
            if angles[k] {
                (sin[k], cos[k]) = value[k].sin_cos();
            }
        }
        Self { value, sin, cos }
    }
}

/// A task: `M` coordinates, their chart, and the map to the platform.
///
/// Besides the placement, a task may give the products with its twist
/// basis that the kernel needs ([`Task::j_omega`], [`Task::g_rows`]) in a
/// form that uses `G`'s structure; the defaults are the plain products.
pub trait Task<const M: usize>: Sync {
    /// Which coordinates are angles whose sines and cosines `place` reads.
    const ANGLES: [bool; M];
    /// Checks one row of task coordinates (scalar); errors name `argument`
    /// and the flat index `M·row + k` of the bad value.
    fn check(&self, argument: &'static str, row: usize, e: &Coords<f64, M>) -> Result<()>;
    /// The platform at task coordinates `e` (already checked).
    fn place<P: Pack>(&self, e: &Coords<P, M>) -> Placement<P, M>;
    /// `J_ω = J_b G` (M×M), each entry summed over the six twist components
    /// in order (a task may skip the terms its `G` makes exact zeros of,
    /// which changes at most the sign of a zero).
    #[inline(always)]
    fn j_omega<P: Pack>(&self, j_b: &[[P; 6]; M], pl: &Placement<P, M>) -> [[P; M]; M] {
        j_omega_product(j_b, &pl.g)
    }
    /// `G[first..first + 3] · J` (3×C), `first` 0 (`J_T`) or 3 (`J_R`),
    /// each entry summed over `M` in order (as [`Task::j_omega`], a task
    /// may skip exact zeros and ones).
    #[inline(always)]
    fn g_rows<P: Pack, const C: usize>(
        &self,
        pl: &Placement<P, M>,
        first: usize,
        j: &[[P; C]; M],
    ) -> [[P; C]; 3] {
        g_rows_product(&pl.g, first, j)
    }
}

/// `J_b G`, each entry summed over the six twist components in order.
#[inline(always)]
pub fn j_omega_product<P: Real, const N: usize>(j_b: &[[P; 6]; N], g: &[[P; N]; 6]) -> [[P; N]; N] {
    let mut out = [[P::splat(0.0); N]; N];
    for (o, row) in out.iter_mut().zip(j_b) {
        for (k, x) in o.iter_mut().enumerate() {
            *x = row[0] * g[0][k]
                + row[1] * g[1][k]
                + row[2] * g[2][k]
                + row[3] * g[3][k]
                + row[4] * g[4][k]
                + row[5] * g[5][k];
        }
    }
    out
}

/// `G[first..first + 3] · J`, each entry summed over `N` in order.
#[inline(always)]
pub fn g_rows_product<P: Real, const N: usize, const C: usize>(
    g: &[[P; N]; 6],
    first: usize,
    j: &[[P; C]; N],
) -> [[P; C]; 3] {
    let mut out = [[P::splat(0.0); C]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        let gr = &g[first + r];
        for (c, x) in row.iter_mut().enumerate() {
            let mut s = gr[0] * j[0][c];
            for k in 1..N {
                s = s + gr[k] * j[k][c];
            }
            *x = s;
        }
    }
    out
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
    /// Of coordinates `roll`, `pitch`, `yaw` of `c` (their sines and
    /// cosines, already computed).
    #[inline(always)]
    pub fn at<const M: usize>(c: &Coords<P, M>, roll: usize, pitch: usize, yaw: usize) -> Self {
        Self {
            sr: c.sin[roll],
            cr: c.cos[roll],
            sp: c.sin[pitch],
            cp: c.cos[pitch],
            sy: c.sin[yaw],
            cy: c.cos[yaw],
        }
    }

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
