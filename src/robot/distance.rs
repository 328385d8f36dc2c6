//! Distances the collision check needs: segment to segment (capsule against capsule), and a
//! segment to a solid truncated cone, as signed distances (negative inside), in mm.

use nalgebra::{Point3, Vector3};

/// Closest distance between segments `p1 q1` and `p2 q2`, and the parameters (s, t) in [0, 1] of
/// the closest points (Ericson, Real-Time Collision Detection, 5.1.9).
pub fn segment_segment(p1: &Point3<f64>, q1: &Point3<f64>, p2: &Point3<f64>, q2: &Point3<f64>) -> (f64, f64, f64) {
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
    (gap.norm(), s, t)
}

/// Distance from point `p` to segment `a b`.
pub fn point_segment(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let d = b - a;
    let t = ((p - a).dot(&d) / d.norm_squared().max(1e-300)).clamp(0.0, 1.0);
    (a + d * t - p).norm()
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
    len2: f64,
    len: f64,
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
                    len2,
                    len: len2.sqrt(),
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
        let rho = (d - self.up * t).norm();
        let p = &self.solid.profile;
        let (lo, hi) = (p[0][0], p[p.len() - 1][0]);
        // In the (t, rho) half-plane the solid is the convex polygon under the profile: inside,
        // the largest of the edges' signed distances; outside, the nearest edge.
        let mut inside = t >= lo && t <= hi;
        let mut deepest = (lo - t).max(t - hi);
        let mut nearest2 = f64::INFINITY;
        for e in &self.solid.edges {
            let (px, py) = (t - e.h, rho - e.r);
            let side = (py * e.sx - px * e.sy) / e.len;
            inside &= side <= 0.0;
            deepest = deepest.max(side);
            let along = ((px * e.sx + py * e.sy) / e.len2).clamp(0.0, 1.0);
            let (ex, ey) = (px - along * e.sx, py - along * e.sy);
            nearest2 = nearest2.min(ex * ex + ey * ey);
        }
        if inside {
            return deepest;
        }
        for [h, r] in [p[0], p[p.len() - 1]] {
            let (dx, dy) = (t - h, (rho - r).max(0.0));
            nearest2 = nearest2.min(dx * dx + dy * dy);
        }
        nearest2.sqrt()
    }
}

/// Smallest signed distance from the segment `a b` to the solid (mm). The signed distance of a
/// convex solid is convex along a line, so Brent's minimisation (parabolic steps, golden-section
/// steps where they fail) finds it, to `tolerance` mm along the segment. It gives up once the
/// distance (1-Lipschitz in space) cannot fall below `above` inside the bracket, which holds the
/// minimum, and returns that bracket's lower bound: a value >= `above` and <= the distance.
pub fn segment_solid(a: &Point3<f64>, b: &Point3<f64>, solid: &Placed, tolerance: f64, above: f64) -> f64 {
    const GOLD: f64 = 0.381_966_011_250_105;
    let d = b - a;
    let length = d.norm().max(1e-12);
    let f = |s: f64| solid.signed_distance(&(a + d * s));
    let ends = f(0.0).min(f(1.0));
    let tol = tolerance / length;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    // x: best so far, w: second best, v: the one before; e: the step before last.
    let mut x = 0.5;
    let mut fx = f(x);
    let (mut w, mut v, mut fw, mut fv) = (x, x, fx, fx);
    let (mut step, mut e) = (0.0f64, 0.0f64);
    loop {
        let mid = 0.5 * (lo + hi);
        // Converged: x within tol of the bracket's ends (Brent's test).
        if (x - mid).abs() <= 2.0 * tol - 0.5 * (hi - lo) {
            return fx.min(ends);
        }
        // Every point of the bracket is within its length of x.
        let low = fx - (hi - lo) * length;
        if low >= above.min(ends) {
            return low.min(ends);
        }
        let mut golden = true;
        if e.abs() > tol {
            // Parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            if p.abs() < (0.5 * q * e).abs() && p > q * (lo - x) && p < q * (hi - x) {
                e = step;
                step = p / q;
                let u = x + step;
                if u - lo < 2.0 * tol || hi - u < 2.0 * tol {
                    step = if x < mid { tol } else { -tol };
                }
                golden = false;
            }
        }
        if golden {
            e = if x < mid { hi - x } else { lo - x };
            step = GOLD * e;
        }
        let u = if step.abs() >= tol {
            x + step
        } else {
            x + tol.copysign(step)
        };
        let fu = f(u);
        if fu <= fx {
            if u < x {
                hi = x;
            } else {
                lo = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
}

/// Gap between two axis-aligned boxes `[min, max]` (0 when they overlap).
pub fn box_gap(a: &[Point3<f64>; 2], b: &[Point3<f64>; 2]) -> f64 {
    let mut s = 0.0;
    for i in 0..3 {
        let g = (b[0][i] - a[1][i]).max(a[0][i] - b[1][i]).max(0.0);
        s += g * g;
    }
    s.sqrt()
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
        let d = segment_solid(&p(-20.0, 8.0, 5.0), &p(20.0, 8.0, 5.0), &cone, 1e-6, f64::INFINITY);
        assert!((d - 3.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        let d = segment_solid(&p(-20.0, 0.0, 5.0), &p(20.0, 0.0, 5.0), &cone, 1e-6, f64::INFINITY);
        assert!((d + 5.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        assert!(segment_solid(&p(-20.0, 30.0, 5.0), &p(20.0, 30.0, 5.0), &cone, 1e-6, 1.0) >= 1.0);
        let g = box_gap(
            &[p(0.0, 0.0, 0.0), p(1.0, 1.0, 1.0)],
            &[p(4.0, 5.0, 0.5), p(6.0, 6.0, 2.0)],
        );
        assert!((g - 5.0).abs() < 1e-12);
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
            let got = segment_solid(&a, &b, &placed, 1e-3, f64::INFINITY);
            let brute = (0..=20_000)
                .map(|i| placed.signed_distance(&(a + (b - a) * (i as f64 / 20_000.0))))
                .fold(f64::INFINITY, f64::min);
            assert!(got >= brute - 1e-3 && got - brute < 1e-2, "{got} vs {brute}");
            // A bar above the minimum still gets the exact value; below it, a bound between the
            // bar and the minimum.
            let beaten = segment_solid(&a, &b, &placed, 1e-3, brute + 0.5);
            assert!((beaten - brute).abs() < 1e-2, "{beaten} vs {brute}");
            let bound = segment_solid(&a, &b, &placed, 1e-3, brute - 5.0);
            assert!(bound >= brute - 5.0 && bound <= brute + 1e-2, "{bound} vs {brute}");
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
