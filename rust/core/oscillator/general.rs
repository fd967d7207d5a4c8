//! The oscillator as a machine of the general model (task "casing line"):
//! its legs and its l5 as a guide, the kernels' frame, and its per-pose
//! kernel run by the general one ([`mechanism::kernel`]), so that every
//! batch, grid and sweep of the oscillator computes its measures there.
//!
//! [`mechanism::kernel`]: crate::core::mechanism::kernel

use nalgebra::{Matrix3x4, Matrix3x5, Matrix4, Matrix4x5, Matrix4x6, Matrix6x4};

use super::geometry::{Geometry, ACTUATORS, ON_L5};
use super::kernel_types::{Constraint, Jacobians};
use super::kernel_types::{Inputs, PartMeasures, PoseMeasures};
use super::pose::Trig;
use crate::core::error::Result;
use crate::core::mechanism::frame::Frame;
use crate::core::mechanism::kernel::{
    ellipsoid_of, jacobians_of, measures_of, state_of, weighted_from, Joints, PoseJacobians,
};
use crate::core::mechanism::place::Coords;
use crate::core::mechanism::tasks::casing_line::{CasingLine, LineModel};
use crate::core::mechanism::{Guide, Kind, Leg, Machine};
use crate::core::numerics::real::{Lanes, Pack};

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

/// One pose in one lane.
type One = Lanes<1>;

fn one_trig(t: &Trig<f64>) -> Trig<One> {
    Trig {
        z: Lanes([t.z]),
        sr: Lanes([t.sr]),
        cr: Lanes([t.cr]),
        sp: Lanes([t.sp]),
        cp: Lanes([t.cp]),
        sy: Lanes([t.sy]),
        cy: Lanes([t.cy]),
    }
}

fn first_part(p: &PartMeasures<One>) -> PartMeasures<f64> {
    PartMeasures {
        singular_values: p.singular_values.map(|x| x.0[0]),
        volume: p.volume.0[0],
        isotropy: p.isotropy.0[0],
    }
}

/// [`pose_measures`] at one pose (checked), with `inputs`' frame.
pub fn one_pose_measures(
    geo: &Geometry,
    t: &Trig<f64>,
    l5: f64,
    constraint: Constraint,
    inputs: Inputs,
) -> Result<PoseMeasures<f64>> {
    let frame = frame(geo, inputs)?;
    let line = line(constraint);
    let (t, l5) = (one_trig(t), Lanes([l5]));
    let m = match inputs {
        Inputs::FixedL5 => pose_measures::<One, 4>(&frame, &line, &t, l5),
        Inputs::WithL5 => pose_measures::<One, 5>(&frame, &line, &t, l5),
    };
    Ok(PoseMeasures {
        lengths: m.lengths.map(|x| x.0[0]),
        reachable: One::mask_lane(m.reachable, 0),
        singular: One::mask_lane(m.singular, 0),
        zero_length: One::mask_lane(m.zero_length, 0),
        trans: first_part(&m.trans),
        rot: first_part(&m.rot),
    })
}

/// One part's ellipsoid at one pose (checked) with `C` inputs (`frame`
/// with l5's rate as an input for 5): the leg lengths, the centre C (m),
/// the semi-axes and their directions (columns), and whether the pose is
/// singular.
pub struct OneEllipsoid {
    pub lengths: [f64; ACTUATORS],
    pub centre: [f64; 3],
    pub semi_axes: [f64; 3],
    pub directions: [[f64; 3]; 3],
    pub singular: bool,
}

/// [`OneEllipsoid`] of `rot` (else trans) at one pose.
pub fn one_ellipsoid<const C: usize>(
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    t: &Trig<f64>,
    l5: f64,
    rot: bool,
) -> OneEllipsoid {
    let joints = joints(frame, Lanes([l5]));
    let st = state_of(frame, line, &coords(&one_trig(t)), &joints);
    let w = weighted_from::<One, ACTUATORS, C, _>(frame, line, &st);
    let (axes, dirs) = ellipsoid_of(frame, &w, rot);
    OneEllipsoid {
        lengths: st.legs.length.map(|x| x.0[0]),
        centre: st.pl.p.map(|x| x.0[0]),
        semi_axes: axes.map(|x| x.0[0]),
        directions: dirs.map(|row| row.map(|x| x.0[0])),
        singular: One::mask_lane(st.singular, 0),
    }
}

/// The frame of [`one_jacobians`]: l5's rate an input where the geometry
/// has an l5 (for `J_v5`, `J_T5`, `J_R5`).
pub fn jacobian_frame(geo: &Geometry) -> Result<Frame<ACTUATORS>> {
    frame(
        geo,
        if geo.l5().is_some() {
            Inputs::WithL5
        } else {
            Inputs::FixedL5
        },
    )
}

/// Every Jacobian at one (checked) pose with l5 at `l5`, by the general
/// kernel, `frame` from [`jacobian_frame`]; the five-input ones where the
/// geometry has an l5 (their first four columns are the four-input ones,
/// bitwise).
pub fn one_jacobians(
    geo: &Geometry,
    frame: &Frame<ACTUATORS>,
    line: &CasingLine,
    t: &Trig<f64>,
    l5: f64,
) -> Jacobians {
    let (c, joints) = (coords(&one_trig(t)), joints(frame, Lanes([l5])));
    if geo.l5().is_some() {
        let j = jacobians_of::<One, ACTUATORS, 5, _>(frame, line, &c, &joints);
        let mut out = four_of(&j);
        out.j_v5 = Some(Matrix4x5::from_fn(|r, c| j.j_v[r][c].0[0]));
        out.j_t5 = Some(Matrix3x5::from_fn(|r, c| j.j_t[r][c].0[0]));
        out.j_r5 = Some(Matrix3x5::from_fn(|r, c| j.j_r[r][c].0[0]));
        out
    } else {
        four_of(&jacobians_of::<One, ACTUATORS, 4, _>(
            frame, line, &c, &joints,
        ))
    }
}

/// The four-input Jacobians of `j` (its first four columns).
fn four_of<const C: usize>(j: &PoseJacobians<One, ACTUATORS, C>) -> Jacobians {
    Jacobians {
        j_b: Matrix4x6::from_fn(|r, c| j.j_b[r][c].0[0]),
        g: Matrix6x4::from_fn(|r, c| j.g[r][c].0[0]),
        j_omega: Matrix4::from_fn(|r, c| j.j_omega[r][c].0[0]),
        j_v: Matrix4::from_fn(|r, c| j.j_v[r][c].0[0]),
        j_t: Matrix3x4::from_fn(|r, c| j.j_t[r][c].0[0]),
        j_r: Matrix3x4::from_fn(|r, c| j.j_r[r][c].0[0]),
        lengths: j.lengths.map(|x| x.0[0]),
        rcond: j.rcond.0[0],
        singular: One::mask_lane(j.singular, 0),
        j_v5: None,
        j_t5: None,
        j_r5: None,
    }
}
