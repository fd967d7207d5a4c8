//! The normalised measures of a grid (docs/model.md): `Π = (Mev − min) /
//! (max − min)`, `Ω = (iso − min) / (max − min)` and `M = Π·Ω`, with min and
//! max over the finite values of the normalisation set, or fixed ranges
//! given by the caller (to compare grids: values outside `[0, 1]` are kept).

use crate::core::batch::buffers::check_len;
use std::sync::Mutex;

use crate::core::batch::range::{finite_range, finite_ranges, merge, normalised, Range};
use crate::core::batch::rows::{for_each_chunk, split_opt, Rows};
use crate::core::choice::Choice;
use crate::core::error::{Error, Result};

/// Over which poses Π and Ω take their min and max (docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NormalizeOver {
    /// Non-singular poses inside every stroke limit.
    #[default]
    Reachable,
    /// Every non-singular pose.
    All,
}

impl Choice for NormalizeOver {
    const ARGUMENT: &'static str = "normalize_over";
    const CHOICES: &'static [(&'static str, Self)] = &[
        ("reachable", NormalizeOver::Reachable),
        ("all", NormalizeOver::All),
    ];
}

/// Fixed `(min, max)` of one part's volume and isotropy, in place of the
/// grid's own: Π and Ω of different grids are then on one scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartRanges {
    /// `(Mev_min, Mev_max)`.
    pub volume: (f64, f64),
    /// `(iso_min, iso_max)`.
    pub isotropy: (f64, f64),
}

impl PartRanges {
    /// Checks the ranges: finite, `min <= max`. `part` names them in errors.
    pub fn new(part: &'static str, volume: (f64, f64), isotropy: (f64, f64)) -> Result<Self> {
        for (what, (lo, hi)) in [("volume", volume), ("isotropy", isotropy)] {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(Error::Invalid {
                    argument: "ranges",
                    message: format!(
                        "the {part} {what} range ({lo}, {hi}) must be finite with min <= max"
                    ),
                });
            }
        }
        Ok(Self { volume, isotropy })
    }
}

/// The normalised fields of one part: `Π` into `volume_norm`, `Ω` into
/// `isotropy_norm`, `M = Π·Ω` into `index` (each where given, `n` rows like
/// `volume` and `isotropy`). `include` is the normalisation set (`None`:
/// every pose); `fixed` replaces the set's own min and max, and `gathered`
/// is the set's own, already found by the sweep (a [`RangeSink`]). Returns
/// the `(volume, isotropy)` ranges used.
pub fn finish_part(
    volume: Option<&[f64]>,
    isotropy: Option<&[f64]>,
    norm: NormOut<'_>,
    include: Option<&[bool]>,
    fixed: Option<PartRanges>,
    gathered: Option<(Range, Range)>,
) -> Result<(Range, Range)> {
    let (volume_range, isotropy_range) = match (fixed, gathered, volume, isotropy) {
        (Some(r), ..) => (Some(r.volume), Some(r.isotropy)),
        (None, Some((vr, ir)), v, s) => (v.and(vr), s.and(ir)),
        (None, None, Some(v), Some(s)) => finite_ranges(v, s, include),
        (None, None, Some(v), None) => (finite_range(v, include), None),
        (None, None, None, Some(s)) => (None, finite_range(s, include)),
        (None, None, None, None) => (None, None),
    };
    let n = volume.or(isotropy).map_or(0, <[f64]>::len);
    let NormOut {
        volume_norm,
        isotropy_norm,
        index,
    } = norm;
    let any = volume_norm.is_some() || isotropy_norm.is_some() || index.is_some();
    let out = NormRows {
        volume_norm,
        isotropy_norm,
        index,
        rows: n,
    };
    let kernel = |first: usize, mut o: NormRows<'_>| -> Result<()> {
        for k in 0..o.rows {
            let i = first + k;
            let inc = include.is_none_or(|m| m[i]);
            let pi = volume.map_or(f64::NAN, |v| normalised(v[i], inc, volume_range));
            let omega = isotropy.map_or(f64::NAN, |s| normalised(s[i], inc, isotropy_range));
            if let Some(b) = o.volume_norm.as_deref_mut() {
                b[k] = pi;
            }
            if let Some(b) = o.isotropy_norm.as_deref_mut() {
                b[k] = omega;
            }
            if let Some(b) = o.index.as_deref_mut() {
                b[k] = pi * omega;
            }
        }
        Ok(())
    };
    if any {
        out.check()?;
        // The kernel cannot fail; `for_each_chunk` is shared with the sweeps.
        let _ = for_each_chunk(out, 1 << 16, &kernel);
    }
    Ok((volume_range, isotropy_range))
}

/// Min and max of the volumes and isotropies of both parts over the
/// normalisation set, gathered by the sweep while its kernel holds them
/// (one pass less over memory): each chunk merges its own ranges in. Exact
/// min and max are order-independent, so the result does not depend on the
/// chunks or threads; it is what [`finish_part`] would compute from the
/// buffers.
#[derive(Debug)]
pub struct RangeSink {
    /// Only reachable poses count (else every pose).
    pub reachable_only: bool,
    merged: Mutex<[(Range, Range); 2]>,
}

impl RangeSink {
    /// An empty sink.
    pub fn new(reachable_only: bool) -> Self {
        Self {
            reachable_only,
            merged: Mutex::new([(None, None); 2]),
        }
    }

    /// Merges one chunk's `[(volume, isotropy)]` ranges of trans and rot.
    pub fn merge(&self, chunk: [(Range, Range); 2]) {
        // A poisoned lock (a panicking chunk) still holds valid ranges.
        let mut m = self.merged.lock().unwrap_or_else(|e| e.into_inner());
        for (acc, (v, s)) in m.iter_mut().zip(chunk) {
            *acc = (merge(acc.0, v), merge(acc.1, s));
        }
    }

    /// The merged ranges.
    pub fn into_ranges(self) -> [(Range, Range); 2] {
        self.merged.into_inner().unwrap_or_else(|e| e.into_inner())
    }
}

/// Where the normalised fields of one part go (each `None` if not wanted).
#[derive(Debug, Default)]
pub struct NormOut<'a> {
    /// `Π`, `N` values.
    pub volume_norm: Option<&'a mut [f64]>,
    /// `Ω`, `N` values.
    pub isotropy_norm: Option<&'a mut [f64]>,
    /// `M = Π·Ω`, `N` values.
    pub index: Option<&'a mut [f64]>,
}

/// The normalised outputs of one part, cut into row chunks.
struct NormRows<'a> {
    volume_norm: Option<&'a mut [f64]>,
    isotropy_norm: Option<&'a mut [f64]>,
    index: Option<&'a mut [f64]>,
    rows: usize,
}

impl NormRows<'_> {
    /// Every buffer holds `rows` values.
    fn check(&self) -> Result<()> {
        for (name, b) in [
            ("volume_norm", &self.volume_norm),
            ("isotropy_norm", &self.isotropy_norm),
            ("index", &self.index),
        ] {
            if let Some(b) = b {
                check_len(name, b, self.rows, 1)?;
            }
        }
        Ok(())
    }
}

impl Rows for NormRows<'_> {
    fn rows(&self) -> usize {
        self.rows
    }
    fn split_at_row(self, row: usize) -> (Self, Self) {
        let (v0, v1) = split_opt(self.volume_norm, row);
        let (i0, i1) = split_opt(self.isotropy_norm, row);
        let (x0, x1) = split_opt(self.index, row);
        (
            NormRows {
                volume_norm: v0,
                isotropy_norm: i0,
                index: x0,
                rows: row,
            },
            NormRows {
                volume_norm: v1,
                isotropy_norm: i1,
                index: x1,
                rows: self.rows - row,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finish_part_matches_the_definition() {
        let v = vec![4.0, 1.0, 2.0, f64::NAN, 9.0];
        let s = vec![0.5, 0.25, 1.0, 0.75, 0.1];
        let inc = [true, true, true, true, false];
        let (mut vn, mut sn, mut idx) = ([0.0; 5], [0.0; 5], [0.0; 5]);
        let (vr, sr) = finish_part(
            Some(&v),
            Some(&s),
            NormOut {
                volume_norm: Some(&mut vn),
                isotropy_norm: Some(&mut sn),
                index: Some(&mut idx),
            },
            Some(&inc),
            None,
            None,
        )
        .unwrap();
        assert_eq!(vr, Some((1.0, 4.0)));
        assert_eq!(sr, Some((0.25, 1.0)));
        assert_eq!(vn[0], 1.0);
        assert_eq!(sn[1], 0.0);
        assert!(vn[3].is_nan() && vn[4].is_nan() && idx[4].is_nan());
        assert_eq!(idx[2], (1.0 / 3.0) * 1.0);
        // Fixed ranges: the same formula on the given scale, unclipped.
        let r = PartRanges::new("trans", (2.0, 3.0), (0.5, 1.0)).unwrap();
        let out = NormOut {
            volume_norm: Some(&mut vn),
            ..Default::default()
        };
        let (vr, _) = finish_part(Some(&v), Some(&s), out, Some(&inc), Some(r), None).unwrap();
        assert_eq!(vr, Some((2.0, 3.0)));
        assert_eq!((vn[0], vn[1]), (2.0, -1.0));
        // A buffer of the wrong length is an error, not a panic.
        let out = NormOut {
            index: Some(&mut idx[..4]),
            ..Default::default()
        };
        assert!(finish_part(Some(&v), Some(&s), out, None, None, None).is_err());
        assert!(PartRanges::new("rot", (1.0, 0.0), (0.0, 1.0))
            .unwrap_err()
            .to_string()
            .contains("rot volume range"));
    }
}
