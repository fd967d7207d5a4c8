//! A grid's output buffers given by the caller (NumPy's `out=`): one
//! buffer per requested field, written in place, so that a study that
//! evaluates many grids of one shape reuses its memory instead of taking
//! fresh pages (and their page faults) for every grid.

use super::fields::{Fields, NormalizeOver, PartFields, PART_NAMES};
use super::geometry::ACTUATORS;
use super::sweep::{MeasureBuffers, PartBuffers};
use crate::core::error::{Error, Result};

/// Buffers of one part (trans or rot), `N` poses, row-major; `None` for a
/// field that is not computed.
#[derive(Debug, Default)]
pub struct PartOut<'a> {
    /// `N × 3`.
    pub singular_values: Option<&'a mut [f64]>,
    /// `N`.
    pub volume: Option<&'a mut [f64]>,
    /// `N`.
    pub isotropy: Option<&'a mut [f64]>,
    /// `N`.
    pub volume_norm: Option<&'a mut [f64]>,
    /// `N`.
    pub isotropy_norm: Option<&'a mut [f64]>,
    /// `N`.
    pub index: Option<&'a mut [f64]>,
}

/// Buffers of a grid of `N` poses, one per requested field (the grid's
/// [`Fields`]), each `None` exactly where its field is not requested.
#[derive(Debug, Default)]
pub struct GridOut<'a> {
    /// `N × 4`.
    pub lengths: Option<&'a mut [f64]>,
    /// `N`.
    pub reachable: Option<&'a mut [bool]>,
    /// `N`.
    pub singular: Option<&'a mut [bool]>,
    /// Translational part.
    pub trans: PartOut<'a>,
    /// Rotational part.
    pub rot: PartOut<'a>,
}

/// Checks one buffer: present exactly when `requested`, with `width`
/// values for each of `rows` rows.
fn check_one<T>(
    name: &str,
    requested: bool,
    buf: &Option<&mut [T]>,
    rows: usize,
    width: usize,
) -> Result<()> {
    match (requested, buf) {
        (true, None) => Err(Error::Invalid {
            argument: "out",
            message: format!("no buffer for the requested field '{name}'"),
        }),
        (false, Some(_)) => Err(Error::Invalid {
            argument: "out",
            message: format!("a buffer for '{name}', which is not among the fields computed"),
        }),
        (true, Some(b)) if rows.checked_mul(width) != Some(b.len()) => Err(Error::Shape {
            argument: "out",
            expected: format!(
                "{} values for '{name}' ({rows} x {width})",
                rows.saturating_mul(width)
            ),
            got: format!("{} values", b.len()),
        }),
        _ => Ok(()),
    }
}

impl PartOut<'_> {
    fn check(&self, part: &str, f: PartFields, rows: usize) -> Result<()> {
        let name = |field: &str| format!("{part}.{field}");
        check_one(
            &name("singular_values"),
            f.singular_values,
            &self.singular_values,
            rows,
            3,
        )?;
        check_one(&name("volume"), f.volume, &self.volume, rows, 1)?;
        check_one(&name("isotropy"), f.isotropy, &self.isotropy, rows, 1)?;
        check_one(
            &name("volume_norm"),
            f.volume_norm,
            &self.volume_norm,
            rows,
            1,
        )?;
        check_one(
            &name("isotropy_norm"),
            f.isotropy_norm,
            &self.isotropy_norm,
            rows,
            1,
        )?;
        check_one(&name("index"), f.index, &self.index, rows, 1)
    }
}

impl GridOut<'_> {
    /// Checks that the buffers are exactly those of `fields`, each with
    /// `rows` rows.
    pub fn check(&self, fields: Fields, rows: usize) -> Result<()> {
        check_one("lengths", fields.lengths, &self.lengths, rows, ACTUATORS)?;
        check_one("reachable", fields.reachable, &self.reachable, rows, 1)?;
        check_one("singular", fields.singular, &self.singular, rows, 1)?;
        self.trans.check(PART_NAMES[0], fields.trans, rows)?;
        self.rot.check(PART_NAMES[1], fields.rot, rows)
    }
}

/// The fields of the measures of a list of poses (the batch
/// `manipulability`): lengths, flags, and each part's singular values,
/// volume and isotropy.
pub const MEASURES: Fields = {
    let part = PartFields {
        singular_values: true,
        volume: true,
        isotropy: true,
        volume_norm: false,
        isotropy_norm: false,
        index: false,
    };
    Fields {
        lengths: true,
        reachable: true,
        singular: true,
        trans: part,
        rot: part,
    }
};

impl<'a> GridOut<'a> {
    /// The buffers of a sweep: [`MEASURES`]' (the normalised fields', which
    /// a sweep does not write, are dropped; [`Self::check`] them first).
    pub fn into_measures(self) -> MeasureBuffers<'a> {
        let part = |p: PartOut<'a>| PartBuffers {
            singular_values: p.singular_values,
            volume: p.volume,
            isotropy: p.isotropy,
        };
        MeasureBuffers {
            lengths: self.lengths,
            reachable: self.reachable,
            singular: self.singular,
            trans: part(self.trans),
            rot: part(self.rot),
            ranges: None,
        }
    }
}

/// Bytes per pose that a grid writing into caller-given buffers still
/// allocates: the values the normalisation needs but the caller did not ask
/// for (volumes, isotropies, reachable flags), and each pose's best l5.
pub fn temporary_bytes_per_pose(fields: Fields, over: NormalizeOver, best_l5: bool) -> usize {
    let part = |p: PartFields| {
        8 * (usize::from(p.needs_volume() && !p.volume)
            + usize::from(p.needs_isotropy() && !p.isotropy))
    };
    usize::from(fields.needs_reachable(over) && !fields.reachable)
        + part(fields.trans)
        + part(fields.rot)
        + if best_l5 { 8 } else { 0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffers_must_match_the_fields_exactly() {
        let f = Fields::parse(&["lengths", "rot.index"]).unwrap();
        let (mut l, mut x) = (vec![0.0; 8], vec![0.0; 2]);
        let ok = GridOut {
            lengths: Some(&mut l),
            rot: PartOut {
                index: Some(&mut x),
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(ok.check(f, 2), Ok(()));
        let e = ok.check(f, 3).unwrap_err().to_string();
        assert!(
            e.starts_with("out has shape 8 values, expected 12 values for 'lengths'"),
            "{e}"
        );
        let mut s = vec![false; 2];
        let extra = GridOut {
            singular: Some(&mut s),
            ..Default::default()
        };
        let e = extra.check(Fields::default(), 2).unwrap_err().to_string();
        assert!(e.contains("'singular', which is not among"), "{e}");
        let e = GridOut::default().check(f, 2).unwrap_err().to_string();
        assert_eq!(e, "out: no buffer for the requested field 'lengths'");
    }

    #[test]
    fn temporaries_are_what_the_normalisation_needs_and_was_not_asked_for() {
        let index = Fields::parse(&["trans.index"]).unwrap();
        assert_eq!(
            temporary_bytes_per_pose(index, NormalizeOver::Reachable, false),
            17
        );
        assert_eq!(
            temporary_bytes_per_pose(index, NormalizeOver::All, true),
            24
        );
        assert_eq!(
            temporary_bytes_per_pose(Fields::ALL, NormalizeOver::Reachable, false),
            0
        );
    }
}
