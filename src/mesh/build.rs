//! Mesh construction from polygons: element checks, triangulation, topology.

use super::topology::{referenced_vertices, Topology};
use super::weld;
use super::{LengthUnit, Mesh, MeshOptions, MeshWarning};
use crate::error::{Error, Result};
use nalgebra::Point3;

/// Triangles whose area is below this fraction of the squared longest edge count as degenerate.
const DEGENERATE_RELATIVE_AREA: f64 = 1e-12;

/// Largest accepted coordinate magnitude. Far beyond any physical mesh, and small enough that
/// products of up to three coordinates (areas, cotangents, heat-step times) stay finite in f64.
const MAX_COORDINATE: f64 = 1e100;

impl Mesh {
    /// Builds a mesh from positions and faces given as flat indices plus one size per face.
    ///
    /// Faces of 3 vertices are kept, quads are split along their shorter diagonal (Rhino's
    /// triangles, quads `A, B, C, C`, are taken as the triangle `A, B, C`), larger polygons are
    /// fanned from their first vertex. Fails with a message naming the first offending element.
    pub fn from_faces(positions: Vec<Point3<f64>>, indices: &[u32], face_sizes: &[u32]) -> Result<Mesh> {
        Self::from_faces_with(positions, indices, face_sizes, &MeshOptions::default())
    }

    /// [`Mesh::from_faces`] of coordinates in `options.unit` (converted to mm here, once), with
    /// vertices closer than `options.weld_tolerance` merged first.
    pub fn from_faces_with(
        mut positions: Vec<Point3<f64>>,
        indices: &[u32],
        face_sizes: &[u32],
        options: &MeshOptions,
    ) -> Result<Mesh> {
        options.validate()?;
        if positions.is_empty() {
            return Err(Error::InvalidMesh("the mesh has no vertices".into()));
        }
        if face_sizes.is_empty() {
            return Err(Error::InvalidMesh("the mesh has no faces".into()));
        }
        for (v, p) in positions.iter().enumerate() {
            if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
                return Err(Error::InvalidMesh(format!(
                    "vertex {v} has a non-finite coordinate ({}, {}, {})",
                    p.x, p.y, p.z
                )));
            }
            if let Some(c) = p.iter().find(|c| c.abs() > MAX_COORDINATE) {
                return Err(Error::InvalidMesh(format!(
                    "vertex {v} has coordinate {c:e}, beyond ±{MAX_COORDINATE:e}; its geometry would overflow"
                )));
            }
        }
        let scale = options.unit.mm_per_unit();
        for p in &mut positions {
            *p *= scale;
        }
        let welded =
            (options.weld_tolerance > 0.0).then(|| weld::merge_map(&positions, options.weld_tolerance * scale));
        let total: u64 = face_sizes.iter().map(|&s| s as u64).sum();
        if total != indices.len() as u64 {
            return Err(Error::InvalidMesh(format!(
                "the face sizes add up to {total} indices, but {} indices were given",
                indices.len()
            )));
        }
        let n = positions.len();
        let mut triangles = Vec::with_capacity(indices.len());
        let mut triangle_face = Vec::with_capacity(indices.len());
        let mut start = 0usize;
        let mut face = Vec::new();
        for (f, &size) in face_sizes.iter().enumerate() {
            face.clear();
            face.extend_from_slice(&indices[start..start + size as usize]);
            start += size as usize;
            if let (Some(map), true) = (&welded, face.iter().all(|&v| (v as usize) < n)) {
                face.iter_mut().for_each(|v| *v = map[*v as usize]);
            }
            // Rhino stores a triangle as the quad A, B, C, C.
            if face.len() == 4 && face[2] == face[3] {
                face.pop();
            }
            if size < 3 {
                return Err(Error::InvalidMesh(format!(
                    "face {f} has {size} vertices; a face needs at least 3"
                )));
            }
            for (k, &v) in face.iter().enumerate() {
                if v as usize >= n {
                    return Err(Error::InvalidMesh(format!(
                        "face {f} uses vertex {v}, but the mesh has {n} vertices"
                    )));
                }
                if face[..k].contains(&v) {
                    return Err(Error::InvalidMesh(format!("face {f} uses vertex {v} twice")));
                }
            }
            for tri in triangulate(&positions, &face) {
                if is_degenerate(&positions, tri) {
                    return Err(Error::InvalidMesh(format!(
                        "face {f} has zero area (vertices {}, {}, {} are collinear or coincide)",
                        tri[0], tri[1], tri[2]
                    )));
                }
                triangles.push(tri);
                triangle_face.push(f as u32);
            }
        }
        let welded = welded.map_or(0, |map| {
            map.iter().enumerate().filter(|&(v, &t)| t as usize != v).count()
        });
        Self::from_triangulation(
            positions,
            triangles,
            triangle_face,
            face_sizes.len(),
            welded,
            options.unit,
        )
    }

    /// Builds a mesh from triangles only.
    pub fn from_triangles(positions: Vec<Point3<f64>>, triangles: &[[u32; 3]]) -> Result<Mesh> {
        let flat: Vec<u32> = triangles.iter().flatten().copied().collect();
        Self::from_faces(positions, &flat, &vec![3; triangles.len()])
    }

    /// Builds a mesh from a flat `xyz` array (3 doubles per vertex), as hosts pass it.
    pub fn from_flat(xyz: &[f64], indices: &[u32], face_sizes: &[u32]) -> Result<Mesh> {
        Self::from_flat_with(xyz, indices, face_sizes, &MeshOptions::default())
    }

    /// [`Mesh::from_flat`] with the coordinates' unit and a weld tolerance.
    pub fn from_flat_with(xyz: &[f64], indices: &[u32], face_sizes: &[u32], options: &MeshOptions) -> Result<Mesh> {
        if xyz.len() % 3 != 0 {
            return Err(Error::InvalidArgument(format!(
                "xyz holds {} doubles, which is not a multiple of 3",
                xyz.len()
            )));
        }
        let positions = xyz.chunks_exact(3).map(|c| Point3::new(c[0], c[1], c[2])).collect();
        Self::from_faces_with(positions, indices, face_sizes, options)
    }

    fn from_triangulation(
        positions: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
        triangle_face: Vec<u32>,
        n_faces: usize,
        welded: usize,
        unit: LengthUnit,
    ) -> Result<Mesh> {
        let topology = Topology::build(&positions, &triangles, &triangle_face)?;
        let used = referenced_vertices(positions.len(), &triangles);
        let mut warnings = Vec::new();
        if welded > 0 {
            warnings.push(MeshWarning::Welded { count: welded });
        }
        let unused: Vec<u32> = (0..used.len() as u32).filter(|&v| !used[v as usize]).collect();
        if let (Some(&first), true) = (unused.first(), unused.len() > welded) {
            warnings.push(MeshWarning::UnreferencedVertices {
                count: unused.len() - welded,
                first,
            });
        }
        let boundary: Vec<u32> = topology
            .boundary_loops()
            .iter()
            .flat_map(|l| l.vertices.iter().copied())
            .collect();
        let pairs = weld::coincident(&positions, &boundary);
        if let Some(&(a, b)) = pairs.first() {
            warnings.push(MeshWarning::CoincidentVertices {
                pairs: pairs.len(),
                first: [a, b],
            });
        }
        Ok(Mesh {
            positions,
            triangles,
            triangle_face,
            n_faces,
            topology,
            warnings,
            unit,
        })
    }
}

fn triangulate(p: &[Point3<f64>], face: &[u32]) -> Vec<[u32; 3]> {
    match *face {
        [a, b, c] => vec![[a, b, c]],
        [a, b, c, d] => {
            let ac = (p[a as usize] - p[c as usize]).norm_squared();
            let bd = (p[b as usize] - p[d as usize]).norm_squared();
            if ac <= bd {
                vec![[a, b, c], [a, c, d]]
            } else {
                vec![[a, b, d], [b, c, d]]
            }
        }
        _ => (1..face.len() - 1).map(|i| [face[0], face[i], face[i + 1]]).collect(),
    }
}

fn is_degenerate(p: &[Point3<f64>], [a, b, c]: [u32; 3]) -> bool {
    let (pa, pb, pc) = (p[a as usize], p[b as usize], p[c as usize]);
    // Relative to the corners' magnitude, so that squaring huge coordinates cannot overflow.
    let scale = [pa, pb, pc]
        .iter()
        .flat_map(|q| q.iter())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return true;
    }
    let (u, v, w) = ((pb - pa) / scale, (pc - pb) / scale, (pa - pc) / scale);
    let longest = u.norm_squared().max(v.norm_squared()).max(w.norm_squared());
    let cross = u.cross(&(-w)).norm();
    longest == 0.0 || cross <= DEGENERATE_RELATIVE_AREA * longest
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open cylinder of `nu` x `nv` quads, radius 1, height 1.
    pub(crate) fn cylinder(nu: usize, nv: usize) -> (Vec<Point3<f64>>, Vec<u32>, Vec<u32>) {
        let mut pos = Vec::new();
        for j in 0..=nv {
            for i in 0..nu {
                let a = i as f64 / nu as f64 * std::f64::consts::TAU;
                pos.push(Point3::new(a.cos(), a.sin(), j as f64 / nv as f64));
            }
        }
        let id = |i: usize, j: usize| (j * nu + i % nu) as u32;
        let mut idx = Vec::new();
        for j in 0..nv {
            for i in 0..nu {
                idx.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        let sizes = vec![4; nu * nv];
        (pos, idx, sizes)
    }

    #[test]
    fn cylinder_has_two_loops_genus_zero() {
        let (p, i, s) = cylinder(16, 4);
        let m = Mesh::from_faces(p, &i, &s).unwrap();
        assert_eq!(m.n_triangles(), 128);
        assert_eq!(m.boundary_loops().len(), 2);
        assert_eq!(m.topology().genus(), 0);
        let bottom = m.boundary_loops().iter().find(|l| l.mean_z < 0.5).unwrap();
        assert!(
            bottom.normal.z < -0.999,
            "bottom opening faces down: {:?}",
            bottom.normal
        );
        assert_eq!(bottom.vertices.len(), 16);
        assert!((bottom.perimeter - 16.0 * 2.0 * (std::f64::consts::PI / 16.0).sin()).abs() < 1e-12);
    }

    #[test]
    fn errors_name_the_element() {
        let (p, mut i, s) = cylinder(8, 2);
        i[17] = 9001;
        let e = Mesh::from_faces(p.clone(), &i, &s).unwrap_err();
        assert_eq!(
            e,
            Error::InvalidMesh("face 4 uses vertex 9001, but the mesh has 24 vertices".into())
        );
        let (_, mut i, _) = cylinder(8, 2);
        i[0..4].reverse();
        let e = Mesh::from_faces(p.clone(), &i, &s).unwrap_err().to_string();
        assert!(e.contains("inconsistent orientation"), "{e}");
        let mut q = p.clone();
        q[3].y = f64::NAN;
        let e = Mesh::from_faces(q, &cylinder(8, 2).1, &s).unwrap_err().to_string();
        assert!(e.contains("vertex 3 has a non-finite"), "{e}");
    }
}
