//! Choice of the heat-step time `t`.
//!
//! One backward-Euler step from a source decays like `exp(-d / sqrt(t))` with the distance `d`, so
//! with the classic `t = m h^2` the heat at `d / h` edges from the source is about `exp(-d / (h sqrt m))`:
//! below the smallest double (1e-308) beyond ~700 edges, which a 300k-vertex tube reaches. The time
//! step is therefore the larger of `m h^2` and the value that keeps the farthest heat above
//! `exp(-MAX_DECAY)`, with the farthest distance bounded by the mesh's diameter along its edges.

use crate::mesh::Mesh;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Largest `d / sqrt(t)` allowed: exp(-500) = 7e-218 leaves a wide margin above the smallest normal
/// double for the faster decay across irregular triangles.
pub const MAX_DECAY: f64 = 500.0;

/// `max(m h^2, (diameter / MAX_DECAY)^2)` with `h` the mean edge length.
pub fn time_step(mesh: &Mesh, factor: f64, edge_lengths: &[f64]) -> f64 {
    let h = mesh.mean_edge_length();
    let diameter = edge_diameter(mesh, edge_lengths);
    (factor * h * h).max((diameter / MAX_DECAY).powi(2))
}

/// Double-sweep estimate of the largest shortest-path length along edges: the farthest vertex
/// from any vertex, then the farthest from that one. Exact on trees and very close on tubes; edge
/// paths are longer than geodesics, which errs on the safe side.
pub fn edge_diameter(mesh: &Mesh, edge_lengths: &[f64]) -> f64 {
    let n = mesh.n_vertices();
    let edges = mesh.topology().edges();
    // CSR adjacency.
    let mut start = vec![0usize; n + 1];
    for &[a, b] in edges {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut adj = vec![(0u32, 0.0f64); 2 * edges.len()];
    for (e, &[a, b]) in edges.iter().enumerate() {
        adj[fill[a as usize]] = (b, edge_lengths[e]);
        fill[a as usize] += 1;
        adj[fill[b as usize]] = (a, edge_lengths[e]);
        fill[b as usize] += 1;
    }
    let Some(first) = mesh.triangles().first().map(|t| t[0]) else {
        return 0.0;
    };
    let (far, _) = farthest(first, &start, &adj);
    farthest(far, &start, &adj).1
}

fn farthest(source: u32, start: &[usize], adj: &[(u32, f64)]) -> (u32, f64) {
    let n = start.len() - 1;
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::new();
    dist[source as usize] = 0.0;
    // Non-negative doubles order like their bit patterns.
    heap.push(Reverse((0u64, source)));
    let mut best = (source, 0.0);
    while let Some(Reverse((bits, v))) = heap.pop() {
        let d = f64::from_bits(bits);
        if d > dist[v as usize] {
            continue;
        }
        if d > best.1 {
            best = (v, d);
        }
        for &(w, l) in &adj[start[v as usize]..start[v as usize + 1]] {
            let nd = d + l;
            if nd < dist[w as usize] {
                dist[w as usize] = nd;
                heap.push(Reverse((nd.to_bits(), w)));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat_method::operators::edge_lengths;
    use nalgebra::Point3;

    #[test]
    fn diameter_of_a_strip_is_its_length_along_edges() {
        // A 1 x 10 strip of unit squares with diagonals (i, 0)-(i + 1, 1). The sweep starts at (0, 0),
        // finds (10, 1) farthest (9 + sqrt 2 away, one diagonal), and nothing is farther from there.
        let mut p = Vec::new();
        for i in 0..=10 {
            p.push(Point3::new(i as f64, 0.0, 0.0));
            p.push(Point3::new(i as f64, 1.0, 0.0));
        }
        let mut tris = Vec::new();
        for i in 0..10u32 {
            let (a, b, c, d) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
            tris.push([a, c, d]);
            tris.push([a, d, b]);
        }
        let mesh = Mesh::from_triangles(p, &tris).unwrap();
        let d = edge_diameter(&mesh, &edge_lengths(&mesh));
        assert!((d - (9.0 + 2f64.sqrt())).abs() < 1e-12, "{d}");
        let t = time_step(&mesh, 1.0, &edge_lengths(&mesh));
        assert!((t - mesh.mean_edge_length().powi(2)).abs() < 1e-12);
    }
}
