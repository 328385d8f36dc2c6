//! Adjacency of curves decided topologically: two curves are adjacent when they bound the same
//! connected band of mesh between their levels.
//!
//! Each triangle is cut by the levels crossing it into convex pieces, one per band (the open region
//! between two consecutive levels). Pieces of one band are joined across every mesh edge the band
//! reaches, and across the curve segment of a dropped (tiny) loop, so a band runs on past it. A
//! curve's two sides are then two band components; the curves below and above one component are
//! adjacent. Linear in the mesh size plus the number of curve points.

use super::union_find::UnionFind;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::slicing::marching::LevelSet;
use crate::slicing::Layers;
use std::collections::HashMap;

/// No kept curve: the crossing belongs to a dropped loop.
const DROPPED: u32 = u32::MAX;

/// The graph edges `[lower, upper]`, sorted, and findings for the user.
pub(super) fn adjacency(mesh: &Mesh, field: &[f64], layers: &Layers) -> Result<(Vec<[u32; 2]>, Vec<String>)> {
    check_layers(mesh, layers)?;
    let set = LevelSet::new(mesh, field, &layers.levels);
    let topo = mesh.topology();
    let tris = mesh.triangles();
    // Band range of each triangle: from the lowest to the highest band of its corners.
    let band_range = |t: usize| {
        let b = tris[t].map(|v| set.above[v as usize]);
        (b[0].min(b[1]).min(b[2]), b[0].max(b[1]).max(b[2]))
    };
    let mut offset = Vec::with_capacity(tris.len() + 1);
    offset.push(0u32);
    for t in 0..tris.len() {
        let (lo, hi) = band_range(t);
        offset.push(offset[t] + hi - lo + 1);
    }
    let piece = |t: u32, band: u32| offset[t as usize] + band - band_range(t as usize).0;
    let mut sets = UnionFind::new(offset[tris.len()] as usize);
    for (e, &[a, b]) in topo.edges().iter().enumerate() {
        let [t1, t2] = topo.edge_triangles()[e];
        if topo.is_boundary_edge(e) {
            continue;
        }
        let (pa, pb) = (set.above[a as usize], set.above[b as usize]);
        for band in pa.min(pb)..=pa.max(pb) {
            sets.union(piece(t1, band), piece(t2, band));
        }
    }
    let owner = curve_owner(layers);
    let mut sides = vec![(0u32, 0u32); layers.curves.len()];
    let mut matched = vec![false; layers.curves.len()];
    let mut stamp = set.new_stamp();
    for k in 0..layers.levels.len() {
        for chain in set.chains(k, &mut stamp)? {
            let c = chain
                .edges
                .iter()
                .find_map(|&e| owner.get(&key(k, e)).copied())
                .unwrap_or(DROPPED);
            let t = topo.edge_triangles()[chain.edges[0] as usize][0];
            let (below, above) = (piece(t, k as u32), piece(t, k as u32 + 1));
            if c == DROPPED {
                for &e in &chain.edges {
                    for t in topo.edge_triangles()[e as usize] {
                        if (t as usize) < tris.len() {
                            sets.union(piece(t, k as u32), piece(t, k as u32 + 1));
                        }
                    }
                }
            } else {
                sides[c as usize] = (below, above);
                matched[c as usize] = true;
            }
        }
    }
    if let Some(c) = matched.iter().position(|&m| !m) {
        return Err(Error::InvalidArgument(format!(
            "curve {c} does not lie on level {} of this field: the layers were not sliced from it",
            layers.curves[c].level_index
        )));
    }
    // Group the curves by band component: the curves under a band are adjacent to those over it.
    let mut bands: HashMap<u32, (Vec<u32>, Vec<u32>)> = HashMap::new();
    for (c, &(below, above)) in sides.iter().enumerate() {
        bands.entry(sets.find(above)).or_default().0.push(c as u32);
        bands.entry(sets.find(below)).or_default().1.push(c as u32);
    }
    let mut edges = Vec::new();
    let mut warnings = Vec::new();
    let mut roots: Vec<u32> = bands.keys().copied().collect();
    roots.sort_unstable();
    let genus_zero = mesh.topology().genus() == 0;
    for r in roots {
        let (under, over) = &bands[&r];
        if under.len() > 1 && over.len() > 1 {
            let rule = if genus_zero {
                "the surface has genus 0, so they are joined by a tree of nearest centres"
            } else {
                "all pairs are made adjacent"
            };
            warnings.push(format!(
                "one band joins curves {under:?} below to {over:?} above (a merge and a split within one layer \
                 interval): {rule}; a smaller interval resolves it"
            ));
            if genus_zero {
                edges.extend(nearest_tree(under, over, layers));
                continue;
            }
        }
        for &l in under {
            for &u in over {
                edges.push([l, u]);
            }
        }
    }
    edges.sort_unstable();
    Ok((edges, warnings))
}

/// A tree joining the curves under and over one band (m + n - 1 edges): each upper curve to its
/// nearest lower one, each lower curve left alone to its nearest upper one, then the nearest pairs
/// across the remaining parts. On a genus-0 surface the band holds no handle, so a tree is right;
/// which tree only a finer slicing could tell, nearness is the guess.
fn nearest_tree(under: &[u32], over: &[u32], layers: &Layers) -> Vec<[u32; 2]> {
    let dist = |l: u32, u: u32| (layers.curves[l as usize].centre - layers.curves[u as usize].centre).norm();
    let nearest = |from: u32, among: &[u32], d: &dyn Fn(u32) -> f64| {
        among
            .iter()
            .copied()
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
            .unwrap_or(from)
    };
    let mut edges: Vec<[u32; 2]> = over.iter().map(|&u| [nearest(u, under, &|l| dist(l, u)), u]).collect();
    for &l in under {
        if !edges.iter().any(|e| e[0] == l) {
            edges.push([l, nearest(l, over, &|u| dist(l, u))]);
        }
    }
    // Local indices: lower curves first, then upper ones.
    let local = |c: u32, upper: bool| {
        let list = if upper { over } else { under };
        list.iter().position(|&x| x == c).unwrap_or(0) + if upper { under.len() } else { 0 }
    };
    let mut parts = UnionFind::new(under.len() + over.len());
    for &[l, u] in &edges {
        parts.union(local(l, false) as u32, local(u, true) as u32);
    }
    loop {
        let best = under
            .iter()
            .flat_map(|&l| over.iter().map(move |&u| (l, u)))
            .filter(|&(l, u)| parts.find(local(l, false) as u32) != parts.find(local(u, true) as u32))
            .min_by(|a, b| dist(a.0, a.1).total_cmp(&dist(b.0, b.1)));
        let Some((l, u)) = best else {
            break;
        };
        parts.union(local(l, false) as u32, local(u, true) as u32);
        edges.push([l, u]);
    }
    edges
}

fn key(level: usize, edge: u32) -> u64 {
    ((level as u64) << 32) | edge as u64
}

/// Which curve each (level, crossed edge) belongs to.
fn curve_owner(layers: &Layers) -> HashMap<u64, u32> {
    let mut owner = HashMap::new();
    for (c, curve) in layers.curves.iter().enumerate() {
        for &e in &curve.edges {
            owner.insert(key(curve.level_index as usize, e), c as u32);
        }
    }
    owner
}

fn check_layers(mesh: &Mesh, layers: &Layers) -> Result<()> {
    if layers.curves.is_empty() {
        return Err(Error::EmptyResult("the layers hold no curve".into()));
    }
    if let Some(k) = layers.levels.iter().position(|l| !l.is_finite()) {
        return Err(Error::InvalidArgument(format!("level {k} is not finite")));
    }
    if let Some(k) = layers.levels.windows(2).position(|w| w[0] >= w[1]) {
        return Err(Error::InvalidArgument(format!(
            "levels must ascend: level {} ({}) is not above level {k} ({})",
            k + 1,
            layers.levels[k + 1],
            layers.levels[k]
        )));
    }
    let n_edges = mesh.topology().edges().len();
    for (c, curve) in layers.curves.iter().enumerate() {
        if curve.level_index as usize >= layers.levels.len() {
            return Err(Error::InvalidArgument(format!(
                "curve {c} is on level {}, but there are {} levels",
                curve.level_index,
                layers.levels.len()
            )));
        }
        if curve.edges.is_empty() {
            return Err(Error::InvalidArgument(format!("curve {c} has no point")));
        }
        if let Some(&e) = curve.edges.iter().find(|&&e| e as usize >= n_edges) {
            return Err(Error::InvalidArgument(format!(
                "curve {c} lies on edge {e}, but the mesh has {n_edges} edges"
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::slicing::Curve;
    use nalgebra::Point3;

    fn at(x: f64, z: f64) -> Curve {
        Curve {
            points: vec![Point3::new(x, 0.0, z)],
            edges: vec![0],
            params: vec![0.0],
            closed: true,
            level_index: z as u32,
            level: z,
            length: 1.0,
            centre: Point3::new(x, 0.0, z),
        }
    }

    #[test]
    fn an_ambiguous_band_is_joined_by_a_tree_of_nearest_centres() {
        // Two curves below (x = 0, 10), three above (x = -1, 9, 30).
        let layers = Layers {
            levels: vec![0.0, 1.0],
            curves: vec![at(0.0, 0.0), at(10.0, 0.0), at(-1.0, 1.0), at(9.0, 1.0), at(30.0, 1.0)],
            warnings: Vec::new(),
        };
        let mut edges = nearest_tree(&[0, 1], &[2, 3, 4], &layers);
        edges.sort_unstable();
        // Each upper to its nearest lower, then the nearest pair joining {0, 2} to {1, 3, 4}.
        assert_eq!(edges, vec![[0, 2], [0, 3], [1, 3], [1, 4]]);
    }
}
