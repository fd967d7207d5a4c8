//! The oscillator's own per-pose kernel, as it was before the general
//! model's kernel ([`super::general`]) took its place: kept for the tests,
//! which check that the general kernel gives its every bit (up to the sign
//! of a zero) on every instruction-set path.

use super::geometry::{Geometry, ACTUATORS};
use nalgebra::{Matrix3x4, Matrix3x5, Matrix4, Matrix4x5, Matrix4x6, Matrix6x4};

use super::geometry::ON_L5;
use super::jacobian::{Constraint, Jacobians, SINGULAR_RCOND};
use super::kinematics::{check_l5, check_lengths, check_pose, legs_of, Legs, ZERO_LENGTH};
use super::measures::{Inputs, Part, PartMeasures, PoseMeasures};
use super::pose::{Pose, Trig};
use crate::core::error::Result;
use crate::core::numerics::linalg::{inverse4_rcond, pow2_scale, svd3_scaled_many, M34, M3C, M4};
use crate::core::numerics::real::{Mask, Real};
use crate::core::numerics::vec3::{cross, dot, M3, V3};

/// `C_3 = 4π/3`.
const C3: f64 = 4.0 * std::f64::consts::PI / 3.0;

/// `J'_T` and `J'_R` at a pose (`C` inputs), zero where singular, and the flags.
struct Weighted<T: Real, const C: usize> {
    trans: M3C<T, C>,
    rot: M3C<T, C>,
    singular: T::Mask,
    legs_length: [T; ACTUATORS],
    /// The power of two the weights were divided by: `J'` is `rate_factor`
    /// times `trans`, `rot`.
    rate_factor: f64,
}

#[inline(always)]
fn weighted_of<T: Real, const C: usize>(
    geo: &Geometry,
    legs: &Legs<T>,
    constraint: Constraint,
) -> Weighted<T, C> {
    let map = task_map_of(legs, constraint);
    let j_omega = j_omega_of(legs, &map);
    let (inv, rcond) = inverse4_rcond(&j_omega);
    let singular = is_singular(rcond);
    // J_v W = J_ω⁻¹ diag(L ∘ w) (and, with a fifth input, the column
    // J_ω⁻¹ a5 w5). Singular lanes get zeros, so that the SVD sees finite
    // numbers; their results are replaced by NaN afterwards.
    let zero = T::splat(0.0);
    let (w, w5, rate_factor) = weights(geo);
    let mut scale = [zero; ACTUATORS];
    for (s, (&l, &w)) in scale.iter_mut().zip(legs.length.iter().zip(&w)) {
        *s = l * T::splat(w);
    }
    let mut jv_w = [[zero; C]; 4];
    for (row, inv_row) in jv_w.iter_mut().zip(&inv) {
        for (x, (&y, &s)) in row.iter_mut().zip(inv_row.iter().zip(&scale)) {
            *x = T::select(singular, zero, y * s);
        }
    }
    if C > ACTUATORS {
        let w5 = T::splat(w5);
        let column = j_v5_column_of(&inv, &l5_column_of(geo, legs));
        for (row, &x) in jv_w.iter_mut().zip(&column) {
            row[ACTUATORS] = T::select(singular, zero, x * w5);
        }
    }
    Weighted {
        trans: j_t_cols_of(&map, &jv_w),
        rot: j_r_of(&jv_w),
        singular,
        legs_length: legs.length,
        rate_factor,
    }
}

/// The weights `w_1 … w_4` and `w5` (0 without an l5) divided by a power of
/// two `f`, and `f`: 1 when the largest weight is within `[2⁻⁵⁰, 2⁵⁰)`, else
/// the factor that brings it into `[1/2, 2)`. `J W = f·(J W/f)` exactly, so
/// weights of any magnitude give the same `J W / f` (docs/model.md, "Range of
/// magnitudes").
#[inline(always)]
fn weights(geo: &Geometry) -> ([f64; ACTUATORS], f64, f64) {
    let mut w = *geo.max_rate();
    let mut w5 = geo.l5().map_or(0.0, |j| j.max_rate());
    let largest = w.iter().fold(w5, |m, &x| m.max(x));
    if (RATE_MIN..RATE_MAX).contains(&largest) {
        return (w, w5, 1.0);
    }
    let (up, down) = pow2_scale(largest);
    for x in w.iter_mut() {
        *x *= up;
    }
    w5 *= up;
    (w, w5, down)
}

/// Weights within `[RATE_MIN, RATE_MAX)` are used as given.
const RATE_MIN: f64 = 1.0 / (1u64 << 50) as f64;
const RATE_MAX: f64 = (1u64 << 50) as f64;

/// The measures from the singular values `s` of `J'/f` (`f` a power of
/// two): the volume's product is formed before scaling back, so that it
/// overflows or underflows only where the true volume does.
#[inline(always)]
fn part_of<T: Real>(s: [T; 3], f: T, singular: T::Mask) -> PartMeasures<T> {
    let nan = T::splat(f64::NAN);
    let volume = T::splat(C3) * s[0] * s[1] * s[2] * f * f * f;
    PartMeasures {
        // Explicit elements, not `array::map`: a closure left out of line
        // would lose the caller's SIMD target features.
        singular_values: [
            T::select(singular, nan, s[0] * f),
            T::select(singular, nan, s[1] * f),
            T::select(singular, nan, s[2] * f),
        ],
        volume: T::select(singular, nan, volume),
        isotropy: T::select(singular, nan, s[2] / s[0]),
    }
}

/// Every length within its stroke (inclusive), and `l5` within its own
/// where the geometry has an l5; false where a value is NaN.
#[inline(always)]
pub fn reachable_of<T: Real>(geo: &Geometry, lengths: &[T; ACTUATORS], l5: T) -> T::Mask {
    let mut reachable = <T::Mask as Mask>::splat(true);
    for (&l, &[lo, hi]) in lengths.iter().zip(geo.stroke()) {
        reachable = reachable & T::splat(lo).le(l) & l.le(T::splat(hi));
    }
    if let Some(j) = geo.l5() {
        let [lo, hi] = j.stroke();
        reachable = reachable & T::splat(lo).le(l5) & l5.le(T::splat(hi));
    }
    reachable
}

/// The per-pose kernel: lengths, flags and both parts' measures, with `C`
/// inputs (4: l5 fixed; 5: with l5's rate) and l5 at `l5`. Requires a pose
/// with `n_z > 0`; zero-length actuators are reported in the result.
#[inline(always)]
pub fn pose_measures_of<T: Real, const C: usize>(
    geo: &Geometry,
    t: &Trig<T>,
    l5: T,
    constraint: Constraint,
) -> PoseMeasures<T> {
    let legs = legs_of(geo, t, l5);
    let w = weighted_of::<T, C>(geo, &legs, constraint);
    let [(trans, _, ft), (rot, _, fr)] = svd3_scaled_many::<T, C, 2, false>([w.trans, w.rot]);
    let rate = T::splat(w.rate_factor);
    let reachable = reachable_of(geo, &w.legs_length, l5);
    let mut zero_length = <T::Mask as Mask>::splat(false);
    for &l in &w.legs_length {
        zero_length = zero_length | l.lt(T::splat(ZERO_LENGTH));
    }
    PoseMeasures {
        lengths: w.legs_length,
        reachable,
        singular: w.singular,
        zero_length,
        trans: part_of(trans, ft * rate, w.singular),
        rot: part_of(rot, fr * rate, w.singular),
    }
}

/// One part's measures at a pose with l5 held fixed, and whether the pose
/// is singular: [`pose_measures_of`]'s work for one part only (one SVD).
#[inline(always)]
pub fn part_measures_of<T: Real>(
    geo: &Geometry,
    legs: &Legs<T>,
    constraint: Constraint,
    part: Part,
) -> (PartMeasures<T>, T::Mask) {
    let w = weighted_of::<T, 4>(geo, legs, constraint);
    let j = match part {
        Part::Trans => &w.trans,
        Part::Rot => &w.rot,
    };
    let [(s, _, f)] = svd3_scaled_many::<T, 4, 1, false>([*j]);
    (
        part_of(s, f * T::splat(w.rate_factor), w.singular),
        w.singular,
    )
}

/// [`super::measures::manipulability_at`] by this module's own kernel ([`pose_measures_of`]),
/// which the general one must match bit for bit.
pub fn manipulability_own(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    constraint: Constraint,
    inputs: Inputs,
) -> Result<PoseMeasures<f64>> {
    let t = check_pose("pose", 0, pose)?;
    let l5 = check_l5("l5", 0, l5)?;
    let m = match inputs.check(geo)? {
        Inputs::FixedL5 => pose_measures_of::<f64, 4>(geo, &t, l5, constraint),
        Inputs::WithL5 => pose_measures_of::<f64, 5>(geo, &t, l5, constraint),
    };
    check_lengths("pose", 0, &m.lengths)?;
    Ok(m)
}

/// The task map `V = d·ż + M·ω` of the module docs.
#[derive(Debug, Clone, Copy)]
pub struct TaskMap<T> {
    /// Velocity of C per unit `ż` (ω = 0).
    pub d: V3<T>,
    /// Velocity of C per unit ω (ż = 0).
    pub m: M3<T>,
}

/// `G`'s velocity rows for the given constraint model.
#[inline(always)]
pub fn task_map_of<T: Real>(legs: &Legs<T>, constraint: Constraint) -> TaskMap<T> {
    let zero = T::splat(0.0);
    let d = match constraint {
        Constraint::Exact => {
            let k = T::splat(1.0) / legs.n[2];
            [legs.n[0] * k, legs.n[1] * k, T::splat(1.0)]
        }
        Constraint::Paper => [zero, zero, T::splat(1.0)],
    };
    let [cx, cy, cz] = legs.c;
    // −[C]× = [[0, Cz, −Cy], [−Cz, 0, Cx], [Cy, −Cx, 0]].
    let neg_cross = [[zero, cz, -cy], [-cz, zero, cx], [cy, -cx, zero]];
    let c_prime = [cy, -cx, zero];
    let mut m = neg_cross;
    for (row, &dr) in m.iter_mut().zip(&d) {
        for (x, &cp) in row.iter_mut().zip(&c_prime) {
            *x = *x - dr * cp;
        }
    }
    TaskMap { d, m }
}

/// `J_ω = J_b·G` (4×4), row by row as in the module docs.
#[inline(always)]
pub fn j_omega_of<T: Real>(legs: &Legs<T>, map: &TaskMap<T>) -> M4<T> {
    let mut j = [[T::splat(0.0); 4]; 4];
    for (i, row) in j.iter_mut().enumerate() {
        let l = &legs.l[i];
        let moment = cross(&legs.rb[i], l);
        row[0] = dot(l, &map.d);
        for k in 0..3 {
            row[k + 1] = l[0] * map.m[0][k] + l[1] * map.m[1][k] + l[2] * map.m[2][k] + moment[k];
        }
    }
    j
}

/// `J_v = J_ω⁻¹·J_a` with `J_a = diag(L)`, and the reciprocal condition
/// number of `J_ω`. Not yet masked: see [`is_singular`].
#[inline(always)]
pub fn j_v_of<T: Real>(j_omega: &M4<T>, length: &[T; ACTUATORS]) -> (M4<T>, T) {
    let (inv, rcond) = inverse4_rcond(j_omega);
    let mut j_v = inv;
    for row in j_v.iter_mut() {
        for (x, &l) in row.iter_mut().zip(length) {
            *x = *x * l;
        }
    }
    (j_v, rcond)
}

/// True where `rcond` is below [`SINGULAR_RCOND`] or NaN.
#[inline(always)]
pub fn is_singular<T: Real>(rcond: T) -> T::Mask {
    !T::splat(SINGULAR_RCOND).le(rcond)
}

/// The l5 column `a5` of `J_a L̇ + a5 l̇5 = J_ω E`: `l_i·u` for l1 and l4,
/// 0 for l2 and l3 (m). Zero without an l5.
#[inline(always)]
pub fn l5_column_of<T: Real>(geo: &Geometry, legs: &Legs<T>) -> [T; ACTUATORS] {
    let mut a5 = [T::splat(0.0); ACTUATORS];
    if let Some(j) = geo.l5() {
        let u = [
            T::splat(j.direction().x),
            T::splat(j.direction().y),
            T::splat(j.direction().z),
        ];
        for i in ON_L5 {
            a5[i] = dot(&legs.l[i], &u);
        }
    }
    a5
}

/// `J_ω⁻¹ a5`, the fifth column of `J_v5`.
#[inline(always)]
pub fn j_v5_column_of<T: Real>(inv: &M4<T>, a5: &[T; ACTUATORS]) -> [T; 4] {
    let mut out = [T::splat(0.0); 4];
    for (o, row) in out.iter_mut().zip(inv) {
        *o = row[0] * a5[0] + row[1] * a5[1] + row[2] * a5[2] + row[3] * a5[3];
    }
    out
}

/// `J_T = G[0:3, :]·J_v = d ⊗ J_v[0, :] + M·J_v[1:4, :]` (3×4).
#[inline(always)]
pub fn j_t_of<T: Real>(map: &TaskMap<T>, j_v: &M4<T>) -> M34<T> {
    j_t_cols_of(map, j_v)
}

/// [`j_t_of`] for a `J_v` of `C` columns (4, or 5 with l5's).
#[inline(always)]
pub fn j_t_cols_of<T: Real, const C: usize>(map: &TaskMap<T>, j_v: &[[T; C]; 4]) -> M3C<T, C> {
    let mut out = [[T::splat(0.0); C]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = map.d[r] * j_v[0][c]
                + map.m[r][0] * j_v[1][c]
                + map.m[r][1] * j_v[2][c]
                + map.m[r][2] * j_v[3][c];
        }
    }
    out
}

/// `J_R = J_v[1:4, :]` (3×4, or 3×5 with l5's column).
#[inline(always)]
pub fn j_r_of<T: Real, const C: usize>(j_v: &[[T; C]; 4]) -> M3C<T, C> {
    [j_v[1], j_v[2], j_v[3]]
}

/// `J_v` with a fifth column appended.
#[inline(always)]
pub fn with_column<T: Real>(j_v: &M4<T>, column: &[T; 4]) -> [[T; 5]; 4] {
    let mut out = [[T::splat(0.0); 5]; 4];
    for ((o, row), &x) in out.iter_mut().zip(j_v).zip(column) {
        o[..4].copy_from_slice(row);
        o[4] = x;
    }
    out
}

/// [`super::jacobian::jacobians_at`] by this module's own kernel.
///
/// `argument` and `index` name the pose in errors; `l5` is named `"l5"` at
/// the same index.
pub fn jacobians_own(
    geo: &Geometry,
    pose: &Pose,
    l5: f64,
    constraint: Constraint,
    argument: &'static str,
    index: usize,
) -> Result<Jacobians> {
    let t = check_pose(argument, index, pose)?;
    let l5 = check_l5("l5", index, l5)?;
    let legs = legs_of(geo, &t, l5);
    check_lengths(argument, index, &legs.length)?;
    let map = task_map_of(&legs, constraint);
    let j_omega = j_omega_of(&legs, &map);
    let (j_v, rcond) = j_v_of(&j_omega, &legs.length);
    let singular = is_singular(rcond);
    let nan_if = |x: f64| if singular { f64::NAN } else { x };
    let j_t = j_t_of(&map, &j_v);
    let j_r = j_r_of(&j_v);
    let (j_v5, j_t5, j_r5) = match geo.l5() {
        None => (None, None, None),
        Some(_) => {
            let (inv, _) = inverse4_rcond(&j_omega);
            let column = j_v5_column_of(&inv, &l5_column_of(geo, &legs));
            let j_v5 = with_column(&j_v, &column);
            let j_t5 = j_t_cols_of(&map, &j_v5);
            let j_r5 = j_r_of(&j_v5);
            (
                Some(Matrix4x5::from_fn(|r, c| nan_if(j_v5[r][c]))),
                Some(Matrix3x5::from_fn(|r, c| nan_if(j_t5[r][c]))),
                Some(Matrix3x5::from_fn(|r, c| nan_if(j_r5[r][c]))),
            )
        }
    };
    let mut g = Matrix6x4::zeros();
    for r in 0..3 {
        g[(r, 0)] = map.d[r];
        for c in 0..3 {
            g[(r, c + 1)] = map.m[r][c];
        }
        // ω passes through: G[3 + r, 1 + r] = 1.
        g[(r + 3, r + 1)] = 1.0;
    }
    Ok(Jacobians {
        j_b: Matrix4x6::from_fn(|i, k| {
            if k < 3 {
                legs.l[i][k]
            } else {
                cross(&legs.rb[i], &legs.l[i])[k - 3]
            }
        }),
        g,
        j_omega: Matrix4::from_fn(|r, c| j_omega[r][c]),
        j_v: Matrix4::from_fn(|r, c| nan_if(j_v[r][c])),
        j_t: Matrix3x4::from_fn(|r, c| nan_if(j_t[r][c])),
        j_r: Matrix3x4::from_fn(|r, c| nan_if(j_r[r][c])),
        lengths: legs.length,
        rcond,
        singular,
        j_v5,
        j_t5,
        j_r5,
    })
}
