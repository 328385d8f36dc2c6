//! Lattice through the ABI: nodes `{branch; layer; k}` and woven struts over adjusted layers.

use super::args::{fill, fill2, fill_str, flatten, input, output, put_handle, Buffer};
use super::error::{appg_error, free_handle, guard, guard_options};
use super::graph::appg_graph;
use super::layers::appg_layers;
use super::mesh::appg_mesh;
use super::mirror::{code, codes, Mirror};
use super::monitor::{appg_monitor, stage};
use super::order::appg_order;
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::lattice::{Lattice, LatticeOptions, OffsetMode, StrutKind, WeaveDensity, WeavePattern};
use crate::options::Vocabulary;
use libc::c_char;
use serde::{Deserialize, Serialize};

/// `appg_lattice_options.offset_mode`: external nodes offset from the curve centre through the node.
pub const APPG_OFFSET_CENTRE_VECTOR: u32 = 0;
/// `appg_lattice_options.offset_mode`: along the mesh normal (needs the mesh in `appg_lattice_build`).
pub const APPG_OFFSET_SURFACE_NORMAL: u32 = 1;
/// `appg_lattice_options.offset_mode`: the ring's outward normal in the curve plane (for waisted curves).
pub const APPG_OFFSET_CURVE_NORMAL: u32 = 2;

/// Strut kinds (`appg_lattice_strut_kinds`, `appg_path_visit_kinds`): Fig. 8a zigzag in a layer.
pub const APPG_STRUT_HORIZONTAL_ZIGZAG: u32 = 0;
/// Fig. 8b: along the layer.
pub const APPG_STRUT_HORIZONTAL: u32 = 1;
/// Fig. 8c: zigzag between consecutive layers.
pub const APPG_STRUT_VERTICAL_ZIGZAG: u32 = 2;
/// Fig. 8d: internal lower node to external upper node.
pub const APPG_STRUT_INCLINED_ZIGZAG: u32 = 3;
/// Extruder off: a move between separate parts of the path.
pub const APPG_STRUT_TRAVEL: u32 = 4;

codes!(StrutKind {
    APPG_STRUT_HORIZONTAL_ZIGZAG => StrutKind::HorizontalZigzag,
    APPG_STRUT_HORIZONTAL => StrutKind::Horizontal,
    APPG_STRUT_VERTICAL_ZIGZAG => StrutKind::VerticalZigzag,
    APPG_STRUT_INCLINED_ZIGZAG => StrutKind::InclinedZigzag,
    APPG_STRUT_TRAVEL => StrutKind::Travel,
});

codes!(OffsetMode {
    APPG_OFFSET_CENTRE_VECTOR => OffsetMode::CentreVector,
    APPG_OFFSET_SURFACE_NORMAL => OffsetMode::SurfaceNormal,
    APPG_OFFSET_CURVE_NORMAL => OffsetMode::CurveNormal,
});

/// `appg_lattice_options.weave_pattern`: the paper's {0;1}.
pub const APPG_WEAVE_ZERO_ONE: u32 = 0;
/// `appg_lattice_options.weave_pattern`: {1;0}, the zigzags leaning the other way.
pub const APPG_WEAVE_ONE_ZERO: u32 = 1;
codes!(WeavePattern {
    APPG_WEAVE_ZERO_ONE => WeavePattern::ZeroOne,
    APPG_WEAVE_ONE_ZERO => WeavePattern::OneZero,
});

/// `appg_lattice_options.density`: all four strut types on every layer step (the default).
pub const APPG_DENSITY_FULL: u32 = 0;
/// `appg_lattice_options.density`: the full walk without each column's loop E_U, I_L, I_U: 2.9
/// struts per node, two thirds of the path, still stiff.
pub const APPG_DENSITY_BRACED: u32 = 1;
/// `appg_lattice_options.density`: vertical and horizontal zigzags alone, 1.5 struts per node
/// (the paper's path length per node), not stiff.
pub const APPG_DENSITY_SPARSE: u32 = 2;
codes!(WeaveDensity {
    APPG_DENSITY_FULL => WeaveDensity::Full,
    APPG_DENSITY_BRACED => WeaveDensity::Braced,
    APPG_DENSITY_SPARSE => WeaveDensity::Sparse,
});

/// Options of `appg_lattice_build`; start from `appg_lattice_options_default()`. The lattice owns
/// the strut facts: `appg_path_build` checks the struts against this range, and the exports
/// extrude this diameter, read from the lattice (no later stage asks for them again).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_lattice_options {
    /// Target arc length between nodes of a layer (mm; default 15).
    pub node_interval: f64,
    /// Distance of the external nodes from the internal ones (mm; the paper: 30).
    pub offset: f64,
    /// `APPG_OFFSET_CENTRE_VECTOR`, `APPG_OFFSET_SURFACE_NORMAL` or `APPG_OFFSET_CURVE_NORMAL`.
    #[serde(serialize_with = "code::serialize::<OffsetMode, _>")]
    #[serde(deserialize_with = "code::deserialize::<OffsetMode, _>")]
    pub offset_mode: u32,
    /// `APPG_WEAVE_ZERO_ONE` (the paper's {0;1}) or `APPG_WEAVE_ONE_ZERO`.
    #[serde(serialize_with = "code::serialize::<WeavePattern, _>")]
    #[serde(deserialize_with = "code::deserialize::<WeavePattern, _>")]
    pub weave_pattern: u32,
    /// Printable strut length range (mm; the paper: 10-80): node counts keep struts inside it.
    pub strut_min: f64,
    pub strut_max: f64,
    /// Diameter of an extruded strut (mm; default 2): the G-code's flow.
    pub strut_diameter: f64,
    /// `APPG_DENSITY_FULL` (every strut type on every layer), `APPG_DENSITY_BRACED` or
    /// `APPG_DENSITY_SPARSE`.
    #[serde(serialize_with = "code::serialize::<WeaveDensity, _>")]
    #[serde(deserialize_with = "code::deserialize::<WeaveDensity, _>")]
    pub density: u32,
}

impl Mirror for appg_lattice_options {
    type Options = LatticeOptions;
    const NAME: &'static str = "appg_lattice_options";
}

/// The default lattice options (15 mm nodes, 30 mm offset, centre vectors, pattern {0;1},
/// struts 10-80 mm of 2 mm diameter, full density). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_lattice_options_default() -> appg_lattice_options {
    guard_options(appg_lattice_options::defaults)
}

/// The woven lattice. Immutable; shareable between threads.
pub struct appg_lattice {
    pub(crate) lattice: Lattice,
    pub(crate) origin: Origin,
}

/// Builds the lattice over adjusted `layers` (from `appg_layers_adjust`) in `order`.
///
/// Nullability: `mesh` may be NULL unless `offset_mode` is `APPG_OFFSET_SURFACE_NORMAL` (then it
/// must be the mesh the layers were sliced from); the other pointers must not be NULL.
/// Ownership: on success `*out` is new; free it with `appg_lattice_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_build(
    mesh: *const appg_mesh,
    layers: *const appg_layers,
    graph: *const appg_graph,
    order: *const appg_order,
    options: *const appg_lattice_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_lattice,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let (layers, graph, order) = (input(layers, "layers")?, input(graph, "graph")?, input(order, "order")?);
        let options = input(options, "options")?.checked()?;
        let adjusted = (layers.origin.graph, layers.origin.order) == (graph.origin.id, order.origin.id);
        belongs(
            u64::from(adjusted),
            1,
            "the layers were not adjusted along this graph and order: give the layers appg_layers_adjust made of them",
        )?;
        if let Some(m) = mesh.as_ref() {
            belongs(
                layers.origin.mesh,
                m.origin.id,
                "the layers were sliced from another mesh than this one",
            )?;
        }
        let (l, g, o) = (&layers.layers, &graph.graph, &order.order);
        let lattice = stage(monitor, "lattice", |m| {
            Lattice::build_monitored(mesh.as_ref().map(|m| &m.mesh), l, g, o, &options, m)
        })?;
        let origin = Origin::on(&layers.origin)
            .layers(layers.origin.id)
            .graph(graph.origin.id)
            .order(order.origin.id);
        put_handle(out, appg_lattice { lattice, origin });
        Ok(())
    })
}

/// Frees a lattice. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_free(lattice: *mut appg_lattice) {
    free_handle(lattice)
}

/// Node positions as `x, y, z` doubles; `*len` receives `3 * n_nodes`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_nodes(
    lattice: *const appg_lattice,
    xyz: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let xyz_out = Buffer::new(xyz, capacity, len, "xyz")?;
        let lattice = input(lattice, "lattice")?;
        fill(xyz_out, &lattice.origin.in_unit(lattice.lattice.node_xyz()))
    })
}

/// Node paths as `branch, layer, k, external` quadruples (the DataTree path `{branch; layer}`,
/// the column `k` on the layer, 1 for an external node); `*len` receives `4 * n_nodes`.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_node_paths(
    lattice: *const appg_lattice,
    paths: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let paths_out = Buffer::new(paths, capacity, len, "paths")?;
        let lattice = input(lattice, "lattice")?;
        fill(paths_out, &lattice.lattice.node_paths())
    })
}

/// Struts as directed `a, b` node pairs in printing order; `*len` receives `2 * n_struts`.
/// Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_struts(
    lattice: *const appg_lattice,
    pairs: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let pairs_out = Buffer::new(pairs, capacity, len, "pairs")?;
        let lattice = input(lattice, "lattice")?;
        fill(pairs_out, &lattice.lattice.strut_pairs())
    })
}

/// What the build left out and why, one finding per line, NUL-terminated, into `text` (empty when
/// nothing was left out): a layer too short for any ring of printable struts (the top of a dome
/// between branches) gets no nodes, so no node path names its layer. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_warnings(
    lattice: *const appg_lattice,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let text_out = Buffer::new(text, capacity, len, "text")?;
        let lattice = input(lattice, "lattice")?;
        fill_str(text_out, &lattice.lattice.warnings.join("\n"))
    })
}

/// The joints woven into the lattice, where one layer carries the first layers of several
/// branches, as flat curve indices plus offsets: joint `i` is `curves[offsets[i] ..
/// offsets[i + 1]]`, the parent curve and then the first curve of each child branch. Both buffers
/// are written, or neither. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_joints(
    lattice: *const appg_lattice,
    curves: *mut u32,
    curves_capacity: usize,
    curves_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    let out = (
        curves,
        curves_capacity,
        curves_len,
        offsets,
        offsets_capacity,
        offsets_len,
    );
    articulations(lattice, out, err, |l| {
        l.joints
            .iter()
            .map(|j| articulation(j.parent_curve, &j.children))
            .collect()
    })
}

/// The merges woven into the lattice (cyclic inputs: a joint in reverse, where the top layers of
/// several branches carry one merged layer), as flat curve indices plus offsets: merge `i` is
/// `curves[offsets[i] .. offsets[i + 1]]`, the merged curve and then each top curve merging into
/// it. Both buffers are written, or neither. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_merges(
    lattice: *const appg_lattice,
    curves: *mut u32,
    curves_capacity: usize,
    curves_len: *mut usize,
    offsets: *mut u32,
    offsets_capacity: usize,
    offsets_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    let out = (
        curves,
        curves_capacity,
        curves_len,
        offsets,
        offsets_capacity,
        offsets_len,
    );
    articulations(lattice, out, err, |l| {
        l.merges
            .iter()
            .map(|m| articulation(m.child_curve, &m.parents))
            .collect()
    })
}

/// The two output buffers of a values + offsets export: pointer, capacity, length each.
type GroupsOut = (*mut u32, usize, *mut usize, *mut u32, usize, *mut usize);

/// Writes the lattice's articulations that `groups` lists, as values + offsets.
unsafe fn articulations(
    lattice: *const appg_lattice,
    (curves, curves_capacity, curves_len, offsets, offsets_capacity, offsets_len): GroupsOut,
    err: *mut *mut appg_error,
    groups: fn(&Lattice) -> Vec<Vec<u32>>,
) -> appg_status {
    guard(err, || {
        let curves = Buffer::new(curves, curves_capacity, curves_len, "curves")?;
        let offsets = Buffer::new(offsets, offsets_capacity, offsets_len, "offsets")?;
        let (flat, starts) = flatten(groups(&input(lattice, "lattice")?.lattice))?;
        fill2(curves, &flat, offsets, &starts)
    })
}

/// One articulation's curves: the curve the others meet, then theirs.
fn articulation<B>(curve: u32, others: &[(u32, B)]) -> Vec<u32> {
    std::iter::once(curve).chain(others.iter().map(|o| o.0)).collect()
}

/// Each strut's kind (`APPG_STRUT_*`); `*len` receives `n_struts`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_lattice_strut_kinds(
    lattice: *const appg_lattice,
    kinds: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let kinds_out = Buffer::new(kinds, capacity, len, "kinds")?;
        let lattice = input(lattice, "lattice")?;
        let k: Vec<u32> = lattice.lattice.struts.iter().map(|s| s.kind.code()).collect();
        fill(kinds_out, &k)
    })
}
