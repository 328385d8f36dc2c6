//! The source (printing base) and the sinks (the other tube ends) among the boundary loops.

use super::Mesh;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// An opening whose plane normal is more than this from straight down is reported (degrees).
const FACING_DOWN_TOLERANCE_DEG: f64 = 10.0;
/// A loop whose plane deviation exceeds this fraction of its radius is reported as far from planar.
const PLANARITY_TOLERANCE: f64 = 0.05;

/// How the source is chosen (JSON: `"auto"`, `{"loop": 2}`, `{"vertices": [0, 1, 2]}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SourceSelection {
    /// The boundary loop with the lowest mean z (the paper: the base sits on the platform).
    #[default]
    Auto,
    /// A boundary loop by index into [`Mesh::boundary_loops`].
    Loop(usize),
    /// An explicit vertex set (compas_slicer's `boundaryLOW.json`).
    Vertices(Vec<u32>),
}

/// Options of [`SourceSinks::select`] (in JSON, fields missing take their defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct EndsOptions {
    pub source: SourceSelection,
    /// Explicit sink vertices, split by the boundary loop each lies on (compas_slicer's
    /// `boundaryHIGH.json`); `None`: every boundary loop but the source.
    pub sinks: Option<Vec<u32>>,
}

/// The chosen source and sinks, as vertex sets, with the loops they came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SourceSinks {
    pub source: Vec<u32>,
    /// The boundary loop the source is, when it is one.
    pub source_loop: Option<usize>,
    /// One vertex set per sink.
    pub sinks: Vec<Vec<u32>>,
    /// The boundary loop of each sink, when it is one.
    pub sink_loops: Vec<Option<usize>>,
    /// Findings a user should see (source not facing down, loop far from planar, ...).
    pub warnings: Vec<String>,
}

impl SourceSinks {
    /// Chooses the source by `options.source`; the sinks are the other boundary loops, or the
    /// vertex sets `options.sinks` when given.
    pub fn select(mesh: &Mesh, options: &EndsOptions) -> Result<SourceSinks> {
        let loops = mesh.boundary_loops();
        let (source_vertices, source_loop) = match &options.source {
            SourceSelection::Auto => {
                let i = (0..loops.len())
                    .min_by(|&a, &b| loops[a].mean_z.total_cmp(&loops[b].mean_z))
                    .ok_or_else(|| Error::Topology("the mesh has no boundary loop".into()))?;
                (loops[i].vertices.clone(), Some(i))
            }
            SourceSelection::Loop(i) => {
                let l = loops.get(*i).ok_or_else(|| {
                    Error::InvalidArgument(format!(
                        "source loop {i} does not exist: the mesh has {} boundary loops",
                        loops.len()
                    ))
                })?;
                (l.vertices.clone(), Some(*i))
            }
            SourceSelection::Vertices(v) => {
                check_vertex_set(mesh, v, "source")?;
                (v.clone(), loop_of_set(mesh, v))
            }
        };
        let (sink_sets, sink_loops) = match options.sinks.as_deref() {
            None => {
                let others: Vec<usize> = (0..loops.len()).filter(|&i| Some(i) != source_loop).collect();
                let sets = others.iter().map(|&i| loops[i].vertices.clone()).collect();
                (sets, others.into_iter().map(Some).collect())
            }
            Some(v) => {
                check_vertex_set(mesh, v, "sinks")?;
                split_by_loop(mesh, v)
            }
        };
        if sink_sets.is_empty() {
            return Err(Error::Topology(
                "no sink: the mesh has a single boundary loop, so nothing is left to print towards".into(),
            ));
        }
        if let Some(v) = sink_sets.iter().flatten().find(|v| source_vertices.contains(v)) {
            return Err(Error::InvalidArgument(format!(
                "vertex {v} is in both the source and a sink"
            )));
        }
        let mut warnings = Vec::new();
        for (i, l) in loops.iter().enumerate() {
            if l.relative_plane_deviation() > PLANARITY_TOLERANCE {
                warnings.push(format!(
                    "boundary loop {i} is far from planar: it leaves its best-fit plane by {:.3} (relative to its radius: {:.1}%)",
                    l.max_plane_deviation,
                    100.0 * l.relative_plane_deviation()
                ));
            }
        }
        if let Some(i) = source_loop {
            let down_angle = (-loops[i].normal.z).clamp(-1.0, 1.0).acos().to_degrees();
            if down_angle > FACING_DOWN_TOLERANCE_DEG {
                warnings.push(format!(
                    "the source (boundary loop {i}) does not face down: its opening is {down_angle:.1} deg from -z, so it cannot sit on the platform"
                ));
            }
        }
        Ok(SourceSinks {
            source: source_vertices,
            source_loop,
            sinks: sink_sets,
            sink_loops,
            warnings,
        })
    }
}

fn check_vertex_set(mesh: &Mesh, set: &[u32], what: &str) -> Result<()> {
    if set.is_empty() {
        return Err(Error::InvalidArgument(format!("the {what} vertex set is empty")));
    }
    if let Some(&v) = set.iter().find(|&&v| v as usize >= mesh.n_vertices()) {
        return Err(Error::InvalidArgument(format!(
            "{what} vertex {v} does not exist: the mesh has {} vertices",
            mesh.n_vertices()
        )));
    }
    Ok(())
}

/// The boundary loop that holds every vertex of `set`, if any.
fn loop_of_set(mesh: &Mesh, set: &[u32]) -> Option<usize> {
    mesh.boundary_loops()
        .iter()
        .position(|l| set.iter().all(|v| l.vertices.contains(v)))
}

/// Groups a sink vertex set by the boundary loop each vertex lies on; off-boundary vertices form one more set.
fn split_by_loop(mesh: &Mesh, set: &[u32]) -> (Vec<Vec<u32>>, Vec<Option<usize>>) {
    let mut loop_of = vec![usize::MAX; mesh.n_vertices()];
    for (i, l) in mesh.boundary_loops().iter().enumerate() {
        for &v in &l.vertices {
            loop_of[v as usize] = i;
        }
    }
    let mut sets: Vec<(Option<usize>, Vec<u32>)> = Vec::new();
    for &v in set {
        let key = Some(loop_of[v as usize]).filter(|&l| l != usize::MAX);
        match sets.iter_mut().find(|(k, _)| *k == key) {
            Some((_, s)) => s.push(v),
            None => sets.push((key, vec![v])),
        }
    }
    let loops = sets.iter().map(|(k, _)| *k).collect();
    (sets.into_iter().map(|(_, s)| s).collect(), loops)
}
