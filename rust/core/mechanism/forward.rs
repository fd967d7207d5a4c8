//! Forward kinematics of any machine (docs/model.md, "Forward kinematics
//! of any machine"): the task coordinates `q` whose leg lengths are the
//! measured ones, the root of `F(q) = L(q) − L_measured` by damped Newton,
//! one pose at a time (scalar), poses in parallel.
//!
//! The derivative comes from the machine's own Jacobians: `e = J_v L̇`
//! (legs as inputs, guides held) and `e = C(q) q̇`, with `C = I` for a
//! task whose `e` is `q̇` (the 3-RPS) and, for the hexapod's `(v, ω)` and
//! the casing line's `(ż, ω)`, the identity on the positions and
//! `ω = E (roll̇, pitcḣ, yaẇ)` on the angles ([`euler_rates`]). The step is
//! `δ = −C⁻¹ J_v F`.
//!
//! The iteration is the oscillator's: each step is halved until the
//! largest residual `max_i |F_i|` decreases (at most [`HALVINGS`] times);
//! a trial pose the task refuses or cannot place, or with a zero-length
//! leg, counts as no decrease. A pose has converged when its largest
//! residual is at most `tol`; it then takes one more full step, kept if
//! the residual does not grow. A pose that does not converge within
//! `max_iter` steps, whose line search finds no decrease, or that meets a
//! singular pose before converging (`J_v` NaN) is NaN with `converged`
//! false. `mode_changed` compares the sign of `det J_ω` at the solution
//! with that at the start; `rcond` is `J_ω`'s at the solution.
//!
//! Guides: each pose may give every guide's position (its legs' base
//! joints at `A + s·u`, moved in a copy of the frame); otherwise each is held
//! where the machine holds it.

use super::frame::Frame;
use super::kernel::{j_v_of, state_of, Joints, ZERO_LENGTH};
use super::machine::{Inputs, Kind, Machine, Visit};
use super::model::MAX_COORDINATE;
use super::place::{euler_rates, Angles, Coords, Task};
use super::table::{lanes_of, Table};
use super::tasks::casing_line::LineModel;
use crate::core::batch::rows::{for_each_chunk, Rows};
use crate::core::error::{Error, Result};
use crate::core::numerics::real::{Lanes, Real};

/// Most halvings of a Newton step before the line search gives up.
pub const HALVINGS: usize = 40;

/// Rows per chunk (a pose costs some tens of kernel evaluations).
pub const CHUNK: usize = 64;

/// `det E = cos(pitch)` below this: the chart's own singularity, no step.
const CHART_SINGULAR: f64 = 1e-12;

/// One lane: the kernels' scalar.
type One = Lanes<1>;

/// The solver's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Largest residual of a converged pose (m), positive and finite.
    pub tol: f64,
    /// Most Newton steps per pose, at least 1.
    pub max_iter: usize,
}

/// The solution at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// Task coordinates (m, rad); NaN unless converged.
    pub pose: [f64; N],
    /// The largest residual `max_i |F_i|` (m) of the last iterate; `∞`
    /// where it could not be evaluated.
    pub residual: f64,
    /// `J_ω`'s reciprocal condition number at the solution; NaN unless
    /// converged.
    pub rcond: f64,
    /// Newton steps taken.
    pub iterations: usize,
    /// The residual is at most `tol`.
    pub converged: bool,
    /// `det J_ω` changed sign between the start and the solution.
    pub mode_changed: bool,
}

/// An iterate: pose, residuals and their largest magnitude (`∞` where the
/// pose could not be evaluated), `J_v` (NaN where singular), `rcond` and
/// the sign of `det J_ω` (0 where undefined).
#[derive(Debug, Clone, Copy)]
struct State<const N: usize> {
    pose: [f64; N],
    f: [f64; N],
    norm: f64,
    j_v: [[f64; N]; N],
    rcond: f64,
    sign: f64,
}

impl<const N: usize> State<N> {
    fn unplaced(pose: [f64; N]) -> Self {
        Self {
            pose,
            f: [f64::NAN; N],
            norm: f64::INFINITY,
            j_v: [[f64::NAN; N]; N],
            rcond: f64::NAN,
            sign: 0.0,
        }
    }
}

/// The sign of `det a` by elimination with partial pivoting (0 where the
/// matrix is singular or not finite).
fn det_sign<const N: usize>(mut a: [[f64; N]; N]) -> f64 {
    let mut sign = 1.0;
    for k in 0..N {
        let mut p = k;
        for i in k + 1..N {
            if a[i][k].abs() > a[p][k].abs() {
                p = i;
            }
        }
        let pivot = a[p][k];
        if pivot == 0.0 || !pivot.is_finite() {
            return 0.0;
        }
        if p != k {
            a.swap(p, k);
            sign = -sign;
        }
        if pivot < 0.0 {
            sign = -sign;
        }
        let (top, rest) = a.split_at_mut(k + 1);
        for row in rest.iter_mut() {
            let factor = row[k] / pivot;
            for (x, &p) in row.iter_mut().zip(&top[k]).skip(k) {
                *x -= factor * p;
            }
        }
    }
    sign
}

/// `det [x y z]` of three columns.
fn det3(x: &[f64; 3], y: &[f64; 3], z: &[f64; 3]) -> f64 {
    x[0] * (y[1] * z[2] - y[2] * z[1]) - y[0] * (x[1] * z[2] - x[2] * z[1])
        + z[0] * (x[1] * y[2] - x[2] * y[1])
}

struct Solver<'a, T, const N: usize> {
    frame: &'a Frame<N>,
    task: &'a T,
    /// The first of (roll, pitch, yaw) where `e` holds `ω`; None where `e`
    /// is `q̇`.
    euler: Option<usize>,
    settings: Settings,
}

impl<T: Task<N>, const N: usize> Solver<'_, T, N> {
    /// The frame with guide `g`'s legs' base joints at `A + s·u`,
    /// `s = positions[g]` (the frame itself where `positions` is empty):
    /// one pose is solved at a time, so its guides are moved in a copy.
    fn frame_at(&self, positions: &[f64]) -> Frame<N> {
        let mut frame = self.frame.clone();
        for (&s, line) in positions.iter().zip(&self.frame.guides) {
            let (a, u) = (line.anchor, line.direction);
            for (b, &on) in frame.base.iter_mut().zip(&line.carries) {
                if on {
                    *b = [a[0] + s * u[0], a[1] + s * u[1], a[2] + s * u[2]];
                }
            }
        }
        frame
    }

    /// The iterate at `pose` against `target`.
    fn evaluate(&self, pose: [f64; N], target: &[f64; N], frame: &Frame<N>) -> State<N> {
        let c = Coords::of(pose, &T::ANGLES);
        let in_range = pose.iter().all(|x| x.abs() <= MAX_COORDINATE);
        if !in_range || self.task.check("poses", 0, &c).is_err() {
            return State::unplaced(pose);
        }
        let e = lanes_of::<One, N>(&[c], &T::ANGLES);
        let st = state_of(frame, self.task, &e, &Joints::fixed(frame));
        let lengths = st.legs.length.map(|l| l.0[0]);
        if lengths.iter().any(|&l| l < ZERO_LENGTH) {
            return State::unplaced(pose);
        }
        let j_v = j_v_of::<One, N, N>(frame, &st).map(|row| row.map(|x| x.0[0]));
        let mut f = [0.0; N];
        for ((r, &l), &t) in f.iter_mut().zip(&lengths).zip(target) {
            *r = l - t;
        }
        let good = st.pl.solved.lane(0) && f.iter().all(|x| x.is_finite());
        let norm = if good {
            f.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
        } else {
            f64::INFINITY
        };
        State {
            pose,
            f,
            norm,
            j_v,
            rcond: st.rcond.0[0],
            sign: det_sign(st.j_omega.map(|row| row.map(|x| x.0[0]))),
        }
    }

    /// `−C⁻¹ J_v F` (module docs); NaN where undefined.
    fn step(&self, s: &State<N>) -> [f64; N] {
        let mut de = [0.0; N];
        for (d, row) in de.iter_mut().zip(&s.j_v) {
            let mut sum = 0.0;
            for (&j, &f) in row.iter().zip(&s.f) {
                sum += j * f;
            }
            *d = -sum;
        }
        let Some(a) = self.euler else {
            return de;
        };
        let pitch = s.pose[a + 1];
        if !(pitch.cos().abs() > CHART_SINGULAR && de.iter().all(|x| x.is_finite())) {
            return [f64::NAN; N];
        }
        let t = Angles::of(
            One::splat(s.pose[a]),
            One::splat(pitch),
            One::splat(s.pose[a + 2]),
        );
        let [ex, ey, ez] = euler_rates(&t).map(|c| c.map(|x| x.0[0]));
        let w = [de[a], de[a + 1], de[a + 2]];
        let det = det3(&ex, &ey, &ez);
        de[a] = det3(&w, &ey, &ez) / det;
        de[a + 1] = det3(&ex, &w, &ez) / det;
        de[a + 2] = det3(&ex, &ey, &w) / det;
        de
    }

    /// Damped Newton from `start` (module docs).
    fn solve(&self, target: &[f64; N], start: [f64; N], positions: &[f64]) -> Solution<N> {
        let frame = self.frame_at(positions);
        let tol = self.settings.tol;
        let mut state = self.evaluate(start, target, &frame);
        let sign0 = state.sign;
        let mut iterations = 0;
        let mut polishing = state.norm <= tol;
        for _ in 0..self.settings.max_iter {
            let step = self.step(&state);
            let mut accepted = false;
            let mut alpha = 1.0;
            // A step that is not finite gives trial poses the task refuses.
            let halvings = if step.iter().all(|x| x.is_finite()) {
                HALVINGS
            } else {
                0
            };
            for halving in 0..halvings {
                let mut trial = state.pose;
                for (x, d) in trial.iter_mut().zip(&step) {
                    *x += alpha * d;
                }
                let t = self.evaluate(trial, target, &frame);
                let ok = if polishing && halving == 0 {
                    t.norm <= state.norm
                } else {
                    t.norm < state.norm
                };
                if ok {
                    state = t;
                    accepted = true;
                }
                if accepted || polishing {
                    break;
                }
                alpha *= 0.5;
            }
            iterations += usize::from(accepted);
            // A polished pose is done; so is one whose line search failed.
            if polishing || !accepted {
                break;
            }
            polishing = state.norm <= tol;
        }
        let converged = state.norm <= tol;
        Solution {
            pose: if converged { state.pose } else { [f64::NAN; N] },
            residual: state.norm,
            rcond: if converged { state.rcond } else { f64::NAN },
            iterations,
            converged,
            mode_changed: converged && state.sign != sign0 && sign0 != 0.0,
        }
    }
}

struct Out<'a, const N: usize>(&'a mut [Solution<N>]);

impl<const N: usize> Rows for Out<'_, N> {
    fn rows(&self) -> usize {
        self.0.len()
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (a, b) = self.0.split_at_mut(row);
        (Out(a), Out(b))
    }
}

/// The rows of a call: measured lengths, starts and guide positions (flat,
/// row-major).
struct Forward<'a> {
    lengths: &'a [f64],
    starts: &'a [f64],
    /// `rows × G`, or empty: every guide held.
    guides: &'a [f64],
    euler: Option<usize>,
    settings: Settings,
    chunk: usize,
}

impl Visit for Forward<'_> {
    type Output = Table;
    fn visit<const N: usize, const C: usize, T: Task<N>>(
        self,
        frame: &Frame<N>,
        task: &T,
    ) -> Result<Table> {
        let rows = self.lengths.len() / N;
        let width = self.guides.len().checked_div(rows).unwrap_or(0);
        let solver = Solver {
            frame,
            task,
            euler: self.euler,
            settings: self.settings,
        };
        let blank = Solution {
            pose: [0.0; N],
            residual: 0.0,
            rcond: 0.0,
            iterations: 0,
            converged: false,
            mode_changed: false,
        };
        let mut out = vec![blank; rows];
        for_each_chunk(Out(&mut out), self.chunk, &|first, o: Out<'_, N>| {
            for (k, sol) in o.0.iter_mut().enumerate() {
                let i = first + k;
                let mut target = [0.0; N];
                target.copy_from_slice(&self.lengths[N * i..N * i + N]);
                let mut start = [0.0; N];
                start.copy_from_slice(&self.starts[N * i..N * i + N]);
                let positions = &self.guides[width * i..width * i + width];
                *sol = solver.solve(&target, start, positions);
            }
            Ok(())
        })?;
        let mut t = Table::new(
            rows,
            &[
                ("poses", vec![N]),
                ("residual", vec![]),
                ("rcond", vec![]),
                ("iterations", vec![]),
            ],
            &["converged", "mode_changed"],
        )?;
        for (i, s) in out.iter().enumerate() {
            t.values[0].data[N * i..N * i + N].copy_from_slice(&s.pose);
            t.values[1].data[i] = s.residual;
            t.values[2].data[i] = s.rcond;
            t.values[3].data[i] = s.iterations as f64;
            t.flags[0].data[i] = s.converged;
            t.flags[1].data[i] = s.mode_changed;
        }
        Ok(t)
    }
}

fn shape(argument: &'static str, expected: String, got: usize) -> Error {
    Error::Shape {
        argument,
        expected,
        got: format!("{got} values"),
    }
}

/// The task coordinates whose leg lengths are `lengths` (rows of `N`, flat,
/// row-major), from `starts` (rows alike), with every guide at `guides`
/// (rows of one position per guide) or, `guides` empty, where the machine
/// holds it; on the current rayon pool. Fields `poses (N)`, `residual`,
/// `rcond`, `iterations` and flags `converged`, `mode_changed`.
pub fn forward_kinematics(
    machine: &Machine,
    lengths: &[f64],
    starts: &[f64],
    guides: &[f64],
    settings: Settings,
    chunk: usize,
) -> Result<Table> {
    let n = machine.kind().legs();
    if !lengths.len().is_multiple_of(n) {
        return Err(shape(
            "lengths",
            format!("rows of {n} lengths"),
            lengths.len(),
        ));
    }
    let rows = lengths.len() / n;
    if starts.len() != lengths.len() {
        return Err(shape(
            "initial",
            format!("{rows} rows of {n}"),
            starts.len(),
        ));
    }
    let g = machine.guides().len();
    if !guides.is_empty() && guides.len() != rows * g {
        return Err(shape("guides", format!("{rows} rows of {g}"), guides.len()));
    }
    if !(settings.tol > 0.0 && settings.tol.is_finite()) {
        return Err(Error::Invalid {
            argument: "tol",
            message: format!("must be a positive finite number (m), got {}", settings.tol),
        });
    }
    if settings.max_iter == 0 {
        return Err(Error::Invalid {
            argument: "max_iter",
            message: "must be at least 1".into(),
        });
    }
    let euler = match machine.kind() {
        Kind::Stewart => Some(3),
        Kind::CasingOscillator => Some(1),
        Kind::Rps3 => None,
    };
    machine.visit(
        Inputs::Legs,
        LineModel::Exact,
        Forward {
            lengths,
            starts,
            guides,
            euler,
            settings,
            chunk,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::mechanism::model::Guide;
    use crate::core::mechanism::ops::{batch, What};
    use crate::core::mechanism::tests::{hexapod, rps3};

    const SETTINGS: Settings = Settings {
        tol: 1e-12,
        max_iter: 50,
    };

    fn oscillator() -> Machine {
        // The casing oscillator's default geometry, rounded (m).
        let base = [
            [0.3, 0.3, 0.0],
            [-0.3, 0.3, 0.0],
            [-0.3, -0.3, 0.0],
            [0.3, -0.3, 0.0],
        ];
        let platform = [
            [0.15, 0.1, 0.0],
            [-0.15, 0.1, 0.0],
            [-0.15, -0.1, 0.0],
            [0.15, -0.1, 0.0],
        ];
        let legs = base
            .iter()
            .zip(&platform)
            .map(|(&b, &p)| super::super::model::Leg {
                base: b,
                platform: p,
                stroke: [0.5, 1.2],
                max_rate: 0.1,
            })
            .collect();
        Machine::new(Kind::CasingOscillator, legs, vec![], vec![]).unwrap()
    }

    fn ik(m: &Machine, rows: &[f64]) -> Vec<f64> {
        let t = batch(
            m,
            What::InverseKinematics,
            rows,
            Inputs::Legs,
            LineModel::Exact,
            4,
        );
        t.unwrap().value("lengths").unwrap().to_vec()
    }

    /// FK(IK(q)) = q from a start some way off, `rcond` finite, no mode
    /// change; the same bits for any chunk.
    fn round_trip(m: &Machine, poses: &[f64], start: &[f64], tol: f64) {
        let n = m.kind().legs();
        let lengths = ik(m, poses);
        let starts: Vec<f64> = start.iter().copied().cycle().take(poses.len()).collect();
        let t = forward_kinematics(m, &lengths, &starts, &[], SETTINGS, 1).unwrap();
        let got = t.value("poses").unwrap();
        for (i, (g, w)) in got.iter().zip(poses).enumerate() {
            assert!(
                (g - w).abs() < tol,
                "{:?} row {}: {g} vs {w}",
                m.kind(),
                i / n
            );
        }
        assert!(t.flag("converged").unwrap().iter().all(|&c| c));
        assert!(t.flag("mode_changed").unwrap().iter().all(|&c| !c));
        assert!(t.value("rcond").unwrap().iter().all(|r| r.is_finite()));
        assert!(t.value("residual").unwrap().iter().all(|&r| r <= 1e-12));
        let again = forward_kinematics(m, &lengths, &starts, &[], SETTINGS, 100).unwrap();
        assert_eq!(again, t);
    }

    #[test]
    fn a_hexapod_3rps_and_casing_line_are_found_again() {
        let hex = [
            0.0, 0.0, 1.0, 0.0, 0.0, 0.0, //
            0.1, -0.05, 1.1, 0.1, 0.0, 0.05, //
            -0.05, 0.1, 0.95, 0.0, -0.1, 0.2,
        ];
        round_trip(&hexapod(), &hex, &[0.0, 0.0, 1.05, 0.0, 0.0, 0.0], 1e-9);
        let tri = [0.8, 0.0, 0.0, 0.9, 0.1, -0.1, 0.85, -0.05, 0.12];
        round_trip(&rps3(0.6, 0.35), &tri, &[0.85, 0.0, 0.0], 1e-9);
        let line = [
            0.8, 0.0, 0.0, 0.0, 0.75, 0.1, -0.1, 0.1, 0.9, -0.2, 0.05, -0.15,
        ];
        round_trip(&oscillator(), &line, &[0.8, 0.0, 0.0, 0.0], 1e-9);
    }

    /// A guide's position moves the legs it carries: the pose is found with
    /// the guide where the row puts it, not where the machine holds it.
    #[test]
    fn guide_positions_per_row() {
        let g = Guide {
            anchor: [1.0, 0.0, -0.2],
            direction: [0.0, 0.0, 1.0],
            stroke: [0.0, 0.4],
            max_rate: 0.05,
            legs: vec![0],
            position: 0.2,
        };
        let plain = hexapod();
        let m = Machine::new(
            Kind::Stewart,
            plain.legs().to_vec(),
            vec![g.clone()],
            vec![],
        )
        .unwrap();
        let q = [0.05, 0.0, 1.0, 0.0, 0.05, 0.0];
        let mut at = g;
        at.position = 0.35;
        let held = Machine::new(Kind::Stewart, plain.legs().to_vec(), vec![at], vec![]).unwrap();
        let lengths = ik(&held, &q);
        let start = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let t = forward_kinematics(&m, &lengths, &start, &[0.35], SETTINGS, 4).unwrap();
        for (a, b) in t.value("poses").unwrap().iter().zip(&q) {
            assert!((a - b).abs() < 1e-9);
        }
        let held_there = forward_kinematics(&held, &lengths, &start, &[], SETTINGS, 4).unwrap();
        assert_eq!(held_there, t);
        let wrong = forward_kinematics(&m, &lengths, &start, &[], SETTINGS, 4).unwrap();
        let p = wrong.value("poses").unwrap();
        assert!(p
            .iter()
            .zip(&q)
            .any(|(a, b)| (a - b).abs() > 1e-6 || a.is_nan()));
    }

    /// Lengths no pose has (every leg far past its reach), a start the task
    /// cannot place, and too few steps: NaN, not converged, flagged.
    #[test]
    fn a_pose_that_does_not_converge_is_flagged() {
        let m = hexapod();
        let start = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        let far = [0.1, 0.1, 5.0, 0.1, 0.1, 0.1];
        let t = forward_kinematics(&m, &far, &start, &[], SETTINGS, 4).unwrap();
        assert!(!t.flag("converged").unwrap()[0]);
        assert!(t.value("poses").unwrap().iter().all(|x| x.is_nan()));
        assert!(t.value("rcond").unwrap()[0].is_nan());
        assert!(t.value("residual").unwrap()[0] > 1e-3);
        let lengths = ik(&m, &[0.1, -0.05, 1.1, 0.1, 0.0, 0.05]);
        let few = Settings {
            tol: 1e-12,
            max_iter: 1,
        };
        let t = forward_kinematics(&m, &lengths, &start, &[], few, 4).unwrap();
        assert!(!t.flag("converged").unwrap()[0]);
        assert_eq!(t.value("iterations").unwrap()[0], 1.0);
        let nan = [f64::NAN; 6];
        let t = forward_kinematics(&m, &lengths, &nan, &[], SETTINGS, 4).unwrap();
        assert!(!t.flag("converged").unwrap()[0]);
        assert_eq!(t.value("residual").unwrap()[0], f64::INFINITY);
        assert_eq!(t.value("iterations").unwrap()[0], 0.0);
    }

    #[test]
    fn bad_calls_name_the_argument() {
        let m = hexapod();
        let six = [1.0; 6];
        let arg = |e: Error| match e {
            Error::Invalid { argument, .. } | Error::Shape { argument, .. } => argument,
            other => panic!("{other:?}"),
        };
        let e = forward_kinematics(&m, &six[..5], &six[..5], &[], SETTINGS, 4).unwrap_err();
        assert_eq!(arg(e), "lengths");
        let e = forward_kinematics(&m, &six, &six[..3], &[], SETTINGS, 4).unwrap_err();
        assert_eq!(arg(e), "initial");
        let e = forward_kinematics(&m, &six, &six, &[0.1], SETTINGS, 4).unwrap_err();
        assert_eq!(arg(e), "guides");
        let bad = Settings {
            tol: 0.0,
            max_iter: 5,
        };
        assert_eq!(
            arg(forward_kinematics(&m, &six, &six, &[], bad, 4).unwrap_err()),
            "tol"
        );
        let bad = Settings {
            tol: 1e-9,
            max_iter: 0,
        };
        let e = forward_kinematics(&m, &six, &six, &[], bad, 4).unwrap_err();
        assert_eq!(arg(e), "max_iter");
    }

    #[test]
    fn the_determinants_sign() {
        assert_eq!(det_sign([[0.0, 1.0], [1.0, 0.0]]), -1.0);
        assert_eq!(det_sign([[2.0, 1.0], [1.0, 3.0]]), 1.0);
        assert_eq!(det_sign([[1.0, 2.0], [2.0, 4.0]]), 0.0);
        assert_eq!(
            det_sign([[-1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 3.0]]),
            -1.0
        );
        assert_eq!(det_sign([[f64::NAN]]), 0.0);
        assert_eq!(
            det3(&[1.0, 0.0, 0.0], &[0.0, 1.0, 0.0], &[0.0, 0.0, 1.0]),
            1.0
        );
    }
}
