//! The tube as a smooth implicit surface: a smooth union of round cones (tapered capsules), one
//! per skeleton segment, plus a plain union with a straight cylinder past every opening (cut off
//! later, so each opening is an exact plane section of a straight tube).

use super::skeleton::Skeleton;
use nalgebra::{Point3, Vector3};

/// The value of the field far from every part (outside).
pub(crate) const FAR: f64 = 1e30;

/// The convex hull of two spheres; its exact signed distance is C1 (Quilez's round cone).
#[derive(Debug, Clone)]
pub(crate) struct RoundCone {
    a: Point3<f64>,
    ba: Vector3<f64>,
    r1: f64,
    r2: f64,
    l2: f64,
    a2: f64,
    /// Bounding box of the solid itself.
    core: (Point3<f64>, Point3<f64>),
    /// Bounding box, grown by the distance within which the field value matters.
    pub lo: Point3<f64>,
    pub hi: Point3<f64>,
    /// Smoothly blended with the others (segments), or hard-unioned (extensions).
    pub smooth: bool,
}

impl RoundCone {
    fn new(a: Point3<f64>, b: Point3<f64>, r1: f64, r2: f64, reach: f64, smooth: bool) -> Self {
        let ba = b - a;
        let l2 = ba.norm_squared();
        let rr = r1 - r2;
        let r = r1.max(r2);
        let core_lo = Point3::from(a.coords.inf(&b.coords).add_scalar(-r));
        let core_hi = Point3::from(a.coords.sup(&b.coords).add_scalar(r));
        let lo = core_lo.map(|x| x - reach);
        let hi = core_hi.map(|x| x + reach);
        RoundCone {
            a,
            ba,
            r1,
            r2,
            l2,
            a2: l2 - rr * rr,
            core: (core_lo, core_hi),
            lo,
            hi,
            smooth,
        }
    }

    pub fn core_bounds(&self) -> (Point3<f64>, Point3<f64>) {
        self.core
    }

    fn contains(&self, p: &Point3<f64>) -> bool {
        (0..3).all(|i| p[i] >= self.lo[i] && p[i] <= self.hi[i])
    }

    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        let pa = p - self.a;
        let y = pa.dot(&self.ba);
        let z = y - self.l2;
        let x2 = (pa * self.l2 - self.ba * y).norm_squared();
        let y2 = y * y * self.l2;
        let z2 = z * z * self.l2;
        let rr = self.r1 - self.r2;
        let k = rr.signum() * rr * rr * x2;
        let il2 = 1.0 / self.l2;
        if z.signum() * self.a2 * z2 > k {
            return (x2 + z2).sqrt() * il2 - self.r2;
        }
        if y.signum() * self.a2 * y2 < k {
            return (x2 + y2).sqrt() * il2 - self.r1;
        }
        ((x2 * self.a2 * il2).sqrt() + y * rr) * il2 - self.r1
    }
}

/// Polynomial smooth minimum: equals min(a, b) when |a - b| >= k, rounds the crease within k.
pub(crate) fn smooth_min(a: f64, b: f64, k: f64) -> f64 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// The implicit tube: negative inside, positive outside, zero on the surface.
#[derive(Debug, Clone)]
pub(crate) struct TubeField {
    pub parts: Vec<RoundCone>,
    /// Blend width of the smooth union (mm).
    pub blend: f64,
}

impl TubeField {
    /// `reach`: how far from the surface values must be exact; `extension`: length past each opening.
    pub fn new(skeleton: &Skeleton, blend: f64, reach: f64, extension: f64) -> Self {
        let nodes = skeleton.nodes();
        let mut parts: Vec<RoundCone> = skeleton
            .segments()
            .map(|(p, c)| {
                let (a, b) = (nodes[p], nodes[c]);
                RoundCone::new(a.position, b.position, a.radius, b.radius, reach + blend, true)
            })
            .collect();
        for end in skeleton.ends() {
            let far = end.center + end.direction * (extension + end.radius);
            parts.push(RoundCone::new(end.center, far, end.radius, end.radius, reach, false));
        }
        TubeField { parts, blend }
    }

    /// Folds one part into the running value, in the same order everywhere (determinism).
    pub fn combine(&self, acc: f64, part: &RoundCone, p: &Point3<f64>) -> f64 {
        let d = part.distance(p);
        if part.smooth {
            smooth_min(acc, d, self.blend)
        } else {
            acc.min(d)
        }
    }

    pub fn value(&self, p: &Point3<f64>) -> f64 {
        self.parts
            .iter()
            .filter(|c| c.contains(p))
            .fold(FAR, |acc, c| self.combine(acc, c, p))
    }

    /// Forward-difference gradient with step `h`, given the value `f` at `p`.
    fn gradient(&self, p: &Point3<f64>, f: f64, h: f64) -> Vector3<f64> {
        Vector3::from_fn(|i, _| {
            let mut q = *p;
            q[i] += h;
            (self.value(&q) - f) / h
        })
    }

    /// Newton steps onto the surface along the gradient, optionally within a plane (normal `n`);
    /// `h` is the mesh edge length: it scales the tolerance and the gradient step, and no step
    /// moves further than `h` (the surface is always that close to the mesh).
    pub fn project(&self, p: Point3<f64>, h: f64, plane_normal: Option<&Vector3<f64>>) -> Point3<f64> {
        let mut q = p;
        for _ in 0..4 {
            let f = self.value(&q);
            if f.abs() < 1e-6 * h || f.abs() >= FAR * 0.5 {
                break;
            }
            let mut g = self.gradient(&q, f, 1e-4 * h);
            if let Some(n) = plane_normal {
                g -= n * g.dot(n);
            }
            let g2 = g.norm_squared();
            if g2.is_nan() || g2 <= 1e-12 {
                break;
            }
            let step = g * (f / g2);
            q -= if step.norm() > h {
                step * (h / step.norm())
            } else {
                step
            };
        }
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_cone_distance_is_exact_on_simple_cases() {
        let c = RoundCone::new(Point3::origin(), Point3::new(0.0, 0.0, 10.0), 2.0, 1.0, 1.0, true);
        // Beyond the ends: distance to the end spheres.
        assert!((c.distance(&Point3::new(0.0, 0.0, -5.0)) - 3.0).abs() < 1e-12);
        assert!((c.distance(&Point3::new(0.0, 0.0, 14.0)) - 3.0).abs() < 1e-12);
        // On the axis, inside: negative.
        assert!(c.distance(&Point3::new(0.0, 0.0, 5.0)) < 0.0);
        // Equal radii: a capsule, distance to the axis minus the radius.
        let cyl = RoundCone::new(Point3::origin(), Point3::new(0.0, 0.0, 10.0), 2.0, 2.0, 1.0, true);
        assert!((cyl.distance(&Point3::new(5.0, 0.0, 4.0)) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn smooth_min_is_min_far_apart_and_below_min_near() {
        assert_eq!(smooth_min(1.0, 5.0, 2.0), 1.0);
        assert!(smooth_min(1.0, 1.0, 2.0) < 1.0);
        assert!((smooth_min(1.0, 1.0, 2.0) - 0.5).abs() < 1e-12);
    }
}
