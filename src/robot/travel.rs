//! The motions the program makes: each printed strut as a LIN, and each travel (and the start and
//! end) as a lift above everything printed so far, a PTP across at that height and a descent, so
//! a travel never drags the nozzle through the part. These are the approach and retract poses the
//! KRL/RAPID exports should write.

use crate::lattice::Lattice;
use crate::path::{Path, Visit};
use nalgebra::{Isometry3, Translation3};
use serde::Serialize;

/// How a motion moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// LIN along a strut, extruding.
    Print,
    /// LIN straight up from the node a run ended at.
    Lift,
    /// PTP at the safe height to above the next run's first node (joint-interpolated).
    Transfer,
    /// LIN straight down onto the first node of a run.
    Descend,
}

/// No node: a motion that touches none.
pub const NO_NODE: u32 = u32::MAX;

/// One motion of the program, between two nozzle poses in part coordinates.
#[derive(Debug, Clone, Serialize)]
pub struct Motion {
    pub kind: MotionKind,
    /// The visit the motion serves: the one it reaches (the final lift: the last visit).
    pub visit: u32,
    pub from: Isometry3<f64>,
    pub to: Isometry3<f64>,
    /// Tool speed (mm/s).
    pub speed: f64,
    /// Struts complete during the motion (printing indices below this).
    pub done: u32,
    /// The strut being laid (printing motions).
    pub laying: Option<u32>,
    /// Nodes the nozzle leaves and reaches: their struts are checked above the free tip only.
    pub nodes: [u32; 2],
}

/// The motions of the whole path, given every visit's nozzle pose (part coordinates); travels
/// rise to `clearance` mm above the highest strut printed so far (and above both ends).
pub fn plan(lattice: &Lattice, path: &Path, poses: &[Isometry3<f64>], clearance: f64) -> Vec<Motion> {
    let visits = &path.visits;
    let mut motions = Vec::with_capacity(visits.len() + 8);
    let heights = travel_heights(lattice, path, clearance);
    let mut done = 0u32;
    let lifted = |pose: &Isometry3<f64>, z: f64| {
        let mut p = *pose;
        p.translation = Translation3::new(p.translation.x, p.translation.y, z);
        p
    };
    for (v, visit) in visits.iter().enumerate() {
        let speed = visit.speed * 1000.0;
        if v > 0 && visit.extrude {
            let strut = path.visit_strut[v];
            motions.push(Motion {
                kind: MotionKind::Print,
                visit: v as u32,
                from: poses[v - 1],
                to: poses[v],
                speed,
                done,
                laying: strut,
                nodes: [visits[v - 1].node, visit.node],
            });
            if let Some(i) = strut {
                done = done.max(i + 1);
            }
            continue;
        }
        let safe = heights[v].unwrap_or(visit.position.z + clearance);
        let above = lifted(&poses[v], safe);
        if v > 0 {
            let up = lifted(&poses[v - 1], safe);
            motions.push(Motion {
                kind: MotionKind::Lift,
                visit: v as u32,
                from: poses[v - 1],
                to: up,
                speed,
                done,
                laying: None,
                nodes: [visits[v - 1].node, NO_NODE],
            });
            motions.push(Motion {
                kind: MotionKind::Transfer,
                visit: v as u32,
                from: up,
                to: above,
                speed,
                done,
                laying: None,
                nodes: [NO_NODE, NO_NODE],
            });
        }
        motions.push(Motion {
            kind: MotionKind::Descend,
            visit: v as u32,
            from: above,
            to: poses[v],
            speed,
            done,
            laying: None,
            nodes: [NO_NODE, visit.node],
        });
    }
    if let (Some(last), Some(pose)) = (visits.last(), poses.last()) {
        let safe = retract_height(path, clearance);
        motions.push(Motion {
            kind: MotionKind::Lift,
            visit: (visits.len() - 1) as u32,
            from: *pose,
            to: lifted(pose, safe),
            speed: last.speed * 1000.0,
            done,
            laying: None,
            nodes: [last.node, NO_NODE],
        });
    }
    motions
}

/// Per visit, the height a travel into it rises to (None for printed moves): `clearance` above
/// the highest strut printed before it and above both its ends.
fn travel_heights(lattice: &Lattice, path: &Path, clearance: f64) -> Vec<Option<f64>> {
    let visits = &path.visits;
    let mut top = f64::NEG_INFINITY;
    let mut out = vec![None; visits.len()];
    for (v, visit) in visits.iter().enumerate() {
        if v > 0 && visit.extrude {
            if let Some(i) = path.visit_strut[v] {
                let s = lattice.struts[i as usize];
                top = top
                    .max(lattice.nodes[s.a as usize].position.z)
                    .max(lattice.nodes[s.b as usize].position.z);
            }
            continue;
        }
        let before = if v > 0 {
            visits[v - 1].position.z
        } else {
            visit.position.z
        };
        out[v] = Some(top.max(visit.position.z).max(before) + clearance);
    }
    out
}

/// The last retract only has to clear the nozzle off the part's last node, which is on top.
fn retract_height(path: &Path, clearance: f64) -> f64 {
    path.visits.last().map_or(0.0, |v| v.position.z) + clearance
}

/// The visits as the lifts reach them: above the first node, at each travel's two ends and
/// after the last, each with its visit's nozzle axis. The program passes through these poses
/// too, so a placement must reach them as it reaches the visits.
pub fn lift_poses(lattice: &Lattice, path: &Path, clearance: f64) -> Vec<Visit> {
    let visits = &path.visits;
    let at = |v: usize, z: f64| {
        let mut lifted = visits[v].clone();
        lifted.position.z = z;
        lifted
    };
    let mut out = Vec::new();
    for (v, z) in travel_heights(lattice, path, clearance).into_iter().enumerate() {
        if let Some(z) = z {
            if v > 0 {
                out.push(at(v - 1, z));
            }
            out.push(at(v, z));
        }
    }
    if !visits.is_empty() {
        out.push(at(visits.len() - 1, retract_height(path, clearance)));
    }
    out
}
