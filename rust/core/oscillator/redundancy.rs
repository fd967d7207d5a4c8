//! Redundancy resolution (docs/model.md): for each pose, the l5 within its
//! stroke, with every length within its stroke, that maximises an objective
//! of the machine with l5 held there.
//!
//! The search is deterministic: the objective at [`DEFAULT_SAMPLES`] (or a
//! chosen number of) evenly spaced values over l5's stroke, then a
//! golden-section search of the bracket around the best sample down to
//! [`TOLERANCE`]. Infeasible values of l5 (a length outside its stroke, a
//! zero-length actuator, or, for the measures, a singular pose) count as
//! `−∞`. The result is the best value of l5 evaluated, so it is always
//! feasible. Every lane runs the same fixed number of evaluations, so a
//! pose's result does not depend on its lane, chunk or thread.

use super::general;
use super::geometry::{Geometry, ACTUATORS, L5};
use super::jacobian::Constraint;
use super::measures::{Inputs, Part};
use super::pose::Trig;
use super::sweep::{read_block, PoseSource};
use crate::core::batch::buffers::check_len;
use crate::core::batch::rows::{for_each_chunk, split_opt, Rows};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};
use crate::core::mechanism::frame::Frame;
use crate::core::mechanism::guide_search;
use crate::core::mechanism::kernel::{
    flags_of, legs_of, part_measures_of, state_at, weighted_from,
};
use crate::core::mechanism::place::Task;
use crate::core::mechanism::tasks::casing_line::CasingLine;
use crate::core::numerics::dispatch::{dispatch, Kernel};
use crate::core::numerics::real::{Pack, Real};

/// Samples of l5's stroke before the refinement, both ends included.
pub const DEFAULT_SAMPLES: usize = 33;

/// Width (m) of the final bracket of the refinement.
pub const TOLERANCE: f64 = 1e-9;

/// `(√5 − 1) / 2`, the golden-section ratio.
const GOLDEN: f64 = 0.618_033_988_749_894_9;

/// What the best l5 maximises (docs/model.md), always of the machine with
/// l5 held fixed (the four-input measures).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Objective {
    /// The smallest stroke margin of the five actuators (m): the distance of
    /// the nearest length (l5's included) to a stroke limit.
    #[default]
    Margin,
    /// `σ3/σ1` of `J'_T`.
    TransIsotropy,
    /// `σ3/σ1` of `J'_R`.
    RotIsotropy,
    /// The volume of the translational ellipsoid.
    TransVolume,
    /// The volume of the rotational ellipsoid.
    RotVolume,
}

impl Choice for Objective {
    const ARGUMENT: &'static str = "objective";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("margin", Objective::Margin),
        ("trans.isotropy", Objective::TransIsotropy),
        ("rot.isotropy", Objective::RotIsotropy),
        ("trans.volume", Objective::TransVolume),
        ("rot.volume", Objective::RotVolume),
    ];
}

impl Objective {
    /// The part a measure objective is of, and whether it is its volume;
    /// `None` for the margin.
    pub fn part(self) -> Option<(Part, bool)> {
        match self {
            Objective::Margin => None,
            Objective::TransIsotropy => Some((Part::Trans, false)),
            Objective::RotIsotropy => Some((Part::Rot, false)),
            Objective::TransVolume => Some((Part::Trans, true)),
            Objective::RotVolume => Some((Part::Rot, true)),
        }
    }
}

/// The smallest stroke margin (m) of l1 … l4 and l5 at lengths `lengths`
/// and `l5`: negative when some length is outside its stroke.
#[inline(always)]
pub fn margin_of<T: Real>(frame: &Frame<ACTUATORS>, j: &L5, lengths: &[T; ACTUATORS], l5: T) -> T {
    let [lo5, hi5] = j.stroke();
    let mut m = (l5 - T::splat(lo5)).min(T::splat(hi5) - l5);
    for (&l, &[lo, hi]) in lengths.iter().zip(&frame.stroke) {
        m = m.min(l - T::splat(lo)).min(T::splat(hi) - l);
    }
    m
}

/// The objective at pose `t` with l5 at `l5`; `−∞` where that l5 is not
/// feasible. The measures are the general kernel's ([`general`]), of the
/// l5-fixed `frame`.
#[inline(always)]
pub fn objective_of<P: Pack>(
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    j: &L5,
    t: &Trig<P>,
    l5: P,
    objective: Objective,
) -> P {
    let joints = general::joints(frame, l5);
    let pl = line.place(&general::coords(t));
    let legs = legs_of(frame, &joints, &pl);
    let (reachable, zero_length) = flags_of(frame, joints.within, pl.solved, &legs.length);
    let feasible = reachable & !zero_length;
    // One call of the part's measures (one SVD inlined), no closures: a
    // closure left out of line would lose the caller's SIMD target features.
    let value = match objective.part() {
        None => margin_of(frame, j, &legs.length, l5),
        Some((part, volume)) => {
            let st = state_at(line, pl, legs, joints.within);
            let w = weighted_from::<P, ACTUATORS, ACTUATORS, _>(frame, line, &st);
            let m = part_measures_of(frame, &w, part == Part::Rot);
            if volume {
                m.volume
            } else {
                m.isotropy
            }
        }
    };
    // The measures are NaN where singular: not feasible either.
    let feasible = feasible & value.is_finite();
    P::select(feasible, value, P::splat(f64::NEG_INFINITY))
}

/// The best l5 of a group of poses.
#[derive(Debug, Clone, Copy)]
pub struct Best<T: Real> {
    /// The l5 (m); NaN where no l5 reaches the pose.
    pub l5: T,
    /// The objective there; NaN where no l5 reaches the pose.
    pub value: T,
    /// Some l5 reaches the pose (every length within its stroke, and for
    /// the measures a non-singular pose).
    pub reachable: T::Mask,
}

/// The search's settings, fixed per call.
#[derive(Debug, Clone, Copy)]
pub struct Search {
    /// Samples of the stroke, at least 2.
    pub samples: usize,
    /// Golden-section steps that bring the bracket below [`TOLERANCE`].
    pub steps: usize,
}

impl Search {
    /// The settings for `samples` samples of `j`'s stroke.
    pub fn new(j: &L5, samples: usize) -> Result<Self> {
        if samples < 2 {
            return Err(Error::Invalid {
                argument: "samples",
                message: format!("must be at least 2, got {samples}"),
            });
        }
        let [lo, hi] = j.stroke();
        // The bracket is at most two sample spacings wide.
        let mut width = 2.0 * (hi - lo) / (samples - 1) as f64;
        let mut steps = 0;
        while width > TOLERANCE {
            width *= GOLDEN;
            steps += 1;
        }
        Ok(Self { samples, steps })
    }
}

/// The objective along l5 at poses `t`, as [`guide_search::maximise`]
/// evaluates it.
struct AlongL5<'a, T: Pack> {
    frame: &'a Frame<ACTUATORS>,
    line: &'a CasingLine,
    j: &'a L5,
    t: &'a Trig<T>,
    objective: Objective,
}

impl<T: Pack> guide_search::Line<T> for AlongL5<'_, T> {
    #[inline(always)]
    fn at(&self, l5: T) -> T {
        objective_of(self.frame, self.line, self.j, self.t, l5, self.objective)
    }
}

/// The best l5 at poses `t` (docs/model.md), lane by lane: the search of
/// every machine's guide ([`guide_search::maximise`]: the samples, the
/// first winning a tie, then the golden-section steps) along l5.
#[inline(always)]
pub fn best_l5_of<T: Pack>(
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    j: &L5,
    t: &Trig<T>,
    objective: Objective,
    search: Search,
) -> Best<T> {
    let along = AlongL5 {
        frame,
        line,
        j,
        t,
        objective,
    };
    let best = guide_search::maximise(
        &along,
        guide_search::Search {
            stroke: j.stroke(),
            samples: search.samples,
            steps: search.steps,
        },
    );
    Best {
        l5: best.x,
        value: best.value,
        reachable: best.reachable,
    }
}

/// Output buffers of [`best_l5_batch`], `N` poses each.
#[derive(Default)]
pub struct BestBuffers<'a> {
    /// `N`: the best l5 (m), NaN where unreachable.
    pub l5: Option<&'a mut [f64]>,
    /// `N`: the objective there, NaN where unreachable.
    pub value: Option<&'a mut [f64]>,
    /// `N`: some l5 reaches the pose.
    pub reachable: Option<&'a mut [bool]>,
}

struct BestRows<'a> {
    rows: usize,
    out: BestBuffers<'a>,
}

impl Rows for BestRows<'_> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (l0, l1) = split_opt(self.out.l5, row);
        let (v0, v1) = split_opt(self.out.value, row);
        let (r0, r1) = split_opt(self.out.reachable, row);
        (
            BestRows {
                rows: row,
                out: BestBuffers {
                    l5: l0,
                    value: v0,
                    reachable: r0,
                },
            },
            BestRows {
                rows: self.rows - row,
                out: BestBuffers {
                    l5: l1,
                    value: v1,
                    reachable: r1,
                },
            },
        )
    }
}

/// The best l5 of poses `first .. first + n` of `src` (whose own l5, if
/// any, is not used), in parallel on the current rayon pool.
#[allow(clippy::too_many_arguments)]
pub fn best_l5_batch<S: PoseSource>(
    geo: &Geometry,
    src: &S,
    objective: Objective,
    constraint: Constraint,
    samples: usize,
    first: usize,
    n: usize,
    out: BestBuffers<'_>,
    chunk: usize,
) -> Result<()> {
    let j = *geo.l5().ok_or_else(|| Error::Invalid {
        argument: "geometry",
        message: "the best l5 needs a geometry with an l5 actuator".into(),
    })?;
    let search = Search::new(&j, samples)?;
    if first.checked_add(n).is_none_or(|end| end > src.len()) {
        return Err(Error::Invalid {
            argument: "first",
            message: format!("poses {first}..{first}+{n} are outside 0..{}", src.len()),
        });
    }
    if let Some(b) = &out.l5 {
        check_len("l5", b, n, 1)?;
    }
    if let Some(b) = &out.value {
        check_len("value", b, n, 1)?;
    }
    if let Some(b) = &out.reachable {
        check_len("reachable", b, n, 1)?;
    }
    let rows = BestRows { rows: n, out };
    let src: &dyn PoseSource = src;
    let frame = general::frame(geo, Inputs::FixedL5)?;
    let line = general::line(constraint);
    let (frame, line) = (&frame, &line);
    for_each_chunk(rows, chunk, &|start, mut r: BestRows<'_>| {
        dispatch(BestChunk {
            geo,
            frame,
            line,
            j: &j,
            src,
            objective,
            search,
            first: first + start,
            n: r.rows,
            out: &mut r.out,
        })
    })
}

struct BestChunk<'a, 'b> {
    geo: &'a Geometry,
    frame: &'a Frame<ACTUATORS>,
    line: &'a CasingLine,
    j: &'a L5,
    src: &'a dyn PoseSource,
    objective: Objective,
    search: Search,
    first: usize,
    n: usize,
    out: &'a mut BestBuffers<'b>,
}

impl Kernel for BestChunk<'_, '_> {
    type Output = Result<()>;
    #[inline(always)]
    fn run<P: Pack>(self) -> Result<()> {
        let mut done = 0;
        while done < self.n {
            let block = read_block::<P>(self.geo, self.src, self.first + done, self.n - done)?;
            let r = best_l5_of(
                self.frame,
                self.line,
                self.j,
                &block.trig,
                self.objective,
                self.search,
            );
            let m = block.m;
            let rows = done..done + m;
            if let Some(b) = self.out.l5.as_deref_mut() {
                b[rows.clone()].copy_from_slice(&r.l5.store().as_ref()[..m]);
            }
            if let Some(b) = self.out.value.as_deref_mut() {
                b[rows.clone()].copy_from_slice(&r.value.store().as_ref()[..m]);
            }
            if let Some(b) = self.out.reachable.as_deref_mut() {
                for (lane, x) in b[rows].iter_mut().enumerate() {
                    *x = P::mask_lane(r.reachable, lane);
                }
            }
            done += m;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::numerics::dispatch::{run_on, Isa};
    use crate::core::numerics::real::Lanes;
    use crate::core::oscillator::kinematics::ZERO_LENGTH;
    use crate::core::oscillator::measures::manipulability_at;
    use crate::core::oscillator::own_kernel;
    use crate::core::oscillator::pose::{test_poses, Pose};
    use crate::core::oscillator::sweep::PoseList;

    /// [`objective_of`] at one pose (the general kernel), l5 at `l5`.
    fn objective1(
        frame: &Frame<ACTUATORS>,
        j: &L5,
        t: &Trig<f64>,
        l5: f64,
        objective: Objective,
    ) -> f64 {
        let line = general::line(Constraint::Exact);
        let one = |x: f64| Lanes([x]);
        let t1 = Trig {
            z: one(t.z),
            sr: one(t.sr),
            cr: one(t.cr),
            sp: one(t.sp),
            cp: one(t.cp),
            sy: one(t.sy),
            cy: one(t.cy),
        };
        objective_of(frame, &line, j, &t1, one(l5), objective).0[0]
    }

    /// The objective by the oscillator's own kernel, which the general one
    /// replaced.
    fn objective_own(geo: &Geometry, t: &Trig<f64>, l5: f64, objective: Objective) -> f64 {
        let legs = crate::core::oscillator::kinematics::legs_of(geo, t, l5);
        let mut feasible = own_kernel::reachable_of(geo, &legs.length, l5);
        for &l in &legs.length {
            feasible = feasible && ZERO_LENGTH <= l;
        }
        let value = match objective.part() {
            None => {
                let j = geo.l5().unwrap();
                let [lo5, hi5] = j.stroke();
                let mut m = (l5 - lo5).min(hi5 - l5);
                for (&l, &[lo, hi]) in legs.length.iter().zip(geo.stroke()) {
                    m = m.min(l - lo).min(hi - l);
                }
                m
            }
            Some((part, volume)) => {
                let (m, _) = own_kernel::part_measures_of(geo, &legs, Constraint::Exact, part);
                if volume {
                    m.volume
                } else {
                    m.isotropy
                }
            }
        };
        if feasible && value.is_finite() {
            value
        } else {
            f64::NEG_INFINITY
        }
    }

    fn run(objective: Objective, p: &[[f64; 4]], chunk: usize) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
        let geo = Geometry::default_oscillator();
        let n = p.len();
        let (mut l5, mut value, mut reach) = (vec![0.0; n], vec![0.0; n], vec![false; n]);
        let out = BestBuffers {
            l5: Some(&mut l5),
            value: Some(&mut value),
            reachable: Some(&mut reach),
        };
        let src = PoseList(p);
        best_l5_batch(
            &geo,
            &src,
            objective,
            Constraint::Exact,
            DEFAULT_SAMPLES,
            0,
            n,
            out,
            chunk,
        )
        .unwrap();
        (l5, value, reach)
    }

    /// The search beats every value of a dense sweep of the stroke, up to
    /// what 1e-9 m of l5 can change; and the objective it reports is the
    /// objective at the l5 it reports.
    #[test]
    fn best_l5_beats_a_dense_sweep() {
        let geo = Geometry::default_oscillator();
        let j = *geo.l5().unwrap();
        let p = test_poses(23);
        let frame = general::frame(&geo, Inputs::FixedL5).unwrap();
        for &(_, objective) in Objective::CHOICES {
            let (l5, value, reach) = run(objective, &p, 5);
            for (i, q) in p.iter().enumerate() {
                let t = Pose::from_array(*q).trig();
                let dense = (0..=3000)
                    .map(|k| {
                        // The dense sweep by the oscillator's own kernel (a
                        // plain scalar one), which the general kernel must
                        // match bitwise (checked at every 100th sample).
                        let x = 0.15 + 0.3 * k as f64 / 3000.0;
                        let own = objective_own(&geo, &t, x, objective);
                        if k % 100 == 0 {
                            let v = objective1(&frame, &j, &t, x, objective);
                            assert!(v == own, "{objective:?} pose {i} l5 {x}: {v} vs {own}");
                        }
                        own
                    })
                    .fold(f64::NEG_INFINITY, f64::max);
                assert_eq!(
                    reach[i],
                    dense > f64::NEG_INFINITY,
                    "pose {i} {objective:?}"
                );
                if !reach[i] {
                    assert!(l5[i].is_nan() && value[i].is_nan());
                    continue;
                }
                let at = objective1(&frame, &j, &t, l5[i], objective);
                assert_eq!(at.to_bits(), value[i].to_bits());
                assert!(
                    value[i] >= dense - 1e-9 * dense.abs().max(1.0),
                    "{objective:?} pose {i}: {} < {dense}",
                    value[i]
                );
                let m = manipulability_at(
                    &geo,
                    &Pose::from_array(*q),
                    l5[i],
                    Constraint::Exact,
                    Default::default(),
                )
                .unwrap();
                assert!(m.reachable);
            }
        }
    }

    #[test]
    fn every_path_and_chunk_gives_the_same_bits() {
        let geo = Geometry::default_oscillator();
        let j = *geo.l5().unwrap();
        let p = test_poses(23);
        let want = run(Objective::RotIsotropy, &p, 1);
        for chunk in [3, 7, 100] {
            let got = run(Objective::RotIsotropy, &p, chunk);
            assert_eq!(
                got.0.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                want.0.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
        }
        let search = Search::new(&j, DEFAULT_SAMPLES).unwrap();
        for isa in Isa::ALL {
            let n = p.len();
            let mut l5 = vec![0.0; n];
            let mut out = BestBuffers {
                l5: Some(&mut l5),
                ..Default::default()
            };
            let src = PoseList(&p);
            let frame = general::frame(&geo, Inputs::FixedL5).unwrap();
            let line = general::line(Constraint::Exact);
            let k = BestChunk {
                geo: &geo,
                frame: &frame,
                line: &line,
                j: &j,
                src: &src,
                objective: Objective::RotIsotropy,
                search,
                first: 0,
                n,
                out: &mut out,
            };
            if let Ok(r) = run_on(isa, k) {
                r.unwrap();
                for (a, b) in l5.iter().zip(&want.0) {
                    assert_eq!(a.to_bits(), b.to_bits(), "{isa:?}");
                }
            }
        }
    }

    #[test]
    fn a_geometry_without_l5_is_refused() {
        let g = Geometry::default_oscillator();
        let fixed = Geometry::new(
            g.base().map(|v| v.into()),
            g.platform().map(|v| v.into()),
            *g.stroke(),
            *g.max_rate(),
        )
        .unwrap();
        let p = test_poses(23);
        let e = best_l5_batch(
            &fixed,
            &PoseList(&p),
            Objective::Margin,
            Constraint::Exact,
            DEFAULT_SAMPLES,
            0,
            p.len(),
            BestBuffers::default(),
            4,
        );
        assert!(e.is_err());
        assert!(Search::new(g.l5().unwrap(), 1).is_err());
        assert_eq!(Search::new(g.l5().unwrap(), 33).unwrap().steps, 35);
    }
}
