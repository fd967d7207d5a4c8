//! What a grid computes and returns: the field flags (with their memory
//! cost and their names), the normalisation set, and the output buffers.

use super::geometry::ACTUATORS;
use crate::core::batch::range::Range;
use crate::core::error::{Error, Result};

pub use crate::core::batch::normalize::NormalizeOver;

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

    /// True when the volumes are computed (returned or used to normalise).
    pub fn needs_volume(&self) -> bool {
        self.volume || self.volume_norm || self.index
    }

    /// True when the isotropies are computed (returned or used to normalise).
    pub fn needs_isotropy(&self) -> bool {
        self.isotropy || self.isotropy_norm || self.index
    }

    /// True when Π, Ω or M is asked for.
    pub fn normalised(&self) -> bool {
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

    /// True when some part needs Π, Ω or M.
    pub fn normalised(&self) -> bool {
        self.trans.normalised() || self.rot.normalised()
    }

    /// True when the reachable flags are computed (returned or used to normalise).
    pub fn needs_reachable(&self, over: NormalizeOver) -> bool {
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
    /// `(len(z), len(roll), len(pitch), len(yaw))`, and `len(l5)` with an l5 axis.
    pub shape: Vec<usize>,
    pub lengths: Option<Vec<f64>>,
    pub reachable: Option<Vec<bool>>,
    pub singular: Option<Vec<bool>>,
    pub trans: PartGrid,
    pub rot: PartGrid,
    /// With [`super::grid::GridOptions::best_l5`]: each pose's best l5 (m),
    /// NaN where none reaches it.
    pub best_l5: Option<Vec<f64>>,
}

/// The per-part field names, in order.
pub const PART_FIELD_NAMES: [&str; 6] = [
    "singular_values",
    "volume",
    "isotropy",
    "volume_norm",
    "isotropy_norm",
    "index",
];

/// The part names of field names (`"trans.index"`).
pub const PART_NAMES: [&str; 2] = ["trans", "rot"];

/// The pose-level field names, in order.
pub const POSE_FIELD_NAMES: [&str; 3] = ["lengths", "reachable", "singular"];

impl PartFields {
    fn flag_mut(&mut self, name: &str) -> Option<&mut bool> {
        Some(match name {
            "singular_values" => &mut self.singular_values,
            "volume" => &mut self.volume,
            "isotropy" => &mut self.isotropy,
            "volume_norm" => &mut self.volume_norm,
            "isotropy_norm" => &mut self.isotropy_norm,
            "index" => &mut self.index,
            _ => return None,
        })
    }
}

impl Fields {
    /// Every field name, in order: the pose-level fields, then
    /// `<part>.<field>` for `trans` and `rot`.
    pub fn names() -> Vec<String> {
        let mut out: Vec<String> = POSE_FIELD_NAMES.iter().map(|s| s.to_string()).collect();
        for part in PART_NAMES {
            out.extend(PART_FIELD_NAMES.iter().map(|f| format!("{part}.{f}")));
        }
        out
    }

    fn flag_mut(&mut self, name: &str) -> Option<&mut bool> {
        match name.split_once('.') {
            None => Some(match name {
                "lengths" => &mut self.lengths,
                "reachable" => &mut self.reachable,
                "singular" => &mut self.singular,
                _ => return None,
            }),
            Some(("trans", field)) => self.trans.flag_mut(field),
            Some(("rot", field)) => self.rot.flag_mut(field),
            Some(_) => None,
        }
    }

    /// The fields named in `names` (see [`Fields::names`]).
    pub fn parse<S: AsRef<str>>(names: &[S]) -> Result<Self> {
        let mut f = Fields::default();
        for name in names {
            let name = name.as_ref();
            match f.flag_mut(name) {
                Some(on) => *on = true,
                None => {
                    return Err(Error::Invalid {
                        argument: "fields",
                        message: format!(
                            "unknown field '{name}'; expected some of {}",
                            Fields::names().join(", ")
                        ),
                    })
                }
            }
        }
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_to_its_own_flag() {
        let names = Fields::names();
        assert_eq!(names.len(), 15);
        for name in &names {
            let one = Fields::parse(&[name]).unwrap();
            assert_ne!(one, Fields::default(), "{name}");
            assert!(one.bytes_per_pose(NormalizeOver::All) > 0, "{name}");
        }
        assert_eq!(Fields::parse(&names).unwrap(), Fields::ALL);
        let e = Fields::parse(&["trans.idx"]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("fields: unknown field 'trans.idx'"),
            "{e}"
        );
        assert!(Fields::parse(&["torque.index"]).is_err());
    }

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
}
