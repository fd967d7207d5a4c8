//! The PyO3 binding, mirroring the core: one file per machine
//! ([`oscillator`], [`parallel_drive`]; the oscillator's design studies in
//! [`design`]), each registering its own functions and constants (the
//! oscillator's batch Jacobians in [`jacobians`], forward kinematics in
//! [`forward`] and best l5 in [`redundancy`] among its own), over shared
//! conversions ([`convert`]: arrays in and out), options ([`options`]: named
//! choices and counts, parsed once) and errors ([`errors`]: core errors to
//! Python exceptions, in one place) and long computations ([`progress`]:
//! progress callbacks and Ctrl-C), and the caller-given output arrays
//! (`out=`) of the grid and the batch measures, with the checks every
//! `out=` shares ([`grid_out`]); the shared numerics' SVD for tests
//! ([`numerics`]). No numerics here: validate, convert,
//! release the GIL, call the core.

mod capability;
mod convert;
mod design;
mod errors;
mod forward;
mod grid_out;
mod jacobians;
mod mechanism;
mod mechanism_capability;
mod module;
mod numerics;
mod options;
mod oscillator;
mod parallel_drive;
mod progress;
mod redundancy;
