//! The whole pipeline in one call, with progress reports and a cancel token, for hosts that want
//! one step.

use super::args::{self, input, output, put_handle};
use super::error::{appg_error, free_handle, guard};
use super::mesh::appg_mesh;
use super::path::appg_path;
use super::status::appg_status;
use crate::pipeline::{self, PipelineOptions, Progress};
use libc::{c_char, c_void};
use std::ffi::CString;

/// Called as each pipeline stage starts: `userdata` as given, the stage index (0-based) and its
/// NUL-terminated name (valid during the call only).
pub type appg_progress_fn = Option<unsafe extern "C" fn(userdata: *mut c_void, stage: u32, name: *const c_char)>;

/// Runs the whole pipeline on `mesh` (source/sinks, heat method, slicing, graph, order, curve
/// adjust, lattice, path) for hosts that want one step. `options_json` is a JSON object of the
/// stages' options, nested by stage as docs/options.md lists them (fields missing take their
/// defaults, unknown ones are INVALID_ARGUMENT; e.g. `{"field": {"spacing": {"interval": 15}}}`
/// or `{"lattice": {"strut_min": 14}, "heat": {"intrinsic_delaunay": true}}`), or NULL for all
/// defaults. `progress` (may be NULL) is called on the calling thread as each stage starts.
///
/// Ownership: on success `*out` is the path; free it with `appg_path_free`. Thread-safe: several
/// threads may run pipelines on one mesh at once, with bit-identical results.
#[no_mangle]
pub unsafe extern "C" fn appg_pipeline_run(
    mesh: *const appg_mesh,
    options_json: *const c_char,
    progress: appg_progress_fn,
    userdata: *mut c_void,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    appg_pipeline_run_cancellable(mesh, options_json, progress, userdata, std::ptr::null(), out, err)
}

/// A flag that stops a running `appg_pipeline_run_cancellable` or `appg_pipeline_run_monitored`
/// within its current stage. Shareable between threads:
/// `appg_cancel_token_cancel` may be called from any thread (or from the progress callback)
/// while a pipeline runs with it.
pub struct appg_cancel_token {
    token: pipeline::CancelToken,
}

/// A new, unset cancel token. Ownership: free it with `appg_cancel_token_free`, after every run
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
                token: pipeline::CancelToken::default(),
            },
        );
        Ok(())
    })
}

/// Sets the token: runs using it return CANCELLED at their next checkpoint (see
/// `appg_pipeline_run_monitored`). Thread-safe.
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

/// Frees a cancel token; NULL is a no-op. Not thread-safe with runs still using it.
#[no_mangle]
pub unsafe extern "C" fn appg_cancel_token_free(token: *mut appg_cancel_token) {
    free_handle(token);
}

/// `appg_pipeline_run` that also polls `cancel` (may be NULL) and then returns CANCELLED, freeing
/// everything it had computed and leaving `*out` untouched. The token is polled as each stage
/// starts and at the checkpoints inside the long stages (`appg_pipeline_run_monitored`); the
/// longest uninterruptible step, a Cholesky factorisation, takes about 1 s at 300k vertices.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_pipeline_run_cancellable(
    mesh: *const appg_mesh,
    options_json: *const c_char,
    progress: appg_progress_fn,
    userdata: *mut c_void,
    cancel: *const appg_cancel_token,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    let mut report = |p: Progress| {
        if let (Some(f), 0.0) = (progress, p.fraction) {
            let name = CString::new(p.name).unwrap_or_default();
            f(userdata, p.stage as u32, name.as_ptr());
        }
    };
    pipeline_run(mesh, options_json, &mut report, cancel, out, err)
}

/// Called as each pipeline stage starts (`fraction` 0) and, inside the long stages (heat method,
/// slicing, lattice, path), each time another 1% or more of the stage is done (`fraction` up to 1):
/// `userdata` as given, the stage index (0-based), its NUL-terminated name (valid during the call
/// only) and the completed fraction of that stage.
pub type appg_stage_progress_fn =
    Option<unsafe extern "C" fn(userdata: *mut c_void, stage: u32, name: *const c_char, fraction: f64)>;

/// `appg_pipeline_run_cancellable` with within-stage progress: `progress` (may be NULL) receives
/// the stage starts and the fractions of the long stages, on the calling thread. `cancel` (may be
/// NULL) is polled at each of those reports, so a cancel from the callback or from another thread
/// returns CANCELLED within the running stage, freeing everything and leaving `*out` untouched.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_pipeline_run_monitored(
    mesh: *const appg_mesh,
    options_json: *const c_char,
    progress: appg_stage_progress_fn,
    userdata: *mut c_void,
    cancel: *const appg_cancel_token,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    let mut report = |p: Progress| {
        if let Some(f) = progress {
            let name = CString::new(p.name).unwrap_or_default();
            f(userdata, p.stage as u32, name.as_ptr(), p.fraction);
        }
    };
    pipeline_run(mesh, options_json, &mut report, cancel, out, err)
}

unsafe fn pipeline_run(
    mesh: *const appg_mesh,
    options_json: *const c_char,
    report: &mut dyn FnMut(Progress),
    cancel: *const appg_cancel_token,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let mesh = input(mesh, "mesh")?;
        let options = if options_json.is_null() {
            PipelineOptions::default()
        } else {
            PipelineOptions::from_json(args::string(options_json, "options_json")?)?
        };
        let out = output(out, "out")?;
        let cancel = if cancel.is_null() {
            None
        } else {
            Some(&input(cancel, "cancel")?.token)
        };
        let result = pipeline::run_monitored(&mesh.mesh, &options, report, cancel)?;
        put_handle(
            out,
            appg_path {
                path: result.path,
                figures: result.figures,
            },
        );
        Ok(())
    })
}
