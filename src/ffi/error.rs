//! The error object and the panic boundary every export runs inside.

use super::status::appg_status;
use crate::error::Error;
use libc::c_char;
use std::any::Any;
use std::ffi::CString;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// An error returned through an `appg_error **err` parameter: a status and a message naming what
/// was wrong and where. Opaque; read with `appg_error_status` / `appg_error_message`, release
/// with `appg_error_free`.
pub struct appg_error {
    status: appg_status,
    message: CString,
}

/// A failed call before it crosses the boundary.
#[derive(Debug)]
pub(crate) struct Failure {
    pub status: appg_status,
    pub message: String,
}

impl Failure {
    pub fn new(status: appg_status, message: impl Into<String>) -> Failure {
        Failure {
            status,
            message: message.into(),
        }
    }

    fn from_panic(payload: Box<dyn Any + Send>) -> Failure {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown payload".into());
        Failure::new(
            appg_status::Panic,
            format!("internal error (a bug in appg, please report it): panic: {what}"),
        )
    }
}

impl From<Error> for Failure {
    fn from(e: Error) -> Failure {
        Failure::new(appg_status::from(&e), e.message())
    }
}

pub(crate) type FfiResult<T = ()> = Result<T, Failure>;

/// Runs an export's body: catches panics, turns the outcome into a status and, when `err` is not
/// NULL, stores NULL (success) or a new error object (failure) in `*err`.
///
/// # Safety
/// `err` is NULL or valid for one pointer write.
pub(crate) unsafe fn guard(err: *mut *mut appg_error, body: impl FnOnce() -> FfiResult) -> appg_status {
    let outcome = catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|p| Err(Failure::from_panic(p)));
    let (status, error) = match outcome {
        Ok(()) => (appg_status::Ok, ptr::null_mut()),
        Err(f) => {
            // A message with an interior NUL would be cut by C; drop the NULs instead.
            let message = CString::new(f.message.replace('\0', "")).unwrap_or_default();
            let error = Box::new(appg_error {
                status: f.status,
                message,
            });
            (f.status, Box::into_raw(error))
        }
    };
    if !err.is_null() {
        *err = error;
    } else if !error.is_null() {
        drop(Box::from_raw(error));
    }
    status
}

/// The panic boundary of exports that cannot fail: a panic yields `fallback`.
pub(crate) fn guard_value<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// The panic boundary of `appg_*_options_default()`: a panic yields all-zero options, which the
/// stages reject as invalid arguments.
pub(crate) fn guard_options<T: Default>(body: impl FnOnce() -> T) -> T {
    guard_value(T::default(), body)
}

/// Frees a handle made by `Box::into_raw`; NULL is a no-op.
///
/// # Safety
/// `p` is NULL or came from `Box::into_raw` and was not freed yet.
pub(crate) unsafe fn free_handle<T>(p: *mut T) {
    if !p.is_null() {
        guard_value((), || drop(Box::from_raw(p)));
    }
}

/// The status of an error; `APPG_STATUS_OK` for NULL (no error).
///
/// Thread-safe on a shared error.
#[no_mangle]
pub unsafe extern "C" fn appg_error_status(error: *const appg_error) -> appg_status {
    guard_value(appg_status::Panic, || {
        error.as_ref().map_or(appg_status::Ok, |e| e.status)
    })
}

/// The message of an error as NUL-terminated UTF-8; `""` for NULL.
///
/// Ownership: the string belongs to the error and lives until `appg_error_free(error)`; do not
/// free it. Thread-safe on a shared error.
#[no_mangle]
pub unsafe extern "C" fn appg_error_message(error: *const appg_error) -> *const c_char {
    guard_value(c"".as_ptr(), || {
        error.as_ref().map_or(c"".as_ptr(), |e| e.message.as_ptr())
    })
}

/// Frees an error returned through an `err` parameter. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_error_free(error: *mut appg_error) {
    free_handle(error)
}

/// Test-only, not part of the supported API (it may change or go without an ABI generation):
/// panics inside the library and returns what a host gets for an internal bug,
/// `APPG_STATUS_PANIC` with a message, so a host's tests can check that the process keeps running.
///
/// Ownership: `*err` (when `err` is not NULL) receives an error the caller frees. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_test_panic(err: *mut *mut appg_error) -> appg_status {
    guard(err, || panic!("appg_test_panic was called"))
}
