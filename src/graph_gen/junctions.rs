//! Junctions: the skeleton joints as the curve graph sees them.
//!
//! A k-way split of a tube is k - 1 saddles of the field, rarely within one layer interval: the
//! graph shows a cascade of joints linked by short branches. A branch between two joints whose top
//! centre lies closer to the joint below than that joint's tube radius (its loop length / 2 pi) is
//! inside the junction; joints linked by such branches form one junction, as one k-way split.

use super::union_find::UnionFind;
use super::Branch;
use nalgebra::Point3;
use serde::Serialize;
use std::f64::consts::TAU;

/// One split of the tube: one or more joint curves acting as a single k-way joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Junction {
    /// The joint curves (tops of splitting branches), bottom first.
    pub joints: Vec<u32>,
    /// The branch entering the junction from below.
    pub incoming: u32,
    /// Short branches between the junction's joints.
    pub internal: Vec<u32>,
    /// The branches leaving the junction upward: its k.
    pub outgoing: Vec<u32>,
}

/// The junctions of the branch tree, bottom first. `upper_count[c]`: upper neighbours of curve `c`.
pub(super) fn junctions(
    branches: &[Branch],
    upper_count: &[usize],
    centres: &[Point3<f64>],
    lengths: &[f64],
) -> Vec<Junction> {
    let top = |b: usize| branches[b].curves.last().copied().unwrap_or(0);
    let splits = |b: usize| upper_count[top(b) as usize] >= 2;
    let is_internal = |b: usize| {
        branches[b].parent.is_some_and(|p| {
            let (below, here) = (top(p as usize) as usize, top(b) as usize);
            splits(p as usize) && splits(b) && (centres[here] - centres[below]).norm() < lengths[below] / TAU
        })
    };
    let internal: Vec<bool> = (0..branches.len()).map(is_internal).collect();
    let mut sets = UnionFind::new(branches.len());
    for b in 0..branches.len() {
        if let (true, Some(p)) = (internal[b], branches[b].parent) {
            sets.union(p, b as u32);
        }
    }
    // Branches are numbered depth-first, so the first splitting branch of a set is its incoming one.
    let mut index_of_root = vec![usize::MAX; branches.len()];
    let mut out: Vec<Junction> = Vec::new();
    for b in (0..branches.len()).filter(|&b| splits(b)) {
        let r = sets.find(b as u32) as usize;
        if index_of_root[r] == usize::MAX {
            index_of_root[r] = out.len();
            out.push(Junction {
                joints: Vec::new(),
                incoming: b as u32,
                internal: Vec::new(),
                outgoing: Vec::new(),
            });
        }
        let j = &mut out[index_of_root[r]];
        j.joints.push(top(b));
        if internal[b] {
            j.internal.push(b as u32);
        }
        j.outgoing
            .extend(branches[b].children.iter().filter(|&&c| !internal[c as usize]));
    }
    out
}
