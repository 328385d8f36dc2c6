//! Per-face gradients of piecewise-linear vertex functions and the integrated divergence of a
//! per-face vector field: the two discrete operators between the heat and the Poisson step.

use nalgebra::{Point3, Vector3};

/// The divergence sum is split into at most this many fixed parts of at least `PART_MIN` faces,
/// summed in a fixed order: the result depends on the mesh only, never on the thread count.
const MAX_PARTS: usize = 4;
const PART_MIN: usize = 16 * 1024;

/// Per-face data of the gradient and divergence, precomputed once per mesh (the "precompute" half
/// of the heat method): for face `[i, j, k]` with doubled area vector `c = (p_j - p_i) x (p_k - p_i)`,
/// the corner vectors `c x e_c` (`e_c` the opposite edge, counter-clockwise), so that
/// `grad f = sum_c f_c (c x e_c) / |c|^2`, and `0.5 / |c|`.
#[derive(Debug, Clone)]
pub struct FaceFrames {
    triangles: Vec<[u32; 3]>,
    rotated: Vec<[Vector3<f64>; 3]>,
    half_inverse_norm: Vec<f64>,
    n_vertices: usize,
}

impl FaceFrames {
    pub fn new(positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> Self {
        let layouts = triangles.iter().map(|tri| tri.map(|v| positions[v as usize]));
        Self::from_layouts(triangles, layouts, positions.len())
    }

    /// Frames from the corner positions of each face in any isometric layout: the mesh's own, or
    /// a triangle of the intrinsic triangulation laid out in the plane from its edge lengths.
    pub fn from_layouts(
        triangles: &[[u32; 3]],
        layouts: impl Iterator<Item = [Point3<f64>; 3]>,
        n_vertices: usize,
    ) -> Self {
        let (rotated, half_inverse_norm) = layouts
            .map(|[a, b, c]| {
                let cross = (b - a).cross(&(c - a));
                let rotated = [cross.cross(&(c - b)), cross.cross(&(a - c)), cross.cross(&(b - a))];
                (rotated, 0.5 / cross.norm())
            })
            .unzip();
        FaceFrames {
            triangles: triangles.to_vec(),
            rotated,
            half_inverse_norm,
            n_vertices,
        }
    }

    /// The unit negative gradient of `u` on face `t` (zero where `u` is constant on the face).
    ///
    /// Heat values far from the source are tiny (1e-300 on fine meshes), so the face first divides
    /// its three values by their largest magnitude: the direction only needs their ratios, which stay
    /// well resolved long after `u^2` has underflowed to 0.
    pub fn unit_descent(&self, t: usize, u: &[f64]) -> Vector3<f64> {
        let vals = self.triangles[t].map(|v| u[v as usize]);
        let top = vals.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !top.is_finite() || top <= 0.0 {
            return Vector3::zeros();
        }
        let r = &self.rotated[t];
        let g = r[0] * (vals[0] / top) + r[1] * (vals[1] / top) + r[2] * (vals[2] / top);
        scaled_unit(-g).unwrap_or_else(Vector3::zeros)
    }

    /// Integrated divergence `b_i = sum_f area_f X_f . grad(phi_i)` of the per-face field
    /// `field(t)`: the right-hand side of `L phi = b` for the positive semi-definite cotan Laplacian
    /// `L`, i.e. the least-squares fit `grad phi ~ X`. Taking the field as a function avoids storing
    /// it; fixed parts of the faces run on parallel threads.
    pub fn integrated_divergence(&self, field: impl Fn(usize) -> Vector3<f64> + Sync) -> Vec<f64> {
        let n_faces = self.triangles.len();
        let parts = (n_faces / PART_MIN).clamp(1, MAX_PARTS);
        let part_sum = |part: usize| {
            let mut b = vec![0.0; self.n_vertices];
            for t in part * n_faces / parts..(part + 1) * n_faces / parts {
                let x = field(t);
                // area * grad(phi_c) = |c|/2 * rotated_c / |c|^2.
                let scale = self.half_inverse_norm[t];
                for (c, &v) in self.triangles[t].iter().enumerate() {
                    b[v as usize] += scale * x.dot(&self.rotated[t][c]);
                }
            }
            b
        };
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut partial: Vec<Vec<f64>> = if threads <= 1 || parts == 1 {
            (0..parts).map(part_sum).collect()
        } else {
            std::thread::scope(|s| {
                let part_sum = &part_sum;
                let others: Vec<_> = (1..parts).map(|p| s.spawn(move || part_sum(p))).collect();
                let first = part_sum(0);
                // A part only panics on a bug: carry it to the caller (the ABI catches it).
                let joined = others
                    .into_iter()
                    .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
                std::iter::once(first).chain(joined).collect()
            })
        };
        let mut total = partial.remove(0);
        for b in partial {
            total.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
        total
    }

    /// The gradient of the piecewise-linear function `f` on every face.
    pub fn gradients(&self, f: &[f64]) -> Vec<Vector3<f64>> {
        (0..self.triangles.len())
            .map(|t| {
                let r = &self.rotated[t];
                let vals = self.triangles[t].map(|v| f[v as usize]);
                // 1 / |c|^2 = (2 * half_inverse_norm)^2.
                let inv = (2.0 * self.half_inverse_norm[t]).powi(2);
                (r[0] * vals[0] + r[1] * vals[1] + r[2] * vals[2]) * inv
            })
            .collect()
    }
}

/// Unit vector of `v`, scaling by the largest component first so that neither tiny nor huge
/// vectors over- or underflow in the squared norm; `None` for the zero vector.
pub fn scaled_unit(v: Vector3<f64>) -> Option<Vector3<f64>> {
    let s = v.amax();
    if !(s.is_finite() && s > 0.0) {
        return None;
    }
    let w = v / s;
    Some(w / w.norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;

    fn frames(mesh: &Mesh) -> FaceFrames {
        FaceFrames::new(mesh.positions(), mesh.triangles())
    }

    fn tilted_pair() -> Mesh {
        let p = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(2.0, 0.1, 0.3),
            Point3::new(0.4, 1.5, -0.2),
            Point3::new(2.2, 1.7, 0.4),
        ];
        Mesh::from_triangles(p, &[[0, 1, 2], [1, 3, 2]]).unwrap()
    }

    #[test]
    fn gradient_of_a_linear_function_is_its_tangential_part() {
        let mesh = tilted_pair();
        let a = Vector3::new(0.7, -1.3, 2.0);
        let f: Vec<f64> = mesh.positions().iter().map(|p| a.dot(&p.coords)).collect();
        for (t, g) in frames(&mesh).gradients(&f).iter().enumerate() {
            let n = mesh.triangle_cross(t).normalize();
            let tangential = a - n * n.dot(&a);
            assert!((g - tangential).norm() < 1e-12, "face {t}: {g:?} vs {tangential:?}");
        }
    }

    #[test]
    fn normalised_gradient_survives_values_near_the_underflow_limit() {
        let mesh = tilted_pair();
        let a = Vector3::new(0.7, -1.3, 2.0);
        let f: Vec<f64> = mesh.positions().iter().map(|p| a.dot(&p.coords) + 10.0).collect();
        let unit = |u: &[f64]| (0..2).map(|t| frames(&mesh).unit_descent(t, u)).collect::<Vec<_>>();
        let reference = unit(&f);
        // The same field scaled to 1e-305: the squared norm of the raw gradient underflows to 0.
        let tiny: Vec<f64> = f.iter().map(|x| x * 1e-306).collect();
        let raw = frames(&mesh).gradients(&tiny)[0];
        assert_eq!(raw.norm_squared(), 0.0, "the test must exercise underflow");
        for (t, (r, x)) in reference.iter().zip(unit(&tiny)).enumerate() {
            let n = mesh.triangle_cross(t).normalize();
            let descent = -(a - n * n.dot(&a)).normalize();
            assert!((r - descent).norm() < 1e-12);
            assert!((r - x).norm() < 1e-12);
        }
    }

    #[test]
    fn divergence_is_the_adjoint_of_the_gradient_and_sums_to_zero() {
        let mesh = tilted_pair();
        let x = [Vector3::new(0.3, 0.9, -0.1), Vector3::new(-0.5, 0.2, 0.8)];
        let b = frames(&mesh).integrated_divergence(|t| x[t]);
        assert!(b.iter().sum::<f64>().abs() < 1e-12);
        // <b, f> = sum_f area_f X_f . grad f for any f.
        let f = [0.3, -1.0, 2.5, 0.7];
        let grads = frames(&mesh).gradients(&f);
        let lhs: f64 = b.iter().zip(f).map(|(bi, fi)| bi * fi).sum();
        let rhs: f64 = (0..2)
            .map(|t| 0.5 * mesh.triangle_cross(t).norm() * x[t].dot(&grads[t]))
            .sum();
        assert!((lhs - rhs).abs() < 1e-12, "{lhs} vs {rhs}");
    }

    #[test]
    fn parallel_divergence_equals_one_pass_and_is_reproducible() {
        let a = crate::heat_method::analytic::cylinder(1.0, 2.0, 0.02).unwrap();
        let f = frames(&a.mesh);
        assert!(a.mesh.n_triangles() > 2 * PART_MIN, "the test needs several parts");
        let field = |t: usize| Vector3::new((t % 5) as f64 - 2.0, 1.0, (t % 3) as f64);
        let mut one_pass = vec![0.0; a.mesh.n_vertices()];
        for t in 0..a.mesh.n_triangles() {
            for (c, &v) in a.mesh.triangles()[t].iter().enumerate() {
                one_pass[v as usize] += f.half_inverse_norm[t] * field(t).dot(&f.rotated[t][c]);
            }
        }
        let b = f.integrated_divergence(field);
        for (x, y) in b.iter().zip(&one_pass) {
            assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
        }
        assert_eq!(
            b,
            f.integrated_divergence(field),
            "the sum order must not depend on the threads"
        );
    }
}
