//! casing: kinematics, manipulability and dynamics of parallel-mechanism machines.
//!
//! The crate is a pure Rust core ([`core`]) with an optional PyO3 binding
//! (the `python` feature) that only converts arrays, validates, releases the
//! GIL and maps errors. Everything numerical lives in [`core`] and is usable
//! without a Python interpreter.
//!
//! ```
//! use casing::core::oscillator::geometry::NEUTRAL_POSE;
//! use casing::core::oscillator::measures::manipulability;
//! use casing::core::oscillator::sweep::{sweep, MeasureBuffers, PartBuffers, PoseList};
//! use casing::core::oscillator::{Constraint, Geometry, Pose};
//!
//! let geo = Geometry::default_oscillator();
//! // One pose.
//! let m = manipulability(&geo, &Pose::from_array(NEUTRAL_POSE), Constraint::Exact)?;
//! assert!(m.reachable && !m.singular);
//!
//! // Many poses, in parallel, into buffers the caller owns.
//! let poses = [[0.8, 0.0, 0.0, 0.0], [0.9, 0.05, -0.03, 0.1]];
//! let mut volume = vec![0.0; poses.len()];
//! let out = MeasureBuffers {
//!     trans: PartBuffers { volume: Some(&mut volume), ..Default::default() },
//!     ..Default::default()
//! };
//! sweep(&geo, &PoseList(&poses), Constraint::Exact, 0, poses.len(), out, 4096)?;
//! assert_eq!(volume[0], m.trans.volume);
//! # Ok::<(), casing::core::Error>(())
//! ```

pub mod core;

#[cfg(feature = "python")]
mod python;
