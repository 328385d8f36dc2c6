//! Tool orientation (paper 4.4): the nozzle follows the directed graph, the branch direction between
//! consecutive layer centres, clamped to a cone of `max_tilt` around gravity, and blends linearly
//! along each layer's walk from the axis of the layer beneath to its own, so it changes smoothly.

use crate::graph_gen::CurveGraph;
use crate::slicing::Layers;
use nalgebra::Vector3;

/// Straight down: the nozzle axis of an untilted tool.
pub const DOWN: Vector3<f64> = Vector3::new(0.0, 0.0, -1.0);

/// Angle between a tool axis and straight down (degrees).
pub fn tilt_deg(axis: &Vector3<f64>) -> f64 {
    axis.normalize().dot(&DOWN).clamp(-1.0, 1.0).acos().to_degrees()
}

/// The axis turned toward straight down until its tilt is at most `max_tilt_deg`.
pub fn clamp_tilt(axis: Vector3<f64>, max_tilt_deg: f64) -> Vector3<f64> {
    let axis = axis.try_normalize(1e-12).unwrap_or(DOWN);
    if tilt_deg(&axis) <= max_tilt_deg {
        return axis;
    }
    let sideways = axis - DOWN * axis.dot(&DOWN);
    match sideways.try_normalize(1e-12) {
        Some(h) => {
            let t = max_tilt_deg.to_radians();
            DOWN * t.cos() + h * t.sin()
        }
        None => DOWN,
    }
}

/// Normalised linear blend from `a` to `b`; stays inside any cone around gravity holding both.
pub fn blend(a: &Vector3<f64>, b: &Vector3<f64>, t: f64) -> Vector3<f64> {
    (a * (1.0 - t) + b * t).try_normalize(1e-12).unwrap_or(*b)
}

/// The clamped tool axis of every curve: minus the branch direction, by central differences of the
/// layer centres along the branch (the parent's top curve below a branch's first layer).
pub fn curve_axes(graph: &CurveGraph, layers: &Layers, max_tilt_deg: f64) -> Vec<Vector3<f64>> {
    let centre = |c: u32| layers.curves[c as usize].centre;
    let mut axes = vec![DOWN; layers.curves.len()];
    for branch in &graph.branches {
        let below_first = branch
            .parent
            .and_then(|p| graph.branches.get(p as usize)?.curves.last().copied());
        for (j, &c) in branch.curves.iter().enumerate() {
            let lower = if j == 0 {
                below_first
            } else {
                Some(branch.curves[j - 1])
            };
            let upper = branch.curves.get(j + 1).copied();
            let up = match (lower, upper) {
                (Some(l), Some(u)) => centre(u) - centre(l),
                (Some(l), None) => centre(c) - centre(l),
                (None, Some(u)) => centre(u) - centre(c),
                (None, None) => -DOWN,
            };
            axes[c as usize] = clamp_tilt(-up, max_tilt_deg);
        }
    }
    axes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::synthetic;

    #[test]
    fn clamp_keeps_small_tilts_and_caps_large_ones_in_the_same_plane() {
        let small = Vector3::new(0.1, 0.0, -1.0);
        assert!((clamp_tilt(small, 30.0) - small.normalize()).norm() < 1e-12);
        let flat = clamp_tilt(Vector3::new(1.0, 1.0, 0.0), 30.0);
        assert!((tilt_deg(&flat) - 30.0).abs() < 1e-9);
        assert!(
            (flat.x - flat.y).abs() < 1e-12 && flat.x > 0.0,
            "tilted toward the original side"
        );
        assert_eq!(
            clamp_tilt(Vector3::new(0.0, 0.0, 1.0), 30.0),
            DOWN,
            "pointing up falls back to down"
        );
    }

    #[test]
    fn axes_follow_the_branch_direction_within_the_clamp() {
        let (layers, graph, _) = synthetic::y_tree(4, 6, 40.0, 20.0);
        let axes = curve_axes(&graph, &layers, 30.0);
        assert!((axes[0] - DOWN).norm() < 1e-12, "vertical root: straight down");
        // Children lean outward by 4 mm per 20 mm layer: atan(0.2) = 11.3 deg, nozzle leaning inward.
        let left_mid = graph.branches[1].curves[3] as usize;
        assert!((tilt_deg(&axes[left_mid]) - 0.2f64.atan().to_degrees()).abs() < 1e-9);
        assert!(
            axes[left_mid].x > 0.0,
            "left child goes -x upward, so the nozzle points +x downward"
        );
        // The first child layer sees the jump from the root centre: clamped.
        assert!(axes.iter().all(|a| tilt_deg(a) <= 30.0 + 1e-9));
    }
}
