//! The skeleton a branching tube is built around: a tree of points with radii, edges parent ->
//! child, plus optional links that close cycles (branches rejoining, handles) for cyclic tubes.

use crate::error::{Error, Result};
use nalgebra::{Point3, Vector3};

/// Two siblings closer than this (degrees) would fuse into one tube.
const MIN_SIBLING_ANGLE_DEG: f64 = 10.0;
/// A child bending back more than this from its parent's direction would fold the tube (degrees).
const MAX_BEND_DEG: f64 = 90.0;

/// One node: a point on the tube's axis and the tube's radius there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SkeletonNode {
    pub position: Point3<f64>,
    pub radius: f64,
    /// `None` for the root (node 0) only; otherwise a node with a smaller index.
    pub parent: Option<usize>,
}

/// A tree of nodes. Node 0 is the root at z = 0; the tube's source opening is there, and every
/// leaf is a sink opening, planar and perpendicular to its last segment. Segment `i` joins node
/// `parent(i)` to node `i`; each link adds one more segment, and one more hole to the tube (its
/// genus is the number of links). Built with [`Skeleton::new`], [`Skeleton::add_node`] and
/// [`Skeleton::add_link`]; checked by [`Skeleton::validate`] (and by every mesh builder).
#[derive(Debug, Clone, PartialEq)]
pub struct Skeleton {
    nodes: Vec<SkeletonNode>,
    /// Extra segments `(from, to)` beyond the tree's.
    links: Vec<(usize, usize)>,
}

/// An open end of the tube: a boundary loop of the mesh lies in the plane through `center` normal
/// to `direction` (pointing out of the tube), with radius `radius`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubeEnd {
    pub node: usize,
    pub center: Point3<f64>,
    pub direction: Vector3<f64>,
    pub radius: f64,
}

impl Skeleton {
    /// A skeleton with only its root node.
    pub fn new(root: Point3<f64>, radius: f64) -> Skeleton {
        Skeleton {
            nodes: vec![SkeletonNode {
                position: root,
                radius,
                parent: None,
            }],
            links: Vec::new(),
        }
    }

    /// Adds a node under `parent` and returns its index (also the index of the segment to it).
    pub fn add_node(&mut self, parent: usize, position: Point3<f64>, radius: f64) -> Result<usize> {
        if parent >= self.nodes.len() {
            return Err(Error::InvalidArgument(format!(
                "parent node {parent} does not exist: the skeleton has {} nodes",
                self.nodes.len()
            )));
        }
        self.nodes.push(SkeletonNode {
            position,
            radius,
            parent: Some(parent),
        });
        Ok(self.nodes.len() - 1)
    }

    /// Adds a segment from node `from` to node `to` besides the tree's, closing a cycle: two
    /// branches rejoining (`from` the top of one, `to` a node above the other) or a handle. `from`
    /// stops being a leaf.
    pub fn add_link(&mut self, from: usize, to: usize) -> Result<()> {
        let n = self.nodes.len();
        if from >= n || to >= n {
            return Err(Error::InvalidArgument(format!(
                "link {from} -> {to} names a node that does not exist: the skeleton has {n} nodes"
            )));
        }
        if self
            .segments()
            .any(|(p, c)| (p, c) == (from, to) || (p, c) == (to, from))
            || from == to
        {
            return Err(Error::InvalidArgument(format!(
                "link {from} -> {to} would double a segment or join a node to itself"
            )));
        }
        self.links.push((from, to));
        Ok(())
    }

    pub fn nodes(&self) -> &[SkeletonNode] {
        &self.nodes
    }

    /// The extra segments of [`Skeleton::add_link`], as `(from, to)`.
    pub fn links(&self) -> &[(usize, usize)] {
        &self.links
    }

    /// Indices of the children of node `i`, in increasing order.
    pub fn children(&self, i: usize) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&c| self.nodes[c].parent == Some(i))
            .collect()
    }

    /// Leaf nodes (the sink ends): no segment, tree or link, leaves them; in increasing order.
    pub fn leaves(&self) -> Vec<usize> {
        (1..self.nodes.len())
            .filter(|&i| self.segments().all(|(p, _)| p != i))
            .collect()
    }

    /// Segments as (from, to) node pairs: the tree's (parent, child), segment of node `i` for
    /// i >= 1, then the links.
    pub fn segments(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.nodes
            .iter()
            .enumerate()
            .filter_map(|(i, n)| n.parent.map(|p| (p, i)))
            .chain(self.links.iter().copied())
    }

    /// The root end (source) first, then one end per leaf (sinks) in leaf order.
    /// Call on a validated skeleton: directions of zero-length segments are not defined.
    pub fn ends(&self) -> Vec<TubeEnd> {
        let root = self.nodes[0];
        let mut ends = Vec::new();
        if let Some(&c) = self.children(0).first() {
            ends.push(TubeEnd {
                node: 0,
                center: root.position,
                direction: (root.position - self.nodes[c].position).normalize(),
                radius: root.radius,
            });
        }
        for leaf in self.leaves() {
            let n = self.nodes[leaf];
            let p = self.nodes[n.parent.unwrap_or(0)];
            ends.push(TubeEnd {
                node: leaf,
                center: n.position,
                direction: (n.position - p.position).normalize(),
                radius: n.radius,
            });
        }
        ends
    }

    /// Smallest node radius.
    pub fn min_radius(&self) -> f64 {
        self.nodes.iter().map(|n| n.radius).fold(f64::INFINITY, f64::min)
    }

    /// Checks that a tube can be built: finite values, positive radii, the root at z = 0 with one
    /// vertical segment above it, segments longer than their radii, no fold-back, siblings apart,
    /// and no two non-adjacent tube parts closer than `clearance` (mm) surface to surface.
    pub(crate) fn check(&self, clearance: f64) -> Result<()> {
        let bad = |m: String| Err(Error::InvalidArgument(m));
        if self.nodes.len() < 2 {
            return bad("the skeleton has only its root node; it needs at least one segment".into());
        }
        for (i, n) in self.nodes.iter().enumerate() {
            let p = n.position;
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return bad(format!(
                    "skeleton node {i} has a non-finite position ({}, {}, {})",
                    p.x, p.y, p.z
                ));
            }
            if !(n.radius.is_finite() && n.radius > 0.0) {
                return bad(format!(
                    "skeleton node {i} has radius {}; it must be finite and > 0",
                    n.radius
                ));
            }
            match n.parent {
                None if i != 0 => return bad(format!("skeleton node {i} has no parent; only node 0 is the root")),
                Some(q) if q >= i => {
                    return bad(format!(
                        "skeleton node {i} has parent {q}; parents must come before their children"
                    ))
                }
                _ => {}
            }
            if i > 0 && p.z <= n.radius {
                return bad(format!(
                    "skeleton node {i} is at z = {} with radius {}: every tube part must stay above the \
                     platform (z > radius)",
                    p.z, n.radius
                ));
            }
        }
        let root = self.nodes[0];
        let scale = self.nodes.iter().map(|n| n.position.coords.norm()).fold(1.0, f64::max);
        if root.position.z.abs() > 1e-9 * scale {
            return bad(format!(
                "the root (node 0) is at z = {}; it must sit on the platform at z = 0",
                root.position.z
            ));
        }
        let root_children = self.children(0);
        if root_children.len() != 1 {
            return bad(format!(
                "the root (node 0) has {} children; it must have exactly one (the root tube)",
                root_children.len()
            ));
        }
        let up = self.nodes[root_children[0]].position - root.position;
        if up.z <= 0.0 || up.xy().norm() > 1e-9 * up.norm() {
            return bad(format!(
                "segment {} (node 0 -> node {}) must go straight up so the source opening lies flat on the \
                 platform; its direction is ({:.4}, {:.4}, {:.4})",
                root_children[0], root_children[0], up.x, up.y, up.z
            ));
        }
        for (p, c) in self.segments() {
            let (a, b) = (self.nodes[p], self.nodes[c]);
            let len = (b.position - a.position).norm();
            if len == 0.0 {
                return bad(format!("segment {c} (node {p} -> node {c}) has zero length"));
            }
            let r = a.radius.max(b.radius);
            if len <= r {
                return bad(format!(
                    "segment {c} (node {p} -> node {c}) is {len:.3} mm long but its radius is {r:.3} mm; a segment \
                     must be longer than its radius"
                ));
            }
            let is_end = p == 0 || self.segments().all(|(q, _)| q != c);
            let joint = if p == 0 { b.radius } else { a.radius };
            if is_end && len <= joint + clearance {
                return bad(format!(
                    "segment {c} (node {p} -> node {c}) ends a tube but is only {len:.3} mm long: it must exceed the \
                     joint radius {joint:.3} mm plus the clearance {clearance:.3} mm so the opening is clear of the joint"
                ));
            }
        }
        self.check_angles()?;
        self.check_clearances(clearance)
    }

    fn direction(&self, c: usize) -> Vector3<f64> {
        let p = self.nodes[c].parent.unwrap_or(0);
        (self.nodes[c].position - self.nodes[p].position).normalize()
    }

    fn check_angles(&self) -> Result<()> {
        for i in 0..self.nodes.len() {
            let kids = self.children(i);
            if i > 0 {
                for &c in &kids {
                    let bend = self
                        .direction(i)
                        .dot(&self.direction(c))
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                    if bend > MAX_BEND_DEG {
                        return Err(Error::InvalidArgument(format!(
                            "segment {c} bends {bend:.1} degrees from segment {i} at node {i}; at most {MAX_BEND_DEG} \
                             degrees are allowed"
                        )));
                    }
                }
            }
            for (k, &a) in kids.iter().enumerate() {
                for &b in &kids[k + 1..] {
                    let angle = self
                        .direction(a)
                        .dot(&self.direction(b))
                        .clamp(-1.0, 1.0)
                        .acos()
                        .to_degrees();
                    if angle < MIN_SIBLING_ANGLE_DEG {
                        return Err(Error::InvalidArgument(format!(
                            "segments {a} and {b} leave node {i} only {angle:.1} degrees apart; branches need at \
                             least {MIN_SIBLING_ANGLE_DEG} degrees"
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// Tube parts that share no node must stay `clearance` apart; so must each sibling's far end
    /// and the straight extension past every opening (the mesher builds it, then cuts it off).
    fn check_clearances(&self, clearance: f64) -> Result<()> {
        let parts = self.capsules(clearance);
        for (i, a) in parts.iter().enumerate() {
            for b in &parts[i + 1..] {
                let shared = a.nodes.iter().flatten().find(|&&n| b.nodes.contains(&Some(n))).copied();
                let too_close = |gap: f64, what: String| {
                    Err(Error::InvalidArgument(format!(
                        "{} and {} would intersect: {what} is {gap:.3} mm, at least {clearance:.3} mm are needed",
                        a.name, b.name
                    )))
                };
                match shared {
                    None => {
                        let gap = segment_distance(a.a, a.b, b.a, b.b) - a.r_max() - b.r_max();
                        if gap < clearance {
                            return too_close(gap, "their surface gap".into());
                        }
                    }
                    Some(node) if a.is_real && b.is_real => {
                        // Siblings: each far end must be clear of the other tube.
                        for (x, y) in [(a, b), (b, a)] {
                            let (far, r_far) = x.far_end(node);
                            let gap = segment_distance(far, far, y.a, y.b) - r_far - y.r_max();
                            if x.nodes[0] == y.nodes[0] && gap < clearance {
                                return too_close(gap, format!("the gap at the far end of {}", x.name));
                            }
                        }
                    }
                    Some(_) => {}
                }
            }
        }
        Ok(())
    }

    /// Every segment plus the extension past each opening, for the clearance checks.
    pub(crate) fn capsules(&self, extension: f64) -> Vec<Capsule> {
        let mut parts: Vec<Capsule> = self
            .segments()
            .map(|(p, c)| Capsule {
                a: self.nodes[p].position,
                b: self.nodes[c].position,
                ra: self.nodes[p].radius,
                rb: self.nodes[c].radius,
                nodes: [Some(p), Some(c)],
                is_real: true,
                name: format!("segment {c} (node {p} -> node {c})"),
            })
            .collect();
        for end in self.ends() {
            parts.push(Capsule {
                a: end.center,
                b: end.center + end.direction * (extension + end.radius),
                ra: end.radius,
                rb: end.radius,
                nodes: [Some(end.node), None],
                is_real: false,
                name: format!("the opening at node {}", end.node),
            });
        }
        parts
    }
}

/// A tapered segment of the tube (or the extension past an opening).
#[derive(Debug, Clone)]
pub(crate) struct Capsule {
    pub a: Point3<f64>,
    pub b: Point3<f64>,
    pub ra: f64,
    pub rb: f64,
    nodes: [Option<usize>; 2],
    is_real: bool,
    name: String,
}

impl Capsule {
    fn r_max(&self) -> f64 {
        self.ra.max(self.rb)
    }
    fn far_end(&self, node: usize) -> (Point3<f64>, f64) {
        if self.nodes[0] == Some(node) {
            (self.b, self.rb)
        } else {
            (self.a, self.ra)
        }
    }
}

/// Shortest distance between segments [p0, p1] and [q0, q1] (Ericson, Real-Time Collision Detection 5.1.9).
pub(crate) fn segment_distance(p0: Point3<f64>, p1: Point3<f64>, q0: Point3<f64>, q1: Point3<f64>) -> f64 {
    let (d1, d2, r) = (p1 - p0, q1 - q0, p0 - q0);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    let eps = 1e-300;
    let (s, t) = if a <= eps && e <= eps {
        (0.0, 0.0)
    } else if a <= eps {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= eps {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p0 + d1 * s) - (q0 + d2 * t)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prototype::{two_branch_skeleton, PrototypeOptions};

    fn message(k: &Skeleton) -> String {
        match k.validate(&PrototypeOptions::default()) {
            Err(Error::InvalidArgument(m)) => m,
            other => panic!("expected InvalidArgument, got {other:?}"),
        }
    }

    fn column(top: Point3<f64>, radius: f64) -> Skeleton {
        let mut k = Skeleton::new(Point3::origin(), 60.0);
        k.add_node(0, top, radius).unwrap();
        k
    }

    #[test]
    fn the_presets_are_valid() {
        assert!(two_branch_skeleton(700.0)
            .unwrap()
            .validate(&PrototypeOptions::default())
            .is_ok());
    }

    #[test]
    fn bad_values_are_named() {
        let m = message(&column(Point3::new(0.0, 0.0, f64::NAN), 60.0));
        assert!(m.contains("node 1 has a non-finite position"), "{m}");
        let m = message(&column(Point3::new(0.0, 0.0, 400.0), 0.0));
        assert!(m.contains("node 1 has radius 0"), "{m}");
        let m = message(&column(Point3::new(0.0, 0.0, 400.0), -3.0));
        assert!(m.contains("node 1 has radius -3"), "{m}");
        let mut k = column(Point3::new(0.0, 0.0, 400.0), 60.0);
        assert!(k.add_node(7, Point3::new(0.0, 0.0, 500.0), 10.0).is_err());
        k.add_node(1, Point3::new(0.0, 0.0, 400.0), 50.0).unwrap();
        let m = message(&k);
        assert!(m.contains("segment 2 (node 1 -> node 2) has zero length"), "{m}");
    }

    #[test]
    fn radius_longer_than_segment_is_refused() {
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        k.add_node(1, Point3::new(0.0, 0.0, 340.0), 55.0).unwrap();
        let m = message(&k);
        assert!(
            m.contains("segment 2 (node 1 -> node 2) is 40.000 mm long but its radius is 60.000 mm"),
            "{m}"
        );
    }

    #[test]
    fn root_must_stand_on_the_platform() {
        let mut k = Skeleton::new(Point3::new(0.0, 0.0, 5.0), 60.0);
        k.add_node(0, Point3::new(0.0, 0.0, 400.0), 60.0).unwrap();
        assert!(message(&k).contains("root (node 0) is at z = 5"));
        let k = column(Point3::new(50.0, 0.0, 400.0), 60.0);
        assert!(message(&k).contains("must go straight up"));
        assert!(message(&Skeleton::new(Point3::origin(), 60.0)).contains("at least one segment"));
    }

    #[test]
    fn crossing_and_fused_branches_are_refused() {
        // Two branches that cross each other above the joint.
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        let a = k.add_node(1, Point3::new(150.0, 0.0, 450.0), 40.0).unwrap();
        let b = k.add_node(1, Point3::new(-150.0, 0.0, 450.0), 40.0).unwrap();
        k.add_node(a, Point3::new(-150.0, 0.0, 800.0), 30.0).unwrap();
        k.add_node(b, Point3::new(150.0, 0.0, 800.0), 30.0).unwrap();
        let m = message(&k);
        assert!(m.contains("would intersect"), "{m}");
        assert!(
            m.contains("segment 4 (node 2 -> node 4)") || m.contains("segment 5 (node 3 -> node 5)"),
            "{m}"
        );
        // Siblings 5 degrees apart.
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        k.add_node(1, Point3::new(0.0, 0.0, 700.0), 40.0).unwrap();
        k.add_node(1, Point3::new(35.0, 0.0, 700.0), 40.0).unwrap();
        let m = message(&k);
        assert!(
            m.contains("segments 2 and 3 leave node 1 only 5.0 degrees apart"),
            "{m}"
        );
        // A branch folding back down.
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        k.add_node(1, Point3::new(300.0, 0.0, 200.0), 40.0).unwrap();
        let m = message(&k);
        assert!(m.contains("segment 2 bends"), "{m}");
    }

    #[test]
    fn short_end_segments_are_refused() {
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        k.add_node(1, Point3::new(60.0, 0.0, 370.0), 40.0).unwrap();
        k.add_node(1, Point3::new(-200.0, 0.0, 600.0), 40.0).unwrap();
        let m = message(&k);
        assert!(
            m.contains("segment 2 (node 1 -> node 2) ends a tube but is only"),
            "{m}"
        );
    }

    #[test]
    fn links_close_cycles_and_bad_links_are_named() {
        let mut k = column(Point3::new(0.0, 0.0, 300.0), 60.0);
        let a = k.add_node(1, Point3::new(150.0, 0.0, 450.0), 40.0).unwrap();
        let b = k.add_node(1, Point3::new(-150.0, 0.0, 450.0), 40.0).unwrap();
        let top = k.add_node(a, Point3::new(0.0, 0.0, 600.0), 50.0).unwrap();
        assert_eq!(k.leaves(), vec![b, top]);
        k.add_link(b, top).unwrap();
        assert_eq!(k.leaves(), vec![top], "a linked node is no leaf");
        assert_eq!(k.segments().last(), Some((b, top)));
        assert!(k.validate(&PrototypeOptions::default()).is_ok());
        for (from, to, says) in [
            (top, a, "would double a segment"),
            (b, top, "would double a segment"),
            (a, a, "join a node to itself"),
            (9, 1, "does not exist"),
        ] {
            match k.add_link(from, to) {
                Err(Error::InvalidArgument(m)) => assert!(m.contains(says), "{m}"),
                other => panic!("link {from} -> {to}: {other:?}"),
            }
        }
        assert_eq!(k.links(), &[(b, top)]);
    }

    #[test]
    fn segment_distance_matches_hand_values() {
        let o = Point3::origin();
        let d = segment_distance(
            o,
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.5, 1.0, -1.0),
            Point3::new(0.5, 1.0, 1.0),
        );
        assert!((d - 1.0).abs() < 1e-12);
        let d = segment_distance(
            o,
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(3.0, 0.0, 0.0),
            Point3::new(4.0, 0.0, 0.0),
        );
        assert!((d - 2.0).abs() < 1e-12);
    }
}
