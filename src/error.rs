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

impl Error {
    /// What went wrong and where, without the kind (which a status or an exception type already
    /// carries): the message a host shows.
    pub fn message(&self) -> String {
        match self {
            Error::InvalidArgument(m)
            | Error::InvalidMesh(m)
            | Error::Topology(m)
            | Error::SolverFailed(m)
            | Error::EmptyResult(m) => m.clone(),
            Error::Io { path, message } => format!("{path}: {message}"),
            Error::Parse {
                path,
                location,
                message,
            } => format!("{path}:{location}: {message}"),
            Error::Cancelled => "cancelled".into(),
        }
    }

    fn kind(&self) -> Option<&'static str> {
        match self {
            Error::InvalidArgument(_) => Some("invalid argument"),
            Error::InvalidMesh(_) => Some("invalid mesh"),
            Error::Topology(_) => Some("topology"),
            Error::SolverFailed(_) => Some("solver failed"),
            Error::EmptyResult(_) => Some("empty result"),
            Error::Io { .. } | Error::Parse { .. } | Error::Cancelled => None,
        }
    }
}

/// The kind and the message, as the command line prints it: `invalid argument: ...`.
impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind() {
            Some(kind) => write!(f, "{kind}: {}", self.message()),
            None => f.write_str(&self.message()),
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
