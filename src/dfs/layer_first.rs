//! Layer-first traversal (the paper's LFS alternative): level by level, each level's curves in the
//! order of their branches (so the head sweeps the branches the same way on every level).

use super::{check_inputs, Order};
use crate::error::Result;
use crate::graph_gen::CurveGraph;
use crate::slicing::Layers;

/// The layer-first printing order.
pub fn lfs(graph: &CurveGraph, layers: &Layers) -> Result<Order> {
    check_inputs(graph, layers)?;
    let mut curves: Vec<u32> = (0..graph.n_curves as u32).collect();
    let path = |c: u32| graph.curve_path.get(c as usize).copied().unwrap_or([u32::MAX; 2]);
    curves.sort_by_key(|&c| (layers.curves[c as usize].level_index, path(c)[0], c));
    Order::new(graph, layers, curves)
}
