//! DFS: the printing order of layers (paper 3.3, Alg. 2, Criteria 1 and 2); LFS as the alternative.
//!
//! Contract shared with CurveAdjust, Lattice and Path: fields may be added, none renamed.

use serde::Serialize;

/// A printing order of the curves.
#[derive(Debug, Clone, Serialize)]
pub struct Order {
    /// Every curve exactly once, in printing order.
    pub curves: Vec<u32>,
    /// Positions `i` in `curves` where `curves[i]` does not follow `curves[i - 1]` along a graph edge.
    pub jumps: Vec<usize>,
    /// Extrusion-head travel the jumps cost: the sum of centre-to-centre distances (mm).
    pub jump_travel: f64,
}
