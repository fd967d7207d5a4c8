//! The reductions a designer reads from a workspace grid (docs/model.md,
//! "Design studies"), streamed block by block: no per-pose array is kept.
//!
//! Over the reachable poses W of the grid (every length inside its stroke):
//!
//! - `reachable_fraction`: `|W|` over the grid's poses;
//! - per part, `gci`: the mean of the isotropy σ3/σ1 over W, a reachable
//!   singular pose counting 0 (the global conditioning index of Gosselin
//!   and Angeles); `worst_isotropy`: its minimum over W, likewise;
//! - `min_sigma3`: the smallest σ3 over the non-singular poses of W (the
//!   slowest direction: m/s for trans, rad/s for rot); `mean_volume`: the
//!   mean volume over them; `mean_index`: the mean of the finite index M
//!   over them (with fixed ranges, comparable between designs).
//!
//! Empty sets give NaN. Sums run in pose order within blocks of [`BLOCK`]
//! poses of one z value, and blocks are merged in grid order, so the bits
//! depend neither on the thread count nor on how the grid was computed.

use crate::core::batch::range::normalised;
use crate::core::batch::reduce::Tally;
use crate::core::error::{Error, Result};
use crate::core::oscillator::normalize::PartRanges;

/// Poses per block of a reduction.
pub const BLOCK: usize = 4096;

/// The reductions' names, in the order of [`Summary::values`].
pub const REDUCTIONS: [&str; 11] = [
    "reachable_fraction",
    "trans.gci",
    "trans.worst_isotropy",
    "trans.min_sigma3",
    "trans.mean_volume",
    "trans.mean_index",
    "rot.gci",
    "rot.worst_isotropy",
    "rot.min_sigma3",
    "rot.mean_volume",
    "rot.mean_index",
];

/// One part's tallies.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PartSummary {
    /// Isotropy over the reachable poses, singular ones as 0.
    pub isotropy: Tally,
    /// σ3 over the reachable non-singular poses.
    pub sigma3: Tally,
    /// Volume over the reachable non-singular poses.
    pub volume: Tally,
    /// The finite index over the reachable non-singular poses.
    pub index: Tally,
}

impl PartSummary {
    fn merge(&mut self, o: &Self) {
        self.isotropy.merge(&o.isotropy);
        self.sigma3.merge(&o.sigma3);
        self.volume.merge(&o.volume);
        self.index.merge(&o.index);
    }

    fn values(&self) -> [f64; 5] {
        [
            self.isotropy.mean(),
            self.isotropy.min_or_nan(),
            self.sigma3.min_or_nan(),
            self.volume.mean(),
            self.index.mean(),
        ]
    }
}

/// The tallies of a set of poses.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Summary {
    /// Poses.
    pub poses: u64,
    /// Reachable poses.
    pub reachable: u64,
    /// Reachable singular poses.
    pub reachable_singular: u64,
    /// Translational part.
    pub trans: PartSummary,
    /// Rotational part.
    pub rot: PartSummary,
}

impl Summary {
    /// Adds the poses of `other` (after this one's).
    pub fn merge(&mut self, o: &Self) {
        self.poses += o.poses;
        self.reachable += o.reachable;
        self.reachable_singular += o.reachable_singular;
        self.trans.merge(&o.trans);
        self.rot.merge(&o.rot);
    }

    /// The values of [`REDUCTIONS`].
    pub fn values(&self) -> [f64; 11] {
        let frac = if self.poses == 0 {
            f64::NAN
        } else {
            self.reachable as f64 / self.poses as f64
        };
        let (t, r) = (self.trans.values(), self.rot.values());
        [
            frac, t[0], t[1], t[2], t[3], t[4], r[0], r[1], r[2], r[3], r[4],
        ]
    }
}

/// One part's per-pose values of a block: σ (`3 m`), volume and isotropy
/// (`m`), and the index (`m`) or the ranges to compute it from.
#[derive(Clone, Copy)]
pub struct PartView<'a> {
    pub singular_values: &'a [f64],
    pub volume: &'a [f64],
    pub isotropy: &'a [f64],
    pub index: Index<'a>,
}

/// Where a block's index comes from.
#[derive(Clone, Copy)]
pub enum Index<'a> {
    /// Not computed: `mean_index` is NaN.
    None,
    /// Stored per pose.
    Stored(&'a [f64]),
    /// `Π·Ω` on these fixed ranges.
    Ranges(PartRanges),
}

/// A block's per-pose values.
#[derive(Clone, Copy)]
pub struct BlockView<'a> {
    pub reachable: &'a [bool],
    pub singular: &'a [bool],
    pub trans: PartView<'a>,
    pub rot: PartView<'a>,
}

fn tally_part(t: &mut PartSummary, v: &PartView<'_>, k: usize, singular: bool) {
    let iso = v.isotropy[k];
    t.isotropy.push(if singular { 0.0 } else { iso });
    if singular {
        return;
    }
    t.sigma3.push(v.singular_values[3 * k + 2]);
    t.volume.push(v.volume[k]);
    let m = match v.index {
        Index::None => f64::NAN,
        Index::Stored(x) => x[k],
        Index::Ranges(r) => {
            normalised(v.volume[k], true, Some(r.volume)) * normalised(iso, true, Some(r.isotropy))
        }
    };
    if m.is_finite() {
        t.index.push(m);
    }
}

/// The tallies of one block, in pose order.
pub fn tally_block(v: &BlockView<'_>) -> Summary {
    let mut s = Summary {
        poses: v.reachable.len() as u64,
        ..Default::default()
    };
    for (k, (&reach, &sing)) in v.reachable.iter().zip(v.singular).enumerate() {
        if !reach {
            continue;
        }
        s.reachable += 1;
        s.reachable_singular += u64::from(sing);
        tally_part(&mut s.trans, &v.trans, k, sing);
        tally_part(&mut s.rot, &v.rot, k, sing);
    }
    s
}

/// The blocks of a grid of `n` poses whose slowest axis, z, has `nz`
/// values: blocks of at most [`BLOCK`] poses, none across two z values.
#[derive(Debug, Clone, Copy)]
pub struct Blocks {
    slice: usize,
    per_slice: usize,
    nz: usize,
}

impl Blocks {
    /// The blocks of `n` poses over `nz` z values (`n` a multiple of `nz`).
    pub fn new(n: usize, nz: usize) -> Result<Self> {
        if nz == 0 || !n.is_multiple_of(nz) {
            return Err(Error::Invalid {
                argument: "grid",
                message: format!("{n} poses are not {nz} equal z slices"),
            });
        }
        let slice = n / nz;
        Ok(Self {
            slice,
            per_slice: slice.div_ceil(BLOCK),
            nz,
        })
    }

    /// Number of blocks.
    pub fn len(&self) -> usize {
        self.per_slice * self.nz
    }

    /// True when the grid has no pose.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Block `b`: its z index and its poses.
    pub fn block(&self, b: usize) -> (usize, std::ops::Range<usize>) {
        let (iz, k) = (b / self.per_slice, b % self.per_slice);
        let start = iz * self.slice + k * BLOCK;
        (iz, start..(start + BLOCK).min((iz + 1) * self.slice))
    }

    /// z values.
    pub fn nz(&self) -> usize {
        self.nz
    }
}

/// A design's reductions: over the whole grid, and per z value if asked.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DesignSummary {
    pub total: Summary,
    /// One per z value (empty unless asked for).
    pub by_z: Vec<Summary>,
}

/// Folds block tallies, given in block order, into a design's summary.
pub struct Folder {
    current: Summary,
    iz: usize,
    out: DesignSummary,
    by_z: bool,
}

impl Folder {
    /// An empty fold; `by_z` keeps one summary per z value.
    pub fn new(by_z: bool) -> Self {
        Self {
            current: Summary::default(),
            iz: 0,
            out: DesignSummary::default(),
            by_z,
        }
    }

    /// Adds the tally of the next block, of z index `iz`.
    pub fn push(&mut self, iz: usize, s: &Summary) {
        if iz != self.iz {
            self.close();
            self.iz = iz;
        }
        self.current.merge(s);
    }

    fn close(&mut self) {
        let z = std::mem::take(&mut self.current);
        self.out.total.merge(&z);
        if self.by_z {
            self.out.by_z.push(z);
        }
    }

    /// The summary, with `nz` per-z entries when asked for.
    pub fn finish(mut self, nz: usize) -> DesignSummary {
        self.close();
        if self.by_z {
            self.out.by_z.resize(nz, Summary::default());
        }
        self.out
    }
}

/// Poses `q` of a part's values.
fn cut<'a>(p: &PartView<'a>, q: std::ops::Range<usize>) -> PartView<'a> {
    PartView {
        singular_values: &p.singular_values[3 * q.start..3 * q.end],
        volume: &p.volume[q.clone()],
        isotropy: &p.isotropy[q.clone()],
        index: match p.index {
            Index::Stored(x) => Index::Stored(&x[q]),
            other => other,
        },
    }
}

/// The reductions of a computed grid (every array of `n` poses, C order,
/// z slowest with `nz` values), block by block in parallel.
pub fn summarize_grid(
    reachable: &[bool],
    singular: &[bool],
    parts: [PartView<'_>; 2],
    nz: usize,
    by_z: bool,
) -> Result<DesignSummary> {
    let n = reachable.len();
    let [t, r] = parts;
    let bad = |what: &'static str, len: usize, width: usize| {
        (len != n * width).then(|| Error::Shape {
            argument: what,
            expected: format!("{} values", n * width),
            got: format!("{len} values"),
        })
    };
    let checks = [
        bad("singular", singular.len(), 1),
        bad("trans.singular_values", t.singular_values.len(), 3),
        bad("trans.volume", t.volume.len(), 1),
        bad("trans.isotropy", t.isotropy.len(), 1),
        bad("rot.singular_values", r.singular_values.len(), 3),
        bad("rot.volume", r.volume.len(), 1),
        bad("rot.isotropy", r.isotropy.len(), 1),
        match t.index {
            Index::Stored(x) => bad("trans.index", x.len(), 1),
            _ => None,
        },
        match r.index {
            Index::Stored(x) => bad("rot.index", x.len(), 1),
            _ => None,
        },
    ];
    if let Some(e) = checks.into_iter().flatten().next() {
        return Err(e);
    }
    let blocks = Blocks::new(n, nz)?;
    let tallies = crate::core::batch::reduce::ordered_blocks(
        0..blocks.len(),
        || (),
        |(), b| {
            let (iz, q) = blocks.block(b);
            let view = BlockView {
                reachable: &reachable[q.clone()],
                singular: &singular[q.clone()],
                trans: cut(&t, q.clone()),
                rot: cut(&r, q),
            };
            (iz, tally_block(&view))
        },
    );
    let mut fold = Folder::new(by_z);
    for (iz, s) in &tallies {
        fold.push(*iz, s);
    }
    Ok(fold.finish(nz))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_each_z_slice() {
        let b = Blocks::new(3 * 5000, 3).unwrap();
        assert_eq!(b.len(), 6);
        assert_eq!(b.block(0), (0, 0..4096));
        assert_eq!(b.block(1), (0, 4096..5000));
        assert_eq!(b.block(2), (1, 5000..9096));
        assert_eq!(b.block(5), (2, 14096..15000));
        assert!(Blocks::new(10, 3).is_err());
    }

    #[test]
    fn reductions_match_their_definitions() {
        let reach = [true, true, false, true];
        let sing = [false, true, false, false];
        let sv = [3.0, 2.0, 1.0, 9.0, 9.0, 9.0, 5.0, 5.0, 0.1, 4.0, 2.0, 0.5];
        let vol = [6.0, f64::NAN, 1.0, 4.0];
        let iso = [1.0 / 3.0, f64::NAN, 0.02, 0.125];
        let part = PartView {
            singular_values: &sv,
            volume: &vol,
            isotropy: &iso,
            index: Index::Ranges(PartRanges::new("trans", (4.0, 6.0), (0.125, 0.125)).unwrap()),
        };
        let s = summarize_grid(&reach, &sing, [part, part], 2, true).unwrap();
        let v = s.total.values();
        assert_eq!(v[0], 0.75);
        assert_eq!(v[1], (1.0 / 3.0 + 0.0 + 0.125) / 3.0);
        assert_eq!(v[2], 0.0);
        assert_eq!(v[3], 0.5);
        assert_eq!(v[4], 5.0);
        // Π = (1, 0), Ω = 1 (a constant range): M = (1, 0)
        assert_eq!(v[5], 0.5);
        assert_eq!(s.by_z.len(), 2);
        assert_eq!(s.by_z[1].values()[0], 0.5);
        assert_eq!(s.by_z[1].trans.sigma3.min, 0.5);
    }
}
