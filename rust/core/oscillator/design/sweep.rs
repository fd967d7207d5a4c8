//! A batch of designs over one workspace grid: each design's reductions
//! ([`super::summary`]), streamed. The work is cut into (design, block)
//! tasks evaluated in parallel by the grid's own kernel into per-worker
//! scratch of one block, tallied, and folded in order: memory is
//! O(designs + workers × block), never O(designs × poses), and the bits
//! are those of [`super::summary::summarize_grid`] on each design's grid.

use std::ops::ControlFlow;

use super::summary::{
    tally_block, BlockView, Blocks, DesignSummary, Folder, Index, PartView, Summary, BLOCK,
};
use crate::core::batch::pool::with_threads;
use crate::core::batch::reduce::ordered_blocks;
use crate::core::error::{Error, Result};
use crate::core::oscillator::batched::no_l5;
use crate::core::oscillator::grid::{GridAxes, GridL5, SLAB};
use crate::core::oscillator::jacobian::Constraint;
use crate::core::oscillator::measures::Inputs;
use crate::core::oscillator::normalize::PartRanges;
use crate::core::oscillator::sweep::{sweep_inputs, MeasureBuffers, PartBuffers, PoseSource};
use crate::core::oscillator::Geometry;

/// Options of [`sweep_designs`].
#[derive(Debug, Clone, Copy)]
pub struct DesignOptions {
    pub constraint: Constraint,
    pub inputs: Inputs,
    /// Fixed ranges of `[trans, rot]` for `mean_index` (NaN without).
    pub ranges: Option<[PartRanges; 2]>,
    /// Worker threads (`None`: rayon's global pool).
    pub threads: Option<usize>,
    /// Keep one summary per z value.
    pub by_z: bool,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            constraint: Constraint::Exact,
            inputs: Inputs::FixedL5,
            ranges: None,
            threads: None,
            by_z: false,
        }
    }
}

/// One worker's per-pose values of a block.
struct Scratch {
    reachable: Vec<bool>,
    singular: Vec<bool>,
    singular_values: [Vec<f64>; 2],
    volume: [Vec<f64>; 2],
    isotropy: [Vec<f64>; 2],
}

impl Scratch {
    fn new() -> Self {
        let v = |k| vec![0.0; k * BLOCK];
        Self {
            reachable: vec![false; BLOCK],
            singular: vec![false; BLOCK],
            singular_values: [v(3), v(3)],
            volume: [v(1), v(1)],
            isotropy: [v(1), v(1)],
        }
    }

    /// Evaluates poses `q` of `axes` for `geo` and tallies them.
    fn tally(
        &mut self,
        geo: &Geometry,
        axes: &GridAxes,
        opts: &DesignOptions,
        q: std::ops::Range<usize>,
    ) -> Result<Summary> {
        let m = q.len();
        let [st, sr] = &mut self.singular_values;
        let [vt, vr] = &mut self.volume;
        let [it, ir] = &mut self.isotropy;
        let out = MeasureBuffers {
            lengths: None,
            reachable: Some(&mut self.reachable[..m]),
            singular: Some(&mut self.singular[..m]),
            trans: PartBuffers {
                singular_values: Some(&mut st[..3 * m]),
                volume: Some(&mut vt[..m]),
                isotropy: Some(&mut it[..m]),
            },
            rot: PartBuffers {
                singular_values: Some(&mut sr[..3 * m]),
                volume: Some(&mut vr[..m]),
                isotropy: Some(&mut ir[..m]),
            },
            ranges: None,
        };
        sweep_inputs(geo, axes, opts.constraint, opts.inputs, q.start, m, out, m)?;
        let [index_t, index_r] = match opts.ranges {
            Some([t, r]) => [Index::Ranges(t), Index::Ranges(r)],
            None => [Index::None, Index::None],
        };
        let part = |k: usize, index| PartView {
            singular_values: &self.singular_values[k][..3 * m],
            volume: &self.volume[k][..m],
            isotropy: &self.isotropy[k][..m],
            index,
        };
        Ok(tally_block(&BlockView {
            reachable: &self.reachable[..m],
            singular: &self.singular[..m],
            trans: part(0, index_t),
            rot: part(1, index_r),
        }))
    }
}

/// The reductions of every design over `axes` (a grid whose l5 is
/// mid-stroke, fixed or an axis; not each pose's best l5). A design that
/// cannot be evaluated (no l5 for an l5 axis, a zero-length actuator) gets
/// its error, the others their summaries. `on_group(done, total)` (pose
/// evaluations) is called on the calling thread after about every
/// [`SLAB`] of them; `Break` cancels with [`Error::Cancelled`].
pub fn sweep_designs(
    geos: &[Geometry],
    axes: &GridAxes,
    opts: &DesignOptions,
    on_group: &mut dyn FnMut(usize, usize) -> ControlFlow<()>,
) -> Result<Vec<Result<DesignSummary>>> {
    let nz = axes.shape().first().copied().unwrap_or(0);
    let n = axes.len();
    let blocks = Blocks::new(n, nz.max(1))?;
    let nb = blocks.len();
    let mut errors: Vec<Option<Error>> = geos
        .iter()
        .map(|g| {
            if g.l5().is_none() && *axes.l5() != GridL5::Mid {
                Some(no_l5())
            } else {
                opts.inputs.check(g).err()
            }
        })
        .collect();
    let mut folders: Vec<Folder> = geos.iter().map(|_| Folder::new(opts.by_z)).collect();
    let tasks = geos.len().saturating_mul(nb);
    let group = (SLAB / BLOCK).max(1);
    let total = geos.len().saturating_mul(n);
    let mut done = 0usize;
    let mut start = 0;
    while start < tasks {
        let end = (start + group).min(tasks);
        let skip: &[Option<Error>] = &errors;
        let results = with_threads(opts.threads, || {
            ordered_blocks(start..end, Scratch::new, |s, t| {
                let (d, (iz, q)) = (t / nb, blocks.block(t % nb));
                let m = q.len();
                let r = match skip[d] {
                    Some(_) => Ok(Summary::default()),
                    None => s.tally(&geos[d], axes, opts, q),
                };
                (d, iz, m, r)
            })
        })?;
        for (d, iz, m, r) in results {
            done += m;
            match r {
                Ok(s) => folders[d].push(iz, &s),
                Err(e) => {
                    errors[d].get_or_insert(e);
                }
            }
        }
        start = end;
        if on_group(done, total).is_break() {
            return Err(Error::Cancelled);
        }
    }
    Ok(folders
        .into_iter()
        .zip(errors)
        .map(|(f, e)| match e {
            Some(e) => Err(e),
            None => Ok(f.finish(nz)),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::oscillator::design::family::Family;
    use crate::core::oscillator::design::summary::summarize_grid;
    use crate::core::oscillator::fields::Fields;
    use crate::core::oscillator::grid::{evaluate_grid, GridOptions};

    fn axes() -> GridAxes {
        let deg = |a: f64| a.to_radians();
        GridAxes::new(
            &[0.6, 0.8, 1.0],
            &[deg(-10.0), deg(0.0), deg(10.0)],
            &[deg(-10.0), deg(-3.0), deg(4.0), deg(10.0)],
            &(0..500)
                .map(|k| deg(-15.0 + 0.06 * k as f64))
                .collect::<Vec<_>>(),
        )
        .unwrap()
    }

    fn part(p: &crate::core::oscillator::fields::PartGrid) -> PartView<'_> {
        PartView {
            singular_values: p.singular_values.as_deref().unwrap(),
            volume: p.volume.as_deref().unwrap(),
            isotropy: p.isotropy.as_deref().unwrap(),
            index: Index::Stored(p.index.as_deref().unwrap()),
        }
    }

    fn bits(v: [f64; 11]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Each design's reductions are those of its full grid, bit for bit,
    /// for any thread count.
    #[test]
    fn designs_match_their_grids_bitwise() {
        let family =
            Family::new(Geometry::default_oscillator(), &["E.x", "l5.stroke.max"]).unwrap();
        let values = [[1.5, 0.45], [1.6, 0.5], [1.35, 0.40]];
        let geos: Vec<Geometry> = values.iter().map(|v| family.geometry(v).unwrap()).collect();
        let axes = axes();
        let reference = {
            let grid = evaluate_grid(
                &geos[0],
                &axes,
                &GridOptions::new(Fields::ALL),
                &mut |_, _| ControlFlow::Continue(()),
            )
            .unwrap();
            let r = |p: &crate::core::oscillator::fields::PartGrid, part| {
                let (v, i) = (p.volume_range.unwrap(), p.isotropy_range.unwrap());
                PartRanges::new(part, v, i).unwrap()
            };
            [r(&grid.trans, "trans"), r(&grid.rot, "rot")]
        };
        let mut opts = DesignOptions {
            ranges: Some(reference),
            by_z: true,
            ..Default::default()
        };
        let mut calls = 0;
        let mut count = |_: usize, _: usize| {
            calls += 1;
            ControlFlow::Continue(())
        };
        let out = sweep_designs(&geos, &axes, &opts, &mut count).unwrap();
        assert!(calls >= 1);
        opts.threads = Some(1);
        let one =
            sweep_designs(&geos, &axes, &opts, &mut |_, _| ControlFlow::Continue(())).unwrap();
        for (d, geo) in geos.iter().enumerate() {
            let mut g_opts = GridOptions::new(Fields::ALL);
            g_opts.ranges = Some(reference);
            g_opts.chunk = 777;
            let g =
                evaluate_grid(geo, &axes, &g_opts, &mut |_, _| ControlFlow::Continue(())).unwrap();
            let s = summarize_grid(
                g.reachable.as_deref().unwrap(),
                g.singular.as_deref().unwrap(),
                [part(&g.trans), part(&g.rot)],
                3,
                true,
            )
            .unwrap();
            let got = out[d].as_ref().unwrap();
            assert_eq!(
                bits(got.total.values()),
                bits(s.total.values()),
                "design {d}"
            );
            assert_eq!(got, one[d].as_ref().unwrap());
            for iz in 0..3 {
                assert_eq!(bits(got.by_z[iz].values()), bits(s.by_z[iz].values()));
            }
            assert!(
                got.total.values().iter().all(|x| x.is_finite()),
                "{:?}",
                got.total.values()
            );
        }
    }

    #[test]
    fn a_design_that_cannot_run_gets_its_error_and_cancel_stops() {
        let g = Geometry::default_oscillator();
        let v = |b: &[nalgebra::Vector3<f64>; 4]| b.map(|p| [p.x, p.y, p.z]);
        let fixed =
            Geometry::new(v(g.base()), v(g.platform()), *g.stroke(), *g.max_rate()).unwrap();
        let axes = axes().at_l5(GridL5::Fixed(0.3)).unwrap();
        let out = sweep_designs(
            &[g.clone(), fixed],
            &axes,
            &DesignOptions::default(),
            &mut |_, _| ControlFlow::Continue(()),
        )
        .unwrap();
        assert!(out[0].is_ok());
        assert_eq!(out[1], Err(no_l5()));
        let stop = sweep_designs(&[g], &axes, &DesignOptions::default(), &mut |_, _| {
            ControlFlow::Break(())
        });
        assert_eq!(stop, Err(Error::Cancelled));
    }
}
