//! The structure report: per layer the largest deflection against the tolerance, the worst states
//! with their nodes, and whether the print passes.

use super::material::StructureOptions;
use super::solve::SolveStats;
use super::states::{Analysis, Peak, State, Verdict};
use crate::error::Result;
use crate::lattice::Lattice;
use crate::monitor::Monitor;
use serde::Serialize;
use std::time::Instant;

/// How many of the largest-deflection states the report lists.
pub const WORST_STATES: usize = 5;

/// One layer step of the print.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerReport {
    /// Position in the printing order.
    pub layer: usize,
    pub curve: u32,
    /// The curve's `{branch; layer}` path.
    pub path: [u32; 2],
    /// The largest translation over the layer's states (mm) and its node.
    pub max_displacement: Option<Peak>,
    /// Every state of the layer supported, solved and within the tolerance.
    pub pass: bool,
}

/// The structural check of every partially printed state.
#[derive(Debug, Clone, Serialize)]
pub struct StructureReport {
    /// The pass criterion (mm), from the options.
    pub tolerance: f64,
    /// Every state in printing order.
    pub states: Vec<State>,
    pub layers: Vec<LayerReport>,
    /// Indices into `states` of the largest deflections, worst first.
    pub worst: Vec<usize>,
    /// Indices into `states` of states with a piece without support or a singular stiffness.
    pub unstable: Vec<usize>,
    /// Every state supported, solved and within the tolerance.
    pub pass: bool,
    pub stats: SolveStats,
    /// Wall time of the whole check (s).
    pub seconds: f64,
}

impl StructureReport {
    /// Analyses every state of `lattice`, checkpointing `monitor` after each state.
    pub fn analyse(lattice: &Lattice, options: &StructureOptions, monitor: &Monitor) -> Result<StructureReport> {
        let start = Instant::now();
        let analysis = Analysis::new(lattice, options)?;
        let (states, stats) = analysis.states(monitor)?;
        Ok(Self::from_states(
            lattice,
            options.tolerance,
            states,
            stats,
            start.elapsed().as_secs_f64(),
        ))
    }

    fn from_states(lattice: &Lattice, tolerance: f64, states: Vec<State>, stats: SolveStats, seconds: f64) -> Self {
        let passes =
            |s: &State| s.verdict == Verdict::Stable && s.max_displacement.is_none_or(|p| p.value <= tolerance);
        let mut layers: Vec<LayerReport> = Vec::new();
        for s in &states {
            if layers.last().is_none_or(|l| l.layer != s.layer) {
                layers.push(LayerReport {
                    layer: s.layer,
                    curve: s.curve,
                    path: curve_path(lattice, s.curve),
                    max_displacement: None,
                    pass: true,
                });
            }
            let Some(layer) = layers.last_mut() else {
                unreachable!("pushed above")
            };
            layer.max_displacement = larger(layer.max_displacement, s.max_displacement);
            layer.pass &= passes(s);
        }
        let mut worst: Vec<usize> = (0..states.len())
            .filter(|&i| states[i].max_displacement.is_some())
            .collect();
        worst.sort_by(|&a, &b| {
            let value = |i: usize| states[i].max_displacement.map_or(0.0, |p| p.value);
            value(b).total_cmp(&value(a)).then(a.cmp(&b))
        });
        worst.truncate(WORST_STATES);
        let unstable = (0..states.len())
            .filter(|&i| states[i].verdict != Verdict::Stable)
            .collect();
        let pass = states.iter().all(passes);
        StructureReport {
            tolerance,
            states,
            layers,
            worst,
            unstable,
            pass,
            stats,
            seconds,
        }
    }

    /// The largest deflection of the whole print and its state; `None` when nothing moved.
    pub fn worst_state(&self) -> Option<&State> {
        self.worst.first().map(|&i| &self.states[i])
    }

    /// The largest deflection (mm), infinite when a state has a piece without support or a
    /// singular stiffness: the figure orders are compared by.
    pub fn worst_deflection(&self) -> f64 {
        if self.unstable.is_empty() {
            self.worst_state()
                .and_then(|s| s.max_displacement)
                .map_or(0.0, |p| p.value)
        } else {
            f64::INFINITY
        }
    }
}

fn larger(a: Option<Peak>, b: Option<Peak>) -> Option<Peak> {
    match (a, b) {
        (Some(x), Some(y)) => Some(if y.value > x.value { y } else { x }),
        (x, y) => x.or(y),
    }
}

/// `{branch; layer}` of a curve, read from its first node.
fn curve_path(lattice: &Lattice, curve: u32) -> [u32; 2] {
    lattice
        .rings
        .get(curve as usize)
        .and_then(|r| r.int.first())
        .map_or([0, 0], |&n| {
            let p = lattice.nodes[n as usize].path;
            [p[0], p[1]]
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, LatticeOptions};

    fn y_lattice() -> Lattice {
        let (layers, graph, order) = synthetic::y_tree(4, 5, 40.0, 20.0);
        let options = LatticeOptions {
            node_interval: 12.0,
            ..Default::default()
        };
        Lattice::build(&layers, &graph, &order, &options).unwrap()
    }

    #[test]
    fn layers_worst_states_and_pass_follow_the_tolerance() {
        let l = y_lattice();
        let report = StructureReport::analyse(&l, &StructureOptions::default(), &Monitor::none()).unwrap();
        assert_eq!(report.layers.len(), l.rings.len());
        assert_eq!(report.states.len(), l.rings.len());
        assert!(report.unstable.is_empty());
        // The layer table carries each state's peak and path; the worst list is sorted.
        for (layer, s) in report.layers.iter().zip(&report.states) {
            assert_eq!(
                (layer.layer, layer.curve, layer.max_displacement),
                (s.layer, s.curve, s.max_displacement)
            );
        }
        let values: Vec<f64> = report
            .worst
            .iter()
            .map(|&i| report.states[i].max_displacement.unwrap().value)
            .collect();
        assert_eq!(values.len(), WORST_STATES);
        assert!(values.windows(2).all(|w| w[0] >= w[1]));
        let all_max = report
            .states
            .iter()
            .filter_map(|s| s.max_displacement)
            .map(|p| p.value)
            .fold(0.0, f64::max);
        assert_eq!(report.worst_deflection(), all_max);
        assert!(report.pass, "a 40 mm PLA tube stands: {all_max} mm");
        // A tolerance just below the worst deflection fails the worst layer and any layer above it.
        let tolerance = all_max * 0.999;
        let strict = StructureOptions {
            tolerance,
            ..Default::default()
        };
        let failed = StructureReport::analyse(&l, &strict, &Monitor::none()).unwrap();
        assert!(!failed.pass);
        let failing: Vec<usize> = failed.layers.iter().filter(|l| !l.pass).map(|l| l.layer).collect();
        let above: Vec<usize> = report
            .layers
            .iter()
            .filter(|l| l.max_displacement.is_some_and(|p| p.value > tolerance))
            .map(|l| l.layer)
            .collect();
        assert_eq!(failing, above);
        assert!(failing.contains(&report.worst_state().unwrap().layer));
        let json = serde_json::to_value(&failed).unwrap();
        assert_eq!(json["layers"][0]["path"], serde_json::json!([0, 0]));
        assert_eq!(json["pass"], false);
    }
}
