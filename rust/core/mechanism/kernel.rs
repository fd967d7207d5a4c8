//! The per-pose kernel of every machine, written once over lanes `P`, the
//! number of legs `N` (= the task's degrees of freedom) and of inputs `C`
//! (the legs, then any guide that is an input):
//!
//! ```text
//! l_i = p + R b_i − B_i,   L_i = |l_i|
//! J_b (N×6), row i = [l_iᵀ, (R b_i × l_i)ᵀ]
//! J_a (N×C) = [diag(L) | a_g],   a_g,i = l_i·u_g for the legs guide g carries
//! J_ω = J_b G (N×N),   J_v = J_ω⁻¹ J_a (N×C),   T = G J_v (6×C)
//! J_T = T[0:3],   J_R = T[3:6]
//! ```
//!
//! A pose is singular where the reciprocal condition number of `J_ω` in
//! the 1-norm is below [`SINGULAR_RCOND`] (the oscillator's criterion):
//! its velocity Jacobians and measures are NaN. `T`, `J_T`, `J_R` and the
//! measures do not depend on the basis the task chose for its velocities
//! (`G → G K` leaves `T` unchanged).

use super::frame::Frame;
use super::place::{rotate, Coords, Placement, Task};
use crate::core::numerics::linalg::{svd3_scaled_many, M3C};
use crate::core::numerics::real::{Mask, Pack, Real};
use crate::core::numerics::square::inverse_rcond;
use crate::core::numerics::vec3::{cross, dot, V3};

/// `J_ω` is singular below this reciprocal condition number (1-norm).
pub const SINGULAR_RCOND: f64 = 1e-12;

/// Legs shorter than this (m) make a pose invalid (an error).
pub const ZERO_LENGTH: f64 = 1e-9;

/// `C_3 = 4π/3`.
const C3: f64 = 4.0 * std::f64::consts::PI / 3.0;

/// The legs at one placement.
#[derive(Debug, Clone, Copy)]
pub struct Legs<P, const N: usize> {
    /// `R b_i` (m, base frame).
    pub rb: [V3<P>; N],
    /// `l_i` (m).
    pub l: [V3<P>; N],
    /// `L_i` (m).
    pub length: [P; N],
}

/// The base joints at a block of poses: the frame's, or with a guide's
/// position given per pose, its legs' joints at `A + s·u`; and whether
/// every such position is within its guide's stroke. The joints themselves
/// are computed where the legs are placed ([`Joints::base`]), so that a
/// kernel does not hold them across the placement.
#[derive(Debug, Clone, Copy)]
pub struct Joints<P: Real, const N: usize> {
    /// The guide given per pose (an index into [`Frame::guides`]) and its
    /// position `s` (m), if any.
    guide: Option<(usize, P)>,
    /// Every per-pose guide position within its stroke (inclusive).
    pub within: P::Mask,
}

impl<P: Pack, const N: usize> Joints<P, N> {
    /// The frame's joints (every guide at its held position).
    #[inline(always)]
    pub fn fixed(_frame: &Frame<N>) -> Self {
        Self {
            guide: None,
            within: <P::Mask as Mask>::splat(true),
        }
    }

    /// The frame's joints with guide `g` at `s` (m, per pose); no change
    /// for a guide the frame does not have.
    #[inline(always)]
    pub fn with_guide(frame: &Frame<N>, g: usize, s: P) -> Self {
        match frame.guides.get(g) {
            Some(line) => {
                let [lo, hi] = line.stroke;
                Self {
                    guide: Some((g, s)),
                    within: P::splat(lo).le(s) & s.le(P::splat(hi)),
                }
            }
            None => Self::fixed(frame),
        }
    }

    /// `B_i` (m): leg `i`'s base joint.
    #[inline(always)]
    pub fn base(&self, frame: &Frame<N>, i: usize) -> V3<P> {
        if let Some((g, s)) = self.guide {
            if let Some(line) = frame.guides.get(g) {
                if line.carries[i] {
                    let (a, u) = (line.anchor, line.direction);
                    return [
                        P::splat(a[0]) + s * P::splat(u[0]),
                        P::splat(a[1]) + s * P::splat(u[1]),
                        P::splat(a[2]) + s * P::splat(u[2]),
                    ];
                }
            }
        }
        frame.base[i].map(P::splat)
    }
}

/// The legs of `frame` at placement `pl` with base joints `joints`.
#[inline(always)]
pub fn legs_of<P: Pack, const N: usize, const M: usize>(
    frame: &Frame<N>,
    joints: &Joints<P, N>,
    pl: &Placement<P, M>,
) -> Legs<P, N> {
    let zero = P::splat(0.0);
    let mut rb = [[zero; 3]; N];
    let mut l = rb;
    let mut length = [zero; N];
    for i in 0..N {
        let b = [
            P::splat(frame.platform[i][0]),
            P::splat(frame.platform[i][1]),
            P::splat(frame.platform[i][2]),
        ];
        let base = joints.base(frame, i);
        rb[i] = rotate(&pl.r, &b);
        for k in 0..3 {
            l[i][k] = pl.p[k] + rb[i][k] - base[k];
        }
        length[i] = dot(&l[i], &l[i]).sqrt();
    }
    Legs { rb, l, length }
}

/// `J_b` (N×6).
#[inline(always)]
pub fn j_b_of<P: Pack, const N: usize>(legs: &Legs<P, N>) -> [[P; 6]; N] {
    let mut j = [[P::splat(0.0); 6]; N];
    for (row, (l, rb)) in j.iter_mut().zip(legs.l.iter().zip(&legs.rb)) {
        let m = cross(rb, l);
        *row = [l[0], l[1], l[2], m[0], m[1], m[2]];
    }
    j
}

/// The guide columns of `J_a`: `a_g,i = l_i·u_g` for the legs on guide g.
#[inline(always)]
fn guide_column<P: Pack, const N: usize>(frame: &Frame<N>, legs: &Legs<P, N>, g: usize) -> [P; N] {
    let mut a = [P::splat(0.0); N];
    if let Some(input) = frame.inputs.get(g) {
        let u = input.direction.map(P::splat);
        for (i, x) in a.iter_mut().enumerate() {
            if input.carries[i] {
                *x = dot(&legs.l[i], &u);
            }
        }
    }
    a
}

/// `inv · a`, summed in column order.
#[inline(always)]
fn times<P: Pack, const N: usize>(inv: &[[P; N]; N], a: &[P; N]) -> [P; N] {
    let mut out = [P::splat(0.0); N];
    for (o, row) in out.iter_mut().zip(inv) {
        let mut s = row[0] * a[0];
        for k in 1..N {
            s = s + row[k] * a[k];
        }
        *o = s;
    }
    out
}

/// True where `rcond` is below [`SINGULAR_RCOND`] or NaN.
#[inline(always)]
fn is_singular<P: Real>(rcond: P) -> P::Mask {
    !P::splat(SINGULAR_RCOND).le(rcond)
}

/// Every Jacobian at one pose.
#[derive(Debug, Clone, Copy)]
pub struct PoseJacobians<P: Real, const N: usize, const C: usize> {
    pub j_b: [[P; 6]; N],
    pub g: [[P; N]; 6],
    pub j_omega: [[P; N]; N],
    /// NaN where singular or unsolved (as the three below).
    pub j_v: [[P; C]; N],
    pub j_t: M3C<P, C>,
    pub j_r: M3C<P, C>,
    pub lengths: [P; N],
    pub rcond: P,
    /// `J_ω` singular (at a solved pose).
    pub singular: P::Mask,
    /// The task placed the platform.
    pub solved: P::Mask,
}

/// The Jacobians at task coordinates `e`.
#[inline(always)]
pub fn jacobians_of<P: Pack, const N: usize, const C: usize, T: Task<N>>(
    frame: &Frame<N>,
    task: &T,
    e: &Coords<P, N>,
    joints: &Joints<P, N>,
) -> PoseJacobians<P, N, C> {
    let st = state_of(frame, task, e, joints);
    let j_v = j_v_of::<P, N, C>(frame, &st);
    let nan = P::splat(f64::NAN);
    let mut j_t = task.g_rows(&st.pl, 0, &j_v);
    let mut j_r = task.g_rows(&st.pl, 3, &j_v);
    for x in j_t.iter_mut().flatten().chain(j_r.iter_mut().flatten()) {
        *x = P::select(st.bad, nan, *x);
    }
    PoseJacobians {
        j_b: st.j_b,
        g: st.pl.g,
        j_omega: st.j_omega,
        j_v,
        j_t,
        j_r,
        lengths: st.legs.length,
        rcond: st.rcond,
        singular: st.singular,
        solved: st.pl.solved,
    }
}

/// What every per-pose computation starts from: the placement, the legs,
/// `J_b`, `J_ω`, its inverse and reciprocal condition number, and the flags.
#[derive(Debug, Clone, Copy)]
pub struct PoseState<P: Real, const N: usize> {
    pub pl: Placement<P, N>,
    pub legs: Legs<P, N>,
    pub j_b: [[P; 6]; N],
    pub j_omega: [[P; N]; N],
    pub inv: [[P; N]; N],
    pub rcond: P,
    /// `J_ω` singular at a solved pose.
    pub singular: P::Mask,
    /// Singular or unsolved.
    pub bad: P::Mask,
    /// Every per-pose guide position within its stroke ([`Joints::within`]).
    pub within: P::Mask,
}

/// The [`PoseState`] at task coordinates `e` with base joints `joints`.
#[inline(always)]
pub fn state_of<P: Pack, const N: usize, T: Task<N>>(
    frame: &Frame<N>,
    task: &T,
    e: &Coords<P, N>,
    joints: &Joints<P, N>,
) -> PoseState<P, N> {
    let pl = task.place(e);
    let legs = legs_of(frame, joints, &pl);
    state_at(task, pl, legs, joints.within)
}

/// [`state_of`] at a placement whose legs are known, `within` as
/// [`Joints::within`].
#[inline(always)]
pub fn state_at<P: Pack, const N: usize, T: Task<N>>(
    task: &T,
    pl: Placement<P, N>,
    legs: Legs<P, N>,
    within: P::Mask,
) -> PoseState<P, N> {
    let j_b = j_b_of(&legs);
    let j_omega = task.j_omega(&j_b, &pl);
    let (inv, rcond) = inverse_rcond(&j_omega);
    let singular = is_singular(rcond) & pl.solved;
    let bad = singular | !pl.solved;
    PoseState {
        pl,
        legs,
        j_b,
        j_omega,
        inv,
        rcond,
        singular,
        bad,
        within,
    }
}

/// `J_v = J_ω⁻¹ J_a` (N×C), NaN where singular or unsolved.
#[inline(always)]
pub fn j_v_of<P: Pack, const N: usize, const C: usize>(
    frame: &Frame<N>,
    st: &PoseState<P, N>,
) -> [[P; C]; N] {
    let nan = P::splat(f64::NAN);
    let mut j_v = [[P::splat(0.0); C]; N];
    for (row, inv_row) in j_v.iter_mut().zip(&st.inv) {
        for (x, (&y, &l)) in row.iter_mut().zip(inv_row.iter().zip(&st.legs.length)) {
            *x = y * l;
        }
    }
    for c in N..C {
        let column = times(&st.inv, &guide_column(frame, &st.legs, c - N));
        for (row, &x) in j_v.iter_mut().zip(&column) {
            row[c] = x;
        }
    }
    for x in j_v.iter_mut().flatten() {
        *x = P::select(st.bad, nan, *x);
    }
    j_v
}

/// Measures of one weighted Jacobian `J' = J W` (3×C).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartMeasures<T> {
    /// `σ_1 ≥ σ_2 ≥ σ_3`.
    pub singular_values: [T; 3],
    /// `C_3 σ_1 σ_2 σ_3`.
    pub volume: T,
    /// `σ_3 / σ_1`.
    pub isotropy: T,
}

/// Everything a grid stores about one pose.
#[derive(Debug, Clone, Copy)]
pub struct PoseMeasures<P: Real, const N: usize> {
    /// Leg lengths (m).
    pub lengths: [P; N],
    /// Solved and every length within its stroke.
    pub reachable: P::Mask,
    /// `J_ω` singular at a solved pose.
    pub singular: P::Mask,
    /// The task placed the platform.
    pub solved: P::Mask,
    /// Some leg is shorter than [`ZERO_LENGTH`].
    pub zero_length: P::Mask,
    /// Of `J'_T`.
    pub trans: PartMeasures<P>,
    /// Of `J'_R`.
    pub rot: PartMeasures<P>,
}

/// The measures at task coordinates `e`, the oscillator kernel's
/// operations in its order: `J_v W = J_ω⁻¹ diag(L ∘ w)` (and the guides'
/// columns `J_ω⁻¹ a_g w_g`), zero where singular, then `G` and the SVD.
#[inline(always)]
pub fn measures_of<P: Pack, const N: usize, const C: usize, T: Task<N>>(
    frame: &Frame<N>,
    task: &T,
    e: &Coords<P, N>,
    joints: &Joints<P, N>,
) -> PoseMeasures<P, N> {
    measures_from::<P, N, C, T>(frame, task, &state_of(frame, task, e, joints))
}

/// The weighted Jacobians `J'_T`, `J'_R` (3×C, divided by the frame's
/// rate factor) at one pose, zero where the pose is singular or unsolved.
#[derive(Debug, Clone, Copy)]
pub struct Weighted<P: Real, const C: usize> {
    /// `J'_T / f`.
    pub trans: M3C<P, C>,
    /// `J'_R / f`.
    pub rot: M3C<P, C>,
    /// Singular or unsolved: the measures are NaN.
    pub bad: P::Mask,
}

/// The [`Weighted`] Jacobians from a pose's [`PoseState`], the oscillator
/// kernel's operations in its order: `J_v W = J_ω⁻¹ diag(L ∘ w)` (and the
/// guides' columns `J_ω⁻¹ a_g w_g`), zero where singular, then `G`.
#[inline(always)]
pub fn weighted_from<P: Pack, const N: usize, const C: usize, T: Task<N>>(
    frame: &Frame<N>,
    task: &T,
    state: &PoseState<P, N>,
) -> Weighted<P, C> {
    let (pl, legs, inv, bad) = (&state.pl, &state.legs, &state.inv, state.bad);
    let zero = P::splat(0.0);
    let mut scale = [zero; N];
    for (i, s) in scale.iter_mut().enumerate() {
        *s = legs.length[i] * P::splat(frame.weights[i]);
    }
    let mut jv_w = [[zero; C]; N];
    for (row, inv_row) in jv_w.iter_mut().zip(inv.iter()) {
        for (x, (&y, &s)) in row.iter_mut().zip(inv_row.iter().zip(&scale)) {
            *x = P::select(bad, zero, y * s);
        }
    }
    for c in N..C {
        let w = P::splat(frame.weights[c]);
        let column = times(inv, &guide_column(frame, legs, c - N));
        for (row, &x) in jv_w.iter_mut().zip(&column) {
            row[c] = P::select(bad, zero, x * w);
        }
    }
    Weighted {
        trans: task.g_rows(pl, 0, &jv_w),
        rot: task.g_rows(pl, 3, &jv_w),
        bad,
    }
}

/// Solved, every per-pose guide position within its stroke (`within`)
/// and every length within its stroke; and some length below
/// [`ZERO_LENGTH`].
#[inline(always)]
pub fn flags_of<P: Pack, const N: usize>(
    frame: &Frame<N>,
    within: P::Mask,
    solved: P::Mask,
    lengths: &[P; N],
) -> (P::Mask, P::Mask) {
    let mut reachable = solved & within;
    let mut zero_length = <P::Mask as Mask>::splat(false);
    for (&l, &[lo, hi]) in lengths.iter().zip(&frame.stroke) {
        reachable = reachable & P::splat(lo).le(l) & l.le(P::splat(hi));
        zero_length = zero_length | l.lt(P::splat(ZERO_LENGTH));
    }
    (reachable, zero_length)
}

/// The measures from a pose's [`PoseState`] (as [`measures_of`]):
/// [`weighted_from`], then both parts' singular values.
#[inline(always)]
pub fn measures_from<P: Pack, const N: usize, const C: usize, T: Task<N>>(
    frame: &Frame<N>,
    task: &T,
    state: &PoseState<P, N>,
) -> PoseMeasures<P, N> {
    let w = weighted_from::<P, N, C, T>(frame, task, state);
    let [(st, _, ft), (sr, _, fr)] = svd3_scaled_many::<P, C, 2, false>([w.trans, w.rot]);
    let rate = P::splat(frame.rate_factor);
    let (pl, legs) = (&state.pl, &state.legs);
    let (reachable, zero_length) = flags_of(frame, state.within, pl.solved, &legs.length);
    PoseMeasures {
        lengths: legs.length,
        reachable,
        singular: state.singular,
        solved: pl.solved,
        zero_length,
        trans: part_of(st, ft * rate, w.bad),
        rot: part_of(sr, fr * rate, w.bad),
    }
}

/// One part's measures (`rot`: of `J'_R`, else of `J'_T`) of a
/// [`Weighted`]: one singular value decomposition.
#[inline(always)]
pub fn part_measures_of<P: Pack, const N: usize, const C: usize>(
    frame: &Frame<N>,
    w: &Weighted<P, C>,
    rot: bool,
) -> PartMeasures<P> {
    let j = if rot { &w.rot } else { &w.trans };
    let [(s, _, f)] = svd3_scaled_many::<P, C, 1, false>([*j]);
    part_of(s, f * P::splat(frame.rate_factor), w.bad)
}

/// One part's ellipsoid (`rot`: of `J'_R`, else of `J'_T`) of a
/// [`Weighted`]: its semi-axes (those of [`part_measures_of`], bitwise)
/// and their unit directions (the columns of `U`), NaN where the pose is
/// singular or unsolved.
#[inline(always)]
pub fn ellipsoid_of<P: Pack, const N: usize, const C: usize>(
    frame: &Frame<N>,
    w: &Weighted<P, C>,
    rot: bool,
) -> ([P; 3], [[P; 3]; 3]) {
    let j = if rot { &w.rot } else { &w.trans };
    // The semi-axes from the values-only decomposition; the directions
    // from the one that rotates to the end.
    let [(s, _, f)] = svd3_scaled_many::<P, C, 1, false>([*j]);
    let [(_, u, _)] = svd3_scaled_many::<P, C, 1, true>([*j]);
    let f = f * P::splat(frame.rate_factor);
    let nan = P::splat(f64::NAN);
    let mut axes = [nan; 3];
    for (a, &x) in axes.iter_mut().zip(&s) {
        *a = P::select(w.bad, nan, x * f);
    }
    let mut dirs = [[nan; 3]; 3];
    for (d, row) in dirs.iter_mut().zip(&u) {
        for (x, &y) in d.iter_mut().zip(row) {
            *x = P::select(w.bad, nan, y);
        }
    }
    (axes, dirs)
}

/// The measures from the singular values `s` of `J'/f` (the oscillator's).
#[inline(always)]
fn part_of<P: Real>(s: [P; 3], f: P, bad: P::Mask) -> PartMeasures<P> {
    let nan = P::splat(f64::NAN);
    let volume = P::splat(C3) * s[0] * s[1] * s[2] * f * f * f;
    PartMeasures {
        singular_values: [
            P::select(bad, nan, s[0] * f),
            P::select(bad, nan, s[1] * f),
            P::select(bad, nan, s[2] * f),
        ],
        volume: P::select(bad, nan, volume),
        isotropy: P::select(bad, nan, s[2] / s[0]),
    }
}
