//! The casing oscillator (docs/model.md): four actuators between a base
//! plate and an upper plate that carries the casing, with the pose
//! `(z, roll, pitch, yaw)`.
//!
//! - [`geometry`], [`pose`]: the machine (with its optional fifth actuator
//!   l5) and its poses (and the defaults);
//! - [`kinematics`]: rotation, leg vectors, inverse kinematics;
//! - [`jacobian`]: `G`, `J_ω`, `J_v`, `J_T`, `J_R` for both constraint models
//!   ([`kernel_types`]: the records and choices the kernel's callers share);
//! - [`measures`]: the weighted Jacobians' singular values, volume,
//!   isotropy and ellipsoids — the per-pose kernel of every batch;
//! - [`batched`]: inverse kinematics and Jacobians over a list of poses;
//! - [`sweep`]: the measures over a list of poses or a grid, in SIMD lanes;
//! - [`redundancy`]: the best l5 of each pose, in SIMD lanes;
//! - [`forward`]: forward kinematics by damped Newton, in SIMD lanes;
//! - [`fields`], [`grid`], [`grid_out`], [`normalize`]: the manipulability
//!   grid, its fields, caller-given output buffers and its normalised index;
//! - [`design`]: design families and batches of designs over a grid;
//! - [`general`]: the oscillator as a machine of the general model, whose
//!   kernel computes the measures of every batch, grid and sweep.
//!
//! Uses [`crate::core::numerics`], [`crate::core::batch`] and the general
//! model [`crate::core::mechanism`]; knows no other machine.

pub mod batched;
pub mod design;
pub mod fields;
pub mod forward;
pub mod general;
pub mod geometry;
pub mod grid;
pub mod grid_out;
pub mod jacobian;
pub mod kernel_types;
pub mod kinematics;
pub mod measures;
/// The normalised measures moved to `batch::normalize` (shared by every machine).
pub use crate::core::batch::normalize;
pub mod pose;
pub mod redundancy;
pub mod sweep;

pub use geometry::{Geometry, L5};
pub use jacobian::{Constraint, Jacobians};
pub use pose::Pose;

#[cfg(test)]
mod mechanism_tests;
#[cfg(test)]
pub(crate) mod own_kernel;
#[cfg(test)]
mod range_tests;
