//! The input of the pipeline: an open, oriented, manifold triangle mesh of a branching tube.
//!
//! Quads (Rhino Quadremesh output) are split along their shorter diagonal; every triangle keeps
//! the index of the input face it came from. Construction validates everything the later stages
//! rely on and names the offending element when it refuses a mesh.

mod boundary;
mod build;
pub mod io;
mod source_sinks;
mod topology;
mod units;
mod weld;

pub use boundary::BoundaryLoop;
pub use source_sinks::{EndsOptions, SourceSelection, SourceSinks};
pub(crate) use topology::adjacency;
pub use topology::Topology;
pub use units::{LengthUnit, MeshOptions};

use nalgebra::{Point3, Vector3};

/// A non-fatal finding of mesh construction.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MeshWarning {
    /// Vertices no face uses; they are kept (indices stay valid) but ignored by every stage.
    UnreferencedVertices { count: usize, first: u32 },
    /// Boundary vertices lying exactly on top of each other: an unwelded seam, which splits the
    /// tube into loose pieces (build the mesh with a weld tolerance).
    CoincidentVertices { pairs: usize, first: [u32; 2] },
    /// Vertices merged into others by the weld tolerance (kept, unused, so indices stay valid).
    Welded { count: usize },
}

impl std::fmt::Display for MeshWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MeshWarning::UnreferencedVertices { count, first } => {
                write!(
                    f,
                    "{count} vertices are used by no face (first: vertex {first}); they are ignored"
                )
            }
            MeshWarning::CoincidentVertices { pairs, first: [a, b] } => write!(
                f,
                "{pairs} pairs of boundary vertices coincide (first: vertices {a} and {b}): the mesh has unwelded \
                 seams; build it with a weld tolerance"
            ),
            MeshWarning::Welded { count } => {
                write!(
                    f,
                    "{count} vertices were welded into coincident ones (within the weld tolerance)"
                )
            }
        }
    }
}

/// A validated open triangle mesh with its topology.
#[derive(Debug, Clone)]
pub struct Mesh {
    positions: Vec<Point3<f64>>,
    triangles: Vec<[u32; 3]>,
    triangle_face: Vec<u32>,
    n_faces: usize,
    topology: Topology,
    warnings: Vec<MeshWarning>,
    /// The unit the caller gave the coordinates in (they are stored in mm).
    unit: LengthUnit,
}

impl Mesh {
    /// Vertex positions.
    pub fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }
    /// Triangles, consistently oriented.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }
    /// For each triangle, the index of the input face (triangle, quad or polygon) it came from.
    pub fn triangle_face(&self) -> &[u32] {
        &self.triangle_face
    }
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }
    pub fn n_triangles(&self) -> usize {
        self.triangles.len()
    }
    /// Number of input faces (before triangulation).
    pub fn n_faces(&self) -> usize {
        self.n_faces
    }
    pub fn topology(&self) -> &Topology {
        &self.topology
    }
    /// The unit the coordinates were given in; [`Mesh::positions`] are in mm.
    pub fn unit(&self) -> LengthUnit {
        self.unit
    }
    /// Boundary loops (naked edges), ordered along the faces' orientation.
    pub fn boundary_loops(&self) -> &[BoundaryLoop] {
        self.topology.boundary_loops()
    }
    pub fn warnings(&self) -> &[MeshWarning] {
        &self.warnings
    }
    /// The three corner positions of triangle `t`.
    pub fn triangle_points(&self, t: usize) -> [Point3<f64>; 3] {
        self.triangles[t].map(|v| self.positions[v as usize])
    }
    /// Twice the area vector (cross product of two edges) of triangle `t`.
    pub fn triangle_cross(&self, t: usize) -> Vector3<f64> {
        let [a, b, c] = self.triangle_points(t);
        (b - a).cross(&(c - a))
    }
    /// Mean edge length over all edges, the `h` of the heat method.
    pub fn mean_edge_length(&self) -> f64 {
        let edges = self.topology.edges();
        let sum: f64 = edges
            .iter()
            .map(|&[a, b]| (self.positions[a as usize] - self.positions[b as usize]).norm())
            .sum();
        sum / edges.len().max(1) as f64
    }
    /// Axis-aligned bounding box (min, max).
    pub fn bounding_box(&self) -> (Point3<f64>, Point3<f64>) {
        let mut lo = Point3::from([f64::INFINITY; 3]);
        let mut hi = Point3::from([f64::NEG_INFINITY; 3]);
        for p in &self.positions {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        (lo, hi)
    }
    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| 0.5 * self.triangle_cross(t).norm())
            .sum()
    }
}
