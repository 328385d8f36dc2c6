//! The whole workflow of the paper (Fig. 3) in one call: source/sinks -> HeatMethod -> Slicing ->
//! GraphGen -> DFS -> CurveAdjust -> Lattice -> Path, each stage timed.
//!
//! [`PipelineOptions`] holds the user's parameters with the paper's defaults; it is what
//! `appg run` flags and a host's JSON options string set. Each stage's own option struct is
//! built from it on top of that stage's defaults.

use crate::curve_adjust;
use crate::dfs::{self, Order};
use crate::error::{require_positive, Error, Result};
use crate::export::json::{MeshSummary, ResultDocument, StageTiming};
use crate::graph_gen::{self, CurveGraph, TopologyReport};
use crate::heat_method::{FieldKind, HeatOptions, HeatSolver, LayerField};
use crate::lattice::{Lattice, LatticeOptions};
use crate::mesh::{Mesh, SourceSelection, SourceSinks};
use crate::monitor::Monitor;
use crate::path::{Figures, Path, PathOptions};
use crate::slicing::{self, Layers, SliceOptions};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Which traversal orders the layers (paper 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OrderKind {
    /// Depth-first: one branch finished before the next (the paper's choice).
    #[default]
    Dfs,
    /// Layer-first: by height over all branches.
    Lfs,
}

/// The user's parameters. Defaults are the paper's: 30 mm offset, 30 deg tilt, 0.03 m/s,
/// struts 10-80 mm, DFS order; the layer and node intervals default to the stages' own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PipelineOptions {
    pub source: SourceSelection,
    /// Explicit sink vertices (split into loops); `None`: every other boundary loop.
    pub sinks: Option<Vec<u32>>,
    pub field: FieldKind,
    /// Distance between layers along the field (mm).
    pub layer_interval: f64,
    /// A layer count instead of the interval (`None`: use the interval).
    pub layer_count: Option<u32>,
    /// Target distance between nodes along a layer (mm).
    pub node_interval: f64,
    /// Printable distance of the external nodes (mm).
    pub offset: f64,
    /// Largest nozzle tilt from gravity (deg).
    pub max_tilt_deg: f64,
    /// Printing speed (m/s).
    pub speed: f64,
    /// Dwell at each node after a strut (s).
    pub dwell: f64,
    pub strut_min: f64,
    pub strut_max: f64,
    pub order: OrderKind,
    /// The heat method's time step factor, boundary condition and intrinsic Delaunay switch.
    pub heat: HeatOptions,
}

impl Default for PipelineOptions {
    fn default() -> Self {
        let slice = SliceOptions::default();
        let lattice = LatticeOptions::default();
        let path = PathOptions::default();
        PipelineOptions {
            source: SourceSelection::Auto,
            sinks: None,
            field: FieldKind::default(),
            layer_interval: slice.layer_interval,
            layer_count: None,
            node_interval: lattice.node_interval,
            offset: lattice.offset,
            max_tilt_deg: path.max_tilt_deg,
            speed: path.speed,
            dwell: path.dwell,
            strut_min: path.strut_min,
            strut_max: path.strut_max,
            order: OrderKind::Dfs,
            heat: HeatOptions::default(),
        }
    }
}

impl PipelineOptions {
    /// Refuses parameters no stage could use, naming the parameter.
    pub fn validate(&self) -> Result<()> {
        require_positive("layer_interval", self.layer_interval)?;
        require_positive("node_interval", self.node_interval)?;
        require_positive("offset", self.offset)?;
        require_positive("heat.time_step_factor", self.heat.time_step_factor)?;
        if self.layer_count == Some(0) {
            return Err(Error::InvalidArgument("layer count must be >= 1".into()));
        }
        self.path_options().validate()
    }

    fn slice_options(&self) -> SliceOptions {
        SliceOptions {
            layer_interval: self.layer_interval,
            layer_count: self.layer_count.unwrap_or(0),
            ..SliceOptions::default()
        }
    }

    fn lattice_options(&self) -> LatticeOptions {
        LatticeOptions {
            node_interval: self.node_interval,
            offset: self.offset,
            ..LatticeOptions::default()
        }
    }

    fn path_options(&self) -> PathOptions {
        PathOptions {
            speed: self.speed,
            travel_speed: self.speed,
            max_tilt_deg: self.max_tilt_deg,
            dwell: self.dwell,
            strut_min: self.strut_min,
            strut_max: self.strut_max,
        }
    }
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct PipelineResult {
    pub source_sinks: SourceSinks,
    pub field: LayerField,
    /// The sliced layers before adjustment (as the field gave them).
    pub raw_layers: Layers,
    /// The layers after CurveAdjust: seams aligned, orientation agreed; the lattice's input.
    pub layers: Layers,
    pub graph: CurveGraph,
    pub topology: TopologyReport,
    pub order: Order,
    pub lattice: Lattice,
    pub path: Path,
    /// Table 1 figures; `ct_s` is the whole run's time.
    pub figures: Figures,
    pub timings: Vec<StageTiming>,
    /// Every stage's findings, prefixed with the stage.
    pub warnings: Vec<String>,
}

/// The stages in order, as progress reports name them.
pub const STAGES: [&str; 9] = [
    "source/sinks",
    "heat method: precompute",
    "heat method: layer field",
    "slicing",
    "graph generation",
    "traversal",
    "curve adjustment",
    "lattice",
    "path",
];

pub use crate::monitor::CancelToken;

/// A progress report of a run: stage `stage` ([`STAGES`]`[stage]`, `name`) has completed
/// `fraction` of its work; 0 as it starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    pub stage: usize,
    pub name: &'static str,
    pub fraction: f64,
}

/// Announces, runs and times the stages in [`STAGES`] order, each with a [`Monitor`] that
/// forwards its within-stage reports and polls the cancel token.
struct Stages<'p> {
    progress: &'p mut dyn FnMut(Progress),
    cancel: Option<&'p CancelToken>,
    next: usize,
    timings: Vec<StageTiming>,
}

impl Stages<'_> {
    fn run<T>(&mut self, stage: impl FnOnce(&Monitor) -> Result<T>) -> Result<T> {
        let index = self.next.min(STAGES.len() - 1);
        let name = STAGES[index];
        let progress = &mut *self.progress;
        progress(Progress {
            stage: index,
            name,
            fraction: 0.0,
        });
        if self.cancel.is_some_and(CancelToken::is_cancelled) {
            return Err(crate::Error::Cancelled);
        }
        self.next += 1;
        let t = Instant::now();
        let mut report = |fraction| {
            progress(Progress {
                stage: index,
                name,
                fraction,
            })
        };
        let value = stage(&Monitor::new(&mut report, self.cancel));
        self.timings.push(StageTiming {
            stage: name.to_string(),
            seconds: t.elapsed().as_secs_f64(),
        });
        value
    }
}

/// The stages up to the graph: what the topology report needs.
struct Skeleton {
    source_sinks: SourceSinks,
    field: LayerField,
    layers: Layers,
    graph: CurveGraph,
}

fn skeleton(mesh: &Mesh, options: &PipelineOptions, st: &mut Stages) -> Result<Skeleton> {
    let source_sinks = st.run(|_| SourceSinks::select(mesh, &options.source, options.sinks.as_deref()))?;
    let solver = st.run(|m| HeatSolver::new_monitored(mesh, &options.heat, m))?;
    let field = st.run(|m| solver.layer_field_monitored(&source_sinks, options.field, options.layer_interval, m))?;
    let layers = st.run(|m| slicing::slice_monitored(mesh, &field.values, &options.slice_options(), m))?;
    let graph = st.run(|_| graph_gen::build(mesh, &field.values, &layers))?;
    Ok(Skeleton {
        source_sinks,
        field,
        layers,
        graph,
    })
}

/// The topology report of a mesh (the paper's "analytical tool for topological type"): the
/// stages up to GraphGen only.
pub fn topology(mesh: &Mesh, options: &PipelineOptions) -> Result<(Layers, CurveGraph, TopologyReport)> {
    options.validate()?;
    let mut st = Stages {
        progress: &mut |_| {},
        cancel: None,
        next: 0,
        timings: Vec::new(),
    };
    let s = skeleton(mesh, options, &mut st)?;
    let report = TopologyReport::new(&s.graph);
    Ok((s.layers, s.graph, report))
}

/// Runs the whole pipeline.
pub fn run(mesh: &Mesh, options: &PipelineOptions) -> Result<PipelineResult> {
    run_with_progress(mesh, options, &mut |_, _| {})
}

/// Runs the whole pipeline, calling `progress(stage index, stage name)` as each stage starts.
pub fn run_with_progress(
    mesh: &Mesh,
    options: &PipelineOptions,
    progress: &mut dyn FnMut(usize, &str),
) -> Result<PipelineResult> {
    run_cancellable(mesh, options, progress, None)
}

/// [`run_with_progress`] that also stops with [`Error::Cancelled`](crate::Error::Cancelled) once
/// `cancel` is set (from the progress callback or another thread), at the next checkpoint of the
/// running stage or as the next stage starts.
pub fn run_cancellable(
    mesh: &Mesh,
    options: &PipelineOptions,
    progress: &mut dyn FnMut(usize, &str),
    cancel: Option<&CancelToken>,
) -> Result<PipelineResult> {
    let mut starts = |p: Progress| {
        if p.fraction == 0.0 {
            progress(p.stage, p.name)
        }
    };
    run_monitored(mesh, options, &mut starts, cancel)
}

/// [`run_cancellable`] whose `progress` also receives the within-stage fractions (at most every 1%)
/// of the long stages: heat method, slicing, lattice and path.
pub fn run_monitored(
    mesh: &Mesh,
    options: &PipelineOptions,
    progress: &mut dyn FnMut(Progress),
    cancel: Option<&CancelToken>,
) -> Result<PipelineResult> {
    options.validate()?;
    let start = Instant::now();
    let mut st = Stages {
        progress,
        cancel,
        next: 0,
        timings: Vec::new(),
    };
    let Skeleton {
        source_sinks,
        field,
        layers: raw_layers,
        graph,
    } = skeleton(mesh, options, &mut st)?;
    let order = st.run(|_| match options.order {
        OrderKind::Dfs => dfs::dfs(&graph, &raw_layers),
        OrderKind::Lfs => dfs::lfs(&graph, &raw_layers),
    })?;
    let layers = st.run(|_| curve_adjust::adjust(&raw_layers, &graph, &order))?;
    let lattice = st.run(|m| Lattice::build_monitored(&layers, &graph, &order, &options.lattice_options(), m))?;
    let path = st.run(|m| Path::build_monitored(&lattice, &graph, &layers, &options.path_options(), m))?;
    let timings = st.timings;
    let topology = TopologyReport::new(&graph);
    let mut figures = Figures::compute(&lattice, &path, &layers);
    figures.ct_s = start.elapsed().as_secs_f64();
    let mut warnings: Vec<String> = mesh.warnings().iter().map(|w| format!("mesh: {w}")).collect();
    warnings.extend(source_sinks.warnings.iter().map(|w| format!("source/sinks: {w}")));
    warnings.extend(raw_layers.warnings.iter().map(|w| format!("slicing: {w}")));
    Ok(PipelineResult {
        source_sinks,
        field,
        raw_layers,
        layers,
        graph,
        topology,
        order,
        lattice,
        path,
        figures,
        timings,
        warnings,
    })
}

impl PipelineResult {
    /// The `result.json` document of this run.
    pub fn document<'a>(&'a self, mesh: &Mesh, options: &PipelineOptions) -> ResultDocument<'a> {
        ResultDocument {
            options: serde_json::to_value(options).ok(),
            mesh: Some(MeshSummary::of(mesh)),
            source_sinks: Some(&self.source_sinks),
            field: Some(&self.field.values),
            layers: Some(&self.layers),
            graph: Some(&self.graph),
            topology: Some(&self.topology),
            order: Some(&self.order),
            lattice: Some(&self.lattice),
            visits: Some(&self.path.visits),
            printability: Some(&self.path.report),
            figures: Some(&self.figures),
            timings: self.timings.clone(),
            warnings: self.warnings.clone(),
            ..ResultDocument::new()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point3;

    fn cylinder() -> Mesh {
        let (n, rings) = (24usize, 21usize);
        let mut positions = Vec::new();
        for j in 0..rings {
            for k in 0..n {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                positions.push(Point3::new(50.0 * a.cos(), 50.0 * a.sin(), 10.0 * j as f64));
            }
        }
        let id = |j: usize, k: usize| (j * n + k % n) as u32;
        let mut triangles = Vec::new();
        for j in 0..rings - 1 {
            for k in 0..n {
                triangles.push([id(j, k), id(j, k + 1), id(j + 1, k + 1)]);
                triangles.push([id(j, k), id(j + 1, k + 1), id(j + 1, k)]);
            }
        }
        Mesh::from_triangles(positions, &triangles).unwrap()
    }

    #[test]
    fn defaults_are_the_papers() {
        let o = PipelineOptions::default();
        assert_eq!((o.offset, o.max_tilt_deg, o.speed), (30.0, 30.0, 0.03));
        assert_eq!((o.strut_min, o.strut_max), (10.0, 80.0));
        assert_eq!(o.order, OrderKind::Dfs);
        assert_eq!(o.source, SourceSelection::Auto);
        assert!(o.validate().is_ok());
    }

    #[test]
    fn options_from_partial_json() {
        let json = r#"{"offset": 25, "order": "lfs", "heat": {"intrinsic_delaunay": true}}"#;
        let o: PipelineOptions = serde_json::from_str(json).unwrap();
        assert_eq!(o.offset, 25.0);
        assert_eq!(o.order, OrderKind::Lfs);
        assert_eq!(o.speed, PipelineOptions::default().speed);
        assert!(o.heat.intrinsic_delaunay);
        assert_eq!(o.heat.time_step_factor, HeatOptions::default().time_step_factor);
        let e = serde_json::from_str::<PipelineOptions>(r#"{"heat": {"boundary": "dirichlet", "m": 2}}"#);
        assert!(e.unwrap_err().to_string().contains("unknown field `m`"));
        let back: PipelineOptions = serde_json::from_value(serde_json::to_value(&o).unwrap()).unwrap();
        assert_eq!(back, o);
    }

    #[test]
    fn impossible_options_name_the_parameter() {
        let bad = [
            PipelineOptions {
                layer_interval: f64::NAN,
                ..PipelineOptions::default()
            },
            PipelineOptions {
                node_interval: 0.0,
                ..PipelineOptions::default()
            },
            PipelineOptions {
                strut_min: 90.0,
                ..PipelineOptions::default()
            },
            PipelineOptions {
                layer_count: Some(0),
                ..PipelineOptions::default()
            },
            PipelineOptions {
                heat: HeatOptions {
                    time_step_factor: -2.0,
                    ..HeatOptions::default()
                },
                ..PipelineOptions::default()
            },
        ];
        for (o, name) in bad.iter().zip([
            "layer_interval",
            "node_interval",
            "strut_min",
            "layer count",
            "heat.time_step_factor",
        ]) {
            let e = run(&cylinder(), o).unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
    }

    #[test]
    fn run_times_every_stage_and_exports_the_document() {
        let mesh = cylinder();
        let mut seen = Vec::new();
        let r = run_with_progress(&mesh, &PipelineOptions::default(), &mut |i, name| {
            seen.push((i, name.to_string()))
        })
        .unwrap();
        assert_eq!(seen.len(), STAGES.len());
        assert!(seen
            .iter()
            .enumerate()
            .all(|(i, (j, name))| i == *j && name == STAGES[i]));
        assert_eq!(r.timings.len(), STAGES.len());
        let staged: f64 = r.timings.iter().map(|t| t.seconds).sum();
        assert!(r.figures.ct_s >= staged, "CT covers every stage");
        assert_eq!(r.topology.n_branches, 1);
        assert!(!r.path.visits.is_empty());
        let doc = serde_json::to_value(r.document(&mesh, &PipelineOptions::default())).unwrap();
        assert_eq!(doc["mesh"]["n_vertices"], mesh.n_vertices());
        assert_eq!(doc["visits"].as_array().unwrap().len(), r.path.visits.len());
        assert_eq!(doc["options"]["offset"], 30.0);
    }

    #[test]
    fn a_cancelled_run_stops_at_the_next_stage() {
        let mesh = crate::prototype::two_branch(&crate::prototype::PrototypeOptions::default()).unwrap();
        let token = CancelToken::default();
        let mut seen = Vec::new();
        let r = run_cancellable(
            &mesh,
            &PipelineOptions::default(),
            &mut |i, _| {
                seen.push(i);
                if i == 3 {
                    token.cancel();
                }
            },
            Some(&token),
        );
        assert_eq!(r.unwrap_err(), crate::Error::Cancelled);
        assert_eq!(seen, vec![0, 1, 2, 3]);
    }

    #[test]
    fn a_cancel_from_a_within_stage_report_stops_that_stage() {
        let mesh = crate::prototype::two_branch(&crate::prototype::PrototypeOptions::default()).unwrap();
        // heat method: precompute, heat method: layer field, slicing, lattice, path
        for stage in [1, 2, 3, 7, 8] {
            let token = CancelToken::default();
            let mut seen = Vec::new();
            let r = run_monitored(
                &mesh,
                &PipelineOptions::default(),
                &mut |p| {
                    seen.push(p);
                    if p.stage == stage && p.fraction > 0.0 {
                        token.cancel();
                    }
                },
                Some(&token),
            );
            assert_eq!(r.unwrap_err(), crate::Error::Cancelled, "stage {stage}");
            let last = seen.last().unwrap();
            assert!(
                last.stage == stage && last.fraction > 0.0 && last.fraction < 1.0,
                "{last:?}"
            );
            assert!(seen
                .windows(2)
                .all(|w| (w[0].stage, w[0].fraction) < (w[1].stage, w[1].fraction)));
        }
    }
}
