//! The parts of a linear-actuator parallel machine (docs/model.md, "One
//! model for linear-actuator machines"): legs from a base joint to a
//! platform joint, and guides that carry base joints along a line.
//! Everything here is validated once, when a machine is built.

use crate::core::error::{Error, Result};

/// Lengths beyond this (m) are refused: the Jacobians' products of up to
/// six lengths would overflow (as the oscillator's range of magnitudes).
pub const MAX_COORDINATE: f64 = 1e30;

/// Two directions are taken as unit vectors after normalising; a direction
/// shorter than this is refused.
pub const MIN_DIRECTION: f64 = 1e-12;

/// One leg: a linear actuator from base joint `B` (base frame) to platform
/// joint `b` (platform frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// `B_i` (m, base frame). For a leg carried by a guide, the joint
    /// is the guide's `A + s·u` instead.
    pub base: [f64; 3],
    /// `b_i` (m, platform frame).
    pub platform: [f64; 3],
    /// `[min_length, max_length]` (m), `0 <= min < max`.
    pub stroke: [f64; 2],
    /// The largest rate `w_i` (m/s), the weight of the measures.
    pub max_rate: f64,
}

/// A guide: base joints of some legs ride on the line `B(s) = A + s·u`.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// `A` (m, base frame).
    pub anchor: [f64; 3],
    /// `u`, normalised on construction.
    pub direction: [f64; 3],
    /// `[s_min, s_max]` (m), `min < max`.
    pub stroke: [f64; 2],
    /// The largest rate of `s` (m/s): its weight when it is an input.
    pub max_rate: f64,
    /// The legs it carries (0-based indices).
    pub legs: Vec<usize>,
    /// Where it is held when it is not an input (m, within its stroke;
    /// mid-stroke by default).
    pub position: f64,
}

impl Guide {
    /// The joint `A + s·u` (m).
    pub fn joint(&self, s: f64) -> [f64; 3] {
        let (a, u) = (self.anchor, self.direction);
        [a[0] + s * u[0], a[1] + s * u[1], a[2] + s * u[2]]
    }
}

fn bad(field: &'static str, actuator: usize, message: String) -> Error {
    Error::Geometry {
        field,
        actuator,
        message,
    }
}

fn check_point(field: &'static str, i: usize, p: &[f64; 3]) -> Result<()> {
    for &v in p {
        if !v.is_finite() || v.abs() > MAX_COORDINATE {
            return Err(bad(
                field,
                i,
                format!("{p:?} must be finite, each at most {MAX_COORDINATE:e} m in magnitude"),
            ));
        }
    }
    Ok(())
}

fn check_stroke(field: &'static str, i: usize, s: [f64; 2], nonnegative: bool) -> Result<()> {
    let [lo, hi] = s;
    let finite = lo.is_finite() && hi.is_finite() && hi.abs() <= MAX_COORDINATE;
    if !finite || lo >= hi || (nonnegative && lo < 0.0) {
        let floor = if nonnegative { "0 <= " } else { "" };
        return Err(bad(
            field,
            i,
            format!("{s:?} must be finite with {floor}min < max"),
        ));
    }
    Ok(())
}

fn check_rate(field: &'static str, i: usize, w: f64) -> Result<()> {
    if !(w.is_finite() && w > 0.0) {
        return Err(bad(field, i, format!("{w} must be finite and positive")));
    }
    Ok(())
}

/// Checks a leg (`i` names it in errors: `leg.base[2]: ...`).
pub fn check_leg(i: usize, leg: &Leg) -> Result<()> {
    check_point("leg.base", i, &leg.base)?;
    check_point("leg.platform", i, &leg.platform)?;
    check_stroke("leg.stroke", i, leg.stroke, true)?;
    check_rate("leg.max_rate", i, leg.max_rate)
}

/// `v / |v|`, or an error naming `field` where `v` is (nearly) zero.
pub fn unit(field: &'static str, i: usize, v: [f64; 3]) -> Result<[f64; 3]> {
    check_point(field, i, &v)?;
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if norm.is_nan() || norm < MIN_DIRECTION || !norm.is_finite() {
        return Err(bad(field, i, format!("{v:?} must be a non-zero direction")));
    }
    Ok([v[0] / norm, v[1] / norm, v[2] / norm])
}

/// Checks the guides against `legs` legs and normalises their directions:
/// each carried leg exists and rides on one guide only, and each guide's
/// position lies within its stroke.
pub fn check_guides(guides: &mut [Guide], legs: usize) -> Result<()> {
    let mut carried = vec![false; legs];
    for (j, g) in guides.iter_mut().enumerate() {
        check_point("guide.anchor", j, &g.anchor)?;
        g.direction = unit("guide.direction", j, g.direction)?;
        check_stroke("guide.stroke", j, g.stroke, false)?;
        check_rate("guide.max_rate", j, g.max_rate)?;
        if g.legs.is_empty() {
            return Err(bad("guide.legs", j, "must name at least one leg".into()));
        }
        for &i in &g.legs {
            if i >= legs {
                return Err(bad(
                    "guide.legs",
                    j,
                    format!("leg {} does not exist (the machine has {legs})", i + 1),
                ));
            }
            if carried[i] {
                return Err(bad(
                    "guide.legs",
                    j,
                    format!("leg {} already rides on a guide", i + 1),
                ));
            }
            carried[i] = true;
        }
        let [lo, hi] = g.stroke;
        if !(g.position.is_finite() && lo <= g.position && g.position <= hi) {
            return Err(bad(
                "guide.position",
                j,
                format!("{} must lie within the stroke {:?}", g.position, g.stroke),
            ));
        }
    }
    Ok(())
}
