//! Fill-reducing ordering of the heat-method systems by geometric nested dissection (George 1973;
//! Miller, Teng, Thurston and Vavasis 1998 for meshes in space): a plane across a principal axis
//! splits a piece in two halves; the vertices of one half with a neighbour in the other (the
//! separator) are eliminated last, each half is ordered the same way first. Small pieces are cut at
//! the median across their longest axis; large ones (the top of the tree, whose separators become
//! the factor's largest dense blocks) search their two longest axes and the cut positions within
//! 10% of the median for the smallest separator per balance, so the cut finds a tube's narrow
//! section instead of crossing a crotch. On a tube the first separators are rings round it, later
//! ones cut patches across: O(sqrt n) separators, the fill of a planar mesh's optimal order.
//!
//! Measured on irregular (marching-cubes) branching tubes against faer's AMD
//! (`examples/ordering_fill.rs`, one numeric factorisation with the solver's supernode relaxation;
//! METIS 5 `NodeND` from `bench/ordering_probe` for reference), seconds on a quiet 2-core machine:
//!
//! | vertices | AMD: order + symbolic, numeric, factor values | this order: order (2 threads), symbolic, numeric, values | METIS: order, numeric, values |
//! |---|---|---|---|
//! | 50k | 0.043, 0.058, 2.30M | 0.022, 0.013, 0.058, 2.84M | |
//! | 300k | 0.40, 0.51, 18.7M | 0.17, 0.09, 0.46, 20.0M | 1.93, 0.75, 14.5M |
//! | 1.17M | 1.93, 3.33, 98.5M | 0.93, 0.47, 2.59, 92.5M | 9.18, 3.75, 69.2M |
//!
//! Before the search (median cuts only) the 1.17M tube's factor held 100.1M values and took 3.6-4.2
//! s. METIS's factor is a quarter smaller, but its ordering alone costs three times this whole
//! factorisation. The order uses the vertex positions and the graph only, with no random choice;
//! the two threads work on disjoint halves: the same mesh gives the same order on any machine.

use crate::mesh::adjacency;
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

/// Pieces of at most this many vertices are ordered along their principal axis instead of split
/// (8 gives 105.7M factor values at 1.17M vertices, 32 gave 110.7M).
const LEAF: usize = 8;
/// Pieces of at least this many vertices search their cut (`searched_cut`); smaller ones are cut
/// at the median across their longest axis.
const SEARCH_MIN: usize = 20_000;
/// How far from the median a searched cut may lie, as a share of the piece.
const WINDOW: f64 = 0.1;

/// The elimination order of the vertices at `positions`, adjacent along `edges`: `order[k]` is the
/// vertex eliminated `k`-th (faer's forward permutation, new to old). After the first cut the two
/// halves are ordered on two threads; the order is the same as on one.
pub fn nested_dissection(positions: &[Point3<f64>], edges: &[[u32; 2]]) -> Vec<usize> {
    let n = positions.len();
    let (start, adjacent) = adjacency(n, edges, |_, w| w);
    let graph = Graph {
        positions,
        start: &start,
        adjacent: &adjacent,
    };
    let mut scratch = Scratch::new(n);
    let order = match graph.cut((0..n as u32).collect(), &mut scratch) {
        Cut::Leaf(order) => order,
        Cut::Halves {
            rest,
            second,
            separator,
        } => {
            let (mut order, later) = std::thread::scope(|s| {
                let later = s.spawn(|| graph.dissect(second, &mut Scratch::new(n)));
                (graph.dissect(rest, &mut scratch), later.join())
            });
            order.extend(later.unwrap_or_else(|panic| std::panic::resume_unwind(panic)));
            order.extend(separator.iter().map(|&v| v as usize));
            order
        }
    };
    postordered(&order, &start, &adjacent)
}

/// The mesh graph with its vertex positions.
struct Graph<'a> {
    positions: &'a [Point3<f64>],
    start: &'a [usize],
    adjacent: &'a [u32],
}

/// Per-thread marks over all vertices.
struct Scratch {
    /// `stamp[v] == k`: v lies in the second half of the k-th split.
    stamp: Vec<usize>,
    splits: usize,
    /// A vertex's rank along a searched axis (`searched_cut`).
    rank: Vec<u32>,
}

impl Scratch {
    fn new(n: usize) -> Scratch {
        Scratch {
            stamp: vec![usize::MAX; n],
            splits: 0,
            rank: vec![UNRANKED; n],
        }
    }
}

/// One piece cut: ordered outright when small, else its two halves and the separator between
/// them (`rest` may be empty: every vertex of the first half touched the second).
enum Cut {
    Leaf(Vec<usize>),
    Halves {
        rest: Vec<u32>,
        second: Vec<u32>,
        separator: Vec<u32>,
    },
}

impl Graph<'_> {
    fn neighbours(&self, v: u32) -> &[u32] {
        &self.adjacent[self.start[v as usize]..self.start[v as usize + 1]]
    }

    /// The elimination order of `piece`: each piece's halves before its separator, depth first.
    fn dissect(&self, piece: Vec<u32>, scratch: &mut Scratch) -> Vec<usize> {
        let mut order = Vec::with_capacity(piece.len());
        let mut stack = vec![Task::Split(piece)];
        while let Some(task) = stack.pop() {
            let piece = match task {
                Task::Emit(vertices) => {
                    order.extend(vertices.iter().map(|&v| v as usize));
                    continue;
                }
                Task::Split(piece) => piece,
            };
            match self.cut(piece, scratch) {
                Cut::Leaf(leaf) => order.extend(leaf),
                Cut::Halves {
                    rest,
                    second,
                    separator,
                } => {
                    stack.push(Task::Emit(separator));
                    stack.push(Task::Split(second));
                    if !rest.is_empty() {
                        stack.push(Task::Split(rest));
                    }
                }
            }
        }
        order
    }

    fn cut(&self, piece: Vec<u32>, scratch: &mut Scratch) -> Cut {
        let positions = self.positions;
        if piece.len() <= LEAF {
            let mut keyed = keyed(positions, &piece, &principal_axes(positions, &piece)[0]);
            keyed.sort_unstable_by(by_key);
            return Cut::Leaf(keyed.iter().map(|&(_, v)| v as usize).collect());
        }
        let (keyed, half) = match piece.len() >= SEARCH_MIN {
            true => self.searched_cut(&piece, &mut scratch.rank),
            false => median_cut(keyed(positions, &piece, &principal_axes(positions, &piece)[0])),
        };
        let (first, second) = keyed.split_at(half);
        let split = scratch.splits;
        scratch.splits += 1;
        for &(_, v) in second {
            scratch.stamp[v as usize] = split;
        }
        let (separator, rest) = first
            .iter()
            .map(|&(_, v)| v)
            .partition(|&v| self.neighbours(v).iter().any(|&w| scratch.stamp[w as usize] == split));
        Cut::Halves {
            rest,
            second: second.iter().map(|&(_, v)| v).collect(),
            separator,
        }
    }

    /// The cut of a large piece, across one of its two longest principal axes, at the position
    /// within `WINDOW` of the median where the vertex separator is smallest for the balance it
    /// gives (the least `|S| / (f (1 - f))`, f the first half's share). Returns the keys, ordered so
    /// that the first `half` lie below the rest.
    fn searched_cut(&self, piece: &[u32], rank: &mut [u32]) -> (Keyed, usize) {
        let m = piece.len();
        let lo = ((0.5 - WINDOW) * m as f64) as usize;
        let hi = ((0.5 + WINDOW) * m as f64) as usize;
        let mut best: Option<(f64, Keyed, usize)> = None;
        for axis in principal_axes(self.positions, piece).into_iter().take(2) {
            let mut keyed = keyed(self.positions, piece, &axis);
            // Only the window is sorted: below it and above it the exact order does not matter.
            keyed.select_nth_unstable_by(lo, by_key);
            keyed[lo..].select_nth_unstable_by(hi - lo, by_key);
            keyed[lo..hi].sort_unstable_by(by_key);
            let found = self.smallest_separator(&keyed, lo, hi, rank);
            if let Some((score, c)) = found.filter(|f| best.as_ref().is_none_or(|b| f.0 < b.0)) {
                best = Some((score, keyed, c));
            }
        }
        match best {
            Some((_, keyed, c)) => (keyed, c),
            None => median_cut(keyed(self.positions, piece, &Vector3::x())),
        }
    }

    /// The cut `c` in `lo..=hi` of `keyed` (sorted in that window) with the least separator per
    /// balance, and that score.
    fn smallest_separator(&self, keyed: &Keyed, lo: usize, hi: usize, rank: &mut [u32]) -> Option<(f64, usize)> {
        let m = keyed.len();
        for (r, &(_, v)) in keyed.iter().enumerate() {
            rank[v as usize] = match r {
                _ if r < lo => BEFORE,
                _ if r < hi => r as u32,
                _ => AFTER,
            };
        }
        // `change[c - lo]`: separator vertices gained minus those lost from cut c - 1 to cut c. A
        // vertex of rank r lies in the separator of every cut c with r < c <= its farthest
        // neighbour's rank (the first half being the ranks below c).
        let mut change = vec![0i64; hi - lo + 2];
        for (r, &(_, v)) in keyed[..hi].iter().enumerate() {
            let far = self
                .neighbours(v)
                .iter()
                .map(|&w| rank[w as usize])
                .filter(|&q| q != UNRANKED && q != BEFORE)
                .map(|q| if q == AFTER { hi } else { q as usize })
                .max();
            if let Some(far) = far.filter(|&f| f > r && f >= lo) {
                change[(r + 1).max(lo) - lo] += 1;
                change[far + 1 - lo] -= 1;
            }
        }
        for &(_, v) in keyed {
            rank[v as usize] = UNRANKED;
        }
        let mut separator = 0i64;
        let mut best: Option<(f64, usize)> = None;
        for c in lo..=hi {
            separator += change[c - lo];
            let f = c as f64 / m as f64;
            let score = separator as f64 / (f * (1.0 - f));
            if c > 0 && best.is_none_or(|b| score < b.0) {
                best = Some((score, c));
            }
        }
        best
    }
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

/// A piece's vertices, each with its coordinate along an axis.
type Keyed = Vec<(f64, u32)>;

/// `rank` of a vertex outside the piece being cut.
const UNRANKED: u32 = u32::MAX;
/// `rank` of a piece's vertex before the search window (`BEFORE`) and after it (`AFTER`).
const BEFORE: u32 = u32::MAX - 2;
const AFTER: u32 = u32::MAX - 1;

fn by_key(a: &(f64, u32), b: &(f64, u32)) -> std::cmp::Ordering {
    a.0.total_cmp(&b.0).then(a.1.cmp(&b.1))
}

/// The piece's vertices with their coordinate along `axis`.
fn keyed(positions: &[Point3<f64>], piece: &[u32], axis: &Vector3<f64>) -> Keyed {
    piece
        .iter()
        .map(|&v| (positions[v as usize].coords.dot(axis), v))
        .collect()
}

/// `keyed` split at its median: the first `half` entries lie below the rest.
fn median_cut(mut keyed: Keyed) -> (Keyed, usize) {
    let half = keyed.len() / 2;
    keyed.select_nth_unstable_by(half, by_key);
    (keyed, half)
}

enum Task {
    Split(Vec<u32>),
    Emit(Vec<u32>),
}

/// The directions of the points' spread, largest first (the covariance's eigenvectors); the x
/// axis alone when they are not finite.
fn principal_axes(positions: &[Point3<f64>], piece: &[u32]) -> Vec<Vector3<f64>> {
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
    let mut axes: Vec<(f64, Vector3<f64>)> = (0..3)
        .map(|k| (eigen.eigenvalues[k], eigen.eigenvectors.column(k).into_owned()))
        .filter(|(_, a)| a.iter().all(|c| c.is_finite()) && a.norm() > 0.0)
        .collect();
    axes.sort_by(|a, b| b.0.total_cmp(&a.0));
    match axes.is_empty() {
        true => vec![Vector3::x()],
        false => axes.into_iter().map(|(_, a)| a).collect(),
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

    /// A strip of unit squares, 300 columns of 81 vertices, narrowed to 11 vertices at columns
    /// 133-135: large enough that its cut is searched, the neck within the window of the median.
    fn necked_strip() -> (Vec<Point3<f64>>, Vec<[u32; 2]>) {
        let height = |i: usize| if (133..=135).contains(&i) { 10 } else { 80 };
        let mut id = vec![vec![None; 81]; 300];
        let mut positions = Vec::new();
        for (i, column) in id.iter_mut().enumerate() {
            for (j, slot) in column.iter_mut().enumerate().take(height(i) + 1) {
                *slot = Some(positions.len() as u32);
                positions.push(Point3::new(i as f64, j as f64, 0.0));
            }
        }
        let mut edges = Vec::new();
        for i in 0..300 {
            for j in 0..=80 {
                let Some(a) = id[i][j] else { continue };
                let right = id.get(i + 1).and_then(|c| c[j]);
                let up = id[i].get(j + 1).copied().flatten();
                let diagonal = id.get(i + 1).and_then(|c| c.get(j + 1).copied().flatten());
                edges.extend([right, up, diagonal].into_iter().flatten().map(|b| [a, b]));
            }
        }
        (positions, edges)
    }

    #[test]
    fn a_large_piece_is_cut_at_its_neck_not_at_its_median() {
        let (p, e) = necked_strip();
        assert!(p.len() >= SEARCH_MIN, "{} vertices", p.len());
        let order = nested_dissection(&p, &e);
        let mut seen = vec![false; p.len()];
        order.iter().for_each(|&v| seen[v] = true);
        assert!(seen.iter().all(|&s| s) && order.len() == p.len(), "a permutation");
        // The first separator is eliminated last: one column of the neck (11 vertices), where the
        // median cut would take a full column of 81 near column 150.
        let last = &order[order.len() - 11..];
        let x = p[last[0]].x;
        assert!((133.0..=135.0).contains(&x), "cut at column {x}");
        assert!(last.iter().all(|&v| p[v].x == x), "one column: {last:?}");
        assert_ne!(p[order[order.len() - 12]].x, x, "and nothing more of it");
        assert_eq!(order, nested_dissection(&p, &e), "deterministic");
    }
}
