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

/// Splits `total` into integer shares proportional to `weights` (largest remainder), each within
/// `[mins[i], maxs[i]]` where the bounds allow it; past them the maxima give way first, never the
/// minima. The caller guarantees `total >= sum(mins)`.
pub fn apportion(total: usize, weights: &[f64], mins: &[usize], maxs: &[usize]) -> Vec<usize> {
    let sum_w: f64 = weights.iter().sum();
    let quota: Vec<f64> = weights.iter().map(|w| total as f64 * w / sum_w).collect();
    let mut share: Vec<usize> = (0..quota.len())
        .map(|i| (quota[i].floor() as usize).min(maxs[i]).max(mins[i]))
        .collect();
    for respect_max in [true, false] {
        loop {
            let assigned: usize = share.iter().sum();
            if assigned == total {
                return share;
            }
            let grow = assigned < total;
            let movable = (0..share.len()).filter(|&i| {
                if grow {
                    !respect_max || share[i] < maxs[i]
                } else {
                    share[i] > mins[i]
                }
            });
            // Move the share furthest from its quota in the needed direction.
            let gap = |i: usize| {
                if grow {
                    quota[i] - share[i] as f64
                } else {
                    share[i] as f64 - quota[i]
                }
            };
            match movable.max_by(|&i, &j| gap(i).total_cmp(&gap(j))) {
                Some(i) if grow => share[i] += 1,
                Some(i) => share[i] -= 1,
                None => break,
            }
        }
    }
    share
}

/// What the node counts aim at: arc spacing near `target`, never below `min` on a layer, and the
/// spacing of the external nodes (whose ring is longer by about `2 pi offset`) at most `max_ext`.
#[derive(Debug, Clone, Copy)]
pub struct Spacing {
    pub target: f64,
    pub min: f64,
    pub max_ext: f64,
    pub offset: f64,
}

/// Weight of a spacing outside its printable bounds against the log-deviation from the target.
const OUT_OF_BOUNDS_WEIGHT: f64 = 1e4;

/// Node count of every branch: equal on the layers of a branch, children's counts summing to the
/// parent's (shared by the perimeter of their first layers). Each root's count is the one whose
/// spacings over all layers of its tree are, in the least-squares log sense, closest to the
/// target, with spacings outside the printable bounds weighted heavily.
pub fn branch_counts(graph: &CurveGraph, curves: &[Curve], spacing: Spacing) -> Result<Vec<usize>> {
    let nb = graph.branches.len();
    let order = top_down_order(graph)?;
    let ext_extra = std::f64::consts::TAU * spacing.offset;
    // Printable count range of each branch alone, then of its subtree (bottom-up): a parent's count
    // is its children's sum, so it must also lie within the sum of their ranges.
    let mut range: Vec<(usize, usize)> = (0..nb)
        .map(|b| {
            let lens = graph.branches[b].curves.iter().map(|&c| curves[c as usize].length);
            let longest = lens.clone().fold(0.0, f64::max);
            let shortest = lens.fold(f64::INFINITY, f64::min);
            let lo = (((longest + ext_extra) / spacing.max_ext).ceil() as usize).max(MIN_NODES);
            let hi = ((shortest / spacing.min).floor() as usize).max(lo);
            (lo, hi)
        })
        .collect();
    for &b in order.iter().rev() {
        let children = &graph.branches[b].children;
        if children.is_empty() {
            continue;
        }
        let lo: usize = children.iter().map(|&c| range[c as usize].0).sum();
        let hi: usize = children.iter().map(|&c| range[c as usize].1).sum();
        let (own_lo, own_hi) = range[b];
        let lo = own_lo.max(lo);
        range[b] = (lo, own_hi.min(hi).max(lo));
    }
    let mut counts = vec![0usize; nb];
    for root in order.iter().copied().filter(|&b| graph.branches[b].parent.is_none()) {
        let tree = subtree(graph, root);
        let lengths: Vec<(usize, f64)> = tree
            .iter()
            .flat_map(|&b| {
                graph.branches[b]
                    .curves
                    .iter()
                    .map(move |&c| (b, curves[c as usize].length))
            })
            .collect();
        let cost = |candidate: &[usize]| -> f64 {
            lengths
                .iter()
                .map(|&(b, len)| {
                    let n = candidate[b] as f64;
                    let (s, s_ext) = (len / n, (len + ext_extra) / n);
                    let below = (spacing.min / s).ln().max(0.0);
                    let above = (s_ext / spacing.max_ext).ln().max(0.0);
                    (s / spacing.target).ln().powi(2) + OUT_OF_BOUNDS_WEIGHT * (below.powi(2) + above.powi(2))
                })
                .sum()
        };
        let (lo, hi) = range[root];
        let mut best: Option<(f64, Vec<usize>)> = None;
        for n_root in lo..=hi.min(lo + MAX_CANDIDATES) {
            let mut trial = counts.clone();
            trial[root] = n_root;
            distribute(graph, &tree, curves, &range, &mut trial);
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

/// Root counts tried above the minimum: bounds the search on absurdly fine intervals.
const MAX_CANDIDATES: usize = 20_000;

/// Fills the counts of the descendants of `tree[0]` from its count, top-down.
fn distribute(graph: &CurveGraph, tree: &[usize], curves: &[Curve], range: &[(usize, usize)], counts: &mut [usize]) {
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
        // Minimum: enough for every descendant's MIN_NODES, whatever the printable ranges say.
        let mins: Vec<usize> = children.iter().map(|&c| subtree_leaves(graph, c) * MIN_NODES).collect();
        let lows: Vec<usize> = children.iter().map(|&c| range[c].0).collect();
        let highs: Vec<usize> = children.iter().map(|&c| range[c].1).collect();
        let lows_fit = lows.iter().sum::<usize>() <= counts[b];
        let shares = apportion(counts[b], &weights, if lows_fit { &lows } else { &mins }, &highs);
        for (c, n) in children.iter().zip(shares) {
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

fn subtree_leaves(graph: &CurveGraph, root: usize) -> usize {
    subtree(graph, root)
        .iter()
        .filter(|&&b| graph.branches[b].children.is_empty())
        .count()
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
        let free = [usize::MAX; 3];
        assert_eq!(apportion(40, &[1.0, 1.0], &[3, 3], &free), vec![20, 20]);
        assert_eq!(
            apportion(41, &[2.0, 1.0, 1.0], &[3, 3, 3], &free).iter().sum::<usize>(),
            41
        );
        assert_eq!(apportion(10, &[100.0, 1.0], &[3, 3], &free), vec![7, 3]);
        // Upper bounds hold while they can, then give way; minima never do.
        assert_eq!(apportion(20, &[3.0, 1.0], &[3, 3], &[12, 12]), vec![12, 8]);
        assert_eq!(apportion(30, &[3.0, 1.0], &[3, 3], &[12, 12]).iter().sum::<usize>(), 30);
    }

    #[test]
    fn counts_are_equal_per_branch_and_add_up_at_joints() {
        let (layers, graph, _) = synthetic::y_tree(6, 5, 40.0, 20.0);
        let free = Spacing {
            target: 15.0,
            min: 1.0,
            max_ext: 1e3,
            offset: 30.0,
        };
        let counts = branch_counts(&graph, &layers.curves, free).unwrap();
        assert_eq!(counts[1] + counts[2], counts[0]);
        let root_len = layers.curves[0].length;
        assert!(
            ((root_len / counts[0] as f64) - 15.0).abs() < 5.0,
            "root spacing near the target"
        );
        // A tight upper bound on the external spacing forces more nodes than the target asks for.
        let tight = Spacing { max_ext: 12.0, ..free };
        let more = branch_counts(&graph, &layers.curves, tight).unwrap();
        assert!(more[0] > counts[0]);
        for (b, branch) in graph.branches.iter().enumerate() {
            for &c in &branch.curves {
                let ext = (layers.curves[c as usize].length + std::f64::consts::TAU * 30.0) / more[b] as f64;
                assert!(ext <= 12.0 + 1e-9, "branch {b}: external spacing {ext}");
            }
        }
    }
}
