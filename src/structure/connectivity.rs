//! Support check before a solve (pb-construction's `check_connected`): a breadth-first search over
//! the printed struts from the fixed nodes. Printed nodes it does not reach hang from nothing; they
//! are grouped into pieces (connected sub-structures) so a report can name each one.

use crate::mesh::adjacency;
use std::collections::VecDeque;

/// The pieces of the frame `members` that no chain of members links to a fixed node: each piece's
/// nodes ascending, pieces by their first node.
pub fn unsupported(fixed: &[bool], members: &[[u32; 2]]) -> Vec<Vec<u32>> {
    let n = fixed.len();
    let (ptr, adjacent) = adjacency(n, members, |_, w| w);
    let touched = |v: usize| ptr[v + 1] > ptr[v];
    let mut reached = fixed.to_vec();
    let mut queue: VecDeque<u32> = (0..n as u32).filter(|&v| fixed[v as usize]).collect();
    let visit = |queue: &mut VecDeque<u32>, reached: &mut Vec<bool>, piece: &mut Vec<u32>| {
        while let Some(v) = queue.pop_front() {
            piece.push(v);
            for &w in &adjacent[ptr[v as usize]..ptr[v as usize + 1]] {
                if !reached[w as usize] {
                    reached[w as usize] = true;
                    queue.push_back(w);
                }
            }
        }
    };
    visit(&mut queue, &mut reached, &mut Vec::new());
    let mut pieces = Vec::new();
    for v in 0..n {
        if touched(v) && !reached[v] {
            reached[v] = true;
            let mut piece = Vec::new();
            queue.push_back(v as u32);
            visit(&mut queue, &mut reached, &mut piece);
            piece.sort_unstable();
            pieces.push(piece);
        }
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_every_piece_without_support_and_nothing_else() {
        // 0 fixed; 0-1-2 a chain from the plate; 3-4 and 5-6-7 floating; 8 untouched.
        let fixed = [true, false, false, false, false, false, false, false, false];
        let members = [[0, 1], [1, 2], [4, 3], [6, 7], [5, 6]];
        assert_eq!(unsupported(&fixed, &members), vec![vec![3, 4], vec![5, 6, 7]]);
        // Bridging 2-4 supports the first piece; a fixed node 7 supports the second.
        let members = [[0, 1], [1, 2], [4, 3], [2, 4], [6, 7], [5, 6]];
        let mut fixed = fixed;
        fixed[7] = true;
        assert!(unsupported(&fixed, &members).is_empty());
        // Nothing fixed: everything printed hangs.
        assert_eq!(unsupported(&[false; 3], &[[2, 1]]), vec![vec![1, 2]]);
    }
}
