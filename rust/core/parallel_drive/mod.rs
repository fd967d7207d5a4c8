//! The parallel-drive arm of Choi, Lee and Jeong (1989), docs/parallel_drive.md:
//! dynamics of the 3-DOF arm ([`arm3`], closed form) and of the six-axis
//! arm ([`six_axis`], summed over link Jacobians, with exact derivatives from
//! dual numbers) from their link kinematics; the paper's linearising
//! design conditions ([`design`]); validated link tables ([`params`]); and
//! batched parallel evaluation ([`batch`], with the SIMD-friendly
//! `sin_cos` of [`crate::core::numerics::trig`]).
//!
//! Uses [`crate::core::numerics`] and [`crate::core::batch`]; knows no
//! other machine.
//!
//! Joint angles are those of docs/parallel_drive.md: in the arm plane (radial, height),
//! `u2 = (sin q2, cos q2)`, `u3 = (cos q3, sin q3)`. The paper's θ3 is
//! `π − q3`: the substitution turns its energies (6), (7), (A1), (A2) into
//! this convention, and since `dθ3/dq3 = −1` it flips the sign of every
//! term odd in θ3 — its coupling `A S_{2−3} θ̇2 θ̇3` becomes
//! `A sin(q2 + q3) q̇2 q̇3`, its `2A S2 C3` in (10) becomes
//! `−2A sin q2 cos q3`.

pub mod arm3;
pub mod batch;
pub mod control;
pub mod design;
pub mod forward;
pub mod hermite;
pub mod params;
pub mod rk4;
pub mod simulate;
pub mod six_axis;
pub mod trajectories;
pub mod wide;

pub use arm3::Arm3;
pub use params::{Link, Params, STANDARD_GRAVITY};
pub use six_axis::SixAxisArm;

/// Table 1 of the paper, links 2–5: `[I_a, I_t1, I_t2, m, rho, a]` in
/// kg·m², kg·m², kg·m², kg, m, m. Moments of links 2 and 3 are about O.
pub const TABLE1: [[f64; 6]; 4] = [
    [7.21, 5.04, 2.62, 50.0, -0.24, 0.55],
    [0.82, 0.61, 0.75, 15.0, -0.14, 0.35],
    [2.45, 0.61, 0.39, 6.0, 0.0, 0.55],
    [2.90, 4.69, 2.24, 22.0, 0.0, 0.80],
];

/// The nearest realisable arm to Table 1 that the paper's conditions
/// linearise, links 2–5 as in [`TABLE1`]: what
/// `casing.parallel_drive.design_arm(ParallelDriveArm.table1())` returns
/// with its defaults (masses and lengths kept; the moments and centres of
/// mass moved the least, in squared relative change, such that (9), (11),
/// (12), (14), (15) hold and every link obeys the rigid-body triangle
/// inequalities about its centre of mass), computed once with SciPy 1.17's
/// SLSQP and frozen here at full precision so that the conditions hold to
/// rounding. docs/parallel_drive.md lists how far each entry moved.
pub const TABLE1_REALISABLE: [[f64; 6]; 4] = [
    [
        8.686819025792614,
        11.501108623980569,
        2.8142895981879548,
        50.0,
        -0.23724626859817857,
        0.55,
    ],
    [
        0.7644511476140592,
        0.6437346947236935,
        0.7964697169586128,
        15.0,
        -0.15008367267053038,
        0.35,
    ],
    [
        1.2132255829058058,
        0.7918863899956179,
        0.4213391929101878,
        6.0,
        -0.039614428348512254,
        0.55,
    ],
    [
        2.9676791554911257,
        4.69,
        2.1996206724070975,
        22.0,
        -0.006875231366270721,
        0.8,
    ],
];

/// Table 1 gives no `I1a`. This value (kg·m²) is a solid cylinder of
/// 40 kg and 0.3 m radius about its axis (½·40·0.3²): a turret sized to the
/// 93 kg of links 2–5. It only adds to D11.
pub const TABLE1_I1A: f64 = 1.8;

/// The arm of Table 1 with [`TABLE1_I1A`] and standard gravity.
pub fn table1() -> Arm3 {
    Arm3::new(Params {
        i1a: TABLE1_I1A,
        g: STANDARD_GRAVITY,
        links: TABLE1.map(Link::from_row),
    })
}

#[cfg(test)]
mod motion_tests;
#[cfg(test)]
mod tests;
