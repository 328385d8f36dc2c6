//! Slicing: iso-curves of a scalar field at the layer interval, the printing layers (paper 3.1).
//!
//! Contract shared with GraphGen, CurveAdjust and Lattice: fields may be added, none renamed.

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
