//! Printability report (paper 4.1, 4.4): each strut's length against the printable range, its start
//! node already printed or on the build plate, the tool tilt within the clamp, every node reached and
//! no strut printed twice; plus each strut's angle to the horizontal (Fig. 12's colouring).

use super::tool_orientation::tilt_deg;
use super::{PathOptions, Visit};
use crate::lattice::Lattice;
use serde::Serialize;
use std::collections::HashSet;

/// Tolerance on the tilt check: the clamp itself rounds to about 1e-14 deg.
const TILT_TOLERANCE_DEG: f64 = 1e-6;

/// What is wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ViolationKind {
    /// The strut is shorter or longer than the printable range.
    LengthOutOfRange { length_mm: f64, min_mm: f64, max_mm: f64 },
    /// The strut starts at a node neither printed before nor on the build plate.
    UnsupportedStart,
    /// The tool axis at the visit is tilted from gravity beyond the clamp.
    TiltOverClamp { tilt_deg: f64, max_deg: f64 },
    /// The strut was already printed earlier in the path.
    StrutRepeated,
    /// No visit reaches the node.
    NodeNotReached,
}

/// One violation, located by strut, visit and nodes (`nodes[0] == nodes[1]` for a single node).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Violation {
    pub kind: ViolationKind,
    pub strut: Option<u32>,
    pub visit: Option<u32>,
    pub nodes: [u32; 2],
}

/// The findings over one path.
#[derive(Debug, Clone, Serialize, Default)]
pub struct PrintabilityReport {
    pub violations: Vec<Violation>,
    /// Per lattice strut, its length (mm) and angle to the horizontal plane (degrees, 0..90).
    pub strut_lengths_mm: Vec<f64>,
    pub strut_angles_deg: Vec<f64>,
    /// Largest tool tilt from gravity over all visits (degrees).
    pub max_tilt_deg: f64,
    /// Largest change of the tool axis between consecutive extruding visits (degrees).
    pub max_axis_step_deg: f64,
}

impl PrintabilityReport {
    pub fn is_printable(&self) -> bool {
        self.violations.is_empty()
    }

    /// Number of violations of the kind `matches` selects.
    pub fn count(&self, matches: impl Fn(&ViolationKind) -> bool) -> usize {
        self.violations.iter().filter(|v| matches(&v.kind)).count()
    }

    /// Checks `visits` (with `visit_strut`, the strut each visit's move prints) over `lattice`,
    /// whose options give the strut range.
    pub fn check(lattice: &Lattice, visits: &[Visit], visit_strut: &[Option<u32>], options: &PathOptions) -> Self {
        let mut report = PrintabilityReport::default();
        let (strut_min, strut_max) = (lattice.options.strut_min, lattice.options.strut_max);
        for (i, s) in lattice.struts.iter().enumerate() {
            let d = lattice.nodes[s.b as usize].position - lattice.nodes[s.a as usize].position;
            let length = d.norm();
            report.strut_lengths_mm.push(length);
            let angle = if length > 0.0 {
                (d.z.abs() / length).clamp(0.0, 1.0).asin().to_degrees()
            } else {
                0.0
            };
            report.strut_angles_deg.push(angle);
            if !(length >= strut_min && length <= strut_max) {
                report.violations.push(Violation {
                    kind: ViolationKind::LengthOutOfRange {
                        length_mm: length,
                        min_mm: strut_min,
                        max_mm: strut_max,
                    },
                    strut: Some(i as u32),
                    visit: None,
                    nodes: [s.a, s.b],
                });
            }
        }
        let mut printed = vec![false; lattice.nodes.len()];
        let mut done: HashSet<(u32, u32)> = HashSet::with_capacity(lattice.struts.len());
        for (v, visit) in visits.iter().enumerate() {
            let tilt = tilt_deg(&visit.tool_axis);
            report.max_tilt_deg = report.max_tilt_deg.max(tilt);
            let strut = visit_strut.get(v).copied().flatten();
            if tilt > options.max_tilt_deg + TILT_TOLERANCE_DEG {
                report.violations.push(Violation {
                    kind: ViolationKind::TiltOverClamp {
                        tilt_deg: tilt,
                        max_deg: options.max_tilt_deg,
                    },
                    strut,
                    visit: Some(v as u32),
                    nodes: [visit.node, visit.node],
                });
            }
            let Some(prev) = v.checked_sub(1).and_then(|p| visits.get(p)) else {
                continue;
            };
            if !visit.extrude {
                continue;
            }
            let step = prev.tool_axis.angle(&visit.tool_axis).to_degrees();
            report.max_axis_step_deg = report.max_axis_step_deg.max(step);
            let (a, b) = (prev.node, visit.node);
            if !printed[a as usize] && !lattice.on_plate(a) {
                report.violations.push(Violation {
                    kind: ViolationKind::UnsupportedStart,
                    strut,
                    visit: Some(v as u32),
                    nodes: [a, b],
                });
            }
            if !done.insert((a.min(b), a.max(b))) {
                report.violations.push(Violation {
                    kind: ViolationKind::StrutRepeated,
                    strut,
                    visit: Some(v as u32),
                    nodes: [a, b],
                });
            }
            printed[a as usize] = true;
            printed[b as usize] = true;
        }
        for (n, _) in printed.iter().enumerate().filter(|(_, &p)| !p) {
            report.violations.push(Violation {
                kind: ViolationKind::NodeNotReached,
                strut: None,
                visit: None,
                nodes: [n as u32, n as u32],
            });
        }
        report
    }
}
