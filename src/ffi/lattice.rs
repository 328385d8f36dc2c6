//! Lattice through the ABI: nodes `{branch; layer; k}` and woven struts over adjusted layers.

use super::args::{fill, input, output, put_handle, Buffer};
use super::error::{appg_error, free_handle, guard, guard_options, Failure, FfiResult};
use super::graph::appg_graph;
use super::layers::appg_layers;
use super::mesh::appg_mesh;
use super::order::appg_order;
use super::status::appg_status;
use crate::lattice::{Lattice, LatticeOptions, OffsetMode, StrutKind};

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

// The numbers are `StrutKind::code()`: a kind added there without its constant here fails to build.
const _: () = {
    assert!(APPG_STRUT_HORIZONTAL_ZIGZAG == StrutKind::HorizontalZigzag.code());
    assert!(APPG_STRUT_HORIZONTAL == StrutKind::Horizontal.code());
    assert!(APPG_STRUT_VERTICAL_ZIGZAG == StrutKind::VerticalZigzag.code());
    assert!(APPG_STRUT_INCLINED_ZIGZAG == StrutKind::InclinedZigzag.code());
    assert!(APPG_STRUT_TRAVEL == StrutKind::Travel.code());
    assert!(StrutKind::ALL.len() == 5);
};

/// Options of `appg_lattice_build`; start from `appg_lattice_options_default()`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_lattice_options {
    /// Target arc length between nodes of a layer (mm).
    pub node_interval: f64,
    /// Distance of the external nodes from the internal ones (mm; the paper: 30).
    pub offset: f64,
    /// `APPG_OFFSET_CENTRE_VECTOR`, `APPG_OFFSET_SURFACE_NORMAL` or `APPG_OFFSET_CURVE_NORMAL`.
    pub offset_mode: u32,
    /// Weaving pattern: 0 = the paper's {0;1}, 1 = {1;0} (zigzags leaning the other way).
    pub weave_pattern: u32,
    /// Printable strut length range (mm; the paper: 10-80): node counts keep struts inside it.
    /// Keep equal to the path options' range.
    pub strut_min: f64,
    pub strut_max: f64,
}

impl appg_lattice_options {
    fn checked(&self) -> FfiResult<LatticeOptions> {
        let bad = |what: &str, v: u32| {
            Failure::new(
                appg_status::InvalidArgument,
                format!("{what} {v} is not one of the documented values"),
            )
        };
        Ok(LatticeOptions {
            node_interval: self.node_interval,
            offset: self.offset,
            offset_mode: match self.offset_mode {
                APPG_OFFSET_CENTRE_VECTOR => OffsetMode::CentreVector,
                APPG_OFFSET_SURFACE_NORMAL => OffsetMode::SurfaceNormal,
                APPG_OFFSET_CURVE_NORMAL => OffsetMode::CurveNormal,
                m => return Err(bad("offset_mode", m)),
            },
            weave_pattern: match self.weave_pattern {
                0 => [0, 1],
                1 => [1, 0],
                w => return Err(bad("weave_pattern", w)),
            },
            strut_min: self.strut_min,
            strut_max: self.strut_max,
        })
    }
}

/// The default lattice options (30 mm nodes, 30 mm offset, centre vectors, pattern {0;1}). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_lattice_options_default() -> appg_lattice_options {
    guard_options(|| {
        let o = LatticeOptions::default();
        appg_lattice_options {
            node_interval: o.node_interval,
            offset: o.offset,
            offset_mode: match o.offset_mode {
                OffsetMode::CentreVector => APPG_OFFSET_CENTRE_VECTOR,
                OffsetMode::SurfaceNormal => APPG_OFFSET_SURFACE_NORMAL,
                OffsetMode::CurveNormal => APPG_OFFSET_CURVE_NORMAL,
            },
            weave_pattern: u32::from(o.weave_pattern != [0, 1]),
            strut_min: o.strut_min,
            strut_max: o.strut_max,
        }
    })
}

/// The woven lattice. Immutable; shareable between threads.
pub struct appg_lattice {
    pub(crate) lattice: Lattice,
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
    out: *mut *mut appg_lattice,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let (layers, graph, order) = (input(layers, "layers")?, input(graph, "graph")?, input(order, "order")?);
        let options = input(options, "options")?.checked()?;
        let out = output(out, "out")?;
        let (l, g, o) = (&layers.layers, &graph.graph, &order.order);
        let lattice = match mesh.as_ref() {
            Some(m) => Lattice::build_on_mesh(&m.mesh, l, g, o, &options)?,
            None => Lattice::build(l, g, o, &options)?,
        };
        put_handle(out, appg_lattice { lattice });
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
        let lattice = input(lattice, "lattice")?;
        fill(Buffer::new(xyz, capacity, len, "xyz")?, &lattice.lattice.node_xyz())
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
        let lattice = input(lattice, "lattice")?;
        fill(
            Buffer::new(paths, capacity, len, "paths")?,
            &lattice.lattice.node_paths(),
        )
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
        let lattice = input(lattice, "lattice")?;
        fill(
            Buffer::new(pairs, capacity, len, "pairs")?,
            &lattice.lattice.strut_pairs(),
        )
    })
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
        let lattice = input(lattice, "lattice")?;
        let k: Vec<u32> = lattice.lattice.struts.iter().map(|s| s.kind.code()).collect();
        fill(Buffer::new(kinds, capacity, len, "kinds")?, &k)
    })
}
