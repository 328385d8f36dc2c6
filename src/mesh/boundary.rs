//! Boundary loops: the naked edges of the mesh chained into closed, oriented polygons.

use super::topology::NO_TRIANGLE;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use serde::Serialize;

/// One closed chain of boundary edges, in the direction of the adjacent faces' orientation.
#[derive(Debug, Clone, Serialize)]
pub struct BoundaryLoop {
    /// Vertex indices in order; the loop closes from the last back to the first.
    pub vertices: Vec<u32>,
    /// Length-weighted centroid of the polygon.
    pub centroid: Point3<f64>,
    pub perimeter: f64,
    /// Mean z of the loop's vertices.
    pub mean_z: f64,
    /// Unit normal of the least-squares plane, pointing out of the open end (away from the surface).
    pub normal: Vector3<f64>,
    /// Largest distance of a loop vertex from the best-fit plane.
    pub max_plane_deviation: f64,
}

impl BoundaryLoop {
    /// Planarity relative to size: deviation divided by the loop's mean radius.
    pub fn relative_plane_deviation(&self) -> f64 {
        let radius = self.perimeter / (2.0 * std::f64::consts::PI);
        self.max_plane_deviation / radius.max(f64::MIN_POSITIVE)
    }

    pub(crate) fn trace_all(
        positions: &[Point3<f64>],
        triangles: &[[u32; 3]],
        edges: &[[u32; 2]],
        edge_tris: &[[u32; 2]],
        tri_edges: &[[u32; 3]],
    ) -> Result<Vec<BoundaryLoop>> {
        let n = positions.len();
        let mut next = vec![u32::MAX; n];
        // The triangle on the inner side of each boundary vertex's outgoing edge: gives the outward side.
        let mut inner_point = vec![Point3::origin(); n];
        for (e, tris) in edge_tris.iter().enumerate() {
            if tris[1] != NO_TRIANGLE {
                continue;
            }
            let t = tris[0] as usize;
            let k = tri_edges[t].iter().position(|&x| x as usize == e).unwrap_or(0);
            let (a, b) = (triangles[t][k], triangles[t][(k + 1) % 3]);
            debug_assert!(edges[e] == [a.min(b), a.max(b)]);
            // Vertex manifoldness (checked before) makes the outgoing boundary edge unique.
            next[a as usize] = b;
            inner_point[a as usize] = positions[triangles[t][(k + 2) % 3] as usize];
        }
        let mut visited = vec![false; n];
        let mut loops = Vec::new();
        for start in 0..n {
            if next[start] == u32::MAX || visited[start] {
                continue;
            }
            let mut vertices = Vec::new();
            let mut inner = Vec::new();
            let mut v = start as u32;
            while !visited[v as usize] {
                visited[v as usize] = true;
                vertices.push(v);
                inner.push(inner_point[v as usize]);
                v = next[v as usize];
                if v == u32::MAX {
                    return Err(Error::InvalidMesh(format!(
                        "boundary through vertex {} does not close into a loop",
                        vertices[vertices.len() - 1]
                    )));
                }
            }
            if v as usize != start {
                return Err(Error::InvalidMesh(format!("boundary loops meet at vertex {v}")));
            }
            loops.push(Self::from_vertices(positions, vertices, &inner));
        }
        Ok(loops)
    }

    fn from_vertices(positions: &[Point3<f64>], vertices: Vec<u32>, inner: &[Point3<f64>]) -> Self {
        let pts: Vec<Point3<f64>> = vertices.iter().map(|&v| positions[v as usize]).collect();
        let m = pts.len();
        let mut perimeter = 0.0;
        let mut weighted = Vector3::zeros();
        for i in 0..m {
            let (a, b) = (pts[i], pts[(i + 1) % m]);
            let len = (b - a).norm();
            perimeter += len;
            weighted += (a.coords + b.coords) * (0.5 * len);
        }
        let centroid = if perimeter > 0.0 {
            Point3::from(weighted / perimeter)
        } else {
            pts[0]
        };
        let mut cov = Matrix3::zeros();
        for p in &pts {
            let d = p - centroid;
            cov += d * d.transpose();
        }
        let eig = SymmetricEigen::new(cov);
        let k = eig.eigenvalues.imin();
        let mut normal: Vector3<f64> = eig.eigenvectors.column(k).into_owned();
        let inner_centroid = inner.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / m as f64;
        if normal.dot(&(centroid.coords - inner_centroid)) < 0.0 {
            normal = -normal;
        }
        let max_plane_deviation = pts
            .iter()
            .map(|p| (p - centroid).dot(&normal).abs())
            .fold(0.0, f64::max);
        let mean_z = pts.iter().map(|p| p.z).sum::<f64>() / m as f64;
        BoundaryLoop {
            vertices,
            centroid,
            perimeter,
            mean_z,
            normal,
            max_plane_deviation,
        }
    }
}
