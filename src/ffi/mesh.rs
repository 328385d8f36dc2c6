//! The mesh handle: construction from flat arrays or a file, and read-only accessors.

use super::args::{self, fill, fill2, flatten, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard, guard_options, Failure, FfiResult};
use super::mirror::{code, codes, Mirror};
use super::origin::Origin;
use super::status::appg_status;
use crate::mesh::{io, LengthUnit, Mesh, MeshOptions};
use libc::c_char;
use serde::{Deserialize, Serialize};

/// A validated, open, oriented triangle mesh. Immutable once made: every function taking a
/// `const appg_mesh *` may run on one mesh from several threads at once.
pub struct appg_mesh {
    pub(crate) mesh: Mesh,
    pub(crate) origin: Origin,
}

impl appg_mesh {
    pub(crate) fn new(mesh: Mesh) -> appg_mesh {
        let origin = Origin::mesh(mesh.unit().mm_per_unit());
        appg_mesh { mesh, origin }
    }
}

/// `appg_mesh_options.unit`: millimetres.
pub const APPG_UNIT_MILLIMETRE: u32 = 0;
/// `appg_mesh_options.unit`: centimetres.
pub const APPG_UNIT_CENTIMETRE: u32 = 1;
/// `appg_mesh_options.unit`: metres.
pub const APPG_UNIT_METRE: u32 = 2;
/// `appg_mesh_options.unit`: inches (25.4 mm).
pub const APPG_UNIT_INCH: u32 = 3;
/// `appg_mesh_options.unit`: feet (304.8 mm).
pub const APPG_UNIT_FOOT: u32 = 4;
codes!(LengthUnit {
    APPG_UNIT_MILLIMETRE => LengthUnit::Millimetre,
    APPG_UNIT_CENTIMETRE => LengthUnit::Centimetre,
    APPG_UNIT_METRE => LengthUnit::Metre,
    APPG_UNIT_INCH => LengthUnit::Inch,
    APPG_UNIT_FOOT => LengthUnit::Foot,
});

/// Options of `appg_mesh_new` and `appg_mesh_load`; start from `appg_mesh_options_default()`.
///
/// Units: every length option of the later stages (intervals, offset, strut range, ...) and every
/// measurement they report (distances, field values, lengths, the figures) is in mm, the printer's
/// and the robot's unit; coordinates (mesh positions, curve points and centres, lattice nodes,
/// path visits) come back in the mesh's `unit`, so they overlay the host's document.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_mesh_options {
    /// The unit of the coordinates (`APPG_UNIT_*`; a Rhino document's model unit).
    #[serde(serialize_with = "code::serialize::<LengthUnit, _>")]
    #[serde(deserialize_with = "code::deserialize::<LengthUnit, _>")]
    pub unit: u32,
    /// Merge vertices closer than this (in `unit`) before building, for unwelded seams; 0: no
    /// weld (coincident boundary vertices are then named in the mesh's warnings).
    pub weld_tolerance: f64,
}

impl Mirror for appg_mesh_options {
    type Options = MeshOptions;
    const NAME: &'static str = "appg_mesh_options";
}

/// The default mesh options (millimetres, no weld). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_mesh_options_default() -> appg_mesh_options {
    guard_options(appg_mesh_options::defaults)
}

/// `options`, or the defaults for NULL.
unsafe fn mesh_options(options: *const appg_mesh_options) -> FfiResult<MeshOptions> {
    match options.is_null() {
        true => Ok(MeshOptions::default()),
        false => input(options, "options")?.checked(),
    }
}

/// One boundary loop (an open tube end) of a mesh.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct appg_boundary_loop {
    /// Length-weighted centroid of the loop polygon (x, y, z).
    pub centroid: [f64; 3],
    /// Unit normal of the best-fit plane, pointing out of the opening.
    pub normal: [f64; 3],
    pub perimeter: f64,
    /// Mean z of the loop's vertices.
    pub mean_z: f64,
    /// Largest distance of a loop vertex from the best-fit plane.
    pub max_plane_deviation: f64,
    /// Number of vertices of the loop.
    pub n_vertices: usize,
}

impl super::args::Cleared for appg_boundary_loop {
    const CLEARED: Self = appg_boundary_loop {
        centroid: [0.0; 3],
        normal: [0.0; 3],
        perimeter: 0.0,
        mean_z: 0.0,
        max_plane_deviation: 0.0,
        n_vertices: 0,
    };
}

/// Builds a mesh from flat arrays: `xyz` holds `3 * n_vertices` coordinates, `indices` the
/// `n_indices` vertex indices of `n_faces` faces whose sizes (3 = triangle, 4 = quad, more = a
/// polygon fanned from its first vertex) are `face_sizes`; the sizes add up to `n_indices`.
/// Quads are split along their shorter diagonal.
///
/// Fails with APPG_STATUS_INVALID_MESH naming the first offending element (index out of range,
/// NaN coordinate, degenerate face, non-manifold edge or vertex, inconsistent orientation, ...).
///
/// Nullability: arrays may be NULL only when their length is 0; `out` must not be NULL.
/// Ownership: the arrays are copied; on success `*out` is a new mesh the caller frees with
/// `appg_mesh_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_new(
    xyz: *const f64,
    n_vertices: usize,
    indices: *const u32,
    n_indices: usize,
    face_sizes: *const u32,
    n_faces: usize,
    options: *const appg_mesh_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let n_coords = n_vertices.checked_mul(3).ok_or_else(|| {
            Failure::new(
                appg_status::InvalidArgument,
                format!("n_vertices {n_vertices} is larger than any array can be"),
            )
        })?;
        let xyz = slice(xyz, n_coords, "xyz")?;
        let indices = slice(indices, n_indices, "indices")?;
        let face_sizes = slice(face_sizes, n_faces, "face_sizes")?;
        let options = mesh_options(options)?;
        put_handle(
            out,
            appg_mesh::new(Mesh::from_flat_with(xyz, indices, face_sizes, &options)?),
        );
        Ok(())
    })
}

/// Reads a mesh file: `.obj` (polygons, `v/vt/vn` forms, negative indices), `.ply` (ascii or
/// binary) or `.stl` (ascii or binary; vertices welded by exact position), by extension.
///
/// Fails with APPG_STATUS_IO (cannot read), APPG_STATUS_PARSE (malformed content; the message
/// gives the file and the line or byte offset), APPG_STATUS_INVALID_MESH (the file's mesh is
/// invalid) or APPG_STATUS_INVALID_ARGUMENT (unknown extension, `path` not UTF-8).
///
/// Nullability: `path` (NUL-terminated UTF-8) and `out` must not be NULL. Ownership: on success
/// `*out` is a new mesh the caller frees with `appg_mesh_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_load(
    path: *const c_char,
    options: *const appg_mesh_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let path = args::string(path, "path")?;
        let options = mesh_options(options)?;
        put_handle(out, appg_mesh::new(Mesh::load_with(path, &options)?));
        Ok(())
    })
}

/// Writes the mesh to `path` as `.obj`, `.ply` or `.stl`, by extension. Fails with APPG_STATUS_IO when the file cannot be written and
/// APPG_STATUS_INVALID_ARGUMENT for another extension.
///
/// Nullability: `mesh` and `path` (NUL-terminated UTF-8) must not be NULL. Thread-safe (two
/// calls must not write the same file at once).
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_save(
    mesh: *const appg_mesh,
    path: *const c_char,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let mesh = input(mesh, "mesh")?;
        let path = args::string(path, "path")?;
        let ext = std::path::Path::new(path)
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        let write: fn(&Mesh, &str) -> crate::Result<()> = match ext.as_deref() {
            Some("obj") => |m, p| io::write_obj(m, p),
            Some("ply") => |m, p| io::write_ply(m, p),
            Some("stl") => |m, p| io::write_stl(m, p),
            _ => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("{path}: unknown mesh file type; expected .obj, .ply or .stl"),
                ))
            }
        };
        Ok(write(&mesh.mesh, path)?)
    })
}

/// Frees a mesh. NULL is a no-op; freeing twice is undefined. Handles made from the mesh (heat
/// solvers, ...) own what they need and stay valid.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_free(mesh: *mut appg_mesh) {
    free_handle(mesh)
}

/// Copies a mesh count into `*out`.
unsafe fn count(
    mesh: *const appg_mesh,
    out: *mut usize,
    err: *mut *mut appg_error,
    what: impl FnOnce(&Mesh) -> usize,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        out_out.write(what(&mesh.mesh));
        Ok(())
    })
}

/// Number of vertices (including unreferenced ones, which every stage ignores).
/// Nullability: no argument but `err` may be NULL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_n_vertices(
    mesh: *const appg_mesh,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    count(mesh, out, err, Mesh::n_vertices)
}

/// Number of triangles after triangulation. Nullability: no argument but `err` may be NULL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_n_triangles(
    mesh: *const appg_mesh,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    count(mesh, out, err, Mesh::n_triangles)
}

/// Number of input faces (before quads were split). Nullability: no argument but `err` may be NULL.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_n_faces(
    mesh: *const appg_mesh,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    count(mesh, out, err, Mesh::n_faces)
}

/// Number of boundary loops (open tube ends). Nullability: no argument but `err` may be NULL.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_n_boundary_loops(
    mesh: *const appg_mesh,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    count(mesh, out, err, |m| m.boundary_loops().len())
}

/// The genus of the surface (0 for a branching tube). Nullability: no argument but `err` may be
/// NULL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_genus(
    mesh: *const appg_mesh,
    out: *mut i64,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        out_out.write(mesh.mesh.topology().genus());
        Ok(())
    })
}

/// Vertex positions, 3 doubles (x, y, z) per vertex, into `xyz` (caller buffer of `capacity`
/// doubles); `*len` receives `3 * n_vertices`. BUFFER_TOO_SMALL leaves `xyz` untouched.
/// Nullability: `xyz` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_positions(
    mesh: *const appg_mesh,
    xyz: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(xyz, capacity, len, "xyz")?;
        let mesh = input(mesh, "mesh")?;
        fill(out, &mesh.origin.in_unit(args::xyz(mesh.mesh.positions())))
    })
}

/// Triangles, 3 vertex indices per triangle, consistently oriented, into `indices`; `*len`
/// receives `3 * n_triangles`. Nullability: `indices` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_triangles(
    mesh: *const appg_mesh,
    indices: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(indices, capacity, len, "indices")?;
        let mesh = input(mesh, "mesh")?;
        fill(out, mesh.mesh.triangles().as_flattened())
    })
}

/// For each triangle, the index of the input face it came from; `*len` receives `n_triangles`.
/// Nullability: `faces` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_triangle_faces(
    mesh: *const appg_mesh,
    faces: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(faces, capacity, len, "faces")?;
        let mesh = input(mesh, "mesh")?;
        fill(out, mesh.mesh.triangle_face())
    })
}

/// The boundary loops as flat vertex indices plus offsets: loop `i` is
/// `vertices[offsets[i] .. offsets[i + 1]]`, in the direction of the faces' orientation.
/// `*vertices_len` receives the total vertex count, `*offsets_len` `n_boundary_loops + 1`; both
/// buffers are written, or neither (BUFFER_TOO_SMALL). Nullability: a buffer may be NULL when its
/// capacity is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_boundary_loops(
    mesh: *const appg_mesh,
    vertices: *mut u32,
    vertices_capacity: usize,
    vertices_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let vertices = Buffer::new(vertices, vertices_capacity, vertices_len, "vertices")?;
        let offsets = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let mesh = input(mesh, "mesh")?;
        let (flat, starts) = flatten(mesh.mesh.boundary_loops().iter().map(|l| &l.vertices))?;
        fill2(vertices, &flat, offsets, &starts)
    })
}

/// The geometry of boundary loop `index` (0 .. n_boundary_loops - 1) into `*out`; an index out
/// of range is APPG_STATUS_INVALID_ARGUMENT. Nullability: `out` must not be NULL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_boundary_loop(
    mesh: *const appg_mesh,
    index: usize,
    out: *mut appg_boundary_loop,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let loops = mesh.mesh.boundary_loops();
        let l = loops.get(index).ok_or_else(|| {
            Failure::new(
                appg_status::InvalidArgument,
                format!(
                    "boundary loop {index} does not exist: the mesh has {} loops",
                    loops.len()
                ),
            )
        })?;
        out.write(appg_boundary_loop {
            centroid: mesh.origin.point_in_unit(&l.centroid),
            normal: l.normal.into(),
            perimeter: l.perimeter,
            mean_z: l.mean_z / mesh.origin.mm_per_unit,
            max_plane_deviation: l.max_plane_deviation,
            n_vertices: l.vertices.len(),
        });
        Ok(())
    })
}

/// The mesh's warnings (e.g. unreferenced vertices), one per line, as NUL-terminated UTF-8 into
/// `text` (caller buffer of `capacity` bytes); `*len` receives the byte count including the NUL.
/// Nullability: `text` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_mesh_warnings(
    mesh: *const appg_mesh,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(text, capacity, len, "text")?;
        let mesh = input(mesh, "mesh")?;
        let lines: Vec<String> = mesh.mesh.warnings().iter().map(|w| w.to_string()).collect();
        args::fill_str(out, &lines.join("\n"))
    })
}
