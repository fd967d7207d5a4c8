//! The oscillator's geometry (docs/model.md): four actuators, each from a base
//! point `B_i` (base frame) to a platform point `b_i` (upper-plate frame),
//! with stroke limits and a maximum rate; and, optionally, the fifth
//! actuator l5 that carries the shared base joint E of l1 and l4 along a
//! straight guide, `E(l5) = A + l5·u`.

use nalgebra::Vector3;

use crate::core::error::{Error, Result};

/// Number of actuators of the casing oscillator (l1 … l4, without l5).
pub const ACTUATORS: usize = 4;

/// The actuators whose base joint is E, carried by l5: l1 and l4 (0-based).
pub const ON_L5: [usize; 2] = [0, 3];

/// Largest `|‖u‖ − 1|` accepted for l5's guide direction.
pub const UNIT_TOLERANCE: f64 = 1e-9;

/// Largest distance (m) between the base points of l1 and l4 and the joint
/// E at mid-stroke, `A + l5_mid·u`, in a geometry with an l5.
pub const JOINT_TOLERANCE: f64 = 1e-9;

/// The redundant actuator l5 (docs/model.md): the shared base joint E of l1
/// and l4 slides on a straight guide through the fixed point A of the lower
/// plate, `E(l5) = A + l5·u`. Metres and metres per second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct L5 {
    anchor: Vector3<f64>,
    direction: Vector3<f64>,
    stroke: [f64; 2],
    max_rate: f64,
}

impl L5 {
    /// Builds an l5, checking every value.
    ///
    /// * `anchor`: A in the base frame (m), finite, at most [`MAX_LENGTH`] in magnitude.
    /// * `direction`: u, the guide's direction in the base frame, a unit
    ///   vector (to [`UNIT_TOLERANCE`]); used as given.
    /// * `stroke = [l5_min, l5_max]` (m): finite, `min < max` (either may be
    ///   negative: l5 is a coordinate along the guide).
    /// * `max_rate` (m/s): finite and positive; the weight `w5`.
    pub fn new(
        anchor: [f64; 3],
        direction: [f64; 3],
        stroke: [f64; 2],
        max_rate: f64,
    ) -> Result<Self> {
        check_lengths_of("l5.anchor", &anchor)?;
        check_finite("l5.direction", &direction)?;
        check_lengths_of("l5.stroke", &stroke)?;
        check_finite("l5.max_rate", &[max_rate])?;
        let norm = Vector3::from(direction).norm();
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(Error::Invalid {
                argument: "l5.direction",
                message: format!("must be a unit vector, got norm {norm}"),
            });
        }
        let [lo, hi] = stroke;
        if lo >= hi {
            return Err(Error::Invalid {
                argument: "l5.stroke",
                message: format!("min_length {lo} must be less than max_length {hi}"),
            });
        }
        if max_rate <= 0.0 {
            return Err(Error::Invalid {
                argument: "l5.max_rate",
                message: format!("{max_rate} must be positive"),
            });
        }
        Ok(Self {
            anchor: Vector3::from(anchor),
            direction: Vector3::from(direction),
            stroke,
            max_rate,
        })
    }

    /// The representative l5 of the default geometry: A = (1.5, 0, 0),
    /// u = (0, 0, 1), stroke 0.15 – 0.45 m, 0.05 m/s. At mid-stroke,
    /// E = (1.5, 0, 0.3), the default base point of l1 and l4.
    pub fn default_oscillator() -> Self {
        Self {
            anchor: Vector3::new(1.5, 0.0, 0.0),
            direction: Vector3::new(0.0, 0.0, 1.0),
            stroke: [0.15, 0.45],
            max_rate: 0.05,
        }
    }

    /// A, the fixed point of the guide (m, base frame).
    pub fn anchor(&self) -> &Vector3<f64> {
        &self.anchor
    }

    /// u, the guide's unit direction (base frame).
    pub fn direction(&self) -> &Vector3<f64> {
        &self.direction
    }

    /// `[l5_min, l5_max]` (m).
    pub fn stroke(&self) -> [f64; 2] {
        self.stroke
    }

    /// The maximum rate `w5` (m/s).
    pub fn max_rate(&self) -> f64 {
        self.max_rate
    }

    /// Mid-stroke, `(l5_min + l5_max) / 2`: the paper's choice, and the l5
    /// of every call that does not give one.
    pub fn mid(&self) -> f64 {
        (self.stroke[0] + self.stroke[1]) / 2.0
    }

    /// The joint `E(l5) = A + l5·u` (m, base frame).
    pub fn joint(&self, l5: f64) -> [f64; 3] {
        let (a, u) = (&self.anchor, &self.direction);
        [a.x + l5 * u.x, a.y + l5 * u.y, a.z + l5 * u.z]
    }

    /// True when `l5` lies within its stroke (inclusive).
    pub fn within_stroke(&self, l5: f64) -> bool {
        self.stroke[0] <= l5 && l5 <= self.stroke[1]
    }
}

/// A validated oscillator geometry. Metres and metres per second.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    base: [Vector3<f64>; ACTUATORS],
    platform: [Vector3<f64>; ACTUATORS],
    stroke: [[f64; 2]; ACTUATORS],
    max_rate: [f64; ACTUATORS],
    l5: Option<L5>,
}

impl Geometry {
    /// Builds a geometry, checking every value.
    ///
    /// * `base[i]`, `platform[i]`: `B_i` in the base frame and `b_i` in the
    ///   upper-plate frame (m), finite, at most [`MAX_LENGTH`] in magnitude.
    /// * `stroke[i] = [min_length, max_length]` (m): finite, `0 <= min < max <= MAX_LENGTH`.
    /// * `max_rate[i]` (m/s): finite and positive; the weight `w_i` of the measures.
    pub fn new(
        base: [[f64; 3]; ACTUATORS],
        platform: [[f64; 3]; ACTUATORS],
        stroke: [[f64; 2]; ACTUATORS],
        max_rate: [f64; ACTUATORS],
    ) -> Result<Self> {
        check_lengths_of("base", base.as_flattened())?;
        check_lengths_of("platform", platform.as_flattened())?;
        check_lengths_of("stroke", stroke.as_flattened())?;
        check_finite("max_rate", &max_rate)?;
        for (i, &[lo, hi]) in stroke.iter().enumerate() {
            if lo < 0.0 {
                return Err(geometry_error(
                    "stroke",
                    i,
                    format!("min_length {lo} is negative"),
                ));
            }
            if lo >= hi {
                return Err(geometry_error(
                    "stroke",
                    i,
                    format!("min_length {lo} must be less than max_length {hi}"),
                ));
            }
        }
        for (i, &w) in max_rate.iter().enumerate() {
            if w <= 0.0 {
                return Err(geometry_error(
                    "max_rate",
                    i,
                    format!("{w} must be positive"),
                ));
            }
        }
        Ok(Self {
            base: base.map(Vector3::from),
            platform: platform.map(Vector3::from),
            stroke,
            max_rate,
            l5: None,
        })
    }

    /// The same geometry with l5 carrying the base joint of l1 and l4.
    ///
    /// Their base points must both be the joint at mid-stroke,
    /// `E(l5_mid) = A + l5_mid·u`, to [`JOINT_TOLERANCE`]: they describe the
    /// machine with l5 held at mid-stroke. Every computation of a geometry
    /// with an l5 uses `B_1 = B_4 = E(l5)`, with `l5 = l5_mid` unless given.
    pub fn with_l5(self, l5: L5) -> Result<Self> {
        let e = Vector3::from(l5.joint(l5.mid()));
        for i in ON_L5 {
            let gap = (self.base[i] - e).norm();
            if gap > JOINT_TOLERANCE {
                return Err(geometry_error(
                    "base",
                    i,
                    format!(
                        "with an l5, the base point of l{} is the joint E at mid-stroke, \
                         A + l5_mid*u = [{}, {}, {}]; got [{}, {}, {}], {gap:.3e} m away",
                        i + 1,
                        e.x,
                        e.y,
                        e.z,
                        self.base[i].x,
                        self.base[i].y,
                        self.base[i].z
                    ),
                ));
            }
        }
        Ok(Self {
            l5: Some(l5),
            ..self
        })
    }

    /// The representative default geometry (docs/model.md), sized for casings of about
    /// 1.5–2 m. Its default workspace is [`DEFAULT_AXES`].
    pub fn default_oscillator() -> Self {
        Self {
            base: [
                Vector3::new(1.5, 0.0, 0.3),
                Vector3::new(0.0, 1.1, 0.0),
                Vector3::new(0.0, -1.1, 0.0),
                Vector3::new(1.5, 0.0, 0.3),
            ],
            platform: [
                Vector3::new(0.9, 0.6, 0.0),
                Vector3::new(0.0, 1.1, 0.0),
                Vector3::new(0.0, -1.1, 0.0),
                Vector3::new(0.9, -0.6, 0.0),
            ],
            stroke: [[0.65, 1.45], [0.45, 1.15], [0.45, 1.15], [0.65, 1.45]],
            max_rate: [0.10; ACTUATORS],
            l5: Some(L5::default_oscillator()),
        }
    }

    /// The redundant actuator l5, if the geometry has one.
    pub fn l5(&self) -> Option<&L5> {
        self.l5.as_ref()
    }

    /// The l5 of a call that gives none: mid-stroke, or 0 (unused) without an l5.
    pub fn default_l5(&self) -> f64 {
        self.l5.map_or(0.0, |j| j.mid())
    }

    /// Base points `B_i` in the base frame (m).
    pub fn base(&self) -> &[Vector3<f64>; ACTUATORS] {
        &self.base
    }

    /// Platform points `b_i` in the upper-plate frame (m).
    pub fn platform(&self) -> &[Vector3<f64>; ACTUATORS] {
        &self.platform
    }

    /// Stroke limits `[min_length, max_length]` per actuator (m).
    pub fn stroke(&self) -> &[[f64; 2]; ACTUATORS] {
        &self.stroke
    }

    /// Maximum actuator rates, the weights `w_i` (m/s).
    pub fn max_rate(&self) -> &[f64; ACTUATORS] {
        &self.max_rate
    }

    /// True when every length lies within its stroke limits (inclusive).
    pub fn within_stroke(&self, lengths: &[f64; ACTUATORS]) -> bool {
        lengths
            .iter()
            .zip(&self.stroke)
            .all(|(&l, &[lo, hi])| lo <= l && l <= hi)
    }

    /// [`Self::within_stroke`], and `l5` within l5's stroke where there is one.
    pub fn within_strokes(&self, lengths: &[f64; ACTUATORS], l5: f64) -> bool {
        self.within_stroke(lengths) && self.l5.is_none_or(|j| j.within_stroke(l5))
    }
}

/// One axis of a grid given as `count` evenly spaced values from `start` to
/// `stop` (both included) in `unit`: `"m"` for z, `"deg"` for the angles
/// (the command line's units; the API takes radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisSpan {
    /// `"z"`, `"roll"`, `"pitch"` or `"yaw"`.
    pub name: &'static str,
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values.
    pub count: usize,
    /// `"m"` or `"deg"`.
    pub unit: &'static str,
}

/// The default workspace (docs/model.md) as grid axes, in the order of the
/// grid's dimensions: z in [0.6, 1.0] m (9 values), roll and pitch in
/// [−10°, 10°] (21 values), yaw in [−15°, 15°] (31 values).
pub const DEFAULT_AXES: [AxisSpan; 4] = [
    AxisSpan {
        name: "z",
        start: 0.6,
        stop: 1.0,
        count: 9,
        unit: "m",
    },
    AxisSpan {
        name: "roll",
        start: -10.0,
        stop: 10.0,
        count: 21,
        unit: "deg",
    },
    AxisSpan {
        name: "pitch",
        start: -10.0,
        stop: 10.0,
        count: 21,
        unit: "deg",
    },
    AxisSpan {
        name: "yaw",
        start: -15.0,
        stop: 15.0,
        count: 31,
        unit: "deg",
    },
];

/// The neutral pose `(z, roll, pitch, yaw) = (0.8, 0, 0, 0)`: the middle of
/// the default workspace.
pub const NEUTRAL_POSE: [f64; 4] = [0.8, 0.0, 0.0, 0.0];

fn geometry_error(field: &'static str, actuator: usize, message: String) -> Error {
    Error::Geometry {
        field,
        actuator,
        message,
    }
}

/// Largest magnitude (m) of a length-valued input: geometry coordinates and
/// strokes, the pose's `z`, l5, measured lengths (docs/model.md, "Range of
/// magnitudes"). Within it no intermediate of the kinematics, of `J_ω`'s
/// inverse (entries up to about `MAX_LENGTH²`, determinant up to about its
/// eighth power) or of the leg lengths overflows or loses precision.
pub const MAX_LENGTH: f64 = 1e30;

/// Checks one length-valued input (m): finite and `|v| <= MAX_LENGTH`.
/// `index` is its flat element index in `argument`.
pub fn check_length(argument: &'static str, index: usize, v: f64) -> Result<f64> {
    if !v.is_finite() {
        Err(Error::NonFinite {
            argument,
            index,
            value: v,
        })
    } else if v.abs() > MAX_LENGTH {
        Err(Error::OutOfRange {
            argument,
            index,
            value: v,
            limit: MAX_LENGTH,
        })
    } else {
        Ok(v)
    }
}

/// [`check_length`] for every value of `values`.
fn check_lengths_of(argument: &'static str, values: &[f64]) -> Result<()> {
    for (index, &v) in values.iter().enumerate() {
        check_length(argument, index, v)?;
    }
    Ok(())
}

fn check_finite(argument: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            argument,
            index,
            value: values[index],
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Arrays = ([[f64; 3]; 4], [[f64; 3]; 4], [[f64; 2]; 4], [f64; 4]);

    fn default_arrays() -> Arrays {
        let g = Geometry::default_oscillator();
        assert!(g.l5().is_some());
        (
            g.base().map(|v| [v.x, v.y, v.z]),
            g.platform().map(|v| [v.x, v.y, v.z]),
            *g.stroke(),
            *g.max_rate(),
        )
    }

    #[test]
    fn default_passes_its_own_validation() {
        let (b, p, s, w) = default_arrays();
        let l5 = L5::new([1.5, 0.0, 0.0], [0.0, 0.0, 1.0], [0.15, 0.45], 0.05).unwrap();
        assert_eq!(
            Geometry::new(b, p, s, w).and_then(|g| g.with_l5(l5)),
            Ok(Geometry::default_oscillator())
        );
        // Mid-stroke reproduces the fixed joint bit for bit.
        let e = l5.joint(l5.mid());
        assert_eq!(l5.mid(), 0.3);
        assert_eq!(e, b[0]);
        assert_eq!(e, b[3]);
    }

    #[test]
    fn bad_l5_values_name_the_field() {
        let bad = [
            L5::new([1.5, 0.0, f64::NAN], [0.0, 0.0, 1.0], [0.1, 0.5], 0.05),
            L5::new([1.5, 0.0, 0.0], [0.0, 0.0, 1.1], [0.1, 0.5], 0.05),
            L5::new([1.5, 0.0, 0.0], [0.0, 0.0, 1.0], [0.5, 0.5], 0.05),
            L5::new([1.5, 0.0, 0.0], [0.0, 0.0, 1.0], [0.1, 0.5], -1.0),
        ];
        let names: Vec<String> = bad
            .into_iter()
            .map(|r| r.unwrap_err().to_string())
            .collect();
        assert!(names[0].starts_with("l5.anchor[2] is NaN"), "{}", names[0]);
        assert!(
            names[1].starts_with("l5.direction: must be a unit vector"),
            "{}",
            names[1]
        );
        assert!(
            names[2].starts_with("l5.stroke: min_length"),
            "{}",
            names[2]
        );
        assert!(
            names[3].starts_with("l5.max_rate: -1 must be positive"),
            "{}",
            names[3]
        );
        // B_1 away from E(mid) is refused, naming the actuator.
        let (b, p, s, w) = default_arrays();
        let moved = L5::new([1.5, 0.0, 0.0], [0.0, 0.0, 1.0], [0.15, 0.55], 0.05).unwrap();
        let e = Geometry::new(b, p, s, w)
            .unwrap()
            .with_l5(moved)
            .unwrap_err();
        assert!(matches!(
            e,
            Error::Geometry {
                field: "base",
                actuator: 0,
                ..
            }
        ));
    }

    /// The joint check is inclusive: a base point exactly
    /// [`JOINT_TOLERANCE`] from `E(l5_mid)` is accepted, the next double
    /// away refused. (The default's `B_1` is `E(0.3) = [1.5, 0, 0.3]`; a
    /// shift along y from 0 is exact, and `√(t²) = t` in doubles.)
    #[test]
    fn a_base_point_exactly_the_tolerance_away_is_on_the_joint() {
        let l5 = *Geometry::default_oscillator().l5().unwrap();
        for (shift, ok) in [
            (JOINT_TOLERANCE, true),
            (f64::from_bits(JOINT_TOLERANCE.to_bits() + 1), false),
        ] {
            for i in [0, 3] {
                let (mut b, p, s, w) = default_arrays();
                b[i][1] = shift;
                let got = Geometry::new(b, p, s, w).unwrap().with_l5(l5);
                assert_eq!(got.is_ok(), ok, "actuator {i}, shift {shift:e}");
            }
        }
    }

    #[test]
    fn bad_values_name_field_and_actuator() {
        let (b, p, mut s, w) = default_arrays();
        s[2] = [1.0, 1.0];
        match Geometry::new(b, p, s, w) {
            Err(Error::Geometry {
                field, actuator, ..
            }) => assert_eq!((field, actuator), ("stroke", 2)),
            other => panic!("unexpected {other:?}"),
        }
        let (mut b, p, s, w) = default_arrays();
        b[1][2] = f64::NAN;
        match Geometry::new(b, p, s, w) {
            Err(Error::NonFinite {
                argument, index, ..
            }) => assert_eq!((argument, index), ("base", 5)),
            other => panic!("unexpected {other:?}"),
        }
        let (b, p, s, mut w) = default_arrays();
        w[3] = 0.0;
        assert!(matches!(
            Geometry::new(b, p, s, w),
            Err(Error::Geometry {
                field: "max_rate",
                actuator: 3,
                ..
            })
        ));
    }
}
