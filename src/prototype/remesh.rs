//! Isotropic clean-up of the contoured surface: short-edge collapses (link condition, so the
//! surface stays manifold), valence-improving edge flips, tangential relaxation with projection
//! back onto the implicit surface. Marching tetrahedra leaves slivers; this makes the triangles
//! near-equilateral at the target edge length.

use super::implicit::TubeField;
use crate::error::{Error, Result};
use nalgebra::{Point3, Vector3};

/// Collapse edges shorter than this fraction of the target length (Botsch & Kobbelt 2004)...
const SHORT: f64 = 0.8;
/// ... unless an edge of the result would be longer than this fraction; split longer edges.
const LONG: f64 = 4.0 / 3.0;
/// A split must leave both halves shorter than this fraction of the edge.
const SPLIT_PROGRESS: f64 = 0.9;
/// Triangles with a corner below this (degrees) lose their shortest edge in the final clean-up.
const NEEDLE_DEG: f64 = 20.0;
/// Moved triangles may turn at most this far (cosine) in a collapse or flip.
const MIN_NORMAL_COS: f64 = 0.3;

/// A triangle mesh under edit: dead triangles are kept (indices stay stable) and skipped.
pub(crate) struct EditMesh {
    pub positions: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
    pub alive: Vec<bool>,
    /// Live triangles around each vertex.
    pub around: Vec<Vec<u32>>,
    /// Vertices that must not move off their plane (boundary of a cut), with the plane's normal.
    pub pinned: Vec<Option<usize>>,
}

impl EditMesh {
    pub fn new(positions: Vec<Point3<f64>>, triangles: Vec<[u32; 3]>) -> Self {
        let mut around = vec![Vec::new(); positions.len()];
        for (t, tri) in triangles.iter().enumerate() {
            for &v in tri {
                around[v as usize].push(t as u32);
            }
        }
        EditMesh {
            pinned: vec![None; positions.len()],
            alive: vec![true; triangles.len()],
            positions,
            triangles,
            around,
        }
    }

    /// Pins the vertices that lie on a cut plane and on the boundary, to that plane.
    pub fn pin_boundary(&mut self, on_plane: &[Option<usize>]) {
        for v in 0..self.positions.len() as u32 {
            let Some(end) = on_plane.get(v as usize).copied().flatten() else {
                continue;
            };
            let boundary = self.neighbours(v).iter().any(|&w| self.edge_triangles(v, w).len() == 1);
            if boundary {
                self.pinned[v as usize] = Some(end);
            }
        }
    }

    fn normal(&self, tri: [u32; 3]) -> Vector3<f64> {
        let [a, b, c] = tri.map(|v| self.positions[v as usize]);
        (b - a).cross(&(c - a))
    }

    /// Neighbour vertices of `v`, sorted.
    pub fn neighbours(&self, v: u32) -> Vec<u32> {
        let mut n: Vec<u32> = self.around[v as usize]
            .iter()
            .flat_map(|&t| self.triangles[t as usize])
            .filter(|&w| w != v)
            .collect();
        n.sort_unstable();
        n.dedup();
        n
    }

    /// The (one or two) live triangles that contain both `a` and `b`; no allocation, this runs
    /// for every edge of every pass.
    fn edge_triangles(&self, a: u32, b: u32) -> EdgeTriangles {
        let mut e = EdgeTriangles { t: [0; 2], n: 0 };
        for &t in &self.around[a as usize] {
            if self.triangles[t as usize].contains(&b) && e.n < 2 {
                e.t[e.n] = t;
                e.n += 1;
            }
        }
        e
    }

    /// Merges `b` into `a` at `target` if that keeps the surface manifold and unfolded. Pinned
    /// (boundary) vertices only merge along their boundary, or absorb an interior neighbour.
    fn try_collapse(&mut self, a: u32, b: u32, target: Point3<f64>, long: f64) -> bool {
        let shared = self.edge_triangles(a, b);
        let on_boundary = match (self.pinned[a as usize], self.pinned[b as usize]) {
            (None, None) | (Some(_), None) => false,
            (Some(x), Some(y)) if x == y && shared.len() == 1 => true,
            _ => return false,
        };
        if shared.len() != if on_boundary { 1 } else { 2 } {
            return false;
        }
        let (na, nb) = (self.neighbours(a), self.neighbours(b));
        let common = na.iter().filter(|v| nb.binary_search(v).is_ok()).count();
        // Link condition: only the opposite vertices may be shared; the result keeps valence >= 4 (3 on the boundary).
        let result_valence = na.len() + nb.len() - common - 2;
        if common != shared.len() || result_valence < if on_boundary { 3 } else { 4 } {
            return false;
        }
        let opposite: Vec<u32> = shared
            .iter()
            .flat_map(|&t| self.triangles[t as usize])
            .filter(|&v| v != a && v != b)
            .collect();
        let fewest = |o: u32| if self.pinned[o as usize].is_some() { 1 } else { 3 };
        if opposite.iter().any(|&o| self.around[o as usize].len() <= fewest(o)) {
            return false;
        }
        for &w in na.iter().chain(nb.iter()) {
            if w != a && w != b && (self.positions[w as usize] - target).norm() > long {
                return false;
            }
        }
        for &v in &[a, b] {
            for &t in &self.around[v as usize] {
                if shared.contains(&t) {
                    continue;
                }
                let old = self.triangles[t as usize];
                let new = old.map(|x| if x == a || x == b { u32::MAX } else { x });
                let [p, q, r] = new.map(|x| {
                    if x == u32::MAX {
                        target
                    } else {
                        self.positions[x as usize]
                    }
                });
                let n_new = (q - p).cross(&(r - p));
                let n_old = self.normal(old);
                if n_new.dot(&n_old) <= MIN_NORMAL_COS * n_new.norm() * n_old.norm() {
                    return false;
                }
            }
        }
        for &t in shared.iter() {
            self.alive[t as usize] = false;
            for v in self.triangles[t as usize] {
                self.around[v as usize].retain(|&x| x != t);
            }
        }
        let moved = std::mem::take(&mut self.around[b as usize]);
        for &t in &moved {
            for x in self.triangles[t as usize].iter_mut() {
                if *x == b {
                    *x = a;
                }
            }
        }
        self.around[a as usize].extend(moved);
        self.around[a as usize].sort_unstable();
        self.positions[a as usize] = target;
        true
    }

    /// Collapses every edge shorter than `SHORT * len`; returns how many.
    pub fn collapse_short_edges(&mut self, len: f64) -> usize {
        let mut count = 0;
        for t in 0..self.triangles.len() {
            for k in 0..3 {
                if !self.alive[t] {
                    break;
                }
                let (a, b) = (self.triangles[t][k], self.triangles[t][(k + 1) % 3]);
                let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
                if (pa - pb).norm() < SHORT * len {
                    let mid = Point3::from((pa.coords + pb.coords) * 0.5);
                    // A boundary vertex stays where it is when it absorbs an interior one.
                    let (keep, gone, target) = match (self.pinned[a as usize], self.pinned[b as usize]) {
                        (Some(_), None) => (a, b, pa),
                        (None, Some(_)) => (b, a, pb),
                        _ => (a.min(b), a.max(b), mid),
                    };
                    if self.try_collapse(keep, gone, target, LONG * len) {
                        count += 1;
                    }
                }
            }
        }
        count
    }

    /// Splits every edge longer than `LONG * len` at its midpoint, projected onto the surface.
    /// Fails when the mesh would grow past `max_triangles` (splits that do not converge).
    pub fn split_long_edges(
        &mut self,
        field: &TubeField,
        len: f64,
        plane_normals: &[Vector3<f64>],
        max_triangles: usize,
    ) -> Result<usize> {
        let mut count = 0;
        let mut t = 0;
        while t < self.triangles.len() {
            if self.triangles.len() > max_triangles {
                return Err(Error::SolverFailed(format!(
                    "the prototype remesh does not converge: splitting long edges grew the mesh past \
                     {max_triangles} triangles (edge length {len} mm); try another resolution"
                )));
            }
            for k in 0..3 {
                if !self.alive[t] {
                    break;
                }
                let (a, b) = (self.triangles[t][k], self.triangles[t][(k + 1) % 3]);
                let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
                let length = (pa - pb).norm();
                if length > LONG * len {
                    let m = self.split_point(a, b, field, len, plane_normals);
                    // Where the surface projection throws the midpoint off, splitting would not
                    // shorten the edge and the pass could go on forever: leave the edge.
                    if (m - pa).norm().max((m - pb).norm()) < SPLIT_PROGRESS * length {
                        self.split(a, b, m);
                        count += 1;
                    }
                }
            }
            t += 1;
        }
        Ok(count)
    }

    /// The midpoint of edge `ab` projected onto the surface (a split boundary edge stays on its
    /// cut plane).
    fn split_point(&self, a: u32, b: u32, field: &TubeField, len: f64, plane_normals: &[Vector3<f64>]) -> Point3<f64> {
        let mid = Point3::from((self.positions[a as usize].coords + self.positions[b as usize].coords) * 0.5);
        field.project(mid, len, self.split_end(a, b).map(|e| &plane_normals[e]))
    }

    /// The cut plane a split of `ab` stays on: both ends pinned to it and `ab` on the boundary.
    fn split_end(&self, a: u32, b: u32) -> Option<usize> {
        match (self.pinned[a as usize], self.pinned[b as usize]) {
            (Some(x), Some(y)) if x == y && self.edge_triangles(a, b).len() == 1 => Some(x),
            _ => None,
        }
    }

    fn split(&mut self, a: u32, b: u32, point: Point3<f64>) {
        let shared = self.edge_triangles(a, b);
        let end = self.split_end(a, b);
        let m = self.positions.len() as u32;
        self.positions.push(point);
        self.pinned.push(end);
        self.around.push(Vec::new());
        for &t in shared.iter() {
            let tri = self.triangles[t as usize];
            let i = (0..3).find(|&i| tri[i] == a || tri[i] == b).unwrap_or(0);
            // Rotate so the edge runs x -> y in this triangle's orientation: [x, y, c].
            let (x, y, c) = if tri[(i + 1) % 3] == a || tri[(i + 1) % 3] == b {
                (tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3])
            } else {
                (tri[(i + 2) % 3], tri[i], tri[(i + 1) % 3])
            };
            let new = self.triangles.len() as u32;
            self.triangles[t as usize] = [x, m, c];
            self.triangles.push([m, y, c]);
            self.alive.push(true);
            self.around[y as usize].retain(|&s| s != t);
            self.around[y as usize].push(new);
            self.around[c as usize].push(new);
            self.around[m as usize].extend([t, new]);
        }
        for v in [a, b, m] {
            self.around[v as usize].sort_unstable();
        }
    }

    /// Flips edges where that brings the four valences closer to 6 (4 on pinned boundary vertices).
    pub fn flip_edges(&mut self) -> usize {
        let mut count = 0;
        for t in 0..self.triangles.len() {
            for k in 0..3 {
                if !self.alive[t] {
                    break;
                }
                let (a, b) = (self.triangles[t][k], self.triangles[t][(k + 1) % 3]);
                // Each interior edge appears in two triangles; visit it once.
                if a < b && self.try_flip(a, b) {
                    count += 1;
                }
            }
        }
        count
    }

    fn ideal_valence(&self, v: u32) -> i64 {
        if self.pinned[v as usize].is_some() {
            4
        } else {
            6
        }
    }

    fn valence(&self, v: u32) -> i64 {
        let n = self.around[v as usize].len() as i64;
        // A boundary vertex has one more neighbour than triangles.
        if self.pinned[v as usize].is_some() {
            n + 1
        } else {
            n
        }
    }

    /// Flips edges whose opposite angles add up to more than pi (a Delaunay mesh: positive cotan
    /// weights for the heat method), then collapses the shortest edge of any remaining needle.
    pub fn make_delaunay(&mut self, len: f64) {
        for _ in 0..10 {
            let mut flipped = 0;
            for t in 0..self.triangles.len() {
                for k in 0..3 {
                    if self.alive[t] {
                        let (a, b) = (self.triangles[t][k], self.triangles[t][(k + 1) % 3]);
                        flipped += usize::from(a < b && self.try_flip_with(a, b, Criterion::Delaunay));
                    }
                }
            }
            if flipped == 0 {
                break;
            }
        }
        for t in 0..self.triangles.len() {
            if !self.alive[t] || min_angle(self, self.triangles[t]) >= NEEDLE_DEG.to_radians() {
                continue;
            }
            let tri = self.triangles[t];
            let k = (0..3)
                .min_by(|&i, &j| {
                    let l =
                        |i: usize| (self.positions[tri[i] as usize] - self.positions[tri[(i + 1) % 3] as usize]).norm();
                    l(i).total_cmp(&l(j))
                })
                .unwrap_or(0);
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            let mid = Point3::from((self.positions[a as usize].coords + self.positions[b as usize].coords) * 0.5);
            let (keep, gone, target) = match (self.pinned[a as usize], self.pinned[b as usize]) {
                (Some(_), None) => (a, b, self.positions[a as usize]),
                (None, Some(_)) => (b, a, self.positions[b as usize]),
                _ => (a.min(b), a.max(b), mid),
            };
            self.try_collapse(keep, gone, target, 2.0 * LONG * len);
        }
    }

    fn try_flip(&mut self, a: u32, b: u32) -> bool {
        self.try_flip_with(a, b, Criterion::Valence)
    }

    fn try_flip_with(&mut self, a: u32, b: u32, criterion: Criterion) -> bool {
        let shared = self.edge_triangles(a, b);
        if shared.len() != 2 {
            return false;
        }
        let (t1, t2) = (shared[0], shared[1]);
        // Orient so t1 runs a -> b.
        let runs = |t: u32, x: u32, y: u32| {
            let tri = self.triangles[t as usize];
            (0..3).any(|i| tri[i] == x && tri[(i + 1) % 3] == y)
        };
        let (t1, t2) = if runs(t1, a, b) { (t1, t2) } else { (t2, t1) };
        let third = |t: u32| {
            self.triangles[t as usize]
                .into_iter()
                .find(|&v| v != a && v != b)
                .unwrap_or(a)
        };
        let (c, d) = (third(t1), third(t2));
        if c == d || self.around[a as usize].len() <= 3 || self.around[b as usize].len() <= 3 {
            return false;
        }
        let better = match criterion {
            Criterion::Valence => {
                let dev = |v: u32, delta: i64| (self.valence(v) + delta - self.ideal_valence(v)).pow(2);
                let before = dev(a, 0) + dev(b, 0) + dev(c, 0) + dev(d, 0);
                let after = dev(a, -1) + dev(b, -1) + dev(c, 1) + dev(d, 1);
                after < before
            }
            Criterion::Delaunay => {
                // The opposite angles sum past pi iff sin(alpha + beta) < 0 (each is below pi).
                let p = |v: u32| self.positions[v as usize];
                let (u1, v1, u2, v2) = (p(a) - p(c), p(b) - p(c), p(a) - p(d), p(b) - p(d));
                let sin_sum = u1.cross(&v1).norm() * u2.dot(&v2) + u1.dot(&v1) * u2.cross(&v2).norm();
                sin_sum < -1e-9 * u1.norm() * v1.norm() * u2.norm() * v2.norm()
            }
        };
        // The flip would duplicate an existing edge c-d (checked last: it is the costly test).
        if !better
            || self.around[c as usize]
                .iter()
                .any(|&t| self.triangles[t as usize].contains(&d))
        {
            return false;
        }
        let (new1, new2) = ([c, a, d], [d, b, c]);
        let (n1, n2) = (self.normal(new1), self.normal(new2));
        let n_old = self.normal(self.triangles[t1 as usize]) + self.normal(self.triangles[t2 as usize]);
        if n1.dot(&n2) <= MIN_NORMAL_COS * n1.norm() * n2.norm()
            || n1.dot(&n_old) <= 0.0
            || n2.dot(&n_old) <= 0.0
            || min_angle(self, new1).min(min_angle(self, new2)) < 0.15
        {
            return false;
        }
        self.triangles[t1 as usize] = new1;
        self.triangles[t2 as usize] = new2;
        self.around[a as usize].retain(|&x| x != t2);
        self.around[b as usize].retain(|&x| x != t1);
        self.around[c as usize].push(t2);
        self.around[d as usize].push(t1);
        self.around[c as usize].sort_unstable();
        self.around[d as usize].sort_unstable();
        true
    }

    /// Moves every free vertex toward its neighbours' centroid within its tangent plane, then back
    /// onto the surface; pinned vertices slide within their cut plane only.
    pub fn relax(&mut self, field: &TubeField, len: f64, plane_normals: &[Vector3<f64>]) {
        let old = self.positions.clone();
        for v in 0..old.len() as u32 {
            if self.around[v as usize].is_empty() {
                continue;
            }
            let nbrs = self.neighbours(v);
            let p = old[v as usize];
            let (target, normal) = match self.pinned[v as usize] {
                Some(end) => {
                    // Along the cut only: the centroid of the two boundary neighbours.
                    let ring: Vec<u32> = nbrs
                        .iter()
                        .copied()
                        .filter(|&w| self.pinned[w as usize] == Some(end))
                        .collect();
                    if ring.len() != 2 {
                        continue;
                    }
                    let c = (old[ring[0] as usize].coords + old[ring[1] as usize].coords) * 0.5;
                    (c, Some(&plane_normals[end]))
                }
                None => (
                    nbrs.iter().map(|&w| old[w as usize].coords).sum::<Vector3<f64>>() / nbrs.len() as f64,
                    None,
                ),
            };
            let n = self.vertex_normal(v);
            let mut step = target - p.coords;
            step -= n * step.dot(&n);
            if let Some(pn) = normal {
                step -= pn * step.dot(pn);
            }
            let moved = field.project(p + step * 0.5, len, normal);
            if self.keeps_orientation(v, moved) {
                self.positions[v as usize] = moved;
            }
        }
    }

    fn vertex_normal(&self, v: u32) -> Vector3<f64> {
        let n: Vector3<f64> = self.around[v as usize]
            .iter()
            .map(|&t| self.normal(self.triangles[t as usize]))
            .sum();
        n.try_normalize(1e-300).unwrap_or_else(Vector3::zeros)
    }

    fn keeps_orientation(&self, v: u32, to: Point3<f64>) -> bool {
        self.around[v as usize].iter().all(|&t| {
            let tri = self.triangles[t as usize];
            let old = self.normal(tri);
            let [a, b, c] = tri.map(|x| if x == v { to } else { self.positions[x as usize] });
            let new = (b - a).cross(&(c - a));
            new.dot(&old) > MIN_NORMAL_COS * new.norm() * old.norm()
        })
    }

    /// The same mesh without dead triangles and unused vertices (faster passes); pins are kept.
    pub fn compacted(&self) -> EditMesh {
        let (map, positions, triangles) = self.renumbered();
        let mut m = EditMesh::new(positions, triangles);
        for (old, &new) in map.iter().enumerate() {
            if new != u32::MAX {
                m.pinned[new as usize] = self.pinned[old];
            }
        }
        m
    }

    /// Live triangles and referenced vertices, renumbered in order of first use.
    pub fn compact(&self) -> (Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let (_, positions, triangles) = self.renumbered();
        (positions, triangles)
    }

    /// Old-to-new vertex map (u32::MAX for unused), positions and triangles.
    fn renumbered(&self) -> (Vec<u32>, Vec<Point3<f64>>, Vec<[u32; 3]>) {
        let mut map = vec![u32::MAX; self.positions.len()];
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for (t, tri) in self.triangles.iter().enumerate() {
            if !self.alive[t] {
                continue;
            }
            triangles.push(tri.map(|v| {
                if map[v as usize] == u32::MAX {
                    map[v as usize] = positions.len() as u32;
                    positions.push(self.positions[v as usize]);
                }
                map[v as usize]
            }));
        }
        (map, positions, triangles)
    }
}

/// The triangles of an edge in a manifold mesh: at most two.
struct EdgeTriangles {
    t: [u32; 2],
    n: usize,
}

impl std::ops::Deref for EdgeTriangles {
    type Target = [u32];
    fn deref(&self) -> &[u32] {
        &self.t[..self.n]
    }
}

#[derive(Clone, Copy)]
enum Criterion {
    Valence,
    Delaunay,
}

/// Smallest corner angle of a triangle, in radians.
fn min_angle(m: &EditMesh, tri: [u32; 3]) -> f64 {
    let p = tri.map(|v| m.positions[v as usize]);
    (0..3)
        .map(|i| {
            let (u, w) = (p[(i + 1) % 3] - p[i], p[(i + 2) % 3] - p[i]);
            u.angle(&w)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prototype::contour::tests::{assert_closed_oriented, column_surface, volume};

    fn worst_angle(m: &EditMesh) -> f64 {
        (0..m.triangles.len())
            .filter(|&t| m.alive[t])
            .map(|t| min_angle(m, m.triangles[t]).to_degrees())
            .fold(180.0, f64::min)
    }

    #[test]
    fn clean_up_keeps_a_closed_sphere_and_removes_slivers() {
        let (field, s) = column_surface(3.0);
        let v0 = volume(&s.positions, &s.triangles);
        let mut m = EditMesh::new(s.positions, s.triangles);
        let before = worst_angle(&m);
        for _ in 0..5 {
            m.split_long_edges(&field, 3.0, &[], usize::MAX).unwrap();
            m.collapse_short_edges(3.0);
            m.flip_edges();
            m.relax(&field, 3.0, &[]);
        }
        m.make_delaunay(3.0);
        let (p, t) = m.compact();
        assert_closed_oriented(&p, &t);
        let after = worst_angle(&m);
        assert!(before < 5.0 && after > 15.0, "worst angle {before} -> {after}");
        assert!((volume(&p, &t) / v0 - 1.0).abs() < 0.01, "the shape is kept");
        // Every vertex back on the implicit surface.
        let off = p.iter().map(|q| field.value(q).abs()).fold(0.0, f64::max);
        assert!(off < 0.05, "max distance from the surface {off}");
    }
}
