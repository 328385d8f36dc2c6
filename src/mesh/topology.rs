//! Edges, edge-triangle adjacency, manifoldness and orientation checks, components, boundary loops.

use super::boundary::BoundaryLoop;
use crate::error::{Error, Result};
use nalgebra::Point3;

/// Marks the missing second triangle of a boundary edge.
pub const NO_TRIANGLE: u32 = u32::MAX;

/// Combinatorial structure of a validated mesh.
#[derive(Debug, Clone)]
pub struct Topology {
    edges: Vec<[u32; 2]>,
    edge_triangles: Vec<[u32; 2]>,
    triangle_edges: Vec<[u32; 3]>,
    boundary_loops: Vec<BoundaryLoop>,
    n_referenced_vertices: usize,
}

impl Topology {
    /// Unique undirected edges, each as `[a, b]` with `a < b`.
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }
    /// The one or two triangles of each edge; the second is [`NO_TRIANGLE`] on the boundary.
    pub fn edge_triangles(&self) -> &[[u32; 2]] {
        &self.edge_triangles
    }
    /// For triangle `t = [a, b, c]`, the edges `ab`, `bc`, `ca` (indices into [`Topology::edges`]).
    pub fn triangle_edges(&self) -> &[[u32; 3]] {
        &self.triangle_edges
    }
    pub fn boundary_loops(&self) -> &[BoundaryLoop] {
        &self.boundary_loops
    }
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        self.edge_triangles[e][1] == NO_TRIANGLE
    }
    /// V - E + F over the referenced vertices.
    pub fn euler_characteristic(&self) -> i64 {
        self.n_referenced_vertices as i64 - self.edges.len() as i64 + self.triangle_edges.len() as i64
    }
    /// Genus of the (single, connected) surface: chi = 2 - 2g - b.
    pub fn genus(&self) -> i64 {
        (2 - self.euler_characteristic() - self.boundary_loops.len() as i64) / 2
    }

    /// Builds and checks the topology. `face_of` maps a triangle to its input face for messages.
    pub(crate) fn build(positions: &[Point3<f64>], triangles: &[[u32; 3]], face_of: &[u32]) -> Result<Self> {
        let n = positions.len();
        let half = half_edges_by_edge(n, triangles);
        let mut edges = Vec::with_capacity(half.len() / 2 + 1);
        let mut edge_triangles = Vec::with_capacity(half.len() / 2 + 1);
        let mut triangle_edges = vec![[0u32; 3]; triangles.len()];
        let mut i = 0;
        while i < half.len() {
            let (a, b) = (half[i].0, half[i].1);
            let mut j = i;
            while j < half.len() && half[j].0 == a && half[j].1 == b {
                j += 1;
            }
            let group = &half[i..j];
            if group.len() > 2 {
                let faces: Vec<String> = group.iter().map(|h| face_of[h.2 as usize].to_string()).collect();
                return Err(Error::InvalidMesh(format!(
                    "non-manifold edge ({a}, {b}): shared by {} faces ({})",
                    group.len(),
                    faces.join(", ")
                )));
            }
            if group.len() == 2 {
                let dir = |h: &(u32, u32, u32, u8)| triangles[h.2 as usize][h.3 as usize] == a;
                if dir(&group[0]) == dir(&group[1]) {
                    return Err(Error::InvalidMesh(format!(
                        "inconsistent orientation: faces {} and {} both traverse edge ({a}, {b}) in the same direction",
                        face_of[group[0].2 as usize], face_of[group[1].2 as usize]
                    )));
                }
            }
            let e = edges.len() as u32;
            edges.push([a, b]);
            let second = group.get(1).map_or(NO_TRIANGLE, |h| h.2);
            edge_triangles.push([group[0].2, second]);
            for h in group {
                triangle_edges[h.2 as usize][h.3 as usize] = e;
            }
            i = j;
        }
        check_vertex_fans(n, triangles, &edges, &edge_triangles)?;
        let referenced = referenced_vertices(n, triangles);
        let n_referenced_vertices = referenced.iter().filter(|&&r| r).count();
        check_single_component(n, triangles, &referenced)?;
        let boundary_loops = BoundaryLoop::trace_all(positions, triangles, &edges, &edge_triangles, &triangle_edges)?;
        if boundary_loops.is_empty() {
            return Err(Error::InvalidMesh(
                "the mesh has no boundary (it is closed); appg needs the open tube ends as source and sinks".into(),
            ));
        }
        Ok(Topology {
            edges,
            edge_triangles,
            triangle_edges,
            boundary_loops,
            n_referenced_vertices,
        })
    }
}

/// Every half-edge as `(a, b, triangle, corner)` with `a < b` its undirected edge, in increasing
/// order: the two sides of each edge next to each other. A counting sort on `a`, then each vertex's
/// few half-edges sorted in place (a comparison sort of all of them took 0.5 s at 1.2M vertices).
fn half_edges_by_edge(n: usize, triangles: &[[u32; 3]]) -> Vec<(u32, u32, u32, u8)> {
    let sides = |t: usize, tri: [u32; 3]| {
        (0..3u8).map(move |i| {
            let (a, b) = (tri[i as usize], tri[(i as usize + 1) % 3]);
            (a.min(b), a.max(b), t as u32, i)
        })
    };
    let mut start = vec![0usize; n + 1];
    for (t, tri) in triangles.iter().enumerate() {
        for (a, ..) in sides(t, *tri) {
            start[a as usize + 1] += 1;
        }
    }
    for v in 0..n {
        start[v + 1] += start[v];
    }
    let mut next = start.clone();
    let mut half = vec![(0u32, 0u32, 0u32, 0u8); 3 * triangles.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for h in sides(t, *tri) {
            half[next[h.0 as usize]] = h;
            next[h.0 as usize] += 1;
        }
    }
    for v in 0..n {
        half[start[v]..start[v + 1]].sort_unstable();
    }
    half
}

pub(crate) fn referenced_vertices(n: usize, triangles: &[[u32; 3]]) -> Vec<bool> {
    let mut used = vec![false; n];
    for tri in triangles {
        for &v in tri {
            used[v as usize] = true;
        }
    }
    used
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        parent[ra.max(rb) as usize] = ra.min(rb);
    }
}

/// A manifold vertex has all its corners in one fan (corners joined across shared edges).
fn check_vertex_fans(n: usize, triangles: &[[u32; 3]], edges: &[[u32; 2]], edge_tris: &[[u32; 2]]) -> Result<()> {
    let corner = |t: u32, v: u32| -> u32 {
        let k = triangles[t as usize].iter().position(|&x| x == v).unwrap_or(0);
        3 * t + k as u32
    };
    let mut parent: Vec<u32> = (0..3 * triangles.len() as u32).collect();
    for (e, &[a, b]) in edges.iter().enumerate() {
        let [t1, t2] = edge_tris[e];
        if t2 == NO_TRIANGLE {
            continue;
        }
        union(&mut parent, corner(t1, a), corner(t2, a));
        union(&mut parent, corner(t1, b), corner(t2, b));
    }
    let mut root_of_vertex = vec![u32::MAX; n];
    for (t, tri) in triangles.iter().enumerate() {
        for (k, &v) in tri.iter().enumerate() {
            let r = find(&mut parent, 3 * t as u32 + k as u32);
            let slot = &mut root_of_vertex[v as usize];
            if *slot == u32::MAX {
                *slot = r;
            } else if *slot != r {
                return Err(Error::InvalidMesh(format!(
                    "non-manifold vertex {v}: its faces form more than one fan (two sheets touch there)"
                )));
            }
        }
    }
    Ok(())
}

fn check_single_component(n: usize, triangles: &[[u32; 3]], referenced: &[bool]) -> Result<()> {
    let mut parent: Vec<u32> = (0..n as u32).collect();
    for tri in triangles {
        union(&mut parent, tri[0], tri[1]);
        union(&mut parent, tri[1], tri[2]);
    }
    let mut roots: Vec<u32> = (0..n as u32)
        .filter(|&v| referenced[v as usize])
        .map(|v| find(&mut parent, v))
        .collect();
    roots.sort_unstable();
    let mut sizes: Vec<usize> = Vec::new();
    let mut i = 0;
    while i < roots.len() {
        let j = roots[i..].iter().take_while(|&&r| r == roots[i]).count();
        sizes.push(j);
        i += j;
    }
    if sizes.len() > 1 {
        sizes.sort_unstable_by(|a, b| b.cmp(a));
        let shown: Vec<String> = sizes.iter().take(5).map(|s| s.to_string()).collect();
        return Err(Error::InvalidMesh(format!(
            "the mesh has {} connected components (vertex counts {}{}); appg needs one connected tube",
            sizes.len(),
            shown.join(", "),
            if sizes.len() > 5 { ", ..." } else { "" }
        )));
    }
    Ok(())
}

/// CSR adjacency of `n` vertices along `edges`: the entries of `v` are
/// `entries[start[v]..start[v + 1]]`, `entry(e, w)` for each edge `e` joining `v` to `w`, in edge
/// order (so the same edges give the same lists on any machine).
pub(crate) fn adjacency<T: Clone + Default>(
    n: usize,
    edges: &[[u32; 2]],
    entry: impl Fn(usize, u32) -> T,
) -> (Vec<usize>, Vec<T>) {
    let mut start = vec![0usize; n + 1];
    for &[a, b] in edges {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut entries = vec![T::default(); start[n]];
    for (e, &[a, b]) in edges.iter().enumerate() {
        entries[fill[a as usize]] = entry(e, b);
        fill[a as usize] += 1;
        entries[fill[b as usize]] = entry(e, a);
        fill[b as usize] += 1;
    }
    (start, entries)
}
