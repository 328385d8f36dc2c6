//! Node division (paper 3.5): each curve divided into nodes at equal arc length from its seam. The
//! children's first-layer counts add up to their parent's top layer (Fig. 9); within a branch the
//! count may change gradually from layer to layer (the paper keeps it equal, which deep in a tree
//! leaves no count printable on both a narrow trunk and the wide joint carrying all its leaves).

use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::slicing::Curve;
use nalgebra::Point3;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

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

impl Spacing {
    /// Printable node count range of a layer: `lo` keeps the external spacing at most `max_ext`,
    /// `hi` every chord between consecutive internal nodes at least `min` (a curve folded at a
    /// crotch has chords much shorter than its arc spacing). `lo` wins when they cross.
    fn range(&self, curve: &Curve) -> (usize, usize) {
        let lo = self.fewest(curve);
        let mut hi = ((curve.length / self.min).floor() as usize).max(lo);
        if min_chord(curve, hi) < self.min {
            // Bisect for the most nodes whose chords all pass (fewer nodes, longer chords).
            let mut pass = lo;
            while pass + 1 < hi {
                let mid = (pass + hi) / 2;
                if min_chord(curve, mid) >= self.min {
                    pass = mid;
                } else {
                    hi = mid;
                }
            }
            hi = pass;
        }
        (lo, hi)
    }

    /// The fewest nodes that keep the external spacing at most `max_ext`, and at least [`MIN_NODES`].
    fn fewest(&self, curve: &Curve) -> usize {
        let ext = curve.length + std::f64::consts::TAU * self.offset;
        ((ext / self.max_ext).ceil() as usize).max(MIN_NODES)
    }

    /// Whether some ring on `curve` is printable: its fewest nodes keep every chord at least `min`
    /// (more nodes only shorten them).
    fn holds_ring(&self, curve: &Curve) -> bool {
        min_chord(curve, self.fewest(curve)) >= self.min
    }

    /// The count nearest the target spacing within the printable range.
    fn ideal(&self, length: f64, (lo, hi): (usize, usize)) -> usize {
        ((length / self.target).round() as usize).clamp(lo, hi)
    }

    /// Whether `n` nodes on a layer of `length` keep the spacing within [`SPACING_TOLERANCE`] of
    /// the target and printable: a branch keeps its count through such layers.
    fn acceptable(&self, length: f64, n: usize, (lo, hi): (usize, usize)) -> bool {
        let ratio = length / n as f64 / self.target;
        (lo..=hi).contains(&n) && (1.0 / SPACING_TOLERANCE..=SPACING_TOLERANCE).contains(&ratio)
    }
}

/// Factor by which a layer's spacing may stray from the target before its branch's count changes.
pub const SPACING_TOLERANCE: f64 = 1.25;

/// Shortest chord between consecutive nodes of `curve` divided into `n`.
fn min_chord(curve: &Curve, n: usize) -> f64 {
    let nodes = divide(curve, n);
    (0..n)
        .map(|k| (nodes[(k + 1) % n].0 - nodes[k].0).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Largest share of a layer's node count by which the next layer of its branch may differ (at least
/// one node): a count-transition step then pairs at most one node in five with a neighbour's.
pub const TRANSITION_RATE: f64 = 0.2;

/// The most nodes a layer of `n` nodes may gain or lose towards a layer with `n` or more nodes.
fn transition_step(n: usize) -> usize {
    ((TRANSITION_RATE * n as f64).floor() as usize).max(1)
}

/// Whether consecutive layers of a branch may carry `a` and `b` nodes.
pub fn transition_allowed(a: usize, b: usize) -> bool {
    a.abs_diff(b) <= transition_step(a.min(b))
}

/// The counts a layer next to one of `n` nodes may carry: `[reach_down(n), reach_up(n)]`.
fn reach_up(n: usize) -> usize {
    n + transition_step(n)
}

fn reach_down(n: usize) -> usize {
    let mut lo = n;
    while lo > MIN_NODES && reach_up(lo - 1) >= n {
        lo -= 1;
    }
    lo
}

/// Node count of every curve (index as in `curves`). At a joint the children's first layers share
/// the parent's top layer (by perimeter, Fig. 9); at a merge, in reverse, the tops merging share
/// the merged layer's count. Within a branch the count stays put while its spacing is acceptable
/// and otherwise changes by at most [`transition_allowed`] per layer, so a narrow trunk can widen
/// into a joint that must carry all its subtree's nodes.
///
/// A top layer on which no ring is printable gets no nodes (count 0), and a child branch of that
/// one layer no share of its parent: see [`ringless`].
pub fn layer_counts(graph: &CurveGraph, curves: &[Curve], spacing: Spacing) -> Result<Vec<usize>> {
    let ringless = ringless(graph, curves, spacing);
    // Each branch's layers that get nodes: all but a ringless top.
    let layers_of: Vec<&[u32]> = graph
        .branches
        .iter()
        .map(|b| match b.curves.split_last() {
            Some((&top, below)) if ringless[top as usize] => below,
            _ => &b.curves[..],
        })
        .collect();
    let order: Vec<usize> = top_down_order(graph)?
        .into_iter()
        .filter(|&b| !layers_of[b].is_empty())
        .collect();
    let ranges: Vec<(usize, usize)> = curves.iter().map(|c| spacing.range(c)).collect();
    let ideal: Vec<usize> = curves
        .iter()
        .zip(&ranges)
        .map(|(c, &r)| spacing.ideal(c.length, r))
        .collect();
    let joint_children: Vec<Vec<u32>> = graph
        .branches
        .iter()
        .map(|b| {
            let children = b.children.iter().copied();
            children
                .filter(|&ch| super::merged_from(graph, ch as usize).is_empty() && !layers_of[ch as usize].is_empty())
                .collect()
        })
        .collect();
    // Per top merging into a merged layer, that merged branch.
    let mut merges_into = vec![None; curves.len()];
    for b in 0..graph.branches.len() {
        for &t in super::merged_from(graph, b) {
            if let Some(slot) = merges_into.get_mut(t as usize) {
                *slot = Some(b);
            }
        }
    }
    let mut pinned: Vec<Option<usize>> = vec![None; curves.len()];
    // Bottom-up, per curve: the counts from which its branch can still reach a top layer count
    // its children's first layers can share.
    let mut feasible = ranges.clone();
    for &b in order.iter().rev() {
        let layers = layers_of[b];
        let top = layers.last().map(|&t| t as usize);
        // The merged branch comes later top-down, so its feasible counts are known here.
        if let Some(m) = top.filter(|&t| pinned[t].is_none()).and_then(|t| merges_into[t]) {
            let first = graph.branches[m].curves[0] as usize;
            let tops = super::merged_from(graph, m);
            for (&t, n) in tops
                .iter()
                .zip(merge_shares(tops, curves, &ranges, &ideal, feasible[first]))
            {
                pinned[t as usize] = Some(n);
            }
        }
        let mut span = if let Some(n) = top.and_then(|t| pinned[t]) {
            (n, n)
        } else if joint_children[b].is_empty() {
            (MIN_NODES, usize::MAX)
        } else {
            joint_children[b].iter().fold((0usize, 0usize), |(lo, hi), &ch| {
                let f = feasible[graph.branches[ch as usize].curves[0] as usize];
                (lo + f.0, hi.saturating_add(f.1))
            })
        };
        for &c in layers.iter().rev() {
            let c = c as usize;
            span = meet(span, ranges[c]);
            feasible[c] = span;
            span = (reach_down(span.0), reach_up(span.1));
        }
    }
    let mut counts = vec![0usize; curves.len()];
    let mut first_count: Vec<Option<usize>> = vec![None; graph.branches.len()];
    for &b in &order {
        let layers = layers_of[b];
        let merging = super::merged_from(graph, b);
        if !merging.is_empty() {
            // Every top merging is counted already (the order puts them first).
            first_count[b] = Some(merging.iter().map(|&t| counts[t as usize]).sum());
        }
        // A joint's top aims at what its children's first layers want; the layers below aim at
        // counts from which that stays reachable.
        // Counts reachable layer by layer from the first layer's (known for a child, free for a root).
        let mut goal: Vec<(usize, usize)> = Vec::with_capacity(layers.len());
        for (j, &c) in layers.iter().enumerate() {
            let here = feasible[c as usize];
            goal.push(match (j, first_count[b]) {
                (0, Some(n)) => (n, n),
                (0, None) => here,
                _ => {
                    let (lo, hi) = goal[j - 1];
                    meet((reach_down(lo), reach_up(hi)), here)
                }
            });
        }
        let children = &joint_children[b];
        let wanted = |top: u32| {
            let shared = children
                .iter()
                .map(|&ch| ideal[graph.branches[ch as usize].curves[0] as usize]);
            pinned[top as usize].unwrap_or_else(|| shared.sum())
        };
        if let Some(&top) = layers
            .last()
            .filter(|&&t| !children.is_empty() || pinned[t as usize].is_some())
        {
            let wanted = wanted(top);
            let (lo, hi) = meet(goal[goal.len() - 1], feasible[top as usize]);
            let t = wanted.clamp(lo, hi);
            let mut span = (t, t);
            for j in (0..goal.len()).rev() {
                span = meet(span, goal[j]);
                goal[j] = span;
                span = (reach_down(span.0), reach_up(span.1));
            }
        }
        let mut previous: Option<usize> = None;
        for (j, &c) in layers.iter().enumerate() {
            let c = c as usize;
            let (lo, hi) = match previous {
                None => goal[j],
                Some(p) => meet((reach_down(p), reach_up(p)), goal[j]),
            };
            let n = match (previous, first_count[b]) {
                (None, Some(n)) => n,
                (Some(p), _) if (lo..=hi).contains(&p) && spacing.acceptable(curves[c].length, p, ranges[c]) => p,
                _ => ideal[c].clamp(lo, hi),
            };
            counts[c] = n;
            previous = Some(n);
        }
        let (Some(total), false) = (previous, children.is_empty()) else {
            continue;
        };
        let firsts: Vec<usize> = children
            .iter()
            .map(|&ch| graph.branches[ch as usize].curves[0] as usize)
            .collect();
        let weights: Vec<f64> = firsts.iter().map(|&f| curves[f].length).collect();
        let lows: Vec<usize> = firsts.iter().map(|&f| feasible[f].0).collect();
        let highs: Vec<usize> = firsts.iter().map(|&f| feasible[f].1).collect();
        let mins = vec![MIN_NODES; firsts.len()];
        let lows_fit = lows.iter().sum::<usize>() <= total;
        let shares = apportion(total, &weights, if lows_fit { &lows } else { &mins }, &highs);
        for (&ch, n) in children.iter().zip(shares) {
            first_count[ch as usize] = Some(n);
        }
    }
    Ok(counts)
}

/// Per curve, whether it is left without nodes: a layer with nothing above it (the top of its
/// branch) and one layer below it (not a merge, which must carry its tops), on which no ring is
/// printable (its fewest nodes already have a chord under the shortest strut). Such a layer is
/// the top of a dome, where the field peaks: in
/// a crotch between branches, random tree 239 at 20 mm layers has a 21.7 mm loop between four
/// children, whose 4 nodes stood 3-9 mm apart. Nothing stands on it, so leaving it out takes no
/// node's support away; a child branch of that one layer takes no share of its parent ring.
pub fn ringless(graph: &CurveGraph, curves: &[Curve], spacing: Spacing) -> Vec<bool> {
    (0..curves.len())
        .map(|c| {
            let (upper, lower) = (&graph.upper[c], &graph.lower[c]);
            upper.is_empty() && lower.len() == 1 && !spacing.holds_ring(&curves[c])
        })
        .collect()
}

/// Fig. 9 in reverse: the counts the `tops` merging into a layer of `merged` feasible counts aim
/// at. Their ideal counts together, within `merged` where their ranges allow, shared among them
/// by perimeter.
fn merge_shares(
    tops: &[u32],
    curves: &[Curve],
    ranges: &[(usize, usize)],
    ideal: &[usize],
    merged: (usize, usize),
) -> Vec<usize> {
    let tops: Vec<usize> = tops.iter().map(|&t| t as usize).collect();
    let lows: Vec<usize> = tops.iter().map(|&t| ranges[t].0).collect();
    let highs: Vec<usize> = tops.iter().map(|&t| ranges[t].1).collect();
    let (lo, hi) = meet((lows.iter().sum(), highs.iter().sum()), merged);
    let total = tops.iter().map(|&t| ideal[t]).sum::<usize>().clamp(lo, hi);
    let weights: Vec<f64> = tops.iter().map(|&t| curves[t].length).collect();
    apportion(total, &weights, &lows, &highs)
}

/// The overlap of two count intervals, or, when they are disjoint, the point of `a` nearest `b`.
fn meet(a: (usize, usize), b: (usize, usize)) -> (usize, usize) {
    let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
    if lo <= hi {
        (lo, hi)
    } else if a.1 < b.0 {
        (a.1, a.1)
    } else {
        (a.0, a.0)
    }
}

/// Branch indices, each after its parent and, at a merge, after every branch merging into it;
/// fails on a parent/child cycle or an index out of range.
pub fn top_down_order(graph: &CurveGraph) -> Result<Vec<usize>> {
    let nb = graph.branches.len();
    let mut listed = vec![false; nb];
    for (b, branch) in graph.branches.iter().enumerate() {
        for &c in &branch.children {
            let c = c as usize;
            if c >= nb || graph.branches[c].parent != Some(b as u32) {
                return Err(Error::Topology(format!(
                    "branch {b} lists child {c}, which does not name it as parent"
                )));
            }
            if std::mem::replace(&mut listed[c], true) {
                return Err(Error::Topology(format!(
                    "branch {c} is reached twice through its parents"
                )));
            }
        }
    }
    let mut branch_of = vec![usize::MAX; graph.n_curves];
    for (b, branch) in graph.branches.iter().enumerate() {
        for &c in &branch.curves {
            if let Some(slot) = branch_of.get_mut(c as usize) {
                *slot = b;
            }
        }
    }
    // Kahn's algorithm, lowest index first among the ready branches (parents-first, and the
    // depth-first numbering of graph_gen on a tree).
    let mut pending = vec![0usize; nb];
    let mut above: Vec<Vec<usize>> = vec![vec![]; nb];
    for (b, waiting) in pending.iter_mut().enumerate() {
        let merging = super::merged_from(graph, b).iter();
        let tops = merging.map(|&t| branch_of.get(t as usize).copied().unwrap_or(usize::MAX));
        for d in graph.branches[b].parent.map(|p| p as usize).into_iter().chain(tops) {
            match above.get_mut(d) {
                Some(list) => list.push(b),
                None => {
                    return Err(Error::Topology(format!(
                        "branch {b} sits on a branch or curve that does not exist"
                    )))
                }
            }
            *waiting += 1;
        }
    }
    let mut ready: BinaryHeap<Reverse<usize>> = (0..nb).filter(|&b| pending[b] == 0).map(Reverse).collect();
    let mut order = Vec::with_capacity(nb);
    while let Some(Reverse(b)) = ready.pop() {
        order.push(b);
        for &a in &above[b] {
            pending[a] -= 1;
            if pending[a] == 0 {
                ready.push(Reverse(a));
            }
        }
    }
    if let Some(b) = (0..nb).find(|&b| pending[b] > 0) {
        return Err(Error::Topology(format!(
            "branch {b} does not descend from a root branch (a cycle?)"
        )));
    }
    Ok(order)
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
    fn counts_add_up_at_joints_and_change_gradually_within_a_branch() {
        let (layers, graph, _) = synthetic::y_tree(6, 5, 40.0, 20.0);
        let free = Spacing {
            target: 15.0,
            min: 1.0,
            max_ext: 1e3,
            offset: 30.0,
        };
        let counts = layer_counts(&graph, &layers.curves, free).unwrap();
        let top = |b: usize| *graph.branches[b].curves.last().unwrap() as usize;
        let first = |b: usize| graph.branches[b].curves[0] as usize;
        assert_eq!(counts[first(1)] + counts[first(2)], counts[top(0)]);
        let root_len = layers.curves[0].length;
        assert!(
            ((root_len / counts[0] as f64) - 15.0).abs() < 5.0,
            "root spacing near the target"
        );
        // A tight upper bound on the external spacing forces more nodes than the target asks for.
        let tight = Spacing { max_ext: 12.0, ..free };
        let more = layer_counts(&graph, &layers.curves, tight).unwrap();
        assert!(more[0] > counts[0]);
        for (c, curve) in layers.curves.iter().enumerate() {
            let ext = (curve.length + std::f64::consts::TAU * 30.0) / more[c] as f64;
            assert!(ext <= 12.0 + 1e-9, "curve {c}: external spacing {ext}");
        }
        for branch in &graph.branches {
            for w in branch.curves.windows(2) {
                assert!(transition_allowed(more[w[0] as usize], more[w[1] as usize]));
            }
        }
    }

    /// Shrinks a curve about its centre by `factor`.
    fn shrink(curve: &mut Curve, factor: f64) {
        for p in &mut curve.points {
            *p = curve.centre + (*p - curve.centre) * factor;
        }
        curve.length *= factor;
    }

    #[test]
    fn a_top_layer_too_short_for_any_ring_gets_no_nodes_and_no_share() {
        let spacing = Spacing {
            target: 15.0,
            min: 10.0,
            max_ext: 64.0,
            offset: 30.0,
        };
        let first = |g: &CurveGraph, b: usize| g.branches[b].curves[0] as usize;
        let last = |g: &CurveGraph, b: usize| *g.branches[b].curves.last().unwrap() as usize;
        // The left child's top, 12.6 mm around: 4 nodes (its external spacing's fewest) would
        // stand 3 mm apart. The layers below it keep their counts and the joint still adds up.
        let (mut layers, graph, _) = synthetic::y_tree(6, 5, 40.0, 20.0);
        let before = layer_counts(&graph, &layers.curves, spacing).unwrap();
        let top = last(&graph, 1);
        shrink(&mut layers.curves[top], 0.1);
        assert!(ringless(&graph, &layers.curves, spacing)[top]);
        let counts = layer_counts(&graph, &layers.curves, spacing).unwrap();
        assert_eq!(counts[top], 0);
        for c in (0..counts.len()).filter(|&c| c != top) {
            assert_eq!(counts[c], before[c], "curve {c}");
        }
        // A child of that one layer takes no share: the other child carries the whole parent.
        let (mut layers, graph, _) = synthetic::y_tree(6, 1, 40.0, 20.0);
        let dome = first(&graph, 1);
        shrink(&mut layers.curves[dome], 0.1);
        let counts = layer_counts(&graph, &layers.curves, spacing).unwrap();
        assert_eq!(counts[dome], 0);
        assert_eq!(counts[first(&graph, 2)], counts[last(&graph, 0)]);
        // The plate layer is never left out (nothing would stand), however short.
        let (mut layers, graph, _) = synthetic::y_tree(6, 5, 40.0, 20.0);
        shrink(&mut layers.curves[0], 0.1);
        assert!(!ringless(&graph, &layers.curves, spacing)[0]);
    }

    #[test]
    fn a_merged_layer_carries_its_tops_and_is_counted_after_them() {
        let (layers, graph, _) = synthetic::diamond(4, 40.0, 20.0);
        let order = top_down_order(&graph).unwrap();
        assert_eq!(order, vec![0, 1, 2, 3], "the merged branch after both tops");
        let spacing = Spacing {
            target: 15.0,
            min: 10.0,
            max_ext: 64.0,
            offset: 30.0,
        };
        let counts = layer_counts(&graph, &layers.curves, spacing).unwrap();
        let top = |b: usize| *graph.branches[b].curves.last().unwrap() as usize;
        let merged = graph.branches[3].curves[0] as usize;
        assert_eq!(counts[merged], counts[top(1)] + counts[top(2)]);
        assert_eq!(counts[top(1)], counts[top(2)], "equal tops share equally");
        // A merge naming a branch that is not there is refused, not followed.
        let mut broken = graph.clone();
        broken.lower[merged].push(999);
        assert!(matches!(top_down_order(&broken), Err(Error::Topology(_))));
    }

    #[test]
    fn a_narrow_trunk_widens_gradually_into_a_joint_carrying_its_children() {
        // Trunk layers from 100 to 200 mm round; children of 100 mm need 8..10 nodes each (external
        // spacing <= 38 mm, internal >= 10 mm), so the trunk must go from at most 10 to at least 16:
        // no single count per branch could do.
        let (mut layers, graph, _) = synthetic::y_tree(6, 5, 32.0, 20.0);
        let spacing = Spacing {
            target: 12.0,
            min: 10.0,
            max_ext: 38.0,
            offset: 30.0,
        };
        for (j, &c) in graph.branches[0].curves.iter().enumerate() {
            let curve = &mut layers.curves[c as usize];
            let scale = 0.5 + 0.1 * j as f64;
            let centre = curve.centre;
            for p in &mut curve.points {
                *p = centre + (*p - centre) * scale;
            }
            curve.length *= scale;
        }
        let counts = layer_counts(&graph, &layers.curves, spacing).unwrap();
        let trunk: Vec<usize> = graph.branches[0].curves.iter().map(|&c| counts[c as usize]).collect();
        assert!(trunk.windows(2).all(|w| transition_allowed(w[0], w[1])), "{trunk:?}");
        assert!(trunk[0] <= 10 && trunk[5] >= 16, "the trunk widens: {trunk:?}");
        let firsts = counts[graph.branches[1].curves[0] as usize] + counts[graph.branches[2].curves[0] as usize];
        assert_eq!(firsts, trunk[5]);
        for (c, curve) in layers.curves.iter().enumerate() {
            let n = counts[c] as f64;
            let ext = (curve.length + std::f64::consts::TAU * 30.0) / n;
            assert!(
                curve.length / n >= 10.0 - 1e-9 && ext <= 38.0 + 1e-9,
                "curve {c}: {n} nodes"
            );
        }
    }
}
