//! Path: the lattice as one printable sequence of node visits (paper 3.5, 4.1-4.4).
//!
//! Contract shared with the exports: fields may be added, none renamed.

use nalgebra::{Point3, Vector3};
use serde::Serialize;

/// What the move into a visit lays down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum StrutKind {
    /// Fig. 8a: zigzag between internal and external nodes of one layer.
    HorizontalZigzag,
    /// Fig. 8b: along the layer.
    Horizontal,
    /// Fig. 8c: zigzag between consecutive layers (internal-internal or external-external).
    VerticalZigzag,
    /// Fig. 8d: internal lower node to external upper node.
    InclinedZigzag,
    /// Extruder off: a move between separate parts of the path.
    Travel,
}

/// One node visit of the printing path: the move from the previous visit ends here.
#[derive(Debug, Clone, Serialize)]
pub struct Visit {
    /// Lattice node index.
    pub node: u32,
    /// Nozzle tip position (mm).
    pub position: Point3<f64>,
    /// Unit vector the nozzle points along (tool Z): straight down is (0, 0, -1).
    pub tool_axis: Vector3<f64>,
    /// What the move into this visit lays down (`Travel` for the first visit).
    pub kind: StrutKind,
    /// Whether the extruder is on during the move into this visit.
    pub extrude: bool,
    /// Tool speed during the move into this visit (m/s).
    pub speed: f64,
    /// Dwell at the node after arriving (s).
    pub dwell: f64,
}
