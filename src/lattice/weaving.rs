//! Weaving (paper Fig. 8): the struts of the lattice, in printing order, as one walk per layer.
//!
//! The paper weaves pairs of node lists with the pattern {0;1} (one node from each list in turn):
//! (a) internal/external of a layer, (b) along a layer, (c) lower/upper layer, internal and external,
//! (d) internal lower/external upper. Printed pass by pass those zigzags would need travels or
//! doubled struts between passes, so here all the zigzags of one layer step are interleaved column by
//! column into a single walk (an Euler trail of the step's struts). Per column k, with L the lower
//! and U the new layer, I internal, E external, k- the previous column and k' the next:
//!
//! ```text
//! E_L[k] -> E_U[k]   (c)     I_U[k] -> I_U[k-]  (b)     I_U[k] -> I_L[k']  (c)
//! E_U[k] -> I_L[k]   (d)     I_U[k-] -> E_U[k-] (a)     I_L[k'] -> E_U[k]  (d)
//! I_L[k] -> I_U[k]   (c)     E_U[k-] -> I_U[k]  (a)     E_U[k] -> E_L[k']  (c)
//! ```
//!
//! Up the column, the span behind it on the new layer, then down and up to the next column's lower
//! nodes, ending at E_L[k'] where the next column starts. The order is the nozzle's: its body rises
//! from the tip, so a move between the layers passes under the new layer's struts near it, and
//! every such move is printed before them (the span ahead is printed by the next column). Printing
//! each span before the moves under it made 51% of the two-branch prototype's samples collide in
//! the robot cell, this order 28% (the default nozzle; `examples/bench_robot -- --by-move`). The
//! first span is printed last, as the last column's diagonals come down to the first column: so
//! the first two columns have no span behind them, and the last, after its diagonals, prints its
//! own span and the first (E_U[k] -> I_U[k], along I to the second column, zigzagging back to
//! E_U[k]), so the layer ends on
//! the new layer, where the next layer's walk starts: the start column turns by one per layer (a
//! spiral seam) and every strut is printed once. The build-plate layer has no lower layer:
//! E[k] -> I[k] -> I[k'] -> E[k] -> E[k'] (a, b, a, b). At a joint, a child's lower layer is its
//! articulated base, an arc of the parent ring: the column at the arc's ends (where a bridge stands
//! on a neighbouring arc's node, the jump reaching farthest) is walked last and without the struts
//! that would cross the crotch (E_U[k] -> I_U[k], I_U[k] -> I_L[k'], I_L[k'] -> E_U[k]): after its
//! span behind, along I to the second column and zigzagging back to E_U[k]. The walk from the
//! parent's last node to the child's first goes along the parent's external ring (b), which no
//! layer step uses.
//!
//! At the braced density ([`WeaveDensity::Braced`]) each column but a crotch's wrap column leaves
//! out the loop E_U[k] -> I_L[k] -> I_U[k] -> E_U[k]: six struts where the full walk has nine,
//! the moves between the layers again first: E_L[k] -> E_U[k] -> I_L[k'] -> I_U[k], then the span
//! ahead, I_U[k] -> I_U[k'] -> E_U[k], and down to E_L[k']. Only the last column's two diagonals
//! pass under a span printed before them (the first). Samples touching, as above: 52%, now 24%.
//!
//! At the sparse density ([`WeaveDensity::Sparse`]) a column is three struts, from the lower node
//! on one side (internal or external) to the next rung's lower node on the other: up (c), across
//! (a), down to the next column (c), so the sides alternate from column to column:
//!
//! ```text
//! I_L[k] -> I_U[k]  (c)     I_U[k] -> E_U[k]  (a)     E_U[k] -> E_L[k']  (c)     E_L[k'] -> E_U[k'] ..
//! ```
//!
//! The plate layer is the zigzag I[k] -> E[k] -> I[k']. The last rung does not go down: it zigzags
//! on to the first rung's column, so the step ends on the new layer and never reaches across a
//! crotch; the walk between layer steps follows the lower ring of the side it stands on.
//!
//! Where a branch's node count changes between two layers (a count-transition step), the columns
//! above are the rungs of [`rung_pairs`]: each node of the smaller ring paired with the
//! proportionally nearest node of the larger one. Per rung the walk is the one above, the diagonal
//! going to the next rung's lower node; upper nodes without a rung are zigzagged over on the way
//! to the next rung (I -> E -> I' .. then back along the internal ring), lower nodes without one
//! stay as printed below. Equal counts give the rungs (k, k), the plain walk.

use super::{CurveRing, StrutKind, WeaveDensity};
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
    /// First layer of a branch the tops of several merge into: `under[k]` is the `[curve, column]`
    /// of the top node under column k.
    Merge { under: Vec<[u32; 2]> },
}

/// Everything the weave reads.
pub struct WeaveInput<'a> {
    pub rings: &'a [CurveRing],
    pub beneath: &'a [Beneath],
    pub positions: &'a [Point3<f64>],
    pub order: &'a [u32],
    /// Pattern {1;0}: the zigzags lean the other way (columns walked against the curve orientation).
    pub reverse: bool,
    pub density: WeaveDensity,
}

/// All struts in printing order.
pub fn weave(input: &WeaveInput) -> Vec<Strut> {
    let mut walk = Walk {
        input,
        out: Vec::new(),
        walked: HashSet::new(),
        current: None,
    };
    for &c in input.order {
        let rings = input.rings;
        // A layer left without nodes (a dome's top, see `node_division::ringless`) has no step.
        if rings[c as usize].int.is_empty() {
            continue;
        }
        match &input.beneath[c as usize] {
            Beneath::Plate => walk.plate(c, input.density),
            Beneath::Curve { curve, columns } => {
                let below = &rings[*curve as usize];
                let col = |k: usize| columns.as_ref().map_or(k, |m| m[k] as usize);
                let n_lower = columns.as_ref().map_or(below.int.len(), Vec::len);
                let lower = Lower {
                    li: (0..n_lower).map(|k| below.int[col(k)]).collect(),
                    le: (0..n_lower).map(|k| below.ext[col(k)]).collect(),
                    rings: vec![below],
                    arc: columns.as_deref().map(|m| (m, below.int.len())),
                };
                walk.step(c, &lower, input.density);
            }
            Beneath::Merge { under } => {
                let lower = Lower {
                    li: under.iter().map(|&[t, k]| rings[t as usize].int[k as usize]).collect(),
                    le: under.iter().map(|&[t, k]| rings[t as usize].ext[k as usize]).collect(),
                    rings: {
                        let mut tops: Vec<u32> = under.iter().map(|u| u[0]).collect();
                        tops.sort_unstable();
                        tops.dedup();
                        tops.iter().map(|&t| &rings[t as usize]).collect()
                    },
                    arc: None,
                };
                walk.step(c, &lower, input.density);
            }
        }
    }
    walk.out
}

/// The weave so far: the struts, the ring struts walked between layer steps, and the node the
/// nozzle stands on.
struct Walk<'a> {
    input: &'a WeaveInput<'a>,
    out: Vec<Strut>,
    walked: HashSet<(u32, u32)>,
    current: Option<u32>,
}

/// Column `j` of `count` after the start column `c0`, walked with or against the curve orientation.
fn column(j: usize, c0: usize, count: usize, reverse: bool) -> usize {
    if reverse {
        (c0 + count * (j / count + 1) - j % count) % count
    } else {
        (c0 + j) % count
    }
}

impl Walk<'_> {
    fn push(&mut self, a: u32, b: u32, kind: StrutKind, curve: u32) {
        self.out.push(Strut { a, b, kind, curve });
    }

    /// The build-plate layer of curve `c`: at full (and braced) density E[k] -> I[k] -> I[k'] ->
    /// E[k] -> E[k'], at sparse density the zigzag I[k] -> E[k] -> I[k'] alone.
    fn plate(&mut self, c: u32, density: WeaveDensity) {
        let ring = &self.input.rings[c as usize];
        let n = ring.int.len();
        let start_side = side(ring, density != WeaveDensity::Sparse);
        let c0 = self.current.map_or(0, |p| nearest(self.input.positions, start_side, p));
        for j in 0..n {
            let (k, k1) = (
                column(j, c0, n, self.input.reverse),
                column(j + 1, c0, n, self.input.reverse),
            );
            match density {
                WeaveDensity::Full | WeaveDensity::Braced => {
                    self.push(ring.ext[k], ring.int[k], StrutKind::HorizontalZigzag, c);
                    self.push(ring.int[k], ring.int[k1], StrutKind::Horizontal, c);
                    self.push(ring.int[k1], ring.ext[k], StrutKind::HorizontalZigzag, c);
                    self.push(ring.ext[k], ring.ext[k1], StrutKind::Horizontal, c);
                    self.walked
                        .insert((ring.ext[k].min(ring.ext[k1]), ring.ext[k].max(ring.ext[k1])));
                }
                WeaveDensity::Sparse => {
                    self.push(ring.int[k], ring.ext[k], StrutKind::HorizontalZigzag, c);
                    self.push(ring.ext[k], ring.int[k1], StrutKind::HorizontalZigzag, c);
                }
            }
        }
        self.current = Some(start_side[c0]);
    }

    /// The layer step of curve `c` over the `lower` nodes.
    fn step(&mut self, c: u32, lower: &Lower, density: WeaveDensity) {
        let input = self.input;
        let ring = &input.rings[c as usize];
        let n = ring.int.len();
        let (li, le) = (&lower.li, &lower.le);
        let rungs = rung_pairs(n, li.len());
        let r = rungs.len();
        let step = |j: usize, c0: usize| column(j, c0, r, input.reverse);
        // An articulated base is an arc of the parent ring: the column whose successor jumps from
        // one arc end to the other (across the crotch) is walked last. A merge has no such column:
        // its columns stand on whole rings, and where one top gives way to the next the two stand
        // side by side under neighbouring columns.
        // Where a bridge stands on a neighbouring arc's node, its column jumps too: the wrap is the
        // jump whose successor's base lies farthest from the column's upper node.
        let wrap = lower.arc.and_then(|(m, np)| {
            let across =
                |k: usize| (input.positions[ring.int[k] as usize] - input.positions[li[step(1, k)] as usize]).norm();
            (0..n)
                .filter(|&k| {
                    let (a, b) = (m[k] as usize, m[step(1, k)] as usize);
                    (a + 1) % np != b && (b + 1) % np != a
                })
                .max_by(|&a, &b| across(a).total_cmp(&across(b)).then(b.cmp(&a)))
        });
        // The full weave starts its columns on the external lower ring; the sparse one on the ring
        // the nozzle stands on (it alternates). The walk from the previous step goes along it.
        let external = match density {
            WeaveDensity::Full | WeaveDensity::Braced => true,
            WeaveDensity::Sparse => self
                .current
                .is_some_and(|p| lower.rings.iter().any(|r| r.ext.contains(&p))),
        };
        let feet = if external { le } else { li };
        // The walk to the first foot goes along the lower ring the nozzle stands on.
        let on = |r: &&&CurveRing| self.current.is_some_and(|p| side(r, external).contains(&p));
        let lower_ring = side(lower.rings.iter().find(on).unwrap_or(&lower.rings[0]), external);
        let at = self.current.and_then(|p| rungs.iter().position(|&(_, l)| feet[l] == p));
        let c0 = match (wrap, at) {
            (None, Some(k)) => k,
            (Some(w), Some(k)) if k == step(1, w) => k,
            _ => {
                let start = match (wrap, self.current) {
                    (Some(w), _) => step(1, w),
                    (None, Some(p)) => {
                        let rung_feet: Vec<u32> = rungs.iter().map(|&(_, l)| feet[l]).collect();
                        nearest(input.positions, &rung_feet, p)
                    }
                    (None, None) => 0,
                };
                if let Some(p) = self.current {
                    for (a, b) in ring_walk(lower_ring, p, feet[rungs[start].1], &self.walked) {
                        self.walked.insert((a.min(b), a.max(b)));
                        self.push(a, b, StrutKind::Horizontal, c);
                    }
                }
                start
            }
        };
        // The upper columns from rung j's to the next one's (more than one past a count increase:
        // those between have no rung of their own; the whole ring for a single rung).
        let upper_columns = |j: usize| -> Vec<usize> {
            let (u, u1) = (rungs[step(j, c0)].0, rungs[step(j + 1, c0)].0);
            let gap = (if input.reverse { u + n - u1 } else { u1 + n - u }) % n;
            let gap = if gap == 0 { n } else { gap };
            (0..=gap)
                .map(|s| if input.reverse { (u + n - s) % n } else { (u + s) % n })
                .collect()
        };
        let steps = Columns {
            ring,
            li,
            le,
            rungs: &rungs,
            c0,
            wrap: wrap.is_some(),
        };
        let mut foot_external = external;
        let mut previous: Option<Vec<usize>> = None;
        for j in 0..r {
            let cols = upper_columns(j);
            match density {
                WeaveDensity::Full => {
                    // The first span is printed last, with the last one: the last rung's
                    // diagonals come down under it.
                    let behind = previous.as_deref().filter(|_| j >= 2);
                    let closing = (j + 1 == r).then(|| {
                        let mut all = cols.clone();
                        if r > 1 {
                            all.extend_from_slice(&upper_columns(0)[1..]);
                        }
                        all
                    });
                    self.full_rung(c, &steps, j, behind, closing.as_deref(), step(j + 1, c0));
                }
                WeaveDensity::Braced => self.braced_column(c, &steps, j, &cols, step(j + 1, c0)),
                WeaveDensity::Sparse => {
                    foot_external = self.sparse_column(c, &steps, j, &cols, step(j + 1, c0), foot_external);
                }
            }
            previous = Some(cols);
        }
        self.current = Some(match density {
            WeaveDensity::Full | WeaveDensity::Braced => ring.ext[rungs[step(r - 1, c0)].0],
            WeaveDensity::Sparse => side(ring, foot_external)[rungs[c0].0],
        });
    }

    /// Rung j of a full layer step (the walk of the module doc), from E_L to the next rung's E_L:
    /// up its column, the span `behind` it on the new layer, then down and up to the next rung's
    /// lower nodes, under the span still to come. The last rung then prints the `closing` spans
    /// (its own and the first rung's) and ends on E_U.
    fn full_rung(
        &mut self,
        c: u32,
        s: &Columns,
        j: usize,
        behind: Option<&[usize]>,
        closing: Option<&[usize]>,
        next: usize,
    ) {
        let ring = s.ring;
        let (u, l) = s.rungs[column(j, s.c0, s.rungs.len(), self.input.reverse)];
        let l1 = s.rungs[next].1;
        let (ui, ue) = (ring.int[u], ring.ext[u]);
        self.push(s.le[l], ue, StrutKind::VerticalZigzag, c);
        self.push(ue, s.li[l], StrutKind::InclinedZigzag, c);
        self.push(s.li[l], ui, StrutKind::VerticalZigzag, c);
        if let Some(behind) = behind {
            for w in behind.windows(2).rev() {
                self.push(ring.int[w[1]], ring.int[w[0]], StrutKind::Horizontal, c);
            }
            for w in behind.windows(2) {
                self.push(ring.int[w[0]], ring.ext[w[0]], StrutKind::HorizontalZigzag, c);
                self.push(ring.ext[w[0]], ring.int[w[1]], StrutKind::HorizontalZigzag, c);
            }
        }
        // At a crotch's wrap column nothing reaches across the crotch.
        let wrap_column = closing.is_some() && s.wrap;
        if !wrap_column {
            self.push(ui, s.li[l1], StrutKind::VerticalZigzag, c);
            self.push(s.li[l1], ue, StrutKind::InclinedZigzag, c);
        }
        match closing {
            Some(spans) => {
                if !wrap_column {
                    self.push(ue, ui, StrutKind::HorizontalZigzag, c);
                }
                self.close_span(c, spans, u);
            }
            None => self.push(ue, s.le[l1], StrutKind::VerticalZigzag, c),
        }
    }

    /// Rung j of a braced layer step: the full walk's struts without the loop
    /// E_U -> I_L -> I_U -> E_U (d, c, a), the moves between the layers first, as in the full walk:
    /// up to E_U, down to the next rung's I_L and up from it to I_U (its I_U is reached no other
    /// way), then the span ahead (along I, zigzagging back to E_U) and down to the next rung's E_L.
    /// A crotch's wrap column keeps the loop instead of the diagonals.
    fn braced_column(&mut self, c: u32, s: &Columns, j: usize, cols: &[usize], next: usize) {
        let ring = s.ring;
        let r = s.rungs.len();
        let (u, l) = s.rungs[column(j, s.c0, r, self.input.reverse)];
        let l1 = s.rungs[next].1;
        let (ui, ue) = (ring.int[u], ring.ext[u]);
        let last = j + 1 == r;
        self.push(s.le[l], ue, StrutKind::VerticalZigzag, c);
        let foot = if last && s.wrap { l } else { l1 };
        self.push(ue, s.li[foot], StrutKind::InclinedZigzag, c);
        self.push(s.li[foot], ui, StrutKind::VerticalZigzag, c);
        self.close_span(c, cols, u);
        if !last {
            self.push(ue, s.le[l1], StrutKind::VerticalZigzag, c);
        }
    }

    /// From I_U of column `u`, the span over `cols` (u first) along the internal ring, then
    /// zigzagging back to E_U[u]: the ring closes and the walk ends there.
    fn close_span(&mut self, c: u32, cols: &[usize], u: usize) {
        let input = self.input;
        let ring = &input.rings[c as usize];
        for w in cols.windows(2) {
            self.push(ring.int[w[0]], ring.int[w[1]], StrutKind::Horizontal, c);
        }
        for w in cols.windows(2).rev() {
            self.push(ring.int[w[1]], ring.ext[w[0]], StrutKind::HorizontalZigzag, c);
            if w[0] != u {
                self.push(ring.ext[w[0]], ring.int[w[0]], StrutKind::HorizontalZigzag, c);
            }
        }
    }

    /// Rung j of a sparse layer step from the lower node on the `external` side or the internal:
    /// up that side (c), across the column (a), zigzag over the upper columns to the next rung (a),
    /// and down the other side to the next rung's lower node (c), whose side it returns. The last
    /// rung zigzags on to the first rung's column instead, so the step ends on the new layer and
    /// nothing reaches across a crotch, and returns the side of the node it ends on.
    fn sparse_column(&mut self, c: u32, s: &Columns, j: usize, cols: &[usize], next: usize, external: bool) -> bool {
        let last = j + 1 == s.rungs.len();
        let (u, l) = s.rungs[column(j, s.c0, s.rungs.len(), self.input.reverse)];
        let (feet, ring) = (if external { s.le } else { s.li }, s.ring);
        self.push(feet[l], side(ring, external)[u], StrutKind::VerticalZigzag, c);
        for (i, w) in cols.windows(2).enumerate() {
            self.push(
                side(ring, external)[w[0]],
                side(ring, !external)[w[0]],
                StrutKind::HorizontalZigzag,
                c,
            );
            if !last && i + 2 == cols.len() {
                let next_feet = if external { s.li } else { s.le };
                self.push(
                    side(ring, !external)[w[0]],
                    next_feet[s.rungs[next].1],
                    StrutKind::VerticalZigzag,
                    c,
                );
            } else {
                self.push(
                    side(ring, !external)[w[0]],
                    side(ring, external)[w[1]],
                    StrutKind::HorizontalZigzag,
                    c,
                );
            }
        }
        if last {
            external
        } else {
            !external
        }
    }
}

/// The external nodes of a ring, or the internal.
fn side(ring: &CurveRing, external: bool) -> &[u32] {
    if external {
        &ring.ext
    } else {
        &ring.int
    }
}

/// The nodes a layer step stands on, by column of the lower side: `li` internal, `le` external;
/// the rings they lie on (for the walk to the first foot); and, for an articulated base, the
/// parent columns under the child's and the parent ring's size.
struct Lower<'a> {
    li: Vec<u32>,
    le: Vec<u32>,
    rings: Vec<&'a CurveRing>,
    arc: Option<(&'a [u32], usize)>,
}

/// What every rung of one layer step reads: the new ring, the lower nodes under its columns,
/// the rungs and the start column.
struct Columns<'a> {
    ring: &'a CurveRing,
    li: &'a [u32],
    le: &'a [u32],
    rungs: &'a [(usize, usize)],
    c0: usize,
    wrap: bool,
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
