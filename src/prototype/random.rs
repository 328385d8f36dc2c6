//! Random valid skeletons for property tests of the later stages: random branch counts and
//! levels, every branch going upward (tilt at most 40 degrees from vertical), no collisions.

use super::presets::two_branch_skeleton;
use super::skeleton::Skeleton;
use super::splitmix::SplitMix64;
use super::{PrototypeOptions, Resolution};
use nalgebra::{Point3, Vector3};

/// Candidates drawn before falling back to the two-branch prototype.
const ATTEMPTS: usize = 200;
const MAX_TILT_DEG: f64 = 40.0;
const MIN_TILT_DEG: f64 = 12.0;
/// Thinnest branch drawn (mm).
const MIN_RADIUS: f64 = 22.0;

/// Edge length (mm) the random skeletons are checked against: any finer resolution is valid too.
pub const RANDOM_SKELETON_MAX_EDGE: f64 = 15.0;

/// A random skeleton, valid for the default options at any edge length up to
/// [`RANDOM_SKELETON_MAX_EDGE`] (the default resolution gives 7-11 mm), with
/// branching down to `max_depth` levels (clamped to 1..=3). Same seed, same skeleton.
pub fn random_skeleton(seed: u64, max_depth: u32) -> Skeleton {
    let depth = max_depth.clamp(1, 3);
    let mut rng = SplitMix64::new(seed);
    let options = PrototypeOptions {
        resolution: Resolution::EdgeLength(RANDOM_SKELETON_MAX_EDGE),
        ..PrototypeOptions::default()
    };
    for _ in 0..ATTEMPTS {
        let candidate = draw(&mut rng, depth);
        if candidate.as_ref().is_some_and(|k| k.validate(&options).is_ok()) {
            if let Some(k) = candidate {
                return k;
            }
        }
    }
    // Unreachable in practice (tests draw thousands); a valid tree either way.
    two_branch_skeleton(700.0).unwrap_or_else(|_| Skeleton::new(Point3::origin(), 70.0))
}

fn draw(rng: &mut SplitMix64, depth: u32) -> Option<Skeleton> {
    let root_radius = rng.range(55.0, 80.0);
    let mut k = Skeleton::new(Point3::origin(), root_radius);
    let first = k
        .add_node(
            0,
            Point3::new(0.0, 0.0, rng.range(180.0, 300.0)),
            root_radius * rng.range(0.9, 1.0),
        )
        .ok()?;
    let phase = rng.range(0.0, std::f64::consts::TAU);
    grow(rng, &mut k, first, 1, depth, phase);
    Some(k)
}

/// Splits node `at` into 2-4 (first level) or 2-3 children; each may split again below `depth`.
fn grow(rng: &mut SplitMix64, k: &mut Skeleton, at: usize, level: u32, depth: u32, phase: f64) {
    let count = if level == 1 { rng.int(2, 4) } else { rng.int(2, 3) };
    let parent = k.nodes()[at];
    let sector = std::f64::consts::TAU / f64::from(count);
    for i in 0..count {
        let phi = phase + sector * (f64::from(i) + rng.range(-0.15, 0.15));
        let tilt = rng.range(MIN_TILT_DEG, MAX_TILT_DEG).to_radians();
        let dir = Vector3::new(tilt.sin() * phi.cos(), tilt.sin() * phi.sin(), tilt.cos());
        let radius = (parent.radius * rng.range(0.6, 0.85)).max(MIN_RADIUS);
        let length = rng.range(170.0, 300.0);
        let Ok(child) = k.add_node(at, parent.position + dir * length, radius) else {
            return;
        };
        if level < depth && rng.next_f64() < 0.5 {
            grow(rng, k, child, level + 1, depth, phi + std::f64::consts::FRAC_PI_2);
        }
    }
}
