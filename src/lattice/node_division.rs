//! Node division (paper 3.5): each curve divided into nodes at equal arc length from its seam, with
//! one node count per branch and children's counts adding up to their parent's (Fig. 9).

use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::slicing::Curve;
use nalgebra::Point3;

/// Smallest node count of a layer: a ring needs three nodes to enclose anything.
pub const MIN_NODES: usize = 3;

/// Where a node lies on its curve: the polyline segment `points[segment] -> points[segment + 1]`
/// (wrapping) and the parameter along it.
#[derive(Debug, Clone, Copy)]
pub struct CurveParam {
    pub segment: usize,
    pub t: f64,
}

/// `n` points at arc length `k L / n` from the seam `points[0]`, in the curve's orientation.
pub fn divide(curve: &Curve, n: usize) -> Vec<(Point3<f64>, CurveParam)> {
    let pts = &curve.points;
    let m = pts.len();
    let seg_len = |i: usize| (pts[(i + 1) % m] - pts[i]).norm();
    let total: f64 = (0..m).map(seg_len).sum();
    let mut out = Vec::with_capacity(n);
    let (mut segment, mut start) = (0usize, 0.0f64);
    for k in 0..n {
        let s = total * k as f64 / n as f64;
        while segment + 1 < m && start + seg_len(segment) < s {
            start += seg_len(segment);
            segment += 1;
        }
        let len = seg_len(segment);
        let t = if len > 0.0 {
            ((s - start) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let a = pts[segment];
        let b = pts[(segment + 1) % m];
        out.push((a + (b - a) * t, CurveParam { segment, t }));
    }
    out
}

/// Splits `total` into integer shares proportional to `weights` (largest remainder), each at least its
/// `min`. The caller guarantees `total >= sum(mins)`.
pub fn apportion(total: usize, weights: &[f64], mins: &[usize]) -> Vec<usize> {
    let sum_w: f64 = weights.iter().sum();
    let quota: Vec<f64> = weights.iter().map(|w| total as f64 * w / sum_w).collect();
    let mut share: Vec<usize> = quota
        .iter()
        .zip(mins)
        .map(|(q, &m)| (q.floor() as usize).max(m))
        .collect();
    loop {
        let assigned: usize = share.iter().sum();
        if assigned == total {
            return share;
        }
        let candidates = (0..share.len()).filter(|&i| assigned < total || share[i] > mins[i]);
        let pick = if assigned < total {
            candidates.max_by(|&i, &j| (quota[i] - share[i] as f64).total_cmp(&(quota[j] - share[j] as f64)))
        } else {
            candidates.max_by(|&i, &j| (share[i] as f64 - quota[i]).total_cmp(&(share[j] as f64 - quota[j])))
        };
        match pick {
            Some(i) if assigned < total => share[i] += 1,
            Some(i) => share[i] -= 1,
            None => return share,
        }
    }
}

/// Node count of every branch: equal on the layers of a branch, children's counts summing to the
/// parent's (shared by the perimeter of their first layers), the root count chosen so that the arc
/// spacing over all layers is, in the least-squares log sense, closest to `interval`.
pub fn branch_counts(graph: &CurveGraph, curves: &[Curve], interval: f64) -> Result<Vec<usize>> {
    let nb = graph.branches.len();
    let first_len = |b: usize| {
        graph.branches[b]
            .curves
            .first()
            .map_or(0.0, |&c| curves[c as usize].length)
    };
    // Smallest count each branch needs so that every descendant gets MIN_NODES (bottom-up).
    let order = top_down_order(graph)?;
    let mut need = vec![MIN_NODES; nb];
    for &b in order.iter().rev() {
        let sum: usize = graph.branches[b].children.iter().map(|&c| need[c as usize]).sum();
        need[b] = need[b].max(sum);
    }
    // Fraction of its root's count each branch receives, for the initial estimate.
    let mut fraction = vec![1.0; nb];
    for &b in &order {
        let children = &graph.branches[b].children;
        let sum: f64 = children.iter().map(|&c| first_len(c as usize)).sum();
        for &c in children {
            fraction[c as usize] = fraction[b] * first_len(c as usize) / sum;
        }
    }
    let mut counts = vec![0usize; nb];
    for root in order.iter().copied().filter(|&b| graph.branches[b].parent.is_none()) {
        let tree = subtree(graph, root);
        let logs: Vec<(usize, f64)> = tree
            .iter()
            .flat_map(|&b| graph.branches[b].curves.iter().map(move |&c| (b, c)))
            .map(|(b, c)| (b, curves[c as usize].length.ln()))
            .collect();
        let estimate = logs
            .iter()
            .map(|&(b, l)| l - (fraction[b] * interval).ln())
            .sum::<f64>()
            / logs.len() as f64;
        let centre = estimate.exp().round().max(1.0) as usize;
        let lo = centre.saturating_sub(3).max(need[root]);
        let hi = (centre + 3).max(lo);
        let cost = |candidate: &[usize]| -> f64 {
            logs.iter()
                .map(|&(b, l)| (l - (candidate[b] as f64 * interval).ln()).powi(2))
                .sum()
        };
        let mut best: Option<(f64, Vec<usize>)> = None;
        for n_root in lo..=hi {
            let mut trial = counts.clone();
            trial[root] = n_root;
            distribute(graph, &tree, curves, &need, &mut trial);
            let c = cost(&trial);
            if best.as_ref().is_none_or(|(bc, _)| c < *bc) {
                best = Some((c, trial));
            }
        }
        if let Some((_, trial)) = best {
            counts = trial;
        }
    }
    Ok(counts)
}

/// Fills the counts of the descendants of `tree[0]` from its count, top-down.
fn distribute(graph: &CurveGraph, tree: &[usize], curves: &[Curve], need: &[usize], counts: &mut [usize]) {
    for &b in tree {
        let children: Vec<usize> = graph.branches[b].children.iter().map(|&c| c as usize).collect();
        if children.is_empty() {
            continue;
        }
        let weights: Vec<f64> = children
            .iter()
            .map(|&c| {
                graph.branches[c]
                    .curves
                    .first()
                    .map_or(1.0, |&k| curves[k as usize].length)
            })
            .collect();
        let mins: Vec<usize> = children.iter().map(|&c| need[c]).collect();
        for (c, n) in children.iter().zip(apportion(counts[b], &weights, &mins)) {
            counts[*c] = n;
        }
    }
}

/// Branch indices parents-first; fails on a parent/child cycle or an index out of range.
pub fn top_down_order(graph: &CurveGraph) -> Result<Vec<usize>> {
    let nb = graph.branches.len();
    let mut order = Vec::with_capacity(nb);
    let mut seen = vec![false; nb];
    for root in (0..nb).filter(|&b| graph.branches[b].parent.is_none()) {
        let mut stack = vec![root];
        while let Some(b) = stack.pop() {
            if std::mem::replace(&mut seen[b], true) {
                return Err(Error::Topology(format!(
                    "branch {b} is reached twice through its parents"
                )));
            }
            order.push(b);
            for &c in &graph.branches[b].children {
                let c = c as usize;
                if c >= nb || graph.branches[c].parent != Some(b as u32) {
                    return Err(Error::Topology(format!(
                        "branch {b} lists child {c}, which does not name it as parent"
                    )));
                }
                stack.push(c);
            }
        }
    }
    if let Some(b) = seen.iter().position(|s| !s) {
        return Err(Error::Topology(format!(
            "branch {b} does not descend from a root branch (a cycle?)"
        )));
    }
    Ok(order)
}

fn subtree(graph: &CurveGraph, root: usize) -> Vec<usize> {
    let mut out = vec![root];
    let mut i = 0;
    while let Some(&b) = out.get(i) {
        out.extend(graph.branches[b].children.iter().map(|&c| c as usize));
        i += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::synthetic;

    #[test]
    fn divide_gives_equal_arc_spacing_from_the_seam() {
        let layers = synthetic::tube(1, 50.0, 20.0, 64).0;
        let curve = &layers.curves[0];
        let nodes = divide(curve, 10);
        assert!((nodes[0].0 - curve.points[0]).norm() < 1e-12, "first node is the seam");
        let chord = 2.0 * 50.0 * (std::f64::consts::PI / 10.0).sin();
        for k in 0..10 {
            let d = (nodes[(k + 1) % 10].0 - nodes[k].0).norm();
            assert!((d - chord).abs() < 0.2, "spacing {d} vs {chord}");
        }
        // Orientation: the second node follows the curve's direction (counter-clockwise here).
        assert!(nodes[1].0.y > 0.0);
    }

    #[test]
    fn apportion_sums_exactly_and_respects_minimums() {
        assert_eq!(apportion(40, &[1.0, 1.0], &[3, 3]), vec![20, 20]);
        assert_eq!(apportion(41, &[2.0, 1.0, 1.0], &[3, 3, 3]).iter().sum::<usize>(), 41);
        assert_eq!(apportion(10, &[100.0, 1.0], &[3, 3]), vec![7, 3]);
    }

    #[test]
    fn counts_are_equal_per_branch_and_add_up_at_joints() {
        let (layers, graph, _) = synthetic::y_tree(6, 5, 40.0, 20.0);
        let counts = branch_counts(&graph, &layers.curves, 15.0).unwrap();
        assert_eq!(counts[1] + counts[2], counts[0]);
        let root_len = layers.curves[0].length;
        assert!(
            ((root_len / counts[0] as f64) - 15.0).abs() < 5.0,
            "root spacing near the target"
        );
    }
}
