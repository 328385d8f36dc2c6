//! Depth-first traversal (Algorithm 2), branch by branch, generalised to graphs with merges.
//!
//! A curve becomes ready when all its lower neighbours are printed. After printing a curve, the
//! traversal climbs to its lowest ready upper neighbour and keeps the other ready ones on a stack;
//! when it cannot climb, it jumps to the most recently stacked curve. On a tree this prints each
//! branch to its top before the next (the paper's order); at a merge the merging curve waits until
//! its last lower neighbour is printed, so the order is valid on any cyclic graph too.

use super::{check_inputs, Order};
use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::slicing::Layers;

/// The depth-first printing order.
pub fn dfs(graph: &CurveGraph, layers: &Layers) -> Result<Order> {
    check_inputs(graph, layers)?;
    let n = graph.n_curves;
    let key = |c: u32| {
        let curve = &layers.curves[c as usize];
        (curve.level_index, curve.centre.z, c)
    };
    let by_key = |a: &u32, b: &u32| key(*a).partial_cmp(&key(*b)).unwrap_or(std::cmp::Ordering::Equal);
    let mut waiting: Vec<usize> = graph.lower.iter().map(Vec::len).collect();
    // Roots are ready from the start; the lowest is popped first.
    let mut stack: Vec<u32> = (0..n as u32).filter(|&c| waiting[c as usize] == 0).collect();
    stack.sort_by(|a, b| by_key(b, a));
    let mut curves = Vec::with_capacity(n);
    let mut next = stack.pop();
    while let Some(c) = next {
        curves.push(c);
        let mut ready: Vec<u32> = Vec::new();
        for &u in &graph.upper[c as usize] {
            waiting[u as usize] = waiting[u as usize].saturating_sub(1);
            if waiting[u as usize] == 0 {
                ready.push(u);
            }
        }
        // Climb to the lowest; stack the rest so the next lowest comes back first.
        ready.sort_by(|a, b| by_key(b, a));
        next = ready.pop();
        stack.extend(ready);
        if next.is_none() {
            next = stack.pop();
        }
    }
    if curves.len() < n {
        let stuck = (0..n).find(|&c| waiting[c] > 0).unwrap_or(0);
        return Err(Error::Topology(format!(
            "{} curves can never be printed (first: curve {stuck}): the graph's lower/upper lists \
             form a directed cycle",
            n - curves.len()
        )));
    }
    Order::new(graph, layers, curves)
}
