//! The pure numerical core: no Python types anywhere below this module.
//!
//! Part 1 of SPEC.md, the casing oscillator: [`geometry`], [`pose`],
//! [`kinematics`], [`jacobian`]. Part 2, the parallel-drive arm:
//! [`parallel_drive`].

#[cfg(test)]
mod alloc_count;
pub mod batch;
pub mod error;
pub mod geometry;
pub mod grid;
pub mod jacobian;
pub mod kinematics;
pub mod linalg;
pub mod measures;
pub mod normalize;
pub mod parallel;
pub mod parallel_drive;
pub mod pose;
pub mod real;
#[cfg(target_arch = "x86_64")]
pub mod simd;
pub mod sweep;

pub use error::{Error, Result};
pub use geometry::Geometry;
pub use jacobian::{Constraint, Jacobians};
pub use pose::Pose;
