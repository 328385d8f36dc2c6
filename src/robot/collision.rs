//! Clearances at one sample (mm, part coordinates): the nozzle's cone stack against the struts
//! printed so far and the one being laid, the arm's link capsules against the same, and both
//! against the build plate. Printed struts are capsules of the strut diameter, found through a
//! [`Bvh`]; clearances beyond [`CLEARANCE_CAP`] are reported as the cap.

use super::bvh::Bvh;
use super::distance::{segment_box, segment_section, segment_segment, PlacedSection};
use super::tool::{Section, Tool};
use super::travel::NO_NODE;
use crate::lattice::Lattice;
use nalgebra::{Point3, Vector3};

/// Clearances are exact up to this distance (mm) and reported as it beyond: what matters is how
/// close the nearest miss is, and a small cap keeps the searches local.
pub const CLEARANCE_CAP: f64 = 25.0;
/// Precision of the cone distance search along a strut (mm).
const TOLERANCE_MM: f64 = 1e-3;

/// A capsule: segment and radius.
pub type Capsule = (Point3<f64>, Point3<f64>, f64);

/// The strut being laid: its index and the node it started from (it ends at the tip).
#[derive(Debug, Clone, Copy)]
pub struct Laying {
    pub strut: u32,
    pub from: Point3<f64>,
}

/// The lattice's struts and the nozzle shape, ready for per-sample queries.
pub struct Collider {
    segments: Vec<[Point3<f64>; 2]>,
    nodes: Vec<[u32; 2]>,
    bvh: Bvh,
    radius: f64,
    sections: Vec<Section>,
    free_tip: f64,
    length: f64,
    widest: f64,
    plate: [f64; 4],
}

impl Collider {
    pub fn new(lattice: &Lattice, tool: &Tool, strut_diameter: f64, plate: [f64; 4]) -> Collider {
        let segments: Vec<[Point3<f64>; 2]> = lattice
            .struts
            .iter()
            .map(|s| [lattice.nodes[s.a as usize].position, lattice.nodes[s.b as usize].position])
            .collect();
        let radius = strut_diameter / 2.0;
        let sections = tool.sections();
        Collider {
            bvh: Bvh::build(&segments, radius),
            segments,
            nodes: lattice.struts.iter().map(|s| [s.a, s.b]).collect(),
            radius,
            widest: sections.iter().map(Section::max_radius).fold(0.0, f64::max),
            length: sections.last().map_or(0.0, |s| s.h1),
            sections,
            free_tip: tool.free_tip,
            plate,
        }
    }

    /// The nozzle with its tip at `tip`, its body along the unit `up`: the smallest clearance to
    /// the struts with index below `done` and to the strut being laid, and the strut it is to.
    /// Struts at `nodes` (the nozzle's node, left or reached) are checked above the free tip.
    pub fn nozzle(&self, tip: &Point3<f64>, up: &Vector3<f64>, done: u32, laying: Option<Laying>, nodes: [u32; 2]) -> (f64, Option<u32>) {
        let query = segment_box(tip, &(tip + up * self.length), self.widest);
        let clearance = |a: &Point3<f64>, b: &Point3<f64>, at_node: bool, best: f64| {
            let floor = if at_node { self.free_tip } else { 0.0 };
            let mut out = best;
            for sec in self.sections.iter().filter_map(|s| s.above(floor)) {
                let placed = PlacedSection { tip: *tip, up: *up, section: sec };
                let (p, q) = placed.axis();
                let bound = segment_segment(a, b, &p, &q).0 - sec.max_radius() - self.radius;
                if bound < out {
                    out = out.min(segment_section(a, b, &placed, TOLERANCE_MM) - self.radius);
                }
            }
            out
        };
        let (mut best, mut hit) = self.bvh.nearest(&query, done, CLEARANCE_CAP, |i, best| {
            let [a, b] = &self.segments[i as usize];
            let at_node = self.nodes[i as usize].iter().any(|n| *n != NO_NODE && nodes.contains(n));
            clearance(a, b, at_node, best)
        });
        if let Some(l) = laying {
            let d = clearance(&l.from, tip, true, best);
            if d < best {
                best = d;
                hit = Some(l.strut);
            }
        }
        (best, hit)
    }

    /// The smallest clearance of the link capsules to the printed struts and the one being laid.
    pub fn arm(&self, links: &[Capsule], done: u32, laying: Option<(Laying, Point3<f64>)>) -> (f64, Option<u32>) {
        let (mut best, mut hit) = (CLEARANCE_CAP, None);
        for (a, b, r) in links {
            let (d, h) = self.bvh.nearest(&segment_box(a, b, *r), done, best, |i, _| {
                let [p, q] = &self.segments[i as usize];
                segment_segment(a, b, p, q).0 - r - self.radius
            });
            if h.is_some() {
                (best, hit) = (d, h);
            }
            if let Some((l, tip)) = laying {
                let d = segment_segment(a, b, &l.from, &tip).0 - r - self.radius;
                if d < best {
                    (best, hit) = (d, Some(l.strut));
                }
            }
        }
        (best, hit)
    }

    /// Height above the plate's top (z = 0 over its rectangle) of the lowest point of the link
    /// capsules that are over the plate and of the nozzle above its free tip.
    pub fn plate(&self, links: &[Capsule], tip: &Point3<f64>, up: &Vector3<f64>) -> f64 {
        let [x0, y0, x1, y1] = self.plate;
        let mut best = CLEARANCE_CAP;
        for (a, b, r) in links {
            let over = a.x.min(b.x) - r <= x1 && a.x.max(b.x) + r >= x0 && a.y.min(b.y) - r <= y1 && a.y.max(b.y) + r >= y0;
            if over {
                best = best.min(a.z.min(b.z) - r);
            }
        }
        let sideways = (1.0 - up.z * up.z).max(0.0).sqrt();
        for sec in self.sections.iter().filter_map(|s| s.above(self.free_tip)) {
            for (h, r) in [(sec.h0, sec.r0), (sec.h1, sec.r1)] {
                best = best.min(tip.z + up.z * h - r * sideways);
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, LatticeOptions};

    fn tube() -> Lattice {
        let (layers, graph, order) = synthetic::tube(4, 40.0, 15.0, 32);
        Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap()
    }

    #[test]
    fn the_nozzle_over_a_node_clears_its_struts_and_a_strut_through_it_collides() {
        let lattice = tube();
        let tool = Tool::default();
        let c = Collider::new(&lattice, &tool, 2.0, [-200.0, -200.0, 200.0, 200.0]);
        let n = lattice.struts.len() as u32;
        // Straight down onto the last strut's end: its own node's struts only touch the free tip.
        let last = lattice.struts[n as usize - 1];
        let tip = lattice.nodes[last.b as usize].position;
        let laying = Laying {
            strut: n - 1,
            from: lattice.nodes[last.a as usize].position,
        };
        let (d, _) = c.nozzle(&tip, &Vector3::z(), n - 1, Some(laying), [last.a, last.b]);
        assert!(d > 0.0, "clearance {d}");
        // The same pose without the node exemption: the struts meeting at the tip touch the cone.
        let (d, hit) = c.nozzle(&tip, &Vector3::z(), n - 1, Some(laying), [NO_NODE, NO_NODE]);
        assert!(d < 0.0 && hit.is_some(), "{d}");
        // Lying on its side through the lattice, the nozzle cuts struts: clearance about -r.
        let side = Vector3::new(1.0, 0.0, 0.0);
        let (d, hit) = c.nozzle(&(tip - side * 50.0), &side, n, None, [NO_NODE, NO_NODE]);
        assert!(d < -0.5 && hit.is_some(), "{d}");
        // Far above, nothing within the cap.
        let (d, hit) = c.nozzle(&(tip + Vector3::z() * 200.0), &Vector3::z(), n, None, [NO_NODE, NO_NODE]);
        assert_eq!((d, hit), (CLEARANCE_CAP, None));
    }

    #[test]
    fn arm_and_plate_clearances_are_the_capsule_gaps() {
        let lattice = tube();
        let c = Collider::new(&lattice, &Tool::default(), 2.0, [-100.0, -100.0, 100.0, 100.0]);
        let n = lattice.struts.len() as u32;
        let top = lattice.nodes.iter().map(|p| p.position.z).fold(0.0, f64::max);
        // A horizontal forearm of radius 30 at 40 mm above the top: 40 - 30 - 1 = 9 mm.
        let links = [(Point3::new(-80.0, 0.0, top + 40.0), Point3::new(80.0, 0.0, top + 40.0), 30.0)];
        let (d, hit) = c.arm(&links, n, None);
        assert!((d - 9.0).abs() < 0.5 && hit.is_some(), "{d}");
        // Before any strut is printed nothing is there.
        assert_eq!(c.arm(&links, 0, None).1, None);
        let low = [(Point3::new(0.0, 0.0, 20.0), Point3::new(50.0, 0.0, 10.0), 15.0)];
        let tip = Point3::new(0.0, 0.0, 5.0);
        assert!((c.plate(&low, &tip, &Vector3::z()) - (-5.0)).abs() < 1e-12);
        let outside = [(Point3::new(300.0, 0.0, 5.0), Point3::new(350.0, 0.0, 5.0), 15.0)];
        // Vertical nozzle: the lowest checked point is the free tip's circle, 2 mm above the tip.
        assert!((c.plate(&outside, &tip, &Vector3::z()) - 7.0).abs() < 1e-12);
    }
}
