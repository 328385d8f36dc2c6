//! The source (printing base) and sinks (other tube ends) of a mesh, chosen once and passed to
//! the heat method.

use super::args::{fill, fill2, fill_str, flatten, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard, Failure};
use super::mesh::appg_mesh;
use super::origin::Origin;
use super::status::appg_status;
use crate::mesh::{EndsOptions, SourceSelection, SourceSinks};
use libc::c_char;

/// The chosen source and sinks as vertex sets. Immutable; shareable between threads.
pub struct appg_ends {
    pub(crate) ends: SourceSinks,
    pub(crate) origin: Origin,
}

/// Chooses the source and sinks of `mesh`.
///
/// Source: the explicit vertex set `source_vertices` when `n_source_vertices > 0` (compas_slicer's
/// `boundaryLOW.json`; `source_loop` must then be -1), else boundary loop `source_loop`, else
/// (`source_loop == -1`) the loop with the lowest mean z. Sinks: the vertex set `sink_vertices`
/// (split by boundary loop) when `n_sink_vertices > 0`, else every other boundary loop.
///
/// Nullability: arrays may be NULL when their length is 0; `mesh` and `out` must not be NULL.
/// Ownership: on success `*out` is new; free it with `appg_ends_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_select(
    mesh: *const appg_mesh,
    source_loop: i64,
    source_vertices: *const u32,
    n_source_vertices: usize,
    sink_vertices: *const u32,
    n_sink_vertices: usize,
    out: *mut *mut appg_ends,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let source_vertices = slice(source_vertices, n_source_vertices, "source_vertices")?;
        let sink_vertices = slice(sink_vertices, n_sink_vertices, "sink_vertices")?;
        let selection = match (source_loop, source_vertices.is_empty()) {
            (-1, true) => SourceSelection::Auto,
            (-1, false) => SourceSelection::Vertices(source_vertices.to_vec()),
            (i, true) if i >= 0 => SourceSelection::Loop(i as usize),
            (i, false) if i >= 0 => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!(
                        "source_loop {i} and {} source vertices: give one of them (source_loop -1 with the vertices)",
                        source_vertices.len()
                    ),
                ))
            }
            (i, _) => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("source_loop {i} is no loop: give a loop index >= 0, or -1 (the lowest loop, or the source vertices)"),
                ))
            }
        };
        let options = EndsOptions {
            source: selection,
            sinks: (!sink_vertices.is_empty()).then(|| sink_vertices.to_vec()),
        };
        put_handle(
            out,
            appg_ends {
                ends: SourceSinks::select(&mesh.mesh, &options)?,
                origin: Origin::on(&mesh.origin),
            },
        );
        Ok(())
    })
}

/// Frees a source/sinks selection. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_free(ends: *mut appg_ends) {
    free_handle(ends)
}

/// The source vertices into `vertices`; `*len` receives their count.
/// Nullability: `vertices` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_source(
    ends: *const appg_ends,
    vertices: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let vertices_out = Buffer::new(vertices, capacity, len, "vertices")?;
        let ends = input(ends, "ends")?;
        fill(vertices_out, &ends.ends.source)
    })
}

/// The boundary loop the source is, or -1 when it is an explicit vertex set on no single loop.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_source_loop(
    ends: *const appg_ends,
    out: *mut i64,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let ends = input(ends, "ends")?;
        out_out.write(ends.ends.source_loop.map_or(-1, |l| l as i64));
        Ok(())
    })
}

/// The sinks as flat vertex indices plus offsets: sink `i` is `vertices[offsets[i] .. offsets[i + 1]]`.
/// Both buffers are written, or neither. Nullability: a buffer may be NULL when its capacity is 0.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_sinks(
    ends: *const appg_ends,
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
        let ends = input(ends, "ends")?;
        let (flat, starts) = flatten(&ends.ends.sinks)?;
        fill2(vertices, &flat, offsets, &starts)
    })
}

/// Findings about the chosen ends (a source not facing down, a loop far from planar), one per
/// line, as a NUL-terminated string into `text`; `*len` receives its size including the NUL.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_ends_warnings(
    ends: *const appg_ends,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let text_out = Buffer::new(text, capacity, len, "text")?;
        let ends = input(ends, "ends")?;
        fill_str(text_out, &ends.ends.warnings.join("\n"))
    })
}
