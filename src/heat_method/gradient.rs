//! Per-face gradients of piecewise-linear vertex functions and the integrated divergence of a
//! per-face vector field: the two discrete operators between the heat and the Poisson step.

use nalgebra::{Point3, Vector3};

/// The geometry the operators need: positions and consistently oriented triangles.
#[derive(Debug, Clone, Copy)]
pub struct Surface<'a> {
    pub positions: &'a [Point3<f64>],
    pub triangles: &'a [[u32; 3]],
}

/// For face `[i, j, k]`: the doubled area vector `(p_j - p_i) x (p_k - p_i)` and, per corner, the
/// doubled-area-scaled hat gradient `cross x e_c` (e_c the opposite edge, counter-clockwise), so that
/// `grad f = sum_c f_c (cross x e_c) / |cross|^2`.
fn face_frame(s: Surface, t: usize) -> (Vector3<f64>, [Vector3<f64>; 3]) {
    let [a, b, c] = s.triangles[t].map(|v| s.positions[v as usize]);
    let cross = (b - a).cross(&(c - a));
    let rotated = [cross.cross(&(c - b)), cross.cross(&(a - c)), cross.cross(&(b - a))];
    (cross, rotated)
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

/// The unit negative gradient of `u` on face `t` (zero where `u` is constant on the face).
///
/// Heat values far from the source are tiny (1e-300 on fine meshes), so the face first divides its
/// three values by their largest magnitude: the direction only needs their ratios, which stay well
/// resolved long after `u^2` has underflowed to 0.
pub fn unit_descent(s: Surface, t: usize, u: &[f64]) -> Vector3<f64> {
    let vals = s.triangles[t].map(|v| u[v as usize]);
    let top = vals.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !top.is_finite() || top <= 0.0 {
        return Vector3::zeros();
    }
    let (_, rotated) = face_frame(s, t);
    let g = rotated[0] * (vals[0] / top) + rotated[1] * (vals[1] / top) + rotated[2] * (vals[2] / top);
    scaled_unit(-g).unwrap_or_else(Vector3::zeros)
}

/// Integrated divergence `b_i = sum_f area_f X_f . grad(phi_i)` of the per-face field `field(t)`:
/// the right-hand side of `L phi = b` for the positive semi-definite cotan Laplacian `L`, i.e. the
/// least-squares fit `grad phi ~ X`. Taking the field as a function avoids storing it.
pub fn integrated_divergence(s: Surface, field: impl Fn(usize) -> Vector3<f64>) -> Vec<f64> {
    let mut b = vec![0.0; s.positions.len()];
    for t in 0..s.triangles.len() {
        let x = field(t);
        let (cross, rotated) = face_frame(s, t);
        // area * grad(phi_c) = |cross|/2 * rotated_c / |cross|^2.
        let scale = 0.5 / cross.norm();
        for (c, &v) in s.triangles[t].iter().enumerate() {
            b[v as usize] += scale * x.dot(&rotated[c]);
        }
    }
    b
}

/// The gradient of the piecewise-linear function `f` on every face.
pub fn face_gradients(s: Surface, f: &[f64]) -> Vec<Vector3<f64>> {
    (0..s.triangles.len())
        .map(|t| {
            let (cross, rotated) = face_frame(s, t);
            let vals = s.triangles[t].map(|v| f[v as usize]);
            (rotated[0] * vals[0] + rotated[1] * vals[1] + rotated[2] * vals[2]) / cross.norm_squared()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;

    fn surface(mesh: &Mesh) -> Surface<'_> {
        Surface {
            positions: mesh.positions(),
            triangles: mesh.triangles(),
        }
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
        for (t, g) in face_gradients(surface(&mesh), &f).iter().enumerate() {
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
        let unit = |u: &[f64]| (0..2).map(|t| unit_descent(surface(&mesh), t, u)).collect::<Vec<_>>();
        let reference = unit(&f);
        // The same field scaled to 1e-305: the squared norm of the raw gradient underflows to 0.
        let tiny: Vec<f64> = f.iter().map(|x| x * 1e-306).collect();
        let raw = face_gradients(surface(&mesh), &tiny)[0];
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
        let b = integrated_divergence(surface(&mesh), |t| x[t]);
        assert!(b.iter().sum::<f64>().abs() < 1e-12);
        // <b, f> = sum_f area_f X_f . grad f for any f.
        let f = [0.3, -1.0, 2.5, 0.7];
        let grads = face_gradients(surface(&mesh), &f);
        let lhs: f64 = b.iter().zip(f).map(|(bi, fi)| bi * fi).sum();
        let rhs: f64 = (0..2)
            .map(|t| 0.5 * mesh.triangle_cross(t).norm() * x[t].dot(&grads[t]))
            .sum();
        assert!((lhs - rhs).abs() < 1e-12, "{lhs} vs {rhs}");
    }
}
