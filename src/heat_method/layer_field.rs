//! The layer fields the slicer cuts (paper 3.1: source and sink boundaries fix the field's values).
//!
//! **Geodesic**: the distance `d0` from the source. Constant layer spacing everywhere, so longer
//! branches get more layers; the sink loops are isolines only when they are geodesic circles.
//!
//! **Equalised**: every sink loop is an isoline, each sink sits a whole number of layers from the
//! source, and the spacing is even along each branch. Construction, from `d0` and the distance
//! `d_i` from each sink `i`:
//! 1. `tau_i = d0 / (d0 + d_i)` runs from 0 on the source to exactly 1 on sink `i`, linearly in arc
//!    length along every source-to-sink geodesic (there `d0 + d_i` is that geodesic's length), so
//!    its isolines are evenly spaced and end on the sink loop even when the sink is cut obliquely
//!    (compas_slicer's `(1 - t) d_low - t d_high = 0` interpolation, solved for `t`).
//! 2. Sink `i` gets the value `V_i = round(L_i / interval) * interval` (at least one layer), `L_i`
//!    the mean geodesic distance of its vertices from the source: `V_i tau_i` reaches it in a whole
//!    number of layers, each within half a layer per branch of the nominal interval.
//! 3. Branches are told apart by the excess `e_i = d0 + d_i - min(d0 + d_i)`: 0 on the shortest
//!    paths to sink `i` (the trunk and branch `i`), about twice the distance past the junction
//!    inside another branch. The field is `F = sum_i w_i V_i tau_i` with weights
//!    `w_i ~ phi((e_i - min_j e_j) / sigma)`, `phi(s) = (1 - s^2)^2` on `[0, 1)`, normalised:
//!    equal in the shared trunk (where every `tau_i ~ d0 / L_i`, so the trunk is evenly spaced at
//!    the mean stretch), exactly 1 for branch `i` from `sigma / 2` past its junction on, blending
//!    smoothly in between. `sigma` is a tube diameter (at least four layers), capped at half the
//!    smallest excess gap seen on a sink so that every sink keeps weight exactly 1 (hence its
//!    value `V_i` exactly).

use super::HeatSolver;
use crate::error::{require_positive, Error, Result};
use crate::mesh::SourceSinks;
use crate::monitor::Monitor;
use crate::options::Vocabulary;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The blend width is at least this many layer intervals: the stretch difference between branches
/// (at most one layer) is then spread over several layers.
const MIN_BLEND_LAYERS: f64 = 4.0;

/// Which field to slice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    /// Distance from the source: constant spacing, more layers on longer branches.
    Geodesic,
    /// Every sink loop an isoline a whole number of layers up, even spacing per branch.
    #[default]
    Equalised,
}

impl Vocabulary for FieldKind {
    const ALL: &'static [Self] = &[FieldKind::Geodesic, FieldKind::Equalised];
    const WHAT: &'static str = "field kind";
}

/// How far apart the printing layers are: one value, which the layer field resolves into the one
/// interval that it rounds the sinks to and that the slicer cuts at ([`LayerField::layer_interval`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LayerSpacing {
    /// This distance between layers along the field (mm).
    Interval(f64),
    /// This many levels from the source (level 0) to the farthest sink, or to the field's maximum
    /// for the geodesic field; at least 2.
    Count(u32),
}

impl Default for LayerSpacing {
    /// 20 mm: 36 levels on the 700 mm two-branch prototype (the paper's experiment, `appg demo`,
    /// runs 22 mm: `LatticeOptions::PAPER_LAYER_INTERVAL`).
    fn default() -> Self {
        LayerSpacing::Interval(20.0)
    }
}

/// Options of [`HeatSolver::layer_field`] (in JSON, fields missing take their defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct FieldOptions {
    pub kind: FieldKind,
    pub spacing: LayerSpacing,
}

impl FieldOptions {
    /// The equalised field with layers every `interval` mm.
    pub fn equalised(interval: f64) -> Self {
        FieldOptions {
            kind: FieldKind::Equalised,
            spacing: LayerSpacing::Interval(interval),
        }
    }

    /// Refuses a spacing no field could be sliced at, naming it.
    pub fn validate(&self) -> Result<()> {
        match self.spacing {
            LayerSpacing::Interval(i) => require_positive("spacing.interval", i),
            LayerSpacing::Count(n) if n < 2 => Err(Error::InvalidArgument(format!(
                "spacing.count must be at least 2 (the source and the farthest sink), got {n}"
            ))),
            LayerSpacing::Count(_) => Ok(()),
        }
    }
}

/// A scalar field per vertex (mm, 0 on the source) with its gradient per triangle.
#[derive(Debug, Clone, Serialize)]
pub struct LayerField {
    pub values: Vec<f64>,
    /// Gradient of `values` on every triangle (points away from the source; kept for orienting curves).
    pub face_gradients: Vec<Vector3<f64>>,
    pub kind: FieldKind,
    /// Field value on each sink: exact isoline value for `Equalised`, the mean over the sink's
    /// vertices for `Geodesic`.
    pub sink_values: Vec<f64>,
    /// Layers from the source to each sink: `sink_values / layer_interval`, rounded.
    pub sink_layers: Vec<u32>,
    /// Mean geodesic distance of each sink's vertices from the source (mm).
    pub sink_distances: Vec<f64>,
    /// The geodesic distance from the source (equal to `values` for `Geodesic`).
    pub source_distance: Vec<f64>,
    /// The distance between layers the spacing resolved to: the field's sinks sit on multiples of
    /// it, and the slicer cuts at its multiples.
    pub layer_interval: f64,
    /// Findings a user should see (a branch too short to blend, interior extrema, ...).
    pub warnings: Vec<String>,
}

impl HeatSolver {
    /// The layer field of `options.kind` from `ends.source` towards `ends.sinks`, its spacing
    /// resolved into [`LayerField::layer_interval`].
    pub fn layer_field(&self, ends: &SourceSinks, options: &FieldOptions) -> Result<LayerField> {
        self.layer_field_monitored(ends, options, &Monitor::none())
    }

    /// [`HeatSolver::layer_field`] reporting to and cancelled through `monitor` (polled before
    /// each distance solve).
    pub fn layer_field_monitored(
        &self,
        ends: &SourceSinks,
        options: &FieldOptions,
        monitor: &Monitor,
    ) -> Result<LayerField> {
        options.validate()?;
        let kind = options.kind;
        if ends.sinks.is_empty() {
            return Err(Error::Topology("no sink to print towards".into()));
        }
        for (i, sink) in ends.sinks.iter().enumerate() {
            if sink.is_empty() {
                return Err(Error::InvalidArgument(format!("sink {i} has no vertex")));
            }
            if let Some(v) = sink.iter().find(|&&v| v as usize >= self.n_vertices()) {
                return Err(Error::InvalidArgument(format!(
                    "sink {i} vertex {v} does not exist: the mesh has {} vertices",
                    self.n_vertices()
                )));
            }
        }
        let mut sets: Vec<&[u32]> = vec![&ends.source];
        if kind == FieldKind::Equalised {
            sets.extend(ends.sinks.iter().map(|s| s.as_slice()));
        }
        let mut solved = self.distances_cancellable(&sets, monitor.cancel_token())?.into_iter();
        monitor.checkpoint(1, 2)?;
        let d0 = solved
            .next()
            .ok_or_else(|| Error::SolverFailed("no source distance".into()))?;
        let sink_distances: Vec<f64> = ends.sinks.iter().map(|s| mean_over(&d0, s)).collect();
        if let Some(i) = sink_distances.iter().position(|&d| d.is_nan() || d <= 0.0) {
            return Err(Error::Topology(format!("sink {i} is at distance 0 from the source")));
        }
        let layer_interval = resolve_spacing(options, &d0, &sink_distances)?;
        let mut warnings = Vec::new();
        let (values, sink_values) = match kind {
            FieldKind::Geodesic => (d0.clone(), sink_distances.clone()),
            FieldKind::Equalised => {
                let sink_fields: Vec<Vec<f64>> = solved.collect();
                let targets: Vec<f64> = sink_distances
                    .iter()
                    .map(|&l| (l / layer_interval).round().max(1.0) * layer_interval)
                    .collect();
                let values = self.equalised(ends, &d0, &sink_fields, &targets, layer_interval, &mut warnings);
                (values, targets)
            }
        };
        let extrema = self.interior_extrema(&values);
        if let Some(&v) = extrema.first() {
            warnings.push(format!(
                "the {kind:?} field has {} interior local extrema (first at vertex {v}); slicing will show extra loops there",
                extrema.len()
            ));
        }
        let sink_layers = sink_values
            .iter()
            .map(|v| (v / layer_interval).round().clamp(0.0, u32::MAX as f64) as u32)
            .collect();
        Ok(LayerField {
            face_gradients: self.frames().gradients(&values),
            values,
            kind,
            sink_values,
            sink_layers,
            sink_distances,
            source_distance: d0,
            layer_interval,
            warnings,
        })
    }

    /// Steps 1-3 of the module documentation.
    fn equalised(
        &self,
        ends: &SourceSinks,
        d0: &[f64],
        sink_fields: &[Vec<f64>],
        targets: &[f64],
        layer_interval: f64,
        warnings: &mut Vec<String>,
    ) -> Vec<f64> {
        let n = d0.len();
        let k = sink_fields.len();
        let shortest: Vec<f64> = sink_fields
            .iter()
            .map(|di| {
                d0.iter()
                    .zip(di)
                    .map(|(a, b)| a + b)
                    .filter(|s| *s > 0.0)
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        let excess = |i: usize, v: usize| d0[v] + sink_fields[i][v] - shortest[i];
        // Smallest excess gap between a sink's own branch and any other, over all sink vertices.
        let mut gap = f64::INFINITY;
        for (i, sink) in ends.sinks.iter().enumerate() {
            for &v in sink {
                for j in (0..k).filter(|&j| j != i) {
                    gap = gap.min(excess(j, v as usize) - excess(i, v as usize));
                }
            }
        }
        let preferred = (MIN_BLEND_LAYERS * layer_interval).max(2.0 * self.mean_radius(&ends.sinks));
        let sigma = if k > 1 { preferred.min(0.5 * gap) } else { preferred };
        if k > 1 && (sigma.is_nan() || sigma < 2.0 * layer_interval) {
            warnings.push(format!(
                "a branch is too short past its junction to blend the layer spacing smoothly (blend width {sigma:.3} mm < two layers)"
            ));
        }
        let sigma = sigma.max(f64::MIN_POSITIVE);
        let mut values = vec![0.0; n];
        let mut weights = vec![0.0; k];
        for (v, value) in values.iter_mut().enumerate() {
            if d0[v] == 0.0 {
                continue;
            }
            let e: Vec<f64> = (0..k).map(|i| excess(i, v)).collect();
            let e_min = e.iter().copied().fold(f64::INFINITY, f64::min);
            for (w, ei) in weights.iter_mut().zip(&e) {
                let s = (ei - e_min) / sigma;
                *w = if s < 1.0 { (1.0 - s * s).powi(2) } else { 0.0 };
            }
            let total: f64 = weights.iter().sum();
            *value = (0..k)
                .map(|i| {
                    let along = d0[v] + sink_fields[i][v];
                    let tau = if along > 0.0 { d0[v] / along } else { 0.0 };
                    weights[i] * targets[i] * tau
                })
                .sum::<f64>()
                / total;
        }
        values
    }

    /// Mean distance of the sinks' vertices from their centroids: the tube radius there.
    fn mean_radius(&self, sinks: &[Vec<u32>]) -> f64 {
        let p = self.positions();
        let radii: Vec<f64> = sinks
            .iter()
            .map(|s| {
                let c = s.iter().fold(Vector3::zeros(), |a, &v| a + p[v as usize].coords) / s.len() as f64;
                s.iter().map(|&v| (p[v as usize].coords - c).norm()).sum::<f64>() / s.len() as f64
            })
            .collect();
        radii.iter().sum::<f64>() / radii.len().max(1) as f64
    }

    /// Vertices off the boundary whose one-ring is entirely above or entirely below them.
    fn interior_extrema(&self, f: &[f64]) -> Vec<u32> {
        let n = f.len();
        let (mut lower, mut higher, mut seen) = (vec![false; n], vec![false; n], vec![false; n]);
        for &[a, b] in self.edges() {
            let (a, b) = (a as usize, b as usize);
            seen[a] = true;
            seen[b] = true;
            if f[a] < f[b] {
                lower[b] = true;
                higher[a] = true;
            } else if f[b] < f[a] {
                lower[a] = true;
                higher[b] = true;
            }
        }
        (0..n)
            .filter(|&v| seen[v] && !self.on_boundary()[v] && !(lower[v] && higher[v]))
            .map(|v| v as u32)
            .collect()
    }
}

/// The interval `options.spacing` gives: the geodesic field spans the largest source distance, the
/// equalised one the farthest sink's (it rounds every sink to the interval, the farthest exactly
/// onto the last of `Count` levels). Refuses an interval that leaves no layer above the source.
fn resolve_spacing(options: &FieldOptions, d0: &[f64], sink_distances: &[f64]) -> Result<f64> {
    let (span, to) = match options.kind {
        FieldKind::Geodesic => (d0.iter().copied().fold(0.0, f64::max), "the farthest vertex"),
        FieldKind::Equalised => (sink_distances.iter().copied().fold(0.0, f64::max), "the farthest sink"),
    };
    match options.spacing {
        LayerSpacing::Count(n) => Ok(span / f64::from(n - 1)),
        LayerSpacing::Interval(i) if i < span => Ok(i),
        LayerSpacing::Interval(i) => Err(Error::InvalidArgument(format!(
            "layer interval {i} mm is not shorter than the distance from the source to {to} ({span:.3} mm): no \
             layer would lie above the source"
        ))),
    }
}

fn mean_over(f: &[f64], set: &[u32]) -> f64 {
    set.iter().map(|&v| f[v as usize]).sum::<f64>() / set.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat_method::{analytic, HeatOptions};
    use crate::mesh::EndsOptions;

    fn solve(a: &analytic::Analytic, kind: FieldKind, interval: f64) -> (SourceSinks, LayerField) {
        let ends = SourceSinks::select(&a.mesh, &EndsOptions::default()).unwrap();
        assert_eq!(ends.source.len(), a.source.len());
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        let options = FieldOptions {
            kind,
            spacing: LayerSpacing::Interval(interval),
        };
        let field = solver.layer_field(&ends, &options).unwrap();
        (ends, field)
    }

    #[test]
    fn equalised_field_puts_the_sink_a_whole_number_of_layers_up_with_even_spacing() {
        let a = analytic::cylinder(1.0, 2.0, 0.05).unwrap();
        let (ends, f) = solve(&a, FieldKind::Equalised, 0.3);
        // 2.0 / 0.3 = 6.67 layers: rounded to 7, so the sink sits at 2.1.
        assert_eq!(f.sink_layers, vec![7]);
        assert!((f.sink_values[0] - 2.1).abs() < 1e-12);
        assert!(ends.sinks[0].iter().all(|&v| f.values[v as usize] == f.sink_values[0]));
        assert!(ends.source.iter().all(|&v| f.values[v as usize] == 0.0));
        // Even spacing: the field is z stretched by 2.1 / 2.0 everywhere.
        for (v, z) in a.exact.iter().enumerate() {
            assert!(
                (f.values[v] - z * 1.05).abs() < 2e-3,
                "vertex {v}: {} vs {}",
                f.values[v],
                z * 1.05
            );
        }
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        assert_eq!(f.face_gradients.len(), a.mesh.n_triangles());
        assert!(f.face_gradients.iter().all(|g| (g.z - 1.05).abs() < 0.02 && g.z > 0.0));
    }

    #[test]
    fn oblique_sink_is_an_isoline_of_the_equalised_field_only() {
        let a = analytic::oblique_cylinder(1.0, 2.0, 0.8, 0.05).unwrap();
        let (ends, geodesic) = solve(&a, FieldKind::Geodesic, 0.25);
        let (_, equalised) = solve(&a, FieldKind::Equalised, 0.25);
        let spread = |f: &LayerField| {
            let vals: Vec<f64> = ends.sinks[0].iter().map(|&v| f.values[v as usize]).collect();
            vals.iter().copied().fold(f64::MIN, f64::max) - vals.iter().copied().fold(f64::MAX, f64::min)
        };
        // The cut runs from z = 1.2 to z = 2.8: the geodesic field spreads 1.6 over the sink.
        assert!(spread(&geodesic) > 1.5, "{}", spread(&geodesic));
        assert_eq!(spread(&equalised), 0.0);
        assert_eq!(equalised.sink_values, vec![8.0 * 0.25]);
        assert!(equalised.warnings.is_empty(), "{:?}", equalised.warnings);
        assert!((geodesic.sink_distances[0] - 2.0).abs() < 0.02);
    }

    #[test]
    fn bad_layer_requests_are_errors() {
        let a = analytic::cylinder(1.0, 1.0, 0.2).unwrap();
        let ends = SourceSinks::select(&a.mesh, &EndsOptions::default()).unwrap();
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        let spaced = |kind, spacing| FieldOptions { kind, spacing };
        for spacing in [0.0, -1.0, f64::NAN, 1.5]
            .map(LayerSpacing::Interval)
            .into_iter()
            .chain([LayerSpacing::Count(1)])
        {
            let e = solver.layer_field(&ends, &spaced(FieldKind::Equalised, spacing));
            assert!(matches!(e, Err(Error::InvalidArgument(_))), "{spacing:?}: {e:?}");
        }
        let e = solver
            .layer_field(&ends, &spaced(FieldKind::Equalised, LayerSpacing::Interval(1.5)))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("farthest sink (1.000 mm)"),
            "names the distance, not the interval: {e}"
        );
        let mut no_sink = ends.clone();
        no_sink.sinks.clear();
        assert!(matches!(
            solver.layer_field(&no_sink, &spaced(FieldKind::Geodesic, LayerSpacing::Interval(0.1))),
            Err(Error::Topology(_))
        ));
        let mut bad = ends.clone();
        bad.sinks[0].push(u32::MAX);
        let msg = solver
            .layer_field(&bad, &spaced(FieldKind::Geodesic, LayerSpacing::Interval(0.1)))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("does not exist"), "{msg}");
    }

    #[test]
    fn a_count_resolves_to_the_interval_that_puts_the_farthest_sink_on_the_last_level() {
        let a = analytic::cylinder(1.0, 2.0, 0.05).unwrap();
        let ends = SourceSinks::select(&a.mesh, &EndsOptions::default()).unwrap();
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        for kind in [FieldKind::Equalised, FieldKind::Geodesic] {
            let options = FieldOptions {
                kind,
                spacing: LayerSpacing::Count(9),
            };
            let f = solver.layer_field(&ends, &options).unwrap();
            let top = f.values.iter().copied().fold(0.0, f64::max);
            assert!(
                (top - 8.0 * f.layer_interval).abs() < 1e-12 * top,
                "{kind:?}: {top} vs {}",
                f.layer_interval
            );
            if kind == FieldKind::Equalised {
                assert_eq!(f.sink_layers, vec![8]);
                assert!((f.layer_interval - f.sink_distances[0] / 8.0).abs() < 1e-15);
            }
        }
    }
}
