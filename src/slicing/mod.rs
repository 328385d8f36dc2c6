//! Slicing: iso-curves of a scalar field at the layer interval, the printing layers (paper 3.1).
//!
//! Contract shared with GraphGen, CurveAdjust and Lattice: fields may be added, none renamed.
//!
//! Decisions (see the files for the why):
//! - Levels are `min + k * interval`, k = 0.. while `<= max`; level 0 is the source (field minimum)
//!   and becomes the first layer on the platform; a top level within `1e-6 * interval` of the field
//!   maximum is snapped onto it, so a sink loop at the top value becomes the last layer
//!   ([`levels`]).
//! - Vertex values within `1e-10` (relative to the field's magnitude) of a level count as exactly on
//!   it. A vertex exactly on a level lies below it, unless no neighbour of its plateau (the vertices
//!   joined to it by edges of equal value) is higher (a plateau top, such as a sink loop): so the
//!   source loop and sink loops exactly on a level are extracted as curves, and the source's plateau
//!   (with the vertices next to it the distance clamps to 0) lies wholly below level 0 ([`marching`]).
//! - A level within `saddle_clearance * interval` of an interior saddle value is moved off it, with a
//!   warning: no figure-8 or pinched loop is emitted.
//! - Closed loops shorter than `min_loop_length` are dropped (warning); open curves, where a level meets
//!   the mesh boundary, are kept with `closed == false` and reported.
//! - Curves run with the higher field on their left as seen against the mesh's orientation, so all
//!   curves of a tube turn the same way before CurveAdjust.

mod curve_geometry;
pub mod levels;
pub(crate) mod marching;

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::monitor::Monitor;
use nalgebra::Point3;
use serde::Serialize;

/// One iso-curve of the field: a closed (or, where it meets the boundary, open) polyline.
#[derive(Debug, Clone, Serialize)]
pub struct Curve {
    /// Polyline points; a closed curve does not repeat its first point. `points[0]` is the seam.
    pub points: Vec<Point3<f64>>,
    /// For each point, the mesh edge (index into `Topology::edges`) it lies on.
    pub edges: Vec<u32>,
    /// For each point, its parameter `t` on that edge `[a, b]`: `p = a + t (b - a)`.
    pub params: Vec<f64>,
    pub closed: bool,
    /// Index of the level this curve belongs to (0 = the level nearest the source).
    pub level_index: u32,
    /// Field value of the level.
    pub level: f64,
    /// Polyline length (including the closing segment when closed).
    pub length: f64,
    /// Area centroid of the loop: the paper's "point in proximity to its geometric center".
    pub centre: Point3<f64>,
}

/// All curves of all levels.
#[derive(Debug, Clone, Serialize, Default)]
pub struct Layers {
    /// Field values of the levels, ascending.
    pub levels: Vec<f64>,
    pub curves: Vec<Curve>,
    /// Findings a user should see (levels moved off saddles, open curves, dropped tiny loops, ...).
    pub warnings: Vec<String>,
}

/// Options of [`slice`] (in JSON, fields missing take their defaults). The interval between
/// levels is not one of them: it comes with the field ([`crate::heat_method::LayerField::layer_interval`]),
/// which rounds its sinks to the same interval.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SliceOptions {
    /// Closed loops shorter than this (mm) are dropped; `None`: half the layer interval.
    pub min_loop_length: Option<f64>,
    /// Levels are kept at least this fraction of the interval away from saddle values (0 .. 0.25].
    pub saddle_clearance: f64,
    /// More levels than this is refused as an absurd interval.
    pub max_layers: usize,
}

impl Default for SliceOptions {
    fn default() -> Self {
        SliceOptions {
            min_loop_length: None,
            saddle_clearance: 0.05,
            max_layers: 100_000,
        }
    }
}

impl SliceOptions {
    /// Refuses values no slicing could use, naming the field.
    pub fn validate(&self) -> Result<()> {
        if !(self.saddle_clearance.is_finite() && (0.0..=0.25).contains(&self.saddle_clearance)) {
            return Err(Error::InvalidArgument(format!(
                "saddle_clearance must be in [0, 0.25] (a fraction of the interval), got {}",
                self.saddle_clearance
            )));
        }
        if let Some(m) = self.min_loop_length {
            if !(m.is_finite() && m >= 0.0) {
                return Err(Error::InvalidArgument(format!(
                    "min_loop_length must be a finite number >= 0, got {m}"
                )));
            }
        }
        if self.max_layers == 0 {
            return Err(Error::InvalidArgument("max_layers must be >= 1".into()));
        }
        Ok(())
    }
}

/// Checks a per-vertex field: one finite value per vertex.
pub(crate) fn check_field(mesh: &Mesh, field: &[f64]) -> Result<()> {
    if field.len() != mesh.n_vertices() {
        return Err(Error::InvalidArgument(format!(
            "the field has {} values, but the mesh has {} vertices",
            field.len(),
            mesh.n_vertices()
        )));
    }
    if let Some(v) = field.iter().position(|f| !f.is_finite()) {
        return Err(Error::InvalidArgument(format!(
            "the field value at vertex {v} is {}; every value must be finite",
            field[v]
        )));
    }
    Ok(())
}

/// Slices `field` (one value per vertex) into the printing layers, one level every `interval`
/// from the field's minimum (for a layer field: its `values` and `layer_interval`).
pub fn slice(mesh: &Mesh, field: &[f64], interval: f64, options: &SliceOptions) -> Result<Layers> {
    slice_monitored(mesh, field, interval, options, &Monitor::none())
}

/// [`slice`] reporting to and cancelled through `monitor` after each level.
pub fn slice_monitored(
    mesh: &Mesh,
    field: &[f64],
    interval: f64,
    options: &SliceOptions,
    monitor: &Monitor,
) -> Result<Layers> {
    options.validate()?;
    check_field(mesh, field)?;
    let mut warnings = Vec::new();
    let plan = levels::plan(mesh, field, interval, options, &mut warnings)?;
    let set = marching::LevelSet::new(mesh, field, &plan.levels);
    let min_length = options.min_loop_length.unwrap_or(0.5 * plan.interval);
    let mut curves = Vec::new();
    let (mut dropped, mut dropped_longest, mut open) = (0usize, 0.0f64, Vec::new());
    let mut stamp = set.new_stamp();
    for k in 0..plan.levels.len() {
        monitor.checkpoint(k, plan.levels.len())?;
        for chain in set.chains(k, &mut stamp)? {
            let Some(curve) = curve_geometry::build(&set, &chain) else {
                dropped += 1;
                continue;
            };
            if curve.closed && curve.length < min_length {
                dropped += 1;
                dropped_longest = dropped_longest.max(curve.length);
                continue;
            }
            if !curve.closed {
                open.push((curves.len(), k));
            }
            curves.push(curve);
        }
    }
    if dropped > 0 {
        warnings.push(format!(
            "{dropped} tiny loops dropped (shorter than {min_length:.3} mm; longest {dropped_longest:.3} mm)"
        ));
    }
    if let Some(&(c, k)) = open.first() {
        warnings.push(format!(
            "{} curves are open (their level meets the mesh boundary), first: curve {c} on level {k}",
            open.len()
        ));
    }
    if curves.is_empty() {
        return Err(Error::EmptyResult(format!(
            "no curve on any of the {} levels (field range {} .. {})",
            plan.levels.len(),
            plan.levels.first().copied().unwrap_or(f64::NAN),
            plan.levels.last().copied().unwrap_or(f64::NAN)
        )));
    }
    Ok(Layers {
        levels: plan.levels,
        curves,
        warnings,
    })
}

#[cfg(test)]
pub(crate) mod test_meshes;

/// Helpers of the unit tests of the topology stages.
#[cfg(test)]
pub(crate) mod test_support {
    use super::test_meshes::Quads;
    use super::*;

    pub fn mesh_of(q: &Quads) -> Mesh {
        Mesh::from_faces(q.positions.clone(), &q.quads, &q.face_sizes()).expect("test mesh")
    }

    pub fn z_field(mesh: &Mesh) -> Vec<f64> {
        mesh.positions().iter().map(|p| p.z).collect()
    }

    /// The mesh, its z field and its layers at `interval`.
    pub fn sliced(q: &Quads, interval: f64) -> (Mesh, Vec<f64>, Layers) {
        let mesh = mesh_of(q);
        let field = z_field(&mesh);
        let layers = slice(&mesh, &field, interval, &SliceOptions::default()).expect("slice");
        (mesh, field, layers)
    }
}

#[cfg(test)]
mod tests {
    use super::test_meshes::{cylinder, ring_tube};
    use super::test_support::{mesh_of, z_field};
    use super::*;

    /// Field at each curve point, interpolated from its edge and parameter, against the level.
    fn assert_on_level(mesh: &Mesh, field: &[f64], layers: &Layers) {
        let edges = mesh.topology().edges();
        for (c, curve) in layers.curves.iter().enumerate() {
            assert_eq!(curve.level, layers.levels[curve.level_index as usize]);
            for i in 0..curve.points.len() {
                let [a, b] = edges[curve.edges[i] as usize];
                let t = curve.params[i];
                let f = (1.0 - t) * field[a as usize] + t * field[b as usize];
                let scale = curve.level.abs().max(1.0);
                assert!(
                    (f - curve.level).abs() <= 1e-9 * scale,
                    "curve {c} point {i}: field {f} on level {}",
                    curve.level
                );
                let (pa, pb) = (mesh.positions()[a as usize], mesh.positions()[b as usize]);
                assert!((pa + (pb - pa) * t - curve.points[i]).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn cylinder_rings_on_levels_become_layers_including_both_ends() {
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        let field = z_field(&mesh);
        let layers = slice(&mesh, &field, 10.0, &SliceOptions::default()).unwrap();
        assert_eq!(layers.levels.len(), 11);
        assert_eq!(layers.curves.len(), 11, "{:?}", layers.warnings);
        for (k, c) in layers.curves.iter().enumerate() {
            assert!(c.closed);
            assert_eq!(c.level_index as usize, k);
            assert_eq!(c.points.len(), 24, "level {k}: one point per ring vertex");
            let perimeter = 24.0 * 2.0 * 10.0 * (PI / 24.0).sin();
            assert!((c.length - perimeter).abs() < 1e-9);
            assert!((c.centre - Point3::new(0.0, 0.0, 10.0 * k as f64)).norm() < 1e-9);
        }
        assert_on_level(&mesh, &field, &layers);
    }

    #[test]
    fn a_source_plateau_wider_than_its_loop_gives_a_closed_first_layer() {
        // The distance clamps a stretch of the second ring to 0 as well: the source loop's
        // vertices next to it have no higher neighbour, yet they are no plateau top.
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        let mut field = z_field(&mesh);
        field[24 + 4..=24 + 10].fill(0.0);
        let layers = slice(&mesh, &field, 10.0, &SliceOptions::default()).unwrap();
        assert!(layers.curves.iter().all(|c| c.closed), "{:?}", layers.warnings);
        assert_eq!(layers.curves.iter().filter(|c| c.level_index == 0).count(), 1);
        assert_on_level(&mesh, &field, &layers);
    }

    #[test]
    fn curves_between_rings_lie_on_their_level_and_turn_the_same_way() {
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        let field = z_field(&mesh);
        let layers = slice(&mesh, &field, 7.0, &SliceOptions::default()).unwrap();
        assert_eq!(layers.curves.len(), 15);
        assert_on_level(&mesh, &field, &layers);
        let sign = layers.curves[0].area_vector().z.signum();
        assert!(layers.curves.iter().all(|c| c.area_vector().z * sign > 0.0));
    }

    #[test]
    fn bad_fields_and_intervals_are_refused() {
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        let mut field = z_field(&mesh);
        assert!(matches!(
            slice(&mesh, &field[1..], 10.0, &SliceOptions::default()),
            Err(Error::InvalidArgument(_))
        ));
        let err = slice(&mesh, &field, 1e9, &SliceOptions::default())
            .unwrap_err()
            .to_string();
        assert!(err.contains("not shorter than the whole field range 0 .. 100"), "{err}");
        for bad in [0.0, -1.0, f64::NAN, 1e-9] {
            let err = slice(&mesh, &field, bad, &SliceOptions::default()).unwrap_err();
            assert!(matches!(err, Error::InvalidArgument(_)), "{bad}: {err}");
        }
        field[7] = f64::NAN;
        let err = slice(&mesh, &field, 10.0, &SliceOptions::default()).unwrap_err();
        assert!(err.to_string().contains("vertex 7"), "{err}");
    }

    #[test]
    fn levels_meeting_the_boundary_give_reported_open_curves() {
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        // Tilted: the bottom and top rings are no isolines.
        let field: Vec<f64> = mesh.positions().iter().map(|p| p.z + 0.3 * p.x).collect();
        let layers = slice(&mesh, &field, 2.0, &SliceOptions::default()).unwrap();
        let open: Vec<&Curve> = layers.curves.iter().filter(|c| !c.closed).collect();
        assert!(open.len() >= 4, "{} open curves", open.len());
        let topo = mesh.topology();
        for c in &open {
            let ends = [c.edges[0], c.edges[c.edges.len() - 1]];
            assert!(
                ends.iter().all(|&e| topo.is_boundary_edge(e as usize)),
                "open curves end on the boundary"
            );
        }
        assert!(
            layers.warnings.iter().any(|w| w.contains("open")),
            "{:?}",
            layers.warnings
        );
        assert_on_level(&mesh, &field, &layers);
    }

    #[test]
    fn tiny_loops_are_dropped_and_reported() {
        let mesh = mesh_of(&cylinder(10.0, 100.0, 24, 10));
        let field = z_field(&mesh);
        let opts = SliceOptions {
            min_loop_length: Some(1000.0),
            ..SliceOptions::default()
        };
        assert!(matches!(slice(&mesh, &field, 10.0, &opts), Err(Error::EmptyResult(_))));
        // A cone: the rings shrink towards the top, the smallest fall below the tolerance.
        let mut q = cylinder(10.0, 100.0, 24, 10);
        for p in &mut q.positions {
            let s = 1.0 - 0.95 * p.z / 100.0;
            p.x *= s;
            p.y *= s;
        }
        let mesh = mesh_of(&q);
        let layers = slice(
            &mesh,
            &z_field(&mesh),
            10.0,
            &SliceOptions {
                min_loop_length: Some(10.0),
                ..SliceOptions::default()
            },
        )
        .unwrap();
        assert!(layers.curves.iter().all(|c| c.length >= 10.0));
        assert!(layers.curves.len() < 11);
        assert!(
            layers.warnings.iter().any(|w| w.contains("tiny loops dropped")),
            "{:?}",
            layers.warnings
        );
    }

    #[test]
    fn u_tube_splits_into_two_and_ends_on_both_sink_loops() {
        let mesh = mesh_of(&ring_tube(100.0, 20.0, 31, 16, false));
        let field = z_field(&mesh);
        let layers = slice(&mesh, &field, 10.0, &SliceOptions::default()).unwrap();
        let per_level = |k: usize| layers.curves.iter().filter(|c| c.level_index as usize == k).count();
        assert_eq!(per_level(0), 1);
        assert_eq!(
            per_level(layers.levels.len() - 1),
            2,
            "both arm ends (z = 0) are layers"
        );
        assert!(layers.curves.iter().all(|c| c.closed));
        assert_on_level(&mesh, &field, &layers);
    }

    #[test]
    fn a_level_on_a_saddle_is_moved_off_it() {
        let (big, small, nu, nv) = (100.0, 20.0, 40u32, 16u32);
        let mesh = mesh_of(&ring_tube(big, small, nu, nv, true));
        let field = z_field(&mesh);
        let lo = field.iter().cloned().fold(f64::INFINITY, f64::min);
        // The inner bottom of the ring, where the tube splits: 4 vertices at this height.
        let (du, dv) = (2.0 * PI / nu as f64, 2.0 * PI / nv as f64);
        let saddle = -(big - small * (dv / 2.0).cos()) * (du / 2.0).cos();
        let layers = slice(&mesh, &field, (saddle - lo) / 3.0, &SliceOptions::default()).unwrap();
        let clearance = 0.05 * (saddle - lo) / 3.0;
        assert!(
            (layers.levels[3] - saddle).abs() >= clearance * 0.999,
            "{:?}",
            layers.levels
        );
        assert!(
            layers.warnings.iter().any(|w| w.contains("level 3 moved")),
            "{:?}",
            layers.warnings
        );
        // No pinched loop: no curve visits a point twice.
        for c in &layers.curves {
            for (i, p) in c.points.iter().enumerate() {
                assert!(c.points[i + 1..].iter().all(|q| (p - q).norm() > 1e-6));
            }
        }
        assert_on_level(&mesh, &field, &layers);
    }

    use std::f64::consts::PI;
}
