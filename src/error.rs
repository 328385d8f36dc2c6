//! Typed errors of the core. Every error names what was wrong and where; the FFI layer maps
//! each variant to a stable status number (see `ffi::status`).

use std::fmt;

/// The error type of every fallible core function.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A parameter is out of its domain (NaN, negative interval, min > max, ...).
    InvalidArgument(String),
    /// The mesh is malformed: the message names the offending element.
    InvalidMesh(String),
    /// A file could not be read or written.
    Io { path: String, message: String },
    /// A file was read but its content is malformed: `location` is "line N" or "byte N".
    Parse {
        path: String,
        location: String,
        message: String,
    },
    /// The input's topology does not allow the requested operation (no sink, cycle where a tree is needed, ...).
    Topology(String),
    /// A numerical solver failed (factorisation not positive definite, non-finite result, ...).
    SolverFailed(String),
    /// The caller's cancel token was set.
    Cancelled,
    /// A stage produced nothing to work with (no layer, no node, ...).
    EmptyResult(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidArgument(m) => write!(f, "invalid argument: {m}"),
            Error::InvalidMesh(m) => write!(f, "invalid mesh: {m}"),
            Error::Io { path, message } => write!(f, "{path}: {message}"),
            Error::Parse {
                path,
                location,
                message,
            } => write!(f, "{path}:{location}: {message}"),
            Error::Topology(m) => write!(f, "topology: {m}"),
            Error::SolverFailed(m) => write!(f, "solver failed: {m}"),
            Error::Cancelled => write!(f, "cancelled"),
            Error::EmptyResult(m) => write!(f, "empty result: {m}"),
        }
    }
}

impl std::error::Error for Error {}

/// Shorthand for `Err(Error::InvalidArgument(format!(...)))`.
macro_rules! invalid_arg {
    ($($t:tt)*) => { Err($crate::error::Error::InvalidArgument(format!($($t)*))) };
}
pub(crate) use invalid_arg;

/// Checks that a parameter is finite and strictly positive.
pub fn require_positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        invalid_arg!("{name} must be a finite number > 0, got {value}")
    }
}
