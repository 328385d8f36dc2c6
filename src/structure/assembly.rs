//! Sparse assembly of a frame's stiffness over its free degrees of freedom, shaped so that every
//! partially printed state is a leading block of the whole structure's matrix.
//!
//! The free nodes (6 dofs each; fixed nodes have none) are ranked by the first printed strut that
//! touches them. The struts printed up to any point then touch exactly the ranks below some count,
//! so each state's matrix is the leading principal block of one pattern, computed once: the lower
//! triangle of the whole structure in compressed columns. The values of a state are the whole
//! pattern's values with the struts printed so far added, one strut at a time as the print
//! advances; an entry whose strut is not printed yet is an explicit zero.

use super::frame::{uniform_load, Beam, Matrix12, Vector12};
use crate::error::{invalid_arg, Result};
use nalgebra::{Point3, Vector3};

/// A frame to analyse: members in printing order between nodes, some nodes fixed.
#[derive(Debug, Clone, Copy)]
pub struct FrameInput<'a> {
    pub positions: &'a [Point3<f64>],
    /// Fixed nodes (all six dofs held): on the build plate.
    pub fixed: &'a [bool],
    /// `[a, b]` node pairs, in the order they are built.
    pub members: &'a [[u32; 2]],
    pub beam: Beam,
    /// Self-weight per length of a member (N/mm).
    pub weight: Vector3<f64>,
}

/// One member: its nodes' ranks (`None` when fixed), stiffness and self-weight loads, global.
#[derive(Debug, Clone)]
struct Element {
    ranks: [Option<u32>; 2],
    stiffness: Matrix12,
    load: Vector12,
    /// Where the off-diagonal block goes: index of the higher rank among the lower's neighbours.
    slot: u32,
}

/// The whole frame assembled once: numbering, element matrices, pattern.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// Per node, its rank among the free nodes (first touch order), if free and touched.
    rank: Vec<Option<u32>>,
    /// Per rank, the node.
    nodes: Vec<u32>,
    /// Per member, the count of ranks its prefix (members up to and including it) touches.
    ranks_after: Vec<u32>,
    elements: Vec<Element>,
    /// Per rank, the higher ranks it shares a member with (sorted), as `neighbour_ptr` slices.
    neighbour_ptr: Vec<usize>,
    neighbours: Vec<u32>,
    /// The lower triangle of the whole structure (dofs `6 rank + d`), compressed columns.
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
}

/// Dof names in element order.
pub const DOF_NAMES: [&str; 6] = ["ux", "uy", "uz", "rx", "ry", "rz"];

impl Assembly {
    pub fn new(input: &FrameInput) -> Result<Assembly> {
        let n = input.positions.len();
        if input.fixed.len() != n {
            return invalid_arg!("{} fixed flags for {n} nodes", input.fixed.len());
        }
        if let Some(i) = input
            .positions
            .iter()
            .position(|p| !p.coords.iter().all(|v| v.is_finite()))
        {
            return invalid_arg!("node {i} has a non-finite position");
        }
        let mut rank = vec![None; n];
        let mut nodes = Vec::new();
        let mut ranks_after = Vec::with_capacity(input.members.len());
        for (m, &[a, b]) in input.members.iter().enumerate() {
            if a as usize >= n || b as usize >= n {
                return invalid_arg!("strut {m} joins nodes {a} and {b}, but there are {n} nodes");
            }
            let length = (input.positions[b as usize] - input.positions[a as usize]).norm();
            if length.is_nan() || length <= 0.0 {
                return invalid_arg!("strut {m} from node {a} to node {b} has no length");
            }
            for v in [a, b] {
                if !input.fixed[v as usize] && rank[v as usize].is_none() {
                    rank[v as usize] = Some(nodes.len() as u32);
                    nodes.push(v);
                }
            }
            ranks_after.push(nodes.len() as u32);
        }
        // Neighbour lists of the lower triangle: each pair once, from its lower rank.
        let mut lists = vec![Vec::new(); nodes.len()];
        for &[a, b] in input.members {
            if let (Some(p), Some(q)) = (rank[a as usize], rank[b as usize]) {
                lists[p.min(q) as usize].push(p.max(q));
            }
        }
        for l in &mut lists {
            l.sort_unstable();
            l.dedup();
        }
        let mut neighbour_ptr = vec![0];
        let mut neighbours = Vec::new();
        for l in &lists {
            neighbours.extend_from_slice(l);
            neighbour_ptr.push(neighbours.len());
        }
        let (col_ptr, row_idx) = lower_pattern(&neighbour_ptr, &neighbours);
        let elements = input
            .members
            .iter()
            .map(|&[a, b]| {
                let (pa, pb) = (input.positions[a as usize], input.positions[b as usize]);
                let ranks = [rank[a as usize], rank[b as usize]];
                let slot = match ranks {
                    [Some(p), Some(q)] => {
                        let list = &neighbours[neighbour_ptr[p.min(q) as usize]..neighbour_ptr[p.min(q) as usize + 1]];
                        list.binary_search(&p.max(q)).unwrap_or_default() as u32
                    }
                    _ => 0,
                };
                Element {
                    ranks,
                    stiffness: input.beam.stiffness(&pa, &pb),
                    load: uniform_load(&pa, &pb, &input.weight),
                    slot,
                }
            })
            .collect();
        Ok(Assembly {
            rank,
            nodes,
            ranks_after,
            elements,
            neighbour_ptr,
            neighbours,
            col_ptr,
            row_idx,
        })
    }

    /// Free nodes touched by the whole frame.
    pub fn n_ranks(&self) -> usize {
        self.nodes.len()
    }

    pub fn n_members(&self) -> usize {
        self.elements.len()
    }

    /// The node of a rank.
    pub fn node(&self, rank: u32) -> u32 {
        self.nodes[rank as usize]
    }

    /// The rank of a node (`None`: fixed or never touched).
    pub fn rank(&self, node: u32) -> Option<u32> {
        self.rank.get(node as usize).copied().flatten()
    }

    /// Ranks touched by the first `members` members.
    pub fn ranks_touched(&self, members: usize) -> usize {
        members.checked_sub(1).map_or(0, |m| self.ranks_after[m] as usize)
    }

    /// Stored entries of the whole pattern.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// The higher ranks rank `r` shares a member with.
    pub fn neighbours(&self, r: usize) -> &[u32] {
        &self.neighbours[self.neighbour_ptr[r]..self.neighbour_ptr[r + 1]]
    }

    /// Member `m`: the ranks of its ends (`None` where fixed), its 12x12 stiffness and its 12
    /// self-weight loads in lattice coordinates.
    pub fn member(&self, m: usize) -> ([Option<u32>; 2], &Matrix12, &Vector12) {
        let e = &self.elements[m];
        (e.ranks, &e.stiffness, &e.load)
    }

    /// Adds member `m`'s loads to `rhs` (6 per rank).
    pub fn add_load(&self, m: usize, rhs: &mut [f64]) {
        let e = &self.elements[m];
        for (end, r) in e.ranks.iter().enumerate() {
            if let Some(r) = r {
                for d in 0..6 {
                    rhs[6 * *r as usize + d] += e.load[6 * end + d];
                }
            }
        }
    }

    /// Adds member `m`'s stiffness to `values` (the whole pattern's) and its loads to `rhs` (6 per rank).
    pub fn add_member(&self, m: usize, values: &mut [f64], rhs: &mut [f64]) {
        self.add_load(m, rhs);
        let e = &self.elements[m];
        for (end, r) in e.ranks.iter().enumerate() {
            let Some(r) = r else { continue };
            for c in 0..6 {
                // Diagonal block, lower triangle: column (r, c) starts with rows (r, c..6).
                let start = self.col_ptr[6 * *r as usize + c];
                for row in c..6 {
                    values[start + row - c] += e.stiffness[(6 * end + row, 6 * end + c)];
                }
            }
        }
        if let [Some(p), Some(q)] = e.ranks {
            // Off-diagonal block: column (lower, c), rows (higher, 0..6) after the diagonal rows.
            let (lo, hi, lo_end, hi_end) = if p < q { (p, q, 0, 1) } else { (q, p, 1, 0) };
            for c in 0..6 {
                let start = self.col_ptr[6 * lo as usize + c] + (6 - c) + 6 * e.slot as usize;
                for row in 0..6 {
                    values[start + row] += e.stiffness[(6 * hi_end + row, 6 * lo_end + c)];
                }
            }
            debug_assert!(self.neighbours(lo as usize)[e.slot as usize] == hi);
        }
    }

    /// The leading block over the first `ranks` ranks: its column pointers and row indices (the
    /// values are the same prefix of each column of the whole pattern, see [`Assembly::leading_values`]).
    pub fn leading_pattern(&self, ranks: usize) -> (Vec<usize>, Vec<usize>) {
        let mut col_ptr = Vec::with_capacity(6 * ranks + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for col in 0..6 * ranks {
            let len = self.leading_len(col, ranks);
            let start = self.col_ptr[col];
            row_idx.extend_from_slice(&self.row_idx[start..start + len]);
            col_ptr.push(row_idx.len());
        }
        (col_ptr, row_idx)
    }

    /// The leading block's values out of the whole pattern's `values`.
    pub fn leading_values(&self, ranks: usize, values: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for col in 0..6 * ranks {
            let start = self.col_ptr[col];
            out.extend_from_slice(&values[start..start + self.leading_len(col, ranks)]);
        }
    }

    /// Entries of column `col` within the leading block of `ranks` ranks.
    fn leading_len(&self, col: usize, ranks: usize) -> usize {
        let (r, c) = (col / 6, col % 6);
        let inside = self.neighbours(r).partition_point(|&q| (q as usize) < ranks);
        6 - c + 6 * inside
    }
}

/// The dof-level lower triangle of rank neighbour lists: column (r, c) holds rows (r, c..6), then
/// (q, 0..6) for each higher neighbour q.
fn lower_pattern(neighbour_ptr: &[usize], neighbours: &[u32]) -> (Vec<usize>, Vec<usize>) {
    let mut col_ptr = vec![0];
    let mut row_idx = Vec::new();
    for r in 0..neighbour_ptr.len() - 1 {
        for c in 0..6 {
            row_idx.extend((c..6).map(|row| 6 * r + row));
            for &q in &neighbours[neighbour_ptr[r]..neighbour_ptr[r + 1]] {
                row_idx.extend((0..6).map(|row| 6 * q as usize + row));
            }
            col_ptr.push(row_idx.len());
        }
    }
    (col_ptr, row_idx)
}

#[cfg(test)]
mod tests {
    use super::super::frame::Section;
    use super::*;

    fn beam() -> Beam {
        Beam {
            young_modulus: 3457.0,
            shear_modulus: 1294.0,
            section: Section::circular(2.0),
        }
    }

    /// A small frame: a fixed base node 0, a triangle 1-2-3 above it, printed in an order that
    /// touches nodes out of index order.
    fn small() -> (Vec<Point3<f64>>, Vec<bool>, Vec<[u32; 2]>) {
        let positions = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(10.0, 0.0, 20.0),
            Point3::new(-5.0, 8.0, 20.0),
            Point3::new(-5.0, -8.0, 22.0),
        ];
        let fixed = vec![true, false, false, false];
        let members = vec![[0, 3], [3, 1], [1, 2], [2, 3], [0, 2]];
        (positions, fixed, members)
    }

    /// Dense lower triangle of the leading block from the assembled values.
    fn dense(asm: &Assembly, ranks: usize, values: &[f64]) -> nalgebra::DMatrix<f64> {
        let (col_ptr, row_idx) = asm.leading_pattern(ranks);
        let mut v = Vec::new();
        asm.leading_values(ranks, values, &mut v);
        let mut k = nalgebra::DMatrix::zeros(6 * ranks, 6 * ranks);
        for col in 0..6 * ranks {
            for i in col_ptr[col]..col_ptr[col + 1] {
                k[(row_idx[i], col)] = v[i];
                k[(col, row_idx[i])] = v[i];
            }
        }
        k
    }

    #[test]
    fn ranks_follow_first_touch_and_every_prefix_is_a_leading_block() {
        let (positions, fixed, members) = small();
        let input = FrameInput {
            positions: &positions,
            fixed: &fixed,
            members: &members,
            beam: beam(),
            weight: Vector3::new(0.0, 0.0, -1e-4),
        };
        let asm = Assembly::new(&input).unwrap();
        assert_eq!(asm.nodes, vec![3, 1, 2]);
        assert_eq!((asm.rank(0), asm.rank(2)), (None, Some(2)));
        assert_eq!(
            (0..=5).map(|m| asm.ranks_touched(m)).collect::<Vec<_>>(),
            vec![0, 1, 2, 3, 3, 3]
        );
        // Each prefix's leading block equals the dense assembly of its members.
        let mut values = vec![0.0; asm.nnz()];
        let mut rhs = vec![0.0; 6 * asm.n_ranks()];
        for m in 0..members.len() {
            asm.add_member(m, &mut values, &mut rhs);
            let ranks = asm.ranks_touched(m + 1);
            let mut expected = nalgebra::DMatrix::<f64>::zeros(6 * ranks, 6 * ranks);
            for &[a, b] in &members[..=m] {
                let k = beam().stiffness(&positions[a as usize], &positions[b as usize]);
                for (i, ni) in [a, b].into_iter().enumerate() {
                    for (j, nj) in [a, b].into_iter().enumerate() {
                        if let (Some(p), Some(q)) = (asm.rank(ni), asm.rank(nj)) {
                            let mut block = expected.view_mut((6 * p as usize, 6 * q as usize), (6, 6));
                            block += k.fixed_view::<6, 6>(6 * i, 6 * j);
                        }
                    }
                }
            }
            let got = dense(&asm, ranks, &values);
            assert!((got - &expected).norm() <= 1e-12 * expected.norm(), "prefix {}", m + 1);
        }
        // Loads: the total vertical load on free nodes plus the fixed node's share is the weight.
        let total: f64 = members
            .iter()
            .map(|&[a, b]| (positions[b as usize] - positions[a as usize]).norm())
            .sum();
        let on_fixed: f64 = [0usize, 4]
            .iter()
            .map(|&m| {
                let [a, b] = members[m];
                (positions[b as usize] - positions[a as usize]).norm() / 2.0
            })
            .sum();
        let free_z: f64 = (0..asm.n_ranks()).map(|r| rhs[6 * r + 2]).sum();
        assert!((free_z + 1e-4 * (total - on_fixed)).abs() < 1e-15);
    }

    #[test]
    fn bad_frames_are_refused_naming_the_strut() {
        let (positions, fixed, _) = small();
        for (members, what) in [(vec![[0, 9]], "strut 0"), (vec![[0, 1], [2, 2]], "strut 1")] {
            let input = FrameInput {
                positions: &positions,
                fixed: &fixed,
                members: &members,
                beam: beam(),
                weight: Vector3::zeros(),
            };
            match Assembly::new(&input) {
                Err(crate::Error::InvalidArgument(m)) => assert!(m.contains(what), "{m}"),
                other => panic!("{other:?}"),
            }
        }
    }
}
