//! The best position of one guide of any machine (docs/model.md, "The best
//! guide position"): per pose, the position `s` within the guide's stroke,
//! with every leg within its stroke, that maximises an objective of the
//! machine with the guide held at `s` (the other guides where the machine
//! holds them).
//!
//! The search is the casing oscillator's (`oscillator::redundancy`), step
//! for step: the objective at `samples` evenly spaced positions (both ends
//! exact), then a golden-section search of the two sample spacings around
//! the best sample (the first sample wins a tie) down to a bracket of
//! [`TOLERANCE`]. A position where a leg leaves its stroke or has zero
//! length, the task cannot place the platform, or (for the measures) the
//! pose is singular counts as `−∞`; the result is the best position
//! evaluated, so it is always feasible. Every lane runs the same fixed
//! number of evaluations with its own positions ([`Joints::with_guide`]),
//! so a pose's result does not depend on its lane, chunk or thread.

use super::frame::Frame;
use super::kernel::{legs_of, measures_from, state_of, Joints, ZERO_LENGTH};
use super::machine::{Inputs, Machine, Visit};
use super::place::{Coords, Placement, Task};
use super::table::{fill, Flat, Op, Table, Writer};
use super::tasks::casing_line::LineModel;
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::numerics::real::{Mask, Pack, Real};

/// Samples of the stroke before the refinement, both ends included.
pub const DEFAULT_SAMPLES: usize = 33;

/// Width (m) of the refinement's final bracket.
pub const TOLERANCE: f64 = 1e-9;

/// Rows per chunk: each row costs some 70 evaluations of the objective.
pub const CHUNK: usize = 64;

/// `(√5 − 1) / 2`, the golden-section ratio.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// What the best position maximises, always of the machine with the guide
/// held (the legs as inputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum GuideObjective {
    /// The smallest stroke margin of the legs and the guide (m).
    #[default]
    Margin,
    /// `σ3/σ1` of `J'_T`.
    TransIsotropy,
    /// `σ3/σ1` of `J'_R`.
    RotIsotropy,
    /// The translational ellipsoid's volume.
    TransVolume,
    /// The rotational ellipsoid's volume.
    RotVolume,
}

impl Choice for GuideObjective {
    const ARGUMENT: &'static str = "objective";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("margin", GuideObjective::Margin),
        ("trans.isotropy", GuideObjective::TransIsotropy),
        ("rot.isotropy", GuideObjective::RotIsotropy),
        ("trans.volume", GuideObjective::TransVolume),
        ("rot.volume", GuideObjective::RotVolume),
    ];
}

/// A function of one position per lane, maximised by [`maximise`].
pub trait Line<T: Real> {
    /// The value at `x` (`−∞` where infeasible).
    fn at(&self, x: T) -> T;
}

/// The search's settings, fixed per call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    /// `[lo, hi]`, the stroke searched (m).
    pub stroke: [f64; 2],
    /// Samples of the stroke, at least 2.
    pub samples: usize,
    /// Golden-section steps that bring the bracket below [`TOLERANCE`].
    pub steps: usize,
}

impl Search {
    /// The settings for `samples` samples of `stroke` (`lo < hi`).
    pub fn new(stroke: [f64; 2], samples: usize) -> Result<Self> {
        if samples < 2 {
            return Err(Error::Invalid {
                argument: "samples",
                message: format!("must be at least 2, got {samples}"),
            });
        }
        let [lo, hi] = stroke;
        // The bracket is at most two sample spacings wide.
        let mut width = 2.0 * (hi - lo) / (samples - 1) as f64;
        let mut steps = 0;
        while width > TOLERANCE {
            width *= GOLDEN;
            steps += 1;
        }
        Ok(Self {
            stroke,
            samples,
            steps,
        })
    }
}

/// Sample `k` of `samples` over `[lo, hi]`, both ends exact.
#[inline(always)]
fn sample(lo: f64, hi: f64, k: usize, samples: usize) -> f64 {
    if k + 1 == samples {
        hi
    } else {
        lo + (hi - lo) * (k as f64 / (samples - 1) as f64)
    }
}

/// The best position of a block of lanes.
#[derive(Debug, Clone, Copy)]
pub struct Best<T: Real> {
    /// The position (m); NaN where none is feasible.
    pub x: T,
    /// The value there; NaN where none is feasible.
    pub value: T,
    /// Some position is feasible.
    pub reachable: T::Mask,
}

/// The maximum of `f` over the search's stroke, lane by lane (module docs).
///
/// One loop of evaluations, so that `f` (an SVD for the measures) is
/// inlined once: the samples, then the bracket's two interior points, then
/// the golden-section steps.
#[inline(always)]
pub fn maximise<T: Real, L: Line<T>>(f: &L, search: Search) -> Best<T> {
    let [lo, hi] = search.stroke;
    let n = search.samples;
    let g = T::splat(GOLDEN);
    let mut best_v = T::splat(f64::NEG_INFINITY);
    let mut best_x = T::splat(lo);
    let mut best_k = T::splat(0.0);
    // The golden-section state: bracket [a, b], interior points c < d.
    let zero = T::splat(0.0);
    let (mut a, mut b, mut c, mut d, mut fc, mut fd) = (zero, zero, zero, zero, zero, zero);
    let mut left = <T::Mask as Mask>::splat(false);
    for step in 0..n + 2 + search.steps {
        let x = if step < n {
            T::splat(sample(lo, hi, step, n))
        } else if step == n {
            // The best sample's neighbours, within the stroke.
            let h = T::splat((hi - lo) / (n - 1) as f64);
            let one = T::splat(1.0);
            a = (T::splat(lo) + h * (best_k - one)).max(T::splat(lo));
            b = (T::splat(lo) + h * (best_k + one)).min(T::splat(hi));
            c = b - g * (b - a);
            d = a + g * (b - a);
            c
        } else if step == n + 1 {
            d
        } else {
            // The maximum is in [a, d] where f(c) > f(d), else in [c, b].
            left = fd.lt(fc);
            let (na, nb) = (T::select(left, a, c), T::select(left, d, b));
            a = na;
            b = nb;
            T::select(left, nb - g * (nb - na), na + g * (nb - na))
        };
        let v = f.at(x);
        if step < n {
            // Strictly better: the first sample wins a tie.
            let better = best_v.lt(v);
            best_v = T::select(better, v, best_v);
            best_x = T::select(better, x, best_x);
            best_k = T::select(better, T::splat(step as f64), best_k);
            continue;
        }
        if step == n {
            fc = v;
        } else if step == n + 1 {
            fd = v;
        } else {
            let (oc, od, ofc, ofd) = (c, d, fc, fd);
            c = T::select(left, x, od);
            d = T::select(left, oc, x);
            fc = T::select(left, v, ofd);
            fd = T::select(left, ofc, v);
        }
        let better = best_v.lt(v);
        best_v = T::select(better, v, best_v);
        best_x = T::select(better, x, best_x);
    }
    let reachable = T::splat(f64::NEG_INFINITY).lt(best_v);
    let nan = T::splat(f64::NAN);
    Best {
        x: T::select(reachable, best_x, nan),
        value: T::select(reachable, best_v, nan),
        reachable,
    }
}

/// The objective at a block of poses as a function of guide `guide`'s
/// position (the placement, which does not depend on it, computed once).
struct AtPoses<'a, P: Pack, T, const N: usize> {
    frame: &'a Frame<N>,
    task: &'a T,
    e: &'a Coords<P, N>,
    pl: Placement<P, N>,
    guide: usize,
    objective: GuideObjective,
}

impl<P: Pack, T: Task<N>, const N: usize> Line<P> for AtPoses<'_, P, T, N> {
    #[inline(always)]
    fn at(&self, s: P) -> P {
        let frame = self.frame;
        let joints = Joints::with_guide(frame, self.guide, s);
        let (value, mut feasible, lengths) = match self.objective {
            GuideObjective::Margin => {
                let legs = legs_of(frame, &joints, &self.pl);
                let [lo, hi] = frame.guides.get(self.guide).map_or([0.0; 2], |g| g.stroke);
                let mut m = (s - P::splat(lo)).min(P::splat(hi) - s);
                let mut inside = self.pl.solved & joints.within;
                for (&l, &[lo, hi]) in legs.length.iter().zip(&frame.stroke) {
                    m = m.min(l - P::splat(lo)).min(P::splat(hi) - l);
                    inside = inside & P::splat(lo).le(l) & l.le(P::splat(hi));
                }
                (m, inside, legs.length)
            }
            measure => {
                let st = state_of(frame, self.task, self.e, &joints);
                let m = measures_from::<P, N, N, T>(frame, self.task, &st);
                let value = match measure {
                    GuideObjective::TransIsotropy => m.trans.isotropy,
                    GuideObjective::RotIsotropy => m.rot.isotropy,
                    GuideObjective::TransVolume => m.trans.volume,
                    _ => m.rot.volume,
                };
                (value, m.reachable, m.lengths)
            }
        };
        for &l in &lengths {
            feasible = feasible & P::splat(ZERO_LENGTH).le(l);
        }
        // The measures are NaN where singular: not feasible either.
        let feasible = feasible & value.is_finite();
        P::select(feasible, value, P::splat(f64::NEG_INFINITY))
    }
}

struct SearchOp<'f, T, const N: usize> {
    frame: &'f Frame<N>,
    task: &'f T,
    guide: usize,
    objective: GuideObjective,
    search: Search,
}

impl<T: Task<N>, const N: usize> Op<N> for SearchOp<'_, T, N> {
    #[inline(always)]
    fn run<P: Pack>(&self, _first: usize, e: &Coords<P, N>, w: &mut Writer<'_, '_>) -> Result<()> {
        let f = AtPoses {
            frame: self.frame,
            task: self.task,
            e,
            pl: self.task.place(e),
            guide: self.guide,
            objective: self.objective,
        };
        let best = maximise(&f, self.search);
        w.scalar(0, best.x);
        w.scalar(1, best.value);
        w.flag::<P>(0, best.reachable);
        Ok(())
    }
}

struct BestGuide<'s> {
    source: &'s Flat<'s>,
    guide: usize,
    objective: GuideObjective,
    search: Search,
    chunk: usize,
}

impl Visit for BestGuide<'_> {
    type Output = Table;
    fn visit<const N: usize, const C: usize, T: Task<N>>(
        self,
        frame: &Frame<N>,
        task: &T,
    ) -> Result<Table> {
        let rows = self.source.values.len() / N;
        let mut t = Table::new(
            rows,
            &[("l5", vec![]), ("objective", vec![])],
            &["reachable"],
        )?;
        let op = SearchOp {
            frame,
            task,
            guide: self.guide,
            objective: self.objective,
            search: self.search,
        };
        fill::<N, _, _>(self.source, task, &op, &mut t, self.chunk)?;
        Ok(t)
    }
}

/// The best position of guide `guide` (0-based) of `machine` at `values`
/// (rows of its task coordinates, flat, row-major), on the current rayon
/// pool: fields `l5` (m, NaN where no position reaches the pose),
/// `objective` (NaN likewise) and the flag `reachable`.
pub fn best_guide(
    machine: &Machine,
    values: &[f64],
    guide: usize,
    objective: GuideObjective,
    samples: usize,
    model: LineModel,
    chunk: usize,
) -> Result<Table> {
    let count = machine.guides().len();
    let g = machine.guides().get(guide).ok_or_else(|| Error::Invalid {
        argument: "guide",
        message: if count == 0 {
            "this machine has no guides, so no guide position to choose".into()
        } else {
            format!("must be from 0 to {} (0-based), got {guide}", count - 1)
        },
    })?;
    let search = Search::new(g.stroke, samples)?;
    let source = Flat::poses(values, machine.kind().legs())?;
    machine.visit(
        Inputs::Legs,
        model,
        BestGuide {
            source: &source,
            guide,
            objective,
            search,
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

    /// `m` with guide 0 carrying `leg` along `direction` from `anchor`.
    fn guided(m: &Machine, leg: usize, anchor: [f64; 3], direction: [f64; 3]) -> Machine {
        let g = Guide {
            anchor,
            direction,
            stroke: [0.0, 0.4],
            max_rate: 0.05,
            legs: vec![leg],
            position: 0.2,
        };
        Machine::new(m.kind(), m.legs().to_vec(), vec![g], m.axes().to_vec()).unwrap()
    }

    /// `m` with guide 0 held at `s`.
    fn held(m: &Machine, s: f64) -> Machine {
        let mut guides = m.guides().to_vec();
        guides[0].position = s;
        Machine::new(m.kind(), m.legs().to_vec(), guides, m.axes().to_vec()).unwrap()
    }

    /// The objective with the guide held at `s`, through the batches.
    fn objective_at(m: &Machine, rows: &[f64], s: f64, objective: GuideObjective) -> Vec<f64> {
        let h = held(m, s);
        let [glo, ghi] = m.guides()[0].stroke;
        let n = m.kind().legs();
        let what = if objective == GuideObjective::Margin {
            What::InverseKinematics
        } else {
            What::Measures
        };
        let t = batch(&h, what, rows, Inputs::Legs, LineModel::Exact, 5).unwrap();
        let lengths = t.value("lengths").unwrap();
        (0..rows.len() / n)
            .map(|i| {
                let l = &lengths[i * n..(i + 1) * n];
                let (v, ok) = match objective {
                    GuideObjective::Margin => {
                        let mut v = (s - glo).min(ghi - s);
                        let mut ok = true;
                        for (x, leg) in l.iter().zip(m.legs()) {
                            let [lo, hi] = leg.stroke;
                            v = v.min(x - lo).min(hi - x);
                            ok &= lo <= *x && *x <= hi;
                        }
                        (v, ok)
                    }
                    other => {
                        let name = other.name();
                        (t.value(name).unwrap()[i], t.flag("reachable").unwrap()[i])
                    }
                };
                if ok && v.is_finite() {
                    v
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect()
    }

    fn hexapod_poses() -> Vec<f64> {
        vec![
            0.0, 0.0, 1.0, 0.0, 0.0, 0.0, //
            0.1, -0.05, 1.1, 0.1, 0.0, 0.05, //
            -0.05, 0.1, 0.95, 0.0, -0.1, 0.2, //
            0.0, 0.0, 3.0, 0.0, 0.0, 0.0, // out of every stroke
            0.02, 0.01, 1.05, -0.05, 0.08, -0.1,
        ]
    }

    /// The search is beaten by no position of a dense sweep (up to what
    /// 1e-9 m can change), reports the objective at the position it
    /// reports, and a pose no position reaches is NaN and unreachable.
    #[test]
    fn the_search_beats_a_dense_sweep() {
        let m = guided(&hexapod(), 0, [1.0, 0.0, -0.2], [0.0, 0.0, 2.0]);
        let rows = hexapod_poses();
        let n = rows.len() / 6;
        for &(_, objective) in GuideObjective::CHOICES {
            let t = best_guide(&m, &rows, 0, objective, 9, LineModel::Exact, 2).unwrap();
            let (x, v) = (t.value("l5").unwrap(), t.value("objective").unwrap());
            let reach = t.flag("reachable").unwrap();
            let mut dense = vec![f64::NEG_INFINITY; n];
            for k in 0..=400 {
                let s = 0.4 * k as f64 / 400.0;
                for (d, o) in dense.iter_mut().zip(objective_at(&m, &rows, s, objective)) {
                    *d = d.max(o);
                }
            }
            for i in 0..n {
                assert_eq!(reach[i], dense[i] > f64::NEG_INFINITY, "{objective:?} {i}");
                if !reach[i] {
                    assert!(x[i].is_nan() && v[i].is_nan());
                    continue;
                }
                assert!((0.0..=0.4).contains(&x[i]));
                let at = objective_at(&m, &rows[6 * i..6 * i + 6], x[i], objective)[0];
                assert_eq!(at.to_bits(), v[i].to_bits(), "{objective:?} {i}");
                assert!(
                    v[i] >= dense[i] - 1e-9 * dense[i].abs().max(1.0),
                    "{objective:?} {i}: {} < {}",
                    v[i],
                    dense[i]
                );
            }
            assert!(!reach[3]);
        }
    }

    /// Chunks and threads change no bit; a 3-RPS (its parasitic motion
    /// solved once per block) is searched the same way.
    #[test]
    fn every_chunk_gives_the_same_bits_and_a_3rps_is_searched() {
        let m = guided(&rps3(0.6, 0.35), 0, [0.6, 0.0, -0.1], [0.0, 0.0, 1.0]);
        let rows = [0.8, 0.0, 0.0, 0.9, 0.1, -0.1, 0.85, -0.05, 0.1];
        let o = GuideObjective::TransIsotropy;
        let want = best_guide(&m, &rows, 0, o, 5, LineModel::Exact, 1).unwrap();
        for chunk in [2, 100] {
            let got = best_guide(&m, &rows, 0, o, 5, LineModel::Exact, chunk).unwrap();
            assert_eq!(got, want);
        }
        let x = want.value("l5").unwrap();
        for (i, &s) in x.iter().enumerate() {
            assert!(want.flag("reachable").unwrap()[i]);
            let best = want.value("objective").unwrap()[i];
            for k in 0..=80 {
                let at = objective_at(&m, &rows[3 * i..3 * i + 3], 0.2 * k as f64 / 80.0, o)[0];
                assert!(at <= best * (1.0 + 1e-12), "{i} {k}");
            }
            assert!((0.0..=0.2).contains(&s));
        }
    }

    #[test]
    fn bad_calls_name_the_argument() {
        let plain = hexapod();
        let m = guided(&plain, 0, [1.0, 0.0, -0.2], [0.0, 0.0, 1.0]);
        let rows = hexapod_poses();
        let o = GuideObjective::Margin;
        let arg = |e: Error| match e {
            Error::Invalid { argument, .. } => argument,
            Error::Shape { argument, .. } => argument,
            Error::NonFinite { argument, .. } => argument,
            other => panic!("{other:?}"),
        };
        let e = best_guide(&plain, &rows, 0, o, 9, LineModel::Exact, 4).unwrap_err();
        assert_eq!(arg(e), "guide");
        let e = best_guide(&m, &rows, 1, o, 9, LineModel::Exact, 4).unwrap_err();
        assert_eq!(arg(e), "guide");
        let e = best_guide(&m, &rows, 0, o, 1, LineModel::Exact, 4).unwrap_err();
        assert_eq!(arg(e), "samples");
        let e = best_guide(&m, &rows[..5], 0, o, 9, LineModel::Exact, 4).unwrap_err();
        assert_eq!(arg(e), "poses");
        let e = best_guide(&m, &rows, 0, o, 9, LineModel::Paper, 4).unwrap_err();
        assert_eq!(arg(e), "constraint");
        let mut bad = rows.clone();
        bad[7] = f64::NAN;
        let e = best_guide(&m, &bad, 0, o, 9, LineModel::Exact, 4).unwrap_err();
        assert_eq!(arg(e), "poses");
        assert_eq!(Search::new([0.0, 0.3], 33).unwrap().steps, 35);
        assert!(GuideObjective::parse("volume").is_err());
    }
}
