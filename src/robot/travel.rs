//! The motions the program makes: each printed strut as a LIN, and each travel (and the start and
//! end) as a lift above everything printed so far, a PTP across at that height and a descent, so
//! a travel never drags the nozzle through the part. These are the approach and retract poses the
//! KRL/RAPID exports should write.

use crate::lattice::Lattice;
use crate::path::Path;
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
    let mut top = f64::NEG_INFINITY;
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
                let s = lattice.struts[i as usize];
                top = top
                    .max(lattice.nodes[s.a as usize].position.z)
                    .max(lattice.nodes[s.b as usize].position.z);
                done = done.max(i + 1);
            }
            continue;
        }
        let here = visit.position.z;
        let before = if v > 0 { visits[v - 1].position.z } else { here };
        let safe = top.max(here).max(before) + clearance;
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
    // The last retract only has to clear the nozzle off the part's last node, which is on top.
    if let (Some(last), Some(pose)) = (visits.last(), poses.last()) {
        let safe = last.position.z + clearance;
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
