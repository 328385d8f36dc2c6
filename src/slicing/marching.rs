//! Marching triangles over all levels at once: on which side of each level every vertex lies, the
//! mesh edges each level crosses, and the chains of crossings that form the iso-curves.
//!
//! The work is linear in the mesh size plus the number of curve points: a vertex's side of every
//! level is one number (how many levels lie below it), an edge crosses exactly the levels between
//! the numbers of its ends.

use crate::error::{Error, Result};
use crate::mesh::Mesh;

/// Points closer than this fraction of the mean edge length are one point (a curve through a vertex
/// crosses all edges of the vertex's fan at that vertex).
const MERGE_RELATIVE: f64 = 1e-9;
/// Vertex values this close to a level (relative to the field's magnitude) count as on it.
const ON_LEVEL: f64 = 1e-10;

/// The side of every vertex for every level, and the crossings of each level.
pub(crate) struct LevelSet<'a> {
    pub mesh: &'a Mesh,
    /// The field with values within [`ON_LEVEL`] of a level moved onto it.
    pub field: Vec<f64>,
    pub levels: &'a [f64],
    /// Consecutive curve points closer than this are one point.
    pub merge_distance: f64,
    /// For each vertex, how many levels it lies above.
    pub above: Vec<u32>,
    /// Crossing edges of level k: `crossing[offsets[k]..offsets[k + 1]]`.
    offsets: Vec<usize>,
    crossing: Vec<u32>,
}

/// A chain of crossed edges of one level, in curve order.
#[derive(Debug, Clone)]
pub(crate) struct Chain {
    pub level: usize,
    pub edges: Vec<u32>,
    pub closed: bool,
}

impl<'a> LevelSet<'a> {
    /// `field` must have one finite value per vertex and `levels` must ascend.
    pub fn new(mesh: &'a Mesh, field: &[f64], levels: &'a [f64]) -> Self {
        let tol = on_level_tolerance(field, levels);
        let field: Vec<f64> = field.iter().map(|&f| snap(f, levels, tol)).collect();
        let edges = mesh.topology().edges();
        let has_higher = plateau_has_higher(&field, edges);
        let above: Vec<u32> = field
            .iter()
            .zip(&has_higher)
            .map(|(&f, &h)| {
                let below = levels.partition_point(|&l| l < f);
                let on_top = !h && levels.get(below) == Some(&f);
                (below + on_top as usize) as u32
            })
            .collect();
        let mut offsets = vec![0usize; levels.len() + 1];
        for &[a, b] in edges {
            let (lo, hi) = span(&above, a, b);
            for k in lo..hi {
                offsets[k + 1] += 1;
            }
        }
        for k in 0..levels.len() {
            offsets[k + 1] += offsets[k];
        }
        let mut cursor = offsets.clone();
        let mut crossing = vec![0u32; offsets[levels.len()]];
        for (e, &[a, b]) in edges.iter().enumerate() {
            let (lo, hi) = span(&above, a, b);
            for c in &mut cursor[lo..hi] {
                crossing[*c] = e as u32;
                *c += 1;
            }
        }
        LevelSet {
            mesh,
            field,
            levels,
            merge_distance: MERGE_RELATIVE * mesh.mean_edge_length(),
            above,
            offsets,
            crossing,
        }
    }

    /// The edges level `k` crosses.
    pub fn crossings(&self, k: usize) -> &[u32] {
        &self.crossing[self.offsets[k]..self.offsets[k + 1]]
    }

    /// Whether vertex `v` lies above level `k`.
    pub fn is_above(&self, v: u32, k: usize) -> bool {
        self.above[v as usize] as usize > k
    }

    /// The parameter on edge `e` (from its first vertex) where the field equals level `k`.
    pub fn param(&self, e: u32, k: usize) -> f64 {
        let [a, b] = self.mesh.topology().edges()[e as usize];
        let (fa, fb) = (self.field[a as usize], self.field[b as usize]);
        if fa == fb {
            return 0.5;
        }
        ((self.levels[k] - fa) / (fb - fa)).clamp(0.0, 1.0)
    }

    /// A visit marker per edge for [`LevelSet::chains`].
    pub fn new_stamp(&self) -> Vec<u32> {
        vec![u32::MAX; self.mesh.topology().edges().len()]
    }

    /// In triangle `t` crossed by level `k`: (entry edge, exit edge) so that the part above the
    /// level lies on the left of the curve, seen against the triangle's orientation.
    pub fn entry_exit(&self, t: u32, k: usize) -> Option<(u32, u32)> {
        let tri = self.mesh.triangles()[t as usize];
        let te = self.mesh.topology().triangle_edges()[t as usize];
        let up = tri.map(|v| self.is_above(v, k));
        // The lone corner on its side; edge i joins corner i and i + 1.
        let lone = (0..3).find(|&i| up[i] != up[(i + 1) % 3] && up[i] != up[(i + 2) % 3])?;
        let (out_of_lone, into_lone) = (te[lone], te[(lone + 2) % 3]);
        // Walking from edge (lone, next) to edge (prev, lone) keeps the lone corner on the left.
        Some(if up[lone] {
            (out_of_lone, into_lone)
        } else {
            (into_lone, out_of_lone)
        })
    }

    /// The triangle in which edge `e` is the entry of level `k`'s curve.
    fn entered_triangle(&self, e: u32, k: usize) -> Option<u32> {
        self.mesh.topology().edge_triangles()[e as usize]
            .into_iter()
            .filter(|&t| (t as usize) < self.mesh.n_triangles())
            .find(|&t| self.entry_exit(t, k).is_some_and(|(entry, _)| entry == e))
    }

    /// All chains of level `k`: open ones (from boundary to boundary) first, then the closed loops.
    pub fn chains(&self, k: usize, stamp: &mut [u32]) -> Result<Vec<Chain>> {
        let topo = self.mesh.topology();
        let mark = k as u32;
        let mut out = Vec::new();
        let starts = self.crossings(k).iter().filter(|&&e| topo.is_boundary_edge(e as usize));
        for &e in starts.chain(self.crossings(k)) {
            if stamp[e as usize] == mark {
                continue;
            }
            let Some(t) = self.entered_triangle(e, k) else {
                continue; // The end of an open chain: reached from its start.
            };
            out.push(self.trace(e, t, k, stamp)?);
        }
        Ok(out)
    }

    fn trace(&self, start: u32, mut t: u32, k: usize, stamp: &mut [u32]) -> Result<Chain> {
        let edge_tris = self.mesh.topology().edge_triangles();
        let mark = k as u32;
        let mut edges = vec![start];
        stamp[start as usize] = mark;
        loop {
            let inconsistent = || {
                Error::InvalidMesh(format!(
                    "level {k} ({}) cannot be traced through triangle {t}: inconsistent crossings",
                    self.levels[k]
                ))
            };
            let (_, exit) = self.entry_exit(t, k).ok_or_else(inconsistent)?;
            if exit == start {
                return Ok(Chain {
                    level: k,
                    edges,
                    closed: true,
                });
            }
            if stamp[exit as usize] == mark {
                return Err(inconsistent());
            }
            stamp[exit as usize] = mark;
            edges.push(exit);
            if self.mesh.topology().is_boundary_edge(exit as usize) {
                return Ok(Chain {
                    level: k,
                    edges,
                    closed: false,
                });
            }
            let [t1, t2] = edge_tris[exit as usize];
            t = if t1 == t { t2 } else { t1 };
        }
    }
}

/// For each vertex, whether its plateau (the vertices joined to it by edges of equal value) has a
/// higher neighbour. A vertex on a level lies above it only when its plateau has none: a plateau
/// top, such as a sink loop. Judged per plateau, not per vertex, because a plateau's inner
/// vertices have no higher neighbour whichever way it faces: on the source's plateau (the source
/// loop with the vertices next to it that the distance clamps to 0, or a loop vertex whose
/// neighbours are all on the loop or clamped) they would count as tops, and level 0 would run
/// between them and the rest of the loop, out to the boundary: an open first layer.
fn plateau_has_higher(field: &[f64], edges: &[[u32; 2]]) -> Vec<bool> {
    let mut has_higher = vec![false; field.len()];
    // Union-find over the edges of equal value (few: plateaus are thin), with path halving.
    let mut parent: Vec<u32> = (0..field.len() as u32).collect();
    let root = |parent: &mut [u32], mut v: u32| {
        while parent[v as usize] != v {
            let up = parent[parent[v as usize] as usize];
            parent[v as usize] = up;
            v = up;
        }
        v
    };
    for &[a, b] in edges {
        let (fa, fb) = (field[a as usize], field[b as usize]);
        if fb > fa {
            has_higher[a as usize] = true;
        } else if fa > fb {
            has_higher[b as usize] = true;
        } else {
            let (ra, rb) = (root(&mut parent, a), root(&mut parent, b));
            // The smaller index is the root: the same partition whatever the edge order.
            parent[ra.max(rb) as usize] = ra.min(rb);
        }
    }
    for v in 0..field.len() as u32 {
        let r = root(&mut parent, v);
        has_higher[r as usize] |= has_higher[v as usize];
    }
    for v in 0..field.len() as u32 {
        let r = root(&mut parent, v);
        has_higher[v as usize] = has_higher[r as usize];
    }
    has_higher
}

/// Distance within which a field value counts as on a level.
pub(crate) fn on_level_tolerance(field: &[f64], levels: &[f64]) -> f64 {
    let scale = levels.iter().chain(field).fold(0.0f64, |m, &x| m.max(x.abs()));
    ON_LEVEL * scale.max(f64::MIN_POSITIVE)
}

fn span(above: &[u32], a: u32, b: u32) -> (usize, usize) {
    let (pa, pb) = (above[a as usize] as usize, above[b as usize] as usize);
    (pa.min(pb), pa.max(pb))
}

/// `f`, moved onto the nearest level when within `tol` of it.
fn snap(f: f64, levels: &[f64], tol: f64) -> f64 {
    let i = levels.partition_point(|&l| l < f);
    [i.checked_sub(1), Some(i)]
        .into_iter()
        .flatten()
        .filter_map(|j| levels.get(j))
        .find(|&&l| (l - f).abs() <= tol)
        .copied()
        .unwrap_or(f)
}

#[cfg(test)]
mod tests {
    use super::plateau_has_higher;

    #[test]
    fn a_plateau_has_a_higher_neighbour_when_any_of_its_vertices_has() {
        // A path 0 - 1 - 2 - 3 - 4 with values 0 0 0 1 1: the plateau {0, 1, 2} rises at 2; the
        // plateau {3, 4} is a top.
        let field = [0.0, 0.0, 0.0, 1.0, 1.0];
        let edges = [[0, 1], [1, 2], [2, 3], [3, 4]];
        assert_eq!(plateau_has_higher(&field, &edges), [true, true, true, false, false]);
        // Edge order does not matter.
        let reversed = [[3, 4], [2, 3], [1, 2], [0, 1]];
        assert_eq!(plateau_has_higher(&field, &reversed), [true, true, true, false, false]);
    }
}
