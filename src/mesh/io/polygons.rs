//! What the writers accept: a validated [`Mesh`] or raw polygon soup, with polygons preserved.

use super::PolygonSoup;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use nalgebra::Point3;
use std::borrow::Cow;
use std::collections::{HashMap, HashSet};

/// Polygons to write: positions, flat indices and face sizes, and the triangles for STL.
#[derive(Debug, Clone)]
pub struct Polygons<'a> {
    pub positions: &'a [Point3<f64>],
    pub indices: Cow<'a, [u32]>,
    pub face_sizes: Cow<'a, [u32]>,
    /// The mesh's own triangulation; raw polygons are fanned from their first vertex.
    triangulation: Option<&'a [[u32; 3]]>,
}

impl<'a> Polygons<'a> {
    pub fn new(positions: &'a [Point3<f64>], indices: &'a [u32], face_sizes: &'a [u32]) -> Self {
        Polygons {
            positions,
            indices: Cow::Borrowed(indices),
            face_sizes: Cow::Borrowed(face_sizes),
            triangulation: None,
        }
    }

    /// Refuses soup a reader could not read back: sizes not matching the indices, faces of
    /// fewer than 3 vertices, indices out of range.
    pub(super) fn check(&self) -> Result<()> {
        let total: u64 = self.face_sizes.iter().map(|&s| s as u64).sum();
        if total != self.indices.len() as u64 {
            return Err(Error::InvalidArgument(format!(
                "the face sizes add up to {total} indices, but {} indices were given",
                self.indices.len()
            )));
        }
        let n = self.positions.len();
        for (f, face) in self.faces().enumerate() {
            if face.len() < 3 {
                return Err(Error::InvalidArgument(format!(
                    "face {f} has {} vertices; a face needs at least 3",
                    face.len()
                )));
            }
            if let Some(&v) = face.iter().find(|&&v| v as usize >= n) {
                return Err(Error::InvalidArgument(format!(
                    "face {f} uses vertex {v}, but the mesh has {n} vertices"
                )));
            }
        }
        Ok(())
    }

    /// The faces as index slices (call after [`Polygons::check`]).
    pub(super) fn faces(&self) -> impl Iterator<Item = &[u32]> + '_ {
        let mut start = 0usize;
        self.face_sizes.iter().map(move |&s| {
            let face = self.indices.get(start..start + s as usize).unwrap_or(&[]);
            start += s as usize;
            face
        })
    }

    /// Triangles: the mesh's own, or each polygon fanned from its first vertex.
    pub(super) fn triangles(&self) -> Cow<'a, [[u32; 3]]> {
        match self.triangulation {
            Some(t) => Cow::Borrowed(t),
            None => Cow::Owned(
                self.faces()
                    .flat_map(|f| (1..f.len().saturating_sub(1)).map(move |i| [f[0], f[i], f[i + 1]]))
                    .collect(),
            ),
        }
    }
}

impl<'a> From<&'a Mesh> for Polygons<'a> {
    fn from(mesh: &'a Mesh) -> Self {
        let (indices, face_sizes) = mesh.polygons();
        Polygons {
            positions: mesh.positions(),
            indices: Cow::Owned(indices),
            face_sizes: Cow::Owned(face_sizes),
            triangulation: Some(mesh.triangles()),
        }
    }
}

impl<'a> From<&'a PolygonSoup> for Polygons<'a> {
    fn from((p, i, s): &'a PolygonSoup) -> Self {
        Polygons::new(p, i, s)
    }
}

impl<'a> From<(&'a [Point3<f64>], &'a [u32], &'a [u32])> for Polygons<'a> {
    fn from((p, i, s): (&'a [Point3<f64>], &'a [u32], &'a [u32])) -> Self {
        Polygons::new(p, i, s)
    }
}

impl Mesh {
    /// The input faces (triangles, quads, polygons) as flat indices plus face sizes, recovered
    /// from the triangles of each face: the outline of a face is the chain of its triangles'
    /// edges that are not shared inside the face.
    pub fn polygons(&self) -> (Vec<u32>, Vec<u32>) {
        let tris = self.triangles();
        let face_of = self.triangle_face();
        let mut indices = Vec::with_capacity(tris.len() * 3);
        let mut sizes = Vec::with_capacity(self.n_faces());
        let mut t = 0;
        while t < tris.len() {
            let end = t + face_of[t..].iter().take_while(|&&f| f == face_of[t]).count();
            let before = indices.len();
            outline(&tris[t..end], &mut indices);
            sizes.push((indices.len() - before) as u32);
            t = end;
        }
        (indices, sizes)
    }
}

/// Appends the outline of one face's triangles, starting at the first triangle's first vertex
/// (which reproduces the input order for triangles, quads and fans).
fn outline(tris: &[[u32; 3]], out: &mut Vec<u32>) {
    let directed: HashSet<(u32, u32)> = tris
        .iter()
        .flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])])
        .collect();
    // Each vertex of a face has one outgoing outline edge; inner diagonals come in both directions.
    let next: HashMap<u32, u32> = directed
        .iter()
        .filter(|&&(a, b)| !directed.contains(&(b, a)))
        .copied()
        .collect();
    let start = tris[0][0];
    let mut v = start;
    for _ in 0..next.len() {
        out.push(v);
        match next.get(&v) {
            Some(&n) if n != start => v = n,
            _ => break,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_large_polygon_comes_back_whole() {
        let n = 2000;
        let mut p: Vec<Point3<f64>> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                Point3::new(a.cos(), a.sin(), 0.0)
            })
            .collect();
        // A rim of quads around the polygon keeps the mesh open with one boundary loop.
        p.extend(p.clone().iter().map(|q| Point3::new(q.x * 2.0, q.y * 2.0, 0.0)));
        let mut idx: Vec<u32> = (0..n).collect();
        let mut sizes = vec![n];
        for i in 0..n {
            idx.extend([(i + 1) % n, i, n + i, n + (i + 1) % n]);
            sizes.push(4);
        }
        let mesh = Mesh::from_faces(p, &idx, &sizes).unwrap();
        assert_eq!(mesh.polygons(), (idx, sizes));
    }
}
