//! Path through the ABI: the lattice as one printable sequence of visits, with its report; and
//! the whole pipeline in one call.

use super::args::{self, fill, fill_json, input, output, put_handle, Buffer};
use super::error::{appg_error, free_handle, guard, guard_options};
use super::graph::appg_graph;
use super::lattice::appg_lattice;
use super::layers::appg_layers;
use super::mirror::{zero_is_none, Mirror};
use super::monitor::{appg_monitor, stage};
use super::origin::{belongs, Origin};
use super::status::appg_status;
use crate::options::Vocabulary;
use crate::path::{Figures, Path, PathOptions};
use libc::c_char;
use serde::{Deserialize, Serialize};

/// Options of `appg_path_build`; start from `appg_path_options_default()`. The strut range is
/// not one of them: the printability report checks the lattice's own (`appg_lattice_options`).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_path_options {
    /// Tool speed while extruding (m/s; the paper: 0.03).
    pub speed: f64,
    /// Tool speed of travels (m/s); <= 0: the printing speed.
    #[serde(with = "zero_is_none")]
    pub travel_speed: f64,
    /// Largest angle between the nozzle axis and gravity (degrees, (0, 90]).
    pub max_tilt_deg: f64,
    /// Dwell at each node after an extruded strut (s).
    pub dwell: f64,
}

impl Mirror for appg_path_options {
    type Options = PathOptions;
    const NAME: &'static str = "appg_path_options";
}

/// The default path options (the paper's: 0.03 m/s, 30 deg). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_path_options_default() -> appg_path_options {
    guard_options(appg_path_options::defaults)
}

/// The printing path with its printability report and figures. Immutable; shareable between threads.
pub struct appg_path {
    pub(crate) path: Path,
    pub(crate) figures: Figures,
    /// What `appg_pipeline_run` checked after the path, when its options asked.
    pub(crate) checks: Checks,
    pub(crate) origin: Origin,
}

/// The checks a pipeline run made after the path (none for `appg_path_build`).
#[derive(Default)]
pub(crate) struct Checks {
    pub robot: Option<crate::robot::Simulation>,
    pub structure: Option<crate::structure::StructureReport>,
}

/// Sequences the lattice into node visits with tool axes, speeds and travels, and checks
/// printability (strut lengths against the lattice's range, supports, tilts).
///
/// Nullability: no argument but `err` may be NULL; the handles must belong together.
/// Ownership: on success `*out` is new; free it with `appg_path_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_build(
    lattice: *const appg_lattice,
    graph: *const appg_graph,
    layers: *const appg_layers,
    options: *const appg_path_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let (lattice, graph, layers) = (
            input(lattice, "lattice")?,
            input(graph, "graph")?,
            input(layers, "layers")?,
        );
        let options = input(options, "options")?.checked()?;
        belongs(
            lattice.origin.layers,
            layers.origin.id,
            "the lattice was built from other layers than this path's",
        )?;
        belongs(
            lattice.origin.graph,
            graph.origin.id,
            "the lattice was built on another graph than this path's",
        )?;
        let (l, g, ly) = (&lattice.lattice, &graph.graph, &layers.layers);
        let path = stage(monitor, "path", |m| Path::build_monitored(l, g, ly, &options, m))?;
        let figures = Figures::compute(&lattice.lattice, &path, &layers.layers);
        let origin = Origin::on(&lattice.origin)
            .layers(layers.origin.id)
            .graph(graph.origin.id)
            .lattice(lattice.origin.id);
        put_handle(
            out,
            appg_path {
                path,
                figures,
                checks: Checks::default(),
                origin,
            },
        );
        Ok(())
    })
}

/// Frees a path. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_path_free(path: *mut appg_path) {
    free_handle(path)
}

/// Visit positions (nozzle tip, mm) as `x, y, z` doubles; `*len` receives `3 * n_visits`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_visits_xyz(
    path: *const appg_path,
    xyz: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let xyz_out = Buffer::new(xyz, capacity, len, "xyz")?;
        let path = input(path, "path")?;
        fill(xyz_out, &path.origin.in_unit(path.path.visit_xyz()))
    })
}

/// Visit tool axes (unit vectors the nozzle points along; straight down is 0, 0, -1) as
/// `x, y, z` doubles; `*len` receives `3 * n_visits`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_visit_axes(
    path: *const appg_path,
    xyz: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let xyz_out = Buffer::new(xyz, capacity, len, "xyz")?;
        let path = input(path, "path")?;
        fill(xyz_out, &path.path.visit_axes())
    })
}

/// Per visit: the lattice node (`nodes`) and the kind of the move into it (`kinds`,
/// `APPG_STRUT_*`; the first visit is a travel); `*len` of each receives `n_visits`. Both
/// buffers are written, or neither. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_visits(
    path: *const appg_path,
    nodes: *mut u32,
    nodes_capacity: usize,
    nodes_len: *mut usize,
    kinds: *mut u32,
    kinds_capacity: usize,
    kinds_len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let nodes = Buffer::new(nodes, nodes_capacity, nodes_len, "nodes")?;
        let kinds = Buffer::new(kinds, kinds_capacity, kinds_len, "kinds")?;
        let path = input(path, "path")?;
        let n: Vec<u32> = path.path.visits.iter().map(|v| v.node).collect();
        let k: Vec<u32> = path.path.visits.iter().map(|v| v.kind.code()).collect();
        args::fill2(nodes, &n, kinds, &k)
    })
}

/// The printability report and the figures (Table 1 row) as a NUL-terminated JSON object
/// `{"printability": ..., "figures": ...}` into `json`; `*len` receives its size including the
/// NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_report_json(
    path: *const appg_path,
    json: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let json_out = Buffer::new(json, capacity, len, "json")?;
        let path = input(path, "path")?;
        let doc = serde_json::json!({"printability": &path.path.report, "figures": &path.figures});
        fill_json(json_out, &doc)
    })
}

/// What `appg_pipeline_run` checked after the path when its options asked (`"robot"`,
/// `"structure"`): `{"robot": <result.json's robot section> | null, "structure": <its structure
/// section> | null}`, NUL-terminated UTF-8; both null for a path of `appg_path_build` (whose
/// checks are `appg_robot_simulate` and `appg_structure_analyse`). `*len` receives the bytes with
/// the NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_path_checks_json(
    path: *const appg_path,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(text, capacity, len, "text")?;
        let checks = &input(path, "path")?.checks;
        let document = serde_json::json!({
            "robot": checks.robot.as_ref().map(crate::export::json::RobotSection::of),
            "structure": checks.structure.as_ref(),
        });
        fill_json(out, &document)
    })
}
