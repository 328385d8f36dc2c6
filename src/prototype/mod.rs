//! The paper's prototype meshes (Fig. 1, Fig. 11), made in code instead of Rhino's SubD multipipe
//! + Quadremesh: a branching tube around a skeleton tree, open at every tube end.
//!
//! Method: the tube is the zero set of a smooth union of round cones, one per skeleton segment
//! (smooth joints by construction, no self-intersection since the skeleton is checked for
//! clearance), extended by a straight cylinder past each opening. Marching tetrahedra gives a
//! closed, watertight, manifold surface for any valid skeleton, of genus its number of links (0
//! for a tree); collapses, flips and tangential relaxation with projection onto the implicit
//! surface make the triangles near-equilateral; each extension is then cut off by its end plane,
//! leaving a planar boundary loop whose vertices are relaxed within that plane. Everything is
//! sequential and ordered, so the same input gives bit-identical output.

mod clip;
mod contour;
mod implicit;
mod presets;
pub mod quality;
mod random;
mod remesh;
mod skeleton;
mod splitmix;

pub use presets::{multi_branch_skeleton, multi_level_skeleton, two_branch_skeleton};
pub use random::{random_skeleton, RANDOM_SKELETON_MAX_EDGE};
pub use skeleton::{Skeleton, SkeletonNode, TubeEnd};
pub use splitmix::SplitMix64;

use crate::error::{require_positive, Error, Result};
use crate::mesh::Mesh;
use crate::monitor::Monitor;
use crate::options::Vocabulary;
use implicit::TubeField;
use nalgebra::{Point3, Vector3};
use remesh::EditMesh;

/// Grid step of the contouring, as a fraction of the target edge length (the clean-up then
/// collapses the short edges marching tetrahedra leaves).
const GRID_FRACTION: f64 = 1.0;
/// Fewest edges allowed around the thinnest tube: below this the contouring cannot resolve it.
const MIN_EDGES_AROUND: f64 = 8.0;
/// Largest mesh built (vertices, estimated from the surface area); guards against absurd resolutions.
const MAX_VERTICES: f64 = 4.0e6;
/// `contoured` keeps every vertex off a cut plane by at least this fraction of the grid step: with
/// vertices a thousandth of a step from the source plane, the smoothing of the heat distance
/// (about sqrt t, two steps wide) puts some at distance 0, and the first layer runs through them.
const PLANE_BAND: f64 = 0.2;
/// Clean-up rounds after the cut, with the openings fixed in their planes.
const CUT_ROUNDS: usize = 3;

/// How fine the mesh is.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Resolution {
    /// Target edge length in mm.
    EdgeLength(f64),
    /// Number of edges around the root tube (the edge length follows from the root radius).
    SegmentsAroundRoot(u32),
}

/// Options of the prototype builders.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrototypeOptions {
    /// Height of the presets (mm; the paper's Table 1 prototype is 700 mm). The presets scale
    /// uniformly with it; `from_skeleton` ignores it (the skeleton gives the size).
    pub height: f64,
    pub resolution: Resolution,
    /// Branch count of `multi_branch` (2..=6; the paper's Fig. 1b has 3). Five or six branches
    /// splitting at one point leave a cup between them (a local minimum of the field) that a
    /// print from the plate up cannot reach: the lattice refuses it, naming it; a blend of 1
    /// fills it for five (measured: 3 prints at blends 0.5-1, 4 at 0.5-0.75, 5 at 1, 6 at none).
    pub branch_count: usize,
    /// Blend width of the joints, as a fraction of the thinnest radius (0 = sharp crease).
    pub blend: f64,
    /// Clean-up rounds (collapse, flip, relax) on the closed surface.
    pub smoothing_rounds: usize,
}

impl Default for PrototypeOptions {
    fn default() -> Self {
        PrototypeOptions {
            height: 700.0,
            resolution: Resolution::SegmentsAroundRoot(48),
            branch_count: 3,
            blend: 0.5,
            smoothing_rounds: 6,
        }
    }
}

impl PrototypeOptions {
    fn check(&self) -> Result<()> {
        require_positive("height", self.height)?;
        match self.resolution {
            Resolution::EdgeLength(l) => require_positive("resolution edge length", l)?,
            Resolution::SegmentsAroundRoot(n) if n < 8 => {
                return Err(Error::InvalidArgument(format!(
                    "resolution of {n} segments around the root is too coarse; use at least 8"
                )))
            }
            Resolution::SegmentsAroundRoot(_) => {}
        }
        if !(self.blend.is_finite() && (0.0..=1.0).contains(&self.blend)) {
            return Err(Error::InvalidArgument(format!(
                "blend must be in [0, 1], got {}",
                self.blend
            )));
        }
        if self.smoothing_rounds > 50 {
            return Err(Error::InvalidArgument(format!(
                "smoothing_rounds = {} is absurd; at most 50",
                self.smoothing_rounds
            )));
        }
        Ok(())
    }

    /// The target edge length for `skeleton` (mm).
    pub fn edge_length(&self, skeleton: &Skeleton) -> f64 {
        match self.resolution {
            Resolution::EdgeLength(l) => l,
            Resolution::SegmentsAroundRoot(n) => std::f64::consts::TAU * skeleton.nodes()[0].radius / f64::from(n),
        }
    }

    /// Blend width (mm) and the clearance (mm) the skeleton's tube parts must keep.
    fn blend_and_clearance(&self, skeleton: &Skeleton) -> (f64, f64) {
        let blend = self.blend * skeleton.min_radius();
        (blend, blend + 2.0 * self.edge_length(skeleton))
    }
}

impl Skeleton {
    /// Checks the skeleton against the builder's needs at these options (clearances depend on
    /// the blend and the resolution); the error names the node or segment.
    pub fn validate(&self, options: &PrototypeOptions) -> Result<()> {
        options.check()?;
        self.check_finite_radii()?;
        let (_, clearance) = options.blend_and_clearance(self);
        self.check(clearance)
    }

    fn check_finite_radii(&self) -> Result<()> {
        // The clearance uses the smallest radius, so reject bad radii before computing it.
        for (i, n) in self.nodes().iter().enumerate() {
            if !(n.radius.is_finite() && n.radius > 0.0) {
                return Err(Error::InvalidArgument(format!(
                    "skeleton node {i} has radius {}; it must be finite and > 0",
                    n.radius
                )));
            }
        }
        Ok(())
    }
}

/// The paper's prototypes, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Preset {
    /// Fig. 1a: a root tube splitting into two.
    TwoBranch,
    /// Fig. 1b: a root splitting into `branch_count` tubes.
    MultiBranch,
    /// Fig. 1c: root -> 2, one child splitting again into 2.
    MultiLevel,
}

impl Vocabulary for Preset {
    const ALL: &'static [Self] = &[Preset::TwoBranch, Preset::MultiBranch, Preset::MultiLevel];
    const WHAT: &'static str = "prototype";
}

impl Preset {
    /// The preset's skeleton at `options.height`.
    pub fn skeleton(self, options: &PrototypeOptions) -> Result<Skeleton> {
        match self {
            Preset::TwoBranch => two_branch_skeleton(options.height),
            Preset::MultiBranch => multi_branch_skeleton(options.height, options.branch_count),
            Preset::MultiLevel => multi_level_skeleton(options.height),
        }
    }

    /// The preset's mesh, reporting to and cancelled through `monitor` between remeshing rounds.
    pub fn build(self, options: &PrototypeOptions, monitor: &Monitor) -> Result<Mesh> {
        from_skeleton_monitored(&self.skeleton(options)?, options, monitor)
    }
}

/// The paper's two-branch prototype (Fig. 1a): a root tube splitting into two.
pub fn two_branch(options: &PrototypeOptions) -> Result<Mesh> {
    Preset::TwoBranch.build(options, &Monitor::none())
}

/// The paper's multi-branch prototype (Fig. 1b): a root splitting into `options.branch_count`.
pub fn multi_branch(options: &PrototypeOptions) -> Result<Mesh> {
    Preset::MultiBranch.build(options, &Monitor::none())
}

/// The paper's multi-level-branch prototype (Fig. 1c): root -> 2, one child splitting again into 2.
pub fn multi_level(options: &PrototypeOptions) -> Result<Mesh> {
    Preset::MultiLevel.build(options, &Monitor::none())
}

/// Builds the open branching tube around `skeleton`: one source loop at z = 0 facing down, one
/// sink loop per leaf, each planar and perpendicular to its last segment.
pub fn from_skeleton(skeleton: &Skeleton, options: &PrototypeOptions) -> Result<Mesh> {
    from_skeleton_monitored(skeleton, options, &Monitor::none())
}

/// [`from_skeleton`] reporting to and cancelled through `monitor` after the contouring and each
/// remeshing round.
pub fn from_skeleton_monitored(skeleton: &Skeleton, options: &PrototypeOptions, monitor: &Monitor) -> Result<Mesh> {
    let c = Contouring::new(skeleton, options)?;
    // Contouring, the rounds on the closed surface, the cut, the rounds on the open one.
    let steps = 2 + options.smoothing_rounds + CUT_ROUNDS;
    let surface = contour::marching_tetrahedra(&c.field, c.lo, c.hi, GRID_FRACTION * c.len);
    monitor.checkpoint(1, steps)?;
    let mut closed = EditMesh::new(surface.positions, surface.triangles);
    for round in 0..options.smoothing_rounds {
        closed.split_long_edges(&c.field, c.len, &[], c.max_triangles)?;
        closed.collapse_short_edges(c.len);
        closed.flip_edges();
        closed.relax(&c.field, c.len, &[]);
        closed = closed.compacted();
        monitor.checkpoint(2 + round, steps)?;
    }
    let (positions, triangles) = closed.compact();
    let ends = skeleton.ends();
    let cut = clip::cut_ends(positions, triangles, &ends, c.len, c.reach, c.clearance);
    let mut open = EditMesh::new(cut.positions, cut.triangles);
    open.pin_boundary(&cut.on_plane);
    let normals: Vec<Vector3<f64>> = ends.iter().map(|e| e.direction).collect();
    monitor.checkpoint(2 + options.smoothing_rounds, steps)?;
    for round in 0..CUT_ROUNDS {
        open.split_long_edges(&c.field, c.len, &normals, c.max_triangles)?;
        open.collapse_short_edges(c.len);
        open.flip_edges();
        open.relax(&c.field, c.len, &normals);
        monitor.checkpoint(3 + options.smoothing_rounds + round, steps)?;
    }
    open.make_delaunay(c.len);
    open.relax(&c.field, c.len, &normals);
    open.make_delaunay(c.len);
    open_tube(open.compact(), ends.len())
}

/// The same tube straight from the contouring, cut open at its ends with no clean-up: the
/// irregular triangles of a marching-cubes mesh (slivers, valences from 3 to over 10), for
/// benchmarks and robustness checks of the later stages on meshes unlike the remeshed prototypes.
/// `options.smoothing_rounds` is not used.
pub fn contoured(skeleton: &Skeleton, options: &PrototypeOptions) -> Result<Mesh> {
    let c = Contouring::new(skeleton, options)?;
    let surface = contour::marching_tetrahedra(&c.field, c.lo, c.hi, GRID_FRACTION * c.len);
    let ends = skeleton.ends();
    let cut = clip::cut_ends(surface.positions, surface.triangles, &ends, c.len, c.reach, c.clearance);
    let mut positions = cut.positions;
    for (p, plane) in positions.iter_mut().zip(&cut.on_plane) {
        if plane.is_none() {
            *p = away_from_planes(*p, &ends, PLANE_BAND * c.len);
        }
    }
    // Compacting drops the vertices past the cut planes.
    open_tube(EditMesh::new(positions, cut.triangles).compact(), ends.len())
}

/// Moves a vertex that lies less than `2 band` inside an end's plane to between `band` and
/// `2 band` from it, along the end's axis. The map of the axial coordinate is monotone and the
/// tube is straight there (to within the taper of the last segment), so no triangle flips.
fn away_from_planes(p: Point3<f64>, ends: &[TubeEnd], band: f64) -> Point3<f64> {
    for end in ends {
        let d = p - end.center;
        let s = d.dot(&end.direction);
        if s < 0.0 && s > -2.0 * band && (d - end.direction * s).norm() < 2.0 * end.radius {
            let moved = -2.0 * band + 0.5 * (s + 2.0 * band);
            return p + end.direction * (moved - s);
        }
    }
    p
}

/// The implicit tube of a skeleton and the grid it is contoured on.
struct Contouring {
    field: TubeField,
    len: f64,
    reach: f64,
    clearance: f64,
    lo: Point3<f64>,
    hi: Point3<f64>,
    max_triangles: usize,
}

impl Contouring {
    fn new(skeleton: &Skeleton, options: &PrototypeOptions) -> Result<Self> {
        skeleton.validate(options)?;
        let len = options.edge_length(skeleton);
        let thinnest = skeleton.min_radius();
        if std::f64::consts::TAU * thinnest / len < MIN_EDGES_AROUND {
            return Err(Error::InvalidArgument(format!(
                "resolution too coarse: an edge length of {len:.3} mm gives fewer than {MIN_EDGES_AROUND} edges \
                 around the thinnest tube (radius {thinnest:.3} mm)"
            )));
        }
        let area: f64 = skeleton
            .segments()
            .map(|(p, c)| {
                let (a, b) = (skeleton.nodes()[p], skeleton.nodes()[c]);
                std::f64::consts::PI * (a.radius + b.radius) * (b.position - a.position).norm()
            })
            .sum();
        let estimate = area / (0.866 * len * len);
        if estimate > MAX_VERTICES {
            return Err(Error::InvalidArgument(format!(
                "resolution too fine: an edge length of {len:.4} mm would give about {estimate:.0} vertices (at \
                 most {MAX_VERTICES:.0})"
            )));
        }
        // About two triangles per vertex; far more means the remesh is running away.
        let max_triangles = (16.0 * estimate) as usize + 100_000;
        let (blend, clearance) = options.blend_and_clearance(skeleton);
        let reach = 3.0 * len;
        let field = TubeField::new(skeleton, blend.max(1e-9 * thinnest), reach, clearance);
        // The smooth union bulges out by up to blend / 4 past the round cones.
        let (lo, hi) = bounds(&field, reach + 0.25 * blend + len);
        Ok(Contouring {
            field,
            len,
            reach,
            clearance,
            lo,
            hi,
            max_triangles,
        })
    }
}

/// The mesh of an opened tube, checked to have one opening per skeleton end.
fn open_tube((positions, triangles): (Vec<Point3<f64>>, Vec<[u32; 3]>), n_ends: usize) -> Result<Mesh> {
    let mesh = Mesh::from_triangles(positions, &triangles)?;
    if mesh.boundary_loops().len() != n_ends {
        return Err(Error::Topology(format!(
            "internal: the tube mesh has {} openings but the skeleton has {n_ends} ends",
            mesh.boundary_loops().len()
        )));
    }
    Ok(mesh)
}

/// Bounding box of the field's parts, where the surface can be.
fn bounds(field: &TubeField, margin: f64) -> (Point3<f64>, Point3<f64>) {
    let mut lo = Point3::from([f64::INFINITY; 3]);
    let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
    for part in &field.parts {
        let (a, b) = part.core_bounds();
        lo = Point3::from(lo.coords.inf(&a.coords));
        hi = Point3::from(hi.coords.sup(&b.coords));
    }
    (lo.map(|x| x - margin), hi.map(|x| x + margin))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(r: Result<Mesh>) -> String {
        match r {
            Err(Error::InvalidArgument(m)) => m,
            other => panic!("expected InvalidArgument, got {:?}", other.map(|m| m.n_vertices())),
        }
    }

    #[test]
    fn absurd_options_are_refused() {
        let coarse = PrototypeOptions {
            resolution: Resolution::EdgeLength(40.0),
            ..PrototypeOptions::default()
        };
        assert!(err(two_branch(&coarse)).contains("resolution too coarse"));
        let fine = PrototypeOptions {
            resolution: Resolution::EdgeLength(0.2),
            ..PrototypeOptions::default()
        };
        assert!(err(two_branch(&fine)).contains("resolution too fine"));
        for bad in [f64::NAN, -1.0, 0.0] {
            let o = PrototypeOptions {
                resolution: Resolution::EdgeLength(bad),
                ..PrototypeOptions::default()
            };
            assert!(err(two_branch(&o)).contains("resolution edge length"));
            let o = PrototypeOptions {
                height: bad,
                ..PrototypeOptions::default()
            };
            assert!(err(multi_level(&o)).contains("height"));
        }
        let o = PrototypeOptions {
            branch_count: 9,
            ..PrototypeOptions::default()
        };
        assert!(err(multi_branch(&o)).contains("multi-branch count must be 2..=6"));
        let o = PrototypeOptions {
            blend: 2.0,
            ..PrototypeOptions::default()
        };
        assert!(err(two_branch(&o)).contains("blend"));
    }

    #[test]
    fn height_scales_the_presets() {
        let o = PrototypeOptions {
            height: 350.0,
            resolution: Resolution::SegmentsAroundRoot(32),
            ..PrototypeOptions::default()
        };
        let m = two_branch(&o).unwrap();
        let ends = two_branch_skeleton(350.0).unwrap().ends();
        assert_eq!(ends[1].center.z, 350.0);
        let top = m.boundary_loops().iter().map(|l| l.centroid.z).fold(0.0, f64::max);
        assert!((top - 350.0).abs() < 0.01, "sinks at the scaled height: {top}");
    }
}
