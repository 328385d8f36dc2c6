//! The 3D Euler-Bernoulli frame element: 6 degrees of freedom per node (`ux uy uz rx ry rz`), its
//! 12x12 stiffness in the strut's local frame, the transformation to lattice coordinates and the
//! consistent (work-equivalent) nodal loads of a uniform load such as self-weight.
//!
//! Stiffness as in McGuire, Gallagher & Ziemian, *Matrix Structural Analysis* (2nd ed., 2000),
//! eq. 4.34 (Przemieniecki 1968): local x along the strut from `a` to `b`. Euler-Bernoulli, not
//! Timoshenko: the lattice's struts are 12-80 mm long at 2 mm diameter, where shear deformation
//! would soften a strut's end-to-end sway by Phi = 12 E I / (kappa G A L^2) = (3 / (4 kappa))
//! (E/G) (d/L)^2: 6% for the shortest 12 mm struts, 1.4% at 25 mm (kappa = 0.9), far below the
//! uncertainty of a freshly extruded strut's modulus. With consistent loads the element's nodal
//! displacements are exact for a uniform load, so a strut needs no subdivision.

use nalgebra::{Matrix3, Point3, SMatrix, SVector, Vector3};

pub type Matrix12 = SMatrix<f64, 12, 12>;
pub type Vector12 = SVector<f64, 12>;

/// Section constants of a strut (mm^2, mm^4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    pub area: f64,
    /// Second moment of area about the local y axis (bending in the local x-z plane).
    pub iy: f64,
    /// Second moment of area about the local z axis (bending in the local x-y plane).
    pub iz: f64,
    /// Torsion constant J.
    pub torsion: f64,
}

impl Section {
    /// A solid circle: A = pi d^2 / 4, I = pi d^4 / 64, J = 2 I.
    pub fn circular(diameter: f64) -> Section {
        let r2 = (diameter / 2.0).powi(2);
        let i = std::f64::consts::PI * r2 * r2 / 4.0;
        Section {
            area: std::f64::consts::PI * r2,
            iy: i,
            iz: i,
            torsion: 2.0 * i,
        }
    }
}

/// A prismatic beam: material and section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beam {
    /// E (MPa).
    pub young_modulus: f64,
    /// G (MPa).
    pub shear_modulus: f64,
    pub section: Section,
}

impl Beam {
    /// The 12x12 stiffness in the local frame of a beam of `length` (> 0).
    pub fn local_stiffness(&self, length: f64) -> Matrix12 {
        let (e, s, l) = (self.young_modulus, &self.section, length);
        let mut k = Matrix12::zeros();
        let mut pair = |i: usize, j: usize, v: f64| {
            k[(i, j)] += v;
            if i != j {
                k[(j, i)] += v;
            }
        };
        // Axial and torsion: two-node bars.
        for (dof, stiffness) in [(0, e * s.area / l), (3, self.shear_modulus * s.torsion / l)] {
            pair(dof, dof, stiffness);
            pair(dof + 6, dof + 6, stiffness);
            pair(dof, dof + 6, -stiffness);
        }
        // Bending: (deflection, rotation) dofs and the sign of the rotation = slope relation:
        // theta_z = dv/dx in the x-y plane, theta_y = -dw/dx in the x-z plane.
        for (v, r, i, sign) in [(1, 5, s.iz, 1.0), (2, 4, s.iy, -1.0)] {
            let (k12, k6, k4, k2) = (
                12.0 * e * i / l.powi(3),
                6.0 * e * i / l.powi(2),
                4.0 * e * i / l,
                2.0 * e * i / l,
            );
            let (v2, r2) = (v + 6, r + 6);
            pair(v, v, k12);
            pair(v2, v2, k12);
            pair(v, v2, -k12);
            pair(r, r, k4);
            pair(r2, r2, k4);
            pair(r, r2, k2);
            pair(v, r, sign * k6);
            pair(v, r2, sign * k6);
            pair(v2, r, -sign * k6);
            pair(v2, r2, -sign * k6);
        }
        k
    }

    /// The 12x12 stiffness of the beam from `a` to `b` in lattice coordinates: `T^T K T`.
    /// `a` and `b` must differ.
    pub fn stiffness(&self, a: &Point3<f64>, b: &Point3<f64>) -> Matrix12 {
        let d = b - a;
        let t = transformation(&local_frame(&d));
        t.transpose() * self.local_stiffness(d.norm()) * t
    }
}

/// The rotation whose rows are the strut's local axes (x along `axis`, non-zero) in lattice
/// coordinates. y is made perpendicular from the coordinate axis least aligned with x, so the frame
/// stays well conditioned for vertical struts (no cross product with a parallel vector).
pub fn local_frame(axis: &Vector3<f64>) -> Matrix3<f64> {
    let x = axis.normalize();
    let least = x.iamin();
    let reference = Vector3::ith(least, 1.0);
    let y = (reference - x * x[least]).normalize();
    let z = x.cross(&y);
    Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}

/// `T = diag(R, R, R, R)`: local = T * global for the 12 dofs of an element.
pub fn transformation(r: &Matrix3<f64>) -> Matrix12 {
    let mut t = Matrix12::zeros();
    for block in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * block, 3 * block).copy_from(r);
    }
    t
}

/// Consistent nodal loads (lattice coordinates, dofs of `a` then `b`) of a uniform load `w` per
/// length (N/mm) on the beam from `a` to `b`: forces w L / 2 at each end and the fixed-end moments
/// +-(L^2 / 12) x * w, i.e. +-(L / 12) (b - a) x w.
pub fn uniform_load(a: &Point3<f64>, b: &Point3<f64>, w: &Vector3<f64>) -> Vector12 {
    let d = b - a;
    let force = w * (d.norm() / 2.0);
    let moment = d.cross(w) * (d.norm() / 12.0);
    let mut f = Vector12::zeros();
    f.fixed_rows_mut::<3>(0).copy_from(&force);
    f.fixed_rows_mut::<3>(3).copy_from(&moment);
    f.fixed_rows_mut::<3>(6).copy_from(&force);
    f.fixed_rows_mut::<3>(9).copy_from(&(-moment));
    f
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    fn pla() -> Beam {
        Beam {
            young_modulus: 3457.0,
            shear_modulus: 1294.0,
            section: Section::circular(2.0),
        }
    }

    /// Axes that trip naive frames: vertical both ways, along each axis, and oblique.
    fn axes() -> Vec<Vector3<f64>> {
        vec![
            Vector3::z() * 20.0,
            -Vector3::z() * 35.0,
            Vector3::x() * 12.0,
            -Vector3::y() * 50.0,
            Vector3::new(1e-9, -2e-9, 30.0),
            Vector3::new(3.0, -4.0, 12.0),
            Vector3::new(-10.0, 10.0, -10.0),
        ]
    }

    #[test]
    fn local_frame_is_a_right_handed_rotation_with_x_along_the_strut() {
        for axis in axes() {
            let r = local_frame(&axis);
            assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            assert!((r.row(0).transpose() - axis.normalize()).norm() < 1e-14);
        }
    }

    #[test]
    fn stiffness_is_symmetric_and_rigid_motions_cost_nothing() {
        let beam = pla();
        let a = Point3::new(5.0, -3.0, 40.0);
        for axis in axes() {
            let b = a + axis;
            let k = beam.stiffness(&a, &b);
            assert!((k - k.transpose()).norm() <= 1e-12 * k.norm());
            // Six rigid motions: translations, and rotations theta about a (u = theta x (p - a)).
            for i in 0..6 {
                let mut u = Vector12::zeros();
                if i < 3 {
                    u[i] = 1.0;
                    u[i + 6] = 1.0;
                } else {
                    let theta = Vector3::ith(i - 3, 1e-3);
                    u.fixed_rows_mut::<3>(3).copy_from(&theta);
                    u.fixed_rows_mut::<3>(9).copy_from(&theta);
                    u.fixed_rows_mut::<3>(6).copy_from(&theta.cross(&axis));
                }
                assert!(
                    (k * u).norm() <= 1e-12 * k.norm() * u.norm(),
                    "axis {axis:?} motion {i}"
                );
            }
        }
    }

    #[test]
    fn a_circular_strut_does_not_depend_on_where_its_local_y_points() {
        let beam = pla();
        let (a, b) = (Point3::origin(), Point3::new(3.0, -4.0, 12.0));
        let d = b - a;
        let k = beam.stiffness(&a, &b);
        let spun = local_frame(&d) * Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(d), 0.7).matrix();
        let t = transformation(&spun);
        let k_spun = t.transpose() * beam.local_stiffness(d.norm()) * t;
        assert!((k - k_spun).norm() <= 1e-12 * k.norm());
    }

    #[test]
    fn a_bar_along_x_has_the_textbook_entries() {
        let beam = pla();
        let l = 20.0;
        let k = beam.stiffness(&Point3::origin(), &Point3::new(l, 0.0, 0.0));
        let (e, s) = (beam.young_modulus, beam.section);
        assert!((k[(0, 0)] - e * s.area / l).abs() < 1e-9);
        assert!((k[(3, 9)] + beam.shear_modulus * s.torsion / l).abs() < 1e-9);
        assert!((k[(1, 1)] - 12.0 * e * s.iz / l.powi(3)).abs() < 1e-9);
        assert!((k[(1, 5)] - 6.0 * e * s.iz / l.powi(2)).abs() < 1e-9);
        assert!((k[(2, 4)] + 6.0 * e * s.iy / l.powi(2)).abs() < 1e-9);
        assert!((k[(5, 11)] - 2.0 * e * s.iz / l).abs() < 1e-9);
    }

    #[test]
    fn uniform_load_resultant_and_moment_match_the_distributed_load() {
        let w = Vector3::new(0.3, -0.1, -2.0);
        for axis in axes() {
            let (a, b) = (Point3::new(1.0, 2.0, 3.0), Point3::new(1.0, 2.0, 3.0) + axis);
            let f = uniform_load(&a, &b, &w);
            let l = axis.norm();
            let (fa, ma) = (f.fixed_rows::<3>(0), f.fixed_rows::<3>(3));
            let (fb, mb) = (f.fixed_rows::<3>(6), f.fixed_rows::<3>(9));
            assert!((fa + fb - w * l).norm() < 1e-12 * l);
            // About a: the load's resultant acts at the midpoint.
            let about_a = ma + mb + axis.cross(&fb);
            assert!((about_a - (axis / 2.0).cross(&(w * l))).norm() < 1e-12 * l * l);
        }
    }
}
