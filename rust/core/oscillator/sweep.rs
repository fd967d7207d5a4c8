//! Evaluating the per-pose kernel over many poses: a pose source, output
//! buffers (each field optional), chunks across rayon workers, and blocks of
//! SIMD lanes inside a chunk.
//!
//! Poses are packed a lane group at a time and the kernel of
//! [`super::measures`] runs on all of them at once, on the widest lanes the
//! CPU has ([`dispatch`], once per chunk). Lanes never interact and no
//! operation is contracted into a fused multiply-add, so every path, chunk
//! size and thread count gives the same bits as
//! [`super::measures::manipulability`] on the pose alone.

use super::general;
use super::geometry::{Geometry, ACTUATORS};
use super::jacobian::Constraint;
use super::kinematics::{check_l5, check_pose};
use super::measures::{Inputs, PartMeasures, PoseMeasures};
use super::normalize::RangeSink;
use super::pose::{Pose, Trig};
use crate::core::batch::buffers::check_len;
use crate::core::batch::range::Range;
use crate::core::batch::rows::{for_each_chunk, split_opt, Rows};
use crate::core::error::{Error, Result};
use crate::core::mechanism::frame::Frame;
use crate::core::mechanism::tasks::casing_line::CasingLine;
use crate::core::numerics::dispatch::{dispatch, Kernel, MAX_LANES};
use crate::core::numerics::real::{Mask, Pack};

/// Where poses come from: a list, or the Cartesian product of grid axes,
/// each pose with the l5 it is evaluated at.
pub trait PoseSource: Sync {
    /// Name used in errors (`"poses"`, `"grid"`).
    fn argument(&self) -> &'static str;
    /// Number of poses.
    fn len(&self) -> usize;
    /// True when there are no poses.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Validated trigonometry of poses `first .. first + out.len()`, and
    /// their l5 in `l5` (same length). A source that carries no l5 leaves
    /// `l5` as it is: the caller fills it with the geometry's mid-stroke.
    fn fill(&self, first: usize, out: &mut [Trig<f64>], l5: &mut [f64]) -> Result<()>;
}

/// A slice of `(z, roll, pitch, yaw)` poses, validated as they are read.
pub struct PoseList<'a>(pub &'a [[f64; 4]]);

impl PoseSource for PoseList<'_> {
    fn argument(&self) -> &'static str {
        "poses"
    }
    fn len(&self) -> usize {
        self.0.len()
    }
    fn fill(&self, first: usize, out: &mut [Trig<f64>], _l5: &mut [f64]) -> Result<()> {
        for (k, (t, p)) in out.iter_mut().zip(&self.0[first..]).enumerate() {
            *t = check_pose("poses", first + k, &Pose::from_array(*p))?;
        }
        Ok(())
    }
}

/// A source with one l5 per pose: `l5[i]` for pose `i` of `src`.
pub struct WithL5<'a, S> {
    /// The poses.
    pub src: &'a S,
    /// One value per pose (m).
    pub l5: &'a [f64],
    /// A NaN (or infinite) value is an error naming `"l5"` when true; when
    /// false it leaves that pose at mid-stroke.
    pub strict: bool,
}

impl<S: PoseSource> PoseSource for WithL5<'_, S> {
    fn argument(&self) -> &'static str {
        self.src.argument()
    }
    fn len(&self) -> usize {
        self.src.len()
    }
    fn fill(&self, first: usize, out: &mut [Trig<f64>], l5: &mut [f64]) -> Result<()> {
        if self.l5.len() != self.src.len() {
            return Err(Error::Shape {
                argument: "l5",
                expected: format!("{} values, one per pose", self.src.len()),
                got: format!("{} values", self.l5.len()),
            });
        }
        self.src.fill(first, out, l5)?;
        for (k, (x, &v)) in l5.iter_mut().zip(&self.l5[first..]).enumerate() {
            if self.strict {
                *x = check_l5("l5", first + k, v)?;
            } else if v.is_finite() {
                *x = v;
            }
        }
        Ok(())
    }
}

/// Output buffers of one part (trans or rot), `N` poses, row-major.
#[derive(Default)]
pub struct PartBuffers<'a> {
    /// `N × 3`.
    pub singular_values: Option<&'a mut [f64]>,
    /// `N`.
    pub volume: Option<&'a mut [f64]>,
    /// `N`.
    pub isotropy: Option<&'a mut [f64]>,
}

/// Output buffers of a sweep; fields left `None` are not stored.
#[derive(Default)]
pub struct MeasureBuffers<'a> {
    /// `N × 4`.
    pub lengths: Option<&'a mut [f64]>,
    /// `N`.
    pub reachable: Option<&'a mut [bool]>,
    /// `N`.
    pub singular: Option<&'a mut [bool]>,
    /// Translational part.
    pub trans: PartBuffers<'a>,
    /// Rotational part.
    pub rot: PartBuffers<'a>,
    /// Gathers the min and max of both parts' volumes and isotropies over
    /// the normalisation set as the poses are evaluated (see
    /// [`RangeSink`]).
    pub ranges: Option<&'a RangeSink>,
}

fn check_opt<T>(name: &'static str, buf: &Option<&mut [T]>, n: usize, width: usize) -> Result<()> {
    match buf {
        Some(b) => check_len(name, b, n, width),
        None => Ok(()),
    }
}

impl<'a> PartBuffers<'a> {
    fn split(self, row: usize) -> (Self, Self) {
        let (s0, s1) = split_opt(self.singular_values, 3 * row);
        let (v0, v1) = split_opt(self.volume, row);
        let (i0, i1) = split_opt(self.isotropy, row);
        (
            PartBuffers {
                singular_values: s0,
                volume: v0,
                isotropy: i0,
            },
            PartBuffers {
                singular_values: s1,
                volume: v1,
                isotropy: i1,
            },
        )
    }

    fn check(&self, n: usize) -> Result<()> {
        check_opt("singular_values", &self.singular_values, n, 3)?;
        check_opt("volume", &self.volume, n, 1)?;
        check_opt("isotropy", &self.isotropy, n, 1)
    }

    /// Stores lanes `0..m` of `p` at rows `row..row + m`.
    #[inline(always)]
    fn store<P: Pack>(&mut self, row: usize, m: usize, p: &PartMeasures<P>) {
        if let Some(b) = self.singular_values.as_deref_mut() {
            let s = stored(&p.singular_values);
            for lane in 0..m {
                for (j, sj) in s.iter().enumerate() {
                    b[3 * (row + lane) + j] = sj.as_ref()[lane];
                }
            }
        }
        if let Some(b) = self.volume.as_deref_mut() {
            b[row..row + m].copy_from_slice(&p.volume.store().as_ref()[..m]);
        }
        if let Some(b) = self.isotropy.as_deref_mut() {
            b[row..row + m].copy_from_slice(&p.isotropy.store().as_ref()[..m]);
        }
    }
}

impl MeasureBuffers<'_> {
    /// Checks every present buffer against `n` poses.
    pub fn check(&self, n: usize) -> Result<()> {
        check_opt("lengths", &self.lengths, n, ACTUATORS)?;
        check_opt("reachable", &self.reachable, n, 1)?;
        check_opt("singular", &self.singular, n, 1)?;
        self.trans.check(n)?;
        self.rot.check(n)
    }

    /// Stores lanes `0..m` of `p` at rows `row..row + m`.
    #[inline(always)]
    fn store<P: Pack>(&mut self, row: usize, m: usize, p: &PoseMeasures<P>) {
        if let Some(b) = self.lengths.as_deref_mut() {
            let l = stored(&p.lengths);
            for lane in 0..m {
                for (j, lj) in l.iter().enumerate() {
                    b[ACTUATORS * (row + lane) + j] = lj.as_ref()[lane];
                }
            }
        }
        if let Some(b) = self.reachable.as_deref_mut() {
            for (lane, x) in b[row..row + m].iter_mut().enumerate() {
                *x = P::mask_lane(p.reachable, lane);
            }
        }
        if let Some(b) = self.singular.as_deref_mut() {
            for (lane, x) in b[row..row + m].iter_mut().enumerate() {
                *x = P::mask_lane(p.singular, lane);
            }
        }
        self.trans.store(row, m, &p.trans);
        self.rot.store(row, m, &p.rot);
    }
}

/// The lanes of each element (a loop, not `array::map`, whose closure may be
/// compiled out of line, without the caller's SIMD target features).
#[inline(always)]
fn stored<P: Pack, const K: usize>(v: &[P; K]) -> [P::Array; K] {
    let mut out = [v[0].store(); K];
    for (o, x) in out.iter_mut().zip(v) {
        *o = x.store();
    }
    out
}

struct Chunked<'a> {
    rows: usize,
    out: MeasureBuffers<'a>,
}

impl Rows for Chunked<'_> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let o = self.out;
        let (l0, l1) = split_opt(o.lengths, ACTUATORS * row);
        let (r0, r1) = split_opt(o.reachable, row);
        let (s0, s1) = split_opt(o.singular, row);
        let (t0, t1) = o.trans.split(row);
        let (q0, q1) = o.rot.split(row);
        (
            Chunked {
                rows: row,
                out: MeasureBuffers {
                    lengths: l0,
                    reachable: r0,
                    singular: s0,
                    trans: t0,
                    rot: q0,
                    ranges: o.ranges,
                },
            },
            Chunked {
                rows: self.rows - row,
                out: MeasureBuffers {
                    lengths: l1,
                    reachable: r1,
                    singular: s1,
                    trans: t1,
                    rot: q1,
                    ranges: o.ranges,
                },
            },
        )
    }
}

/// Evaluates poses `first .. first + n` of `src` into `out` (buffers of `n`
/// rows), in parallel on the current rayon pool, `chunk` poses per task;
/// l5 held fixed (the four-input measures).
pub fn sweep<S: PoseSource>(
    geo: &Geometry,
    src: &S,
    constraint: Constraint,
    first: usize,
    n: usize,
    out: MeasureBuffers<'_>,
    chunk: usize,
) -> Result<()> {
    sweep_inputs(geo, src, constraint, Inputs::FixedL5, first, n, out, chunk)
}

/// [`sweep`] with the measures of `inputs` (`WithL5`: l5's rate as a fifth
/// input; the geometry must have an l5).
#[allow(clippy::too_many_arguments)]
pub fn sweep_inputs<S: PoseSource>(
    geo: &Geometry,
    src: &S,
    constraint: Constraint,
    inputs: Inputs,
    first: usize,
    n: usize,
    out: MeasureBuffers<'_>,
    chunk: usize,
) -> Result<()> {
    let inputs = inputs.check(geo)?;
    if first.checked_add(n).is_none_or(|end| end > src.len()) {
        return Err(Error::Invalid {
            argument: "first",
            message: format!("poses {first}..{first}+{n} are outside 0..{}", src.len()),
        });
    }
    out.check(n)?;
    let rows = Chunked { rows: n, out };
    let frame = general::frame(geo, inputs)?;
    let line = general::line(constraint);
    let (frame, line) = (&frame, &line);
    // One kernel per instruction set and input count, whatever the source:
    // the source is called once per block of lanes, through a vtable.
    let src: &dyn PoseSource = src;
    for_each_chunk(rows, chunk, &|start, mut c: Chunked<'_>| {
        let (first, n, out) = (first + start, c.rows, &mut c.out);
        match inputs {
            Inputs::FixedL5 => dispatch(Chunk::<4> {
                geo,
                frame,
                line,
                src,
                first,
                n,
                out,
            }),
            Inputs::WithL5 => dispatch(Chunk::<5> {
                geo,
                frame,
                line,
                src,
                first,
                n,
                out,
            }),
        }
    })
}

/// One chunk of a sweep: poses `first .. first + n` of `src` into `out`,
/// with `C` inputs.
struct Chunk<'a, 'b, const C: usize> {
    geo: &'a Geometry,
    frame: &'a Frame<ACTUATORS>,
    line: &'a CasingLine,
    src: &'a dyn PoseSource,
    first: usize,
    n: usize,
    out: &'a mut MeasureBuffers<'b>,
}

impl<const C: usize> Kernel for Chunk<'_, '_, C> {
    type Output = Result<()>;
    #[inline(always)]
    fn run<P: Pack>(self) -> Result<()> {
        chunk_packed::<P, C>(
            self.geo, self.frame, self.line, self.src, self.first, self.n, self.out,
        )
    }
}

/// A block of at most `P`'s lane count of poses of a source, read into
/// lanes: the last lanes are padded with copies of the block's last pose.
pub struct Block<P> {
    /// The poses' trigonometry.
    pub trig: Trig<P>,
    /// Their l5.
    pub l5: P,
    /// Poses in the block (the lanes that count).
    pub m: usize,
}

/// Reads poses `first .. first + min(width, n)` of `src` into lanes.
#[inline(always)]
pub fn read_block<P: Pack>(
    geo: &Geometry,
    src: &dyn PoseSource,
    first: usize,
    n: usize,
) -> Result<Block<P>> {
    let width = P::splat(0.0).store().as_ref().len();
    let level = Pose::new(0.0, 0.0, 0.0, 0.0).trig();
    let mut trig = [level; MAX_LANES];
    let mut l5 = [geo.default_l5(); MAX_LANES];
    let m = width.min(n);
    src.fill(first, &mut trig[..m], &mut l5[..m])?;
    let (last, last_l5) = (trig[m - 1], l5[m - 1]);
    for (t, x) in trig[m..width].iter_mut().zip(l5[m..width].iter_mut()) {
        *t = last;
        *x = last_l5;
    }
    let lanes = |f: fn(&Trig<f64>) -> f64| {
        let mut a = P::splat(0.0).store();
        for (x, t) in a.as_mut().iter_mut().zip(&trig) {
            *x = f(t);
        }
        P::load(&a)
    };
    let mut l = P::splat(0.0).store();
    l.as_mut().copy_from_slice(&l5[..width]);
    Ok(Block {
        trig: Trig {
            z: lanes(|t| t.z),
            sr: lanes(|t| t.sr),
            cr: lanes(|t| t.cr),
            sp: lanes(|t| t.sp),
            cp: lanes(|t| t.cp),
            sy: lanes(|t| t.sy),
            cy: lanes(|t| t.cy),
        },
        l5: P::load(&l),
        m,
    })
}

/// One chunk, `P`'s lane count of poses at a time; the last block is padded
/// with copies of its last pose, whose results are dropped.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chunk_packed<P: Pack, const C: usize>(
    geo: &Geometry,
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    src: &dyn PoseSource,
    first: usize,
    n: usize,
    out: &mut MeasureBuffers<'_>,
) -> Result<()> {
    let mut done = 0;
    let mut ranges = out
        .ranges
        .map(|sink| RangeLanes::<P>::new(sink.reachable_only));
    while done < n {
        let Block { trig: t, l5, m } = read_block::<P>(geo, src, first + done, n - done)?;
        let r = general::pose_measures::<P, C>(frame, line, &t, l5);
        if let Some(acc) = ranges.as_mut() {
            acc.add(&r);
        }
        if r.zero_length.any() {
            let lengths = stored(&r.lengths);
            for lane in 0..m {
                if P::mask_lane(r.zero_length, lane) {
                    let (actuator, length) = (0..ACTUATORS)
                        .map(|i| (i, lengths[i].as_ref()[lane]))
                        .fold((0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
                    return Err(Error::ZeroLength {
                        argument: src.argument(),
                        index: first + done + lane,
                        actuator,
                        length,
                    });
                }
            }
        }
        out.store(done, m, &r);
        done += m;
    }
    if let (Some(acc), Some(sink)) = (ranges, out.ranges) {
        sink.merge(acc.finish());
    }
    Ok(())
}

/// Running min and max, lane by lane, of `[trans.volume, trans.isotropy,
/// rot.volume, rot.isotropy]` over the finite values of the poses that
/// count (with `reachable_only`, the reachable ones).
struct RangeLanes<P: Pack> {
    reachable_only: bool,
    lo: [P; 4],
    hi: [P; 4],
}

impl<P: Pack> RangeLanes<P> {
    #[inline(always)]
    fn new(reachable_only: bool) -> Self {
        Self {
            reachable_only,
            lo: [P::splat(f64::INFINITY); 4],
            hi: [P::splat(f64::NEG_INFINITY); 4],
        }
    }

    /// Adds a block. Its padding lanes (after the first `m`) are copies of
    /// its last pose, so counting them leaves every min and max as it is.
    #[inline(always)]
    fn add(&mut self, r: &PoseMeasures<P>) {
        let counted = if self.reachable_only {
            r.reachable
        } else {
            <P::Mask as Mask>::splat(true)
        };
        let values = [
            r.trans.volume,
            r.trans.isotropy,
            r.rot.volume,
            r.rot.isotropy,
        ];
        for ((lo, hi), x) in self.lo.iter_mut().zip(self.hi.iter_mut()).zip(values) {
            let ok = counted & x.is_finite();
            *lo = P::select(ok, lo.min(x), *lo);
            *hi = P::select(ok, hi.max(x), *hi);
        }
    }

    /// The ranges, `[(volume, isotropy)]` of trans and rot.
    #[inline(always)]
    fn finish(self) -> [(Range, Range); 2] {
        let fold = |v: P, init: f64, f: fn(f64, f64) -> f64| {
            v.store().as_ref().iter().copied().fold(init, f)
        };
        let range = |lo: P, hi: P| -> Range {
            let (lo, hi) = (
                fold(lo, f64::INFINITY, f64::min),
                fold(hi, f64::NEG_INFINITY, f64::max),
            );
            (lo <= hi).then_some((lo, hi))
        };
        let [l0, l1, l2, l3] = self.lo;
        let [h0, h1, h2, h3] = self.hi;
        [
            (range(l0, h0), range(l1, h1)),
            (range(l2, h2), range(l3, h3)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::batch::alloc_count;
    use crate::core::numerics::dispatch::{run_on, Isa};
    use crate::core::numerics::real::Lanes;
    use crate::core::oscillator::measures::manipulability;
    use crate::core::oscillator::own_kernel::manipulability_own;
    use crate::core::oscillator::pose::test_poses as poses;

    #[test]
    fn lanes_match_one_pose_at_a_time_bitwise() {
        let geo = Geometry::default_oscillator();
        let p = poses(37);
        let n = p.len();
        let mut lengths = vec![0.0; 4 * n];
        let mut sv = vec![0.0; 3 * n];
        let mut vol = vec![0.0; n];
        let mut iso = vec![0.0; n];
        let mut reach = vec![false; n];
        let out = MeasureBuffers {
            lengths: Some(&mut lengths),
            reachable: Some(&mut reach),
            trans: PartBuffers {
                singular_values: Some(&mut sv),
                volume: Some(&mut vol),
                ..Default::default()
            },
            rot: PartBuffers {
                isotropy: Some(&mut iso),
                ..Default::default()
            },
            ..Default::default()
        };
        sweep(&geo, &PoseList(&p), Constraint::Exact, 0, n, out, 5).unwrap();
        for (i, q) in p.iter().enumerate() {
            let m = manipulability(&geo, &Pose::from_array(*q), Constraint::Exact).unwrap();
            assert_eq!(vol[i].to_bits(), m.trans.volume.to_bits(), "pose {i}");
            assert_eq!(iso[i].to_bits(), m.rot.isotropy.to_bits(), "pose {i}");
            assert_eq!(
                sv[3 * i + 2].to_bits(),
                m.trans.singular_values[2].to_bits()
            );
            assert_eq!(lengths[4 * i + 1].to_bits(), m.lengths[1].to_bits());
            assert_eq!(reach[i], m.reachable);
        }
    }

    /// Every instruction-set path gives the bits of the one-pose kernel,
    /// including a tail block shorter than the lane count.
    #[test]
    fn every_simd_path_matches_the_scalar_kernel() {
        let geo = Geometry::default_oscillator();
        let p = poses(29);
        let n = p.len();
        let run = |path: &dyn Fn(&mut MeasureBuffers<'_>) -> Result<()>| {
            let mut vol = vec![0.0; n];
            let mut sv = vec![0.0; 3 * n];
            let mut out = MeasureBuffers {
                trans: PartBuffers {
                    volume: Some(&mut vol),
                    ..Default::default()
                },
                rot: PartBuffers {
                    singular_values: Some(&mut sv),
                    ..Default::default()
                },
                ..Default::default()
            };
            path(&mut out).unwrap();
            (vol, sv)
        };
        let src = PoseList(&p);
        let c = Constraint::Paper;
        let frame = general::frame(&geo, Inputs::FixedL5).unwrap();
        let line = general::line(c);
        let mut results = vec![run(&|o| {
            chunk_packed::<f64x1, 4>(&geo, &frame, &line, &src, 0, n, o)
        })];
        for isa in Isa::ALL {
            let on = |o: &mut MeasureBuffers<'_>| {
                let chunk = Chunk::<4> {
                    geo: &geo,
                    frame: &frame,
                    line: &line,
                    src: &src,
                    first: 0,
                    n,
                    out: o,
                };
                run_on(isa, chunk).unwrap_or(Ok(()))
            };
            if isa.supported() {
                results.push(run(&on));
            }
        }
        for (i, q) in p.iter().enumerate() {
            // The oscillator's own kernel, which the general one replaced.
            let pose = Pose::from_array(*q);
            let m = manipulability_own(&geo, &pose, geo.default_l5(), c, Inputs::FixedL5).unwrap();
            for (vol, sv) in &results {
                assert_eq!(vol[i].to_bits(), m.trans.volume.to_bits(), "pose {i}");
                assert_eq!(sv[3 * i].to_bits(), m.rot.singular_values[0].to_bits());
            }
        }
    }

    /// The general kernel gives the oscillator's own kernel's every field
    /// (up to the sign of a zero) on every instruction-set path, in both
    /// constraint models, with and without l5's rate as an input, at an l5
    /// per pose (some outside its stroke), a tail block included.
    #[test]
    fn the_general_kernel_is_the_own_kernel_on_every_path() {
        let geo = Geometry::default_oscillator();
        let p = poses(37);
        let n = p.len();
        let l5: Vec<f64> = (0..n).map(|i| 0.12 + 0.36 * i as f64 / n as f64).collect();
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        for c in [Constraint::Exact, Constraint::Paper] {
            for inputs in [Inputs::FixedL5, Inputs::WithL5] {
                let frame = general::frame(&geo, inputs).unwrap();
                let line = general::line(c);
                let list = PoseList(&p);
                let src = WithL5 {
                    src: &list,
                    l5: &l5,
                    strict: true,
                };
                for isa in Isa::ALL.into_iter().filter(|isa| isa.supported()) {
                    let (mut lengths, mut reach, mut sing) =
                        (vec![0.0; 4 * n], vec![false; n], vec![false; n]);
                    let mut parts = [
                        [vec![0.0; 3 * n], vec![0.0; n], vec![0.0; n]],
                        [vec![0.0; 3 * n], vec![0.0; n], vec![0.0; n]],
                    ];
                    let [[t_sv, t_v, t_i], [r_sv, r_v, r_i]] = &mut parts;
                    let mut out = MeasureBuffers {
                        lengths: Some(&mut lengths),
                        reachable: Some(&mut reach),
                        singular: Some(&mut sing),
                        trans: PartBuffers {
                            singular_values: Some(t_sv),
                            volume: Some(t_v),
                            isotropy: Some(t_i),
                        },
                        rot: PartBuffers {
                            singular_values: Some(r_sv),
                            volume: Some(r_v),
                            isotropy: Some(r_i),
                        },
                        ranges: None,
                    };
                    let r = match inputs {
                        Inputs::FixedL5 => run_on(
                            isa,
                            Chunk::<4> {
                                geo: &geo,
                                frame: &frame,
                                line: &line,
                                src: &src,
                                first: 0,
                                n,
                                out: &mut out,
                            },
                        )
                        .ok(),
                        Inputs::WithL5 => run_on(
                            isa,
                            Chunk::<5> {
                                geo: &geo,
                                frame: &frame,
                                line: &line,
                                src: &src,
                                first: 0,
                                n,
                                out: &mut out,
                            },
                        )
                        .ok(),
                    };
                    assert!(matches!(r, Some(Ok(()))), "{isa:?}");
                    for (i, q) in p.iter().enumerate() {
                        let pose = Pose::from_array(*q);
                        let m = manipulability_own(&geo, &pose, l5[i], c, inputs).unwrap();
                        let what = format!("{isa:?} {c:?} {inputs:?} pose {i}");
                        for k in 0..4 {
                            assert!(same(lengths[4 * i + k], m.lengths[k]), "{what}");
                        }
                        assert_eq!(reach[i], m.reachable, "{what}");
                        assert_eq!(sing[i], m.singular, "{what}");
                        for ([sv, v, iso], want) in parts.iter().zip([&m.trans, &m.rot]) {
                            for k in 0..3 {
                                assert!(same(sv[3 * i + k], want.singular_values[k]), "{what}");
                            }
                            assert!(same(v[i], want.volume), "{what}");
                            assert!(same(iso[i], want.isotropy), "{what}");
                        }
                    }
                    let reached = reach.iter().filter(|&&r| r).count();
                    assert!(reached > 0 && reached < n, "{reached} of {n} reachable");
                }
            }
        }
    }

    #[allow(non_camel_case_types)]
    type f64x1 = Lanes<1>;

    /// The kernel allocates nothing per pose: a chunk of 4096 poses makes no
    /// allocation at all once its output buffers exist.
    #[test]
    fn chunks_do_not_allocate() {
        let geo = Geometry::default_oscillator();
        let p = poses(4096);
        let n = p.len();
        let mut lengths = vec![0.0; 4 * n];
        let mut sv = vec![0.0; 3 * n];
        let mut vol = vec![0.0; n];
        let mut flags = vec![false; n];
        let mut out = MeasureBuffers {
            lengths: Some(&mut lengths),
            singular: Some(&mut flags),
            trans: PartBuffers {
                singular_values: Some(&mut sv),
                volume: Some(&mut vol),
                ..Default::default()
            },
            ..Default::default()
        };
        let src = PoseList(&p);
        let frame = general::frame(&geo, Inputs::FixedL5).unwrap();
        let line = general::line(Constraint::Exact);
        let before = alloc_count::allocations();
        dispatch(Chunk::<4> {
            geo: &geo,
            frame: &frame,
            line: &line,
            src: &src,
            first: 0,
            n,
            out: &mut out,
        })
        .unwrap();
        assert_eq!(alloc_count::allocations(), before);
        let _probe = std::hint::black_box(vec![0u8; 16]);
        assert_eq!(alloc_count::allocations(), before + 1, "the counter counts");
        assert!(vol.iter().all(|v| v.is_finite() && *v > 0.0));
    }

    #[test]
    fn errors_name_the_first_bad_pose() {
        let geo = Geometry::default_oscillator();
        let mut p = poses(100);
        p[61][2] = 2.0; // tilted
        p[80][0] = f64::NAN;
        let mut vol = vec![0.0; 100];
        let out = MeasureBuffers {
            trans: PartBuffers {
                volume: Some(&mut vol),
                ..Default::default()
            },
            ..Default::default()
        };
        let e = sweep(&geo, &PoseList(&p), Constraint::Exact, 0, 100, out, 8).unwrap_err();
        assert!(matches!(e, Error::Tilted { index: 61, .. }), "{e:?}");
    }
}
