//! Branch articulation (paper Fig. 9): at a joint, the parent's top-layer nodes are shared out among
//! the children's first layers. Each child node gets a parent node, one-to-one over all children, so
//! the mapped parent nodes form the child's true base layer.
//!
//! The paper takes each child node's closest parent node; taken literally that maps several child
//! nodes near the crotch to one parent node and leaves others unused (gaps, doubled struts). Here
//! each child receives a contiguous arc of the parent ring (arcs in the angular order of the
//! children's centres around the parent), and the child ring is matched to its arc order-preservingly
//! with the cyclic shift of least total squared distance (searched among the shifts that put some
//! arc node on its nearest child node, so in linear time): the closest correspondence that stays
//! a bijection. Where the arcs start is the rotation of least total distance over all children,
//! searched a few nodes either side of the one centring each arc on its child's angle.
//!
//! One exception, at deep crotches of three or more children ([`stand_bridges_on_nearest`]): a
//! child node out of reach of its arc stands on its nearest parent node instead, which then
//! carries a node of each of two children. The paper's closest-node rule, where nothing else reaches.

use nalgebra::{Point3, Vector3};

/// The base layer of one child: for each child node k, the parent node column `columns[k]`.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct ChildBase {
    pub columns: Vec<u32>,
    /// Largest distance between a child node and its parent node, internal or external (mm).
    pub max_distance: f64,
}

/// Newell normal of a closed polygon: follows its turning sense by the right-hand rule.
pub fn newell_normal(ring: &[Point3<f64>]) -> Vector3<f64> {
    let n = ring.len();
    (0..n).fold(Vector3::zeros(), |acc, i| {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        acc + Vector3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        )
    })
}

fn centroid(ring: &[Point3<f64>]) -> Point3<f64> {
    let sum = ring.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords);
    Point3::from(sum / ring.len().max(1) as f64)
}

/// A layer's node positions by column: on the curve and offset outward.
#[derive(Debug, Clone)]
pub struct RingPositions {
    pub int: Vec<Point3<f64>>,
    pub ext: Vec<Point3<f64>>,
}

/// Articulates `children` (rings whose sizes sum to the parent's) onto the `parent` ring. The
/// distance of a correspondence counts both the internal and the external pair, as both are struts,
/// and an internal pair farther apart than `reach` (the longest printable strut) much more: the
/// crotch repair can turn an external node back into range but only slide an internal one a little
/// along its curve, so a correspondence a few millimetres closer in total but with one internal
/// pair out of reach is the worse one.
pub fn articulate(parent_ring: &RingPositions, children_rings: &[RingPositions], reach: f64) -> Vec<ChildBase> {
    let parent = &parent_ring.int;
    let children: Vec<&Vec<Point3<f64>>> = children_rings.iter().map(|c| &c.int).collect();
    let np = parent.len();
    if np == 0 {
        return vec![ChildBase::default(); children.len()];
    }
    let centre = centroid(parent);
    let normal = newell_normal(parent).try_normalize(1e-12).unwrap_or_else(Vector3::z);
    let u = (parent[0] - centre)
        .cross(&normal)
        .cross(&normal)
        .try_normalize(1e-12)
        .unwrap_or_else(|| {
            let any = if normal.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            normal.cross(&any).normalize()
        });
    let v = normal.cross(&u);
    let angle = |p: Point3<f64>| {
        let d = p - centre;
        d.dot(&v).atan2(d.dot(&u))
    };
    // Children in counter-clockwise order (the parent ring's own sense, by the Newell normal).
    let mut ring_order: Vec<usize> = (0..children.len()).collect();
    let child_angle: Vec<f64> = children.iter().map(|c| angle(centroid(c))).collect();
    ring_order.sort_by(|&a, &b| child_angle[a].total_cmp(&child_angle[b]));
    let node_angle: Vec<f64> = parent.iter().map(|&p| angle(p)).collect();
    let wrap = |a: f64| (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    // Rotation of the arcs: first the one putting each arc's middle closest (in angle) to its
    // child, then, near it, the one of least total match distance. The angle alone misplaces the
    // arc ends at a deep crotch, where a child's first ring bridges over the inside of the parent
    // ring: a node or two too far one way maps the bridge's end across the crotch.
    let arc_cost = |offset: usize| -> f64 {
        let mut start = offset;
        ring_order
            .iter()
            .map(|&c| {
                let len = children[c].len();
                let mid = (start + len / 2) % np;
                start += len;
                len as f64 * wrap(node_angle[mid] - child_angle[c]).abs()
            })
            .sum()
    };
    let by_angle = (0..np)
        .min_by(|&a, &b| arc_cost(a).total_cmp(&arc_cost(b)))
        .unwrap_or(0);
    let same_sense: Vec<bool> = children.iter().map(|c| newell_normal(c).dot(&normal) >= 0.0).collect();
    let bases_at = |offset: usize| -> (f64, Vec<ChildBase>) {
        let mut bases = vec![ChildBase::default(); children.len()];
        let mut total = 0.0;
        let mut start = offset;
        for &c in &ring_order {
            let arc: Vec<usize> = (0..children[c].len()).map(|j| (start + j) % np).collect();
            start += arc.len();
            let (base, cost) = match_to_arc(&children_rings[c], parent_ring, &arc, same_sense[c], reach);
            bases[c] = base;
            total += cost;
        }
        (total, bases)
    };
    let window = ROTATION_WINDOW.min(np / 2);
    (0..=2 * window)
        .map(|d| bases_at((by_angle + np + d - window) % np))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, bases)| bases)
        .unwrap_or_default()
}

/// Stands each child node whose base is beyond `reach` (internal pair) on its nearest parent node
/// instead, when that one is within reach; returns how many moved. At a deep crotch of three or
/// more children, one child's first ring can bridge over the parent's inside past another crotch:
/// its bridge nodes are 80-106 mm from every node of their own arc while 16-40 mm from nodes of a
/// neighbouring arc (measured on the random trees 90, 239, 252, 323 and 419), and no contiguous
/// arc brings them within reach. Such a parent node then carries two child nodes, one of each
/// child, and the node the bridge left carries none.
pub fn stand_bridges_on_nearest(
    parent: &RingPositions,
    children: &[RingPositions],
    bases: &mut [ChildBase],
    reach: f64,
) -> usize {
    let mut moved = 0;
    for (child, base) in children.iter().zip(bases.iter_mut()) {
        let mut own = vec![false; parent.int.len()];
        for &m in &base.columns {
            own[m as usize] = true;
        }
        for (k, column) in base.columns.iter_mut().enumerate() {
            let p = child.int[k];
            let d = |m: usize| (parent.int[m] - p).norm();
            if d(*column as usize) <= reach {
                continue;
            }
            // Not a node of this child's own base: two struts of its step would join the same pair.
            let nearest = (0..parent.int.len())
                .filter(|&m| !own[m])
                .min_by(|&a, &b| d(a).total_cmp(&d(b)));
            if let Some(m) = nearest.filter(|&m| d(m) <= reach) {
                own[m] = true;
                *column = m as u32;
                moved += 1;
            }
        }
        base.max_distance = base
            .columns
            .iter()
            .enumerate()
            .map(|(k, &m)| {
                let m = m as usize;
                (child.int[k] - parent.int[m])
                    .norm()
                    .max((child.ext[k] - parent.ext[m]).norm())
            })
            .fold(0.0, f64::max);
    }
    moved
}

/// Arc rotations tried either side of the angular estimate (parent nodes).
const ROTATION_WINDOW: usize = 6;
/// Arc nodes whose nearest child node proposes a shift, and the shifts tried either side of each.
const SHIFT_SAMPLES: usize = 4;
const SHIFT_SLACK: usize = 2;
/// Weight of the squared distance by which an internal pair exceeds the reach.
const BEYOND_REACH_WEIGHT: f64 = 10.0;

/// Order-preserving cyclic match of `child` onto `arc`: the child node at `(s +- j) mod n` gets
/// `arc[j]`, with the sign following the child's turning sense and `s` of least squared distance
/// (internal pairs beyond `reach` weighted up); with that cost.
fn match_to_arc(
    child: &RingPositions,
    parent: &RingPositions,
    arc: &[usize],
    same_sense: bool,
    reach: f64,
) -> (ChildBase, f64) {
    let n = child.int.len();
    let index = |s: usize, j: usize| if same_sense { (s + j) % n } else { (s + n - j % n) % n };
    let pair = |k: usize, a: usize| {
        let int = (child.int[k] - parent.int[a]).norm();
        let beyond = (int - reach).max(0.0);
        int * int + (child.ext[k] - parent.ext[a]).norm_squared() + BEYOND_REACH_WEIGHT * beyond * beyond
    };
    let cost = |s: usize| -> f64 { (0..n).map(|j| pair(index(s, j), arc[j])).sum() };
    // Candidate shifts: those putting the child node nearest to one of a few arc nodes onto it,
    // and their neighbours. The least-cost shift aligns every node with a near one, so it is among
    // them, and the search stays linear in the ring size (trying all n shifts is quadratic).
    let nearest_child = |a: usize| (0..n).min_by(|&x, &y| pair(x, a).total_cmp(&pair(y, a))).unwrap_or(0);
    let mut candidates: Vec<usize> = (0..SHIFT_SAMPLES)
        .map(|q| q * arc.len() / SHIFT_SAMPLES)
        .flat_map(|j| {
            let k = nearest_child(arc[j]);
            let s = (if same_sense { k + n - j % n } else { k + j }) % n;
            (0..=2 * SHIFT_SLACK).map(move |d| (s + n + d - SHIFT_SLACK) % n)
        })
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    let (shift, least) = candidates
        .into_iter()
        .map(|s| (s, cost(s)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .unwrap_or((0, 0.0));
    let mut columns = vec![0u32; n];
    let mut max_distance: f64 = 0.0;
    for (j, &a) in arc.iter().enumerate() {
        let k = index(shift, j);
        columns[k] = a as u32;
        let ext = (child.ext[k] - parent.ext[a]).norm();
        max_distance = max_distance.max((child.int[k] - parent.int[a]).norm()).max(ext);
    }
    (ChildBase { columns, max_distance }, least)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn circle(cx: f64, r: f64, z: f64, n: usize) -> Vec<Point3<f64>> {
        (0..n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                Point3::new(cx + r * a.cos(), r * a.sin(), z)
            })
            .collect()
    }

    fn ring(cx: f64, r: f64, z: f64, n: usize) -> RingPositions {
        RingPositions {
            int: circle(cx, r, z, n),
            ext: circle(cx, r + 30.0, z, n),
        }
    }

    #[test]
    fn two_children_share_the_parent_ring_one_to_one() {
        let parent = ring(0.0, 40.0, 0.0, 40);
        let children = vec![ring(-20.0, 20.0, 10.0, 20), ring(20.0, 20.0, 10.0, 20)];
        let bases = articulate(&parent, &children, 80.0);
        let mut used: Vec<u32> = bases.iter().flat_map(|b| b.columns.clone()).collect();
        used.sort();
        assert_eq!(
            used,
            (0..40).collect::<Vec<u32>>(),
            "every parent node used exactly once"
        );
        // The left child gets the left half of the parent ring (x <= 0 up to the waist).
        assert!(bases[0].columns.iter().all(|&c| parent.int[c as usize].x <= 1e-9));
        assert!(bases[1].columns.iter().all(|&c| parent.int[c as usize].x >= -1e-9));
        // The outermost child node maps onto the outermost parent node.
        assert_eq!(bases[0].columns[10], 20);
        assert!(bases[0].max_distance < 80.0, "max distance {}", bases[0].max_distance);
    }

    #[test]
    fn a_bridge_out_of_reach_stands_on_its_nearest_parent_node_but_not_on_its_own_childs() {
        let parent = ring(0.0, 40.0, 0.0, 40);
        // Child node k 10 mm above parent node k, but node 5 above parent node 30 and node 7 above
        // parent node 0, which already carries child node 0.
        let lifted = |m: usize| Point3::new(parent.int[m].x, parent.int[m].y, 10.0);
        let mut child = RingPositions {
            int: (0..20).map(lifted).collect(),
            ext: (0..20).map(|k| parent.ext[k] + Vector3::z() * 10.0).collect(),
        };
        child.int[5] = lifted(30);
        child.int[7] = lifted(0);
        let mut bases = vec![ChildBase {
            columns: (0..20).collect(),
            max_distance: 0.0,
        }];
        let moved = stand_bridges_on_nearest(&parent, &[child.clone()], &mut bases, 30.0);
        let mut expected: Vec<u32> = (0..20).collect();
        (expected[5], expected[7]) = (30, 39);
        assert_eq!((moved, &bases[0].columns), (2, &expected));
        for (k, &m) in bases[0].columns.iter().enumerate() {
            assert!((child.int[k] - parent.int[m as usize]).norm() <= 30.0, "node {k}");
        }
    }

    #[test]
    fn a_reversed_child_is_matched_in_reverse() {
        let parent = ring(0.0, 40.0, 0.0, 20);
        let mut child = ring(0.0, 40.0, 10.0, 20);
        child.int.reverse();
        child.ext.reverse();
        let bases = articulate(&parent, &[child.clone()], 80.0);
        for (k, &c) in bases[0].columns.iter().enumerate() {
            let d = child.int[k] - parent.int[c as usize];
            assert!(
                (d.x.abs() + d.y.abs()) < 1e-9,
                "child node {k} sits above its parent node"
            );
        }
    }

    /// `n` nodes evenly spaced (by length) around the closed outline of the circle arc of radius
    /// `r` from angle `a0` to `a1` (counter-clockwise) and the chord back, lifted to `z`, with
    /// external nodes 30 mm out from the circle's centre.
    fn d_ring(r: f64, a0: f64, a1: f64, z: f64, n: usize) -> RingPositions {
        let on = |a: f64| Point3::new(r * a.cos(), r * a.sin(), z);
        let steps = 2000;
        let mut outline: Vec<Point3<f64>> = (0..steps)
            .map(|i| on(a0 + (a1 - a0) * i as f64 / steps as f64))
            .collect();
        let (p1, p0) = (on(a1), on(a0));
        outline.extend((0..steps).map(|i| p1 + (p0 - p1) * (i as f64 / steps as f64)));
        let seg = |i: usize| (outline[(i + 1) % outline.len()] - outline[i]).norm();
        let total: f64 = (0..outline.len()).map(seg).sum();
        let (mut walked, mut int) = (0.0, vec![]);
        for (i, &p) in outline.iter().enumerate() {
            if walked >= total * int.len() as f64 / n as f64 {
                int.push(p);
            }
            walked += seg(i);
        }
        let ext = int
            .iter()
            .map(|p| {
                let out = Vector3::new(p.x, p.y, 0.0)
                    .try_normalize(1e-9)
                    .unwrap_or_else(Vector3::x);
                p + out * 30.0
            })
            .collect();
        RingPositions { int, ext }
    }

    #[test]
    fn arc_ends_follow_a_crotch_bridging_off_centre_over_the_parent() {
        // Two children split a 60 mm parent ring along a chord that misses its centre, as at a
        // deep crotch: each child's first ring closes with a bridge over the parent's inside. Where
        // the arcs end is then a matter of distances, not of the children's centre angles.
        let (a0, a1) = (-1.85f64, 1.45f64);
        let children = [d_ring(60.0, a0, a1, 15.0, 24), d_ring(60.0, a1, a0 + TAU, 15.0, 24)];
        let parent = ring(0.0, 60.0, 0.0, 48);
        let bases = articulate(&parent, &children, 80.0);
        let mut total = 0.0;
        for (base, child) in bases.iter().zip(&children) {
            for (k, &m) in base.columns.iter().enumerate() {
                let m = m as usize;
                total += (child.int[k] - parent.int[m]).norm_squared() + (child.ext[k] - parent.ext[m]).norm_squared();
            }
        }
        // Every rotation of the arcs, each child matched with its best shift: none is closer.
        let n_first = children[0].int.len();
        let best = (0..48)
            .map(|start| {
                let arc = |from: usize, len: usize| -> Vec<usize> { (from..from + len).map(|j| j % 48).collect() };
                let first = match_to_arc(&children[0], &parent, &arc(start, n_first), true, 80.0).1;
                first + match_to_arc(&children[1], &parent, &arc(start + n_first, 48 - n_first), true, 80.0).1
            })
            .fold(f64::INFINITY, f64::min);
        assert!(total <= best + 1e-6, "{total} vs best {best}");
    }
}
