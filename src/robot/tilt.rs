//! The second freedom: where the free rotation alone leaves a visit short of a margin, nearby
//! visits may tilt the nozzle axis (inside the path's tilt cone) about one direction per stretch,
//! the one that turns the flange axis away from the forearm axis (the wrist singularity is where
//! they align). Each such visit gets candidates at +-3 deg steps; the programme picks, ramping the
//! tilt in and out at most one step per visit.

use super::free_rotation::{Candidate, Choice};
use super::model::Model;
use crate::path::Path;
use nalgebra::{Rotation3, Unit, Vector3};

/// Tilt step between candidates, and the most a visit's tilt changes from the previous one (deg).
pub const STEP_DEG: f64 = 3.0;
/// Steps on each side: up to 15 deg from the path's axis.
const STEPS: usize = 5;
/// Visits on each side of a short one that may tilt, so the tilt can ramp in and out.
const REACH: usize = STEPS + 2;
/// Visits on each side of a tilting stretch that the second choice may change as well, so the
/// rotations can settle back onto the first choice's (the programme's paths merge within a few
/// visits; beyond this they are taken as merged).
pub const SETTLE: usize = 24;

/// The tilt candidates and where the choice must be made again.
pub struct Tilted {
    /// Candidate axes per visit (index 0: the path's own).
    pub candidates: Vec<Vec<Candidate>>,
    /// Inclusive visit ranges, apart, holding every visit with tilts and [`SETTLE`] visits on
    /// either side.
    pub windows: Vec<(usize, usize)>,
}

/// Candidate axes per visit: `base` (the path's own axis first) with tilts of the own axis
/// around the visits whose chosen state misses a margin, each costing `cost(visit, axis)`; or
/// None when no visit misses one.
pub fn candidates(
    model: &Model,
    path: &Path,
    choices: &[Choice],
    base: &[Vec<Candidate>],
    cost: impl Fn(usize, &Vector3<f64>) -> f64,
) -> Option<Tilted> {
    let n = choices.len();
    let short: Vec<usize> = (0..n).filter(|&v| choices[v].score < 0.0).collect();
    if short.is_empty() {
        return None;
    }
    // Stretches of visits within REACH of a short one, each with its worst visit.
    let mut stretches: Vec<(usize, usize, usize)> = Vec::new();
    for &v in &short {
        let (lo, hi) = (v.saturating_sub(REACH), (v + REACH).min(n - 1));
        match stretches.last_mut() {
            Some(s) if lo <= s.1 + 1 => {
                s.1 = hi;
                if choices[v].score < choices[s.2].score {
                    s.2 = v;
                }
            }
            _ => stretches.push((lo, hi, v)),
        }
    }
    let max_tilt = path.options.max_tilt_deg;
    let down = -Vector3::z();
    let mut out = base.to_vec();
    let mut windows: Vec<(usize, usize)> = Vec::new();
    for (lo, hi, worst) in stretches {
        let Some(about) = away_from_forearm(model, &path.visits[worst].tool_axis, &choices[worst]) else {
            continue;
        };
        let (a, b) = (lo.saturating_sub(SETTLE), (hi + SETTLE).min(n - 1));
        match windows.last_mut() {
            Some(w) if a <= w.1 + 1 => w.1 = b,
            _ => windows.push((a, b)),
        }
        for (v, list) in out.iter_mut().enumerate().take(hi + 1).skip(lo) {
            let own = list[0].axis;
            for k in 1..=STEPS {
                for sign in [-1.0, 1.0] {
                    let tilt = sign * STEP_DEG * k as f64;
                    let axis = Rotation3::from_axis_angle(&about, tilt.to_radians()) * own;
                    if axis.angle(&down).to_degrees() <= max_tilt + 1e-9 {
                        list.push(Candidate {
                            axis,
                            tilt_deg: tilt,
                            cost: cost(v, &axis),
                        });
                    }
                }
            }
        }
    }
    Some(Tilted {
        candidates: out,
        windows,
    })
}

/// The rotation axis (part frame) that tilts `axis` away from the forearm at the chosen state.
fn away_from_forearm(model: &Model, axis: &Vector3<f64>, choice: &Choice) -> Option<Unit<Vector3<f64>>> {
    choice.config?;
    let points = model.opw.points(&choice.joints);
    let forearm = model.base_inv.rotation * (points.wrist - points.forearm);
    let flange_z = model.base_inv.rotation * (model.opw.forward(&choice.joints).rotation * Vector3::z());
    // Rotating by a positive angle about flange_z x forearm turns the flange towards the forearm,
    // so the candidates' negative tilts turn it away.
    Unit::try_new(flange_z.cross(&forearm), 1e-6)
        .or_else(|| Unit::try_new(axis.cross(&Vector3::x()), 1e-6))
        .or_else(|| Unit::try_new(axis.cross(&Vector3::y()), 1e-6))
}
