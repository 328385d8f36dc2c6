//! GraphGen through the ABI: the graph of curves, its branches, joints and topology report.

use super::args::{fill, fill2, fill_json, fill_str, flatten, input, output, put_handle, slice, Buffer};
use super::error::{appg_error, free_handle, guard};
use super::layers::appg_layers;
use super::mesh::appg_mesh;
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::graph_gen::{self, CurveGraph, TopologyReport};
use libc::c_char;

/// `appg_graph_branch_parents` value of a branch without parent (a root).
pub const APPG_NO_PARENT: u32 = u32::MAX;

/// The graph of curves (skeleton tree): nodes are curves, edges join curves bounding one band
/// of mesh. Immutable; shareable between threads.
pub struct appg_graph {
    pub(crate) graph: CurveGraph,
    pub(crate) origin: Origin,
}

/// Builds the curve graph of `layers`, sliced from `field` (`n_field` values, one per vertex of
/// `mesh`).
///
/// Nullability: no argument but `err` may be NULL. Ownership: on success `*out` is new; free it
/// with `appg_graph_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_build(
    mesh: *const appg_mesh,
    field: *const f64,
    n_field: usize,
    layers: *const appg_layers,
    out: *mut *mut appg_graph,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let field = slice(field, n_field, "field")?;
        let layers = input(layers, "layers")?;
        belongs(
            layers.origin.mesh,
            mesh.origin.id,
            "the layers were sliced from another mesh than this one",
        )?;
        put_handle(
            out,
            appg_graph {
                graph: graph_gen::build(&mesh.mesh, field, &layers.layers)?,
                origin: Origin::on(&mesh.origin).layers(layers.origin.id),
            },
        );
        Ok(())
    })
}

/// Frees a graph. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_free(graph: *mut appg_graph) {
    free_handle(graph)
}

/// The number of curves (nodes). Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_n_curves(
    graph: *const appg_graph,
    out: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out_out = output(out, "out")?;
        let graph = input(graph, "graph")?;
        out_out.write(graph.graph.n_curves);
        Ok(())
    })
}

/// The edges as `[lower, upper]` curve-index pairs, flat (2 per edge); `*len` receives
/// `2 * n_edges`. Nullability: `pairs` may be NULL when `capacity` is 0. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_edges(
    graph: *const appg_graph,
    pairs: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let pairs_out = Buffer::new(pairs, capacity, len, "pairs")?;
        let graph = input(graph, "graph")?;
        fill(pairs_out, graph.graph.edges.as_flattened())
    })
}

/// The joints: curves of degree >= 3, where branches split. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_joints(
    graph: *const appg_graph,
    curves: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let curves_out = Buffer::new(curves, capacity, len, "curves")?;
        let graph = input(graph, "graph")?;
        fill(curves_out, &graph.graph.joints)
    })
}

/// The branches as flat curve indices (bottom to top) plus offsets: branch `b` is
/// `curves[offsets[b] .. offsets[b + 1]]`, layer `j` of it is DataTree path `{b; j}`. Both
/// buffers are written, or neither. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_branches(
    graph: *const appg_graph,
    curves: *mut u32,
    curves_capacity: usize,
    curves_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let curves = Buffer::new(curves, curves_capacity, curves_len, "curves")?;
        let offsets = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let graph = input(graph, "graph")?;
        let (flat, starts) = flatten(graph.graph.branches.iter().map(|b| &b.curves))?;
        fill2(curves, &flat, offsets, &starts)
    })
}

/// Each branch's parent branch, `APPG_NO_PARENT` for a root; `*len` receives the branch count.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_branch_parents(
    graph: *const appg_graph,
    parents: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let parents_out = Buffer::new(parents, capacity, len, "parents")?;
        let graph = input(graph, "graph")?;
        let parents_of: Vec<u32> = graph
            .graph
            .branches
            .iter()
            .map(|b| b.parent.unwrap_or(APPG_NO_PARENT))
            .collect();
        fill(parents_out, &parents_of)
    })
}

/// For each curve its DataTree path `{branch; layer}`, flat (2 per curve); `*len` receives
/// `2 * n_curves`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_curve_paths(
    graph: *const appg_graph,
    paths: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let paths_out = Buffer::new(paths, capacity, len, "paths")?;
        let graph = input(graph, "graph")?;
        fill(paths_out, graph.graph.curve_path.as_flattened())
    })
}

/// The independent cycles (empty for a tree) as flat curve indices plus offsets. Both buffers are
/// written, or neither. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_cycles(
    graph: *const appg_graph,
    curves: *mut u32,
    curves_capacity: usize,
    curves_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let curves = Buffer::new(curves, curves_capacity, curves_len, "curves")?;
        let offsets = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let graph = input(graph, "graph")?;
        let (flat, starts) = flatten(&graph.graph.cycles)?;
        fill2(curves, &flat, offsets, &starts)
    })
}

/// The topology report (counts of curves, edges, branches, joints, leaves, roots, depth, class,
/// cycles) as a NUL-terminated JSON object into `json`; `*len` receives its size including the
/// NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_report_json(
    graph: *const appg_graph,
    json: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let json_out = Buffer::new(json, capacity, len, "json")?;
        let graph = input(graph, "graph")?;
        fill_json(json_out, &TopologyReport::new(&graph.graph))
    })
}

/// Findings of graph building, one per line, NUL-terminated, into `text`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_graph_warnings(
    graph: *const appg_graph,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let text_out = Buffer::new(text, capacity, len, "text")?;
        let graph = input(graph, "graph")?;
        fill_str(text_out, &graph.graph.warnings.join("\n"))
    })
}
