//! The PyO3 binding, mirroring the core: one folder per machine
//! ([`oscillator`], [`parallel_drive`], and [`mechanism`] for any
//! linear-actuator machine), and one for each shared part of the core the
//! binding exposes ([`capability`]: what a machine delivers, from its task
//! Jacobians; [`numerics`]: the SVD over a batch, for tests), each
//! registering its own functions and constants from [`module`]. Beside
//! them, the parts every folder shares: conversions ([`convert`]: arrays
//! in and out), options ([`options`]: named choices and counts, parsed
//! once), errors ([`errors`]: core errors to Python exceptions, in one
//! place), long computations ([`progress`]: progress callbacks and Ctrl-C)
//! and the checks of caller-given output arrays ([`out`]). No folder uses
//! another's, and the shared files use no machine. No numerics here:
//! validate, convert, release the GIL, call the core.

mod capability;
mod convert;
mod errors;
mod mechanism;
mod module;
mod numerics;
mod options;
mod oscillator;
mod out;
mod parallel_drive;
mod progress;
