//! GraphGen: the undirected graph of curves (skeleton tree), joints and branches (paper 3.2, Alg. 1).
//!
//! Contract shared with DFS, CurveAdjust and Lattice: fields may be added, none renamed.
//!
//! Adjacency is decided topologically ([`bands`]): two curves are adjacent when they bound one
//! connected band of mesh between their levels (consecutive levels, or further apart across a
//! dropped tiny loop). Distances never decide it, so close but separate tubes are never joined.

mod bands;
mod branches;
mod cycles;
mod junctions;
mod report;
pub(crate) mod union_find;

pub use junctions::Junction;
pub use report::{TopologyClass, TopologyReport};

use crate::error::Result;
use crate::mesh::Mesh;
use crate::slicing::Layers;
use serde::Serialize;

/// A maximal chain of curves between joints and leaves: the paper's branch `b_i`.
#[derive(Debug, Clone, Serialize)]
pub struct Branch {
    /// Curve indices bottom to top: the layers `c_ij`, j = 0.. of this branch.
    pub curves: Vec<u32>,
    /// The branch below, whose top curve this branch's first curve sits on.
    pub parent: Option<u32>,
    /// The branches that start on this branch's top curve.
    pub children: Vec<u32>,
}

/// The graph of curves: nodes are curves, an edge joins curves that bound one band of mesh.
#[derive(Debug, Clone, Serialize)]
pub struct CurveGraph {
    pub n_curves: usize,
    /// Edges as `[lower, upper]` curve indices (lower level first).
    pub edges: Vec<[u32; 2]>,
    /// For each curve, its neighbours on the level below / above.
    pub lower: Vec<Vec<u32>>,
    pub upper: Vec<Vec<u32>>,
    /// Curves of degree >= 3: the branch joints (the paper's articulation points).
    pub joints: Vec<u32>,
    pub branches: Vec<Branch>,
    /// For each curve, its DataTree path `{branch; layer}`.
    pub curve_path: Vec<[u32; 2]>,
    /// Independent cycles of the graph (empty for a tree), each as the curves on it.
    pub cycles: Vec<Vec<u32>>,
    /// The splits of the tube, each one or more joints close together acting as one k-way joint.
    pub junctions: Vec<Junction>,
    /// Findings a user should see (a band joining several curves below to several above, ...).
    pub warnings: Vec<String>,
}

impl CurveGraph {
    /// Whether curves `a` and `b` share an edge (the adjacency matrix entry).
    pub fn is_adjacent(&self, a: u32, b: u32) -> bool {
        let has = |list: Option<&Vec<u32>>, x: u32| list.is_some_and(|l| l.binary_search(&x).is_ok());
        has(self.upper.get(a as usize), b) || has(self.lower.get(a as usize), b)
    }

    /// Number of neighbours of curve `c`.
    pub fn degree(&self, c: u32) -> usize {
        self.lower.get(c as usize).map_or(0, Vec::len) + self.upper.get(c as usize).map_or(0, Vec::len)
    }

    /// The adjacency matrix in compressed rows: the neighbours of curve `c` are
    /// `columns[offsets[c]..offsets[c + 1]]`, ascending.
    pub fn adjacency_rows(&self) -> (Vec<usize>, Vec<u32>) {
        let mut offsets = Vec::with_capacity(self.n_curves + 1);
        let mut columns = Vec::with_capacity(2 * self.edges.len());
        offsets.push(0);
        for c in 0..self.n_curves {
            let start = columns.len();
            columns.extend(self.lower[c].iter().chain(&self.upper[c]));
            columns[start..].sort_unstable();
            offsets.push(columns.len());
        }
        (offsets, columns)
    }
}

/// Builds the curve graph of `layers`, sliced from `field` on `mesh`.
pub fn build(mesh: &Mesh, field: &[f64], layers: &Layers) -> Result<CurveGraph> {
    crate::slicing::check_field(mesh, field)?;
    let (edges, warnings) = bands::adjacency(mesh, field, layers)?;
    let n = layers.curves.len();
    let mut lower = vec![Vec::new(); n];
    let mut upper = vec![Vec::new(); n];
    for &[l, u] in &edges {
        upper[l as usize].push(u);
        lower[u as usize].push(l);
    }
    for list in lower.iter_mut().chain(upper.iter_mut()) {
        list.sort_unstable();
    }
    let joints: Vec<u32> = (0..n as u32)
        .filter(|&c| lower[c as usize].len() + upper[c as usize].len() >= 3)
        .collect();
    let centre_z: Vec<f64> = layers.curves.iter().map(|c| c.centre.z).collect();
    let mut by_level: Vec<u32> = (0..n as u32).collect();
    by_level.sort_by_key(|&c| layers.curves[c as usize].level_index);
    let (branches, curve_path) = branches::branches(&lower, &upper, &by_level, &centre_z);
    let cycles = cycles::cycles(&lower, &upper);
    let centres: Vec<_> = layers.curves.iter().map(|c| c.centre).collect();
    let lengths: Vec<f64> = layers.curves.iter().map(|c| c.length).collect();
    let upper_count: Vec<usize> = upper.iter().map(Vec::len).collect();
    let junctions = junctions::junctions(&branches, &upper_count, &centres, &lengths);
    Ok(CurveGraph {
        n_curves: n,
        edges,
        lower,
        upper,
        joints,
        branches,
        curve_path,
        cycles,
        junctions,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slicing::test_meshes::{cylinder, ring_tube};
    use crate::slicing::test_support::sliced;

    #[test]
    fn a_cylinder_is_one_chain() {
        let (mesh, field, layers) = sliced(&cylinder(10.0, 100.0, 24, 10), 7.0);
        let g = build(&mesh, &field, &layers).unwrap();
        assert_eq!(g.edges.len(), layers.curves.len() - 1);
        assert!(g.edges.iter().all(|&[l, u]| u == l + 1));
        assert_eq!(g.branches.len(), 1);
        assert!(g.joints.is_empty() && g.cycles.is_empty());
        let r = TopologyReport::new(&g);
        assert_eq!(
            (r.class, r.n_leaves, r.n_roots, r.depth),
            (TopologyClass::SingleTube, 1, 1, 0)
        );
        assert_eq!(g.curve_path[5], [0, 5]);
    }

    #[test]
    fn a_u_tube_has_one_joint_and_two_child_branches() {
        let (mesh, field, layers) = sliced(&ring_tube(100.0, 20.0, 31, 16, false), 10.0);
        let g = build(&mesh, &field, &layers).unwrap();
        assert!(g.cycles.is_empty());
        assert_eq!(g.joints.len(), 1, "{:?}", g.warnings);
        let j = g.joints[0];
        assert_eq!((g.lower[j as usize].len(), g.upper[j as usize].len()), (1, 2));
        assert_eq!(g.branches.len(), 3);
        assert_eq!(g.branches[0].children, vec![1, 2]);
        assert_eq!(*g.branches[0].curves.last().unwrap(), j);
        assert!(g.branches[1..]
            .iter()
            .all(|b| b.parent == Some(0) && b.children.is_empty()));
        // Every curve is in exactly one branch at its path.
        for (c, &[b, l]) in g.curve_path.iter().enumerate() {
            assert_eq!(g.branches[b as usize].curves[l as usize], c as u32);
        }
        // The two arms are mirror images: equal lengths, and adjacency never skips a level.
        assert_eq!(g.branches[1].curves.len(), g.branches[2].curves.len());
        for &[l, u] in &g.edges {
            assert_eq!(
                layers.curves[l as usize].level_index + 1,
                layers.curves[u as usize].level_index
            );
        }
        let r = TopologyReport::new(&g);
        assert_eq!(
            (r.class, r.n_leaves, r.n_branches, r.depth),
            (TopologyClass::TwoBranch, 2, 3, 1)
        );
    }

    #[test]
    fn a_ring_that_splits_and_merges_is_cyclic() {
        let (mesh, field, layers) = sliced(&ring_tube(100.0, 20.0, 40, 16, true), 10.0);
        assert_eq!(mesh.topology().genus(), 1);
        let g = build(&mesh, &field, &layers).unwrap();
        assert_eq!(g.cycles.len(), 1);
        let cycle = &g.cycles[0];
        // The cycle runs up one side of the ring and down the other: through both joints.
        assert_eq!(g.joints.len(), 2);
        assert!(g.joints.iter().all(|j| cycle.contains(j)));
        let on_levels: std::collections::BTreeSet<u32> =
            cycle.iter().map(|&c| layers.curves[c as usize].level_index).collect();
        assert_eq!(
            on_levels.len() * 2 - 2,
            cycle.len(),
            "two curves per level between the joints"
        );
        assert_eq!(TopologyReport::new(&g).class, TopologyClass::Cyclic);
    }

    #[test]
    fn layers_from_another_field_are_refused() {
        let (mesh, field, mut layers) = sliced(&cylinder(10.0, 100.0, 24, 10), 7.0);
        let shifted: Vec<f64> = field.iter().map(|f| f + 3.0).collect();
        assert!(matches!(
            build(&mesh, &shifted, &layers),
            Err(crate::Error::InvalidArgument(_))
        ));
        layers.curves[2].edges[0] = 1_000_000;
        let err = build(&mesh, &field, &layers).unwrap_err();
        assert!(err.to_string().contains("curve 2"), "{err}");
    }
}
