//! Choice of the heat-step time `t`.
//!
//! One backward-Euler step from a source decays like `exp(-d / sqrt(t))` with the distance `d`, so
//! with the classic `t = m h^2` the heat at `d / h` edges from the source is about `exp(-d / (h sqrt m))`:
//! below the smallest double (1e-308) beyond ~700 edges, which a 300k-vertex tube reaches. The time
//! step is therefore the larger of `m h^2` and the value that keeps the farthest heat above
//! `exp(-MAX_DECAY)`, with the farthest distance bounded by the mesh's diameter along its edges.

use crate::mesh::adjacency;
use crate::mesh::Mesh;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Largest `d / sqrt(t)` allowed: exp(-500) = 7e-218 leaves a wide margin above the smallest normal
/// double for the faster decay across irregular triangles.
pub const MAX_DECAY: f64 = 500.0;

/// `max(m h^2, (diameter / MAX_DECAY)^2)` with `h` the mean edge length and the diameter estimated along edges ([`EdgeGraph`]). The
/// diameter matters only beyond `MAX_DECAY h sqrt(m)`, and the first sweep's farthest distance
/// bounds it by twice that distance (triangle inequality): where that bound is below, the second
/// sweep cannot change `t` and is left out: on the 5.4k-vertex two-branch prototype the first
/// sweep reaches 792 mm and the limit is 6645 mm, on a 50k-vertex tube 779 and 2401 mm; the
/// 1.17M-vertex tube (limit 497 mm, diameter 813 mm) takes both sweeps and the larger step.
pub fn time_step(mesh: &Mesh, factor: f64, edge_lengths: &[f64]) -> f64 {
    let h = mesh.mean_edge_length();
    let classic = factor * h * h;
    let Some(graph) = EdgeGraph::new(mesh, edge_lengths) else {
        return classic;
    };
    let (far, reach) = graph.farthest(graph.first);
    if 2.0 * reach <= MAX_DECAY * classic.sqrt() {
        return classic;
    }
    classic.max((graph.farthest(far).1 / MAX_DECAY).powi(2))
}

/// The edges as a weighted adjacency (CSR), with a vertex to start the sweeps from. The diameter
/// is estimated by a double sweep: the farthest vertex from any vertex, then the farthest from
/// that one. Exact on trees and very close on tubes; edge paths are longer than geodesics, which
/// errs on the safe side.
struct EdgeGraph {
    start: Vec<usize>,
    adj: Vec<(u32, f64)>,
    first: u32,
}

impl EdgeGraph {
    /// None for a mesh without triangles.
    fn new(mesh: &Mesh, edge_lengths: &[f64]) -> Option<EdgeGraph> {
        let first = mesh.triangles().first()?[0];
        let (start, adj) = adjacency(mesh.n_vertices(), mesh.topology().edges(), |e, w| (w, edge_lengths[e]));
        Some(EdgeGraph { start, adj, first })
    }

    /// The vertex farthest from `source` along edges, and its distance.
    fn farthest(&self, source: u32) -> (u32, f64) {
        let (start, adj) = (&self.start, &self.adj);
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
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat_method::operators::edge_lengths;
    use nalgebra::Point3;

    /// A 1 x 10 strip of unit squares with diagonals (i, 0)-(i + 1, 1).
    fn strip() -> Mesh {
        let mut p = Vec::new();
        for i in 0..=10 {
            p.push(Point3::new(i as f64, 0.0, 0.0));
            p.push(Point3::new(i as f64, 1.0, 0.0));
        }
        let tris: Vec<[u32; 3]> = (0..10u32)
            .flat_map(|i| [[2 * i, 2 * i + 2, 2 * i + 3], [2 * i, 2 * i + 3, 2 * i + 1]])
            .collect();
        Mesh::from_triangles(p, &tris).unwrap()
    }

    /// The double sweep's diameter, both sweeps always run.
    fn edge_diameter(mesh: &Mesh, edge_lengths: &[f64]) -> f64 {
        let g = EdgeGraph::new(mesh, edge_lengths).unwrap();
        let (far, _) = g.farthest(g.first);
        g.farthest(far).1
    }

    #[test]
    fn diameter_of_a_strip_is_its_length_along_edges() {
        // The sweep starts at (0, 0), finds (10, 1) farthest (9 + sqrt 2 away, one diagonal), and
        // nothing is farther from there.
        let mesh = strip();
        let d = edge_diameter(&mesh, &edge_lengths(&mesh));
        assert!((d - (9.0 + 2f64.sqrt())).abs() < 1e-12, "{d}");
        let t = time_step(&mesh, 1.0, &edge_lengths(&mesh));
        assert!((t - mesh.mean_edge_length().powi(2)).abs() < 1e-12);
    }

    #[test]
    fn the_one_sweep_shortcut_gives_the_double_sweeps_step() {
        // The strip's diameter is 9.5 mean edge lengths: a factor of 1e-4 puts the limit
        // MAX_DECAY h sqrt(m) at 5 h (the diameter raises t), 4e-4 at 10 h (the second sweep
        // runs and leaves t), 1 at 500 h (the shortcut).
        let mesh = strip();
        let lengths = edge_lengths(&mesh);
        let h = mesh.mean_edge_length();
        let diameter = edge_diameter(&mesh, &lengths);
        for factor in [1e-4, 4e-4, 1.0] {
            let expected = (factor * h * h).max((diameter / MAX_DECAY).powi(2));
            assert_eq!(time_step(&mesh, factor, &lengths), expected, "factor {factor}");
        }
        assert!(time_step(&mesh, 1e-4, &lengths) > 1e-4 * h * h);
    }
}
