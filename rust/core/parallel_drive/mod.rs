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
pub mod design;
pub mod params;
pub mod six_axis;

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
mod tests;
