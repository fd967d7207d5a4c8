//! Forward kinematics (docs/model.md): the pose whose inverse kinematics
//! gives four measured lengths (and l5, where the geometry has one).
//!
//! Damped Newton on `F(p) = L(p) − L_measured` with the analytic derivative
//! [`length_derivative_of`]: the step `δ = −(∂L/∂p)⁻¹ F` is halved until the
//! largest residual `max_i |F_i|` decreases (at most [`HALVINGS`] times);
//! trial poses that tilt the casing by 90° or more count as no decrease. A
//! pose has converged when its largest residual is at most `tol` (m); it
//! then takes one more full step, kept if the residual does not grow, which
//! brings the pose from about `tol` to about rounding error. A pose that
//! does not converge within `max_iter` steps, or whose line search finds no
//! decrease, is NaN with `converged = false`: none is silently wrong.
//!
//! The kernel runs a group of poses in SIMD lanes: a lane that has
//! converged or failed stops changing (selects), so each pose's result,
//! iteration count included, is bitwise the same on every path, chunk size
//! and thread count.

use super::batched::PerPose;
use super::geometry::{check_length, Geometry, ACTUATORS, NEUTRAL_POSE};
use super::kinematics::{check_pose, legs_of, length_derivative_of};
use super::pose::{Pose, Trig};
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::error::{Error, Result};
use crate::core::numerics::dispatch::{dispatch, Kernel, MAX_LANES};
use crate::core::numerics::linalg::{inverse4, M4};
use crate::core::numerics::real::{Mask, Pack};
use crate::core::numerics::trig::{sin_cos, sin_cos_lanes as sin_cos_lanes_of};

/// Most halvings of a Newton step before the line search gives up.
pub const HALVINGS: usize = 40;

/// The default largest residual of a converged pose (m).
pub const DEFAULT_TOL: f64 = 1e-12;

/// The default most Newton steps per pose.
pub const DEFAULT_MAX_ITER: usize = 50;

/// Convergence settings of [`forward_kinematics_batch`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Largest residual `max_i |L_i(p) − L_i|` of a converged pose (m), positive.
    pub tol: f64,
    /// Most Newton steps per pose, at least 1.
    pub max_iter: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            tol: DEFAULT_TOL,
            max_iter: DEFAULT_MAX_ITER,
        }
    }
}

impl Settings {
    fn check(self) -> Result<Self> {
        if !(self.tol > 0.0 && self.tol.is_finite()) {
            return Err(Error::Invalid {
                argument: "tol",
                message: format!("must be a positive finite number (m), got {}", self.tol),
            });
        }
        if self.max_iter == 0 {
            return Err(Error::Invalid {
                argument: "max_iter",
                message: "must be at least 1".into(),
            });
        }
        Ok(self)
    }
}

/// Row-major output buffers of [`forward_kinematics_batch`], `N` poses each.
pub struct ForwardBuffers<'a> {
    /// `N × 4`: `(z, roll, pitch, yaw)`, NaN where not converged.
    pub poses: &'a mut [f64],
    /// `N`.
    pub converged: &'a mut [bool],
    /// `N`: accepted Newton steps.
    pub iterations: &'a mut [i64],
    /// `N`: the largest residual `max_i |L_i(p) − L_i|` at the last iterate (m).
    pub residual: &'a mut [f64],
    /// `N`: the given lengths (and l5) lie within their strokes.
    pub within_stroke: &'a mut [bool],
}

impl ForwardBuffers<'_> {
    fn check(&self, n: usize) -> Result<()> {
        check_len("poses", self.poses, n, 4)?;
        check_len("converged", self.converged, n, 1)?;
        check_len("iterations", self.iterations, n, 1)?;
        check_len("residual", self.residual, n, 1)?;
        check_len("within_stroke", self.within_stroke, n, 1)
    }
}

/// The inputs of one batch: measured lengths, l5 and the starting poses.
#[derive(Debug, Clone, Copy)]
pub struct Measured<'a> {
    /// `N` rows of `L1 … L4` (m).
    pub lengths: &'a [[f64; 4]],
    /// One l5 per pose (m), or mid-stroke.
    pub l5: PerPose<'a>,
    /// One starting pose per row, or [`NEUTRAL_POSE`] for all.
    pub initial: Option<&'a [[f64; 4]]>,
}

impl<'a> Measured<'a> {
    fn skip(self, row: usize) -> Self {
        Measured {
            lengths: &self.lengths[row..],
            l5: self.l5.skip(row),
            initial: self.initial.map(|p| &p[row..]),
        }
    }
}

struct ForwardRows<'a> {
    input: Measured<'a>,
    out: ForwardBuffers<'a>,
}

impl Rows for ForwardRows<'_> {
    fn rows(&self) -> usize {
        self.out.converged.len()
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let o = self.out;
        let (p0, p1) = o.poses.split_at_mut(4 * row);
        let (c0, c1) = o.converged.split_at_mut(row);
        let (i0, i1) = o.iterations.split_at_mut(row);
        let (r0, r1) = o.residual.split_at_mut(row);
        let (w0, w1) = o.within_stroke.split_at_mut(row);
        (
            ForwardRows {
                input: self.input,
                out: ForwardBuffers {
                    poses: p0,
                    converged: c0,
                    iterations: i0,
                    residual: r0,
                    within_stroke: w0,
                },
            },
            ForwardRows {
                input: self.input.skip(row),
                out: ForwardBuffers {
                    poses: p1,
                    converged: c1,
                    iterations: i1,
                    residual: r1,
                    within_stroke: w1,
                },
            },
        )
    }
}

/// The poses of every row of `input` into `out`, in parallel on the current
/// rayon pool. Errors: a non-finite length (naming `"lengths"`) or l5, a
/// bad starting pose (naming `"initial"`), bad settings, an l5 for a
/// geometry without one.
pub fn forward_kinematics_batch(
    geo: &Geometry,
    input: Measured<'_>,
    settings: Settings,
    out: ForwardBuffers<'_>,
    chunk: usize,
) -> Result<()> {
    let settings = settings.check()?;
    let n = input.lengths.len();
    out.check(n)?;
    let l5 = input.l5.check(geo, n)?;
    if let Some(p) = input.initial {
        if p.len() != n {
            return Err(Error::Shape {
                argument: "initial",
                expected: format!("{n} poses, one per row of lengths"),
                got: format!("{} poses", p.len()),
            });
        }
    }
    let rows = ForwardRows {
        input: Measured { l5, ..input },
        out,
    };
    for_each_chunk(rows, chunk, &|first, mut r: ForwardRows<'_>| {
        dispatch(ForwardChunk {
            geo,
            settings,
            first,
            input: r.input,
            out: &mut r.out,
        })
    })
}

struct ForwardChunk<'a, 'b> {
    geo: &'a Geometry,
    settings: Settings,
    first: usize,
    input: Measured<'a>,
    out: &'a mut ForwardBuffers<'b>,
}

impl Kernel for ForwardChunk<'_, '_> {
    type Output = Result<()>;
    #[inline(always)]
    fn run<P: Pack>(self) -> Result<()> {
        let width = P::splat(0.0).store().as_ref().len();
        let n = self.out.converged.len();
        let mut done = 0;
        while done < n {
            let m = width.min(n - done);
            let block = read::<P>(self.geo, self.input.skip(done), self.first + done, m)?;
            let r = solve(self.geo, &block, self.settings);
            let mut pose = [r.residual.store(); 4];
            for (p, x) in pose.iter_mut().zip(&r.pose) {
                *p = x.store();
            }
            let residual = r.residual.store();
            let iterations = r.iterations.store();
            for lane in 0..m {
                let row = done + lane;
                let ok = P::mask_lane(r.converged, lane);
                for (k, p) in pose.iter().enumerate() {
                    self.out.poses[4 * row + k] = if ok { p.as_ref()[lane] } else { f64::NAN };
                }
                self.out.converged[row] = ok;
                self.out.iterations[row] = iterations.as_ref()[lane] as i64;
                self.out.residual[row] = residual.as_ref()[lane];
                self.out.within_stroke[row] = block.within_stroke[lane];
            }
            done += m;
        }
        Ok(())
    }
}

/// One block of rows in lanes (padded with copies of its last row).
struct Block<P> {
    target: [P; 4],
    l5: P,
    start: [P; 4],
    within_stroke: [bool; MAX_LANES],
}

/// Reads and checks rows `0..m` of `input` (`first` is row 0's index in errors).
#[inline(always)]
fn read<P: Pack>(geo: &Geometry, input: Measured<'_>, first: usize, m: usize) -> Result<Block<P>> {
    let width = P::splat(0.0).store().as_ref().len();
    let mut target = [[0.0; 4]; MAX_LANES];
    let mut start = [NEUTRAL_POSE; MAX_LANES];
    let mut l5 = [0.0; MAX_LANES];
    let mut within_stroke = [false; MAX_LANES];
    for k in 0..m {
        let lengths = input.lengths[k];
        for (i, &v) in lengths.iter().enumerate() {
            check_length("lengths", 4 * (first + k) + i, v)?;
        }
        target[k] = lengths;
        l5[k] = input.l5.at(geo, first, k)?;
        if let Some(p) = input.initial {
            check_pose("initial", first + k, &Pose::from_array(p[k]))?;
            start[k] = p[k];
        }
        within_stroke[k] = geo.within_strokes(&lengths, l5[k]);
    }
    for k in m..width {
        target[k] = target[m - 1];
        start[k] = start[m - 1];
        l5[k] = l5[m - 1];
    }
    let mut l = P::splat(0.0).store();
    l.as_mut().copy_from_slice(&l5[..width]);
    Ok(Block {
        target: columns(&target),
        l5: P::load(&l),
        start: columns(&start),
        within_stroke,
    })
}

/// The four columns of `rows` as lanes (explicit loops: a closure compiled
/// out of line would lose the caller's SIMD target features).
#[inline(always)]
fn columns<P: Pack>(rows: &[[f64; 4]; MAX_LANES]) -> [P; 4] {
    let mut out = [P::splat(0.0); 4];
    for (c, o) in out.iter_mut().enumerate() {
        let mut a = P::splat(0.0).store();
        for (x, r) in a.as_mut().iter_mut().zip(rows) {
            *x = r[c];
        }
        *o = P::load(&a);
    }
    out
}

/// What the iteration ends with, lane by lane.
struct Solved<P: Pack> {
    pose: [P; 4],
    converged: P::Mask,
    iterations: P,
    residual: P,
}

/// The residual `L(p) − L_measured`, its largest magnitude (+∞ where the
/// pose tilts the casing by 90° or more) and the derivative at `p`.
#[derive(Clone, Copy)]
struct State<P> {
    pose: [P; 4],
    residual: [P; 4],
    norm: P,
    derivative: M4<P>,
}

/// `(sin, cos)` of every lane, by the branch-free `sin_cos` of
/// `numerics::trig::sin_cos_lanes`: reduced in every lane first, the standard library
/// only for the rare lanes beyond its range. (A plain loop of `sin_cos`
/// would be if-converted into calls of the library's `sincos` for every lane.)
#[inline(always)]
fn sin_cos_lanes<P: Pack>(x: P) -> (P, P) {
    let a = x.store();
    let (mut s, mut c) = (a, a);
    match a.as_ref().len() {
        16 => fixed::<16>(a.as_ref(), s.as_mut(), c.as_mut()),
        8 => fixed::<8>(a.as_ref(), s.as_mut(), c.as_mut()),
        4 => fixed::<4>(a.as_ref(), s.as_mut(), c.as_mut()),
        _ => {
            for ((sk, ck), &xk) in s
                .as_mut()
                .iter_mut()
                .zip(c.as_mut().iter_mut())
                .zip(a.as_ref())
            {
                (*sk, *ck) = sin_cos(xk);
            }
        }
    }
    (P::load(&s), P::load(&c))
}

/// `numerics::trig::sin_cos_lanes` on `W` values.
#[inline(always)]
fn fixed<const W: usize>(x: &[f64], s: &mut [f64], c: &mut [f64]) {
    let mut v = [0.0; W];
    v.copy_from_slice(x);
    let (vs, vc) = sin_cos_lanes_of(&v);
    s.copy_from_slice(&vs);
    c.copy_from_slice(&vc);
}

#[inline(always)]
fn evaluate<P: Pack>(geo: &Geometry, pose: [P; 4], target: &[P; 4], l5: P) -> State<P> {
    let (sr, cr) = sin_cos_lanes(pose[1]);
    let (sp, cp) = sin_cos_lanes(pose[2]);
    let (sy, cy) = sin_cos_lanes(pose[3]);
    let t = Trig {
        z: pose[0],
        sr,
        cr,
        sp,
        cp,
        sy,
        cy,
    };
    let legs = legs_of(geo, &t, l5);
    let mut residual = [P::splat(0.0); ACTUATORS];
    let mut norm = P::splat(0.0);
    for ((r, &l), &want) in residual.iter_mut().zip(&legs.length).zip(target) {
        *r = l - want;
        norm = norm.max(r.abs());
    }
    // A NaN residual must not pass for small: `max` drops NaN operands.
    let mut finite = norm.is_finite();
    for r in &residual {
        finite = finite & r.is_finite();
    }
    let upright = P::splat(0.0).lt(t.n_z());
    let norm = P::select(finite & upright, norm, P::splat(f64::INFINITY));
    State {
        pose,
        residual,
        norm,
        derivative: length_derivative_of(geo, &t, &legs),
    }
}

#[inline(always)]
fn select_state<P: Pack>(m: P::Mask, a: &State<P>, b: &State<P>) -> State<P> {
    let mut out = State {
        pose: b.pose,
        residual: b.residual,
        norm: P::select(m, a.norm, b.norm),
        derivative: b.derivative,
    };
    for k in 0..4 {
        out.pose[k] = P::select(m, a.pose[k], b.pose[k]);
        out.residual[k] = P::select(m, a.residual[k], b.residual[k]);
        for c in 0..4 {
            out.derivative[k][c] = P::select(m, a.derivative[k][c], b.derivative[k][c]);
        }
    }
    out
}

/// Damped Newton in every lane of a block. A lane whose residual has met
/// `tol` takes one more full step, kept if the residual does not grow (it
/// takes the pose from about `tol` to about rounding error), and stops.
#[inline(always)]
fn solve<P: Pack>(geo: &Geometry, block: &Block<P>, settings: Settings) -> Solved<P> {
    let tol = P::splat(settings.tol);
    let mut state = evaluate(geo, block.start, &block.target, block.l5);
    let mut converged = state.norm.le(tol);
    let mut done = <P::Mask as Mask>::splat(false);
    let mut iterations = P::splat(0.0);
    for _ in 0..settings.max_iter {
        if !(!done).any() {
            break;
        }
        let polishing = converged & !done;
        let (inv, _) = inverse4(&state.derivative);
        let mut step = [P::splat(0.0); 4];
        for (s, row) in step.iter_mut().zip(&inv) {
            let r = &state.residual;
            *s = -(row[0] * r[0] + row[1] * r[1] + row[2] * r[2] + row[3] * r[3]);
        }
        let mut alpha = P::splat(1.0);
        let mut accepted = <P::Mask as Mask>::splat(false);
        let mut next = state;
        for halving in 0..HALVINGS {
            let mut trial = state.pose;
            for (x, &s) in trial.iter_mut().zip(&step) {
                *x = *x + alpha * s;
            }
            let t = evaluate(geo, trial, &block.target, block.l5);
            let decrease = t.norm.lt(state.norm);
            // A polishing lane tries the full step only.
            let polish = polishing & t.norm.le(state.norm) & <P::Mask as Mask>::splat(halving == 0);
            let ok = (polish | (decrease & !polishing)) & !accepted & !done;
            next = select_state(ok, &t, &next);
            accepted = accepted | ok;
            if !(!done & !accepted & !polishing).any() {
                break;
            }
            alpha = alpha * P::splat(0.5);
        }
        let failed = !done & !accepted & !polishing;
        state = next;
        iterations = iterations + P::select(accepted, P::splat(1.0), P::splat(0.0));
        done = done | failed | polishing;
        converged = converged | state.norm.le(tol);
    }
    Solved {
        pose: state.pose,
        converged: state.norm.le(tol),
        iterations,
        residual: state.norm,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::dispatch::{run_on, Isa};
    use crate::core::oscillator::kinematics::inverse_kinematics_at;
    use crate::core::oscillator::pose::test_poses as poses;

    struct Out {
        poses: Vec<f64>,
        converged: Vec<bool>,
        iterations: Vec<i64>,
        residual: Vec<f64>,
        within: Vec<bool>,
    }

    impl Out {
        fn new(n: usize) -> Self {
            Out {
                poses: vec![0.0; 4 * n],
                converged: vec![false; n],
                iterations: vec![0; n],
                residual: vec![0.0; n],
                within: vec![false; n],
            }
        }
        fn buffers(&mut self) -> ForwardBuffers<'_> {
            ForwardBuffers {
                poses: &mut self.poses,
                converged: &mut self.converged,
                iterations: &mut self.iterations,
                residual: &mut self.residual,
                within_stroke: &mut self.within,
            }
        }
    }

    fn fk(geo: &Geometry, lengths: &[[f64; 4]], l5: Option<&[f64]>, chunk: usize) -> Out {
        let mut out = Out::new(lengths.len());
        let input = Measured {
            lengths,
            l5: PerPose(l5),
            initial: None,
        };
        forward_kinematics_batch(geo, input, Settings::default(), out.buffers(), chunk).unwrap();
        out
    }

    #[test]
    fn forward_of_inverse_is_the_pose() {
        let geo = Geometry::default_oscillator();
        let p = poses(53);
        let l5: Vec<f64> = (0..p.len())
            .map(|i| 0.18 + 0.25 * (i as f64 * 0.3).sin().abs())
            .collect();
        let lengths: Vec<[f64; 4]> = p
            .iter()
            .zip(&l5)
            .map(|(q, &x)| {
                inverse_kinematics_at(&geo, &Pose::from_array(*q), x)
                    .unwrap()
                    .into()
            })
            .collect();
        let out = fk(&geo, &lengths, Some(&l5), 7);
        for (i, q) in p.iter().enumerate() {
            assert!(out.converged[i], "pose {i}");
            assert!(out.residual[i] <= 1e-12);
            assert!(out.iterations[i] >= 1 && out.iterations[i] < 15);
            for (k, want) in q.iter().enumerate() {
                assert!((out.poses[4 * i + k] - want).abs() < 1e-14, "pose {i}[{k}]");
            }
        }
    }

    #[test]
    fn every_path_and_chunk_gives_the_same_bits() {
        let geo = Geometry::default_oscillator();
        let p = poses(37);
        let lengths: Vec<[f64; 4]> = p
            .iter()
            .map(|q| {
                inverse_kinematics_at(&geo, &Pose::from_array(*q), 0.3)
                    .unwrap()
                    .into()
            })
            .collect();
        let want = fk(&geo, &lengths, None, 1);
        for chunk in [4, 9, 1000] {
            let got = fk(&geo, &lengths, None, chunk);
            assert_eq!(got.iterations, want.iterations);
            for (a, b) in got.poses.iter().zip(&want.poses) {
                assert_eq!(a.to_bits(), b.to_bits());
            }
        }
        for isa in Isa::ALL {
            let mut out = Out::new(lengths.len());
            let k = ForwardChunk {
                geo: &geo,
                settings: Settings::default(),
                first: 0,
                input: Measured {
                    lengths: &lengths,
                    l5: PerPose(None),
                    initial: None,
                },
                out: &mut out.buffers(),
            };
            if let Ok(r) = run_on(isa, k) {
                r.unwrap();
                for (a, b) in out.poses.iter().zip(&want.poses) {
                    assert_eq!(a.to_bits(), b.to_bits(), "{isa:?}");
                }
                assert_eq!(
                    out.residual.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                    want.residual
                        .iter()
                        .map(|x| x.to_bits())
                        .collect::<Vec<_>>()
                );
            }
        }
    }

    #[test]
    fn impossible_lengths_are_nan_and_flagged() {
        let geo = Geometry::default_oscillator();
        // l2 and l3 cannot both be 5 m while l1 and l4 are 0.5 m.
        let lengths = [[0.5, 5.0, 5.0, 0.5], [-1.0, 0.8, 0.8, 0.98]];
        let out = fk(&geo, &lengths, None, 4);
        for i in 0..2 {
            assert!(!out.converged[i]);
            assert!(!out.within[i]);
            assert!(out.poses[4 * i..4 * i + 4].iter().all(|x| x.is_nan()));
            assert!(out.residual[i] > 1e-3);
        }
        let bad = [[0.9, f64::NAN, 0.8, 0.9]];
        let mut o = Out::new(1);
        let input = Measured {
            lengths: &bad,
            l5: PerPose(None),
            initial: None,
        };
        let e = forward_kinematics_batch(&geo, input, Settings::default(), o.buffers(), 4);
        assert!(matches!(
            e,
            Err(Error::NonFinite {
                argument: "lengths",
                index: 1,
                ..
            })
        ));
        // Beyond the accepted range of lengths (docs/model.md): refused.
        let huge = [[0.9, 1e200, 0.8, 0.9]];
        let input = Measured {
            lengths: &huge,
            l5: PerPose(None),
            initial: None,
        };
        let e = forward_kinematics_batch(&geo, input, Settings::default(), o.buffers(), 4);
        assert!(matches!(
            e,
            Err(Error::OutOfRange {
                argument: "lengths",
                index: 1,
                ..
            })
        ));
        let s = Settings {
            tol: 0.0,
            ..Default::default()
        };
        let input = Measured {
            lengths: &lengths,
            l5: PerPose(None),
            initial: None,
        };
        let mut o = Out::new(2);
        assert!(forward_kinematics_batch(&geo, input, s, o.buffers(), 4).is_err());
    }
}
