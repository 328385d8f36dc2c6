//! Opening the tube: the closed surface is cut by the plane of each tube end, locally (inside a
//! cylinder around that end's extension), and the part past the plane is dropped. New vertices lie
//! exactly on the plane, so each opening is a planar boundary loop.

use super::skeleton::TubeEnd;
use nalgebra::Point3;
use std::collections::HashMap;

/// A vertex exactly on a cut plane is moved inward by this fraction of the edge length: with no
/// vertex on the plane, the cut is the zero set of a piecewise linear function without zeros at
/// vertices, a set of simple closed curves, so the cut mesh stays manifold. The slivers the cut
/// makes next to vertices close to the plane are collapsed afterwards.
const OFF_PLANE: f64 = 1e-3;

/// The cut result: each vertex's end (when it lies on a cut plane) comes with the mesh.
pub(crate) struct Cut {
    pub positions: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
    /// The index into `ends` of the plane a vertex lies on.
    pub on_plane: Vec<Option<usize>>,
}

/// Cuts `triangles` at every end. `reach` bounds the region an end's cut may touch: within its
/// radius plus `reach` of its axis, and past its plane up to the capped end of its extension
/// (`extension` + 2 radii) plus `reach`.
pub(crate) fn cut_ends(
    mut positions: Vec<Point3<f64>>,
    mut triangles: Vec<[u32; 3]>,
    ends: &[TubeEnd],
    edge: f64,
    reach: f64,
    extension: f64,
) -> Cut {
    let mut on_plane = vec![None; positions.len()];
    for (e, end) in ends.iter().enumerate() {
        let length = extension + 2.0 * end.radius + reach;
        // Signed distance past the plane, or None outside this end's region.
        let side = |p: &Point3<f64>| {
            let d = p - end.center;
            let s = d.dot(&end.direction);
            let radial = (d - end.direction * s).norm();
            (radial < end.radius + reach && s > -reach && s < length).then_some(s)
        };
        let mut s: Vec<Option<f64>> = positions.iter().map(side).collect();
        for (v, sv) in s.iter_mut().enumerate() {
            if let Some(x) = sv {
                if x.abs() <= 1e-9 * edge {
                    positions[v] -= end.direction * (OFF_PLANE * edge + *x);
                    *x = -OFF_PLANE * edge;
                }
            }
        }
        let sign = |v: u32| match s[v as usize] {
            Some(x) if x > 0.0 => 1,
            _ => -1,
        };
        let mut split: HashMap<(u32, u32), u32> = HashMap::new();
        let mut kept = Vec::with_capacity(triangles.len());
        for tri in &triangles {
            let signs = tri.map(sign);
            if !signs.contains(&1) {
                kept.push(*tri);
                continue;
            }
            if !signs.contains(&-1) {
                continue;
            }
            let mut polygon = Vec::with_capacity(4);
            for i in 0..3 {
                let (a, b) = (tri[i], tri[(i + 1) % 3]);
                if signs[i] < 0 {
                    polygon.push(a);
                }
                if signs[i] != signs[(i + 1) % 3] {
                    let key = (a.min(b), a.max(b));
                    let v = *split.entry(key).or_insert_with(|| {
                        let (pa, pb) = (positions[a as usize], positions[b as usize]);
                        let (sa, sb) = (s[a as usize].unwrap_or(0.0), s[b as usize].unwrap_or(0.0));
                        let mut p = pa + (pb - pa) * (sa / (sa - sb));
                        // Exactly on the plane, whatever the rounding of the interpolation.
                        p -= end.direction * (p - end.center).dot(&end.direction);
                        positions.push(p);
                        on_plane.push(Some(e));
                        (positions.len() - 1) as u32
                    });
                    polygon.push(v);
                }
            }
            match polygon.len() {
                3 => kept.push([polygon[0], polygon[1], polygon[2]]),
                4 => {
                    let d =
                        |i: usize, j: usize| (positions[polygon[i] as usize] - positions[polygon[j] as usize]).norm();
                    if d(0, 2) <= d(1, 3) {
                        kept.push([polygon[0], polygon[1], polygon[2]]);
                        kept.push([polygon[0], polygon[2], polygon[3]]);
                    } else {
                        kept.push([polygon[0], polygon[1], polygon[3]]);
                        kept.push([polygon[1], polygon[2], polygon[3]]);
                    }
                }
                _ => {}
            }
        }
        triangles = kept;
    }
    Cut {
        positions,
        triangles,
        on_plane,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Mesh;
    use crate::prototype::contour::tests::column_surface;
    use nalgebra::Vector3;

    #[test]
    fn cut_leaves_two_planar_openings() {
        let (_, s) = column_surface(2.0);
        let ends = [
            TubeEnd {
                node: 0,
                center: Point3::origin(),
                direction: -Vector3::z(),
                radius: 20.0,
            },
            TubeEnd {
                node: 1,
                center: Point3::new(0.0, 0.0, 100.0),
                direction: Vector3::z(),
                radius: 20.0,
            },
        ];
        let cut = cut_ends(s.positions, s.triangles, &ends, 2.0, 6.0, 10.0);
        let (lo_z, hi_z) = cut
            .triangles
            .iter()
            .flatten()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &v| {
                let z = cut.positions[v as usize].z;
                (lo.min(z), hi.max(z))
            });
        assert!(lo_z == 0.0 && hi_z == 100.0, "cut exactly at the planes: {lo_z} {hi_z}");
        let m = Mesh::from_triangles(cut.positions.clone(), &cut.triangles).unwrap();
        assert_eq!(m.boundary_loops().len(), 2);
        for l in m.boundary_loops() {
            assert!(l.max_plane_deviation < 1e-12);
            assert!(l.vertices.iter().all(|&v| cut.on_plane[v as usize].is_some()));
        }
        assert_eq!(m.topology().genus(), 0);
    }
}
