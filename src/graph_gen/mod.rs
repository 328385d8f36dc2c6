//! GraphGen: the undirected graph of curves (skeleton tree), joints and branches (paper 3.2, Alg. 1).
//!
//! Contract shared with DFS, CurveAdjust and Lattice: fields may be added, none renamed.

use serde::Serialize;

/// A maximal chain of curves between joints and leaves: the paper's branch `b_i`.
#[derive(Debug, Clone, Serialize)]
pub struct Branch {
    /// Curve indices bottom to top: the layers `c_ij`, j = 0.. of this branch.
    pub curves: Vec<u32>,
    /// The branch below, whose top curve this branch's first curve sits on.
    pub parent: Option<u32>,
    /// The branches that start on this branch's top curve.
    pub children: Vec<u32>,
}

/// The graph of curves: nodes are curves, an edge joins curves that bound one band of mesh.
#[derive(Debug, Clone, Serialize)]
pub struct CurveGraph {
    pub n_curves: usize,
    /// Edges as `[lower, upper]` curve indices (lower level first).
    pub edges: Vec<[u32; 2]>,
    /// For each curve, its neighbours on the level below / above.
    pub lower: Vec<Vec<u32>>,
    pub upper: Vec<Vec<u32>>,
    /// Curves of degree >= 3: the branch joints (the paper's articulation points).
    pub joints: Vec<u32>,
    pub branches: Vec<Branch>,
    /// For each curve, its DataTree path `{branch; layer}`.
    pub curve_path: Vec<[u32; 2]>,
    /// Independent cycles of the graph (empty for a tree), each as the curves on it.
    pub cycles: Vec<Vec<u32>>,
}
