//! The oscillator's geometry (docs/model.md): four actuators, each from a base
//! point `B_i` (base frame) to a platform point `b_i` (upper-plate frame),
//! with stroke limits and a maximum rate.

use nalgebra::Vector3;

use crate::core::error::{Error, Result};

/// Number of actuators of the casing oscillator.
pub const ACTUATORS: usize = 4;

/// A validated oscillator geometry. Metres and metres per second.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    base: [Vector3<f64>; ACTUATORS],
    platform: [Vector3<f64>; ACTUATORS],
    stroke: [[f64; 2]; ACTUATORS],
    max_rate: [f64; ACTUATORS],
}

impl Geometry {
    /// Builds a geometry, checking every value.
    ///
    /// * `base[i]`, `platform[i]`: `B_i` in the base frame and `b_i` in the
    ///   upper-plate frame (m), finite.
    /// * `stroke[i] = [min_length, max_length]` (m): finite, `0 <= min < max`.
    /// * `max_rate[i]` (m/s): finite and positive; the weight `w_i` of the measures.
    pub fn new(
        base: [[f64; 3]; ACTUATORS],
        platform: [[f64; 3]; ACTUATORS],
        stroke: [[f64; 2]; ACTUATORS],
        max_rate: [f64; ACTUATORS],
    ) -> Result<Self> {
        check_finite("base", base.as_flattened())?;
        check_finite("platform", platform.as_flattened())?;
        check_finite("stroke", stroke.as_flattened())?;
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
        }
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
        assert_eq!(
            Geometry::new(b, p, s, w),
            Ok(Geometry::default_oscillator())
        );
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
