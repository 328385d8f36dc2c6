//! Seam alignment: the paper's ClosestPoint, restricted to the curve's points so that the seam stays
//! on a mesh edge.

use crate::slicing::Curve;
use nalgebra::Point3;

/// Makes the point of the closed `curve` nearest to `target` its seam (`points[0]`).
pub(super) fn rotate_to_nearest(curve: &mut Curve, target: &Point3<f64>) {
    let nearest = curve
        .points
        .iter()
        .map(|p| (p - target).norm_squared())
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(i, _)| i);
    curve.points.rotate_left(nearest);
    curve.edges.rotate_left(nearest);
    curve.params.rotate_left(nearest);
}
