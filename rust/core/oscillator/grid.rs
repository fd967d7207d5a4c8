//! The manipulability grid: every pose of the Cartesian product
//! `z × roll × pitch × yaw`, in C order (yaw fastest), evaluated in parallel
//! slabs into freshly allocated buffers, then normalised (Π, Ω, M).

use std::ops::ControlFlow;

use super::fields::{Fields, Grid, NormalizeOver, PartFields};
use super::geometry::{Geometry, ACTUATORS};
use super::jacobian::Constraint;
use super::normalize::finish_part;
use super::pose::Trig;
use super::sweep::{sweep, MeasureBuffers, PartBuffers, PoseSource};
use crate::core::batch::buffers::zeroed_if;
use crate::core::batch::pool::with_threads;
use crate::core::error::{Error, Result};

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
        with_threads(opts.threads, || -> Result<_> {
            let part = |p: PartFields| -> Result<_> {
                Ok((
                    zeroed_if(p.singular_values, "the grid's singular values", 3 * n)?,
                    zeroed_if(p.needs_volume(), "the grid's volumes", n)?,
                    zeroed_if(p.needs_isotropy(), "the grid's isotropies", n)?,
                ))
            };
            Ok((
                zeroed_if(f.lengths, "the grid's lengths", ACTUATORS * n)?,
                zeroed_if(reach_needed, "the grid's reachable flags", n)?,
                zeroed_if(f.singular, "the grid's singular flags", n)?,
                [part(f.trans)?, part(f.rot)?],
            ))
        })??;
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
        Ok::<_, Error>((
            finish_part(f.trans, ts, tv, ti, include)?,
            finish_part(f.rot, rs, rv, ri, include)?,
        ))
    })??;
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

    use crate::core::oscillator::pose::Pose;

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
