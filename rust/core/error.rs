//! The error type of the core: structured fields, so that the binding can
//! name the argument and turn flat indices into NumPy multi-indices.

/// Errors of the core. Only invalid arguments are errors; a singular pose
/// is data (NaN results and a `singular` flag), never an `Error`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A value is NaN or infinite. `index` is the flat element index into
    /// the argument (for `poses`, `4 * pose + component`).
    #[error("{argument}[{index}] is {value}; it must be finite")]
    NonFinite {
        argument: &'static str,
        index: usize,
        value: f64,
    },
    /// A length-valued input (m) is finite but larger in magnitude than
    /// `limit` (the accepted range of docs/model.md, "Range of magnitudes").
    /// `index` is the flat element index, as for [`Error::NonFinite`].
    #[error("{argument}[{index}] is {value:e} m; its magnitude must be at most {limit:e} m")]
    OutOfRange {
        argument: &'static str,
        index: usize,
        value: f64,
        limit: f64,
    },
    /// A pose tilts the casing by 90° or more (`n_z = cos(roll)·cos(pitch) <= 0`),
    /// so C = (z / n_z)·n does not exist. `index` is the pose (row) index, or
    /// the element index of an angle axis.
    #[error("{argument}[{index}] tilts the casing by 90 degrees or more (n_z = {n_z:e} <= 0)")]
    Tilted {
        argument: &'static str,
        index: usize,
        n_z: f64,
    },
    /// An actuator would have (numerically) zero length at a pose.
    #[error("{argument}[{index}]: actuator l{} has zero length ({length:e} m)", .actuator + 1)]
    ZeroLength {
        argument: &'static str,
        index: usize,
        actuator: usize,
        length: f64,
    },
    /// A geometry field is invalid for one actuator (`actuator` is 0-based).
    #[error("{field}[{actuator}]: {message}")]
    Geometry {
        field: &'static str,
        actuator: usize,
        message: String,
    },
    /// A buffer or array has the wrong size or shape.
    #[error("{argument} has shape {got}, expected {expected}")]
    Shape {
        argument: &'static str,
        expected: String,
        got: String,
    },
    /// Any other invalid argument value (an option out of range, say).
    #[error("{argument}: {message}")]
    Invalid {
        argument: &'static str,
        message: String,
    },
    /// An option's value is not one of its names (see [`super::choice::Choice`]).
    #[error("{argument} must be one of {}; got {got}", quoted(choices))]
    UnknownChoice {
        argument: &'static str,
        /// The value given, as the caller prints it (a quoted name, say).
        got: String,
        choices: Vec<&'static str>,
    },
    /// A buffer could not be allocated.
    #[error("cannot allocate {what}: {bytes} bytes")]
    OutOfMemory { what: &'static str, bytes: u128 },
    /// Worker threads could not be started (out of memory, or of processes).
    #[error("cannot start {threads} worker threads: {message}")]
    NoThreads { threads: usize, message: String },
    /// The caller's progress callback asked to stop (Ctrl-C, say).
    #[error("cancelled")]
    Cancelled,
    /// The requested outputs would not fit in the memory limit.
    #[error(
        "the grid needs {needed} bytes of output ({poses} poses x {bytes_per_pose} bytes), \
         more than the limit of {limit} bytes; ask for fewer fields or a smaller grid"
    )]
    TooLarge {
        poses: u128,
        bytes_per_pose: u128,
        needed: u128,
        limit: u128,
    },
}

/// `Result` with the core [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// `'a', 'b', 'c'`.
fn quoted(names: &[&str]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
    q.join(", ")
}
