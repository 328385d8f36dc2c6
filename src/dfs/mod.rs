//! DFS: the printing order of layers (paper 3.3, Alg. 2, Criteria 1 and 2); LFS as the alternative.
//!
//! Contract shared with CurveAdjust, Lattice and Path: fields may be added, none renamed.
//!
//! Criteria, as checked by [`check`] with its [`OrderRules`]:
//! - Criteria 2 (`Printable`): a curve is printed only after all its lower neighbours. On a tree
//!   that is the one layer beneath; at a merge of a cyclic graph it is every layer merging into it.
//!   Both DFS and LFS satisfy it, and it is what every later stage requires.
//! - Criteria 1 (`Paper`, with Criteria 2): consecutive curves are adjacent, except at a jump. A
//!   jump (a travel move) is allowed only where continuous printing is impossible: when the curve
//!   just printed has no upper neighbour that could be printed next (all are printed, or wait for
//!   another lower neighbour). The paper's DFS satisfies it; LFS does not.
//!
//! Branch-level editing ([`editing`]): an order given as a sequence of branches, and the curves
//! that may come next after a prefix.

mod depth_first;
pub mod editing;
mod layer_first;
mod validate;

pub use depth_first::dfs;
pub use layer_first::lfs;
pub use validate::{check, validate, OrderRules, OrderViolation};

use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::options::Vocabulary;
use crate::slicing::Layers;
use serde::{Deserialize, Serialize};

/// Which traversal orders the layers (paper 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OrderKind {
    /// Depth-first: one branch finished before the next (the paper's choice).
    #[default]
    Dfs,
    /// Layer-first: by height over all branches.
    Lfs,
}

impl Vocabulary for OrderKind {
    const ALL: &'static [Self] = &[OrderKind::Dfs, OrderKind::Lfs];
    const WHAT: &'static str = "order kind";
}

/// The order of `kind` over `graph` and `layers`.
pub fn order(graph: &CurveGraph, layers: &Layers, kind: OrderKind) -> Result<Order> {
    match kind {
        OrderKind::Dfs => dfs(graph, layers),
        OrderKind::Lfs => lfs(graph, layers),
    }
}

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

impl Order {
    /// An order of `curves` with its jumps and their travel measured on `graph` and `layers`.
    pub fn new(graph: &CurveGraph, layers: &Layers, curves: Vec<u32>) -> Result<Order> {
        check_inputs(graph, layers)?;
        let mut jumps = Vec::new();
        let mut jump_travel = 0.0;
        for i in 1..curves.len() {
            let (a, b) = (curves[i - 1], curves[i]);
            if !graph.is_adjacent(a, b) {
                let centre = |c: u32| {
                    layers
                        .curves
                        .get(c as usize)
                        .map(|c| c.centre)
                        .ok_or_else(|| Error::InvalidArgument(format!("curve {c} at position {i} does not exist")))
                };
                jumps.push(i);
                jump_travel += (centre(b)? - centre(a)?).norm();
            }
        }
        Ok(Order {
            curves,
            jumps,
            jump_travel,
        })
    }
}

fn check_inputs(graph: &CurveGraph, layers: &Layers) -> Result<()> {
    if graph.n_curves != layers.curves.len() {
        return Err(Error::InvalidArgument(format!(
            "the graph has {} curves, but the layers hold {}: they were not built together",
            graph.n_curves,
            layers.curves.len()
        )));
    }
    if graph.n_curves == 0 {
        return Err(Error::EmptyResult("the graph has no curve to order".into()));
    }
    if graph.lower.len() != graph.n_curves || graph.upper.len() != graph.n_curves {
        return Err(Error::InvalidArgument(format!(
            "the graph's neighbour lists cover {} / {} curves, not {}",
            graph.lower.len(),
            graph.upper.len(),
            graph.n_curves
        )));
    }
    let n = graph.n_curves as u32;
    if let Some(c) = graph.lower.iter().chain(&graph.upper).flatten().find(|&&c| c >= n) {
        return Err(Error::InvalidArgument(format!(
            "the graph refers to curve {c}, but it has {n} curves"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_gen::build;
    use crate::slicing::test_meshes::{cylinder, ring_tube};
    use crate::slicing::test_support::sliced;

    fn u_tube() -> (Layers, CurveGraph) {
        let (mesh, field, layers) = sliced(&ring_tube(100.0, 20.0, 31, 16, false), 10.0);
        let graph = build(&mesh, &field, &layers).unwrap();
        (layers, graph)
    }

    #[test]
    fn dfs_prints_branch_by_branch_with_one_jump() {
        let (layers, g) = u_tube();
        let order = dfs(&g, &layers).unwrap();
        let expected: Vec<u32> = g.branches.iter().flat_map(|b| b.curves.clone()).collect();
        assert_eq!(order.curves, expected);
        assert_eq!(
            order.jumps,
            vec![g.branches[0].curves.len() + g.branches[1].curves.len()]
        );
        let (a, b) = (order.curves[order.jumps[0] - 1], order.curves[order.jumps[0]]);
        let travel = (layers.curves[a as usize].centre - layers.curves[b as usize].centre).norm();
        assert!((order.jump_travel - travel).abs() < 1e-9);
        validate(&g, &order.curves).unwrap();
        check(&g, &order.curves, OrderRules::Printable).unwrap();
    }

    #[test]
    fn lfs_is_printable_but_not_the_papers_order() {
        let (layers, g) = u_tube();
        let order = lfs(&g, &layers).unwrap();
        check(&g, &order.curves, OrderRules::Printable).unwrap();
        assert!(order.jumps.len() > 2);
        let dfs_travel = dfs(&g, &layers).unwrap().jump_travel;
        assert!(order.jump_travel > 2.0 * dfs_travel);
        // Its first sideways step leaves an arm that could have gone on upward.
        let first = order.jumps[0];
        match validate(&g, &order.curves) {
            Err(OrderViolation::Disconnected { position, .. }) => {
                assert_eq!(position, first)
            }
            other => panic!("expected a Criteria 1 violation, got {other:?}"),
        }
    }

    #[test]
    fn the_validator_finds_the_first_violation() {
        let (mesh, field, layers) = sliced(&cylinder(10.0, 100.0, 24, 10), 10.0);
        let g = build(&mesh, &field, &layers).unwrap();
        let good: Vec<u32> = (0..g.n_curves as u32).collect();
        validate(&g, &good).unwrap();
        let mut swapped = good.clone();
        swapped.swap(3, 4);
        assert_eq!(
            validate(&g, &swapped),
            Err(OrderViolation::Unsupported {
                position: 3,
                curve: 4,
                lower: 3
            })
        );
        let mut repeated = good.clone();
        repeated[5] = 2;
        assert_eq!(
            validate(&g, &repeated),
            Err(OrderViolation::Repeated {
                position: 5,
                curve: 2,
                first: 2
            })
        );
        assert!(matches!(
            validate(&g, &good[1..]),
            Err(OrderViolation::WrongLength { .. })
        ));
        let mut out = good.clone();
        out[0] = 99;
        assert_eq!(
            validate(&g, &out),
            Err(OrderViolation::OutOfRange { position: 0, curve: 99 })
        );
    }

    #[test]
    fn on_a_cyclic_graph_the_merging_curve_waits_for_both_sides() {
        let (mesh, field, layers) = sliced(&ring_tube(100.0, 20.0, 40, 16, true), 10.0);
        let g = build(&mesh, &field, &layers).unwrap();
        let order = dfs(&g, &layers).unwrap();
        validate(&g, &order.curves).unwrap();
        let merge = *g.joints.iter().find(|&&j| g.lower[j as usize].len() == 2).unwrap();
        let at = |c: u32| order.curves.iter().position(|&x| x == c).unwrap();
        assert!(g.lower[merge as usize].iter().all(|&l| at(l) < at(merge)));
        assert_eq!(order.jumps.len(), 1);
        validate(&g, &lfs(&g, &layers).unwrap().curves).unwrap_err();
    }

    #[test]
    fn mismatched_inputs_are_refused() {
        let (layers, g) = u_tube();
        let mut fewer = layers.clone();
        fewer.curves.pop();
        assert!(matches!(dfs(&g, &fewer), Err(Error::InvalidArgument(_))));
        assert!(matches!(lfs(&g, &fewer), Err(Error::InvalidArgument(_))));
    }
}
