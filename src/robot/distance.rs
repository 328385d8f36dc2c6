//! Distances the collision check needs: segment to segment (capsule against capsule), and a
//! segment to a solid truncated cone, as signed distances (negative inside), in mm.

use nalgebra::{Point3, Vector3};

/// Closest distance between segments `p1 q1` and `p2 q2`, and the parameters (s, t) in [0, 1] of
/// the closest points (Ericson, Real-Time Collision Detection, 5.1.9).
pub fn segment_segment(p1: &Point3<f64>, q1: &Point3<f64>, p2: &Point3<f64>, q2: &Point3<f64>) -> (f64, f64, f64) {
    let (d2, s, t) = segment_segment2(p1, q1, p2, q2);
    (d2.sqrt(), s, t)
}

/// [`segment_segment`] with the squared distance.
pub fn segment_segment2(p1: &Point3<f64>, q1: &Point3<f64>, p2: &Point3<f64>, q2: &Point3<f64>) -> (f64, f64, f64) {
    const EPS: f64 = 1e-18;
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.norm_squared();
    let e = d2.norm_squared();
    let f = d2.dot(&r);
    let (s, t) = if a <= EPS && e <= EPS {
        (0.0, 0.0)
    } else if a <= EPS {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= EPS {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > EPS * a * e {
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
    let gap = (p1 + d1 * s) - (p2 + d2 * t);
    (gap.norm_squared(), s, t)
}

/// A convex solid of revolution around an axis: the region under a concave, piecewise linear
/// radius profile `[h, r]` (h increasing) between its first and last height.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    pub profile: Vec<[f64; 2]>,
    /// The profile's edges, kept for the distance queries (millions per simulation).
    edges: Vec<Edge>,
}

/// A profile edge from `[h, r]` along `(sx, sy)`, with its squared length and length.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Edge {
    h: f64,
    r: f64,
    sx: f64,
    sy: f64,
    inv_len2: f64,
    inv_len: f64,
}

impl Solid {
    /// The solid under `profile` (its edges derived once: change a profile by building anew).
    pub fn new(profile: Vec<[f64; 2]>) -> Solid {
        let edges = profile
            .windows(2)
            .map(|w| {
                let (sx, sy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
                let len2 = sx * sx + sy * sy;
                Edge {
                    h: w[0][0],
                    r: w[0][1],
                    sx,
                    sy,
                    inv_len2: 1.0 / len2,
                    inv_len: 1.0 / len2.sqrt(),
                }
            })
            .collect();
        Solid { profile, edges }
    }

    /// The profile cut into convex parts (where its slope grows, a new part starts).
    pub fn convex_parts(profile: &[[f64; 2]]) -> Vec<Solid> {
        let slope = |a: &[f64; 2], b: &[f64; 2]| (b[1] - a[1]) / (b[0] - a[0]);
        let mut parts = Vec::new();
        let mut current = vec![profile[0]];
        for w in profile.windows(2) {
            let n = current.len();
            if n >= 2 && slope(&w[0], &w[1]) > slope(&current[n - 2], &current[n - 1]) + 1e-12 {
                parts.push(Solid::new(std::mem::replace(&mut current, vec![w[0]])));
            }
            current.push(w[1]);
        }
        parts.push(Solid::new(current));
        parts
    }

    pub fn max_radius(&self) -> f64 {
        self.profile.iter().map(|p| p[1]).fold(0.0, f64::max)
    }

    pub fn heights(&self) -> (f64, f64) {
        (self.profile[0][0], self.profile[self.profile.len() - 1][0])
    }

    /// The part above height `h` (None when nothing is).
    pub fn above(&self, h: f64) -> Option<Solid> {
        let (lo, hi) = self.heights();
        if h >= hi {
            return None;
        }
        if h <= lo {
            return Some(self.clone());
        }
        let i = self
            .profile
            .iter()
            .position(|p| p[0] > h)
            .unwrap_or(self.profile.len() - 1);
        let (a, b) = (self.profile[i - 1], self.profile[i]);
        let r = a[1] + (h - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
        let mut profile = vec![[h, r]];
        profile.extend_from_slice(&self.profile[i..]);
        Some(Solid::new(profile))
    }
}

/// A solid placed in space: `tip` and the unit `up` axis its heights are measured along.
#[derive(Debug, Clone, Copy)]
pub struct Placed<'a> {
    pub tip: Point3<f64>,
    pub up: Vector3<f64>,
    pub solid: &'a Solid,
}

impl Placed<'_> {
    /// The solid's axis as a segment.
    pub fn axis(&self) -> (Point3<f64>, Point3<f64>) {
        let (lo, hi) = self.solid.heights();
        (self.tip + self.up * lo, self.tip + self.up * hi)
    }

    /// Signed distance from `x` to the solid (negative inside).
    pub fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        let d = x - self.tip;
        let t = d.dot(&self.up);
        self.solid.distance_2d(t, (d - self.up * t).norm()).0
    }
}

impl Solid {
    /// Signed distance from the point at height `t` on the axis and `rho` from it, and its
    /// gradient in (t, rho): a unit vector (a subgradient where the distance has a kink).
    #[inline]
    fn distance_2d(&self, t: f64, rho: f64) -> (f64, [f64; 2]) {
        let p = &self.profile;
        let (lo, hi) = (p[0][0], p[p.len() - 1][0]);
        // In the (t, rho) half-plane the solid is the convex polygon under the profile: inside,
        // the largest of the lines' signed distances (caps and edges); outside, the distance to
        // the nearest point of the boundary.
        let mut inside = t >= lo && t <= hi;
        let mut deepest = if lo - t > t - hi {
            (lo - t, [-1.0, 0.0])
        } else {
            (t - hi, [1.0, 0.0])
        };
        let mut nearest = (f64::INFINITY, [0.0, 0.0]);
        for e in &self.edges {
            let (side, ex, ey) = e.local(t, rho);
            inside &= side <= 0.0;
            if side > deepest.0 {
                deepest = (side, [-e.sy * e.inv_len, e.sx * e.inv_len]);
            }
            let d2 = ex * ex + ey * ey;
            if d2 < nearest.0 {
                nearest = (d2, [ex, ey]);
            }
        }
        if inside {
            return deepest;
        }
        for [h, r] in [p[0], p[p.len() - 1]] {
            let (dx, dy) = (t - h, (rho - r).max(0.0));
            let d2 = dx * dx + dy * dy;
            if d2 < nearest.0 {
                nearest = (d2, [dx, dy]);
            }
        }
        let d = nearest.0.sqrt();
        let inv = 1.0 / d.max(1e-300);
        (d, [nearest.1[0] * inv, nearest.1[1] * inv])
    }
}

impl Edge {
    /// Of the point (t, rho): its signed distance to the edge's line (positive outside) and its
    /// offset from the nearest point of the edge.
    #[inline]
    fn local(&self, t: f64, rho: f64) -> (f64, f64, f64) {
        let (px, py) = (t - self.h, rho - self.r);
        let side = (py * self.sx - px * self.sy) * self.inv_len;
        let along = ((px * self.sx + py * self.sy) * self.inv_len2).clamp(0.0, 1.0);
        (side, px - along * self.sx, py - along * self.sy)
    }
}

/// What a search along a segment found: the smallest signed distance (within the tolerance when
/// `exact`) or, when the search could rule the segment out, a lower bound of it; and the point of
/// the segment nearest the solid that it met, with the signed distance and its gradient there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    pub value: f64,
    pub exact: bool,
    /// Position of the point along the segment (0 at `a`, 1 at `b`), its signed distance, and
    /// the distance's unit (sub)gradient there.
    pub s: f64,
    pub at: f64,
    pub normal: Vector3<f64>,
    /// `normal . (b - a)`: the derivative along the segment.
    slope: f64,
}

impl Closest {
    /// A lower bound of the segment's smallest signed distance to the solid that holds for
    /// every translation of the solid: `base - normal . shift`. The signed distance of a convex
    /// solid lies above its tangent plane at the point found, and over the segment that plane
    /// is lowest at an end; near the minimum that end term vanishes, so the bound is tight.
    pub fn plane(&self) -> (f64, Vector3<f64>) {
        let end = (-self.s * self.slope).min((1.0 - self.s) * self.slope).min(0.0);
        (self.at + end, self.normal)
    }
}

/// A segment `a + s (b - a)` seen from a placed solid: height on the axis (linear in s) and the
/// offset from the axis (linear in s; its length is the radius).
struct Along {
    t0: f64,
    t1: f64,
    p0: Vector3<f64>,
    p1: Vector3<f64>,
}

impl Along {
    fn new(a: &Point3<f64>, b: &Point3<f64>, solid: &Placed) -> Along {
        let (da, d, up) = (a - solid.tip, b - a, &solid.up);
        let (t0, t1) = (da.dot(up), d.dot(up));
        Along {
            t0,
            t1,
            p0: da - up * t0,
            p1: d - up * t1,
        }
    }

    /// Signed distance at s, its derivative along s, its gradient in (t, rho) and the radial
    /// unit vector there.
    #[inline]
    fn eval(&self, solid: &Solid, s: f64) -> (f64, f64, [f64; 2], Vector3<f64>) {
        let perp = self.p0 + self.p1 * s;
        let rho = perp.norm();
        let (f, g) = solid.distance_2d(self.t0 + s * self.t1, rho);
        // On the axis the radial term may be dropped: zero lies in its subgradient there.
        let (radial, drho) = if rho > 1e-12 {
            let u = perp / rho;
            (u, u.dot(&self.p1))
        } else {
            (Vector3::zeros(), 0.0)
        };
        (f, g[0] * self.t1 + g[1] * drho, g, radial)
    }
}

/// How far past a guess the search first looks for the other side of the minimum (mm).
const WARM_MM: f64 = 0.5;

/// A support line of the distance along the segment: at s, value f, slope df.
#[derive(Clone, Copy)]
struct Tangent {
    s: f64,
    f: f64,
    df: f64,
}

impl Tangent {
    fn at(&self, s: f64) -> f64 {
        self.f + self.df * (s - self.s)
    }
}

/// Smallest signed distance from the segment `a b` to the solid (mm), within `tolerance` mm.
/// The signed distance of a convex solid is convex along the segment, so every evaluation's
/// tangent line lies below it: the tangents nearest the minimum on either side bound it from
/// below where they cross, and the next evaluation goes there (exact in two steps where the
/// distance has a kink, as it has inside the solid). The search stops when the best value found
/// is within `tolerance` of that bound, or, once the bound reaches `above`, returns the bound
/// (not exact). A `guess` of where the minimum is (the last sample's, for a strut the nozzle
/// moves past) is looked at first.
pub fn segment_solid(
    a: &Point3<f64>,
    b: &Point3<f64>,
    solid: &Placed,
    tolerance: f64,
    above: f64,
    guess: Option<f64>,
) -> Closest {
    const MAX_STEPS: usize = 64;
    let along = Along::new(a, b, solid);
    let up = solid.up;
    // The best point: (tangent, gradient in (t, rho), radial unit vector).
    let mut best: Option<(Tangent, [f64; 2], Vector3<f64>)> = None;
    // Tangents falling (left of the minimum) and rising (right of it), nearest the minimum.
    let (mut left, mut right): (Option<Tangent>, Option<Tangent>) = (None, None);
    // From a guess, steps of WARM_MM (doubling) find the other side of the minimum; from the
    // middle, the far end does.
    let mut s = guess.unwrap_or(0.5).clamp(0.0, 1.0);
    let mut reach = match guess {
        Some(_) => WARM_MM / (b - a).norm().max(1e-12),
        None => 0.5,
    };
    for _ in 0..MAX_STEPS {
        let (f, df, g, radial) = along.eval(solid.solid, s);
        // A NaN slope (from NaN input) ends the search below: it counts as both sides.
        let df = if df.is_nan() { 0.0 } else { df };
        let t = Tangent { s, f, df };
        if best.is_none_or(|b| f < b.0.f) {
            best = Some((t, g, radial));
        }
        if df <= 0.0 && left.is_none_or(|l| s >= l.s) {
            left = Some(t);
        }
        if df >= 0.0 && right.is_none_or(|r| s <= r.s) {
            right = Some(t);
        }
        // The lowest the distance can be on [0, 1], and where the next evaluation goes.
        let (low, next) = match (left, right) {
            (Some(l), Some(r)) => {
                let slopes = l.df - r.df;
                // Rounding may leave the two out of order: then the crossing is either one.
                let x = if slopes < 0.0 {
                    ((r.f - l.f + l.df * l.s - r.df * r.s) / slopes).max(l.s).min(r.s)
                } else {
                    l.s
                };
                (l.at(x).max(r.at(x)), x)
            }
            (Some(l), None) => (l.at(1.0), (l.s + reach).min(1.0)),
            (None, Some(r)) => (r.at(0.0), (r.s - reach).max(0.0)),
            (None, None) => (f, s),
        };
        let (bt, bg, bradial) = best.expect("evaluated");
        let closest = |value: f64, exact: bool| {
            let normal = up * bg[0] + bradial * bg[1];
            Closest {
                value,
                exact,
                s: bt.s,
                at: bt.f,
                normal,
                slope: bt.df,
            }
        };
        if bt.f - low <= tolerance || next == s {
            return closest(bt.f, true);
        }
        if low >= above {
            return closest(low, false);
        }
        reach *= 2.0;
        s = next;
    }
    let (bt, bg, bradial) = best.expect("evaluated");
    Closest {
        value: bt.f,
        exact: true,
        s: bt.s,
        at: bt.f,
        normal: up * bg[0] + bradial * bg[1],
        slope: bt.df,
    }
}

/// Squared gap between two axis-aligned boxes `[min, max]` (0 when they overlap).
pub fn box_gap2(a: &[Point3<f64>; 2], b: &[Point3<f64>; 2]) -> f64 {
    let mut s = 0.0;
    for i in 0..3 {
        let g = (b[0][i] - a[1][i]).max(a[0][i] - b[1][i]).max(0.0);
        s += g * g;
    }
    s
}

/// The bounding box of segment `a b` grown by `r`.
pub fn segment_box(a: &Point3<f64>, b: &Point3<f64>, r: f64) -> [Point3<f64>; 2] {
    let g = Vector3::repeat(r);
    [
        Point3::from(a.coords.inf(&b.coords) - g),
        Point3::from(a.coords.sup(&b.coords) + g),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prototype::SplitMix64;

    fn p(x: f64, y: f64, z: f64) -> Point3<f64> {
        Point3::new(x, y, z)
    }

    #[test]
    fn segment_distances_match_closed_forms_and_brute_force() {
        // Skew lines 3 apart; parallel overlapping; touching at an end.
        assert!(
            (segment_segment(
                &p(-1.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(0.0, -1.0, 3.0),
                &p(0.0, 1.0, 3.0)
            )
            .0 - 3.0)
                .abs()
                < 1e-12
        );
        assert!(
            (segment_segment(
                &p(0.0, 0.0, 0.0),
                &p(2.0, 0.0, 0.0),
                &p(1.0, 2.0, 0.0),
                &p(3.0, 2.0, 0.0)
            )
            .0 - 2.0)
                .abs()
                < 1e-12
        );
        assert!(
            segment_segment(
                &p(0.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(1.0, 0.0, 0.0),
                &p(1.0, 5.0, 0.0)
            )
            .0 < 1e-12
        );
        let mut rng = SplitMix64::new(3);
        for _ in 0..200 {
            let mut q = || p(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0), rng.range(-5.0, 5.0));
            let (a, b, c, d) = (q(), q(), q(), q());
            let (dist, _, _) = segment_segment(&a, &b, &c, &d);
            let mut brute = f64::INFINITY;
            for i in 0..=200 {
                for j in 0..=200 {
                    let x = a + (b - a) * (i as f64 / 200.0);
                    let y = c + (d - c) * (j as f64 / 200.0);
                    brute = brute.min((x - y).norm());
                }
            }
            assert!(dist <= brute + 1e-12 && brute - dist < 0.1, "{dist} vs {brute}");
        }
    }

    #[test]
    fn cone_distance_is_exact_on_the_axis_plane() {
        // A cone standing on its tip: radius 0 at the tip, 10 at height 10 (45 deg), capped there.
        let solid = Solid::new(vec![[0.0, 0.0], [10.0, 10.0]]);
        let cone = Placed {
            tip: p(0.0, 0.0, 0.0),
            up: Vector3::z(),
            solid: &solid,
        };
        // Beside the tip, on the side's normal: distance x / sqrt(2).
        assert!((cone.signed_distance(&p(4.0, 0.0, 0.0)) - 4.0 / 2f64.sqrt()).abs() < 1e-12);
        // Above the cap, below the tip, inside (nearest the cap and nearest the side).
        assert!((cone.signed_distance(&p(3.0, 0.0, 12.0)) - 2.0).abs() < 1e-12);
        assert!((cone.signed_distance(&p(0.0, 3.0, -4.0)) - 5.0).abs() < 1e-12);
        assert!(
            (cone.signed_distance(&p(0.0, 0.0, 8.0)) + 2.0).abs() < 1e-12,
            "cap is 2 away"
        );
        assert!((cone.signed_distance(&p(0.0, 0.0, 3.0)) + 3.0 / 2f64.sqrt()).abs() < 1e-12);
        // A horizontal segment at height 5 passing the axis at distance 8 clears the cone's
        // radius 5 there by (8 - 5) / sqrt(2); one through the axis is 5/sqrt(2) deep.
        let along = |a: Point3<f64>, b: Point3<f64>| segment_solid(&a, &b, &cone, 1e-6, f64::INFINITY, None).value;
        let d = along(p(-20.0, 8.0, 5.0), p(20.0, 8.0, 5.0));
        assert!((d - 3.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        let d = along(p(-20.0, 0.0, 5.0), p(20.0, 0.0, 5.0));
        assert!((d + 5.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        assert!(segment_solid(&p(-20.0, 30.0, 5.0), &p(20.0, 30.0, 5.0), &cone, 1e-6, 1.0, None).value >= 1.0);
        let g2 = box_gap2(
            &[p(0.0, 0.0, 0.0), p(1.0, 1.0, 1.0)],
            &[p(4.0, 5.0, 0.5), p(6.0, 6.0, 2.0)],
        );
        assert!((g2 - 25.0).abs() < 1e-12);
    }

    #[test]
    fn the_segment_search_matches_brute_force() {
        let r = 20.0 * 30f64.to_radians().tan();
        let solid = Solid::new(vec![[2.0, 2.0 * 30f64.to_radians().tan()], [20.0, r], [100.0, r]]);
        let placed = Placed {
            tip: p(1.0, -2.0, 3.0),
            up: Vector3::new(0.2, -0.1, 1.0).normalize(),
            solid: &solid,
        };
        let mut rng = SplitMix64::new(11);
        for _ in 0..300 {
            let mut q = || p(rng.range(-40.0, 40.0), rng.range(-40.0, 40.0), rng.range(-20.0, 110.0));
            let (a, b) = (q(), q());
            let got = segment_solid(&a, &b, &placed, 1e-3, f64::INFINITY, None).value;
            let brute = (0..=20_000)
                .map(|i| placed.signed_distance(&(a + (b - a) * (i as f64 / 20_000.0))))
                .fold(f64::INFINITY, f64::min);
            assert!(got >= brute - 1e-3 && got - brute < 1e-2, "{got} vs {brute}");
            // From any guess the same minimum.
            let guess = rng.range(0.0, 1.0);
            let warm = segment_solid(&a, &b, &placed, 1e-3, f64::INFINITY, Some(guess));
            assert!(
                warm.exact && (warm.value - got).abs() < 2e-3,
                "from {guess}: {warm:?} vs {got}"
            );
            // A bar above the minimum still gets the exact value; below it, a bound between the
            // bar and the minimum.
            let beaten = segment_solid(&a, &b, &placed, 1e-3, brute + 0.5, None).value;
            assert!((beaten - brute).abs() < 1e-2, "{beaten} vs {brute}");
            let bound = segment_solid(&a, &b, &placed, 1e-3, brute - 5.0, None);
            assert!(
                bound.value >= brute - 5.0 && bound.value <= brute + 1e-2,
                "{bound:?} vs {brute}"
            );
            // The supporting plane of either result bounds the distance wherever the solid moves.
            for found in [warm, bound] {
                let (base, normal) = found.plane();
                for _ in 0..5 {
                    let shift = Vector3::new(rng.range(-8.0, 8.0), rng.range(-8.0, 8.0), rng.range(-8.0, 8.0));
                    let moved = Placed {
                        tip: placed.tip + shift,
                        ..placed
                    };
                    let exact = segment_solid(&a, &b, &moved, 1e-6, f64::INFINITY, None).value;
                    assert!(
                        exact >= base - normal.dot(&shift) - 1e-9,
                        "{exact} vs plane {base}, {normal}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_nozzle_profile_is_one_convex_solid_and_cuts_above_its_tip() {
        // Choreo's nozzle: cone to 20 mm, then a cylinder; concave radius, one convex part.
        let r = 20.0 * 30f64.to_radians().tan();
        let nozzle = [[0.0, 0.0], [20.0, r], [100.0, r]];
        let parts = Solid::convex_parts(&nozzle);
        assert_eq!(parts.len(), 1);
        let s = &parts[0];
        let placed = Placed {
            tip: p(0.0, 0.0, 0.0),
            up: Vector3::z(),
            solid: s,
        };
        // Beside the cylinder, and inside it nearer the side than the caps.
        assert!((placed.signed_distance(&p(r + 3.0, 0.0, 50.0)) - 3.0).abs() < 1e-12);
        assert!((placed.signed_distance(&p(r - 2.0, 0.0, 50.0)) + 2.0).abs() < 1e-12);
        let cut = s.above(2.0).unwrap();
        assert_eq!(cut.profile.len(), 3);
        assert!((cut.profile[0][1] - 2.0 * 30f64.to_radians().tan()).abs() < 1e-12 && cut.profile[0][0] == 2.0);
        assert!(s.above(100.0).is_none() && s.max_radius() == r);
        // A waist (narrower in the middle) is two convex parts.
        assert_eq!(Solid::convex_parts(&[[0.0, 5.0], [10.0, 2.0], [20.0, 6.0]]).len(), 2);
    }
}
