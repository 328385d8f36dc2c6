//! CurveAdjust: seam alignment and orientation of the ordered curves (paper 3.4, Algorithm 3).
//!
//! Curves are visited in printing order, so the curve beneath each one is already adjusted. The
//! reference of a curve is its lower neighbour (at a merge: the top curve of its parent branch), so
//! the seam is carried along each branch and across joints from the parent's top curve.
//! - Orientation ([`orientation`]): a curve whose normal (area vector) disagrees with its
//!   reference's is reversed; a root curve is turned so its normal points up the tube.
//! - Seam ([`seam`]): `points[0]` becomes the curve point nearest the reference's seam. Only whole
//!   points are chosen, so every point stays on its mesh edge; the seam lies within one segment
//!   (about one mesh edge) of the exact closest point.

mod orientation;
mod seam;

use crate::dfs::{check, Order, OrderRules};
use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::slicing::Layers;

/// The layers with every curve's seam aligned and orientation agreeing with the curve beneath.
pub fn adjust(layers: &Layers, graph: &CurveGraph, order: &Order) -> Result<Layers> {
    if graph.n_curves != layers.curves.len() {
        return Err(Error::InvalidArgument(format!(
            "the graph has {} curves, but the layers hold {}",
            graph.n_curves,
            layers.curves.len()
        )));
    }
    for (c, curve) in layers.curves.iter().enumerate() {
        let n = curve.points.len();
        if n == 0 || curve.edges.len() != n || curve.params.len() != n {
            return Err(Error::InvalidArgument(format!(
                "curve {c} has {n} points, {} edges and {} parameters; it needs at least one point and one \
                 edge and parameter per point",
                curve.edges.len(),
                curve.params.len()
            )));
        }
    }
    // A printable order prints every curve after its reference.
    check(graph, &order.curves, OrderRules::Printable)?;
    let mut out = layers.clone();
    let (mut flipped, mut open) = (0usize, 0usize);
    for &c in &order.curves {
        let reference = reference(graph, c);
        let curve = &out.curves[c as usize];
        let flip = match reference {
            Some(r) => orientation::disagrees(curve, &out.curves[r as usize]),
            None => graph.upper[c as usize]
                .first()
                .is_some_and(|&u| orientation::points_down(curve, &out.curves[u as usize])),
        };
        let seam_target = reference.map(|r| out.curves[r as usize].points[0]);
        let curve = &mut out.curves[c as usize];
        if flip {
            orientation::reverse(curve);
            flipped += 1;
        }
        if !curve.closed {
            open += 1;
        } else if let Some(target) = seam_target {
            seam::rotate_to_nearest(curve, &target);
        }
    }
    if flipped > 0 {
        out.warnings
            .push(format!("{flipped} curves reversed to agree with the curve beneath"));
    }
    if open > 0 {
        out.warnings
            .push(format!("{open} open curves keep their seam at their first end"));
    }
    Ok(out)
}

/// The curve whose seam and normal curve `c` follows: its lower neighbour; at a merge, the one in
/// the parent branch (else the first).
fn reference(graph: &CurveGraph, c: u32) -> Option<u32> {
    let lows = &graph.lower[c as usize];
    if lows.len() > 1 {
        let parent_top = graph
            .curve_path
            .get(c as usize)
            .and_then(|p| graph.branches.get(p[0] as usize))
            .and_then(|b| b.parent)
            .and_then(|p| graph.branches.get(p as usize))
            .and_then(|b| b.curves.last().copied());
        if let Some(t) = parent_top.filter(|t| lows.contains(t)) {
            return Some(t);
        }
    }
    lows.first().copied()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dfs::dfs;
    use crate::graph_gen::build;
    use crate::slicing::test_meshes::ring_tube;
    use crate::slicing::test_support::sliced;

    #[test]
    fn seams_follow_the_curve_beneath_and_normals_agree() {
        let (mesh, field, mut layers) = sliced(&ring_tube(100.0, 20.0, 31, 16, false), 10.0);
        // Scramble seams and directions to give the adjustment work.
        for (i, c) in layers.curves.iter_mut().enumerate() {
            let n = c.points.len();
            c.points.rotate_left(i * 5 % n);
            c.edges.rotate_left(i * 5 % n);
            c.params.rotate_left(i * 5 % n);
            if i % 3 == 1 {
                orientation::reverse(c);
            }
        }
        let graph = build(&mesh, &field, &layers).unwrap();
        let order = dfs(&graph, &layers).unwrap();
        let adjusted = adjust(&layers, &graph, &order).unwrap();
        for &[l, u] in &graph.edges {
            let (lo, up) = (&adjusted.curves[l as usize], &adjusted.curves[u as usize]);
            assert!(
                lo.area_vector().dot(&up.area_vector()) > 0.0,
                "curves {l} and {u} disagree"
            );
            let d = (lo.points[0] - up.points[0]).norm();
            let nearest = up
                .points
                .iter()
                .map(|p| (p - lo.points[0]).norm())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(d, nearest, "the seam of {u} is its point nearest the seam of {l}");
            assert!(d < 40.0, "seams of {l} and {u} are {d} mm apart");
        }
        // Still the same curves: same point sets on the same edges.
        for (a, b) in layers.curves.iter().zip(&adjusted.curves) {
            let mut ea = a.edges.clone();
            let mut eb = b.edges.clone();
            ea.sort_unstable();
            eb.sort_unstable();
            assert_eq!(ea, eb);
            let [p, q] = mesh.topology().edges()[b.edges[0] as usize];
            let (pp, pq) = (mesh.positions()[p as usize], mesh.positions()[q as usize]);
            assert!((pp + (pq - pp) * b.params[0] - b.points[0]).norm() < 1e-12);
        }
        let root = &adjusted.curves[order.curves[0] as usize];
        let above = &adjusted.curves[graph.upper[order.curves[0] as usize][0] as usize];
        assert!(root.area_vector().dot(&(above.centre - root.centre)) > 0.0);
    }
}
