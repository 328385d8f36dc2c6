//! Independent cycles of the curve graph: one per edge outside a breadth-first spanning forest,
//! listed as the tree path between the edge's ends. A tree (any genus-0 tube) has none; each handle
//! of the surface (genus > 0, the paper's stated limitation) gives one.

use std::collections::VecDeque;

/// The cycles, each as its curves in order around it.
pub(super) fn cycles(lower: &[Vec<u32>], upper: &[Vec<u32>]) -> Vec<Vec<u32>> {
    let n = lower.len();
    let neighbours = |c: usize| lower[c].iter().chain(&upper[c]).copied();
    let mut parent = vec![u32::MAX; n];
    let mut depth = vec![u32::MAX; n];
    let mut out = Vec::new();
    for root in 0..n {
        if depth[root] != u32::MAX {
            continue;
        }
        depth[root] = 0;
        let mut queue = VecDeque::from([root]);
        while let Some(c) = queue.pop_front() {
            for m in neighbours(c) {
                if depth[m as usize] == u32::MAX {
                    depth[m as usize] = depth[c] + 1;
                    parent[m as usize] = c as u32;
                    queue.push_back(m as usize);
                }
            }
        }
    }
    for c in 0..n {
        for &u in &upper[c] {
            let tree_edge = parent[u as usize] == c as u32 || parent[c] == u;
            if !tree_edge {
                out.push(tree_path(c as u32, u, &parent, &depth));
            }
        }
    }
    out
}

/// The path a .. lca .. b in the spanning tree: the cycle closed by the edge (b, a).
fn tree_path(a: u32, b: u32, parent: &[u32], depth: &[u32]) -> Vec<u32> {
    let (mut x, mut y) = (a, b);
    let (mut from_a, mut from_b) = (vec![x], vec![y]);
    while x != y {
        if depth[x as usize] >= depth[y as usize] {
            x = parent[x as usize];
            from_a.push(x);
        } else {
            y = parent[y as usize];
            from_b.push(y);
        }
    }
    from_b.pop();
    from_a.extend(from_b.into_iter().rev());
    from_a
}
