//! A machine's constants as the kernels read them, sized by the number of
//! legs `N` at compile time: the joints (guided legs' base joints at their
//! guide's position), strokes, the weights of the inputs (legs, then any
//! guide that is an input) and the guides' input columns.

use super::model::{Guide, Leg};
use crate::core::error::{Error, Result};
use crate::core::numerics::linalg::pow2_scale;

/// Weights within `[RATE_MIN, RATE_MAX)` are used as given (as the
/// oscillator's); otherwise all are divided by a power of two.
const RATE_MIN: f64 = 1.0 / (1u64 << 50) as f64;
const RATE_MAX: f64 = (1u64 << 50) as f64;

/// A guide as an input: its direction and the legs it carries.
#[derive(Debug, Clone, Copy)]
pub struct GuideInput<const N: usize> {
    /// Unit direction `u`.
    pub direction: [f64; 3],
    /// Which legs ride on it.
    pub carries: [bool; N],
}

/// A guide as the kernels read it when its position varies per pose.
#[derive(Debug, Clone, Copy)]
pub struct GuideLine<const N: usize> {
    /// `A` (m).
    pub anchor: [f64; 3],
    /// Unit direction `u`.
    pub direction: [f64; 3],
    /// `[s_min, s_max]` (m).
    pub stroke: [f64; 2],
    /// Which legs ride on it.
    pub carries: [bool; N],
}

/// The kernels' constants of an `N`-legged machine.
#[derive(Debug, Clone)]
pub struct Frame<const N: usize> {
    /// Base joints (m), guided ones at their guide's position.
    pub base: [[f64; 3]; N],
    /// Platform joints (m, platform frame).
    pub platform: [[f64; 3]; N],
    /// Strokes `[min, max]` (m).
    pub stroke: [[f64; 2]; N],
    /// The weights of the inputs divided by `rate_factor`: the legs' rates,
    /// then the input guides' (m/s).
    pub weights: Vec<f64>,
    /// A power of two: the true weights are `rate_factor · weights`.
    pub rate_factor: f64,
    /// The guides that are inputs (columns `N..` of `J_a`).
    pub inputs: Vec<GuideInput<N>>,
    /// Every guide, for kernels given its position per pose.
    pub guides: Vec<GuideLine<N>>,
}

impl<const N: usize> Frame<N> {
    /// The frame of `legs` (exactly `N`) and `guides`; the first
    /// `input_guides` guides are inputs.
    pub fn new(legs: &[Leg], guides: &[Guide], input_guides: usize) -> Result<Self> {
        if legs.len() != N {
            return Err(Error::Invalid {
                argument: "legs",
                message: format!("{} legs, expected {N}", legs.len()),
            });
        }
        let mut base = [[0.0; 3]; N];
        let mut platform = base;
        let mut stroke = [[0.0; 2]; N];
        let mut weights = Vec::with_capacity(N + input_guides);
        for (i, leg) in legs.iter().enumerate() {
            base[i] = leg.base;
            platform[i] = leg.platform;
            stroke[i] = leg.stroke;
            weights.push(leg.max_rate);
        }
        let mut inputs = Vec::new();
        let mut lines = Vec::with_capacity(guides.len());
        for (j, g) in guides.iter().enumerate() {
            let joint = g.joint(g.position);
            let mut carries = [false; N];
            for &i in &g.legs {
                if let Some(b) = base.get_mut(i) {
                    *b = joint;
                    carries[i] = true;
                }
            }
            lines.push(GuideLine {
                anchor: g.anchor,
                direction: g.direction,
                stroke: g.stroke,
                carries,
            });
            if j < input_guides {
                inputs.push(GuideInput {
                    direction: g.direction,
                    carries,
                });
                weights.push(g.max_rate);
            }
        }
        // As the oscillator: the scale is chosen over every rate, guides
        // held fixed included.
        let largest = guides
            .iter()
            .map(|g| g.max_rate)
            .fold(0.0, f64::max)
            .max(legs.iter().map(|l| l.max_rate).fold(0.0, f64::max));
        let mut rate_factor = 1.0;
        if !(RATE_MIN..RATE_MAX).contains(&largest) {
            let (up, down) = pow2_scale(largest);
            for w in weights.iter_mut() {
                *w *= up;
            }
            rate_factor = down;
        }
        Ok(Self {
            base,
            platform,
            stroke,
            weights,
            rate_factor,
            inputs,
            guides: lines,
        })
    }
}
