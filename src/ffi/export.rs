//! Exports of a path through the ABI: every format's files generated once into an export handle,
//! then copied to the host (text in memory) or written into a directory.

use super::args::{self, fill_str, input, output, put_handle, Buffer};
use super::error::{appg_error, free_handle, guard, Failure, FfiResult};
use super::mirror::codes;
use super::path::appg_path;
use super::status::appg_status;
use crate::export::settings::ExportSettings;
use crate::export::{ExportFile, ExportFormat, ExportInput};
use crate::options::Vocabulary;
use libc::c_char;

/// `appg_path_export` format: ABB RAPID module (MoveL, quaternions w-first, SetDO).
pub const APPG_EXPORT_RAPID: u32 = 0;
/// `appg_path_export` format: G-code for 5-axis printers (tool axis as A/B, RTCP assumed).
pub const APPG_EXPORT_GCODE: u32 = 1;
/// `appg_path_export` format: CSV of the path visits, one per line.
pub const APPG_EXPORT_CSV: u32 = 2;
/// `appg_path_export` format: OBJ polylines of the struts, grouped by strut type.
pub const APPG_EXPORT_OBJ: u32 = 3;
/// `appg_path_export` format: ascii PLY of the struts as edges.
pub const APPG_EXPORT_PLY: u32 = 4;
/// `appg_path_export` format: KUKA KRL, a main program `.src` + `.dat` and, for long paths,
/// numbered sub-programs it calls.
pub const APPG_EXPORT_KRL: u32 = 5;
codes!(ExportFormat {
    APPG_EXPORT_RAPID => ExportFormat::Rapid,
    APPG_EXPORT_GCODE => ExportFormat::Gcode,
    APPG_EXPORT_CSV => ExportFormat::Csv,
    APPG_EXPORT_OBJ => ExportFormat::Obj,
    APPG_EXPORT_PLY => ExportFormat::Ply,
    APPG_EXPORT_KRL => ExportFormat::Krl,
});

/// The files of one export of a path, generated once: one file for most formats, a main program
/// and its parts for KRL. Immutable; shareable between threads.
pub struct appg_export {
    format: ExportFormat,
    settings: ExportSettings,
    files: Vec<ExportFile>,
}

/// Exports `path` in `format` (`APPG_EXPORT_*`) with the robot and printer settings
/// `settings_json`, a JSON object `{"krl": {...}, "rapid": {...}, "gcode": {...}}` (e.g.
/// `{"rapid": {"tool": "nozzle", "wobj": "table"}}`; fields missing take their defaults, an
/// unknown field is INVALID_ARGUMENT naming it), or NULL for the defaults. The G-code extrudes the
/// strut diameter of the path's lattice. Read the files with `appg_export_n_files`,
/// `appg_export_file_name` and `appg_export_file_text`, or write them with `appg_export_write_dir`.
/// The KRL and RAPID of a path from `appg_pipeline_run` that ran the robot check are the simulated
/// programs (as `appg_simulation_export` gives them).
///
/// Nullability: `settings_json` may be NULL. Ownership: on success `*out` is new; free it with
/// `appg_export_free`; on failure `*out` is NULL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_export(
    path: *const appg_path,
    format: u32,
    settings_json: *const c_char,
    out: *mut *mut appg_export,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let path = input(path, "path")?;
        let format = export_format(format)?;
        let export = made(format, settings_json, &path.path, path.checks.robot.as_ref())?;
        put_handle(out, export);
        Ok(())
    })
}

/// The export format numbered `code` (`APPG_EXPORT_*`).
pub(crate) fn export_format(code: u32) -> FfiResult<ExportFormat> {
    ExportFormat::from_code(code).ok_or_else(|| {
        Failure::new(
            appg_status::InvalidArgument,
            format!(
                "format {code} is not an export format: give one of {}",
                ExportFormat::listing()
            ),
        )
    })
}

/// The export of `path` in `format` with the settings `settings_json` (NULL: the defaults), the
/// robot programs following `simulation` when there is one.
///
/// # Safety
/// `settings_json` is NULL or a NUL-terminated string.
pub(crate) unsafe fn made(
    format: ExportFormat,
    settings_json: *const c_char,
    path: &crate::path::Path,
    simulation: Option<&crate::robot::Simulation>,
) -> FfiResult<appg_export> {
    let settings = settings(settings_json)?;
    let input = ExportInput {
        path,
        layers: None,
        graph: None,
        simulation,
    };
    let files = format.files(input, &settings)?;
    Ok(appg_export {
        format,
        settings,
        files,
    })
}

/// Frees an export. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_export_free(export: *mut appg_export) {
    free_handle(export)
}

/// The number of files of the export. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_export_n_files(
    export: *const appg_export,
    n: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let n_out = output(n, "n")?;
        let export = input(export, "export")?;
        n_out.write(export.files.len());
        Ok(())
    })
}

fn file(export: &appg_export, index: usize) -> FfiResult<&ExportFile> {
    export.files.get(index).ok_or_else(|| {
        Failure::new(
            appg_status::InvalidArgument,
            format!(
                "file {index} does not exist: the export has {} files",
                export.files.len()
            ),
        )
    })
}

/// The name of file `index` (`appg_print.src`, `path.csv`, ...) as a NUL-terminated string into
/// `name`; `*len` receives its size including the NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_export_file_name(
    export: *const appg_export,
    index: usize,
    name: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(name, capacity, len, "name")?;
        let export = input(export, "export")?;
        fill_str(out, &file(export, index)?.name)
    })
}

/// The text of file `index` as a NUL-terminated string into `text`; `*len` receives its size
/// including the NUL (BUFFER_TOO_SMALL leaves `text` untouched, so `NULL, 0` asks for the size;
/// the text is not generated again). Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_export_file_text(
    export: *const appg_export,
    index: usize,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(text, capacity, len, "text")?;
        let export = input(export, "export")?;
        fill_str(out, &file(export, index)?.text)
    })
}

/// Writes every file of the export into the existing directory `dir` (UTF-8). A KRL export
/// first removes the part files (`NAME_NNN.src` / `.dat`) an earlier, longer export of the same
/// program name left there, so the directory holds exactly what the main program calls.
/// Thread-safe (distinct directories).
#[no_mangle]
pub unsafe extern "C" fn appg_export_write_dir(
    export: *const appg_export,
    dir: *const c_char,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let export = input(export, "export")?;
        let dir = args::string(dir, "dir")?;
        export
            .format
            .write_dir(&export.files, &export.settings, std::path::Path::new(dir))?;
        Ok(())
    })
}

/// The settings document, or the defaults for NULL.
unsafe fn settings(settings_json: *const c_char) -> FfiResult<ExportSettings> {
    if settings_json.is_null() {
        return Ok(ExportSettings::default());
    }
    Ok(ExportSettings::from_json(args::string(
        settings_json,
        "settings_json",
    )?)?)
}
