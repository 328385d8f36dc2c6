//! The whole workflow of the paper (Fig. 3) in one call: source/sinks -> HeatMethod -> Slicing ->
//! GraphGen -> DFS -> CurveAdjust -> Lattice -> Path, each stage timed; then, when asked for, the
//! checks of what was made: the robot cell (can the arm print it) and the structure (does every
//! partially printed state stand).
//!
//! [`PipelineOptions`] holds each stage's own options struct, as the stage declares it: what
//! `appg run` flags, a host's JSON options string and the ABI's option structs set. Nothing is
//! copied between them: a quantity two stages need is owned by the earlier one and read from its
//! result (the layer interval from the layer field, the strut range from the lattice).

use crate::curve_adjust;
use crate::dfs::{self, Order, OrderKind};
use crate::error::{Error, Result};
use crate::graph_gen::{self, CurveGraph, TopologyReport};
use crate::heat_method::{FieldOptions, HeatOptions, HeatSolver, LayerField, LayerSpacing};
use crate::lattice::{Lattice, LatticeOptions, WeaveDensity};
use crate::mesh::{EndsOptions, Mesh, SourceSinks};
use crate::monitor::Monitor;
use crate::path::{Figures, Path, PathOptions};
use crate::robot::{RobotOptions, Simulation};
use crate::slicing::{self, Layers, SliceOptions};
use crate::structure::{StructureOptions, StructureReport};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The options of every stage (in JSON, fields missing take their defaults: the paper's 30 mm
/// offset, 30 deg tilt, 0.03 m/s, struts 10-80 mm and DFS order). The field reference is
/// docs/options.md.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct PipelineOptions {
    /// The source (printing base) and the sinks.
    pub ends: EndsOptions,
    pub heat: HeatOptions,
    /// The layer field and the layer spacing.
    pub field: FieldOptions,
    pub slice: SliceOptions,
    pub order: OrderKind,
    pub lattice: LatticeOptions,
    pub path: PathOptions,
    /// The robot cell check of the path; `null` (the default) skips it, `{}` runs it on the
    /// KR6 R900 sixx with automatic placement.
    pub robot: Option<RobotOptions>,
    /// The stiffness check of every partially printed state; `null` (the default) skips it.
    pub structure: Option<StructureOptions>,
}

impl PipelineOptions {
    /// The paper's Table 1 experiment (`appg demo`): its 10-80 mm struts, 30 mm offset, 30 deg
    /// clamp and 0.03 m/s are the defaults; its layers are 22 mm apart
    /// ([`LatticeOptions::PAPER_LAYER_INTERVAL`]).
    pub fn paper_experiment(density: WeaveDensity) -> PipelineOptions {
        let mut options = PipelineOptions::default();
        options.field.spacing = LayerSpacing::Interval(LatticeOptions::PAPER_LAYER_INTERVAL);
        options.lattice.density = density;
        options
    }

    /// Parses a JSON options document (see [`crate::options::from_json`]) and validates it.
    pub fn from_json(text: &str) -> Result<PipelineOptions> {
        let options: PipelineOptions = crate::options::from_json("options", text)?;
        options.validate()?;
        Ok(options)
    }

    /// Refuses parameters no stage could use before any stage runs, naming the parameter by its
    /// place in the options (`lattice.node_interval`).
    pub fn validate(&self) -> Result<()> {
        let within = |section: &str, checked: Result<()>| {
            checked.map_err(|e| match e {
                Error::InvalidArgument(m) => Error::InvalidArgument(format!("{section}.{m}")),
                other => other,
            })
        };
        within("heat", self.heat.validate())?;
        within("field", self.field.validate())?;
        within("slice", self.slice.validate())?;
        within("lattice", self.lattice.validate())?;
        within("path", self.path.validate())?;
        if let Some(robot) = &self.robot {
            within("robot", robot.validate())?;
        }
        match &self.structure {
            Some(structure) => within("structure", structure.validate()),
            None => Ok(()),
        }
    }
}

/// Wall-clock time of one stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StageTiming {
    pub stage: String,
    pub seconds: f64,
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
    /// The robot cell simulation, when `options.robot` asked for it.
    pub robot: Option<Simulation>,
    /// The structure check of every printed state, when `options.structure` asked for it.
    pub structure: Option<StructureReport>,
    pub timings: Vec<StageTiming>,
    /// Every stage's findings, prefixed with the stage.
    pub warnings: Vec<String>,
}

/// The stages in order, as progress reports name them.
pub const STAGES: [&str; 11] = [
    "source/sinks",
    "heat method: precompute",
    "heat method: layer field",
    "slicing",
    "graph generation",
    "traversal",
    "curve adjustment",
    "lattice",
    "path",
    "robot cell",
    "structure",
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

    /// Runs the next stage when it was asked for (`options` is some), else passes over it.
    fn run_if<O, T>(
        &mut self,
        options: Option<&O>,
        stage: impl FnOnce(&O, &Monitor) -> Result<T>,
    ) -> Result<Option<T>> {
        match options {
            Some(o) => self.run(|m| stage(o, m)).map(Some),
            None => {
                self.next += 1;
                Ok(None)
            }
        }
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
    let source_sinks = st.run(|_| SourceSinks::select(mesh, &options.ends))?;
    let solver = st.run(|m| HeatSolver::new_monitored(mesh, &options.heat, m))?;
    let field = st.run(|m| solver.layer_field_monitored(&source_sinks, &options.field, m))?;
    let interval = field.layer_interval;
    let layers = st.run(|m| slicing::slice_monitored(mesh, &field.values, interval, &options.slice, m))?;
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
    let order = st.run(|_| dfs::order(&graph, &raw_layers, options.order))?;
    let layers = st.run(|_| curve_adjust::adjust(&raw_layers, &graph, &order))?;
    let lattice = st.run(|m| Lattice::build_monitored(Some(mesh), &layers, &graph, &order, &options.lattice, m))?;
    let path = st.run(|m| Path::build_monitored(&lattice, &graph, &layers, &options.path, m))?;
    // CT is the paper's: the path generation, not the checks after it.
    let ct_s = start.elapsed().as_secs_f64();
    let robot = st.run_if(options.robot.as_ref(), |o, m| Simulation::run(&lattice, &path, o, m))?;
    let structure = st.run_if(options.structure.as_ref(), |o, m| {
        StructureReport::analyse(&lattice, o, m)
    })?;
    let timings = st.timings;
    let topology = TopologyReport::new(&graph);
    let mut figures = Figures::compute(&lattice, &path, &layers);
    figures.ct_s = ct_s;
    let mut warnings: Vec<String> = mesh.warnings().iter().map(|w| format!("mesh: {w}")).collect();
    warnings.extend(source_sinks.warnings.iter().map(|w| format!("source/sinks: {w}")));
    warnings.extend(raw_layers.warnings.iter().map(|w| format!("slicing: {w}")));
    warnings.extend(lattice.warnings.iter().map(|w| format!("lattice: {w}")));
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
        robot,
        structure,
        timings,
        warnings,
    })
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
        assert_eq!(
            (o.lattice.offset, o.path.max_tilt_deg, o.path.speed),
            (30.0, 30.0, 0.03)
        );
        assert_eq!((o.lattice.strut_min, o.lattice.strut_max), (10.0, 80.0));
        assert_eq!(o.order, OrderKind::Dfs);
        assert_eq!(o.ends.source, crate::mesh::SourceSelection::Auto);
        assert!(o.validate().is_ok());
    }

    #[test]
    fn options_from_partial_json() {
        let json = r#"{"lattice": {"offset": 25, "weave_pattern": "one_zero"}, "order": "lfs",
            "field": {"spacing": {"count": 30}}, "ends": {"source": {"loop": 1}},
            "heat": {"intrinsic_delaunay": true}}"#;
        let o = PipelineOptions::from_json(json).unwrap();
        assert_eq!(o.lattice.offset, 25.0);
        assert_eq!(o.lattice.weave_pattern, crate::lattice::WeavePattern::OneZero);
        assert_eq!(o.lattice.node_interval, LatticeOptions::default().node_interval);
        assert_eq!(o.order, OrderKind::Lfs);
        assert_eq!(o.field.spacing, crate::heat_method::LayerSpacing::Count(30));
        assert_eq!(o.ends.source, crate::mesh::SourceSelection::Loop(1));
        assert_eq!(o.path, PathOptions::default());
        assert!(o.heat.intrinsic_delaunay);
        assert_eq!(o.heat.time_step_factor, HeatOptions::default().time_step_factor);
        let back: PipelineOptions = serde_json::from_value(serde_json::to_value(&o).unwrap()).unwrap();
        assert_eq!(back, o);
        for (bad, says) in [
            (r#"{"heat": {"boundary": "dirichlet", "m": 2}}"#, "unknown field `m`"),
            (r#"{"strut_min": 14}"#, "unknown field `strut_min`"),
            (r#"{"field": {"kind": "Equalised"}}"#, "unknown variant `Equalised`"),
            ("[]", "options must be a JSON object"),
            (r#"{"lattice": [15, 30]}"#, "options.lattice must be a JSON object"),
            (
                r#"{"lattice": {"strut_min": 90}}"#,
                "lattice.strut_min 90 mm must be below strut_max",
            ),
        ] {
            let e = PipelineOptions::from_json(bad).unwrap_err().to_string();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn impossible_options_name_the_parameter() {
        let mut bad = vec![PipelineOptions::default(); 5];
        bad[0].field.spacing = crate::heat_method::LayerSpacing::Interval(f64::NAN);
        bad[1].lattice.node_interval = 0.0;
        bad[2].lattice.strut_min = 90.0;
        bad[3].field.spacing = crate::heat_method::LayerSpacing::Count(0);
        bad[4].heat.time_step_factor = -2.0;
        for (o, name) in bad.iter().zip([
            "field.spacing.interval",
            "lattice.node_interval",
            "lattice.strut_min",
            "field.spacing.count",
            "heat.time_step_factor",
        ]) {
            let e = run(&cylinder(), o).unwrap_err().to_string();
            assert!(e.contains(name), "{e}");
        }
    }

    #[test]
    fn run_times_every_stage() {
        let mesh = cylinder();
        let mut seen = Vec::new();
        let r = run_with_progress(&mesh, &PipelineOptions::default(), &mut |i, name| {
            seen.push((i, name.to_string()))
        })
        .unwrap();
        // The two checks after the path were not asked for.
        let generation = STAGES.len() - 2;
        assert_eq!(seen.len(), generation);
        assert!(seen
            .iter()
            .enumerate()
            .all(|(i, (j, name))| i == *j && name == STAGES[i]));
        assert_eq!(r.timings.len(), generation);
        let staged: f64 = r.timings.iter().map(|t| t.seconds).sum();
        assert!(r.figures.ct_s >= staged, "CT covers every stage");
        // A check asked for keeps its own index when the one before it is skipped.
        let structure = PipelineOptions {
            structure: Some(StructureOptions::default()),
            ..PipelineOptions::default()
        };
        let mut last = None;
        run_with_progress(&mesh, &structure, &mut |i, name| last = Some((i, name.to_string()))).unwrap();
        assert_eq!(last, Some((STAGES.len() - 1, "structure".to_string())));
        assert_eq!(r.topology.n_branches, 1);
        assert!(!r.path.visits.is_empty());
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
