//! The manipulability grid: every pose of the Cartesian product
//! `z × roll × pitch × yaw` (`× l5` with an l5 axis), in C order (the last
//! axis fastest), evaluated in parallel slabs into freshly allocated
//! buffers ([`evaluate_grid`]) or the caller's ([`evaluate_grid_into`]),
//! then normalised (Π, Ω, M), the normalisation's min and max gathered by
//! the sweep itself. Optionally every pose is evaluated at its best l5
//! (docs/model.md).

use std::ops::ControlFlow;

use super::batched::no_l5;
use super::fields::{Fields, Grid, NormalizeOver, PartFields, PartGrid};
use super::geometry::{check_length, Geometry, ACTUATORS};
use super::grid_out::{temporary_bytes_per_pose, GridOut, PartOut};
use super::jacobian::Constraint;
use super::measures::Inputs;
use super::normalize::{finish_part, NormOut, PartRanges, RangeSink};
use super::pose::Trig;
use super::redundancy::{best_l5_batch, BestBuffers, Objective, DEFAULT_SAMPLES};
use super::sweep::{sweep_inputs, MeasureBuffers, PartBuffers, PoseSource, WithL5};
use crate::core::batch::buffers::zeroed_if;
use crate::core::batch::pool::with_threads;
use crate::core::batch::range::Range;
use crate::core::error::{Error, Result};

/// Poses per slab: between slabs the caller's callback reports progress and
/// may cancel (Ctrl-C). About 0.1 s of work on two cores.
pub const SLAB: usize = 1 << 20;

/// The l5 of a grid's poses.
#[derive(Debug, Clone, PartialEq)]
pub enum GridL5 {
    /// Mid-stroke (or a geometry without an l5).
    Mid,
    /// Every pose at this l5 (m): still a 4-D grid.
    Fixed(f64),
    /// A fifth axis (m), last in C order.
    Axis(Vec<f64>),
}

/// Validated grid axes with their sines and cosines precomputed.
#[derive(Debug, Clone)]
pub struct GridAxes {
    z: Vec<f64>,
    roll: Vec<(f64, f64)>,
    pitch: Vec<(f64, f64)>,
    yaw: Vec<(f64, f64)>,
    l5: GridL5,
    len: usize,
}

fn overflow() -> Error {
    Error::Invalid {
        argument: "grid",
        message: "the number of grid points overflows".into(),
    }
}

/// Checks a length-valued axis (z, l5): finite, within
/// [`MAX_LENGTH`](super::geometry::MAX_LENGTH).
fn check_length_axis(argument: &'static str, values: &[f64]) -> Result<()> {
    for (index, &v) in values.iter().enumerate() {
        check_length(argument, index, v)?;
    }
    Ok(())
}

fn check_axis(argument: &'static str, values: &[f64], tilt: bool) -> Result<Vec<(f64, f64)>> {
    values
        .iter()
        .enumerate()
        .map(|(index, &v)| {
            if !v.is_finite() {
                return Err(Error::NonFinite {
                    argument,
                    index,
                    value: v,
                });
            }
            let (s, c) = v.sin_cos();
            if tilt && c <= 0.0 {
                return Err(Error::Tilted {
                    argument,
                    index,
                    n_z: c,
                });
            }
            Ok((s, c))
        })
        .collect()
}

impl GridAxes {
    /// Checks the axes: finite values, and roll and pitch within ±90° (so
    /// that `n_z = cos(roll)·cos(pitch) > 0` at every grid point).
    pub fn new(z: &[f64], roll: &[f64], pitch: &[f64], yaw: &[f64]) -> Result<Self> {
        check_length_axis("z", z)?;
        let len = [z.len(), roll.len(), pitch.len(), yaw.len()]
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n))
            .ok_or_else(overflow)?;
        Ok(Self {
            z: z.to_vec(),
            roll: check_axis("roll", roll, true)?,
            pitch: check_axis("pitch", pitch, true)?,
            yaw: check_axis("yaw", yaw, false)?,
            l5: GridL5::Mid,
            len,
        })
    }

    /// The same axes with every pose at `l5` (finite).
    pub fn at_l5(self, l5: GridL5) -> Result<Self> {
        let len = match &l5 {
            GridL5::Mid => self.len,
            GridL5::Fixed(v) => {
                check_length_axis("l5", &[*v])?;
                self.len
            }
            GridL5::Axis(v) => {
                check_length_axis("l5", v)?;
                self.len.checked_mul(v.len()).ok_or_else(overflow)?
            }
        };
        Ok(Self { l5, len, ..self })
    }

    /// The l5 of the grid's poses.
    pub fn l5(&self) -> &GridL5 {
        &self.l5
    }

    /// `(len(z), len(roll), len(pitch), len(yaw))`, and `len(l5)` with an
    /// l5 axis.
    pub fn shape(&self) -> Vec<usize> {
        let mut shape = vec![
            self.z.len(),
            self.roll.len(),
            self.pitch.len(),
            self.yaw.len(),
        ];
        if let GridL5::Axis(v) = &self.l5 {
            shape.push(v.len());
        }
        shape
    }
}

impl PoseSource for GridAxes {
    fn argument(&self) -> &'static str {
        "grid"
    }
    fn len(&self) -> usize {
        self.len
    }
    fn fill(&self, first: usize, out: &mut [Trig<f64>], l5: &mut [f64]) -> Result<()> {
        let (nr, np, ny) = (self.roll.len(), self.pitch.len(), self.yaw.len());
        let axis: &[f64] = match &self.l5 {
            GridL5::Axis(v) => v,
            _ => &[],
        };
        let nl = axis.len().max(1);
        let pose = first / nl;
        let mut il = first % nl;
        let (mut iz, mut ir, mut ip, mut iy) = (
            pose / (ny * np * nr),
            pose / (ny * np) % nr,
            pose / ny % np,
            pose % ny,
        );
        for (t, x) in out.iter_mut().zip(l5.iter_mut()) {
            let ((sr, cr), (sp, cp), (sy, cy)) = (self.roll[ir], self.pitch[ip], self.yaw[iy]);
            *t = Trig {
                z: self.z[iz],
                sr,
                cr,
                sp,
                cp,
                sy,
                cy,
            };
            match &self.l5 {
                GridL5::Mid => {}
                GridL5::Fixed(v) => *x = *v,
                GridL5::Axis(_) => *x = axis[il],
            }
            il += 1;
            if il < nl {
                continue;
            }
            il = 0;
            iy += 1;
            if iy == ny {
                iy = 0;
                ip += 1;
                if ip == np {
                    ip = 0;
                    ir += 1;
                    if ir == nr {
                        ir = 0;
                        iz += 1;
                    }
                }
            }
        }
        Ok(())
    }
}

/// Options of [`evaluate_grid`].
#[derive(Debug, Clone, Copy)]
pub struct GridOptions {
    pub constraint: Constraint,
    pub normalize_over: NormalizeOver,
    pub fields: Fields,
    /// Poses per parallel task.
    pub chunk: usize,
    /// Refuse grids needing more bytes than this (before allocating).
    pub max_bytes: Option<u128>,
    /// Worker threads (`None`: rayon's global pool).
    pub threads: Option<usize>,
    /// The measures' inputs: l5 held fixed, or l5's rate as a fifth input.
    pub inputs: Inputs,
    /// Evaluate every pose at its best l5 for this objective (the grid's
    /// own l5 must then be [`GridL5::Mid`]).
    pub best_l5: Option<Objective>,
    /// Samples of l5's stroke for [`Self::best_l5`].
    pub samples: usize,
    /// Fixed normalisation ranges of `[trans, rot]` in place of the grid's own.
    pub ranges: Option<[PartRanges; 2]>,
}

impl GridOptions {
    /// The defaults of everything but the fields: exact constraint,
    /// normalised over reachable poses, the default chunk, no memory limit,
    /// the global pool, l5 fixed at mid-stroke.
    pub fn new(fields: Fields) -> Self {
        Self {
            constraint: Constraint::Exact,
            normalize_over: NormalizeOver::Reachable,
            fields,
            chunk: crate::core::batch::rows::DEFAULT_CHUNK,
            max_bytes: None,
            threads: None,
            inputs: Inputs::FixedL5,
            best_l5: None,
            samples: DEFAULT_SAMPLES,
            ranges: None,
        }
    }

    /// Bytes per pose while computing (temporaries included): the fields',
    /// and each pose's best l5 when asked for.
    pub fn bytes_per_pose(&self) -> usize {
        self.fields.bytes_per_pose(self.normalize_over) + if self.best_l5.is_some() { 8 } else { 0 }
    }
}

/// Rows `range` of an optional buffer.
fn rows_of<'s, T>(
    v: &'s mut Option<&mut [T]>,
    range: std::ops::Range<usize>,
) -> Option<&'s mut [T]> {
    v.as_deref_mut().map(|b| &mut b[range])
}

/// Checks what a grid is asked for against its geometry and axes; returns
/// the measures' inputs.
fn check_request(geo: &Geometry, axes: &GridAxes, opts: &GridOptions) -> Result<Inputs> {
    if geo.l5().is_none() && *axes.l5() != GridL5::Mid {
        return Err(no_l5());
    }
    let inputs = opts.inputs.check(geo)?;
    if opts.best_l5.is_some() && *axes.l5() != GridL5::Mid {
        return Err(Error::Invalid {
            argument: "l5",
            message: "'best' evaluates each pose at its own l5: give no other l5".into(),
        });
    }
    Ok(inputs)
}

/// [`Error::TooLarge`] when `bytes_per_pose` for every pose exceeds the
/// options' limit.
fn check_bytes(opts: &GridOptions, poses: usize, bytes_per_pose: usize) -> Result<()> {
    let bytes_per_pose = bytes_per_pose as u128;
    let needed = bytes_per_pose * poses as u128;
    match opts.max_bytes {
        Some(limit) if needed > limit => Err(Error::TooLarge {
            poses: poses as u128,
            bytes_per_pose,
            needed,
            limit,
        }),
        _ => Ok(()),
    }
}

/// A part's buffers as `(singular_values, volume, isotropy)` for the sweep
/// and the normalised fields' for [`finish_part`].
type SplitPart<'a> = (
    Option<&'a mut [f64]>,
    Option<&'a mut [f64]>,
    Option<&'a mut [f64]>,
    NormOut<'a>,
);

fn split_part(p: PartOut<'_>) -> SplitPart<'_> {
    let norm = NormOut {
        volume_norm: p.volume_norm,
        isotropy_norm: p.isotropy_norm,
        index: p.index,
    };
    (p.singular_values, p.volume, p.isotropy, norm)
}

/// What [`evaluate_grid_into`] returns besides the fields it wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct GridRest {
    /// `(volume_range, isotropy_range)` of trans and of rot.
    pub ranges: [(Range, Range); 2],
    /// Each pose's best l5 (m), with [`GridOptions::best_l5`].
    pub best_l5: Option<Vec<f64>>,
}

/// Evaluates the grid into freshly allocated buffers (zeroed by the pool's
/// workers, so that the first-touch page faults are taken in parallel).
/// See [`evaluate_grid_into`].
pub fn evaluate_grid(
    geo: &Geometry,
    axes: &GridAxes,
    opts: &GridOptions,
    on_slab: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<Grid> {
    let n = axes.len();
    let f = opts.fields;
    check_request(geo, axes, opts)?;
    check_bytes(opts, n, opts.bytes_per_pose())?;
    type Part = [Option<Vec<f64>>; 6];
    let (mut lengths, mut reachable, mut singular, mut parts) =
        with_threads(opts.threads, || -> Result<_> {
            let part = |p: PartFields| -> Result<Part> {
                Ok([
                    zeroed_if(p.singular_values, "the grid's singular values", 3 * n)?,
                    zeroed_if(p.volume, "the grid's volumes", n)?,
                    zeroed_if(p.isotropy, "the grid's isotropies", n)?,
                    zeroed_if(p.volume_norm, "the grid's volume_norm", n)?,
                    zeroed_if(p.isotropy_norm, "the grid's isotropy_norm", n)?,
                    zeroed_if(p.index, "the grid's index", n)?,
                ])
            };
            Ok((
                zeroed_if(f.lengths, "the grid's lengths", ACTUATORS * n)?,
                zeroed_if(f.reachable, "the grid's reachable flags", n)?,
                zeroed_if(f.singular, "the grid's singular flags", n)?,
                [part(f.trans)?, part(f.rot)?],
            ))
        })??;
    fn part_out(p: &mut [Option<Vec<f64>>; 6]) -> PartOut<'_> {
        let [sv, v, i, vn, isn, x] = p.each_mut().map(Option::as_deref_mut);
        PartOut {
            singular_values: sv,
            volume: v,
            isotropy: i,
            volume_norm: vn,
            isotropy_norm: isn,
            index: x,
        }
    }
    let [pt, pr] = &mut parts;
    let out = GridOut {
        lengths: lengths.as_deref_mut(),
        reachable: reachable.as_deref_mut(),
        singular: singular.as_deref_mut(),
        trans: part_out(pt),
        rot: part_out(pr),
    };
    let rest = evaluate_grid_into(geo, axes, opts, out, on_slab)?;
    let part_grid = |p: Part, (volume_range, isotropy_range): (Range, Range)| {
        let [singular_values, volume, isotropy, volume_norm, isotropy_norm, index] = p;
        PartGrid {
            singular_values,
            volume,
            isotropy,
            volume_norm,
            isotropy_norm,
            index,
            volume_range,
            isotropy_range,
        }
    };
    let [pt, pr] = parts;
    Ok(Grid {
        shape: axes.shape(),
        lengths,
        reachable,
        singular,
        trans: part_grid(pt, rest.ranges[0]),
        rot: part_grid(pr, rest.ranges[1]),
        best_l5: rest.best_l5,
    })
}

/// Evaluates the grid into `out`, one buffer of `axes.len()` rows per field
/// of `opts.fields` (and none for the others); every value of every buffer
/// is written, so their previous contents do not matter. Only what the
/// normalisation needs but `out` does not hold is allocated
/// ([`temporary_bytes_per_pose`], checked against `opts.max_bytes`).
/// `on_slab(done, total)` is called on the calling thread after each slab of
/// at most [`SLAB`] poses (so a binding can check for Ctrl-C there);
/// returning `Break` cancels with [`Error::Cancelled`], leaving `out` partly
/// written. Each slab runs on a pool of `opts.threads` workers.
pub fn evaluate_grid_into(
    geo: &Geometry,
    axes: &GridAxes,
    opts: &GridOptions,
    out: GridOut<'_>,
    on_slab: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<GridRest> {
    let n = axes.len();
    let f = opts.fields;
    let inputs = check_request(geo, axes, opts)?;
    out.check(f, n)?;
    let over = opts.normalize_over;
    check_bytes(
        opts,
        n,
        temporary_bytes_per_pose(f, over, opts.best_l5.is_some()),
    )?;
    let GridOut {
        mut lengths,
        reachable,
        mut singular,
        trans,
        rot,
    } = out;
    // The temporaries: flags, volumes and isotropies the normalisation needs
    // that the caller did not ask for, and the best l5.
    let reach_needed = f.needs_reachable(over);
    let temp = |p: PartFields, o: &PartOut<'_>| -> Result<_> {
        Ok((
            zeroed_if(
                p.needs_volume() && o.volume.is_none(),
                "the grid's volumes",
                n,
            )?,
            zeroed_if(
                p.needs_isotropy() && o.isotropy.is_none(),
                "the grid's isotropies",
                n,
            )?,
        ))
    };
    let (mut reach_tmp, mut tmp, mut best) = with_threads(opts.threads, || -> Result<_> {
        Ok((
            zeroed_if(
                reach_needed && reachable.is_none(),
                "the grid's reachable flags",
                n,
            )?,
            [temp(f.trans, &trans)?, temp(f.rot, &rot)?],
            zeroed_if(opts.best_l5.is_some(), "the grid's best l5", n)?,
        ))
    })??;
    let mut reachable = reachable.or(reach_tmp.as_deref_mut());
    let [(tv, ti), (rv, ri)] = &mut tmp;
    let (mut t_sv, t_v, t_i, tn) = split_part(trans);
    let (mut t_v, mut t_i) = (t_v.or(tv.as_deref_mut()), t_i.or(ti.as_deref_mut()));
    let (mut r_sv, r_v, r_i, rn) = split_part(rot);
    let (mut r_v, mut r_i) = (r_v.or(rv.as_deref_mut()), r_i.or(ri.as_deref_mut()));
    // The normalisation ranges, gathered by the sweep as it goes, unless
    // fixed ranges replace them or the best l5 changes the reachable flags
    // after the sweep (then they are found from the buffers at the end).
    let gather = opts.ranges.is_none() && opts.best_l5.is_none();
    let sink = gather.then(|| RangeSink::new(over == NormalizeOver::Reachable));
    let chunk = opts.chunk.max(1);
    let slab = SLAB.div_ceil(chunk) * chunk;
    let mut first = 0;
    while first < n {
        let m = slab.min(n - first);
        let r = first..first + m;
        let r3 = 3 * first..3 * (first + m);
        let out = MeasureBuffers {
            lengths: rows_of(&mut lengths, ACTUATORS * first..ACTUATORS * (first + m)),
            reachable: rows_of(&mut reachable, r.clone()),
            singular: rows_of(&mut singular, r.clone()),
            trans: PartBuffers {
                singular_values: rows_of(&mut t_sv, r3.clone()),
                volume: rows_of(&mut t_v, r.clone()),
                isotropy: rows_of(&mut t_i, r.clone()),
            },
            rot: PartBuffers {
                singular_values: rows_of(&mut r_sv, r3),
                volume: rows_of(&mut r_v, r.clone()),
                isotropy: rows_of(&mut r_i, r),
            },
            ranges: sink.as_ref(),
        };
        with_threads(opts.threads, || -> Result<()> {
            let (c, i) = (opts.constraint, inputs);
            match (opts.best_l5, best.as_deref_mut()) {
                (Some(objective), Some(b)) => {
                    let out_best = BestBuffers {
                        l5: Some(&mut b[first..first + m]),
                        ..Default::default()
                    };
                    best_l5_batch(
                        geo,
                        axes,
                        objective,
                        c,
                        opts.samples,
                        first,
                        m,
                        out_best,
                        chunk,
                    )?;
                    let src = WithL5 {
                        src: axes,
                        l5: b,
                        strict: false,
                    };
                    sweep_inputs(geo, &src, c, i, first, m, out, chunk)
                }
                _ => sweep_inputs(geo, axes, c, i, first, m, out, chunk),
            }
        })??;
        // Where no l5 reaches a pose, its measures are those at mid-stroke,
        // and it is not reachable.
        if let (Some(b), Some(r)) = (&best, reachable.as_deref_mut()) {
            for (x, &l5) in r[first..first + m].iter_mut().zip(&b[first..first + m]) {
                *x = *x && l5.is_finite();
            }
        }
        first += m;
        if on_slab(first, n).is_break() {
            return Err(Error::Cancelled);
        }
    }
    let include = match over {
        NormalizeOver::Reachable => reachable.as_deref(),
        NormalizeOver::All => None,
    };
    let [fixed_t, fixed_r] = opts.ranges.map_or([None, None], |r| r.map(Some));
    let [gathered_t, gathered_r] = sink.map_or([None, None], |s| s.into_ranges().map(Some));
    let ranges = with_threads(opts.threads, || {
        Ok::<_, Error>([
            finish_part(
                t_v.as_deref(),
                t_i.as_deref(),
                tn,
                include,
                fixed_t,
                gathered_t,
            )?,
            finish_part(
                r_v.as_deref(),
                r_i.as_deref(),
                rn,
                include,
                fixed_r,
                gathered_r,
            )?,
        ])
    })??;
    Ok(GridRest {
        ranges,
        best_l5: best,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_source_walks_in_c_order() {
        let axes = GridAxes::new(&[0.7, 0.8], &[0.0, 0.1, 0.2], &[0.0], &[-0.1, 0.1]).unwrap();
        assert_eq!(axes.len(), 12);
        let mut t = vec![Pose::new(0.0, 0.0, 0.0, 0.0).trig(); 5];
        axes.fill(5, &mut t, &mut [0.0; 5]).unwrap();
        // flat 5 = (iz 0, ir 2, ip 0, iy 1); 6 = (1, 0, 0, 0)
        assert_eq!(t[0].sr, 0.2f64.sin());
        assert_eq!(t[0].sy, 0.1f64.sin());
        assert_eq!(t[1].z, 0.8);
        assert_eq!(t[1].sr, 0.0);
        assert_eq!(t[1].sy, (-0.1f64).sin());
        // With an l5 axis, l5 is the fastest.
        let five = axes.at_l5(GridL5::Axis(vec![0.2, 0.3, 0.4])).unwrap();
        assert_eq!(five.len(), 36);
        assert_eq!(five.shape(), vec![2, 3, 1, 2, 3]);
        let mut l5 = [0.0; 5];
        five.fill(16, &mut t, &mut l5).unwrap();
        // flat 16 = pose 5 (as above), l5 index 1; 18 = pose 6, l5 index 0
        assert_eq!(l5, [0.3, 0.4, 0.2, 0.3, 0.4]);
        assert_eq!(t[0].sr, 0.2f64.sin());
        assert_eq!(t[2].z, 0.8);
    }

    use crate::core::oscillator::pose::Pose;

    /// The ranges the sweep gathers are those of the buffers: exact min and
    /// max over the normalisation set's finite values, for any chunk,
    /// thread count or set of fields.
    #[test]
    fn gathered_ranges_are_the_buffers_ranges() {
        use crate::core::batch::range::finite_ranges;
        let deg = |a: f64| a.to_radians();
        let axes = GridAxes::new(
            &[0.45, 0.7, 1.1],
            &[deg(-10.0), deg(0.0), deg(12.0)],
            &[deg(-10.0), deg(5.0)],
            &(0..37)
                .map(|k| deg(-40.0 + 2.2 * k as f64))
                .collect::<Vec<_>>(),
        )
        .unwrap();
        let geo = Geometry::default_oscillator();
        let run = |fields: Fields, over: NormalizeOver, chunk: usize, threads: usize| {
            let mut opts = GridOptions::new(fields);
            opts.normalize_over = over;
            opts.chunk = chunk;
            opts.threads = Some(threads);
            evaluate_grid(&geo, &axes, &opts, &mut |_, _| ControlFlow::Continue(())).unwrap()
        };
        for over in [NormalizeOver::Reachable, NormalizeOver::All] {
            let g = run(Fields::ALL, over, 4096, 1);
            let reach = g.reachable.as_deref().unwrap();
            assert!(reach.iter().any(|&r| r) && !reach.iter().all(|&r| r));
            let include = (over == NormalizeOver::Reachable).then_some(reach);
            for p in [&g.trans, &g.rot] {
                let want = finite_ranges(
                    p.volume.as_deref().unwrap(),
                    p.isotropy.as_deref().unwrap(),
                    include,
                );
                assert_eq!((p.volume_range, p.isotropy_range), want);
            }
            for (fields, chunk, threads) in [
                (Fields::ALL, 5, 2),
                (
                    Fields::parse(&["trans.index", "rot.volume"]).unwrap(),
                    64,
                    2,
                ),
            ] {
                let h = run(fields, over, chunk, threads);
                assert_eq!(h.trans.volume_range, g.trans.volume_range);
                assert_eq!(h.trans.isotropy_range, g.trans.isotropy_range);
                assert_eq!(h.rot.volume_range, g.rot.volume_range);
                let rot_iso = fields.rot.needs_isotropy().then_some(g.rot.isotropy_range);
                assert_eq!(Some(h.rot.isotropy_range), rot_iso.or(Some(None)));
            }
        }
    }

    #[test]
    fn axes_are_validated() {
        assert!(matches!(
            GridAxes::new(&[0.8], &[0.0, 1.6], &[0.0], &[0.0]),
            Err(Error::Tilted {
                argument: "roll",
                index: 1,
                ..
            })
        ));
        assert!(matches!(
            GridAxes::new(&[0.8], &[0.0], &[0.0], &[f64::NAN]),
            Err(Error::NonFinite {
                argument: "yaw",
                ..
            })
        ));
    }
}
