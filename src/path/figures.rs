//! Fabrication figures (paper Table 1): CT, L_path, Time_unit, N_layer, N_node, mean L_strut, plus
//! struts per type, travel, tilt and the histogram of strut angles.

use super::tool_orientation::tilt_deg;
use super::Path;
use crate::lattice::Lattice;
use crate::lattice::StrutKind;
use crate::slicing::Layers;
use serde::Serialize;
use std::collections::BTreeSet;

/// Width of a bin of the strut-angle histogram (degrees).
pub const ANGLE_BIN_DEG: f64 = 10.0;

/// Struts of each of the four types (Fig. 8).
#[derive(Debug, Clone, Default, Serialize)]
pub struct StrutCounts {
    pub horizontal_zigzag: usize,
    pub horizontal: usize,
    pub vertical_zigzag: usize,
    pub inclined_zigzag: usize,
}

/// Struts whose angle to the horizontal lies in `[from_deg, to_deg)` (the last bin includes 90).
#[derive(Debug, Clone, Serialize)]
pub struct AngleBin {
    pub from_deg: f64,
    pub to_deg: f64,
    pub count: usize,
}

/// The Table 1 row and the extra figures of one lattice and path.
#[derive(Debug, Clone, Serialize)]
pub struct Figures {
    /// Computation time (s): set by the caller that timed the pipeline (0 until then).
    pub ct_s: f64,
    /// Whole tool path: extruded struts plus travels (mm).
    pub l_path_mm: f64,
    pub extruded_mm: f64,
    pub travel_mm: f64,
    /// Travel moves, not counting the approach to the first node.
    pub n_travel: usize,
    /// Moving time at the visits' speeds plus dwells (s).
    pub print_time_s: f64,
    /// Height of the lattice (mm).
    pub height_mm: f64,
    /// Print time per cm of height (s).
    pub time_unit_s: f64,
    /// Printing layers: curves `c_ij` over all branches.
    pub n_layer: usize,
    /// Distinct levels of the field among those curves.
    pub n_level: usize,
    /// Lattice nodes, internal and external.
    pub n_node: usize,
    pub n_strut: usize,
    pub mean_strut_mm: f64,
    pub min_strut_mm: f64,
    pub max_strut_mm: f64,
    pub struts_per_type: StrutCounts,
    pub max_tilt_deg: f64,
    pub max_axis_step_deg: f64,
    pub angle_histogram: Vec<AngleBin>,
    pub n_violations: usize,
}

impl Figures {
    pub fn compute(lattice: &Lattice, path: &Path, layers: &Layers) -> Figures {
        let visits = &path.visits;
        let (mut extruded, mut travel, mut n_travel, mut time) = (0.0, 0.0, 0usize, 0.0);
        for w in visits.windows(2) {
            let d = (w[1].position - w[0].position).norm();
            if w[1].extrude {
                extruded += d;
            } else {
                travel += d;
                n_travel += 1;
            }
            time += d / (w[1].speed * 1000.0) + w[1].dwell;
        }
        let (lo, hi) = lattice
            .nodes
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), n| {
                (lo.min(n.position.z), hi.max(n.position.z))
            });
        let height = if hi >= lo { hi - lo } else { 0.0 };
        let mut counts = StrutCounts::default();
        for s in &lattice.struts {
            match s.kind {
                StrutKind::HorizontalZigzag => counts.horizontal_zigzag += 1,
                StrutKind::Horizontal => counts.horizontal += 1,
                StrutKind::VerticalZigzag => counts.vertical_zigzag += 1,
                StrutKind::InclinedZigzag => counts.inclined_zigzag += 1,
                StrutKind::Travel => {}
            }
        }
        let report = &path.report;
        let n_bins = (90.0 / ANGLE_BIN_DEG).ceil() as usize;
        let mut angle_histogram: Vec<AngleBin> = (0..n_bins)
            .map(|i| AngleBin {
                from_deg: i as f64 * ANGLE_BIN_DEG,
                to_deg: ((i + 1) as f64 * ANGLE_BIN_DEG).min(90.0),
                count: 0,
            })
            .collect();
        for &a in &report.strut_angles_deg {
            let bin = ((a / ANGLE_BIN_DEG) as usize).min(n_bins - 1);
            angle_histogram[bin].count += 1;
        }
        let lengths = &report.strut_lengths_mm;
        let n_strut = lattice.struts.len();
        let levels: BTreeSet<u32> = layers.curves.iter().map(|c| c.level_index).collect();
        Figures {
            ct_s: 0.0,
            l_path_mm: extruded + travel,
            extruded_mm: extruded,
            travel_mm: travel,
            n_travel,
            print_time_s: time,
            height_mm: height,
            time_unit_s: if height > 0.0 { time / (height / 10.0) } else { 0.0 },
            n_layer: layers.curves.len(),
            n_level: levels.len(),
            n_node: lattice.nodes.len(),
            n_strut,
            mean_strut_mm: if n_strut > 0 {
                lengths.iter().sum::<f64>() / n_strut as f64
            } else {
                0.0
            },
            min_strut_mm: lengths.iter().copied().fold(f64::INFINITY, f64::min),
            max_strut_mm: lengths.iter().copied().fold(0.0, f64::max),
            struts_per_type: counts,
            max_tilt_deg: visits.iter().map(|v| tilt_deg(&v.tool_axis)).fold(0.0, f64::max),
            max_axis_step_deg: report.max_axis_step_deg,
            angle_histogram,
            n_violations: report.violations.len(),
        }
    }
}
