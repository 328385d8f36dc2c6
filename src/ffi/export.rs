//! Robot and file exports of a path through the ABI: into a caller buffer, or (KRL, several
//! files) into a directory.

use super::args::{self, fill_str, input, Buffer};
use super::error::{appg_error, guard, Failure, FfiResult};
use super::path::appg_path;
use super::status::appg_status;
use crate::export::settings::ExportSettings;
use crate::export::{csv, gcode, krl, obj, ply, rapid};
use std::ffi::c_char;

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

/// Writes `path` in `format` (`APPG_EXPORT_*`, default settings) as NUL-terminated text into
/// `text`; `*len` receives the size needed including the NUL (BUFFER_TOO_SMALL leaves `text`
/// untouched, so `NULL, 0` asks for the size). Nullability: `text` may be NULL when `capacity` is 0.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_export(
    path: *const appg_path,
    format: u32,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    appg_path_export_with_settings(path, format, std::ptr::null(), text, capacity, len, err)
}

/// `appg_path_export` with the robot and printer settings `settings_json`, a JSON object
/// `{"krl": {...}, "rapid": {...}, "gcode": {...}}` (e.g. `{"rapid": {"tool": "nozzle", "wobj":
/// "table"}}`; fields missing take their defaults, an unknown field is INVALID_ARGUMENT naming it),
/// or NULL for the defaults. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_export_with_settings(
    path: *const appg_path,
    format: u32,
    settings_json: *const c_char,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let path = input(path, "path")?;
        let settings = settings(settings_json)?;
        let out = Buffer::new(text, capacity, len, "text")?;
        let visits = &path.path.visits;
        let mut bytes = Vec::new();
        match format {
            APPG_EXPORT_RAPID => rapid::write(visits, &settings.rapid, &mut bytes)?,
            APPG_EXPORT_GCODE => gcode::write(visits, &settings.gcode, &mut bytes)?,
            APPG_EXPORT_CSV => csv::write(visits, &mut bytes)?,
            APPG_EXPORT_OBJ => obj::write(visits, None, None, &mut bytes)?,
            APPG_EXPORT_PLY => ply::write(visits, None, &mut bytes)?,
            f => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("export format {f} is not one of APPG_EXPORT_RAPID .. APPG_EXPORT_PLY (0..4)"),
                ))
            }
        }
        let text = String::from_utf8(bytes)
            .map_err(|_| Failure::new(appg_status::InvalidArgument, "an export wrote non-UTF-8 text"))?;
        fill_str(out, &text)
    })
}

/// Writes `path` as a KUKA KRL program (`appg_print.src` + `.dat`, split into numbered parts
/// called from the main one when large; default settings) into the existing directory `dir`.
/// Nullability: no pointer may be NULL. Thread-safe (distinct directories).
#[no_mangle]
pub unsafe extern "C" fn appg_path_export_krl(
    path: *const appg_path,
    dir: *const c_char,
    err: *mut *mut appg_error,
) -> appg_status {
    appg_path_export_krl_with_settings(path, std::ptr::null(), dir, err)
}

/// `appg_path_export_krl` with the settings `settings_json` (see
/// `appg_path_export_with_settings`; its `krl` object sets the program name, base, tool and the
/// extruder's `$OUT`), or NULL for the defaults. Thread-safe (distinct directories).
#[no_mangle]
pub unsafe extern "C" fn appg_path_export_krl_with_settings(
    path: *const appg_path,
    settings_json: *const c_char,
    dir: *const c_char,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let path = input(path, "path")?;
        let settings = settings(settings_json)?;
        let dir = args::string(dir, "dir")?;
        let program = krl::KrlProgram::new(&path.path.visits, &settings.krl)?;
        program.write_dir(std::path::Path::new(dir))?;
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
