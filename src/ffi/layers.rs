//! Slicing through the ABI: a per-vertex field cut into the printing layers (iso-curves).

use super::args::{self, fill, fill2, fill_str, flatten, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard, guard_options};
use super::heat::appg_layer_field;
use super::mesh::appg_mesh;
use super::mirror::{zero_is_none, Mirror};
use super::monitor::{appg_monitor, stage};
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::slicing::{self, Layers, SliceOptions};
use libc::c_char;
use serde::{Deserialize, Serialize};

/// Options of `appg_layers_slice`; start from `appg_slice_options_default()`. The interval between
/// levels is not one of them: it comes with the field (`appg_layer_field_interval`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_slice_options {
    /// Closed loops shorter than this (mm) are dropped; <= 0: half the layer interval.
    #[serde(with = "zero_is_none")]
    pub min_loop_length: f64,
    /// Levels keep at least this fraction of the interval away from saddle values (0 .. 0.25].
    pub saddle_clearance: f64,
    /// More levels than this is refused as an absurd interval.
    pub max_layers: usize,
}

impl Mirror for appg_slice_options {
    type Options = SliceOptions;
    const NAME: &'static str = "appg_slice_options";
}

/// The default slicing options. Thread-safe.
#[no_mangle]
pub extern "C" fn appg_slice_options_default() -> appg_slice_options {
    guard_options(appg_slice_options::defaults)
}

/// One iso-curve of the layers.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_curve_info {
    /// Area centroid of the loop (x, y, z).
    pub centre: [f64; 3],
    /// Field value of the curve's level.
    pub level: f64,
    /// Polyline length (mm), including the closing segment of a closed curve.
    pub length: f64,
    /// Index of the level (0 = nearest the source).
    pub level_index: u32,
    /// Whether the curve is closed (an open curve ends on the mesh boundary).
    pub closed: bool,
}

/// The printing layers: iso-curves of a field. Immutable; shareable between threads.
pub struct appg_layers {
    pub(crate) layers: Layers,
    /// On its mesh; for adjusted layers, the layers, graph and order they were adjusted from.
    pub(crate) origin: Origin,
}

/// Slices the layer field `field` into the printing layers: one level every
/// `appg_layer_field_interval(field)` mm from the source, so every sink of an equalised field is
/// a level.
///
/// Nullability: no argument but `err` may be NULL; `field` must come from `mesh`. Ownership: on
/// success `*out` is new; free it with `appg_layers_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_slice(
    mesh: *const appg_mesh,
    field: *const appg_layer_field,
    options: *const appg_slice_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_layers,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let field = input(field, "field")?;
        let options = input(options, "options")?.checked()?;
        belongs(
            field.origin.mesh,
            mesh.origin.id,
            "the layer field was solved on another mesh than this one",
        )?;
        let field = &field.field;
        let layers = stage(monitor, "slicing", |m| {
            slicing::slice_monitored(&mesh.mesh, &field.values, field.layer_interval, &options, m)
        })?;
        let origin = Origin::on(&mesh.origin);
        put_handle(out, appg_layers { layers, origin });
        Ok(())
    })
}

/// Slices any per-vertex scalar field `values` (`n_values` = the mesh's vertex count; e.g. a
/// layer field a host edited) at every `interval` field units from its minimum.
///
/// Nullability: no pointer but `err` may be NULL. Ownership: on success `*out` is new; free it
/// with `appg_layers_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_slice_values(
    mesh: *const appg_mesh,
    values: *const f64,
    n_values: usize,
    interval: f64,
    options: *const appg_slice_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_layers,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let values = slice(values, n_values, "values")?;
        let options = input(options, "options")?.checked()?;
        let layers = stage(monitor, "slicing", |m| {
            slicing::slice_monitored(&mesh.mesh, values, interval, &options, m)
        })?;
        let origin = Origin::on(&mesh.origin);
        put_handle(out, appg_layers { layers, origin });
        Ok(())
    })
}

/// Frees layers. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_free(layers: *mut appg_layers) {
    free_handle(layers)
}

/// The number of curves. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_n_curves(
    layers: *const appg_layers,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let layers = input(layers, "layers")?;
        out_out.write(layers.layers.curves.len());
        Ok(())
    })
}

/// The field values of the levels, ascending, into `levels`; `*len` receives the level count.
/// Nullability: `levels` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_levels(
    layers: *const appg_layers,
    levels: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let levels_out = Buffer::new(levels, capacity, len, "levels")?;
        let layers = input(layers, "layers")?;
        fill(levels_out, &layers.layers.levels)
    })
}

/// Every curve's points as flat `x, y, z` doubles plus offsets **in points**: curve `i` is points
/// `offsets[i] .. offsets[i + 1]`, i.e. doubles `3 * offsets[i] .. 3 * offsets[i + 1]`.
/// `points[0]` of a curve is its seam; a closed curve does not repeat it at the end. Both buffers
/// are written, or neither. Nullability: a buffer may be NULL when its capacity is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_points(
    layers: *const appg_layers,
    xyz: *mut f64,
    xyz_capacity: usize,
    xyz_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let xyz = Buffer::new(xyz, xyz_capacity, xyz_len, "xyz")?;
        let offsets = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let layers = input(layers, "layers")?;
        let (points, starts) = flatten(layers.layers.curves.iter().map(|c| &c.points))?;
        fill2(xyz, &layers.origin.in_unit(args::xyz(&points)), offsets, &starts)
    })
}

/// Per-curve figures (centre, level, length, level index, closed) into `curves`; `*len`
/// receives the curve count. Nullability: `curves` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_curves(
    layers: *const appg_layers,
    curves: *mut appg_curve_info,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(curves, capacity, len, "curves")?;
        let layers = input(layers, "layers")?;
        let info: Vec<appg_curve_info> = layers
            .layers
            .curves
            .iter()
            .map(|c| appg_curve_info {
                centre: layers.origin.point_in_unit(&c.centre),
                level: c.level,
                length: c.length,
                level_index: c.level_index,
                closed: c.closed,
            })
            .collect();
        fill(out, &info)
    })
}

/// Findings of slicing (levels moved off saddles, open curves, dropped tiny loops, ...), one per
/// line, NUL-terminated, into `text`; `*len` receives the size including the NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layers_warnings(
    layers: *const appg_layers,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let text_out = Buffer::new(text, capacity, len, "text")?;
        let layers = input(layers, "layers")?;
        fill_str(text_out, &layers.layers.warnings.join("\n"))
    })
}
