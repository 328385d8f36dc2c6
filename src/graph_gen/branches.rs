//! Branches: maximal chains of curves in which every curve has exactly one lower and one upper
//! neighbour, except at the chain's ends. A curve continues the branch of its lower neighbour when
//! it is that neighbour's only upper neighbour and has no other lower neighbour; otherwise it starts
//! a branch (at the source, after a joint, at a merge). Branches are numbered depth-first from the
//! lowest root, children in order of their first curve's height, so `{branch; layer}` paths follow
//! the printing order of DFS.

use super::Branch;

/// Orders curves for every tie-break: lower centre first, then lower index.
pub(super) fn height_key(centre_z: &[f64], c: u32) -> (f64, u32) {
    (centre_z[c as usize], c)
}

/// The branches and each curve's `{branch; layer}` path. `order` lists the curves by level.
pub(super) fn branches(
    lower: &[Vec<u32>],
    upper: &[Vec<u32>],
    order: &[u32],
    centre_z: &[f64],
) -> (Vec<Branch>, Vec<[u32; 2]>) {
    let n = lower.len();
    let mut branch_of = vec![u32::MAX; n];
    let mut chains: Vec<Vec<u32>> = Vec::new();
    let mut parent: Vec<Option<u32>> = Vec::new();
    for &c in order {
        let lows = &lower[c as usize];
        let continues = lows.len() == 1 && upper[lows[0] as usize].len() == 1;
        if continues {
            let b = branch_of[lows[0] as usize];
            branch_of[c as usize] = b;
            chains[b as usize].push(c);
        } else {
            branch_of[c as usize] = chains.len() as u32;
            parent.push(lows.first().map(|&l| branch_of[l as usize]));
            chains.push(vec![c]);
        }
    }
    // Renumber depth-first from the roots.
    let first_key = |b: usize| height_key(centre_z, chains[b][0]);
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); chains.len()];
    let mut roots = Vec::new();
    for (b, p) in parent.iter().enumerate() {
        match p {
            Some(p) => children[*p as usize].push(b),
            None => roots.push(b),
        }
    }
    for list in children.iter_mut().chain(std::iter::once(&mut roots)) {
        list.sort_by(|&a, &b| {
            first_key(a)
                .partial_cmp(&first_key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        });
    }
    let mut number = vec![0u32; chains.len()];
    let mut visit: Vec<usize> = Vec::with_capacity(chains.len());
    let mut stack: Vec<usize> = roots.iter().rev().copied().collect();
    while let Some(b) = stack.pop() {
        number[b] = visit.len() as u32;
        visit.push(b);
        stack.extend(children[b].iter().rev());
    }
    let out: Vec<Branch> = visit
        .iter()
        .map(|&b| Branch {
            curves: chains[b].clone(),
            parent: parent[b].map(|p| number[p as usize]),
            children: children[b].iter().map(|&ch| number[ch]).collect(),
        })
        .collect();
    let mut path = vec![[0u32; 2]; n];
    for (i, branch) in out.iter().enumerate() {
        for (j, &c) in branch.curves.iter().enumerate() {
            path[c as usize] = [i as u32, j as u32];
        }
    }
    (out, path)
}
