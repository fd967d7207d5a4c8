//! The manipulability grid of SPEC Part 3: every pose of the Cartesian
//! product `z × roll × pitch × yaw`, in C order (yaw fastest), evaluated in
//! parallel slabs into freshly allocated buffers, then normalised (Π, Ω, M).

use std::ops::ControlFlow;

use rayon::prelude::*;

use super::error::{Error, Result};
use super::geometry::{Geometry, ACTUATORS};
use super::jacobian::Constraint;
use super::normalize::finish_part;
use super::parallel::with_threads;
use super::pose::Trig;
use super::sweep::{sweep, MeasureBuffers, PartBuffers, PoseSource};

/// Poses per slab: between slabs the caller's callback reports progress and
/// may cancel (Ctrl-C). About 0.1 s of work on two cores.
pub const SLAB: usize = 1 << 20;

/// Validated grid axes with their sines and cosines precomputed.
#[derive(Debug, Clone)]
pub struct GridAxes {
    z: Vec<f64>,
    roll: Vec<(f64, f64)>,
    pitch: Vec<(f64, f64)>,
    yaw: Vec<(f64, f64)>,
    len: usize,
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
        check_axis("z", z, false)?;
        let len = [z.len(), roll.len(), pitch.len(), yaw.len()]
            .iter()
            .try_fold(1usize, |acc, &n| acc.checked_mul(n))
            .ok_or_else(|| Error::Invalid {
                argument: "grid",
                message: "the number of grid points overflows".into(),
            })?;
        Ok(Self {
            z: z.to_vec(),
            roll: check_axis("roll", roll, true)?,
            pitch: check_axis("pitch", pitch, true)?,
            yaw: check_axis("yaw", yaw, false)?,
            len,
        })
    }

    /// `(len(z), len(roll), len(pitch), len(yaw))`.
    pub fn shape(&self) -> [usize; 4] {
        [
            self.z.len(),
            self.roll.len(),
            self.pitch.len(),
            self.yaw.len(),
        ]
    }
}

impl PoseSource for GridAxes {
    fn argument(&self) -> &'static str {
        "grid"
    }
    fn len(&self) -> usize {
        self.len
    }
    fn fill(&self, first: usize, out: &mut [Trig<f64>]) -> Result<()> {
        let [_, nr, np, ny] = self.shape();
        let (mut iz, mut ir, mut ip, mut iy) = (
            first / (ny * np * nr),
            first / (ny * np) % nr,
            first / ny % np,
            first % ny,
        );
        for t in out.iter_mut() {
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

/// Over which poses Π and Ω take their min and max (SPEC 1.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NormalizeOver {
    /// Non-singular poses inside every stroke limit.
    #[default]
    Reachable,
    /// Every non-singular pose.
    All,
}

impl NormalizeOver {
    /// Parses `"reachable"` or `"all"`.
    pub fn parse(name: &str) -> Result<Self> {
        match name {
            "reachable" => Ok(Self::Reachable),
            "all" => Ok(Self::All),
            other => Err(Error::Invalid {
                argument: "normalize_over",
                message: format!("unknown value {other:?}; expected \"reachable\" or \"all\""),
            }),
        }
    }
}

/// Which per-part fields to compute and return.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PartFields {
    pub singular_values: bool,
    pub volume: bool,
    pub isotropy: bool,
    /// Π.
    pub volume_norm: bool,
    /// Ω.
    pub isotropy_norm: bool,
    /// M = Π·Ω.
    pub index: bool,
}

impl PartFields {
    /// Every field.
    pub const ALL: Self = Self {
        singular_values: true,
        volume: true,
        isotropy: true,
        volume_norm: true,
        isotropy_norm: true,
        index: true,
    };

    pub(crate) fn needs_volume(&self) -> bool {
        self.volume || self.volume_norm || self.index
    }

    pub(crate) fn needs_isotropy(&self) -> bool {
        self.isotropy || self.isotropy_norm || self.index
    }

    pub(crate) fn normalised(&self) -> bool {
        self.volume_norm || self.isotropy_norm || self.index
    }

    /// Bytes per pose while computing, temporaries included.
    fn bytes(&self) -> usize {
        let f = std::mem::size_of::<f64>();
        let flags = [
            self.needs_volume(),
            self.needs_isotropy(),
            self.volume_norm,
            self.isotropy_norm,
            self.index,
        ];
        (if self.singular_values { 3 * f } else { 0 }) + f * flags.iter().filter(|&&b| b).count()
    }
}

/// Which fields a grid computes and returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Fields {
    pub lengths: bool,
    pub reachable: bool,
    pub singular: bool,
    pub trans: PartFields,
    pub rot: PartFields,
}

impl Fields {
    /// Every field: 162 bytes per pose.
    pub const ALL: Self = Self {
        lengths: true,
        reachable: true,
        singular: true,
        trans: PartFields::ALL,
        rot: PartFields::ALL,
    };

    fn normalised(&self) -> bool {
        self.trans.normalised() || self.rot.normalised()
    }

    fn needs_reachable(&self, over: NormalizeOver) -> bool {
        self.reachable || (self.normalised() && over == NormalizeOver::Reachable)
    }

    /// Bytes per pose while the grid is computed (temporaries included, such
    /// as the volumes an index needs); the returned arrays take at most this.
    pub fn bytes_per_pose(&self, over: NormalizeOver) -> usize {
        (if self.lengths { ACTUATORS * 8 } else { 0 })
            + usize::from(self.needs_reachable(over))
            + usize::from(self.singular)
            + self.trans.bytes()
            + self.rot.bytes()
    }
}

/// `(min, max)` over the finite values of `values` where `include` holds.
pub type Range = Option<(f64, f64)>;

/// One part's outputs; `None` where not asked for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PartGrid {
    pub singular_values: Option<Vec<f64>>,
    pub volume: Option<Vec<f64>>,
    pub isotropy: Option<Vec<f64>>,
    pub volume_norm: Option<Vec<f64>>,
    pub isotropy_norm: Option<Vec<f64>>,
    pub index: Option<Vec<f64>>,
    /// Min and max of the volume over the normalisation set.
    pub volume_range: Range,
    /// Min and max of the isotropy over the normalisation set.
    pub isotropy_range: Range,
}

/// A grid's outputs, each a flat C-order buffer over the grid's shape.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Grid {
    pub shape: [usize; 4],
    pub lengths: Option<Vec<f64>>,
    pub reachable: Option<Vec<bool>>,
    pub singular: Option<Vec<bool>>,
    pub trans: PartGrid,
    pub rot: PartGrid,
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
}

/// A zeroed buffer if `on`, zeroed in parallel on the current rayon pool.
///
/// `vec![0; n]` would ask the allocator for zeroed memory; once large blocks
/// have been freed and come back from the heap, that is a `memset` on the
/// calling thread, which left one of two cores idle for a tenth of a grid.
/// Writing the zeros from the workers also takes the first-touch page
/// faults in parallel. (Transparent huge pages were tried too: fewer page
/// faults on 10⁶-pose grids, but 10⁷–10⁸-pose grids ran two to three times
/// slower through compaction, so they are not requested.)
pub(crate) fn alloc<T: Clone + Default + Send + Sync>(on: bool, n: usize) -> Option<Vec<T>> {
    on.then(|| {
        let mut v = Vec::with_capacity(n);
        v.par_extend(rayon::iter::repeat_n(T::default(), n));
        v
    })
}

fn opt_slice<T>(v: &mut Option<Vec<T>>, range: std::ops::Range<usize>) -> Option<&mut [T]> {
    v.as_mut().map(|b| &mut b[range])
}

/// Evaluates the grid. `on_slab(done, total)` is called on the calling
/// thread after each slab of at most [`SLAB`] poses (so a binding can check
/// for Ctrl-C there); returning `Break` cancels with [`Error::Cancelled`].
/// Each slab runs on a pool of `opts.threads` workers.
pub fn evaluate_grid(
    geo: &Geometry,
    axes: &GridAxes,
    opts: &GridOptions,
    on_slab: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<Grid> {
    let n = axes.len();
    let f = opts.fields;
    let bytes_per_pose = f.bytes_per_pose(opts.normalize_over) as u128;
    let needed = bytes_per_pose * n as u128;
    if let Some(limit) = opts.max_bytes {
        if needed > limit {
            return Err(Error::TooLarge {
                poses: n as u128,
                bytes_per_pose,
                needed,
                limit,
            });
        }
    }
    let reach_needed = f.needs_reachable(opts.normalize_over);
    let (mut lengths, mut reachable, mut singular, mut part_bufs) =
        with_threads(opts.threads, || {
            (
                alloc(f.lengths, ACTUATORS * n),
                alloc(reach_needed, n),
                alloc(f.singular, n),
                [f.trans, f.rot].map(|p| {
                    (
                        alloc(p.singular_values, 3 * n),
                        alloc(p.needs_volume(), n),
                        alloc(p.needs_isotropy(), n),
                    )
                }),
            )
        })?;
    let chunk = opts.chunk.max(1);
    let slab = SLAB.div_ceil(chunk) * chunk;
    let mut first = 0;
    while first < n {
        let m = slab.min(n - first);
        let r = first..first + m;
        let [(ts, tv, ti), (rs, rv, ri)] = &mut part_bufs;
        let out = MeasureBuffers {
            lengths: opt_slice(&mut lengths, ACTUATORS * first..ACTUATORS * (first + m)),
            reachable: opt_slice(&mut reachable, r.clone()),
            singular: opt_slice(&mut singular, r.clone()),
            trans: PartBuffers {
                singular_values: opt_slice(ts, 3 * first..3 * (first + m)),
                volume: opt_slice(tv, r.clone()),
                isotropy: opt_slice(ti, r.clone()),
            },
            rot: PartBuffers {
                singular_values: opt_slice(rs, 3 * first..3 * (first + m)),
                volume: opt_slice(rv, r.clone()),
                isotropy: opt_slice(ri, r),
            },
        };
        with_threads(opts.threads, || {
            sweep(geo, axes, opts.constraint, first, m, out, chunk)
        })??;
        first += m;
        if on_slab(first, n).is_break() {
            return Err(Error::Cancelled);
        }
    }
    let include = match opts.normalize_over {
        NormalizeOver::Reachable => reachable.as_deref(),
        NormalizeOver::All => None,
    };
    let [(ts, tv, ti), (rs, rv, ri)] = part_bufs;
    let (trans, rot) = with_threads(opts.threads, || {
        (
            finish_part(f.trans, ts, tv, ti, include),
            finish_part(f.rot, rs, rv, ri, include),
        )
    })?;
    Ok(Grid {
        shape: axes.shape(),
        lengths,
        reachable: if f.reachable { reachable } else { None },
        singular,
        trans,
        rot,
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
        axes.fill(5, &mut t).unwrap();
        // flat 5 = (iz 0, ir 2, ip 0, iy 1); 6 = (1, 0, 0, 0)
        assert_eq!(t[0].sr, 0.2f64.sin());
        assert_eq!(t[0].sy, 0.1f64.sin());
        assert_eq!(t[1].z, 0.8);
        assert_eq!(t[1].sr, 0.0);
        assert_eq!(t[1].sy, (-0.1f64).sin());
    }

    use crate::core::pose::Pose;

    #[test]
    fn bytes_per_pose_of_everything() {
        assert_eq!(Fields::ALL.bytes_per_pose(NormalizeOver::Reachable), 162);
        let index_only = Fields {
            trans: PartFields {
                index: true,
                ..Default::default()
            },
            ..Default::default()
        };
        // index needs volume and isotropy while computing, and reachable flags
        assert_eq!(
            index_only.bytes_per_pose(NormalizeOver::Reachable),
            8 * 3 + 1
        );
        assert_eq!(index_only.bytes_per_pose(NormalizeOver::All), 8 * 3);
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
