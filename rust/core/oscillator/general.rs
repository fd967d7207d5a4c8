//! The oscillator as a machine of the general model (task "casing line"):
//! its legs and its l5 as a guide, the kernels' frame, and its per-pose
//! kernel run by the general one ([`mechanism::kernel`]), with l5 given per
//! pose. The tests check it against this module's own kernel bit for bit
//! on every instruction-set path; the oscillator's calls still use their
//! own kernel until the general one is measured at its speed
//! (BENCHMARKS.md).
//!
//! [`mechanism::kernel`]: crate::core::mechanism::kernel

use super::geometry::{Geometry, ACTUATORS, ON_L5};
use super::jacobian::Constraint;
use super::measures::{Inputs, PoseMeasures};
use super::pose::Trig;
use crate::core::error::Result;
use crate::core::mechanism::frame::Frame;
use crate::core::mechanism::kernel::{measures_of, Joints};
use crate::core::mechanism::place::Coords;
use crate::core::mechanism::tasks::casing_line::{CasingLine, LineModel};
use crate::core::mechanism::{Guide, Kind, Leg, Machine};
use crate::core::numerics::real::Pack;

/// The oscillator's four legs.
pub fn legs(geo: &Geometry) -> Vec<Leg> {
    (0..ACTUATORS)
        .map(|i| Leg {
            base: geo.base()[i].into(),
            platform: geo.platform()[i].into(),
            stroke: geo.stroke()[i],
            max_rate: geo.max_rate()[i],
        })
        .collect()
}

/// Its l5 (if it has one) as a guide carrying l1 and l4, held at `l5`.
pub fn guides(geo: &Geometry, l5: f64) -> Vec<Guide> {
    geo.l5()
        .map(|j| Guide {
            anchor: (*j.anchor()).into(),
            direction: (*j.direction()).into(),
            stroke: j.stroke(),
            max_rate: j.max_rate(),
            legs: ON_L5.to_vec(),
            position: l5,
        })
        .into_iter()
        .collect()
}

/// The oscillator as a [`Machine`], l5 held at `l5`.
pub fn machine(geo: &Geometry, l5: f64) -> Result<Machine> {
    Machine::new(Kind::CasingOscillator, legs(geo), guides(geo, l5), vec![])
}

/// The kernels' frame: l5 at mid-stroke (each pose gives its own, see
/// [`joints`]), its rate an input with [`Inputs::WithL5`].
pub fn frame(geo: &Geometry, inputs: Inputs) -> Result<Frame<ACTUATORS>> {
    let input_guides = usize::from(inputs == Inputs::WithL5 && geo.l5().is_some());
    Frame::new(&legs(geo), &guides(geo, geo.default_l5()), input_guides)
}

/// The casing line in the constraint's model.
pub fn line(constraint: Constraint) -> CasingLine {
    CasingLine {
        model: match constraint {
            Constraint::Exact => LineModel::Exact,
            Constraint::Paper => LineModel::Paper,
        },
    }
}

/// A pose's task coordinates as the casing line reads them (`z` and the
/// angles' sines and cosines; the angles themselves are not needed).
#[inline(always)]
pub fn coords<P: Pack>(t: &Trig<P>) -> Coords<P, 4> {
    Coords {
        value: [t.z; 4],
        sin: [P::splat(0.0), t.sr, t.sp, t.sy],
        cos: [P::splat(1.0), t.cr, t.cp, t.cy],
    }
}

/// The base joints with l5 at `l5` (per pose), and l5 within its stroke.
#[inline(always)]
pub fn joints<P: Pack>(frame: &Frame<ACTUATORS>, l5: P) -> Joints<P, ACTUATORS> {
    Joints::with_guide(frame, 0, l5)
}

/// The per-pose kernel: lengths, flags and both parts' measures with `C`
/// inputs (4: l5 fixed; 5: with l5's rate, whose `frame` must have it as
/// an input) and l5 at `l5`, by the general kernel.
#[inline(always)]
pub fn pose_measures<P: Pack, const C: usize>(
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    t: &Trig<P>,
    l5: P,
) -> PoseMeasures<P> {
    let m = measures_of::<P, ACTUATORS, C, _>(frame, line, &coords(t), &joints(frame, l5));
    PoseMeasures {
        lengths: m.lengths,
        reachable: m.reachable,
        singular: m.singular,
        zero_length: m.zero_length,
        trans: m.trans,
        rot: m.rot,
    }
}
