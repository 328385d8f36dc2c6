//! Weaving (paper Fig. 8): the struts of the lattice, in printing order, as one walk per layer.
//!
//! The paper weaves pairs of node lists with the pattern {0;1} (one node from each list in turn):
//! (a) internal/external of a layer, (b) along a layer, (c) lower/upper layer, internal and external,
//! (d) internal lower/external upper. Printed pass by pass those zigzags would need travels or
//! doubled struts between passes, so here all the zigzags of one layer step are interleaved column by
//! column into a single walk (an Euler trail of the step's struts): per column k, with L the lower
//! and U the new layer, I internal, E external, k' the next column:
//!
//! ```text
//! E_L[k] -> E_U[k]   (c)     I_U[k] -> E_U[k]   (a)     I_U[k] -> I_L[k']  (c)
//! E_U[k] -> I_L[k]   (d)     E_U[k] -> I_U[k']  (a)     I_L[k'] -> E_U[k]  (d)
//! I_L[k] -> I_U[k]   (c)     I_U[k'] -> I_U[k]  (b)     E_U[k] -> E_L[k']  (c)
//! ```
//!
//! The walk ends at E_L[k'], where the next column starts. The last column omits its final strut so
//! the layer ends on the new layer (E_U), where the next layer's walk starts: the start column turns
//! by one per layer (a spiral seam) and every strut is printed once. The build-plate layer has no
//! lower layer: E[k] -> I[k] -> I[k'] -> E[k] -> E[k'] (a, b, a, b). At a joint, a child's lower
//! layer is its articulated base, an arc of the parent ring: the column at the arc's ends is walked
//! last and without the struts that would cross the crotch (I_U[k] -> E_U[k], I_U[k] -> I_L[k'],
//! I_L[k'] -> E_U[k], E_U[k] -> E_L[k']): E_L -> E_U -> I_L -> I_U -> I_U[k'] -> E_U. The walk from
//! the parent's last node to the child's first goes along the parent's external ring (b), which no
//! layer step uses.
//!
//! Where a branch's node count changes between two layers (a count-transition step), the columns
//! above are the rungs of [`rung_pairs`]: each node of the smaller ring paired with the
//! proportionally nearest node of the larger one. Per rung the walk is the one above, the diagonal
//! going to the next rung's lower node; upper nodes without a rung are zigzagged over on the way
//! to the next rung (I -> E -> I' .. then back along the internal ring), lower nodes without one
//! stay as printed below. Equal counts give the rungs (k, k), the plain walk.

use super::CurveRing;
use super::StrutKind;
use nalgebra::Point3;
use serde::Serialize;
use std::collections::HashSet;

/// A strut, directed as printed: from node `a` to node `b`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Strut {
    pub a: u32,
    pub b: u32,
    pub kind: StrutKind,
    /// The curve whose layer step prints this strut.
    pub curve: u32,
}

/// The layer beneath a curve's layer step.
#[derive(Debug, Clone, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Beneath {
    /// First layer of a root branch: on the build plate.
    Plate,
    /// The layer of curve `curve`; `columns[k]` (when articulated) is the node column of that curve
    /// under column k of this one, else column k itself.
    Curve { curve: u32, columns: Option<Vec<u32>> },
}

/// Everything the weave reads.
pub struct WeaveInput<'a> {
    pub rings: &'a [CurveRing],
    pub beneath: &'a [Beneath],
    pub positions: &'a [Point3<f64>],
    pub order: &'a [u32],
    /// Pattern {1;0}: the zigzags lean the other way (columns walked against the curve orientation).
    pub reverse: bool,
}

/// All struts in printing order.
pub fn weave(input: &WeaveInput) -> Vec<Strut> {
    let mut out = Vec::new();
    let mut walked: HashSet<(u32, u32)> = HashSet::new();
    let mut current: Option<u32> = None;
    for &c in input.order {
        let ring = &input.rings[c as usize];
        let n = ring.int.len();
        let step = |j: usize, c0: usize| -> usize {
            if input.reverse {
                (c0 + n * (j / n + 1) - j % n) % n
            } else {
                (c0 + j) % n
            }
        };
        let mut push = |a: u32, b: u32, kind: StrutKind| out.push(Strut { a, b, kind, curve: c });
        match &input.beneath[c as usize] {
            Beneath::Plate => {
                let c0 = current.map_or(0, |p| nearest(input.positions, &ring.ext, p));
                for j in 0..n {
                    let (k, k1) = (step(j, c0), step(j + 1, c0));
                    push(ring.ext[k], ring.int[k], StrutKind::HorizontalZigzag);
                    push(ring.int[k], ring.int[k1], StrutKind::Horizontal);
                    push(ring.int[k1], ring.ext[k], StrutKind::HorizontalZigzag);
                    push(ring.ext[k], ring.ext[k1], StrutKind::Horizontal);
                    walked.insert((ring.ext[k].min(ring.ext[k1]), ring.ext[k].max(ring.ext[k1])));
                }
                current = Some(ring.ext[c0]);
            }
            Beneath::Curve { curve, columns } => {
                let below = &input.rings[*curve as usize];
                let col = |k: usize| columns.as_ref().map_or(k, |m| m[k] as usize);
                let n_lower = columns.as_ref().map_or(below.int.len(), Vec::len);
                let li: Vec<u32> = (0..n_lower).map(|k| below.int[col(k)]).collect();
                let le: Vec<u32> = (0..n_lower).map(|k| below.ext[col(k)]).collect();
                let rungs = rung_pairs(n, n_lower);
                let r = rungs.len();
                let step = |j: usize, c0: usize| -> usize {
                    if input.reverse {
                        (c0 + r * (j / r + 1) - j % r) % r
                    } else {
                        (c0 + j) % r
                    }
                };
                // An articulated base is an arc of the parent ring: the column whose successor
                // jumps from one arc end to the other (across the crotch) is walked last.
                let wrap = columns.as_ref().and_then(|m| {
                    let np = below.int.len();
                    (0..n).find(|&k| {
                        let (a, b) = (m[k] as usize, m[step(1, k)] as usize);
                        (a + 1) % np != b && (b + 1) % np != a
                    })
                });
                let at = current.and_then(|p| rungs.iter().position(|&(_, l)| le[l] == p));
                let c0 = match (wrap, at) {
                    (None, Some(k)) => k,
                    (Some(w), Some(k)) if k == step(1, w) => k,
                    _ => {
                        let start = match (wrap, current) {
                            (Some(w), _) => step(1, w),
                            (None, Some(p)) => {
                                let feet: Vec<u32> = rungs.iter().map(|&(_, l)| le[l]).collect();
                                nearest(input.positions, &feet, p)
                            }
                            (None, None) => 0,
                        };
                        if let Some(p) = current {
                            for (a, b) in ring_walk(&below.ext, p, le[rungs[start].1], &walked) {
                                walked.insert((a.min(b), a.max(b)));
                                push(a, b, StrutKind::Horizontal);
                            }
                        }
                        start
                    }
                };
                for j in 0..r {
                    let ((u, l), (u1, l1)) = (rungs[step(j, c0)], rungs[step(j + 1, c0)]);
                    let (ui, ue) = (ring.int[u], ring.ext[u]);
                    push(le[l], ue, StrutKind::VerticalZigzag);
                    push(ue, li[l], StrutKind::InclinedZigzag);
                    push(li[l], ui, StrutKind::VerticalZigzag);
                    // The upper columns from this rung's to the next one's (more than one past a
                    // count increase: those between have no rung of their own).
                    let gap = (if input.reverse { u + n - u1 } else { u1 + n - u }) % n;
                    let cols: Vec<usize> = (0..=gap)
                        .map(|s| if input.reverse { (u + n - s) % n } else { (u + s) % n })
                        .collect();
                    if wrap.is_some() && j + 1 == r {
                        // Nothing reaches across the crotch; the ring closes and the walk ends on E_U.
                        for w in cols.windows(2) {
                            push(ring.int[w[0]], ring.int[w[1]], StrutKind::Horizontal);
                        }
                        for w in cols.windows(2).rev() {
                            push(ring.int[w[1]], ring.ext[w[0]], StrutKind::HorizontalZigzag);
                            if w[0] != u {
                                push(ring.ext[w[0]], ring.int[w[0]], StrutKind::HorizontalZigzag);
                            }
                        }
                        continue;
                    }
                    // Zigzag out along the layer, then back along its internal ring.
                    for w in cols.windows(2) {
                        push(ring.int[w[0]], ring.ext[w[0]], StrutKind::HorizontalZigzag);
                        push(ring.ext[w[0]], ring.int[w[1]], StrutKind::HorizontalZigzag);
                    }
                    for w in cols.windows(2).rev() {
                        push(ring.int[w[1]], ring.int[w[0]], StrutKind::Horizontal);
                    }
                    push(ui, li[l1], StrutKind::VerticalZigzag);
                    push(li[l1], ue, StrutKind::InclinedZigzag);
                    if j + 1 < r {
                        push(ue, le[l1], StrutKind::VerticalZigzag);
                    }
                }
                current = Some(ring.ext[rungs[step(r - 1, c0)].0]);
            }
        }
    }
    out
}

/// The rungs of a layer step from a lower ring of `n_lower` nodes to an upper ring of `n_upper`,
/// as `(upper column, lower column)` pairs in column order, both seams (column 0) paired. Equal
/// counts pair column k with k; otherwise every column of the smaller ring gets the proportionally
/// nearest column of the larger one, and the larger ring's columns in between get no rung.
pub fn rung_pairs(n_upper: usize, n_lower: usize) -> Vec<(usize, usize)> {
    let near = |k: usize, from: usize, to: usize| ((k * to) as f64 / from as f64).round() as usize % to;
    if n_upper <= n_lower {
        (0..n_upper).map(|u| (u, near(u, n_upper, n_lower))).collect()
    } else {
        (0..n_lower).map(|l| (near(l, n_lower, n_upper), l)).collect()
    }
}

/// Index in `ids` of the node nearest to node `p`.
fn nearest(positions: &[Point3<f64>], ids: &[u32], p: u32) -> usize {
    let at = positions[p as usize];
    (0..ids.len())
        .min_by(|&a, &b| {
            let da = (positions[ids[a] as usize] - at).norm_squared();
            let db = (positions[ids[b] as usize] - at).norm_squared();
            da.total_cmp(&db)
        })
        .unwrap_or(0)
}

/// The struts walking along `ring` from node `from` to node `to` the shorter way round, or none when
/// `from` is not on the ring or that way repeats a strut already walked (the path then travels).
fn ring_walk(ring: &[u32], from: u32, to: u32, walked: &HashSet<(u32, u32)>) -> Vec<(u32, u32)> {
    let n = ring.len();
    let (Some(i), Some(j)) = (ring.iter().position(|&x| x == from), ring.iter().position(|&x| x == to)) else {
        return vec![];
    };
    let forward = (j + n - i) % n;
    let (len, dir) = if forward <= n - forward {
        (forward, 1)
    } else {
        (n - forward, n - 1)
    };
    let moves: Vec<(u32, u32)> = (0..len)
        .map(|s| (ring[(i + s * dir) % n], ring[(i + (s + 1) * dir) % n]))
        .collect();
    if moves.iter().any(|&(a, b)| walked.contains(&(a.min(b), a.max(b)))) {
        return vec![];
    }
    moves
}
