//! Irregular branching tubes of a chosen size for the benchmarks: the 700 mm two-branch
//! prototype's implicit tube straight from marching tetrahedra (`prototype::contoured`), at the
//! grid step that gives the size. (The 1.17M-vertex case was a 294k contour with every
//! triangle split in four; a split contour puts edge midpoints a quarter grid step from the
//! source plane, where the heat distance is 0 and the first layer breaks open, so the large tubes
//! here are contoured directly on the finer grid.)

use appg::prototype::{contoured, two_branch_skeleton, PrototypeOptions, Resolution};
use appg::Mesh;

/// Vertices of the contoured 700 mm two-branch tube times the grid step squared (mm^2): measured,
/// 309k vertices at a 2.43 mm step.
const VERTICES_TIMES_STEP2: f64 = 1_830_000.0;

/// The contoured two-branch tube with about `vertices` vertices.
pub fn irregular_tube(vertices: f64) -> appg::Result<Mesh> {
    let options = PrototypeOptions {
        resolution: Resolution::EdgeLength((VERTICES_TIMES_STEP2 / vertices).sqrt()),
        ..PrototypeOptions::default()
    };
    contoured(&two_branch_skeleton(options.height)?, &options)
}
