//! Surfaces of revolution whose geodesic distance from one parallel circle is known in closed form
//! (the arc length along the meridian): the accuracy references of the heat method's tests and of
//! the benchmark. Vertices sit on rings about `h` apart, jittered within the surface so that the
//! triangulation is irregular, like a real remeshed tube.

use crate::error::{require_positive, Error, Result};
use crate::mesh::Mesh;
use nalgebra::Point3;
use std::f64::consts::TAU;

/// Fraction of the ring spacing (and of the angular step) by which vertices are jittered.
const JITTER: f64 = 0.15;

/// A mesh with a source vertex set and the exact distance of every vertex from it.
#[derive(Debug, Clone)]
pub struct Analytic {
    pub mesh: Mesh,
    /// The boundary ring at arc length 0.
    pub source: Vec<u32>,
    pub exact: Vec<f64>,
}

/// Open cylinder of `radius` and `height` along +z; source: the bottom loop; distance: `z`.
pub fn cylinder(radius: f64, height: f64, h: f64) -> Result<Analytic> {
    require_positive("radius", radius)?;
    require_positive("height", height)?;
    revolve(height, h, |s, _| (radius, s, s))
}

/// Cone frustum from radius `r_bottom` at z = 0 to `r_top` at `height`; distance: slant height.
pub fn cone_frustum(r_bottom: f64, r_top: f64, height: f64, h: f64) -> Result<Analytic> {
    require_positive("r_bottom", r_bottom)?;
    require_positive("r_top", r_top)?;
    require_positive("height", height)?;
    let slant = (height * height + (r_bottom - r_top).powi(2)).sqrt();
    revolve(slant, h, |s, _| {
        let f = s / slant;
        (r_bottom + f * (r_top - r_bottom), f * height, s)
    })
}

/// Spherical cap of `radius` around +z bounded by the latitude circle at `polar_angle` (radians,
/// from +z), pole included; source: that circle; distance: `radius * (polar_angle - theta)`.
pub fn spherical_cap(radius: f64, polar_angle: f64, h: f64) -> Result<Analytic> {
    require_positive("radius", radius)?;
    if !(polar_angle > 0.0 && polar_angle < std::f64::consts::PI) {
        return Err(Error::InvalidArgument(format!(
            "polar_angle must lie in (0, pi), got {polar_angle}"
        )));
    }
    revolve(radius * polar_angle, h, |s, _| {
        let theta = polar_angle - s / radius;
        (radius * theta.sin().max(0.0), radius * theta.cos(), s)
    })
}

/// Flat annulus in z = 0 between `outer` and `inner` radii (`inner = 0`: a disk with a centre
/// vertex); source: the outer circle; distance: `outer - r`.
pub fn annulus(outer: f64, inner: f64, h: f64) -> Result<Analytic> {
    require_positive("outer", outer)?;
    if !(inner >= 0.0 && inner < outer) {
        return Err(Error::InvalidArgument(format!(
            "inner radius must lie in [0, outer = {outer}), got {inner}"
        )));
    }
    revolve(outer - inner, h, |s, _| (outer - s, 0.0, s))
}

/// Open cylinder whose top is cut obliquely: `z` runs from 0 to `height + slope * x` (|slope| < 1
/// keeps the cut below and above the bottom); source: the bottom loop; distance: `z`. The top loop
/// is not an isoline, which tells the heat step's boundary conditions apart.
pub fn oblique_cylinder(radius: f64, height: f64, slope: f64, h: f64) -> Result<Analytic> {
    require_positive("radius", radius)?;
    require_positive("height", height)?;
    if slope.is_nan() || slope.abs() * radius >= height {
        return Err(Error::InvalidArgument(format!(
            "slope {slope} cuts below the bottom of a cylinder of radius {radius} and height {height}"
        )));
    }
    revolve(height, h, |s, phi| {
        let z = s * (1.0 + slope * radius * phi.cos() / height);
        (radius, z, z)
    })
}

/// A poor triangulation of a flat `width` x `height` parallelogram sheet (source: the vertex at
/// the middle of the bottom row; distance: Euclidean, the sheet being flat and convex): rows `h`
/// apart, row `k` shifted by `k * shear` steps of `h`, each vertex joined to the one with its index
/// in the next row. For `shear` beyond 1 every triangle is an obtuse sliver and the cotan weights
/// across the long edges turn negative, while the vertices stay evenly spread: the case an
/// intrinsic Delaunay triangulation repairs. `shear = 0.5` is the regular staggered grid.
pub fn sheared_sheet(width: f64, height: f64, h: f64, shear: f64) -> Result<Analytic> {
    require_positive("width", width)?;
    require_positive("height", height)?;
    require_positive("h", h)?;
    if !(shear.is_finite() && shear.abs() <= 8.0) {
        return Err(Error::InvalidArgument(format!(
            "shear must lie in [-8, 8] steps, got {shear}"
        )));
    }
    let (rows, columns) = ((height / h).round() as usize + 1, (width / h).round() as usize + 1);
    if rows < 2 || columns < 2 || rows * columns > 1 << 24 {
        return Err(Error::InvalidArgument(format!(
            "h = {h} does not fit a {width} x {height} sheet"
        )));
    }
    let (dx, dy) = (width / (columns - 1) as f64, height / (rows - 1) as f64);
    let positions: Vec<Point3<f64>> = (0..rows)
        .flat_map(|k| (0..columns).map(move |j| Point3::new((j as f64 + shear * k as f64) * dx, k as f64 * dy, 0.0)))
        .collect();
    let at = |k: usize, j: usize| (k * columns + j) as u32;
    let mut triangles = Vec::with_capacity(2 * (rows - 1) * (columns - 1));
    for k in 0..rows - 1 {
        for j in 0..columns - 1 {
            triangles.push([at(k, j), at(k, j + 1), at(k + 1, j)]);
            triangles.push([at(k, j + 1), at(k + 1, j + 1), at(k + 1, j)]);
        }
    }
    let source = at(0, columns / 2);
    let exact = positions
        .iter()
        .map(|p| (p - positions[source as usize]).norm())
        .collect();
    let mesh = Mesh::from_triangles(positions, &triangles)?;
    Ok(Analytic {
        mesh,
        source: vec![source],
        exact,
    })
}

/// Mean of `|d - exact| / exact` over the vertices with `exact > 0`.
pub fn mean_relative_error(d: &[f64], exact: &[f64]) -> f64 {
    let (sum, count) = d
        .iter()
        .zip(exact)
        .filter(|(_, &e)| e > 0.0)
        .fold((0.0, 0usize), |(s, c), (x, e)| (s + (x - e).abs() / e, c + 1));
    sum / count.max(1) as f64
}

/// Deterministic jitter in [-1, 1] from two integers (a hash, so meshes are reproducible).
fn jitter(a: usize, b: usize) -> f64 {
    let mut x = (a as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ (b as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    x ^= x >> 31;
    x = x.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 29;
    (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Revolves the meridian `(s, phi) -> (r, z, exact distance)`, `s` in `[0, length]` (its arc
/// length when the surface is one of revolution), about the z axis.
/// Rings are `~h sqrt(3)/2` apart with `~2 pi r / h` vertices (one where `r = 0`), staggered by half
/// a step; consecutive rings are zipped by angle.
fn revolve(length: f64, h: f64, meridian: impl Fn(f64, f64) -> (f64, f64, f64)) -> Result<Analytic> {
    require_positive("h", h)?;
    let n_rings = ((length / (h * 0.75f64.sqrt())).round() as usize).max(1) + 1;
    if n_rings > 1 << 16 {
        return Err(Error::InvalidArgument(format!(
            "h = {h} is too fine for a meridian of length {length}"
        )));
    }
    let spacing = length / (n_rings - 1) as f64;
    let mut positions = Vec::new();
    let mut exact = Vec::new();
    let mut rings: Vec<Vec<u32>> = Vec::new();
    let mut offsets = Vec::new();
    for k in 0..n_rings {
        let s0 = k as f64 * spacing;
        let (r0, _, _) = meridian(s0, 0.0);
        let count = if r0 <= 1e-9 * h {
            1
        } else {
            ((TAU * r0 / h).round() as usize).max(6)
        };
        let offset = 0.5 * (k % 2) as f64;
        let interior = k > 0 && k + 1 < n_rings;
        let mut ring = Vec::with_capacity(count);
        for j in 0..count {
            let (ds, dphi) = if interior && count > 1 {
                (JITTER * spacing * jitter(k, 2 * j), JITTER * jitter(k, 2 * j + 1))
            } else {
                (0.0, 0.0)
            };
            let phi = TAU * (j as f64 + offset + dphi) / count as f64;
            let (r, z, e) = meridian(s0 + ds, phi);
            ring.push(positions.len() as u32);
            positions.push(Point3::new(r * phi.cos(), r * phi.sin(), z));
            exact.push(e);
        }
        rings.push(ring);
        offsets.push(offset);
    }
    let mut triangles = Vec::new();
    for k in 0..n_rings - 1 {
        zip_rings(&rings[k], offsets[k], &rings[k + 1], offsets[k + 1], &mut triangles);
    }
    let mesh = Mesh::from_triangles(positions, &triangles)?;
    Ok(Analytic {
        mesh,
        source: rings[0].clone(),
        exact,
    })
}

/// Triangulates the band between rings `a` (lower) and `b` (upper), advancing along whichever
/// ring's next vertex comes first in angle; triangles face outwards (right-handed about z).
fn zip_rings(a: &[u32], off_a: f64, b: &[u32], off_b: f64, out: &mut Vec<[u32; 3]>) {
    let (na, nb) = (a.len(), b.len());
    let angle = |j: usize, off: f64, n: usize| (j as f64 + off) / n as f64;
    let (mut i, mut j) = (0, 0);
    while i < na || j < nb {
        let advance_a = nb == 1 || (i < na && (j == nb || angle(i + 1, off_a, na) < angle(j + 1, off_b, nb)));
        if advance_a && na > 1 {
            out.push([a[i % na], a[(i + 1) % na], b[j % nb]]);
            i += 1;
        } else if nb > 1 {
            out.push([a[i % na], b[(j + 1) % nb], b[j % nb]]);
            j += 1;
        } else {
            break;
        }
        if na == 1 {
            i = na;
        }
        if nb == 1 {
            j = nb;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn surfaces_have_the_expected_boundaries_and_areas() {
        let h = 0.05;
        let c = cylinder(1.0, 2.0, h).unwrap();
        assert_eq!(c.mesh.boundary_loops().len(), 2);
        assert!((c.mesh.area() - TAU * 2.0).abs() / (TAU * 2.0) < 2e-3);
        let cap = spherical_cap(1.0, 1.2, h).unwrap();
        assert_eq!(cap.mesh.boundary_loops().len(), 1);
        let cap_area = TAU * (1.0 - 1.2f64.cos());
        assert!((cap.mesh.area() - cap_area).abs() / cap_area < 5e-3);
        let disk = annulus(1.0, 0.0, h).unwrap();
        assert_eq!(disk.mesh.boundary_loops().len(), 1);
        let ring = annulus(1.0, 0.4, h).unwrap();
        assert_eq!(ring.mesh.boundary_loops().len(), 2);
        let cone = cone_frustum(1.0, 0.5, 1.5, h).unwrap();
        assert_eq!(cone.mesh.boundary_loops().len(), 2);
        for a in [&c, &cap, &disk, &ring, &cone] {
            assert_eq!(a.mesh.topology().genus(), 0);
            assert_eq!(a.exact.len(), a.mesh.n_vertices());
            assert!(a.source.iter().all(|&v| a.exact[v as usize] == 0.0));
        }
    }

    #[test]
    fn exact_distance_matches_positions_on_the_cylinder() {
        let c = cylinder(1.0, 2.0, 0.1).unwrap();
        for (p, e) in c.mesh.positions().iter().zip(&c.exact) {
            assert!((p.z - e).abs() < 1e-12);
        }
    }
}
