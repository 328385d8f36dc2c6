//! Curve geometry: points from the crossed edges, duplicate removal, length, area vector and the
//! area centroid (the paper's curve centre).

use super::marching::{Chain, LevelSet};
use super::Curve;
use nalgebra::{Point3, Vector3};

/// The curve of a chain, or `None` when it collapses to fewer than 3 (closed) or 2 (open) points.
pub(super) fn build(set: &LevelSet, chain: &Chain) -> Option<Curve> {
    let positions = set.mesh.positions();
    let edges = set.mesh.topology().edges();
    let merge = set.merge_distance;
    let k = chain.level;
    let mut curve = Curve {
        points: Vec::with_capacity(chain.edges.len()),
        edges: Vec::with_capacity(chain.edges.len()),
        params: Vec::with_capacity(chain.edges.len()),
        closed: chain.closed,
        level_index: k as u32,
        level: set.levels[k],
        length: 0.0,
        centre: Point3::origin(),
    };
    for &e in &chain.edges {
        let [a, b] = edges[e as usize];
        let t = set.param(e, k);
        let (pa, pb) = (positions[a as usize], positions[b as usize]);
        let p = pa + (pb - pa) * t;
        if curve.points.last().is_some_and(|q| (p - q).norm() <= merge) {
            continue;
        }
        curve.points.push(p);
        curve.edges.push(e);
        curve.params.push(t);
    }
    if curve.closed
        && curve.points.len() > 1
        && (curve.points[0] - curve.points[curve.points.len() - 1]).norm() <= merge
    {
        curve.points.pop();
        curve.edges.pop();
        curve.params.pop();
    }
    if curve.points.len() < if curve.closed { 3 } else { 2 } {
        return None;
    }
    curve.length = curve.polyline_length();
    curve.centre = curve.area_centroid();
    Some(curve)
}

impl Curve {
    /// Segments of the polyline as point pairs, including the closing one when closed.
    pub fn segments(&self) -> impl Iterator<Item = (Point3<f64>, Point3<f64>)> + '_ {
        let n = self.points.len();
        let m = if self.closed { n } else { n.saturating_sub(1) };
        (0..m).map(move |i| (self.points[i], self.points[(i + 1) % n]))
    }

    pub fn polyline_length(&self) -> f64 {
        self.segments().map(|(p, q)| (q - p).norm()).sum()
    }

    /// Vector area of the loop (independent of the reference point for a closed loop): its direction
    /// is the loop's normal by the right-hand rule, its norm the area of the projection.
    pub fn area_vector(&self) -> Vector3<f64> {
        let m = self.vertex_mean();
        self.segments()
            .map(|(p, q)| 0.5 * (p - m).cross(&(q - m)))
            .fold(Vector3::zeros(), |s, a| s + a)
    }

    fn vertex_mean(&self) -> Point3<f64> {
        let sum = self.points.iter().fold(Vector3::zeros(), |s, p| s + p.coords);
        Point3::from(sum / self.points.len().max(1) as f64)
    }

    /// Area centroid of the loop projected on its mean plane (fan triangles weighted by their signed
    /// area along the loop normal); the length-weighted centroid for an open or degenerate curve.
    pub fn area_centroid(&self) -> Point3<f64> {
        let m = self.vertex_mean();
        if self.closed {
            let normal = self.area_vector();
            let norm = normal.norm();
            if norm > 0.0 {
                let n = normal / norm;
                let (mut weight, mut sum) = (0.0, Vector3::zeros());
                for (p, q) in self.segments() {
                    let w = (p - m).cross(&(q - m)).dot(&n);
                    weight += w;
                    sum += w * (m.coords + p.coords + q.coords) / 3.0;
                }
                if weight.abs() > f64::EPSILON * norm {
                    return Point3::from(sum / weight);
                }
            }
        }
        let (mut length, mut sum) = (0.0, Vector3::zeros());
        for (p, q) in self.segments() {
            let l = (q - p).norm();
            length += l;
            sum += l * (p.coords + q.coords) / 2.0;
        }
        if length > 0.0 {
            Point3::from(sum / length)
        } else {
            m
        }
    }
}
