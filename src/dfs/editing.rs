//! Branch-level editing of a printing order, as a designer does it in Grasshopper: an order given
//! as a sequence of branches, and the curves that may come next after a prefix (for a user
//! interface that offers only valid choices).

use super::validate::{check, OrderRules};
use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;

/// The curve order that prints `branches` one after the other, each bottom-up; checked against
/// `rules`.
pub fn from_branches(graph: &CurveGraph, branches: &[u32], rules: OrderRules) -> Result<Vec<u32>> {
    let mut curves = Vec::with_capacity(graph.n_curves);
    for (i, &b) in branches.iter().enumerate() {
        let branch = graph.branches.get(b as usize).ok_or_else(|| {
            Error::InvalidArgument(format!(
                "position {i}: branch {b} does not exist: the graph has {} branches",
                graph.branches.len()
            ))
        })?;
        curves.extend_from_slice(&branch.curves);
    }
    check(graph, &curves, rules)?;
    Ok(curves)
}

/// The curves that may be printed right after `prefix` under `rules`: every unprinted curve whose
/// curves beneath are all printed (`Printable`); for `Paper`, only those adjacent to the last
/// curve when it can continue.
pub fn next_curves(graph: &CurveGraph, prefix: &[u32], rules: OrderRules) -> Result<Vec<u32>> {
    let n = graph.n_curves;
    let mut printed = vec![false; n];
    for (i, &c) in prefix.iter().enumerate() {
        let slot = printed.get_mut(c as usize).ok_or_else(|| {
            Error::InvalidArgument(format!(
                "position {i}: curve {c} does not exist: the graph has {n} curves"
            ))
        })?;
        if std::mem::replace(slot, true) {
            return Err(Error::Topology(format!("position {i}: curve {c} is printed twice")));
        }
        if let Some(&l) = graph.lower[c as usize].iter().find(|&&l| !printed[l as usize]) {
            return Err(Error::Topology(format!(
                "Criteria 2, position {i}: curve {c} is printed before curve {l} beneath it"
            )));
        }
    }
    let ready = |c: usize| !printed[c] && graph.lower[c].iter().all(|&l| printed[l as usize]);
    let all: Vec<u32> = (0..n).filter(|&c| ready(c)).map(|c| c as u32).collect();
    let continuing: Vec<u32> = match (rules, prefix.last()) {
        (OrderRules::Paper, Some(&last)) => graph.upper[last as usize]
            .iter()
            .copied()
            .filter(|&u| ready(u as usize))
            .collect(),
        _ => Vec::new(),
    };
    Ok(if continuing.is_empty() { all } else { continuing })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph_gen::build;
    use crate::slicing::test_meshes::ring_tube;
    use crate::slicing::test_support::sliced;

    fn u_graph() -> CurveGraph {
        let (mesh, field, layers) = sliced(&ring_tube(100.0, 20.0, 31, 16, false), 10.0);
        build(&mesh, &field, &layers).unwrap()
    }

    #[test]
    fn a_branch_sequence_is_the_branches_bottom_up_and_must_be_printable() {
        let g = u_graph();
        assert_eq!(g.branches.len(), 3);
        let order = from_branches(&g, &[0, 2, 1], OrderRules::Printable).unwrap();
        let expected: Vec<u32> = [0usize, 2, 1]
            .iter()
            .flat_map(|&b| g.branches[b].curves.clone())
            .collect();
        assert_eq!(order, expected);
        let child = g.branches.iter().position(|b| b.parent.is_some()).unwrap() as u32;
        let other = 3 - child;
        let e = from_branches(&g, &[child, 0, other], OrderRules::Printable)
            .unwrap_err()
            .to_string();
        assert!(e.contains("Criteria 2"), "{e}");
        assert!(from_branches(&g, &[0, 9], OrderRules::Printable)
            .unwrap_err()
            .to_string()
            .contains("branch 9"));
    }

    #[test]
    fn the_next_curves_are_those_standing_on_printed_ones() {
        let g = u_graph();
        let trunk = &g.branches[0].curves;
        let start = next_curves(&g, &[], OrderRules::Printable).unwrap();
        assert_eq!(start, vec![trunk[0]], "only the plate layer can start");
        let up_to_joint = next_curves(&g, trunk, OrderRules::Printable).unwrap();
        let mut firsts: Vec<u32> = g.branches[1..].iter().map(|b| b.curves[0]).collect();
        firsts.sort();
        assert_eq!(up_to_joint, firsts, "both children's first layers");
        // Into one arm: Printable offers the other arm too, Paper only the way up.
        let mut prefix = trunk.clone();
        prefix.push(g.branches[1].curves[0]);
        let printable = next_curves(&g, &prefix, OrderRules::Printable).unwrap();
        let paper = next_curves(&g, &prefix, OrderRules::Paper).unwrap();
        assert!(printable.contains(&g.branches[2].curves[0]) && printable.contains(&g.branches[1].curves[1]));
        assert_eq!(paper, vec![g.branches[1].curves[1]]);
        assert!(next_curves(&g, &[trunk[1]], OrderRules::Printable).is_err());
    }
}
