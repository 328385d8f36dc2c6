//! Automatic placement: the part's distance from the A1 axis, its yaw and (with a riser) its
//! height, maximising the worst margin over the visits and the poses the travels lift to (the
//! highest the program goes, and at a travel's far end). The arm is symmetric about A1, so the
//! part's centre is put on the robot's X axis: any other bearing is the same placement with A1
//! turned. A coarse grid is scored on a few extreme visits, the best cells are refined by a
//! pattern search on more visits; the caller simulates the leaders in full and keeps the best.

use super::model::{tcp_pose, Model};
use super::opw::Configuration;
use super::{cell::BaseFrame, Margins};
use crate::error::Result;
use crate::monitor::Monitor;
use crate::path::Visit;
use nalgebra::{Point3, Unit};
use serde::Serialize;
use std::f64::consts::TAU;

/// Score of a visit no configuration reaches: below any reachable score, by the miss in mm.
const UNREACHABLE: f64 = -1.0e4;
/// Rotation steps tried per visit while placing (the simulation then uses finer ones).
const COARSE_BINS: usize = 4;
const FINE_BINS: usize = 8;
/// Visits scored on the coarse grid and while refining.
const COARSE_VISITS: usize = 64;
const FINE_VISITS: usize = 400;
/// Grid steps: distance (mm), yaw (deg), riser height (mm).
const STEP_R: f64 = 25.0;
const STEP_YAW: f64 = 15.0;
const STEP_Z: f64 = 50.0;
/// Coarse cells refined.
const LEADERS: usize = 4;

/// One placement: centre distance from the A1 axis, yaw, plate height.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Candidate {
    pub r: f64,
    pub yaw_deg: f64,
    pub z: f64,
    /// Worst visit score (see [`super::model::PoseMargins::score`]), and the configuration.
    pub score: f64,
    #[serde(skip)]
    pub config: Configuration,
}

impl Candidate {
    pub fn base(&self, centre: [f64; 2]) -> BaseFrame {
        BaseFrame::placed(centre, Point3::new(self.r, 0.0, self.z), self.yaw_deg)
    }
}

/// The part as the placement sees it: the visits, and the poses the lifts pass through (each
/// scored at every placement, as the highest and the travels' far ends are where the reach ends).
pub struct Part<'a> {
    pub visits: &'a [Visit],
    pub lifts: &'a [Visit],
    pub plate: [f64; 4],
    pub centre: [f64; 2],
}

/// A visit out of reach at a placement: by how much (mm).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Miss {
    pub visit: u32,
    pub by_mm: f64,
}

/// Ranked placements, best first.
pub fn search(
    model: &Model,
    part: &Part,
    plate_z: f64,
    max_riser: f64,
    margins: &Margins,
    monitor: &Monitor,
) -> Result<Vec<Candidate>> {
    let coarse = subset(part.visits, COARSE_VISITS);
    let fine = subset(part.visits, FINE_VISITS);
    let reach = model.arm.a1 + model.arm.wrist_reach() + model.arm.c4 + model.tcp_to_flange.translation.vector.norm();
    let half = ((part.plate[2] - part.plate[0]).hypot(part.plate[3] - part.plate[1])) / 2.0;
    let mut cells = Vec::new();
    let zs = (0..=(max_riser / STEP_Z).floor() as usize).map(|i| plate_z + i as f64 * STEP_Z);
    let zs: Vec<f64> = zs.collect();
    let nr = ((reach + half) / STEP_R).ceil() as usize;
    let total = zs.len() * nr;
    for (iz, &z) in zs.iter().enumerate() {
        for ir in 1..=nr {
            monitor.checkpoint(iz * nr + ir, total)?;
            let r = ir as f64 * STEP_R;
            for iy in 0..(360.0 / STEP_YAW) as usize {
                let c = Candidate {
                    r,
                    yaw_deg: iy as f64 * STEP_YAW,
                    z,
                    score: f64::NEG_INFINITY,
                    config: Configuration(0),
                };
                if let Some(scored) = score(model, part, &coarse, COARSE_BINS, margins, c) {
                    cells.push(scored);
                }
            }
        }
    }
    cells.sort_by(|a, b| b.score.total_cmp(&a.score));
    let mut leaders: Vec<Candidate> = Vec::new();
    for c in cells {
        let distinct = leaders
            .iter()
            .all(|l| (l.r - c.r).abs() > STEP_R * 1.5 || yaw_gap(l.yaw_deg, c.yaw_deg) > STEP_YAW * 1.5 || l.z != c.z);
        if distinct {
            leaders.push(c);
        }
        if leaders.len() == LEADERS {
            break;
        }
    }
    let riser = (plate_z, plate_z + max_riser);
    let mut refined: Vec<Candidate> = leaders
        .into_iter()
        .map(|c| refine(model, part, &fine, margins, c, riser))
        .collect();
    refined.sort_by(|a, b| b.score.total_cmp(&a.score));
    Ok(refined)
}

fn yaw_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Pattern search around `start`, halving the steps until they are fine.
fn refine(
    model: &Model,
    part: &Part,
    visits: &[usize],
    margins: &Margins,
    start: Candidate,
    riser: (f64, f64),
) -> Candidate {
    let mut best = score(model, part, visits, FINE_BINS, margins, start).unwrap_or(start);
    let (mut dr, mut dyaw, mut dz) = (STEP_R / 2.0, STEP_YAW / 2.0, STEP_Z / 2.0);
    while dr >= 2.0 {
        let mut moved = false;
        for (er, ey, ez) in [
            (1.0, 0.0, 0.0),
            (-1.0, 0.0, 0.0),
            (0.0, 1.0, 0.0),
            (0.0, -1.0, 0.0),
            (0.0, 0.0, 1.0),
            (0.0, 0.0, -1.0),
        ] {
            let z = best.z + ez * dz;
            if ez != 0.0 && (riser.1 <= riser.0 || z < riser.0 || z > riser.1) {
                continue;
            }
            let c = Candidate {
                r: best.r + er * dr,
                yaw_deg: (best.yaw_deg + ey * dyaw).rem_euclid(360.0),
                z,
                ..best
            };
            if let Some(s) = score(model, part, visits, FINE_BINS, margins, c) {
                if s.score > best.score {
                    best = s;
                    moved = true;
                }
            }
        }
        if !moved {
            (dr, dyaw, dz) = (dr / 2.0, dyaw / 2.0, dz / 2.0);
        }
    }
    best
}

/// The candidate's worst visit score over `visits` in its best configuration, or None when the
/// plate would overlap the arm's base.
pub fn score(
    model: &Model,
    part: &Part,
    visits: &[usize],
    bins: usize,
    margins: &Margins,
    c: Candidate,
) -> Option<Candidate> {
    let base = c.base(part.centre);
    if plate_distance_from_axis(part.plate, &base) < model.arm.link_radii.base {
        return None;
    }
    let placed = model.placed(base.isometry());
    let mut worst = [f64::INFINITY; 8];
    let scored = visits.iter().map(|&v| &part.visits[v]).chain(part.lifts);
    for visit in scored {
        for (i, s) in visit_scores(&placed, visit, bins, margins).iter().enumerate() {
            worst[i] = worst[i].min(*s);
        }
    }
    let (i, s) = worst
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, s)| (i, *s))
        .unwrap_or((0, f64::NEG_INFINITY));
    Some(Candidate {
        score: s,
        config: Configuration(i as u8),
        ..c
    })
}

/// Per configuration, a visit's best score over `bins` rotations (unreachable: below
/// [`UNREACHABLE`] by the miss in mm).
fn visit_scores(model: &Model, visit: &Visit, bins: usize, margins: &Margins) -> [f64; 8] {
    let mut best = [f64::NEG_INFINITY; 8];
    let axis = Unit::new_normalize(visit.tool_axis);
    model.rotations(&visit.position, &axis, bins, |_, sol, wrist| {
        let miss = -model
            .opw
            .reach_margins(wrist)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        for (c, slot) in best.iter_mut().enumerate() {
            let s = if sol.is_valid(Configuration(c as u8)) {
                let q = model.limits.best_turns(&sol.joints[c]);
                model.margins(&q, wrist).score(margins)
            } else {
                UNREACHABLE - miss.max(0.0)
            };
            *slot = slot.max(s);
        }
    });
    best
}

/// The visits out of reach at a placement (every configuration misses them), worst first.
pub fn misses(model: &Model, visits: &[Visit]) -> Vec<Miss> {
    let mut out: Vec<Miss> = visits
        .iter()
        .enumerate()
        .filter_map(|(v, visit)| {
            let axis = Unit::new_normalize(visit.tool_axis);
            let flange = model.flange(&tcp_pose(&visit.position, &axis, 0.0));
            let margin = model
                .opw
                .reach_margins(&model.opw.wrist_centre(&flange))
                .into_iter()
                .fold(f64::NEG_INFINITY, f64::max);
            (margin < 0.0).then_some(Miss {
                visit: v as u32,
                by_mm: -margin,
            })
        })
        .collect();
    out.sort_by(|a, b| b.by_mm.total_cmp(&a.by_mm));
    out
}

/// The largest uniform scale (about the plate centre, z from the plate) at which some coarse
/// placement reaches every coarse visit, by bisection; None when even a tenth does not fit.
pub fn fitting_scale(
    model: &Model,
    part: &Part,
    plate_z: f64,
    max_riser: f64,
    margins: &Margins,
) -> Result<Option<f64>> {
    let scale = |s: f64, visits: &[Visit]| -> Vec<Visit> {
        visits
            .iter()
            .map(|v| {
                let mut w = v.clone();
                let p = v.position;
                w.position = Point3::new(
                    part.centre[0] + s * (p.x - part.centre[0]),
                    part.centre[1] + s * (p.y - part.centre[1]),
                    s * p.z,
                );
                w
            })
            .collect()
    };
    let fits = |s: f64| -> Result<bool> {
        let (visits, lifts) = (scale(s, part.visits), scale(s, part.lifts));
        let plate = [
            part.centre[0] + s * (part.plate[0] - part.centre[0]),
            part.centre[1] + s * (part.plate[1] - part.centre[1]),
            part.centre[0] + s * (part.plate[2] - part.centre[0]),
            part.centre[1] + s * (part.plate[3] - part.centre[1]),
        ];
        let scaled = Part {
            visits: &visits,
            lifts: &lifts,
            plate,
            centre: part.centre,
        };
        let best = search(model, &scaled, plate_z, max_riser, margins, &Monitor::none())?;
        Ok(best.first().is_some_and(|c| c.score > UNREACHABLE / 2.0))
    };
    if !fits(0.1)? {
        return Ok(None);
    }
    let (mut lo, mut hi) = (0.1, 1.0);
    for _ in 0..7 {
        let mid = 0.5 * (lo + hi);
        if fits(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(lo))
}

/// Whether a score means every scored visit is reachable.
pub fn reachable(score: f64) -> bool {
    score > UNREACHABLE / 2.0
}

/// Distance of the placed plate rectangle from the A1 axis (mm).
fn plate_distance_from_axis(plate: [f64; 4], base: &BaseFrame) -> f64 {
    let inv = base.isometry().inverse();
    let axis = inv * Point3::origin();
    let dx = (plate[0] - axis.x).max(axis.x - plate[2]).max(0.0);
    let dy = (plate[1] - axis.y).max(axis.y - plate[3]).max(0.0);
    dx.hypot(dy)
}

/// Up to `n` visits that bound the part: per height band and bearing around the centre the
/// farthest out, the highest and the lowest, then evenly spread ones.
fn subset(visits: &[Visit], n: usize) -> Vec<usize> {
    if visits.len() <= n {
        return (0..visits.len()).collect();
    }
    let (zmin, zmax) = visits.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v.position.z), b.max(v.position.z))
    });
    let cx = visits.iter().map(|v| v.position.x).sum::<f64>() / visits.len() as f64;
    let cy = visits.iter().map(|v| v.position.y).sum::<f64>() / visits.len() as f64;
    const BANDS: usize = 4;
    const BEARINGS: usize = 8;
    let mut far = vec![None::<(f64, usize)>; BANDS * BEARINGS];
    for (i, v) in visits.iter().enumerate() {
        let band = (((v.position.z - zmin) / (zmax - zmin).max(1e-9)) * BANDS as f64).min(BANDS as f64 - 1.0) as usize;
        let (dx, dy) = (v.position.x - cx, v.position.y - cy);
        let bearing = (((dy.atan2(dx) / TAU + 1.0) * BEARINGS as f64) as usize) % BEARINGS;
        let d = dx.hypot(dy);
        let slot = &mut far[band * BEARINGS + bearing];
        if slot.is_none_or(|(best, _)| d > best) {
            *slot = Some((d, i));
        }
    }
    let mut out: Vec<usize> = far.iter().flatten().map(|&(_, i)| i).collect();
    let by_z = |f: fn(f64, f64) -> bool| {
        (0..visits.len())
            .reduce(|a, b| {
                if f(visits[b].position.z, visits[a].position.z) {
                    b
                } else {
                    a
                }
            })
            .unwrap_or(0)
    };
    out.push(by_z(|a, b| a > b));
    out.push(by_z(|a, b| a < b));
    let rest = n.saturating_sub(out.len()).max(1);
    let stride = visits.len().div_ceil(rest);
    out.extend((0..visits.len()).step_by(stride.max(1)));
    out.sort_unstable();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plate_distance_and_the_subset_bound_the_part() {
        let base = BaseFrame::placed([0.0, 0.0], Point3::new(500.0, 0.0, 0.0), 0.0);
        assert!((plate_distance_from_axis([-100.0, -50.0, 100.0, 50.0], &base) - 400.0).abs() < 1e-9);
        let turned = BaseFrame::placed([0.0, 0.0], Point3::new(500.0, 0.0, 0.0), 90.0);
        assert!((plate_distance_from_axis([-100.0, -50.0, 100.0, 50.0], &turned) - 450.0).abs() < 1e-9);
        assert!((yaw_gap(350.0, 10.0) - 20.0).abs() < 1e-12);
    }
}
