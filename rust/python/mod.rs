//! The PyO3 binding, mirroring the core: one file per machine
//! ([`oscillator`], [`parallel_drive`]), each registering its own functions
//! and constants, over shared conversions ([`convert`]: arrays in and out),
//! options ([`options`]: named choices and counts, parsed once) and errors
//! ([`errors`]: core errors to Python exceptions, in one place). No
//! numerics here: validate, convert, release the GIL, call the core.

mod convert;
mod errors;
mod module;
mod options;
mod oscillator;
mod parallel_drive;
