//! The paper's prototype meshes (two-branch, multi-branch, multi-level) and meshes from a
//! user skeleton, generated in code.

use super::args::{input, output, put_handle, slice};
use super::error::{appg_error, guard, guard_options, Failure, FfiResult};
use super::mesh::appg_mesh;
use super::status::appg_status;
use crate::mesh::Mesh;
use crate::prototype::{self, PrototypeOptions, Resolution, Skeleton};
use nalgebra::Point3;

/// `appg_prototype_options.resolution_kind`: `resolution` is the number of edges around the root tube.
pub const APPG_RESOLUTION_SEGMENTS_AROUND_ROOT: u32 = 0;
/// `appg_prototype_options.resolution_kind`: `resolution` is the target edge length in mm.
pub const APPG_RESOLUTION_EDGE_LENGTH: u32 = 1;

/// Options of the prototype builders; start from `appg_prototype_options_default()`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_prototype_options {
    /// Height of the presets in mm (the paper's prototype: 700); ignored by `from_skeleton`.
    pub height: f64,
    /// `APPG_RESOLUTION_SEGMENTS_AROUND_ROOT` or `APPG_RESOLUTION_EDGE_LENGTH`.
    pub resolution_kind: u32,
    /// Edges around the root tube, or the edge length in mm, by `resolution_kind`.
    pub resolution: f64,
    /// Branch count of `multi_branch` (2..=6).
    pub branch_count: u32,
    /// Blend width of the joints as a fraction of the thinnest radius (0 = sharp crease).
    pub blend: f64,
    /// Clean-up rounds on the surface.
    pub smoothing_rounds: u32,
}

impl From<&PrototypeOptions> for appg_prototype_options {
    fn from(o: &PrototypeOptions) -> Self {
        let (resolution_kind, resolution) = match o.resolution {
            Resolution::SegmentsAroundRoot(n) => (APPG_RESOLUTION_SEGMENTS_AROUND_ROOT, n as f64),
            Resolution::EdgeLength(h) => (APPG_RESOLUTION_EDGE_LENGTH, h),
        };
        appg_prototype_options {
            height: o.height,
            resolution_kind,
            resolution,
            branch_count: o.branch_count as u32,
            blend: o.blend,
            smoothing_rounds: o.smoothing_rounds as u32,
        }
    }
}

impl appg_prototype_options {
    fn to_core(&self) -> FfiResult<PrototypeOptions> {
        let o = self;
        let resolution = match o.resolution_kind {
            APPG_RESOLUTION_SEGMENTS_AROUND_ROOT => {
                if !(o.resolution >= 3.0 && o.resolution <= u32::MAX as f64 && o.resolution.fract() == 0.0) {
                    return Err(Failure::new(
                        appg_status::InvalidArgument,
                        format!("resolution {} is not a whole number of segments >= 3", o.resolution),
                    ));
                }
                Resolution::SegmentsAroundRoot(o.resolution as u32)
            }
            APPG_RESOLUTION_EDGE_LENGTH => Resolution::EdgeLength(o.resolution),
            k => {
                return Err(Failure::new(
                    appg_status::InvalidArgument,
                    format!("resolution_kind {k} is neither APPG_RESOLUTION_SEGMENTS_AROUND_ROOT (0) nor APPG_RESOLUTION_EDGE_LENGTH (1)"),
                ))
            }
        };
        Ok(PrototypeOptions {
            height: o.height,
            resolution,
            branch_count: o.branch_count as usize,
            blend: o.blend,
            smoothing_rounds: o.smoothing_rounds as usize,
        })
    }
}

/// The default prototype options (700 mm high). Thread-safe.
#[no_mangle]
pub extern "C" fn appg_prototype_options_default() -> appg_prototype_options {
    guard_options(|| appg_prototype_options::from(&PrototypeOptions::default()))
}

/// Runs a preset builder on checked options.
unsafe fn preset(
    options: *const appg_prototype_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
    build: fn(&PrototypeOptions) -> crate::Result<Mesh>,
) -> appg_status {
    guard(err, || {
        let options = input(options, "options")?.to_core()?;
        let out = output(out, "out")?;
        put_handle(out, appg_mesh { mesh: build(&options)? });
        Ok(())
    })
}

/// The two-branch prototype (a root tube splitting into two; paper Fig. 1a), root opening at z = 0.
///
/// Nullability: `options` and `out` must not be NULL. Ownership: on success `*out` is a new mesh
/// the caller frees with `appg_mesh_free`. Thread-safe. Deterministic.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_two_branch(
    options: *const appg_prototype_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    preset(options, out, err, prototype::two_branch)
}

/// The multi-branch prototype (a root splitting into `options->branch_count` tubes; Fig. 1b).
/// Nullability, ownership, threads: as `appg_prototype_two_branch`.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_multi_branch(
    options: *const appg_prototype_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    preset(options, out, err, prototype::multi_branch)
}

/// The multi-level-branch prototype (root -> 2, one child splitting again into 2; Fig. 1c).
/// Nullability, ownership, threads: as `appg_prototype_two_branch`.
#[no_mangle]
pub unsafe extern "C" fn appg_prototype_multi_level(
    options: *const appg_prototype_options,
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    preset(options, out, err, prototype::multi_level)
}

/// A tube mesh around a skeleton tree of `n_nodes` nodes: node `i` sits at `xyz[3i..3i+3]` with
/// tube radius `radii[i]`; `parents[i]` is its parent node, which must come before it
/// (`parents[i] < i`); node 0 is the root (its `parents[0]` is ignored). `options->height` is ignored.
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
    out: *mut *mut appg_mesh,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let xyz = slice(xyz, n_nodes.saturating_mul(3), "xyz")?;
        let radii = slice(radii, n_nodes, "radii")?;
        let parents = slice(parents, n_nodes, "parents")?;
        let options = input(options, "options")?.to_core()?;
        let out = output(out, "out")?;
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
        put_handle(
            out,
            appg_mesh {
                mesh: prototype::from_skeleton(&skeleton, &options)?,
            },
        );
        Ok(())
    })
}
