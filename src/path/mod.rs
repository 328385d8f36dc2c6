//! Path: the lattice as one printable sequence of node visits (paper 3.5, 4.1-4.4).
//!
//! Contract shared with the exports: fields may be added, none renamed.

pub mod figures;
pub mod printability;
pub mod sequence;
pub mod tool_orientation;

pub use figures::{AngleBin, Figures, StrutCounts};
pub use printability::{PrintabilityReport, Violation, ViolationKind};

use crate::error::{invalid_arg, require_positive, Result};
use crate::graph_gen::CurveGraph;
use crate::lattice::{Lattice, LatticeOptions, StrutKind};
use crate::monitor::Monitor;
use crate::slicing::Layers;
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// One node visit of the printing path: the move from the previous visit ends here.
#[derive(Debug, Clone, Serialize)]
pub struct Visit {
    /// Lattice node index.
    pub node: u32,
    /// Nozzle tip position (mm).
    pub position: Point3<f64>,
    /// Unit vector the nozzle points along (tool Z): straight down is (0, 0, -1).
    pub tool_axis: Vector3<f64>,
    /// What the move into this visit lays down (`Travel` for the first visit).
    pub kind: StrutKind,
    /// Whether the extruder is on during the move into this visit.
    pub extrude: bool,
    /// Tool speed during the move into this visit (m/s).
    pub speed: f64,
    /// Dwell at the node after arriving (s).
    pub dwell: f64,
}

/// Options of the printing path and its printability check (in JSON, fields missing take their
/// defaults). The strut range is not one of them: the report checks the lattice's own
/// ([`LatticeOptions::strut_min`]), the range the lattice was built for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathOptions {
    /// Tool speed while extruding (m/s); the paper prints at 0.03.
    pub speed: f64,
    /// Tool speed of travels (m/s); `None`: the printing speed, as the paper gives one speed.
    pub travel_speed: Option<f64>,
    /// Largest angle between the nozzle axis and gravity (degrees); the paper's empirical 30.
    pub max_tilt_deg: f64,
    /// Dwell at each node after an extruded strut (s), to let the node set.
    pub dwell: f64,
}

impl Default for PathOptions {
    fn default() -> Self {
        PathOptions {
            speed: 0.03,
            travel_speed: None,
            max_tilt_deg: 30.0,
            dwell: 0.0,
        }
    }
}

impl PathOptions {
    /// Refuses values no path could use, naming the field.
    pub fn validate(&self) -> Result<()> {
        require_positive("speed", self.speed)?;
        if let Some(t) = self.travel_speed {
            require_positive("travel_speed", t)?;
        }
        if !(self.max_tilt_deg > 0.0 && self.max_tilt_deg <= 90.0) {
            return invalid_arg!("max_tilt_deg must be in (0, 90] degrees, got {}", self.max_tilt_deg);
        }
        if !(self.dwell.is_finite() && self.dwell >= 0.0) {
            return invalid_arg!("dwell must be a finite number >= 0 s, got {}", self.dwell);
        }
        Ok(())
    }

    /// The speed of travels (m/s).
    pub fn travel_speed(&self) -> f64 {
        self.travel_speed.unwrap_or(self.speed)
    }
}

/// The printing path: every lattice strut once, in DFS branch order, with travels at jumps.
#[derive(Debug, Clone, Serialize)]
pub struct Path {
    pub visits: Vec<Visit>,
    /// For each visit, the lattice strut its move prints (`None` for travels).
    pub visit_strut: Vec<Option<u32>>,
    /// Clamped tool axis of each curve, the target of its layer's blend.
    pub curve_axes: Vec<Vector3<f64>>,
    pub report: PrintabilityReport,
    pub options: PathOptions,
    /// The options of the lattice this path prints: its strut range (what the report checked) and
    /// strut diameter (what the exports extrude).
    pub lattice_options: LatticeOptions,
}

impl Path {
    pub fn build(lattice: &Lattice, graph: &CurveGraph, layers: &Layers, options: &PathOptions) -> Result<Path> {
        Self::build_monitored(lattice, graph, layers, options, &Monitor::none())
    }

    /// [`Path::build`] reporting to and cancelled through `monitor` between its steps.
    pub fn build_monitored(
        lattice: &Lattice,
        graph: &CurveGraph,
        layers: &Layers,
        options: &PathOptions,
        monitor: &Monitor,
    ) -> Result<Path> {
        options.validate()?;
        let n = layers.curves.len();
        if lattice.rings.len() != n || graph.n_curves != n {
            return invalid_arg!(
                "lattice ({} curves), graph ({}) and layers ({n}) do not belong together",
                lattice.rings.len(),
                graph.n_curves
            );
        }
        let curve_axes = tool_orientation::curve_axes(graph, layers, options.max_tilt_deg);
        monitor.checkpoint(1, 3)?;
        let (visits, visit_strut) = sequence::sequence(lattice, &curve_axes, options);
        monitor.checkpoint(2, 3)?;
        let report = PrintabilityReport::check(lattice, &visits, &visit_strut, options);
        Ok(Path {
            visits,
            visit_strut,
            curve_axes,
            report,
            options: options.clone(),
            lattice_options: lattice.options.clone(),
        })
    }

    /// Visit positions as `x, y, z` triples.
    pub fn visit_xyz(&self) -> Vec<f64> {
        self.visits
            .iter()
            .flat_map(|v| [v.position.x, v.position.y, v.position.z])
            .collect()
    }

    /// Visit tool axes as `x, y, z` triples.
    pub fn visit_axes(&self) -> Vec<f64> {
        self.visits
            .iter()
            .flat_map(|v| [v.tool_axis.x, v.tool_axis.y, v.tool_axis.z])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::tool_orientation::tilt_deg;
    use super::*;
    use crate::error::Error;
    use crate::lattice::{synthetic, LatticeOptions};

    fn build_y() -> (Layers, CurveGraph, crate::dfs::Order, Lattice, Path) {
        let (layers, graph, order) = synthetic::y_tree(6, 5, 30.0, 20.0);
        let lattice = Lattice::build(
            &layers,
            &graph,
            &order,
            &LatticeOptions {
                node_interval: 12.0,
                ..Default::default()
            },
        )
        .unwrap();
        let path = Path::build(&lattice, &graph, &layers, &PathOptions::default()).unwrap();
        (layers, graph, order, lattice, path)
    }

    #[test]
    fn y_path_prints_every_strut_once_and_travels_only_at_the_jump() {
        let (layers, _, order, lattice, path) = build_y();
        assert!(
            path.report.is_printable(),
            "{:?}",
            &path.report.violations[..path.report.violations.len().min(5)]
        );
        let printed: Vec<u32> = path.visit_strut.iter().flatten().copied().collect();
        assert_eq!(printed, (0..lattice.struts.len() as u32).collect::<Vec<_>>());
        let travels = path.visits.iter().skip(1).filter(|v| !v.extrude).count();
        assert_eq!(travels, order.jumps.len());
        assert_eq!(path.visits[0].kind, StrutKind::Travel);
        for w in path.visits.windows(2).filter(|w| w[1].extrude) {
            assert!(
                w[0].tool_axis.angle(&w[1].tool_axis).to_degrees() < 3.0,
                "smooth tool axis"
            );
        }
        assert!(path.visits.iter().all(|v| tilt_deg(&v.tool_axis) <= 30.0 + 1e-9));
        let f = Figures::compute(&lattice, &path, &layers);
        assert_eq!(f.n_node, lattice.nodes.len());
        assert_eq!(f.n_travel, 1);
        assert!((f.print_time_s - f.l_path_mm / 30.0).abs() < 1e-6 * f.print_time_s);
        assert!((f.time_unit_s - f.print_time_s / (f.height_mm / 10.0)).abs() < 1e-9);
        assert_eq!(f.height_mm, 200.0);
        assert_eq!(f.angle_histogram.iter().map(|b| b.count).sum::<usize>(), f.n_strut);
        let c = &f.struts_per_type;
        assert!(c.horizontal_zigzag > 0 && c.horizontal > 0 && c.vertical_zigzag > 0 && c.inclined_zigzag > 0);
    }

    #[test]
    fn the_report_finds_long_struts_floating_starts_repeats_and_tilts() {
        let (_, _, _, lattice, path) = build_y();
        // Strut range too tight: every strut longer than 15 mm is reported with its nodes.
        let mut tight = lattice.clone();
        tight.options.strut_min = 1.0;
        tight.options.strut_max = 15.0;
        let report = PrintabilityReport::check(&tight, &path.visits, &path.visit_strut, &PathOptions::default());
        let long = report.strut_lengths_mm.iter().filter(|&&l| l > 15.0).count();
        assert!(long > 0);
        assert_eq!(
            report.count(|k| matches!(k, ViolationKind::LengthOutOfRange { .. })),
            long
        );
        // A path that starts in mid-air, repeats a strut and tilts the nozzle flat.
        let mut visits = path.visits[..40].to_vec();
        let mut strut_of = path.visit_strut[..40].to_vec();
        let upper = lattice.rings[3].int[0];
        visits[0].node = upper;
        visits.push(visits[38].clone());
        visits.push(visits[39].clone());
        strut_of.extend([Some(37), Some(38)]);
        visits[5].tool_axis = Vector3::new(1.0, 0.0, 0.0);
        let report = PrintabilityReport::check(&lattice, &visits, &strut_of, &PathOptions::default());
        let unsupported: Vec<_> = report
            .violations
            .iter()
            .filter(|v| v.kind == ViolationKind::UnsupportedStart)
            .collect();
        assert_eq!(unsupported.len(), 1);
        assert_eq!(unsupported[0].nodes[0], upper);
        assert!(report.count(|k| *k == ViolationKind::StrutRepeated) >= 1);
        assert_eq!(report.count(|k| matches!(k, ViolationKind::TiltOverClamp { .. })), 1);
        assert!(report.count(|k| *k == ViolationKind::NodeNotReached) > 0);
    }

    #[test]
    fn bad_path_options_are_rejected() {
        let (layers, graph, _, lattice, _) = build_y();
        let bad = [
            PathOptions {
                speed: 0.0,
                ..Default::default()
            },
            PathOptions {
                speed: f64::NAN,
                ..Default::default()
            },
            PathOptions {
                max_tilt_deg: 95.0,
                ..Default::default()
            },
            PathOptions {
                dwell: -1.0,
                ..Default::default()
            },
            PathOptions {
                travel_speed: Some(0.0),
                ..Default::default()
            },
        ];
        for o in bad {
            assert!(
                matches!(
                    Path::build(&lattice, &graph, &layers, &o),
                    Err(Error::InvalidArgument(_))
                ),
                "{o:?}"
            );
        }
        let tube = synthetic::tube(3, 50.0, 20.0, 32);
        assert!(matches!(
            Path::build(&lattice, &tube.1, &tube.0, &Default::default()),
            Err(Error::InvalidArgument(_))
        ));
    }
}
