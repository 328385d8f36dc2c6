//! Clearances at one sample (mm, part coordinates): the nozzle's cone stack against the struts
//! printed so far and the one being laid, the arm's link capsules against the same, and both
//! against the build plate. Printed struts are capsules of the strut diameter, found through a
//! [`Bvh`]; clearances beyond [`NOZZLE_CAP`] / [`ARM_CAP`] are reported as the cap.

use super::bvh::{Bvh, Query};
use super::distance::{segment_segment, segment_segment2, segment_solid, Placed, Solid};
use super::tool::Tool;
use super::travel::NO_NODE;
use crate::lattice::Lattice;
use nalgebra::{Point3, Vector3};

/// Clearances are exact up to a cap (mm) and reported as the cap beyond: what matters is how
/// close the nearest miss is, and a small cap keeps the searches local. The nozzle works among
/// struts a node interval (15 mm) apart, so its cap is smaller than the arm's.
pub const NOZZLE_CAP: f64 = 10.0;
pub const ARM_CAP: f64 = 25.0;
/// Precision of the nozzle's clearance to a strut (mm): far below the capsule model's, and fine
/// enough that samples touching at 0 mm keep their sign (at 1e-2, up to 3% more collision
/// stretches on the two-branch prototype, flickering).
const TOLERANCE_MM: f64 = 1e-4;

/// A capsule: segment and radius.
pub type Capsule = (Point3<f64>, Point3<f64>, f64);

/// The strut being laid: its index and the node it started from (it ends at the tip).
#[derive(Debug, Clone, Copy)]
pub struct Laying {
    pub strut: u32,
    pub from: Point3<f64>,
}

/// A clearance carried from sample to sample. Clearance is 1-Lipschitz in the shape's motion, so
/// a lower bound at one sample, less how far any point of the shape has moved since, bounds it
/// at the next; struts printed since lower it to their own clearance at most. While that bound
/// stays at the cap, the capped clearance is known without a search.
#[derive(Debug, Clone, Copy)]
pub struct Tracked {
    low: f64,
    moved: f64,
    done: u32,
}

impl Default for Tracked {
    fn default() -> Self {
        Tracked {
            low: f64::NEG_INFINITY,
            moved: 0.0,
            done: 0,
        }
    }
}

impl Tracked {
    /// The clearance capped at `cap` after the shape moved by `moved` mm, with `done` struts
    /// printed: `added(range)` is the clearance to the struts printed since the last call (any
    /// value at or above the cap for those beyond it), `full(limit)` searches them all up to
    /// `limit`.
    pub fn update(
        &mut self,
        cap: f64,
        moved: f64,
        done: u32,
        added: impl FnOnce(std::ops::Range<u32>) -> f64,
        full: impl FnOnce(f64) -> (f64, Option<u32>),
    ) -> (f64, Option<u32>) {
        self.moved += moved;
        if done >= self.done {
            let mut low = self.low - self.moved;
            // A new strut is one check, not a search (the arm searched again at every print
            // move: 45k searches on the two-branch prototype, 39k without those).
            if done > self.done && low >= cap {
                low = low.min(added(self.done..done));
                *self = Tracked { low, moved: 0.0, done };
            }
            if low >= cap {
                return (cap, None);
            }
        }
        // Search a little further than reported, so the bound lasts for a while.
        let (low, hit) = full(1.5 * cap);
        *self = Tracked { low, moved: 0.0, done };
        if low < cap {
            (low, hit)
        } else {
            (cap, None)
        }
    }
}

/// A lower bound of one convex part's clearance to a strut, valid wherever the nozzle goes: it
/// was `base` at the candidate's pose; a shift of the tip lowers it by at most `normal . shift`
/// (the part's supporting plane, see [`super::distance::Closest::plane`]) or, without a plane, by `|shift|`
/// (clearance is 1-Lipschitz). A turn of the axis lowers it by at most the turn's largest
/// displacement of a nozzle point.
#[derive(Debug, Clone, Copy)]
struct Bound {
    base: f64,
    plane: Option<(f64, Vector3<f64>)>,
    /// Where along the strut the last search found the part nearest (the next one's guess).
    guess: Option<f64>,
}

impl Bound {
    const NONE: Bound = Bound {
        base: f64::INFINITY,
        plane: None,
        guess: None,
    };

    fn lipschitz(base: f64) -> Bound {
        Bound {
            base,
            plane: None,
            guess: None,
        }
    }

    /// At a shift of the tip by `shift`, of length `length`.
    fn at(&self, shift: &Vector3<f64>, length: f64) -> f64 {
        let lip = self.base - length;
        match self.plane {
            Some((base, n)) => lip.max(base - n.dot(shift)),
            None => lip,
        }
    }
}

/// A strut near the nozzle and the pose its bounds were taken at.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    strut: u32,
    /// It touches a node of the motion: checked above the free tip.
    at_node: bool,
    tip: Point3<f64>,
    up: Vector3<f64>,
    /// The strut's largest distance from `tip`.
    far: f64,
}

/// The largest distance of segment `a b` from `p` (at one of its ends).
fn far(a: &Point3<f64>, b: &Point3<f64>, p: &Point3<f64>) -> f64 {
    (a - p).norm_squared().max((b - p).norm_squared()).sqrt()
}

/// The nozzle's clearance kept from sample to sample: the printed struts within reach of the
/// nozzle, each with a lower bound per convex part of the nozzle ([`Bound`]). A sample computes
/// exact clearances in the order of these bounds and stops when the next bound is no lower than
/// the best found: 3.4 struts a sample on the two-branch prototype (4.9 with the Lipschitz bound
/// alone), mostly struts at the node within a millimetre of the best; a supporting plane hardly
/// moves when the nozzle slides past a strut. The set is gathered [`NozzleTracker::SLACK`] further than the
/// cap and gathered again when some point of the nozzle may be that far from where it was then
/// (measured from that pose, not summed over the samples: a zigzag of the weave comes back), or
/// when the motion (and so which struts are at its nodes) changes.
#[derive(Debug, Default)]
pub struct NozzleTracker {
    candidates: Vec<Candidate>,
    /// `stride` bounds per candidate (unused parts: [`Bound::NONE`]).
    bounds: Vec<Bound>,
    stride: usize,
    /// Each candidate's bound at this sample (infinite once searched).
    now: Vec<f64>,
    /// Where the nozzle was when the set was gathered.
    at: Option<Nozzle>,
    motion: Option<u32>,
    /// The struts printed when the set was last brought up to date.
    done: u32,
    /// The strut being laid and where along it the nozzle was nearest at the last sample.
    laying: Option<(u32, f64)>,
}

impl NozzleTracker {
    /// How much further than the cap the set reaches (mm).
    pub const SLACK: f64 = 10.0;

    /// The nozzle's capped clearance at this sample and the strut it is to.
    pub fn update(
        &mut self,
        c: &Collider,
        n: &Nozzle,
        done: u32,
        laying: Option<Laying>,
        nodes: [u32; 2],
        motion: u32,
    ) -> (f64, Option<u32>) {
        let moved = self.at.map_or(f64::INFINITY, |at| c.nozzle_motion(&at, n));
        if moved > Self::SLACK || done < self.done {
            self.gather(c, n, done, nodes, motion);
        } else if self.motion != Some(motion) {
            self.retarget(c, n, done, nodes, motion);
        }
        let whole = c.length + c.widest;
        let Self {
            candidates,
            bounds,
            stride,
            now,
            ..
        } = self;
        now.clear();
        now.extend(candidates.iter().zip(bounds.chunks_exact(*stride)).map(|(k, b)| {
            let shift = n.tip - k.tip;
            let length = shift.norm();
            let low = b.iter().map(|b| b.at(&shift, length)).fold(f64::INFINITY, f64::min);
            // A turn about the tip moves the nozzle relative to a strut point y by at most
            // |y - tip| |du|: the strut's far end is the lever, unless it is further than the
            // nozzle's own far point.
            let lever = whole.min(k.far + length);
            low - lever * (n.up - k.up).norm()
        }));
        // Search the struts in the order of their bounds (ties: set order) until the next bound
        // is no lower than the best found; each is searched at most once.
        let (mut best, mut hit) = (NOZZLE_CAP, None);
        loop {
            let mut next = None;
            let mut low = best;
            for (k, &b) in now.iter().enumerate() {
                if b < low {
                    (next, low) = (Some(k), b);
                }
            }
            let Some(k) = next else {
                break;
            };
            now[k] = f64::INFINITY;
            let cand = &mut candidates[k];
            let [a, b] = &c.segments[cand.strut as usize];
            let kept = &mut bounds[k * *stride..(k + 1) * *stride];
            let d = c.to_segment(n, a, b, cand.at_node, best, Some(kept));
            (cand.tip, cand.up, cand.far) = (n.tip, n.up, far(a, b, &n.tip));
            if d < best {
                (best, hit) = (d, Some(cand.strut));
            }
        }
        if let Some(l) = laying {
            let guess = self.laying.filter(|g| g.0 == l.strut).map(|g| g.1);
            let (d, s) = c.to_laying(n, &l.from, best, guess);
            self.laying = Some((l.strut, s));
            if d < best {
                (best, hit) = (d, Some(l.strut));
            }
        }
        (best, hit)
    }

    fn gather(&mut self, c: &Collider, n: &Nozzle, done: u32, nodes: [u32; 2], motion: u32) {
        self.candidates.clear();
        self.bounds.clear();
        self.stride = c.whole.len();
        self.at = Some(*n);
        (self.motion, self.done) = (Some(motion), done);
        let (p, q) = (n.tip, n.tip + n.up * c.length);
        let reach = NOZZLE_CAP + Self::SLACK;
        c.bvh.within(&Query::capsule(&p, &q, c.widest), done, reach, |i| {
            self.consider(c, n, i, nodes, reach);
        });
    }

    /// A new motion in the same place: the set stays (no strut outside it came nearer than the
    /// slack allows), the struts printed since join it as a gather would have taken them (from
    /// where the nozzle was then: the set must hold wherever the nozzle stays within the slack
    /// of that pose), and those whose being at the motion's nodes changed start afresh
    /// (another part of the nozzle is checked against them).
    fn retarget(&mut self, c: &Collider, n: &Nozzle, done: u32, nodes: [u32; 2], motion: u32) {
        self.motion = Some(motion);
        let at = |i: u32| c.nodes[i as usize].iter().any(|x| *x != NO_NODE && nodes.contains(x));
        let (p, q) = (n.tip, n.tip + n.up * c.length);
        for (k, cand) in self.candidates.iter_mut().enumerate() {
            let at_node = at(cand.strut);
            if at_node != cand.at_node {
                let [a, b] = &c.segments[cand.strut as usize];
                let bound = segment_segment(a, b, &p, &q).0 - c.widest - c.radius;
                *cand = Candidate {
                    at_node,
                    tip: n.tip,
                    up: n.up,
                    far: far(a, b, &n.tip),
                    ..*cand
                };
                let kept = &mut self.bounds[k * self.stride..(k + 1) * self.stride];
                kept.fill(Bound::NONE);
                kept[0] = Bound::lipschitz(bound);
            }
        }
        let gathered = self.at.unwrap_or(*n);
        for i in self.done..done {
            self.consider(c, &gathered, i, nodes, NOZZLE_CAP + Self::SLACK);
        }
        self.done = done;
    }

    /// Adds strut `i` to the set when its clearance may be below `reach`.
    fn consider(&mut self, c: &Collider, n: &Nozzle, i: u32, nodes: [u32; 2], reach: f64) {
        let [a, b] = &c.segments[i as usize];
        // Most struts the tree gives are out of reach: they are ruled out on squared distances.
        let apart = reach + c.widest + c.radius;
        let d2 = segment_segment2(a, b, &n.tip, &(n.tip + n.up * c.length)).0;
        if apart > 0.0 && d2 < apart * apart {
            let bound = d2.sqrt() - c.widest - c.radius;
            self.candidates.push(Candidate {
                strut: i,
                at_node: c.nodes[i as usize].iter().any(|x| *x != NO_NODE && nodes.contains(x)),
                tip: n.tip,
                up: n.up,
                far: far(a, b, &n.tip),
            });
            self.bounds.push(Bound::lipschitz(bound));
            self.bounds.extend(std::iter::repeat_n(Bound::NONE, self.stride - 1));
        }
    }
}

/// Where the nozzle is: tip and the unit axis of its body (from the tip up into the nozzle).
#[derive(Debug, Clone, Copy)]
pub struct Nozzle {
    pub tip: Point3<f64>,
    pub up: Vector3<f64>,
}

/// The lattice's struts and the nozzle shape, ready for per-sample queries.
pub struct Collider {
    segments: Vec<[Point3<f64>; 2]>,
    nodes: Vec<[u32; 2]>,
    /// Struts at each node, in printing order.
    incident: Vec<Vec<u32>>,
    bvh: Bvh,
    radius: f64,
    /// The nozzle as convex solids, whole and above its free tip.
    whole: Vec<Solid>,
    above_tip: Vec<Solid>,
    length: f64,
    widest: f64,
    plate: [f64; 4],
}

impl Collider {
    pub fn new(lattice: &Lattice, tool: &Tool, strut_diameter: f64, plate: [f64; 4]) -> Collider {
        let segments: Vec<[Point3<f64>; 2]> = lattice
            .struts
            .iter()
            .map(|s| {
                [
                    lattice.nodes[s.a as usize].position,
                    lattice.nodes[s.b as usize].position,
                ]
            })
            .collect();
        let mut incident = vec![Vec::new(); lattice.nodes.len()];
        for (i, s) in lattice.struts.iter().enumerate() {
            incident[s.a as usize].push(i as u32);
            incident[s.b as usize].push(i as u32);
        }
        let radius = strut_diameter / 2.0;
        let whole = Solid::convex_parts(&tool.profile);
        let above_tip: Vec<Solid> = whole.iter().filter_map(|s| s.above(tool.free_tip)).collect();
        Collider {
            bvh: Bvh::build(&segments, radius),
            segments,
            nodes: lattice.struts.iter().map(|s| [s.a, s.b]).collect(),
            incident,
            radius,
            widest: whole.iter().map(Solid::max_radius).fold(0.0, f64::max),
            length: tool.profile[tool.profile.len() - 1][0],
            whole,
            above_tip,
            plate,
        }
    }

    /// The least angle between the nozzle's axis and a strut leaving its tip at which the strut
    /// clears the nozzle above its free tip (deg): a strut laid closer to the axis touches the
    /// nozzle as it leaves. The default nozzle (30 deg cone, 2 mm free tip, 2 mm struts): 55.66;
    /// with a 3 mm free tip, 46.78.
    pub fn laying_angle_deg(&self) -> f64 {
        let tip = Nozzle {
            tip: Point3::origin(),
            up: Vector3::z(),
        };
        let reach = 2.0 * (self.length + self.widest);
        let clears = |deg: f64| {
            let a = deg.to_radians();
            let from = Point3::new(a.sin(), 0.0, a.cos()) * reach;
            self.to_laying(&tip, &from, NOZZLE_CAP, None).0 >= 0.0
        };
        // Clearance grows with the angle: along the axis the strut is inside the nozzle,
        // straight down it is below the tip.
        let (mut lo, mut hi) = (0.0, 180.0);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            if clears(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// How far any point of the nozzle moves between two poses, at most (mm).
    pub fn nozzle_motion(&self, a: &Nozzle, b: &Nozzle) -> f64 {
        (b.tip - a.tip).norm() + (self.length + self.widest) * (b.up - a.up).norm()
    }

    /// Clearance of the nozzle to segment `a b` (the shape above the free tip when `at_node`)
    /// where it is below `best`; otherwise a lower bound of it that is >= `best` (what the
    /// tracker keeps, so a ruled-out strut stays ruled out while the nozzle moves less than
    /// their difference). With `keep`, each convex part's [`Bound`] at this pose goes there.
    fn to_segment(
        &self,
        n: &Nozzle,
        a: &Point3<f64>,
        b: &Point3<f64>,
        at_node: bool,
        best: f64,
        mut keep: Option<&mut [Bound]>,
    ) -> f64 {
        let parts = if at_node { &self.above_tip } else { &self.whole };
        let (mut below, mut low) = (best, f64::INFINITY);
        for (i, solid) in parts.iter().enumerate() {
            let placed = Placed {
                tip: n.tip,
                up: n.up,
                solid,
            };
            let (p, q) = placed.axis();
            // The tracker searches a strut only where its kept bound is under `best`: the
            // capsule bound would hardly ever rule it out (one search in five, for a fifth of
            // a search's time).
            let bound = match keep {
                Some(_) => f64::NEG_INFINITY,
                None => segment_segment(a, b, &p, &q).0 - solid.max_radius() - self.radius,
            };
            let (d, kept) = if bound < below {
                let guess = keep.as_deref().and_then(|k| k[i].guess);
                let found = segment_solid(a, b, &placed, TOLERANCE_MM, below + self.radius, guess);
                let d = found.value - self.radius;
                let kept = Bound {
                    base: d,
                    plane: keep.is_some().then(|| {
                        let (base, normal) = found.plane();
                        (base - self.radius, normal)
                    }),
                    guess: Some(found.s),
                };
                (d, kept)
            } else {
                (bound, Bound::lipschitz(bound))
            };
            if let Some(keep) = keep.as_deref_mut() {
                keep[i] = kept;
            }
            low = low.min(d);
            below = below.min(d);
        }
        low
    }

    /// Clearance of the nozzle above its free tip to the strut being laid (from `from` to the
    /// tip) where it is below `best` (else a lower bound >= `best`), and where along the strut
    /// the search ended (the next sample's guess). Single-part nozzles only; others search part
    /// by part.
    fn to_laying(&self, n: &Nozzle, from: &Point3<f64>, best: f64, guess: Option<f64>) -> (f64, f64) {
        match self.above_tip.as_slice() {
            [solid] => {
                let placed = Placed {
                    tip: n.tip,
                    up: n.up,
                    solid,
                };
                let found = segment_solid(from, &n.tip, &placed, TOLERANCE_MM, best + self.radius, guess);
                (found.value - self.radius, found.s)
            }
            _ => (self.to_segment(n, from, &n.tip, true, best, None), 0.0),
        }
    }

    /// The nozzle against what touches its node(s): the printed struts at `nodes` (the node it
    /// leaves and the one it reaches) and the strut being laid, above the free tip.
    pub fn nozzle_near(&self, n: &Nozzle, done: u32, laying: Option<Laying>, nodes: [u32; 2]) -> (f64, Option<u32>) {
        let (mut best, mut hit) = (NOZZLE_CAP, None);
        let mut consider = |i: u32, a: &Point3<f64>, b: &Point3<f64>| {
            let d = self.to_segment(n, a, b, true, best, None);
            if d < best {
                (best, hit) = (d, Some(i));
            }
        };
        for node in nodes.iter().filter(|&&x| x != NO_NODE) {
            for &i in self.incident[*node as usize].iter().take_while(|&&i| i < done) {
                let [a, b] = &self.segments[i as usize];
                consider(i, a, b);
            }
        }
        if let Some(l) = laying {
            consider(l.strut, &l.from, &n.tip);
        }
        (best, hit)
    }

    /// The nozzle against the other printed struts, up to `cap`.
    pub fn nozzle_far(&self, n: &Nozzle, done: u32, nodes: [u32; 2], cap: f64) -> (f64, Option<u32>) {
        let query = Query::capsule(&n.tip, &(n.tip + n.up * self.length), self.widest);
        self.bvh.nearest(&query, done, cap, |i, best| {
            if self.nodes[i as usize]
                .iter()
                .any(|x| *x != NO_NODE && nodes.contains(x))
            {
                return best;
            }
            let [a, b] = &self.segments[i as usize];
            self.to_segment(n, a, b, false, best, None)
        })
    }

    /// The smallest clearance of the nozzle to the struts with index below `done` and to the
    /// strut being laid, and the strut it is to. Struts at `nodes` (the nozzle's node, left or
    /// reached) are checked above the free tip.
    pub fn nozzle(&self, n: &Nozzle, done: u32, laying: Option<Laying>, nodes: [u32; 2]) -> (f64, Option<u32>) {
        let near = self.nozzle_near(n, done, laying, nodes);
        let far = self.nozzle_far(n, done, nodes, NOZZLE_CAP);
        if far.0 < near.0 {
            far
        } else {
            near
        }
    }

    /// The smallest clearance of the link capsules to the struts with index below `done`, up to
    /// `cap`.
    pub fn arm_printed(&self, links: &[Capsule], done: u32, cap: f64) -> (f64, Option<u32>) {
        let (mut best, mut hit) = (cap, None);
        for (a, b, r) in links {
            let (d, h) = self.bvh.nearest(&Query::capsule(a, b, *r), done, best, |i, _| {
                let [p, q] = &self.segments[i as usize];
                segment_segment(a, b, p, q).0 - r - self.radius
            });
            if h.is_some() {
                (best, hit) = (d, h);
            }
        }
        (best, hit)
    }

    /// The smallest clearance of the link capsules to the struts `range` (no cap).
    pub fn arm_struts(&self, links: &[Capsule], range: std::ops::Range<u32>) -> f64 {
        let mut best = f64::INFINITY;
        for [p, q] in &self.segments[range.start as usize..range.end as usize] {
            for (a, b, r) in links {
                best = best.min(segment_segment(a, b, p, q).0 - r - self.radius);
            }
        }
        best
    }

    /// The smallest clearance of the link capsules to the strut being laid (ending at `tip`),
    /// without a cap.
    pub fn arm_laying(&self, links: &[Capsule], laying: Laying, tip: &Point3<f64>) -> f64 {
        links
            .iter()
            .map(|(a, b, r)| segment_segment(a, b, &laying.from, tip).0 - r - self.radius)
            .fold(f64::INFINITY, f64::min)
    }

    /// The smallest clearance of the link capsules to the printed struts and the one being laid.
    pub fn arm(&self, links: &[Capsule], done: u32, laying: Option<(Laying, Point3<f64>)>) -> (f64, Option<u32>) {
        let (best, hit) = self.arm_printed(links, done, ARM_CAP);
        match laying {
            Some((l, tip)) => {
                let d = self.arm_laying(links, l, &tip);
                if d < best {
                    (d, Some(l.strut))
                } else {
                    (best, hit)
                }
            }
            None => (best, hit),
        }
    }

    /// Height above the plate's top (z = 0 over its rectangle) of the lowest point of the link
    /// capsules that are over the plate and of the nozzle above its free tip.
    pub fn plate(&self, links: &[Capsule], n: &Nozzle) -> f64 {
        let [x0, y0, x1, y1] = self.plate;
        let mut best = ARM_CAP;
        for (a, b, r) in links {
            let over =
                a.x.min(b.x) - r <= x1 && a.x.max(b.x) + r >= x0 && a.y.min(b.y) - r <= y1 && a.y.max(b.y) + r >= y0;
            if over {
                best = best.min(a.z.min(b.z) - r);
            }
        }
        let sideways = (1.0 - n.up.z * n.up.z).max(0.0).sqrt();
        for solid in &self.above_tip {
            for &[h, r] in &solid.profile {
                best = best.min(n.tip.z + n.up.z * h - r * sideways);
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
        let at = |tip: Point3<f64>, up: Vector3<f64>| Nozzle { tip, up };
        let (d, _) = c.nozzle(&at(tip, Vector3::z()), n - 1, Some(laying), [last.a, last.b]);
        assert!(d > 0.0, "clearance {d}");
        // The same pose without the node exemption: the struts meeting at the tip touch the cone.
        let (d, hit) = c.nozzle(&at(tip, Vector3::z()), n - 1, Some(laying), [NO_NODE, NO_NODE]);
        assert!(d < 0.0 && hit.is_some(), "{d}");
        // Lying on its side through the lattice, the nozzle cuts struts: clearance about -r.
        let side = Vector3::new(1.0, 0.0, 0.0);
        let (d, hit) = c.nozzle(&at(tip - side * 50.0, side), n, None, [NO_NODE, NO_NODE]);
        assert!(d < -0.5 && hit.is_some(), "{d}");
        // Far above, nothing within the cap.
        let (d, hit) = c.nozzle(
            &at(tip + Vector3::z() * 200.0, Vector3::z()),
            n,
            None,
            [NO_NODE, NO_NODE],
        );
        assert_eq!((d, hit), (NOZZLE_CAP, None));
        // Tracking: a search on the first call, none while the bound stays at the cap (the search
        // reaches 1.5 caps), one after a strut is added.
        let mut t = Tracked::default();
        let mut searches = 0;
        let far = at(tip + Vector3::z() * 200.0, Vector3::z());
        for (moved, done) in [(0.0, n), (1.0, n), (1.0, n), (1.0, n - 1), (6.0, n - 1)] {
            let got = t.update(
                NOZZLE_CAP,
                moved,
                done,
                |_| unreachable!("no strut added"),
                |cap| {
                    searches += 1;
                    c.nozzle_far(&far, done, [NO_NODE, NO_NODE], cap)
                },
            );
            assert_eq!(got, (NOZZLE_CAP, None));
        }
        assert_eq!(searches, 3, "6 mm moved: 15 - 6 < 10");
        // The tracker along a zigzag through the lattice (it comes back near where the set was
        // gathered) agrees with the direct search everywhere.
        let mut tracker = NozzleTracker::default();
        let start = lattice.nodes[lattice.struts[0].a as usize].position;
        for k in 0..400 {
            let f = k as f64 / 400.0;
            let zig = 15.0 * (1.0 - (2.0 * (10.0 * f).fract() - 1.0).abs());
            let tip = start + Vector3::new(-60.0 * f, 40.0 * f, 50.0 * f + zig);
            let up = Vector3::new(0.3 * (6.0 * f).sin(), 0.0, 1.0).normalize();
            let now = Nozzle { tip, up };
            // Struts are printed as the motions go: a new motion takes them into the set.
            let motion = (k / 50) as u32;
            let done = n / 2 + motion * (n / 16);
            let nodes = [lattice.struts[motion as usize].a, NO_NODE];
            let direct = c.nozzle(&now, done, None, nodes);
            let kept = tracker.update(&c, &now, done, None, nodes, motion);
            assert!((direct.0 - kept.0).abs() < 0.05, "sample {k}: {direct:?} vs {kept:?}");
        }
    }

    #[test]
    fn the_laying_angle_is_where_a_strut_leaving_the_tip_clears_the_nozzle() {
        let lattice = tube();
        let plate = [-100.0, -100.0, 100.0, 100.0];
        let at = |free_tip: f64| {
            let tool = Tool {
                free_tip,
                ..Tool::default()
            };
            Collider::new(&lattice, &tool, 2.0, plate)
        };
        let c = at(2.0);
        let angle = c.laying_angle_deg();
        assert!((angle - 55.66).abs() < 0.01, "{angle}");
        // Just either side of it a strut from the tip touches the nozzle or clears it.
        let tip = Nozzle {
            tip: Point3::origin(),
            up: Vector3::z(),
        };
        let strut = |deg: f64| Point3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos()) * 60.0;
        assert!(c.to_laying(&tip, &strut(angle - 0.5), NOZZLE_CAP, None).0 < 0.0);
        assert!(c.to_laying(&tip, &strut(angle + 0.5), NOZZLE_CAP, None).0 > 0.0);
        // A longer free tip lets a strut leave closer to the axis.
        let longer = at(3.0).laying_angle_deg();
        assert!((longer - 46.78).abs() < 0.01, "{longer}");
    }

    #[test]
    fn a_tracked_arm_takes_new_struts_without_a_search_and_agrees_with_the_direct_one() {
        let lattice = tube();
        let c = Collider::new(&lattice, &Tool::default(), 2.0, [-100.0, -100.0, 100.0, 100.0]);
        let n = lattice.struts.len() as u32;
        let top = lattice.nodes.iter().map(|p| p.position.z).fold(0.0, f64::max);
        // A forearm of radius 30 hovering 27 mm above the tube (over the cap) while its struts
        // are printed one by one, creeping 1 mm in all, then coming down to 9 mm above it.
        let (mut tracked, mut searches, mut last) = (Tracked::default(), Vec::new(), None);
        for done in 1..=n {
            let f = f64::from(done) / f64::from(n);
            let down = 18.0 * ((f - 0.5) / 0.5).max(0.0);
            let a = Point3::new(-80.0 + f, 0.0, top + 58.0 - down);
            let link = [(a, a + Vector3::new(160.0, 0.0, 0.0), 30.0)];
            let moved = last.map_or(0.0, |p: Point3<f64>| (a - p).norm());
            last = Some(a);
            let got = tracked.update(
                ARM_CAP,
                moved,
                done,
                |added| c.arm_struts(&link, added),
                |cap| {
                    searches.push(done);
                    c.arm_printed(&link, done, cap)
                },
            );
            assert_eq!(got, c.arm_printed(&link, done, ARM_CAP), "{done} struts");
        }
        // Hovering, the first search is the only one: each new strut is one check. Under the
        // cap the value must be exact, and every step searches.
        let hovering = searches.iter().filter(|&&d| d <= n / 2).count();
        assert_eq!(hovering, 1, "{searches:?}");
        assert_eq!(searches.last(), Some(&n));
    }

    #[test]
    fn arm_and_plate_clearances_are_the_capsule_gaps() {
        let lattice = tube();
        let c = Collider::new(&lattice, &Tool::default(), 2.0, [-100.0, -100.0, 100.0, 100.0]);
        let n = lattice.struts.len() as u32;
        let top = lattice.nodes.iter().map(|p| p.position.z).fold(0.0, f64::max);
        // A horizontal forearm of radius 30 at 40 mm above the top: 40 - 30 - 1 = 9 mm.
        let links = [(
            Point3::new(-80.0, 0.0, top + 40.0),
            Point3::new(80.0, 0.0, top + 40.0),
            30.0,
        )];
        let (d, hit) = c.arm(&links, n, None);
        assert!((d - 9.0).abs() < 0.5 && hit.is_some(), "{d}");
        // Before any strut is printed nothing is there.
        assert_eq!(c.arm(&links, 0, None).1, None);
        let low = [(Point3::new(0.0, 0.0, 20.0), Point3::new(50.0, 0.0, 10.0), 15.0)];
        let tip = Point3::new(0.0, 0.0, 5.0);
        let nz = Nozzle { tip, up: Vector3::z() };
        assert!((c.plate(&low, &nz) - (-5.0)).abs() < 1e-12);
        let outside = [(Point3::new(300.0, 0.0, 5.0), Point3::new(350.0, 0.0, 5.0), 15.0)];
        // Vertical nozzle: the lowest checked point is the free tip's circle, 2 mm above the tip.
        assert!((c.plate(&outside, &nz) - 7.0).abs() < 1e-12);
    }
}
