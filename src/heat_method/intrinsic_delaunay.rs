//! The intrinsic Delaunay triangulation (Bobenko & Springborn 2007; Sharp, Soliman, Crane 2019):
//! edge flips on edge *lengths*, leaving the vertices and the surface's metric untouched, until every
//! interior edge is locally Delaunay (its two opposite angles sum to at most pi). Its cotan Laplacian
//! has no negative weights, so the heat and Poisson steps keep a maximum principle on meshes with
//! obtuse or sliver triangles, where the mesh's own Laplacian does not.
//!
//! The triangulation is a Delta-complex: after flips two triangles may share more than one edge and
//! an edge may join a vertex to itself, so every step works on half-edge slots, never on vertex
//! pairs.

use super::operators::Operators;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use nalgebra::Point3;

/// An edge is flipped when its opposite cotangents sum below `-FLIP_TOLERANCE` (dimensionless), so
/// rounding never flips an edge back and forth.
const FLIP_TOLERANCE: f64 = 1e-10;
/// Flips per triangle after which the algorithm is deemed stuck (it terminates in exact arithmetic;
/// meshes in practice need well under one flip per triangle).
const MAX_FLIPS_PER_TRIANGLE: usize = 64;
const NO_TWIN: u32 = u32::MAX;

/// A triangulation of the mesh's vertices by edge lengths. Half-edge `3 t + k` runs from corner
/// `k` to corner `k + 1` of triangle `t`, with length `lengths[t][k]`.
#[derive(Debug, Clone)]
pub struct IntrinsicTriangulation {
    triangles: Vec<[u32; 3]>,
    lengths: Vec<[f64; 3]>,
    twin: Vec<u32>,
    flips: usize,
}

impl IntrinsicTriangulation {
    /// Flips the mesh's triangulation to the intrinsic Delaunay one. Boundary edges never flip.
    pub fn delaunay(mesh: &Mesh) -> Result<Self> {
        let mut tri = Self::of_mesh(mesh);
        tri.flip_to_delaunay()?;
        Ok(tri)
    }

    fn of_mesh(mesh: &Mesh) -> Self {
        let p = mesh.positions();
        let triangles = mesh.triangles().to_vec();
        let lengths = triangles
            .iter()
            .map(|t| [0, 1, 2].map(|k| (p[t[(k + 1) % 3] as usize] - p[t[k] as usize]).norm()))
            .collect();
        // Side k of triangle t is mesh edge `triangle_edges[t][k]`: the second side seen on an edge
        // is the first one's twin (a manifold edge has at most two).
        let mut first_side = vec![NO_TWIN; mesh.topology().edges().len()];
        let mut twin = vec![NO_TWIN; 3 * triangles.len()];
        for (t, sides) in mesh.topology().triangle_edges().iter().enumerate() {
            for (k, &e) in sides.iter().enumerate() {
                let h = (3 * t + k) as u32;
                match first_side[e as usize] {
                    NO_TWIN => first_side[e as usize] = h,
                    g => {
                        twin[h as usize] = g;
                        twin[g as usize] = h;
                    }
                }
            }
        }
        IntrinsicTriangulation {
            triangles,
            lengths,
            twin,
            flips: 0,
        }
    }

    /// Number of edge flips the Delaunay triangulation took.
    pub fn flips(&self) -> usize {
        self.flips
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    fn length(&self, h: usize) -> f64 {
        self.lengths[h / 3][h % 3]
    }

    /// Cotangent of the angle opposite half-edge `h` in its triangle.
    fn opposite_cot(&self, h: usize) -> f64 {
        let [a, b, c] = self.lengths[h / 3];
        let opposite = self.length(h);
        (a * a + b * b + c * c - 2.0 * opposite * opposite) / (4.0 * area(a, b, c))
    }

    /// Whether the interior edge of half-edge `h` is locally Delaunay.
    fn is_delaunay(&self, h: usize) -> bool {
        let g = self.twin[h] as usize;
        self.opposite_cot(h) + self.opposite_cot(g) >= -FLIP_TOLERANCE
    }

    fn flip_to_delaunay(&mut self) -> Result<()> {
        let n = self.twin.len();
        let key = |twin: &[u32], h: usize| (twin[h] != NO_TWIN).then(|| h.min(twin[h] as usize));
        let mut queued = vec![false; n];
        let mut stack: Vec<usize> = (0..n).filter(|&h| key(&self.twin, h) == Some(h)).collect();
        stack.iter().for_each(|&h| queued[h] = true);
        let limit = MAX_FLIPS_PER_TRIANGLE * self.triangles.len() + 1000;
        while let Some(h) = stack.pop() {
            queued[h] = false;
            if self.twin[h] == NO_TWIN || self.is_delaunay(h) {
                continue;
            }
            // The flip rewrites both triangles, new edge at side 0 of each.
            let (t, s) = (h / 3, self.twin[h] as usize / 3);
            if !self.flip(h) {
                continue;
            }
            self.flips += 1;
            if self.flips > limit {
                return Err(Error::SolverFailed(format!(
                    "the intrinsic Delaunay flips did not settle after {limit} flips on {} triangles",
                    self.triangles.len()
                )));
            }
            for outer in [3 * t + 1, 3 * t + 2, 3 * s + 1, 3 * s + 2] {
                if let Some(k) = key(&self.twin, outer) {
                    if !queued[k] {
                        queued[k] = true;
                        stack.push(k);
                    }
                }
            }
        }
        Ok(())
    }

    /// Flips the edge of half-edge `h` (triangles `a b c` and `b a d`) into `c d`: triangle `t` of
    /// `h` becomes `d c a`, the twin's triangle `s` becomes `c d b`, each with the new edge at side
    /// 0. Refuses (returns false) when the quad `a d b c` is not strictly convex, or the two sides are
    /// one triangle.
    fn flip(&mut self, h: usize) -> bool {
        let g = self.twin[h] as usize;
        let (t, k, s, j) = (h / 3, h % 3, g / 3, g % 3);
        if t == s {
            return false;
        }
        let slot = |f: usize, i: usize| 3 * f + (i % 3);
        let (h_bc, h_ca, g_ad, g_db) = (slot(t, k + 1), slot(t, k + 2), slot(s, j + 1), slot(s, j + 2));
        let [a, b, c] = [0, 1, 2].map(|i| self.triangles[t][(k + i) % 3]);
        let d = self.triangles[s][(j + 2) % 3];
        let (l_ab, l_bc, l_ca) = (self.length(h), self.length(h_bc), self.length(h_ca));
        let (l_ad, l_db) = (self.length(g_ad), self.length(g_db));
        // Lay the quad out with a at the origin and b on +x, c above and d below the axis.
        let x_c = (l_ab * l_ab + l_ca * l_ca - l_bc * l_bc) / (2.0 * l_ab);
        let y_c = 2.0 * area(l_ab, l_bc, l_ca) / l_ab;
        let x_d = (l_ab * l_ab + l_ad * l_ad - l_db * l_db) / (2.0 * l_ab);
        let y_d = 2.0 * area(l_ab, l_db, l_ad) / l_ab;
        // The new diagonal must cross the old one strictly inside it.
        let crossing = x_c + (x_d - x_c) * y_c / (y_c + y_d);
        let l_cd = (x_c - x_d).hypot(y_c + y_d);
        let new_triangles_have_area = area(l_cd, l_ca, l_ad) > 0.0 && area(l_cd, l_db, l_bc) > 0.0;
        if !(crossing > 0.0 && crossing < l_ab && l_cd.is_finite() && new_triangles_have_area) {
            return false;
        }
        let outer_twins = [h_ca, g_ad, g_db, h_bc].map(|x| self.twin[x]);
        let new_slots = [slot(t, 1), slot(t, 2), slot(s, 1), slot(s, 2)];
        let moved = |x: u32| match [h_ca, g_ad, g_db, h_bc].iter().position(|&o| o == x as usize) {
            Some(i) => new_slots[i] as u32,
            None => x,
        };
        self.triangles[t] = [d, c, a];
        self.lengths[t] = [l_cd, l_ca, l_ad];
        self.triangles[s] = [c, d, b];
        self.lengths[s] = [l_cd, l_db, l_bc];
        self.twin[slot(t, 0)] = slot(s, 0) as u32;
        self.twin[slot(s, 0)] = slot(t, 0) as u32;
        for (&new, &old_twin) in new_slots.iter().zip(&outer_twins) {
            self.twin[new] = match old_twin {
                NO_TWIN => NO_TWIN,
                x => moved(x),
            };
        }
        for &new in &new_slots {
            if self.twin[new] != NO_TWIN {
                let other = self.twin[new] as usize;
                self.twin[other] = new as u32;
            }
        }
        true
    }

    /// Each triangle laid out in its own plane (corner 0 at the origin, corner 1 on +x), for the
    /// per-face gradient and divergence.
    pub fn layouts(&self) -> impl Iterator<Item = [Point3<f64>; 3]> + '_ {
        self.lengths.iter().map(|&[l01, l12, l20]| {
            let x = (l01 * l01 + l20 * l20 - l12 * l12) / (2.0 * l01);
            let y = 2.0 * area(l01, l12, l20) / l01;
            [Point3::origin(), Point3::new(l01, 0.0, 0.0), Point3::new(x, y, 0.0)]
        })
    }

    /// The cotan Laplacian and lumped masses of the triangulation, one weight per vertex pair (edges
    /// that join the same pair after flips are merged, edges from a vertex to itself dropped).
    pub fn operators(&self, n_vertices: usize) -> Result<Operators> {
        let mut weighted = Vec::with_capacity(self.twin.len());
        let mut mass = vec![0.0; n_vertices];
        for (t, tri) in self.triangles.iter().enumerate() {
            let [a, b, c] = self.lengths[t];
            let double_area = 2.0 * area(a, b, c);
            if !(double_area.is_finite() && double_area > 0.0) {
                return Err(Error::InvalidMesh(format!(
                    "intrinsic triangle {t} (vertices {tri:?}) has no area"
                )));
            }
            for k in 0..3 {
                let (u, v) = (tri[k], tri[(k + 1) % 3]);
                if u != v {
                    weighted.push(([u.min(v), u.max(v)], 0.5 * self.opposite_cot(3 * t + k)));
                }
                mass[tri[k] as usize] += double_area / 6.0;
            }
        }
        weighted.sort_by_key(|&(pair, _)| pair);
        let mut edges: Vec<[u32; 2]> = Vec::new();
        let mut cotan_weights: Vec<f64> = Vec::new();
        for (pair, w) in weighted {
            match (edges.last(), cotan_weights.last_mut()) {
                (Some(&last), Some(total)) if last == pair => *total += w,
                _ => {
                    edges.push(pair);
                    cotan_weights.push(w);
                }
            }
        }
        Ok(Operators {
            edges,
            cotan_weights,
            mass,
        })
    }
}

/// Triangle area from its side lengths by Kahan's stable form of Heron's formula; 0 when the
/// lengths violate the triangle inequality.
fn area(a: f64, b: f64, c: f64) -> f64 {
    let mut s = [a, b, c];
    s.sort_by(|x, y| y.total_cmp(x));
    let [a, b, c] = s;
    let product = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    0.25 * product.max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat_method::analytic;

    fn all_delaunay(tri: &IntrinsicTriangulation) -> bool {
        (0..tri.twin.len()).all(|h| tri.twin[h] == NO_TWIN || tri.is_delaunay(h))
    }

    fn twins_are_consistent(tri: &IntrinsicTriangulation) -> bool {
        (0..tri.twin.len()).all(|h| {
            let g = tri.twin[h];
            g == NO_TWIN || {
                let g = g as usize;
                let ends = |x: usize| (tri.triangles[x / 3][x % 3], tri.triangles[x / 3][(x + 1) % 3]);
                let ((a, b), (c, d)) = (ends(h), ends(g));
                tri.twin[g] as usize == h && (a, b) == (d, c) && tri.length(h) == tri.length(g)
            }
        })
    }

    #[test]
    fn the_long_diagonal_of_a_thin_rhombus_flips_to_the_short_one() {
        // Rhombus with diagonals 4 (along x) and 1: split along the long one, both apex angles are
        // obtuse.
        let p = vec![
            Point3::new(-2.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(0.0, 0.5, 0.0),
            Point3::new(0.0, -0.5, 0.0),
        ];
        let mesh = Mesh::from_triangles(p, &[[0, 1, 2], [1, 0, 3]]).unwrap();
        let tri = IntrinsicTriangulation::delaunay(&mesh).unwrap();
        assert_eq!(tri.flips(), 1);
        assert!(all_delaunay(&tri) && twins_are_consistent(&tri));
        let ops = tri.operators(4).unwrap();
        assert!(ops.edges.contains(&[2, 3]) && !ops.edges.contains(&[0, 1]));
        // The new diagonal (length 1) sees the angle 2 atan(1/4) at both far corners.
        let e = ops.edges.iter().position(|&e| e == [2, 3]).unwrap();
        let cot = 1.0 / (2.0 * 0.25f64.atan()).tan();
        assert!((ops.cotan_weights[e] - cot).abs() < 1e-12, "{}", ops.cotan_weights[e]);
        assert!((ops.mass.iter().sum::<f64>() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_sheared_sheet_becomes_delaunay_with_non_negative_weights_and_the_same_metric() {
        let a = analytic::sheared_sheet(1.0, 1.0, 0.1, 2.5).unwrap();
        let mesh_ops = Operators::new(&a.mesh).unwrap();
        assert!(
            mesh_ops.cotan_weights.iter().any(|&w| w < -0.1),
            "the mesh must have obtuse slivers"
        );
        let tri = IntrinsicTriangulation::delaunay(&a.mesh).unwrap();
        assert!(tri.flips() > a.mesh.n_triangles() / 4, "{} flips", tri.flips());
        assert!(all_delaunay(&tri) && twins_are_consistent(&tri));
        let ops = tri.operators(a.mesh.n_vertices()).unwrap();
        // Boundary edges never flip and may still face an obtuse angle; every other weight is >= 0.
        let boundary: Vec<[u32; 2]> = (0..tri.twin.len())
            .filter(|&h| tri.twin[h] == NO_TWIN)
            .map(|h| {
                let (u, v) = (tri.triangles[h / 3][h % 3], tri.triangles[h / 3][(h + 1) % 3]);
                [u.min(v), u.max(v)]
            })
            .collect();
        for (pair, &w) in ops.edges.iter().zip(&ops.cotan_weights) {
            assert!(w >= -1e-9 || boundary.contains(pair), "edge {pair:?}: weight {w}");
        }
        // Flips keep the metric: the total area and every vertex's angle sum stay as they were.
        let total: f64 = ops.mass.iter().sum();
        assert!((total - a.mesh.area()).abs() < 1e-9 * total);
        let mut angle_sum = vec![0.0; a.mesh.n_vertices()];
        for (t, tri_v) in tri.triangles.iter().enumerate() {
            let [l0, l1, l2] = tri.lengths[t];
            for (k, opp) in [(0, l1), (1, l2), (2, l0)] {
                let (u, v) = ([l0, l1, l2][(k + 2) % 3], [l0, l1, l2][k]);
                angle_sum[tri_v[k] as usize] += ((u * u + v * v - opp * opp) / (2.0 * u * v)).clamp(-1.0, 1.0).acos();
            }
        }
        let mut extrinsic = vec![0.0; a.mesh.n_vertices()];
        for (t, tri_v) in a.mesh.triangles().iter().enumerate() {
            let p = a.mesh.triangle_points(t);
            for k in 0..3 {
                let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                extrinsic[tri_v[k] as usize] += u.angle(&v);
            }
        }
        for (x, y) in angle_sum.iter().zip(&extrinsic) {
            assert!((x - y).abs() < 1e-9, "angle sum {x} vs {y}");
        }
    }

    #[test]
    fn crumpled_sheets_flip_to_delaunay_and_keep_their_metric() {
        // A sheared grid crumpled by large pseudo-random heights: sharp, non-developable vertices
        // where flips pile up (and can make two triangles share two edges).
        for seed in 0..6u64 {
            let base = analytic::sheared_sheet(1.0, 1.0, 0.125, 1.5 + seed as f64 * 0.4).unwrap();
            let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
            let mut random = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            };
            let crumpled: Vec<Point3<f64>> = base
                .mesh
                .positions()
                .iter()
                .map(|p| Point3::new(p.x, p.y, 0.4 * random()))
                .collect();
            let mesh = Mesh::from_triangles(crumpled, base.mesh.triangles()).unwrap();
            let tri = IntrinsicTriangulation::delaunay(&mesh).unwrap();
            assert!(tri.flips() > 0, "seed {seed}");
            assert!(all_delaunay(&tri) && twins_are_consistent(&tri), "seed {seed}");
            let ops = tri.operators(mesh.n_vertices()).unwrap();
            let total: f64 = ops.mass.iter().sum();
            assert!(
                (total - mesh.area()).abs() < 1e-9 * total,
                "seed {seed}: area {total} vs {}",
                mesh.area()
            );
        }
    }

    #[test]
    fn a_delaunay_mesh_keeps_its_own_laplacian() {
        // The same rhombus split along its short diagonal: already Delaunay.
        let p = vec![
            Point3::new(-2.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(0.0, 0.5, 0.0),
            Point3::new(0.0, -0.5, 0.0),
        ];
        let mesh = Mesh::from_triangles(p, &[[2, 3, 1], [3, 2, 0]]).unwrap();
        let tri = IntrinsicTriangulation::delaunay(&mesh).unwrap();
        assert_eq!(tri.flips(), 0);
        let (ops, mesh_ops) = (tri.operators(4).unwrap(), Operators::new(&mesh).unwrap());
        assert_eq!(ops.edges, mesh_ops.edges);
        for (x, y) in ops.cotan_weights.iter().zip(&mesh_ops.cotan_weights) {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
        for (x, y) in ops.mass.iter().zip(&mesh_ops.mass) {
            assert!((x - y).abs() < 1e-12, "{x} vs {y}");
        }
    }
}
