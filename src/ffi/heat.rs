//! HeatMethod through the ABI: a factorised solver per mesh, geodesic distances and layer fields.

use super::args::{fill, fill_str, input, output, put_handle, slice, Buffer};
use super::ends::appg_ends;
use super::error::{appg_error, free_handle, guard, guard_options};
use super::mesh::appg_mesh;
use super::mirror::{code, codes, flag, tagged, Mirror, Tagged};
use super::monitor::{appg_monitor, stage};
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::heat_method::{FieldKind, FieldOptions, HeatBoundary, HeatOptions, HeatSolver, LayerField};
use libc::c_char;
use serde::{Deserialize, Serialize};

/// `appg_heat_options.boundary`: no heat flux through the boundary.
pub const APPG_HEAT_BOUNDARY_NEUMANN: u32 = 0;
/// `appg_heat_options.boundary`: every boundary loop held at 0.
pub const APPG_HEAT_BOUNDARY_DIRICHLET: u32 = 1;
/// `appg_heat_options.boundary`: the mean of the Neumann and Dirichlet solutions.
pub const APPG_HEAT_BOUNDARY_AVERAGE: u32 = 2;
codes!(HeatBoundary {
    APPG_HEAT_BOUNDARY_NEUMANN => HeatBoundary::Neumann,
    APPG_HEAT_BOUNDARY_DIRICHLET => HeatBoundary::Dirichlet,
    APPG_HEAT_BOUNDARY_AVERAGE => HeatBoundary::Average,
});

/// `appg_field_options.kind`: the geodesic distance from the source.
pub const APPG_FIELD_GEODESIC: u32 = 0;
/// `appg_field_options.kind`: every sink an isoline a whole number of layers up.
pub const APPG_FIELD_EQUALISED: u32 = 1;
codes!(FieldKind {
    APPG_FIELD_GEODESIC => FieldKind::Geodesic,
    APPG_FIELD_EQUALISED => FieldKind::Equalised,
});

/// `appg_layer_spacing.kind`: `value` is the distance between layers (mm).
pub const APPG_SPACING_INTERVAL: u32 = 0;
/// `appg_layer_spacing.kind`: `value` is the number of levels from the source to the farthest
/// sink (a whole number >= 2).
pub const APPG_SPACING_COUNT: u32 = 1;

/// Options of `appg_heat_solver_new`; start from `appg_heat_options_default()`. The heat method
/// owns these; no later stage asks for them again.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_heat_options {
    /// `m` in the heat time step `t = m h^2` (h: mean edge length); > 0.
    pub time_step_factor: f64,
    /// One of `APPG_HEAT_BOUNDARY_*`.
    #[serde(serialize_with = "code::serialize::<HeatBoundary, _>")]
    #[serde(deserialize_with = "code::deserialize::<HeatBoundary, _>")]
    pub boundary: u32,
    /// 1: solve on the intrinsic Delaunay triangulation (for meshes with obtuse or sliver
    /// triangles); 0 (the default): on the mesh's own triangles.
    #[serde(with = "flag")]
    pub intrinsic_delaunay: u32,
}

impl Mirror for appg_heat_options {
    type Options = HeatOptions;
    const NAME: &'static str = "appg_heat_options";
}

/// The default heat options. Thread-safe.
#[no_mangle]
pub extern "C" fn appg_heat_options_default() -> appg_heat_options {
    guard_options(appg_heat_options::defaults)
}

/// The layer spacing: one value, which the layer field resolves into the interval that it rounds
/// the sinks to and that `appg_layers_slice` cuts at.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_layer_spacing {
    /// `APPG_SPACING_INTERVAL` or `APPG_SPACING_COUNT`.
    pub kind: u32,
    /// The interval (mm) or the count, by `kind`.
    pub value: f64,
}

impl Tagged for appg_layer_spacing {
    const KINDS: &'static [(u32, &'static str)] = &[(APPG_SPACING_INTERVAL, "interval"), (APPG_SPACING_COUNT, "count")];
    const WHAT: &'static str = "layer spacing";
    fn parts(&self) -> (u32, f64) {
        (self.kind, self.value)
    }
    fn from_parts(kind: u32, value: f64) -> Self {
        appg_layer_spacing { kind, value }
    }
}

/// Options of `appg_heat_solver_layer_field`; start from `appg_field_options_default()`. The
/// layer field owns the layer spacing: the layers sliced from the field take its interval.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_field_options {
    /// `APPG_FIELD_GEODESIC` or `APPG_FIELD_EQUALISED`.
    #[serde(serialize_with = "code::serialize::<FieldKind, _>")]
    #[serde(deserialize_with = "code::deserialize::<FieldKind, _>")]
    pub kind: u32,
    #[serde(with = "tagged")]
    pub spacing: appg_layer_spacing,
}

impl Mirror for appg_field_options {
    type Options = FieldOptions;
    const NAME: &'static str = "appg_field_options";
}

/// The default field options (equalised, 20 mm layers). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_field_options_default() -> appg_field_options {
    guard_options(appg_field_options::defaults)
}

/// A heat-method solver factorised for one mesh. Immutable: any number of threads may solve on
/// one solver at once.
pub struct appg_heat_solver {
    solver: HeatSolver,
    origin: Origin,
}

/// A layer field: one value per vertex (mm, 0 on the source) with per-sink figures. Immutable.
pub struct appg_layer_field {
    pub(crate) field: LayerField,
    pub(crate) origin: Origin,
}

/// Builds the operators and factorises the heat and Poisson systems of `mesh` (the expensive
/// step; every later solve reuses it).
///
/// Nullability: `mesh`, `options` and `out` must not be NULL. Ownership: on success `*out` is a
/// new solver (it keeps its own copy of what it needs: the mesh may be freed) that the caller
/// frees with `appg_heat_solver_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_heat_solver_new(
    mesh: *const appg_mesh,
    options: *const appg_heat_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_heat_solver,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let options = input(options, "options")?.checked()?;
        put_handle(
            out,
            appg_heat_solver {
                solver: stage(monitor, "heat method: precompute", |m| {
                    HeatSolver::new_monitored(&mesh.mesh, &options, m)
                })?,
                origin: Origin::on(&mesh.origin),
            },
        );
        Ok(())
    })
}

/// Frees a heat solver. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_heat_solver_free(solver: *mut appg_heat_solver) {
    free_handle(solver)
}

/// The geodesic distance (mm) from the vertex set `sources` to every vertex, into `distance`, a
/// caller buffer of at least `n_vertices` doubles (checked before solving); `*len` receives
/// `n_vertices`. The distance is exactly 0 on the sources and on vertices no face uses.
///
/// Nullability: `sources` must hold `n_sources >= 1` indices; `len` must not be NULL. Thread-safe:
/// several threads may call this on one solver at once.
#[no_mangle]
pub unsafe extern "C" fn appg_heat_solver_distance(
    solver: *const appg_heat_solver,
    sources: *const u32,
    n_sources: usize,
    distance: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let mut out = Buffer::new(distance, capacity, len, "distance")?;
        let solver = input(solver, "solver")?;
        let sources = slice(sources, n_sources, "sources")?;
        out.require(solver.solver.n_vertices())?;
        fill(out, &solver.solver.distance(sources)?)
    })
}

/// The layer field of `options.kind` from the source of `ends` towards its sinks, its spacing
/// resolved into the interval `appg_layer_field_interval` gives (and `appg_layers_slice` uses).
///
/// Nullability: `solver`, `ends`, `options` and `out` must not be NULL; `ends` must come from the
/// solver's mesh. Ownership: on success `*out` is a new field the caller frees with
/// `appg_layer_field_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_heat_solver_layer_field(
    solver: *const appg_heat_solver,
    ends: *const appg_ends,
    options: *const appg_field_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_layer_field,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let solver = input(solver, "solver")?;
        let ends = input(ends, "ends")?;
        let options = input(options, "options")?.checked()?;
        belongs(
            ends.origin.mesh,
            solver.origin.mesh,
            "the ends were chosen on another mesh than the heat solver's",
        )?;
        put_handle(
            out,
            appg_layer_field {
                field: stage(monitor, "heat method: layer field", |m| {
                    solver.solver.layer_field_monitored(&ends.ends, &options, m)
                })?,
                origin: Origin::on(&solver.origin),
            },
        );
        Ok(())
    })
}

/// The distance between layers (mm) the field's spacing resolved to: its sinks lie on multiples
/// of it. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_interval(
    field: *const appg_layer_field,
    interval: *mut f64,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let interval_out = output(interval, "interval")?;
        let field = input(field, "field")?;
        interval_out.write(field.field.layer_interval);
        Ok(())
    })
}

/// Frees a layer field. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_free(field: *mut appg_layer_field) {
    free_handle(field)
}

/// The field's value per vertex (mm) into `values`; `*len` receives `n_vertices`. This array is
/// what `appg_graph_build` takes (and `appg_layers_slice_values`, for a host that edits it).
/// Nullability: `values` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_values(
    field: *const appg_layer_field,
    values: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let values_out = Buffer::new(values, capacity, len, "values")?;
        let field = input(field, "field")?;
        fill(values_out, &field.field.values)
    })
}

/// The field value on each sink (one per sink of the `ends` it was made from); `*len` receives
/// the sink count. Nullability: `values` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_sink_values(
    field: *const appg_layer_field,
    values: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let values_out = Buffer::new(values, capacity, len, "values")?;
        let field = input(field, "field")?;
        fill(values_out, &field.field.sink_values)
    })
}

/// The number of layers from the source to each sink; `*len` receives the sink count.
/// Nullability: `layers` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_sink_layers(
    field: *const appg_layer_field,
    layers: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let layers_out = Buffer::new(layers, capacity, len, "layers")?;
        let field = input(field, "field")?;
        fill(layers_out, &field.field.sink_layers)
    })
}

/// Findings about the field (a branch too short to blend, ...), one per line, NUL-terminated,
/// into `text`; `*len` receives the size including the NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_warnings(
    field: *const appg_layer_field,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let text_out = Buffer::new(text, capacity, len, "text")?;
        let field = input(field, "field")?;
        fill_str(text_out, &field.field.warnings.join("\n"))
    })
}
