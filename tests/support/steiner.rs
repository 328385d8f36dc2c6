//! A reference geodesic distance for the heat-method tests, independent of any linear solve:
//! Dijkstra on a Steiner-point graph. Every edge carries `k` evenly spaced points; inside each
//! triangle every pair of its boundary points (its vertices and the points of its three edges) is
//! joined by the straight segment, which lies on the surface. Any graph path is a surface path, so
//! the result bounds the exact polyhedral distance from above and converges to it as `k` grows.
//! Pairs on the same edge are joined too: their segment runs along the edge, as long as the chain
//! of consecutive points, so it changes nothing and keeps the enumeration simple.

use appg::Mesh;
use nalgebra::Point3;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// A heap entry ordered so that [`BinaryHeap`] pops the nearest node first.
struct Nearest {
    distance: f64,
    node: usize,
}

impl PartialEq for Nearest {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Nearest {}
impl PartialOrd for Nearest {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Nearest {
    fn cmp(&self, other: &Self) -> Ordering {
        other.distance.total_cmp(&self.distance)
    }
}

/// The Steiner graph of a mesh: nodes are the vertices, then edge `e`'s points at
/// `n_vertices + e * k + j`. Graph edges are generated per triangle while searching, not stored.
pub struct SteinerGraph<'a> {
    mesh: &'a Mesh,
    points_per_edge: usize,
    nodes: Vec<Point3<f64>>,
    /// Triangles around each vertex, CSR: `vertex_triangles[vertex_start[v]..vertex_start[v + 1]]`.
    vertex_start: Vec<usize>,
    vertex_triangles: Vec<usize>,
}

impl<'a> SteinerGraph<'a> {
    pub fn new(mesh: &'a Mesh, points_per_edge: usize) -> Self {
        let k = points_per_edge;
        let positions = mesh.positions();
        let mut nodes = positions.to_vec();
        for &[a, b] in mesh.topology().edges() {
            let (pa, pb) = (positions[a as usize], positions[b as usize]);
            nodes.extend((1..=k).map(|j| pa + (pb - pa) * (j as f64 / (k + 1) as f64)));
        }
        let mut vertex_start = vec![0; positions.len() + 1];
        for &v in mesh.triangles().iter().flatten() {
            vertex_start[v as usize + 1] += 1;
        }
        for v in 0..positions.len() {
            vertex_start[v + 1] += vertex_start[v];
        }
        let mut fill = vertex_start.clone();
        let mut vertex_triangles = vec![0; vertex_start[positions.len()]];
        for (t, tri) in mesh.triangles().iter().enumerate() {
            for &v in tri {
                vertex_triangles[fill[v as usize]] = t;
                fill[v as usize] += 1;
            }
        }
        SteinerGraph {
            mesh,
            points_per_edge: k,
            nodes,
            vertex_start,
            vertex_triangles,
        }
    }

    /// Graph distance from the nearest of `sources` to every mesh vertex.
    pub fn distance(&self, sources: &[u32]) -> Vec<f64> {
        let mut best = vec![f64::INFINITY; self.nodes.len()];
        let mut heap = BinaryHeap::new();
        for &s in sources {
            best[s as usize] = 0.0;
            heap.push(Nearest {
                distance: 0.0,
                node: s as usize,
            });
        }
        let mut around = Vec::new();
        while let Some(Nearest { distance, node }) = heap.pop() {
            if distance > best[node] {
                continue;
            }
            self.triangles_of(node, &mut around);
            for &t in &around {
                self.for_each_boundary_node(t, |next| {
                    let through = distance + (self.nodes[next] - self.nodes[node]).norm();
                    if through < best[next] {
                        best[next] = through;
                        heap.push(Nearest {
                            distance: through,
                            node: next,
                        });
                    }
                });
            }
        }
        best.truncate(self.mesh.n_vertices());
        best
    }

    fn triangles_of(&self, node: usize, out: &mut Vec<usize>) {
        out.clear();
        let n_vertices = self.mesh.n_vertices();
        if node < n_vertices {
            out.extend_from_slice(&self.vertex_triangles[self.vertex_start[node]..self.vertex_start[node + 1]]);
        } else {
            let edge = (node - n_vertices) / self.points_per_edge;
            let n_triangles = self.mesh.n_triangles();
            // A boundary edge's missing second triangle is marked by an out-of-range index.
            let sides = self.mesh.topology().edge_triangles()[edge];
            out.extend(sides.iter().map(|&t| t as usize).filter(|&t| t < n_triangles));
        }
    }

    fn for_each_boundary_node(&self, t: usize, mut visit: impl FnMut(usize)) {
        let k = self.points_per_edge;
        let n_vertices = self.mesh.n_vertices();
        for &v in &self.mesh.triangles()[t] {
            visit(v as usize);
        }
        for &e in &self.mesh.topology().triangle_edges()[t] {
            let first = n_vertices + e as usize * k;
            (first..first + k).for_each(&mut visit);
        }
    }
}
