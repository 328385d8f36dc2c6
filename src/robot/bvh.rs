//! A bounding-volume hierarchy over the struts, queried for the smallest clearance to a shape
//! among the struts printed so far: every node keeps the lowest printing index below it, so the
//! one tree built over the whole lattice serves every moment of the print (struts appear in index
//! order) without rebuilding.

use super::distance::{box_gap2, segment_box};
use nalgebra::{Point3, Vector3};

/// Struts per leaf. One simulation of the two-branch prototype at 700 mm (364k samples): 1.13 s
/// with 2, 1.11 s with 4, 1.09 s with 8, 12 and 16 alike; the smallest of the flat ones.
const LEAF: usize = 8;

#[derive(Debug, Clone)]
struct Node {
    bounds: [Point3<f64>; 2],
    /// The box's centre and half diagonal: the ball around it bounds a long, slanted query
    /// capsule far better than its box does.
    centre: Point3<f64>,
    reach: f64,
    /// Lowest strut index in the subtree.
    first: u32,
    /// Leaf: `items[start..start + count]`; inner: children `start` and `start + 1` (count 0).
    start: u32,
    count: u32,
}

/// The struts' segments (grown by their radius) in a hierarchy of boxes.
#[derive(Debug, Clone)]
pub struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
}

impl Bvh {
    /// Builds the tree over `segments` (index = printing order), each grown by `radius`.
    pub fn build(segments: &[[Point3<f64>; 2]], radius: f64) -> Bvh {
        let boxes: Vec<[Point3<f64>; 2]> = segments.iter().map(|s| segment_box(&s[0], &s[1], radius)).collect();
        let mut items: Vec<u32> = (0..segments.len() as u32).collect();
        let mut nodes = Vec::with_capacity(2 * segments.len() / LEAF + 1);
        if !items.is_empty() {
            nodes.push(Node {
                bounds: boxes[0],
                centre: boxes[0][0],
                reach: 0.0,
                first: 0,
                start: 0,
                count: 0,
            });
            split(&mut nodes, 0, &mut items, 0, &boxes);
        }
        Bvh { nodes, items }
    }

    /// The smallest `exact(strut, best)` over struts with index below `limit` whose lower bound
    /// (see [`Query::rules_out`]) is below the current best; starts from `best` and returns it with
    /// the strut that gave it. `exact` may return any value >= `best` for a strut it can rule out.
    pub fn nearest(
        &self,
        query: &Query,
        limit: u32,
        mut best: f64,
        mut exact: impl FnMut(u32, f64) -> f64,
    ) -> (f64, Option<u32>) {
        let mut hit = None;
        if self.nodes.is_empty() {
            return (best, hit);
        }
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.first >= limit || query.rules_out(node, best) {
                continue;
            }
            if node.count > 0 {
                let range = node.start as usize..(node.start + node.count) as usize;
                for &i in &self.items[range] {
                    if i < limit {
                        let d = exact(i, best);
                        if d < best {
                            best = d;
                            hit = Some(i);
                        }
                    }
                }
            } else {
                // Nearer child (by box gap) last, so it is searched first.
                let (a, b) = (node.start, node.start + 1);
                let ga = box_gap2(&self.nodes[a as usize].bounds, &query.bounds);
                let gb = box_gap2(&self.nodes[b as usize].bounds, &query.bounds);
                let (far, near) = if ga < gb { (b, a) } else { (a, b) };
                stack[top] = far;
                stack[top + 1] = near;
                top += 2;
            }
        }
        (best, hit)
    }

    /// Calls `each` for every strut with index below `limit` whose lower bound (see
    /// [`Query::rules_out`]) is below `gap`.
    pub fn within(&self, query: &Query, limit: u32, gap: f64, mut each: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.first >= limit || query.rules_out(node, gap) {
                continue;
            }
            if node.count > 0 {
                let range = node.start as usize..(node.start + node.count) as usize;
                self.items[range].iter().filter(|&&i| i < limit).for_each(|&i| each(i));
            } else {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
    }
}

/// A shape the tree is searched against, as a capsule containing it (segment `a b`, radius `r`)
/// and that capsule's box.
#[derive(Debug, Clone, Copy)]
pub struct Query {
    a: Point3<f64>,
    /// `b - a` and 1 / its squared length: a search measures many points against the axis.
    d: Vector3<f64>,
    inv_len2: f64,
    r: f64,
    bounds: [Point3<f64>; 2],
}

impl Query {
    pub fn capsule(a: &Point3<f64>, b: &Point3<f64>, r: f64) -> Query {
        let d = b - a;
        Query {
            a: *a,
            d,
            inv_len2: 1.0 / d.norm_squared().max(1e-300),
            r,
            bounds: segment_box(a, b, r),
        }
    }

    /// Squared distance from `p` to the capsule's axis.
    fn axis_distance2(&self, p: &Point3<f64>) -> f64 {
        let t = ((p - self.a).dot(&self.d) * self.inv_len2).clamp(0.0, 1.0);
        (self.a + self.d * t - p).norm_squared()
    }

    /// Whether every strut below `node` is at least `best` from the capsule (signed clearance).
    /// Boxes apart by g bound it by g, overlapping boxes bound nothing (the shapes may overlap);
    /// the node's ball bounds it by the axis' distance to its centre less both radii, negative
    /// too, which is what prunes while the shape is inside the part. (A box grown by the strut
    /// radius has a half diagonal at least the strut box's plus that radius, so the ball holds
    /// the strut capsules.) The small allowance keeps rounding from ruling out a strut exactly
    /// at the bound. Squared distances are compared: a search asks this of every node it
    /// meets, and the square roots were a tenth of a robot simulation.
    fn rules_out(&self, node: &Node, best: f64) -> bool {
        let gap2 = box_gap2(&node.bounds, &self.bounds);
        if gap2 > 0.0 && (best <= 0.0 || gap2 >= best * best) {
            return true;
        }
        let ball = best + node.reach + self.r + 1e-9;
        ball <= 0.0 || self.axis_distance2(&node.centre) >= ball * ball
    }
}

/// Makes `nodes[at]` cover `items[..]` (which start at `offset` in the tree's item list) and
/// splits it at the median of its longest axis until leaves are small. Depth stays below the
/// stack of [`Bvh::nearest`]: median splits give log2(n / LEAF) levels.
fn split(nodes: &mut Vec<Node>, at: usize, items: &mut [u32], offset: usize, boxes: &[[Point3<f64>; 2]]) {
    let mut lo = boxes[items[0] as usize][0];
    let mut hi = boxes[items[0] as usize][1];
    for &i in items.iter() {
        lo = Point3::from(lo.coords.inf(&boxes[i as usize][0].coords));
        hi = Point3::from(hi.coords.sup(&boxes[i as usize][1].coords));
    }
    let first = *items.iter().min().unwrap_or(&0);
    nodes[at] = Node {
        bounds: [lo, hi],
        centre: nalgebra::center(&lo, &hi),
        reach: (hi - lo).norm() / 2.0,
        first,
        start: offset as u32,
        count: items.len() as u32,
    };
    if items.len() <= LEAF {
        return;
    }
    let ext = hi - lo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let centre = |i: &u32| boxes[*i as usize][0][axis] + boxes[*i as usize][1][axis];
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| centre(a).total_cmp(&centre(b)));
    let child = nodes.len();
    let placeholder = nodes[at].clone();
    nodes.push(placeholder.clone());
    nodes.push(placeholder);
    nodes[at].start = child as u32;
    nodes[at].count = 0;
    let (left, right) = items.split_at_mut(mid);
    split(nodes, child, left, offset, boxes);
    split(nodes, child + 1, right, offset + mid, boxes);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prototype::SplitMix64;
    use crate::robot::distance::segment_segment;

    #[test]
    fn nearest_matches_brute_force_for_every_prefix() {
        let mut rng = SplitMix64::new(5);
        let segs: Vec<[Point3<f64>; 2]> = (0..500)
            .map(|_| {
                let a = Point3::new(rng.range(0.0, 200.0), rng.range(0.0, 200.0), rng.range(0.0, 200.0));
                let d = nalgebra::Vector3::new(rng.range(-15.0, 15.0), rng.range(-15.0, 15.0), rng.range(-15.0, 15.0));
                [a, a + d]
            })
            .collect();
        let r = 6.0;
        let bvh = Bvh::build(&segs, r);
        for q in 0..50 {
            let a = Point3::new(rng.range(0.0, 200.0), rng.range(0.0, 200.0), rng.range(0.0, 200.0));
            let b = a + nalgebra::Vector3::new(30.0, 5.0, -10.0);
            let rq = 3.0;
            let limit = 10 * q as u32;
            let clearance = |i: u32| segment_segment(&a, &b, &segs[i as usize][0], &segs[i as usize][1]).0 - r - rq;
            let (got, hit) = bvh.nearest(&Query::capsule(&a, &b, rq), limit, 40.0, |i, _| clearance(i));
            let brute = (0..limit).map(clearance).fold(40.0, f64::min);
            assert!((got - brute).abs() < 1e-12, "prefix {limit}: {got} vs {brute}");
            assert_eq!(hit.is_some(), brute < 40.0);
            let mut near = Vec::new();
            bvh.within(&Query::capsule(&a, &b, rq), limit, 40.0, |i| near.push(i));
            assert!((0..limit).filter(|&i| clearance(i) < 40.0).all(|i| near.contains(&i)));
            if let Some(h) = hit {
                assert!(h < limit && (clearance(h) - got).abs() < 1e-12);
            }
        }
    }
}
