//! The topology report: the paper's "analytical tool for topological type".

use super::CurveGraph;
use serde::Serialize;

/// The topological type of a branching tube, read off its branch tree.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TopologyClass {
    /// One branch, no joint.
    SingleTube,
    /// One joint: the root branch splits into two.
    TwoBranch,
    /// One level of joints: the root splits into three or more.
    MultiBranch,
    /// Joints on two or more levels, each splitting into two.
    MultiLevelBranch,
    /// Joints on two or more levels with some splitting into three or more, or several roots.
    Combination,
    /// The graph has cycles (the surface has genus > 0): not a tree.
    Cyclic,
}

/// Counts and lists describing the graph's topology.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TopologyReport {
    pub n_curves: usize,
    pub n_edges: usize,
    pub n_branches: usize,
    /// Curves of degree >= 3.
    pub n_joints: usize,
    /// Tops of the tubes: curves with no upper neighbour.
    pub n_leaves: usize,
    /// Bottoms: curves with no lower neighbour (1 for a tube printed from one source).
    pub n_roots: usize,
    /// Splits of the tube (joints close together count as one k-way split).
    pub n_junctions: usize,
    /// Branches once each junction counts as one k-way split: the skeleton's branch count.
    pub n_skeleton_branches: usize,
    /// Largest number of junctions on a way from the root up (0 for a single tube).
    pub depth: usize,
    /// Largest number of branches leaving one junction.
    pub max_children: usize,
    pub class: TopologyClass,
    pub joints: Vec<u32>,
    pub leaves: Vec<u32>,
    pub roots: Vec<u32>,
    /// Independent cycles, each as its curves.
    pub cycles: Vec<Vec<u32>>,
}

impl TopologyReport {
    pub fn new(graph: &CurveGraph) -> TopologyReport {
        let n = graph.n_curves;
        let none = |list: &[Vec<u32>], c: u32| list.get(c as usize).is_none_or(Vec::is_empty);
        let leaves: Vec<u32> = (0..n as u32).filter(|&c| none(&graph.upper, c)).collect();
        let roots: Vec<u32> = (0..n as u32).filter(|&c| none(&graph.lower, c)).collect();
        let nb = graph.branches.len();
        let mut internal = vec![false; nb];
        for j in &graph.junctions {
            for &b in &j.internal {
                if let Some(slot) = internal.get_mut(b as usize) {
                    *slot = true;
                }
            }
        }
        // Junctions passed on the way up to each branch; a parent precedes its children (depth-first
        // numbering), and a branch inside a junction passes nothing new.
        let mut depth_of = vec![0usize; nb];
        for (b, branch) in graph.branches.iter().enumerate() {
            if let Some(p) = branch.parent.filter(|&p| (p as usize) < b) {
                depth_of[b] = depth_of[p as usize] + usize::from(!internal[b]);
            }
        }
        let depth = depth_of.iter().copied().max().unwrap_or(0);
        let max_children = graph.junctions.iter().map(|j| j.outgoing.len()).max().unwrap_or(0);
        let class = if !graph.cycles.is_empty() {
            TopologyClass::Cyclic
        } else if roots.len() > 1 {
            TopologyClass::Combination
        } else if depth == 0 {
            TopologyClass::SingleTube
        } else if depth == 1 && max_children == 2 {
            TopologyClass::TwoBranch
        } else if depth == 1 {
            TopologyClass::MultiBranch
        } else if max_children == 2 {
            TopologyClass::MultiLevelBranch
        } else {
            TopologyClass::Combination
        };
        TopologyReport {
            n_curves: n,
            n_edges: graph.edges.len(),
            n_branches: graph.branches.len(),
            n_joints: graph.joints.len(),
            n_junctions: graph.junctions.len(),
            n_skeleton_branches: nb - internal.iter().filter(|&&i| i).count(),
            n_leaves: leaves.len(),
            n_roots: roots.len(),
            depth,
            max_children,
            class,
            joints: graph.joints.clone(),
            leaves,
            roots,
            cycles: graph.cycles.clone(),
        }
    }
}
