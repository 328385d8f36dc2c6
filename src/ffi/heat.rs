//! HeatMethod through the ABI: a factorised solver per mesh, geodesic distances and layer fields.

use super::args::{fill, fill_str, input, output, put_handle, slice, Buffer};
use super::ends::appg_ends;
use super::error::{appg_error, free_handle, guard, guard_options, Failure, FfiResult};
use super::mesh::appg_mesh;
use super::status::appg_status;
use crate::heat_method::{FieldKind, HeatBoundary, HeatOptions, HeatSolver, LayerField};
use std::ffi::c_char;

/// `appg_heat_options.boundary`: no heat flux through the boundary.
pub const APPG_HEAT_BOUNDARY_NEUMANN: u32 = 0;
/// `appg_heat_options.boundary`: every boundary loop held at 0.
pub const APPG_HEAT_BOUNDARY_DIRICHLET: u32 = 1;
/// `appg_heat_options.boundary`: the mean of the Neumann and Dirichlet solutions.
pub const APPG_HEAT_BOUNDARY_AVERAGE: u32 = 2;

/// `kind` of `appg_heat_solver_layer_field`: the geodesic distance from the source.
pub const APPG_FIELD_GEODESIC: u32 = 0;
/// `kind` of `appg_heat_solver_layer_field`: every sink an isoline a whole number of layers up.
pub const APPG_FIELD_EQUALISED: u32 = 1;

/// Options of `appg_heat_solver_new`; start from `appg_heat_options_default()`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_heat_options {
    /// `m` in the heat time step `t = m h^2` (h: mean edge length); > 0.
    pub time_step_factor: f64,
    /// One of `APPG_HEAT_BOUNDARY_*`.
    pub boundary: u32,
    /// 1: solve on the intrinsic Delaunay triangulation (for meshes with obtuse or sliver
    /// triangles); 0 (the default): on the mesh's own triangles.
    pub intrinsic_delaunay: u32,
}

impl appg_heat_options {
    fn checked(&self) -> FfiResult<HeatOptions> {
        let boundary = match self.boundary {
            APPG_HEAT_BOUNDARY_NEUMANN => HeatBoundary::Neumann,
            APPG_HEAT_BOUNDARY_DIRICHLET => HeatBoundary::Dirichlet,
            APPG_HEAT_BOUNDARY_AVERAGE => HeatBoundary::Average,
            b => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("boundary {b} is not an APPG_HEAT_BOUNDARY_* value (0, 1 or 2)"),
                ))
            }
        };
        let intrinsic_delaunay = match self.intrinsic_delaunay {
            0 => false,
            1 => true,
            x => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("intrinsic_delaunay {x} is neither 0 nor 1"),
                ))
            }
        };
        Ok(HeatOptions {
            time_step_factor: self.time_step_factor,
            boundary,
            intrinsic_delaunay,
        })
    }
}

/// The default heat options. Thread-safe.
#[no_mangle]
pub extern "C" fn appg_heat_options_default() -> appg_heat_options {
    guard_options(|| {
        let o = HeatOptions::default();
        appg_heat_options {
            time_step_factor: o.time_step_factor,
            boundary: match o.boundary {
                HeatBoundary::Neumann => APPG_HEAT_BOUNDARY_NEUMANN,
                HeatBoundary::Dirichlet => APPG_HEAT_BOUNDARY_DIRICHLET,
                HeatBoundary::Average => APPG_HEAT_BOUNDARY_AVERAGE,
            },
            intrinsic_delaunay: u32::from(o.intrinsic_delaunay),
        }
    })
}

/// A heat-method solver factorised for one mesh. Immutable: any number of threads may solve on
/// one solver at once.
pub struct appg_heat_solver {
    solver: HeatSolver,
}

/// A layer field: one value per vertex (mm, 0 on the source) with per-sink figures. Immutable.
pub struct appg_layer_field {
    field: LayerField,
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
    out: *mut *mut appg_heat_solver,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let mesh = input(mesh, "mesh")?;
        let options = input(options, "options")?.checked()?;
        let out = output(out, "out")?;
        put_handle(
            out,
            appg_heat_solver {
                solver: HeatSolver::new(&mesh.mesh, &options)?,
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
        let solver = input(solver, "solver")?;
        let sources = slice(sources, n_sources, "sources")?;
        let mut out = Buffer::new(distance, capacity, len, "distance")?;
        out.require(solver.solver.n_vertices())?;
        fill(out, &solver.solver.distance(sources)?)
    })
}

/// The layer field of `kind` (`APPG_FIELD_GEODESIC` or `APPG_FIELD_EQUALISED`) from the source
/// of `ends` towards its sinks, for slicing every `layer_interval` mm.
///
/// Nullability: `solver`, `ends` and `out` must not be NULL; `ends` must come from the solver's
/// mesh. Ownership: on success `*out` is a new field the caller frees with
/// `appg_layer_field_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_heat_solver_layer_field(
    solver: *const appg_heat_solver,
    ends: *const appg_ends,
    kind: u32,
    layer_interval: f64,
    out: *mut *mut appg_layer_field,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let solver = input(solver, "solver")?;
        let ends = input(ends, "ends")?;
        let out = output(out, "out")?;
        let kind = match kind {
            APPG_FIELD_GEODESIC => FieldKind::Geodesic,
            APPG_FIELD_EQUALISED => FieldKind::Equalised,
            k => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("kind {k} is neither APPG_FIELD_GEODESIC (0) nor APPG_FIELD_EQUALISED (1)"),
                ))
            }
        };
        put_handle(
            out,
            appg_layer_field {
                field: solver.solver.layer_field(&ends.ends, kind, layer_interval)?,
            },
        );
        Ok(())
    })
}

/// Frees a layer field. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_layer_field_free(field: *mut appg_layer_field) {
    free_handle(field)
}

/// The field's value per vertex (mm) into `values`; `*len` receives `n_vertices`. This array is
/// what `appg_layers_slice` and `appg_graph_build` take (a host may edit it in between).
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
        let field = input(field, "field")?;
        fill(Buffer::new(values, capacity, len, "values")?, &field.field.values)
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
        let field = input(field, "field")?;
        fill(Buffer::new(values, capacity, len, "values")?, &field.field.sink_values)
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
        let field = input(field, "field")?;
        fill(Buffer::new(layers, capacity, len, "layers")?, &field.field.sink_layers)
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
        let field = input(field, "field")?;
        fill_str(
            Buffer::new(text, capacity, len, "text")?,
            &field.field.warnings.join("\n"),
        )
    })
}
