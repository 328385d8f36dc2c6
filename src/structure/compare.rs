//! Orders compared by their worst partial state: the worst deflection of prints of the same layers
//! in different orders (DFS against LFS), and a search among sibling branches for an order change
//! that lowers it.
//!
//! Candidates at each joint with two or more child branches, over the curves of the children's
//! subtrees (every other curve keeps its place, each subtree its own order):
//! - one child's subtree printed before its siblings';
//! - the subtrees interleaved level by level (LFS above this joint only);
//! - the subtrees one after another in their current order (DFS above this joint only).

use super::material::StructureOptions;
use super::report::StructureReport;
use super::states::State;
use crate::dfs::Order;
use crate::error::Result;
use crate::graph_gen::CurveGraph;
use crate::lattice::Lattice;
use crate::monitor::Monitor;
use crate::slicing::Layers;
use serde::Serialize;

/// The worst partial state of a print in one order.
#[derive(Debug, Clone, Serialize)]
pub struct OrderOutcome {
    pub name: String,
    /// The state of largest deflection (`None`: nothing moved).
    pub worst: Option<State>,
    /// Every state supported and solved.
    pub stable: bool,
    pub pass: bool,
}

impl OrderOutcome {
    fn new(name: String, report: &StructureReport) -> OrderOutcome {
        OrderOutcome {
            name,
            worst: report.worst_state().cloned(),
            stable: report.unstable.is_empty(),
            pass: report.pass,
        }
    }

    /// The worst deflection (mm), infinite for an order with an unstable state.
    pub fn worst_deflection(&self) -> f64 {
        if !self.stable {
            return f64::INFINITY;
        }
        self.worst
            .as_ref()
            .and_then(|s| s.max_displacement)
            .map_or(0.0, |p| p.value)
    }
}

/// Analyses each named print (the same layers in different orders), checkpointing after each.
pub fn compare_orders(
    prints: &[(&str, &Lattice)],
    options: &StructureOptions,
    monitor: &Monitor,
) -> Result<Vec<OrderOutcome>> {
    let mut out = Vec::new();
    for (i, (name, lattice)) in prints.iter().enumerate() {
        let report = StructureReport::analyse(lattice, options, &Monitor::none())?;
        out.push(OrderOutcome::new(name.to_string(), &report));
        monitor.checkpoint(i + 1, prints.len())?;
    }
    Ok(out)
}

/// An order that lowers the worst deflection.
#[derive(Debug, Clone, Serialize)]
pub struct Suggestion {
    pub description: String,
    /// The curves in the suggested printing order.
    pub curves: Vec<u32>,
    /// How much lower its worst deflection is (mm); `None` when the current order has an unstable
    /// state and this one has none.
    pub gain: Option<f64>,
}

/// The sibling-order search: the current order, every candidate tried, the best if it is better.
#[derive(Debug, Clone, Serialize)]
pub struct SiblingSearch {
    pub current: OrderOutcome,
    pub candidates: Vec<OrderOutcome>,
    pub suggestion: Option<Suggestion>,
}

/// Tries the sibling-order candidates of `order` (see the module doc): `build` makes the lattice of
/// an order (as the pipeline builds it), each lattice is analysed with `options`. Checkpoints
/// `monitor` after each candidate.
pub fn suggest_sibling_order(
    graph: &CurveGraph,
    layers: &Layers,
    order: &Order,
    build: &mut dyn FnMut(&Order) -> Result<Lattice>,
    options: &StructureOptions,
    monitor: &Monitor,
) -> Result<SiblingSearch> {
    let current_report = StructureReport::analyse(&build(order)?, options, &Monitor::none())?;
    let current = OrderOutcome::new("current".into(), &current_report);
    let orders = sibling_orders(graph, layers, order);
    let mut candidates = Vec::with_capacity(orders.len());
    // The best candidate so far that beats the current order: (index, worst deflection, curves).
    let mut best: Option<(usize, f64, Vec<u32>)> = None;
    let n = orders.len();
    for (i, (description, curves)) in orders.into_iter().enumerate() {
        let candidate = Order::new(graph, layers, curves)?;
        let report = StructureReport::analyse(&build(&candidate)?, options, &Monitor::none())?;
        let outcome = OrderOutcome::new(description, &report);
        let worst = outcome.worst_deflection();
        if worst < best.as_ref().map_or(current.worst_deflection(), |b| b.1) {
            best = Some((i, worst, candidate.curves));
        }
        candidates.push(outcome);
        monitor.checkpoint(i + 1, n)?;
    }
    let before = current.worst_deflection();
    let suggestion = best.map(|(i, after, curves)| Suggestion {
        description: candidates[i].name.clone(),
        curves,
        gain: before.is_finite().then_some(before - after),
    });
    Ok(SiblingSearch {
        current,
        candidates,
        suggestion,
    })
}

/// The candidate orders at every joint, described, without repeats and without the order itself.
pub fn sibling_orders(graph: &CurveGraph, layers: &Layers, order: &Order) -> Vec<(String, Vec<u32>)> {
    let mut position = vec![usize::MAX; graph.n_curves];
    for (i, &c) in order.curves.iter().enumerate() {
        if let Some(p) = position.get_mut(c as usize) {
            *p = i;
        }
    }
    let level = |c: u32| layers.curves.get(c as usize).map_or(0, |c| c.level_index);
    let mut out: Vec<(String, Vec<u32>)> = Vec::new();
    for (b, branch) in graph.branches.iter().enumerate() {
        if branch.children.len() < 2 {
            continue;
        }
        // Per child, its subtree's curves; which subtree each curve of the joint belongs to.
        let mut owner = vec![None; graph.n_curves];
        for (i, &child) in branch.children.iter().enumerate() {
            let mut stack = vec![child];
            while let Some(s) = stack.pop() {
                let Some(sub) = graph.branches.get(s as usize) else {
                    continue;
                };
                for &c in &sub.curves {
                    if let Some(o) = owner.get_mut(c as usize) {
                        *o = Some(i);
                    }
                }
                stack.extend(&sub.children);
            }
        }
        let mut slots: Vec<usize> = (0..graph.n_curves)
            .filter(|&c| owner[c].is_some() && position[c] != usize::MAX)
            .map(|c| position[c])
            .collect();
        slots.sort_unstable();
        let sequence: Vec<u32> = slots.iter().map(|&p| order.curves[p]).collect();
        let of = |c: u32| owner[c as usize].unwrap_or(0);
        let children = &branch.children;
        let mut variants: Vec<(String, Vec<u32>)> = Vec::new();
        for (i, &child) in children.iter().enumerate() {
            let mut first: Vec<u32> = sequence.iter().copied().filter(|&c| of(c) == i).collect();
            first.extend(sequence.iter().copied().filter(|&c| of(c) != i));
            variants.push((format!("print branch {child} before its siblings on branch {b}"), first));
        }
        let mut interleaved = sequence.clone();
        interleaved.sort_by_key(|&c| level(c));
        variants.push((
            format!("interleave the branches on branch {b} level by level"),
            interleaved,
        ));
        let mut blocks: Vec<usize> = Vec::new();
        for &c in &sequence {
            if !blocks.contains(&of(c)) {
                blocks.push(of(c));
            }
        }
        let serial: Vec<u32> = blocks
            .iter()
            .flat_map(|&i| sequence.iter().copied().filter(move |&c| of(c) == i))
            .collect();
        variants.push((format!("print the branches on branch {b} one after another"), serial));
        for (description, variant) in variants {
            let mut curves = order.curves.clone();
            for (&slot, &c) in slots.iter().zip(&variant) {
                curves[slot] = c;
            }
            if curves != order.curves && out.iter().all(|(_, o)| *o != curves) {
                out.push((description, curves));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dfs::{check, validate, OrderRules};
    use crate::lattice::{synthetic, LatticeOptions};

    fn options() -> LatticeOptions {
        LatticeOptions {
            node_interval: 12.0,
            ..Default::default()
        }
    }

    #[test]
    fn sibling_candidates_keep_every_branch_in_order_and_are_new() {
        let (layers, graph, order) = synthetic::y_tree(3, 4, 40.0, 20.0);
        let candidates = sibling_orders(&graph, &layers, &order);
        // Y: branch 2 first, interleaved (branch 1 first is the DFS order itself, serial too).
        assert_eq!(candidates.len(), 2, "{candidates:?}");
        for (description, curves) in &candidates {
            assert_ne!(curves, &order.curves, "{description}");
            let mut sorted = curves.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..graph.n_curves as u32).collect::<Vec<_>>());
            // Criteria 2 (printable), whatever jumps the order makes between branches.
            let o = Order::new(&graph, &layers, curves.clone()).unwrap();
            check(&graph, &o.curves, OrderRules::Printable).unwrap();
        }
        let swapped = &candidates[0].1;
        // One sibling after the other still jumps only where it must (Criteria 1).
        validate(&graph, swapped).unwrap();
        assert_eq!(&swapped[..3], &order.curves[..3], "the root keeps its place");
        assert_eq!(&swapped[3..7], &graph.branches[2].curves[..], "branch 2 first");
    }

    #[test]
    fn lfs_against_dfs_and_the_sibling_search_report_their_worst_states() {
        let (layers, graph, order) = synthetic::y_tree(3, 4, 40.0, 20.0);
        let mut build = |o: &Order| Lattice::build(&layers, &graph, o, &options());
        let dfs = build(&order).unwrap();
        let lfs_order = crate::dfs::lfs(&graph, &layers).unwrap();
        let lfs = build(&lfs_order).unwrap();
        let so = StructureOptions::default();
        let outcomes = compare_orders(&[("dfs", &dfs), ("lfs", &lfs)], &so, &Monitor::none()).unwrap();
        assert_eq!(outcomes.len(), 2);
        for (o, l) in outcomes.iter().zip([&dfs, &lfs]) {
            let report = StructureReport::analyse(l, &so, &Monitor::none()).unwrap();
            assert_eq!(o.worst_deflection(), report.worst_deflection());
            assert!(o.stable && o.worst_deflection() > 0.0);
        }
        let search = suggest_sibling_order(&graph, &layers, &order, &mut build, &so, &Monitor::none()).unwrap();
        assert_eq!(search.current.worst_deflection(), outcomes[0].worst_deflection());
        assert_eq!(search.candidates.len(), 2);
        let best = search
            .candidates
            .iter()
            .map(OrderOutcome::worst_deflection)
            .fold(f64::INFINITY, f64::min);
        match &search.suggestion {
            Some(s) => {
                let gain = s.gain.unwrap();
                assert!(gain > 0.0);
                assert!((search.current.worst_deflection() - gain - best).abs() < 1e-12);
            }
            None => assert!(best >= search.current.worst_deflection()),
        }
    }
}
