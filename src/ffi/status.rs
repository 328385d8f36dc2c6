//! Status codes: the return value of every fallible export. Numbers are part of the ABI: a code
//! is never renumbered or reused; new codes are appended.

use crate::error::Error;
use libc::c_char;

/// The outcome of a call. `APPG_STATUS_OK` (0) is success; every other value is a failure whose
/// details are in the `appg_error` the call returned through its `err` parameter.
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum appg_status {
    Ok = 0,
    /// A required pointer argument was NULL.
    NullArgument = 1,
    /// A parameter is out of its domain (NaN, negative interval, bad index, invalid UTF-8 path...).
    InvalidArgument = 2,
    /// The mesh is malformed (index out of range, non-manifold, degenerate face, ...).
    InvalidMesh = 3,
    /// A file could not be read or written.
    Io = 4,
    /// A file was read but its content is malformed.
    Parse = 5,
    /// The topology does not allow the operation (no sink, a cycle where a tree is needed, ...).
    Topology = 6,
    /// A numerical solver failed.
    SolverFailed = 7,
    /// The caller's cancel token was set.
    Cancelled = 8,
    /// A caller buffer is smaller than the result; the needed length was written to `*len`.
    BufferTooSmall = 9,
    /// An internal error (a bug): a panic was caught at the ABI boundary. The process is intact.
    Panic = 10,
    /// A stage produced nothing to work with (no layer, no node, ...).
    EmptyResult = 11,
}

/// Every status, for lookups by number.
const ALL: [appg_status; 12] = [
    appg_status::Ok,
    appg_status::NullArgument,
    appg_status::InvalidArgument,
    appg_status::InvalidMesh,
    appg_status::Io,
    appg_status::Parse,
    appg_status::Topology,
    appg_status::SolverFailed,
    appg_status::Cancelled,
    appg_status::BufferTooSmall,
    appg_status::Panic,
    appg_status::EmptyResult,
];

impl appg_status {
    fn from_code(code: i32) -> Option<appg_status> {
        ALL.iter().copied().find(|&s| s as i32 == code)
    }

    /// The constant's name as a NUL-terminated string.
    fn name(self) -> &'static str {
        match self {
            appg_status::Ok => "APPG_STATUS_OK\0",
            appg_status::NullArgument => "APPG_STATUS_NULL_ARGUMENT\0",
            appg_status::InvalidArgument => "APPG_STATUS_INVALID_ARGUMENT\0",
            appg_status::InvalidMesh => "APPG_STATUS_INVALID_MESH\0",
            appg_status::Io => "APPG_STATUS_IO\0",
            appg_status::Parse => "APPG_STATUS_PARSE\0",
            appg_status::Topology => "APPG_STATUS_TOPOLOGY\0",
            appg_status::SolverFailed => "APPG_STATUS_SOLVER_FAILED\0",
            appg_status::Cancelled => "APPG_STATUS_CANCELLED\0",
            appg_status::BufferTooSmall => "APPG_STATUS_BUFFER_TOO_SMALL\0",
            appg_status::Panic => "APPG_STATUS_PANIC\0",
            appg_status::EmptyResult => "APPG_STATUS_EMPTY_RESULT\0",
        }
    }
}

impl From<&Error> for appg_status {
    fn from(e: &Error) -> appg_status {
        match e {
            Error::InvalidArgument(_) => appg_status::InvalidArgument,
            Error::InvalidMesh(_) => appg_status::InvalidMesh,
            Error::Io { .. } => appg_status::Io,
            Error::Parse { .. } => appg_status::Parse,
            Error::Topology(_) => appg_status::Topology,
            Error::SolverFailed(_) => appg_status::SolverFailed,
            Error::Cancelled => appg_status::Cancelled,
            Error::EmptyResult(_) => appg_status::EmptyResult,
        }
    }
}

/// The name of a status code (`"APPG_STATUS_TOPOLOGY"`), or `"APPG_STATUS_UNKNOWN"` for a number
/// that is not a status.
///
/// Ownership: the string is static; never free it. Thread-safe.
#[no_mangle]
pub extern "C" fn appg_status_str(status: i32) -> *const c_char {
    let name = appg_status::from_code(status).map_or("APPG_STATUS_UNKNOWN\0", appg_status::name);
    name.as_ptr().cast()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_distinct_and_named() {
        for (i, s) in ALL.iter().enumerate() {
            assert_eq!(*s as i32, i as i32, "codes are dense and in declaration order");
            assert_eq!(appg_status::from_code(i as i32), Some(*s));
            assert!(s.name().ends_with('\0') && s.name().starts_with("APPG_STATUS_"));
        }
        assert_eq!(appg_status::from_code(ALL.len() as i32), None);
        assert_eq!(appg_status::from(&Error::Cancelled), appg_status::Cancelled);
    }
}
