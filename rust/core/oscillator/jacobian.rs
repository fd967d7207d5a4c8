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

use nalgebra::{Matrix3x4, Matrix3x5, Matrix4, Matrix4x5, Matrix4x6, Matrix6x4};

use super::geometry::{Geometry, ACTUATORS, ON_L5};
use super::kinematics::{check_l5, check_lengths, check_pose, legs_of, Legs};
use super::pose::Pose;
use crate::core::choice::Choice;
use crate::core::error::Result;
use crate::core::numerics::linalg::{inverse4_rcond, M34, M3C, M4};
use crate::core::numerics::real::Real;
use crate::core::numerics::vec3::{cross, dot, M3, V3};

/// A pose is singular when the reciprocal condition number of `J_ω` in the
/// 1-norm, `1 / (‖J_ω‖₁ ‖J_ω⁻¹‖₁)`, is below this (or not a number). Its
/// velocity Jacobians and measures are then NaN and its `singular` flag set.
pub const SINGULAR_RCOND: f64 = 1e-12;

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

/// The Jacobians at one validated pose, with l5 at `l5` (not used without
/// an l5).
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

/// The Jacobians at one pose, l5 at mid-stroke (errors name `"pose"`).
pub fn jacobians(geo: &Geometry, pose: &Pose, constraint: Constraint) -> Result<Jacobians> {
    jacobians_at(geo, pose, geo.default_l5(), constraint, "pose", 0)
}

#[cfg(test)]
mod tests {
    use super::*;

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
