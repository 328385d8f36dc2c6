//! The paper's prototype meshes (two-branch, multi-branch, multi-level) and meshes from a
//! user skeleton, generated in code.

use super::args::{input, output, put_handle, slice};
use super::error::{appg_error, guard, guard_options, Failure, FfiResult};
use super::mesh::appg_mesh;
use super::mirror::{codes, tagged, Mirror, Tagged};
use super::monitor::{appg_monitor, stage};
use super::status::appg_status;
use crate::options::Vocabulary;
use crate::prototype::{self, Preset, PrototypeOptions, Skeleton};
use nalgebra::Point3;
use serde::{Deserialize, Serialize};

/// `appg_resolution.kind`: `value` is the number of edges around the root tube (whole, >= 8).
pub const APPG_RESOLUTION_SEGMENTS_AROUND_ROOT: u32 = 0;
/// `appg_resolution.kind`: `value` is the target edge length in mm.
pub const APPG_RESOLUTION_EDGE_LENGTH: u32 = 1;

/// How fine a prototype mesh is: one value of the kind `kind`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_resolution {
    /// `APPG_RESOLUTION_SEGMENTS_AROUND_ROOT` or `APPG_RESOLUTION_EDGE_LENGTH`.
    pub kind: u32,
    /// Edges around the root tube, or the edge length in mm, by `kind`.
    pub value: f64,
}

impl Tagged for appg_resolution {
    const KINDS: &'static [(u32, &'static str)] = &[
        (APPG_RESOLUTION_SEGMENTS_AROUND_ROOT, "segments_around_root"),
        (APPG_RESOLUTION_EDGE_LENGTH, "edge_length"),
    ];
    const WHAT: &'static str = "resolution";
    fn parts(&self) -> (u32, f64) {
        (self.kind, self.value)
    }
    fn from_parts(kind: u32, value: f64) -> Self {
        appg_resolution { kind, value }
    }
}

/// Options of the prototype builders; start from `appg_prototype_options_default()`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct appg_prototype_options {
    /// Height of the presets in mm (the paper's prototype: 700); ignored by `from_skeleton`.
    pub height: f64,
    #[serde(with = "tagged")]
    pub resolution: appg_resolution,
    /// Branch count of `multi_branch` (2..=6).
    pub branch_count: u32,
    /// Blend width of the joints as a fraction of the thinnest radius (0 = sharp crease).
    pub blend: f64,
    /// Clean-up rounds on the surface.
    pub smoothing_rounds: u32,
}

impl Mirror for appg_prototype_options {
    type Options = PrototypeOptions;
    const NAME: &'static str = "appg_prototype_options";
}

/// The default prototype options (700 mm high, 48 edges around the root). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_prototype_options_default() -> appg_prototype_options {
    guard_options(appg_prototype_options::defaults)
}

/// `appg_prototype_build` preset: the two-branch prototype (a root tube splitting into two;
/// paper Fig. 1a).
pub const APPG_PROTOTYPE_TWO_BRANCH: u32 = 0;
/// `appg_prototype_build` preset: a root splitting into `options->branch_count` tubes (Fig. 1b).
pub const APPG_PROTOTYPE_MULTI_BRANCH: u32 = 1;
/// `appg_prototype_build` preset: root -> 2, one child splitting again into 2 (Fig. 1c).
pub const APPG_PROTOTYPE_MULTI_LEVEL: u32 = 2;
codes!(Preset {
    APPG_PROTOTYPE_TWO_BRANCH => Preset::TwoBranch,
    APPG_PROTOTYPE_MULTI_BRANCH => Preset::MultiBranch,
    APPG_PROTOTYPE_MULTI_LEVEL => Preset::MultiLevel,
});

/// One of the paper's prototype meshes (`APPG_PROTOTYPE_*`), root opening at z = 0; `monitor`
/// (may be NULL) receives its progress (at 150k vertices it takes seconds) and can cancel it.
///
/// Nullability: `options` and `out` must not be NULL. Ownership: on success `*out` is a new mesh
/// the caller frees with `appg_mesh_free`; on failure `*out` is NULL. Thread-safe. Deterministic.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_build(
    preset: u32,
    options: *const appg_prototype_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let preset = Preset::from_code(preset).ok_or_else(|| {
            Failure::new(
                appg_status::InvalidArgument,
                format!(
                    "preset {preset} is not a known prototype: give one of {}",
                    Preset::listing()
                ),
            )
        })?;
        let options = input(options, "options")?.checked()?;
        let mesh = stage(monitor, "prototype", |m| preset.build(&options, m))?;
        put_handle(out, appg_mesh::new(mesh));
        Ok(())
    })
}

/// A tube mesh around a skeleton tree of `n_nodes` nodes: node `i` sits at `xyz[3i..3i+3]` with
/// tube radius `radii[i]`; `parents[i]` is its parent node, which must come before it
/// (`parents[i] < i`); node 0 is the root (its `parents[0]` is ignored). `options->height` is ignored;
/// `monitor` as for `appg_prototype_build`. With cycles: `appg_prototype_from_cyclic_skeleton`.
///
/// Nullability: arrays must hold `n_nodes` entries (`n_nodes >= 2`); `options`, `out` not NULL.
/// Ownership: on success `*out` is a new mesh the caller frees with `appg_mesh_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_from_skeleton(
    xyz: *const f64,
    radii: *const f64,
    parents: *const u32,
    n_nodes: usize,
    options: *const appg_prototype_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    appg_prototype_from_cyclic_skeleton(
        xyz,
        radii,
        parents,
        n_nodes,
        std::ptr::null(),
        0,
        options,
        monitor,
        out,
        err,
    )
}

/// A tube mesh around a skeleton with cycles (a genus `n_links` surface): the tree of
/// `appg_prototype_from_skeleton` plus `n_links` extra segments, link `j` from node
/// `links[2j]` to node `links[2j + 1]`. A link from a leaf to a node above another branch makes two
/// branches rejoin (the lattice weaves a merge there); one between two nodes of a trunk's side
/// makes a handle.
///
/// Nullability: `links` holds `2 * n_links` entries and may be NULL when `n_links` is 0; the rest
/// as for `appg_prototype_from_skeleton`. Ownership: on success `*out` is a new mesh the caller
/// frees with `appg_mesh_free`; on failure `*out` is NULL. Thread-safe. Deterministic.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_from_cyclic_skeleton(
    xyz: *const f64,
    radii: *const f64,
    parents: *const u32,
    n_nodes: usize,
    links: *const u32,
    n_links: usize,
    options: *const appg_prototype_options,
    monitor: *const appg_monitor,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let links = slice(links, n_links.saturating_mul(2), "links")?;
        let skeleton = skeleton(xyz, radii, parents, n_nodes, links)?;
        let options = input(options, "options")?.checked()?;
        let mesh = stage(monitor, "prototype", |m| {
            prototype::from_skeleton_monitored(&skeleton, &options, m)
        })?;
        put_handle(out, appg_mesh::new(mesh));
        Ok(())
    })
}

/// The skeleton the flat arrays describe (see `appg_prototype_from_cyclic_skeleton`).
unsafe fn skeleton(
    xyz: *const f64,
    radii: *const f64,
    parents: *const u32,
    n_nodes: usize,
    links: &[u32],
) -> FfiResult<Skeleton> {
    let xyz = slice(xyz, n_nodes.saturating_mul(3), "xyz")?;
    let radii = slice(radii, n_nodes, "radii")?;
    let parents = slice(parents, n_nodes, "parents")?;
    if n_nodes < 2 {
        return Err(Failure::new(
            appg_status::InvalidArgument,
            format!("a skeleton needs at least 2 nodes, got {n_nodes}"),
        ));
    }
    let point = |i: usize| Point3::new(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    let mut skeleton = Skeleton::new(point(0), radii[0]);
    for i in 1..n_nodes {
        let parent = parents[i] as usize;
        if parent >= i {
            return Err(Failure::new(
                appg_status::InvalidArgument,
                format!("node {i} has parent {parent}; a parent must come before its child"),
            ));
        }
        skeleton.add_node(parent, point(i), radii[i])?;
    }
    for link in links.chunks_exact(2) {
        skeleton.add_link(link[0] as usize, link[1] as usize)?;
    }
    Ok(skeleton)
}
