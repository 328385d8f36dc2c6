//! Skeletons of the paper's three prototypes (Fig. 1), sized for the 700 mm column of Table 1
//! printed with a 30 mm lattice offset: a root tube of radius 70 mm, branches of 38-50 mm.
//! All dimensions scale with `height / 700`.

use super::skeleton::Skeleton;
use crate::error::{require_positive, Error, Result};
use nalgebra::Point3;

/// The paper's prototype height (Table 1).
const PAPER_HEIGHT: f64 = 700.0;

fn scaled(s: f64, x: f64, y: f64, z: f64) -> Point3<f64> {
    Point3::new(x * s, y * s, z * s)
}

/// Root (r 70) up to a joint at z = 300, two branches (r 50) tilted 25 degrees to z = 700.
pub fn two_branch_skeleton(height: f64) -> Result<Skeleton> {
    require_positive("height", height)?;
    let s = height / PAPER_HEIGHT;
    let mut k = Skeleton::new(Point3::origin(), 70.0 * s);
    let joint = k.add_node(0, scaled(s, 0.0, 0.0, 300.0), 65.0 * s)?;
    k.add_node(joint, scaled(s, 190.0, 0.0, 700.0), 50.0 * s)?;
    k.add_node(joint, scaled(s, -190.0, 0.0, 700.0), 50.0 * s)?;
    Ok(k)
}

/// Root (r 75) up to a joint at z = 280, `count` branches (r 45) evenly around, tilted 25 degrees.
pub fn multi_branch_skeleton(height: f64, count: usize) -> Result<Skeleton> {
    require_positive("height", height)?;
    if !(2..=6).contains(&count) {
        return Err(Error::InvalidArgument(format!(
            "multi-branch count must be 2..=6 (the paper uses 3), got {count}"
        )));
    }
    let s = height / PAPER_HEIGHT;
    let mut k = Skeleton::new(Point3::origin(), 75.0 * s);
    let joint = k.add_node(0, scaled(s, 0.0, 0.0, 280.0), 70.0 * s)?;
    for i in 0..count {
        let phi = std::f64::consts::TAU * i as f64 / count as f64;
        k.add_node(joint, scaled(s, 200.0 * phi.cos(), 200.0 * phi.sin(), 700.0), 45.0 * s)?;
    }
    Ok(k)
}

/// Root (r 70) to a joint at z = 250; branch A (r 48) to z = 700; branch B (r 52) to a second
/// joint at z = 460, splitting into two (r 38) across the plane of the first split.
pub fn multi_level_skeleton(height: f64) -> Result<Skeleton> {
    require_positive("height", height)?;
    let s = height / PAPER_HEIGHT;
    let mut k = Skeleton::new(Point3::origin(), 70.0 * s);
    let joint = k.add_node(0, scaled(s, 0.0, 0.0, 250.0), 65.0 * s)?;
    k.add_node(joint, scaled(s, 200.0, 0.0, 700.0), 48.0 * s)?;
    let second = k.add_node(joint, scaled(s, -140.0, 0.0, 460.0), 52.0 * s)?;
    k.add_node(second, scaled(s, -200.0, 130.0, 700.0), 38.0 * s)?;
    k.add_node(second, scaled(s, -200.0, -130.0, 700.0), 38.0 * s)?;
    Ok(k)
}
