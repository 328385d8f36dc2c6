//! Orientation by the paper's normal test: the normal of a curve is its area vector (the sum of
//! (centre, n_k) x (centre, n_k+1) over its points); a curve whose normal has a negative dot product
//! with the normal of the curve beneath runs the other way.

use crate::slicing::Curve;

/// Whether `curve` runs the other way round from `below`.
pub(super) fn disagrees(curve: &Curve, below: &Curve) -> bool {
    curve.area_vector().dot(&below.area_vector()) < 0.0
}

/// Whether a root curve's normal points away from the curve above it.
pub(super) fn points_down(curve: &Curve, above: &Curve) -> bool {
    curve.area_vector().dot(&(above.centre - curve.centre)) < 0.0
}

/// Reverses the curve's direction, keeping its seam.
pub(super) fn reverse(curve: &mut Curve) {
    curve.points.reverse();
    curve.edges.reverse();
    curve.params.reverse();
    if curve.closed {
        curve.points.rotate_right(1);
        curve.edges.rotate_right(1);
        curve.params.rotate_right(1);
    }
}
