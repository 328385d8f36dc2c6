//! Welding coincident vertices (unwelded seams of Rhino meshes), and finding the ones left.
//!
//! Vertices are binned in a grid of cells one tolerance wide; a vertex merges into the first
//! vertex (lowest index) of its own or a neighbouring cell within the tolerance, so the result
//! does not depend on the order of the neighbours visited.

use nalgebra::Point3;
use std::collections::HashMap;

type Cell = [i64; 3];

fn cell(p: &Point3<f64>, size: f64) -> Cell {
    [p.x, p.y, p.z].map(|c| (c / size).floor() as i64)
}

/// For each vertex, the vertex it merges into (itself when it stays): the lowest-index vertex
/// within `tolerance` that itself stays.
pub fn merge_map(positions: &[Point3<f64>], tolerance: f64) -> Vec<u32> {
    let mut grid: HashMap<Cell, Vec<u32>> = HashMap::new();
    let mut target = Vec::with_capacity(positions.len());
    for (v, p) in positions.iter().enumerate() {
        let [x, y, z] = cell(p, tolerance);
        let mut into = v as u32;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let kept = grid.get(&[x + dx, y + dy, z + dz]).into_iter().flatten();
                    for &k in kept.filter(|&&k| (positions[k as usize] - p).norm() <= tolerance) {
                        into = into.min(k);
                    }
                }
            }
        }
        if into == v as u32 {
            grid.entry([x, y, z]).or_default().push(into);
        }
        target.push(into);
    }
    target
}

/// Pairs `(a, b)`, `a < b`, of the `candidates` that lie exactly on top of each other.
pub fn coincident(positions: &[Point3<f64>], candidates: &[u32]) -> Vec<(u32, u32)> {
    let mut seen: HashMap<[u64; 3], u32> = HashMap::new();
    let mut pairs = Vec::new();
    for &v in candidates {
        let p = positions[v as usize];
        let key = [p.x, p.y, p.z].map(|c| (c + 0.0).to_bits());
        match seen.get(&key) {
            Some(&first) => pairs.push((first.min(v), first.max(v))),
            None => {
                seen.insert(key, v);
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_within_the_tolerance_merge_into_the_lowest_index() {
        let p = [
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 0.0, 0.0),
            Point3::new(0.0004, 0.0, 0.0),
            Point3::new(1.0, 0.0003, 0.0),
            Point3::new(0.5, 0.0, 0.0),
        ];
        assert_eq!(merge_map(&p, 1e-3), vec![0, 1, 0, 1, 4]);
        assert_eq!(merge_map(&p, 1e-5), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn exact_duplicates_are_found_once_each() {
        let p = [
            Point3::new(1.0, 2.0, 3.0),
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(1.0, 2.0, 3.0),
            Point3::new(-0.0, 0.0, 0.0),
        ];
        assert_eq!(coincident(&p, &[0, 1, 2, 3]), vec![(0, 2), (1, 3)]);
        assert!(coincident(&p, &[0, 1]).is_empty());
    }
}
