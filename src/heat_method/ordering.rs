//! Fill-reducing ordering of the heat-method systems by geometric nested dissection (George 1973;
//! Miller, Teng, Thurston and Vavasis 1998 for meshes in space): a plane through the median of a
//! piece, across its longest principal axis, splits it in two halves; the vertices of one half
//! with a neighbour in the other (the separator) are eliminated last, each half is ordered the
//! same way first. On a tube the first separators are rings round it, later ones cut patches
//! across: O(sqrt n) separators, the fill of a planar mesh's optimal order.
//!
//! Measured on irregular (marching-tetrahedra) two-branch tubes against faer's AMD
//! (`examples/ordering_fill.rs`; METIS 5 `NodeND` in `bench/ordering_probe`), CPU seconds on one
//! core of a loaded 2-core machine, order + symbolic + one numeric factorisation:
//!
//! | vertices | AMD: s, factor values | this order: s, factor values | METIS: s, factor values |
//! |---|---|---|---|
//! | 50k | 0.18, 2.50M | 0.14, 3.30M | 0.55, 1.99M |
//! | 300k | 1.66, 20.4M | 1.19, 23.9M | 3.7, 14.8M |
//! | 1.17M | 9.5, 99.2M | 7.3, 105.7M | 18.4, 65.5M |
//!
//! Faster than AMD from 50k vertices on (its ordering is 3x cheaper and its dense separator
//! blocks factor faster), at 6-30% more factor memory; METIS's factor is a third smaller but its
//! ordering costs more than the whole AMD factorisation. The order uses the vertex positions and
//! the graph only, with no random choice: the same mesh gives the same order on any machine.

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

/// Pieces of at most this many vertices are ordered along their principal axis instead of split
/// (8 gives 105.7M factor values at 1.17M vertices, 32 gave 110.7M).
const LEAF: usize = 8;

/// The elimination order of the vertices at `positions`, adjacent along `edges`: `order[k]` is the
/// vertex eliminated `k`-th (faer's forward permutation, new to old).
pub fn nested_dissection(positions: &[Point3<f64>], edges: &[[u32; 2]]) -> Vec<usize> {
    let n = positions.len();
    let (start, adjacent) = adjacency(n, edges);
    let mut order = Vec::with_capacity(n);
    // `stamp[v] == k`: v lies in the second half of the k-th split.
    let mut stamp = vec![usize::MAX; n];
    let mut splits = 0;
    // Depth first: each piece's halves are ordered before its separator.
    let mut stack = vec![Task::Split((0..n as u32).collect())];
    while let Some(task) = stack.pop() {
        let piece = match task {
            Task::Emit(vertices) => {
                order.extend(vertices.iter().map(|&v| v as usize));
                continue;
            }
            Task::Split(piece) => piece,
        };
        let axis = principal_axis(positions, &piece);
        let mut keyed: Vec<(f64, u32)> = piece
            .iter()
            .map(|&v| (positions[v as usize].coords.dot(&axis), v))
            .collect();
        let by_key = |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if keyed.len() <= LEAF {
            keyed.sort_unstable_by(by_key);
            order.extend(keyed.iter().map(|&(_, v)| v as usize));
            continue;
        }
        let half = keyed.len() / 2;
        keyed.select_nth_unstable_by(half, by_key);
        let (first, second) = keyed.split_at(half);
        for &(_, v) in second {
            stamp[v as usize] = splits;
        }
        let (separator, rest): (Vec<u32>, Vec<u32>) = first.iter().map(|&(_, v)| v).partition(|&v| {
            adjacent[start[v as usize]..start[v as usize + 1]]
                .iter()
                .any(|&w| stamp[w as usize] == splits)
        });
        splits += 1;
        stack.push(Task::Emit(separator));
        stack.push(Task::Split(second.iter().map(|&(_, v)| v).collect()));
        if !rest.is_empty() {
            stack.push(Task::Split(rest));
        }
    }
    postordered(&order, &start, &adjacent)
}

/// `order` renumbered in a postorder of its elimination tree: the same fill, and every subtree a
/// contiguous range of the order (a half whose vertices fall apart into pieces would otherwise
/// interleave their subtrees, which the parallel solve of `cholesky.rs` cannot split).
fn postordered(order: &[usize], start: &[usize], adjacent: &[u32]) -> Vec<usize> {
    const NONE: usize = usize::MAX;
    let n = order.len();
    let mut position = vec![0usize; n];
    for (k, &v) in order.iter().enumerate() {
        position[v] = k;
    }
    // Liu's algorithm with path compression, on the order's positions.
    let (mut parent, mut ancestor) = (vec![NONE; n], vec![NONE; n]);
    for (k, &v) in order.iter().enumerate() {
        for &w in &adjacent[start[v]..start[v + 1]] {
            let mut r = position[w as usize];
            if r >= k {
                continue;
            }
            while ancestor[r] != NONE && ancestor[r] != k {
                let next = ancestor[r];
                ancestor[r] = k;
                r = next;
            }
            if ancestor[r] == NONE {
                ancestor[r] = k;
                parent[r] = k;
            }
        }
    }
    // Children in increasing order, then a depth-first walk from each root in increasing order.
    let mut children_start = vec![0usize; n + 1];
    for &p in parent.iter().filter(|&&p| p != NONE) {
        children_start[p + 1] += 1;
    }
    for i in 0..n {
        children_start[i + 1] += children_start[i];
    }
    let mut fill = children_start.clone();
    let mut children = vec![0usize; children_start[n]];
    for (c, &p) in parent.iter().enumerate() {
        if p != NONE {
            children[fill[p]] = c;
            fill[p] += 1;
        }
    }
    let mut post = Vec::with_capacity(n);
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for root in (0..n).filter(|&k| parent[k] == NONE) {
        stack.push((root, children_start[root]));
        while let Some(&mut (node, ref mut next)) = stack.last_mut() {
            if *next < children_start[node + 1] {
                let child = children[*next];
                *next += 1;
                stack.push((child, children_start[child]));
            } else {
                post.push(order[node]);
                stack.pop();
            }
        }
    }
    post
}

enum Task {
    Split(Vec<u32>),
    Emit(Vec<u32>),
}

/// CSR adjacency: the neighbours of `v` are `adjacent[start[v]..start[v + 1]]`.
fn adjacency(n: usize, edges: &[[u32; 2]]) -> (Vec<usize>, Vec<u32>) {
    let mut start = vec![0usize; n + 1];
    for &[a, b] in edges {
        start[a as usize + 1] += 1;
        start[b as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut adjacent = vec![0u32; start[n]];
    for &[a, b] in edges {
        adjacent[fill[a as usize]] = b;
        fill[a as usize] += 1;
        adjacent[fill[b as usize]] = a;
        fill[b as usize] += 1;
    }
    (start, adjacent)
}

/// The unit direction of largest spread of the points (the covariance's top eigenvector).
fn principal_axis(positions: &[Point3<f64>], piece: &[u32]) -> Vector3<f64> {
    let count = piece.len().max(1) as f64;
    let mean = piece
        .iter()
        .fold(Vector3::zeros(), |s, &v| s + positions[v as usize].coords)
        / count;
    let covariance = piece.iter().fold(Matrix3::zeros(), |s, &v| {
        let d = positions[v as usize].coords - mean;
        s + d * d.transpose()
    });
    let eigen = SymmetricEigen::new(covariance);
    let top = eigen.eigenvalues.imax();
    let axis = eigen.eigenvectors.column(top).into_owned();
    if axis.iter().all(|c| c.is_finite()) && axis.norm() > 0.0 {
        axis
    } else {
        Vector3::x()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `w x h` grid of unit squares split along one diagonal.
    fn grid(w: usize, h: usize) -> (Vec<Point3<f64>>, Vec<[u32; 2]>) {
        let id = |i: usize, j: usize| (j * (w + 1) + i) as u32;
        let positions = (0..=h)
            .flat_map(|j| (0..=w).map(move |i| Point3::new(i as f64, j as f64, 0.0)))
            .collect();
        let mut edges = Vec::new();
        for j in 0..=h {
            for i in 0..=w {
                if i < w {
                    edges.push([id(i, j), id(i + 1, j)]);
                }
                if j < h {
                    edges.push([id(i, j), id(i, j + 1)]);
                }
                if i < w && j < h {
                    edges.push([id(i, j), id(i + 1, j + 1)]);
                }
            }
        }
        (positions, edges)
    }

    #[test]
    fn the_order_is_a_permutation_ending_with_the_first_separator() {
        let (p, e) = grid(99, 9);
        let order = nested_dissection(&p, &e);
        let mut seen = vec![false; p.len()];
        for &v in &order {
            assert!(!seen[v], "vertex {v} twice");
            seen[v] = true;
        }
        assert!(seen.iter().all(|&s| s), "every vertex ordered");
        // A 100 x 10 strip is cut across its length first, at the median between columns 49 and
        // 50: the last 10 vertices are column 49.
        let last: Vec<f64> = order[order.len() - 10..].iter().map(|&v| p[v].x).collect();
        assert!(last.iter().all(|&x| x == last[0]), "first separator: {last:?}");
        assert_eq!(last[0], 49.0, "at the median");
        assert_eq!(order, nested_dissection(&p, &e), "deterministic");
    }

    #[test]
    fn separators_disconnect_the_halves() {
        // 60 x 41 vertices: the median falls between two columns.
        let (p, e) = grid(59, 40);
        let order = nested_dissection(&p, &e);
        let n = p.len();
        // The last separator: every path from the left half to the right half crosses it.
        let mut position = vec![0usize; n];
        for (k, &v) in order.iter().enumerate() {
            position[v] = k;
        }
        let separator_len = (0..n).rev().take_while(|&k| p[order[k]].x == p[order[n - 1]].x).count();
        let cut = n - separator_len;
        let side = |v: usize| p[v].x < p[order[n - 1]].x;
        for &[a, b] in &e {
            let (a, b) = (a as usize, b as usize);
            if position[a] < cut && position[b] < cut {
                assert_eq!(side(a), side(b), "edge {a}-{b} crosses the separator");
            }
        }
    }
}
