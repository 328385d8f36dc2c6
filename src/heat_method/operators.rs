//! The cotan Laplacian and the lumped mass matrix, and the one sparsity pattern every system of the
//! heat method shares (heat step with either boundary condition, Poisson step), so one symbolic
//! Cholesky analysis serves all of them.

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use nalgebra::Point3;

/// Per-edge cotan weights `w_e = (cot a + cot b) / 2` and per-vertex lumped (barycentric) masses.
///
/// The Laplacian is `L = sum_e w_e (e_a - e_b)(e_a - e_b)^T`, positive semi-definite.
#[derive(Debug, Clone)]
pub struct Operators {
    /// The vertex pairs `[a, b]`, `a < b`, that carry a weight: the mesh's edges, or the intrinsic
    /// triangulation's.
    pub edges: Vec<[u32; 2]>,
    /// One weight per edge (negative across obtuse angles).
    pub cotan_weights: Vec<f64>,
    /// One third of the area of the incident triangles, per vertex (0 for unreferenced vertices).
    pub mass: Vec<f64>,
}

impl Operators {
    /// Assembles the weights: `cot = (u . v) / |u x v|` at each corner, barycentric thirds of
    /// `|u x v| / 2` as masses.
    pub fn new(mesh: &Mesh) -> Result<Self> {
        let n_edges = mesh.topology().edges().len();
        let mut cotan_weights = vec![0.0; n_edges];
        let mut mass = vec![0.0; mesh.n_vertices()];
        for (t, tri_edges) in mesh.topology().triangle_edges().iter().enumerate() {
            let p = mesh.triangle_points(t);
            let double_area = mesh.triangle_cross(t).norm();
            if !(double_area.is_finite() && double_area > 0.0) {
                return Err(Error::InvalidMesh(format!(
                    "triangle {t} (face {}) has no area",
                    mesh.triangle_face()[t]
                )));
            }
            // Edge k joins corners k and k + 1; the angle opposite it sits at corner k + 2.
            for k in 0..3 {
                let apex = p[(k + 2) % 3];
                let (u, v) = (p[k] - apex, p[(k + 1) % 3] - apex);
                cotan_weights[tri_edges[k] as usize] += 0.5 * u.dot(&v) / double_area;
            }
            for &v in &mesh.triangles()[t] {
                mass[v as usize] += double_area / 6.0;
            }
        }
        Ok(Operators {
            edges: mesh.topology().edges().to_vec(),
            cotan_weights,
            mass,
        })
    }
}

/// Euclidean edge lengths of the mesh.
pub fn edge_lengths(mesh: &Mesh) -> Vec<f64> {
    let p: &[Point3<f64>] = mesh.positions();
    mesh.topology()
        .edges()
        .iter()
        .map(|&[a, b]| (p[a as usize] - p[b as usize]).norm())
        .collect()
}

/// The lower triangle (diagonal included) of the vertex-adjacency pattern, in CSC order, with the
/// slot of every diagonal entry and every edge entry in the value array.
#[derive(Debug, Clone)]
pub struct Pattern {
    pub symbolic: SymbolicSparseColMat<usize>,
    pub diag_slot: Vec<usize>,
    pub edge_slot: Vec<usize>,
}

impl Pattern {
    pub fn new(n: usize, edges: &[[u32; 2]]) -> Self {
        // Column j holds row j (diagonal) and row b of every edge [j, b] (b > j).
        let mut count = vec![1usize; n];
        for &[a, _] in edges {
            count[a as usize] += 1;
        }
        let mut col_ptr = Vec::with_capacity(n + 1);
        col_ptr.push(0usize);
        for c in &count {
            col_ptr.push(col_ptr[col_ptr.len() - 1] + c);
        }
        let nnz = col_ptr[n];
        let mut row_idx = vec![0usize; nnz];
        let mut fill = col_ptr[..n].to_vec();
        let mut diag_slot = vec![0usize; n];
        for (j, slot) in diag_slot.iter_mut().enumerate() {
            row_idx[fill[j]] = j;
            *slot = fill[j];
            fill[j] += 1;
        }
        // Edges sorted by (a, b) give sorted rows inside each column; sort a copy to not rely on it.
        let mut order: Vec<usize> = (0..edges.len()).collect();
        order.sort_unstable_by_key(|&e| edges[e]);
        let mut edge_slot = vec![0usize; edges.len()];
        for e in order {
            let [a, b] = edges[e];
            let s = fill[a as usize];
            row_idx[s] = b as usize;
            edge_slot[e] = s;
            fill[a as usize] += 1;
        }
        let symbolic = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        Pattern {
            symbolic,
            diag_slot,
            edge_slot,
        }
    }

    pub fn nnz(&self) -> usize {
        self.edge_slot.len() + self.diag_slot.len()
    }

    /// Values of `diag_scale * D + offdiag_scale * L` on the pattern, where `D` is the diagonal of
    /// `diagonal` and `L` the cotan Laplacian: `mass + t L` for the heat step, `L` for Poisson.
    pub fn assemble(&self, diagonal: &[f64], weights: &[f64], edges: &[[u32; 2]], t: f64) -> Vec<f64> {
        let mut values = vec![0.0; self.nnz()];
        for (v, &d) in diagonal.iter().enumerate() {
            values[self.diag_slot[v]] = d;
        }
        for (e, &[a, b]) in edges.iter().enumerate() {
            let w = t * weights[e];
            values[self.edge_slot[e]] = -w;
            values[self.diag_slot[a as usize]] += w;
            values[self.diag_slot[b as usize]] += w;
        }
        values
    }

    /// Turns the rows and columns of `fixed` vertices into identity rows (Dirichlet values, or the
    /// pinned vertex), keeping the pattern so the symbolic analysis stays shared.
    pub fn fix_vertices(&self, values: &mut [f64], fixed: &[bool], edges: &[[u32; 2]]) {
        for (e, &[a, b]) in edges.iter().enumerate() {
            if fixed[a as usize] || fixed[b as usize] {
                values[self.edge_slot[e]] = 0.0;
            }
        }
        for (v, &f) in fixed.iter().enumerate() {
            if f {
                values[self.diag_slot[v]] = 1.0;
            }
        }
    }

    pub fn matrix<'a>(&'a self, values: &'a [f64]) -> SparseColMatRef<'a, usize, f64> {
        SparseColMatRef::new(self.symbolic.as_ref(), values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn square() -> Mesh {
        // Unit square split along its diagonal 0-2.
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(1.0, 1.0, 0.0),
            Point3::new(0.0, 1.0, 0.0),
        ];
        Mesh::from_triangles(p, &[[0, 1, 2], [0, 2, 3]]).unwrap()
    }

    #[test]
    fn cotan_weights_of_a_right_isosceles_split() {
        let mesh = square();
        let ops = Operators::new(&mesh).unwrap();
        let edges = mesh.topology().edges();
        for (e, &[a, b]) in edges.iter().enumerate() {
            // The diagonal sees two right angles (cot 0); each side sees one 45 degree angle.
            let expected = if (a, b) == (0, 2) { 0.0 } else { 0.5 };
            assert!((ops.cotan_weights[e] - expected).abs() < 1e-12, "edge {a}-{b}");
        }
        let total: f64 = ops.mass.iter().sum();
        assert!((total - 1.0).abs() < 1e-12);
        assert!((ops.mass[0] - 1.0 / 3.0).abs() < 1e-12);
        assert!((ops.mass[1] - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn laplacian_annihilates_constants_and_reproduces_linear_functions_inside() {
        // A flat fan around an interior vertex: L x = 0 at the centre for linear x.
        let mut p = vec![Point3::new(0.1, -0.05, 0.0)];
        let k = 7;
        for i in 0..k {
            let a = i as f64 * std::f64::consts::TAU / k as f64 + 0.2 * (i % 2) as f64;
            p.push(Point3::new(a.cos(), (1.0 + 0.3 * (i % 3) as f64) * a.sin(), 0.0));
        }
        let tris: Vec<[u32; 3]> = (0..k as u32).map(|i| [0, 1 + i, 1 + (i + 1) % k as u32]).collect();
        let mesh = Mesh::from_triangles(p.clone(), &tris).unwrap();
        let ops = Operators::new(&mesh).unwrap();
        let pattern = Pattern::new(mesh.n_vertices(), mesh.topology().edges());
        let zeros = vec![0.0; mesh.n_vertices()];
        let vals = pattern.assemble(&zeros, &ops.cotan_weights, mesh.topology().edges(), 1.0);
        let l = pattern.matrix(&vals);
        // Symmetric product with the lower triangle stored: accumulate both halves by hand.
        for f in [
            |q: &Point3<f64>| 1.0 + 0.0 * q.x,
            |q: &Point3<f64>| 2.0 * q.x - 3.0 * q.y,
        ] {
            let x: Vec<f64> = p.iter().map(f).collect();
            let mut y = vec![0.0; x.len()];
            let (sym, v) = l.parts();
            for j in 0..x.len() {
                for (s, &i) in sym.row_idx()[sym.col_ptr()[j]..sym.col_ptr()[j + 1]].iter().enumerate() {
                    let a = v[sym.col_ptr()[j] + s];
                    y[i] += a * x[j];
                    if i != j {
                        y[j] += a * x[i];
                    }
                }
            }
            assert!(y[0].abs() < 1e-12, "centre row {}", y[0]);
        }
    }

    #[test]
    fn obtuse_cap_triangle_gets_its_exact_negative_cotangent() {
        // Apex angle of (0,0), (1,0), (0.5, 0.01) at the third corner: cot = -(0.25 - 1e-4) / 0.01 / 2.
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.5, 0.01, 0.0),
        ];
        let mesh = Mesh::from_triangles(p, &[[0, 1, 2]]).unwrap();
        let ops = Operators::new(&mesh).unwrap();
        let e = mesh.topology().edges().iter().position(|&e| e == [0, 1]).unwrap();
        let exact = 0.5 * (-0.25 + 1e-4) / (0.5 * 0.01 * 2.0);
        assert!((ops.cotan_weights[e] - exact).abs() < 1e-12, "{}", ops.cotan_weights[e]);
        assert!(ops.cotan_weights[e] < 0.0);
    }
}
