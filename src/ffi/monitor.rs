//! Progress reports and cancellation of the long calls: every call that can take seconds (the
//! prototype builders, the heat method, slicing, the lattice, the path, the whole pipeline)
//! takes an optional `appg_monitor`, so a Grasshopper task component can show progress and stop
//! any of them.

use super::args::{input, output, put_handle};
use super::error::{appg_error, free_handle, guard, FfiResult};
use super::status::appg_status;
use crate::monitor::{CancelToken, Monitor};
use crate::pipeline::Progress;
use libc::{c_char, c_void};
use std::ffi::CString;

/// Called on the calling thread as a stage starts (`fraction` 0) and each time another 1% or more
/// of it is done (`fraction` up to 1): `userdata` as given, the stage's index (its place in the
/// pipeline; 0 for a call that runs one stage alone), its NUL-terminated name (valid during the
/// call only) and the completed fraction.
pub type appg_progress_fn =
    Option<unsafe extern "C" fn(userdata: *mut c_void, stage: u32, name: *const c_char, fraction: f64)>;

/// A flag that stops the calls monitored with it within their current stage. Shareable between
/// threads: `appg_cancel_token_cancel` may be called from any thread (or from the progress
/// callback) while calls run with it.
pub struct appg_cancel_token {
    token: CancelToken,
}

/// The progress callback and cancel token of a long call. Every field may be NULL; a NULL
/// `const appg_monitor *` is no progress and no cancel.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct appg_monitor {
    /// Receives the progress reports; may be NULL.
    pub progress: appg_progress_fn,
    /// Passed to `progress` as given.
    pub userdata: *mut c_void,
    /// Polled at every report; once set, the call returns APPG_STATUS_CANCELLED within its
    /// current stage, freeing what it had computed. May be NULL.
    pub cancel: *const appg_cancel_token,
}

/// A new, unset cancel token. Ownership: free it with `appg_cancel_token_free`, after every call
/// that uses it has returned. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_cancel_token_new(
    out: *mut *mut appg_cancel_token,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        put_handle(
            out,
            appg_cancel_token {
                token: CancelToken::default(),
            },
        );
        Ok(())
    })
}

/// Sets the token: calls monitored with it return CANCELLED at their next report. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_cancel_token_cancel(
    token: *const appg_cancel_token,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        input(token, "token")?.token.cancel();
        Ok(())
    })
}

/// Frees a cancel token; NULL is a no-op. Not thread-safe with calls still using it.
#[no_mangle]
pub unsafe extern "C" fn appg_cancel_token_free(token: *mut appg_cancel_token) {
    free_handle(token);
}

/// The host's callback as a sink of [`Progress`] reports.
struct Reporter {
    progress: appg_progress_fn,
    userdata: *mut c_void,
}

impl Reporter {
    fn report(&self, p: &Progress) {
        if let Some(f) = self.progress {
            let name = CString::new(p.name).unwrap_or_default();
            // SAFETY: the host gave this callback and userdata for the duration of the call.
            unsafe { f(self.userdata, p.stage as u32, name.as_ptr(), p.fraction) };
        }
    }
}

/// The reporter and cancel token of `monitor` (NULL: none of either).
///
/// # Safety
/// `monitor` is NULL or points to a live `appg_monitor` whose token outlives the call.
unsafe fn parts<'a>(monitor: *const appg_monitor) -> FfiResult<(Reporter, Option<&'a CancelToken>)> {
    let Some(m) = monitor.as_ref() else {
        return Ok((
            Reporter {
                progress: None,
                userdata: std::ptr::null_mut(),
            },
            None,
        ));
    };
    let cancel = match m.cancel.is_null() {
        true => None,
        false => Some(&input(m.cancel, "monitor.cancel")?.token),
    };
    let reporter = Reporter {
        progress: m.progress,
        userdata: m.userdata,
    };
    Ok((reporter, cancel))
}

/// Runs one stage named `name` under `monitor`: its start (fraction 0) and within-stage fractions
/// go to the host's callback, and a cancel stops it.
///
/// # Safety
/// As [`parts`].
pub(crate) unsafe fn stage<T>(
    monitor: *const appg_monitor,
    name: &'static str,
    body: impl FnOnce(&Monitor) -> crate::Result<T>,
) -> FfiResult<T> {
    let (reporter, cancel) = parts(monitor)?;
    let progress = |fraction| Progress {
        stage: 0,
        name,
        fraction,
    };
    reporter.report(&progress(0.0));
    if cancel.is_some_and(CancelToken::is_cancelled) {
        return Err(crate::Error::Cancelled.into());
    }
    let mut report = |fraction| reporter.report(&progress(fraction));
    Ok(body(&Monitor::new(&mut report, cancel))?)
}

/// The reports of a whole pipeline run under `monitor`, and its cancel token.
///
/// # Safety
/// As [`parts`].
pub(crate) unsafe fn pipeline<T>(
    monitor: *const appg_monitor,
    run: impl FnOnce(&mut dyn FnMut(Progress), Option<&CancelToken>) -> crate::Result<T>,
) -> FfiResult<T> {
    let (reporter, cancel) = parts(monitor)?;
    Ok(run(&mut |p| reporter.report(&p), cancel)?)
}
