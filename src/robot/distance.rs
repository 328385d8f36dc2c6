//! Distances the collision check needs: segment to segment (capsule against capsule), and a
//! segment to a solid truncated cone, as signed distances (negative inside), in mm.

use super::tool::Section;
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

/// A truncated cone placed in space: `tip` and the unit `up` axis of its nozzle, the section's
/// heights measured from the tip along `up`.
#[derive(Debug, Clone, Copy)]
pub struct PlacedSection {
    pub tip: Point3<f64>,
    pub up: Vector3<f64>,
    pub section: Section,
}

impl PlacedSection {
    /// The section's axis as a segment.
    pub fn axis(&self) -> (Point3<f64>, Point3<f64>) {
        (self.tip + self.up * self.section.h0, self.tip + self.up * self.section.h1)
    }

    /// Signed distance from `x` to the solid (negative inside).
    pub fn signed_distance(&self, x: &Point3<f64>) -> f64 {
        let d = x - self.tip;
        let t = d.dot(&self.up);
        let rho = (d - self.up * t).norm();
        let Section { h0, h1, r0, r1 } = self.section;
        // The solid is the rotation of the trapezoid (h0,0) (h1,0) (h1,r1) (h0,r0) about the axis.
        let (sx, sy) = (h1 - h0, r1 - r0);
        let len = sx.hypot(sy);
        let (nx, ny) = (-sy / len, sx / len);
        let side = (t - h0) * nx + (rho - r0) * ny;
        if t >= h0 && t <= h1 && side <= 0.0 {
            return (h0 - t).max(t - h1).max(side);
        }
        let along = (((t - h0) * sx + (rho - r0) * sy) / (len * len)).clamp(0.0, 1.0);
        let side_d = (t - h0 - along * sx).hypot(rho - r0 - along * sy);
        let cap = |h: f64, r: f64| (t - h).hypot((rho - r).max(0.0));
        side_d.min(cap(h0, r0)).min(cap(h1, r1))
    }
}

/// Smallest signed distance from the segment `a b` to the solid (mm): the signed distance of a
/// convex solid is convex along a line, so a golden-section search finds it, to a bracket of
/// `tolerance` mm along the segment.
pub fn segment_section(a: &Point3<f64>, b: &Point3<f64>, solid: &PlacedSection, tolerance: f64) -> f64 {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let d = b - a;
    let length = d.norm();
    let f = |s: f64| solid.signed_distance(&(a + d * s));
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut x1 = hi - INV_PHI * (hi - lo);
    let mut x2 = lo + INV_PHI * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while (hi - lo) * length > tolerance {
        if f1 <= f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - INV_PHI * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + INV_PHI * (hi - lo);
            f2 = f(x2);
        }
    }
    f1.min(f2).min(f(0.0)).min(f(1.0))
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
    [Point3::from(a.coords.inf(&b.coords) - g), Point3::from(a.coords.sup(&b.coords) + g)]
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
        assert!((segment_segment(&p(-1.0, 0.0, 0.0), &p(1.0, 0.0, 0.0), &p(0.0, -1.0, 3.0), &p(0.0, 1.0, 3.0)).0 - 3.0).abs() < 1e-12);
        assert!((segment_segment(&p(0.0, 0.0, 0.0), &p(2.0, 0.0, 0.0), &p(1.0, 2.0, 0.0), &p(3.0, 2.0, 0.0)).0 - 2.0).abs() < 1e-12);
        assert!(segment_segment(&p(0.0, 0.0, 0.0), &p(1.0, 0.0, 0.0), &p(1.0, 0.0, 0.0), &p(1.0, 5.0, 0.0)).0 < 1e-12);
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
        let cone = PlacedSection {
            tip: p(0.0, 0.0, 0.0),
            up: Vector3::z(),
            section: Section {
                h0: 0.0,
                h1: 10.0,
                r0: 0.0,
                r1: 10.0,
            },
        };
        // Beside the tip, on the side's normal: distance x / sqrt(2).
        assert!((cone.signed_distance(&p(4.0, 0.0, 0.0)) - 4.0 / 2f64.sqrt()).abs() < 1e-12);
        // Above the cap, below the tip, inside (nearest the side).
        assert!((cone.signed_distance(&p(3.0, 0.0, 12.0)) - 2.0).abs() < 1e-12);
        assert!((cone.signed_distance(&p(0.0, 3.0, -4.0)) - 5.0).abs() < 1e-12);
        assert!((cone.signed_distance(&p(0.0, 0.0, 8.0)) + 2.0).abs() < 1e-12, "cap is 2 away");
        assert!((cone.signed_distance(&p(0.0, 0.0, 3.0)) + 3.0 / 2f64.sqrt()).abs() < 1e-12);
        // A horizontal segment at height 5 passing the axis at distance 8 clears the cone's
        // radius 5 there by (8 - 5) / sqrt(2); one through the axis is 5/sqrt(2) deep.
        let d = segment_section(&p(-20.0, 8.0, 5.0), &p(20.0, 8.0, 5.0), &cone, 1e-6);
        assert!((d - 3.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        let d = segment_section(&p(-20.0, 0.0, 5.0), &p(20.0, 0.0, 5.0), &cone, 1e-6);
        assert!((d + 5.0 / 2f64.sqrt()).abs() < 1e-6, "{d}");
        let g = box_gap(&[p(0.0, 0.0, 0.0), p(1.0, 1.0, 1.0)], &[p(4.0, 5.0, 0.5), p(6.0, 6.0, 2.0)]);
        assert!((g - 5.0).abs() < 1e-12);
    }
}
