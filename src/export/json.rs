//! `result.json`: everything a run produced, in one schema-versioned document.
//!
//! The document borrows the stage results and serialises them with serde as they are (their
//! field names are the contracts of src/*/mod.rs), next to a mesh summary and the stage timings.
//! Parts a run did not reach are absent. Bump [`SCHEMA_VERSION`] when a key changes meaning or
//! disappears; adding keys does not bump it.

use super::write_error;
use crate::dfs::Order;
use crate::error::Result;
use crate::graph_gen::{CurveGraph, TopologyReport};
use crate::lattice::Lattice;
use crate::mesh::{Mesh, SourceSinks};
use crate::path::{Figures, PrintabilityReport, Visit};
use crate::pipeline::{PipelineOptions, PipelineResult, StageTiming};
use crate::robot::{Issue, KindSummary, PlacementReport, Simulation, Summary};
use crate::slicing::Layers;
use crate::structure::StructureReport;
use nalgebra::Point3;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// The value of the document's `schema` key.
pub const SCHEMA: &str = "appg.result";
/// The value of the document's `schema_version` key.
/// 2: every enum value snake_case (`"horizontal_zigzag"`, `{"loop": 2}`), the options nested
/// by stage. 3: a run's per-vertex field is in the companion file `field_file` names, unless
/// asked for inline. 4: so are the layer curves' points (`layer_points_file`); each curve then
/// says where its points are (`first_point`, `n_points`) instead of holding them.
pub const SCHEMA_VERSION: u32 = 4;

/// The companion file of a run's per-vertex field, next to `result.json`.
pub const FIELD_FILE: &str = "field.npy";
/// The companion file of the layer curves' points, next to `result.json`: one row per point,
/// curve after curve, of [`LAYER_POINT_COLUMNS`].
pub const LAYER_POINTS_FILE: &str = "layer_points.npy";
/// A row of [`LAYER_POINTS_FILE`]: the point (mm), the mesh edge it lies on and its parameter on
/// that edge (a curve's `points`, `edges` and `params` inline).
pub const LAYER_POINT_COLUMNS: [&str; 5] = ["x", "y", "z", "edge", "t"];

/// Where a run's document puts the data that grows with the mesh: inline, or in companion
/// files next to it. Inline, the per-vertex field takes one JSON number per vertex (20 bytes
/// each, 47 MB at a million vertices) and the layer curves some 90 bytes a point (7 MB for
/// the 80k points of the 1.17M-vertex tube's 51 curves); apart, 8 bytes a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BulkPlacement {
    Inline,
    Companion,
}

/// A companion file the document names: its name (next to the document), format, number of
/// values (rows of a table) and, for a table, its columns.
#[derive(Debug, Clone, Serialize)]
pub struct Companion {
    pub file: &'static str,
    pub format: &'static str,
    pub count: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub columns: Option<&'static [&'static str]>,
}

/// The document's `layers`: the stage's result as it is, or with the curve points apart.
#[derive(Debug, Clone, Serialize)]
#[serde(untagged)]
pub enum LayersSection<'a> {
    Inline(&'a Layers),
    Apart(LayersApart<'a>),
}

/// [`Layers`] with each curve's points in [`LAYER_POINTS_FILE`].
#[derive(Debug, Clone, Serialize)]
pub struct LayersApart<'a> {
    pub levels: &'a [f64],
    pub curves: Vec<CurveApart>,
    pub warnings: &'a [String],
}

/// A [`Curve`](crate::slicing::Curve) without its points: the rows `first_point .. first_point + n_points` of
/// [`LAYER_POINTS_FILE`] hold them.
#[derive(Debug, Clone, Serialize)]
pub struct CurveApart {
    pub first_point: usize,
    pub n_points: usize,
    pub closed: bool,
    pub level_index: u32,
    pub level: f64,
    pub length: f64,
    pub centre: Point3<f64>,
}

impl<'a> LayersApart<'a> {
    pub fn of(layers: &'a Layers) -> Self {
        let mut first_point = 0;
        let curves = layers
            .curves
            .iter()
            .map(|c| {
                let apart = CurveApart {
                    first_point,
                    n_points: c.points.len(),
                    closed: c.closed,
                    level_index: c.level_index,
                    level: c.level,
                    length: c.length,
                    centre: c.centre,
                };
                first_point += c.points.len();
                apart
            })
            .collect();
        LayersApart {
            levels: &layers.levels,
            curves,
            warnings: &layers.warnings,
        }
    }
}

/// The rows of [`LAYER_POINTS_FILE`], flat: per point of every curve, [`LAYER_POINT_COLUMNS`].
pub fn layer_point_rows(layers: &Layers) -> Vec<f64> {
    layers
        .curves
        .iter()
        .flat_map(|c| {
            c.points
                .iter()
                .zip(&c.edges)
                .zip(&c.params)
                .flat_map(|((p, &e), &t)| [p.x, p.y, p.z, e as f64, t])
        })
        .collect()
}

/// What the document says about the robot cell simulation: the placement, the figures, every
/// issue with its fix, and the axis values the program starts at. The per-sample joint values
/// (one per mm and degree of motion) stay with the ABI and the pictures.
#[derive(Debug, Clone, Serialize)]
pub struct RobotSection<'a> {
    pub placement: &'a PlacementReport,
    pub summary: &'a Summary,
    pub issue_summary: &'a [KindSummary],
    pub issues: &'a [Issue],
    /// A1..A6 (deg) at the first sample: the start of the program as simulated.
    pub first_joints_deg: Option<[f64; 6]>,
    /// Per visit: the free rotation about the nozzle axis (deg) and the tilt from the path's axis
    /// (deg) the simulation chose.
    pub visit_rotation_deg: &'a [f64],
    pub visit_tilt_deg: &'a [f64],
}

impl<'a> RobotSection<'a> {
    pub fn of(sim: &'a Simulation) -> Self {
        RobotSection {
            placement: &sim.placement,
            summary: &sim.summary,
            issue_summary: &sim.issue_summary,
            issues: &sim.issues,
            first_joints_deg: sim.first_joints_deg(),
            visit_rotation_deg: &sim.visit_rotation_deg,
            visit_tilt_deg: &sim.visit_tilt_deg,
        }
    }
}

/// What the document says about the input mesh.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshSummary {
    pub n_vertices: usize,
    pub n_triangles: usize,
    pub n_faces: usize,
    pub n_boundary_loops: usize,
    pub genus: i64,
    pub area_mm2: f64,
    pub mean_edge_length_mm: f64,
    pub bbox_min: Point3<f64>,
    pub bbox_max: Point3<f64>,
}

impl MeshSummary {
    pub fn of(mesh: &Mesh) -> Self {
        let (bbox_min, bbox_max) = mesh.bounding_box();
        MeshSummary {
            n_vertices: mesh.n_vertices(),
            n_triangles: mesh.n_triangles(),
            n_faces: mesh.n_faces(),
            n_boundary_loops: mesh.boundary_loops().len(),
            genus: mesh.topology().genus(),
            area_mm2: mesh.area(),
            mean_edge_length_mm: mesh.mean_edge_length(),
            bbox_min,
            bbox_max,
        }
    }
}

/// The whole document. Build it with [`ResultDocument::new`] and fill what the run produced.
#[derive(Debug, Clone, Serialize)]
pub struct ResultDocument<'a> {
    pub schema: &'static str,
    pub schema_version: u32,
    pub appg_version: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub options: Option<serde_json::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mesh: Option<MeshSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub source_sinks: Option<&'a SourceSinks>,
    /// The layer field, one value (mm) per mesh vertex, inline or in the companion file.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<&'a [f64]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field_file: Option<Companion>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layers: Option<LayersSection<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_points_file: Option<Companion>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub graph: Option<&'a CurveGraph>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub topology: Option<&'a TopologyReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<&'a Order>,
    /// Lattice nodes (with their `{branch;layer;k}` paths) and struts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lattice: Option<&'a Lattice>,
    /// The path's node visits with tool axes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visits: Option<&'a [Visit]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub printability: Option<&'a PrintabilityReport>,
    /// The Table 1 figures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub figures: Option<&'a Figures>,
    /// The robot cell check, when the run made it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<RobotSection<'a>>,
    /// The structure check of every printed state, when the run made it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub structure: Option<&'a StructureReport>,
    pub timings: Vec<StageTiming>,
    pub warnings: Vec<String>,
}

impl<'a> ResultDocument<'a> {
    /// An empty document: schema keys only.
    pub fn new() -> Self {
        ResultDocument {
            schema: SCHEMA,
            schema_version: SCHEMA_VERSION,
            appg_version: env!("CARGO_PKG_VERSION"),
            options: None,
            mesh: None,
            source_sinks: None,
            field: None,
            field_file: None,
            layers: None,
            layer_points_file: None,
            graph: None,
            topology: None,
            order: None,
            lattice: None,
            visits: None,
            printability: None,
            figures: None,
            robot: None,
            structure: None,
            timings: Vec::new(),
            warnings: Vec::new(),
        }
    }

    /// The document of a whole pipeline run on `mesh` with `options`; with the bulk apart, the
    /// caller writes the companions: the field with [`npy::write`](super::npy::write) into
    /// [`FIELD_FILE`], [`layer_point_rows`] with [`npy::write_rows`](super::npy::write_rows) into
    /// [`LAYER_POINTS_FILE`].
    pub fn of_run(result: &'a PipelineResult, mesh: &Mesh, options: &PipelineOptions, bulk: BulkPlacement) -> Self {
        let values = &result.field.values;
        let layers = &result.layers;
        let (field, field_file, layers, layer_points_file) = match bulk {
            BulkPlacement::Inline => (Some(&values[..]), None, LayersSection::Inline(layers), None),
            BulkPlacement::Companion => (
                None,
                Some(Companion {
                    file: FIELD_FILE,
                    format: "npy <f8",
                    count: values.len(),
                    columns: None,
                }),
                LayersSection::Apart(LayersApart::of(layers)),
                Some(Companion {
                    file: LAYER_POINTS_FILE,
                    format: "npy <f8",
                    count: layers.curves.iter().map(|c| c.points.len()).sum(),
                    columns: Some(&LAYER_POINT_COLUMNS),
                }),
            ),
        };
        ResultDocument {
            options: serde_json::to_value(options).ok(),
            mesh: Some(MeshSummary::of(mesh)),
            source_sinks: Some(&result.source_sinks),
            field,
            field_file,
            layers: Some(layers),
            layer_points_file,
            graph: Some(&result.graph),
            topology: Some(&result.topology),
            order: Some(&result.order),
            lattice: Some(&result.lattice),
            visits: Some(&result.path.visits),
            printability: Some(&result.path.report),
            figures: Some(&result.figures),
            robot: result.robot.as_ref().map(RobotSection::of),
            structure: result.structure.as_ref(),
            timings: result.timings.clone(),
            warnings: result.warnings.clone(),
            ..ResultDocument::new()
        }
    }

    /// Writes the document as pretty JSON.
    pub fn write(&self, out: &mut dyn Write) -> Result<()> {
        serde_json::to_writer_pretty(&mut *out, self).map_err(|e| crate::error::Error::Io {
            path: "result.json".into(),
            message: format!("write failed: {e}"),
        })?;
        out.write_all(b"\n").map_err(write_error("result.json"))
    }
}

impl Default for ResultDocument<'_> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;
    use serde_json::Value;

    #[test]
    fn visits_round_trip_through_json() {
        let v = visits();
        let doc = ResultDocument {
            visits: Some(&v),
            timings: vec![StageTiming {
                stage: "path".into(),
                seconds: 0.25,
            }],
            ..ResultDocument::new()
        };
        let mut buf = Vec::new();
        doc.write(&mut buf).unwrap();
        let back: Value = serde_json::from_slice(&buf).unwrap();
        assert_eq!(back["schema"], SCHEMA);
        assert_eq!(back["schema_version"], SCHEMA_VERSION);
        assert!(back.get("layers").is_none(), "absent parts are left out");
        let timings: Vec<StageTiming> = serde_json::from_value(back["timings"].clone()).unwrap();
        assert_eq!(timings, doc.timings);
        let visits = back["visits"].as_array().unwrap();
        assert_eq!(visits.len(), v.len());
        for (j, visit) in visits.iter().zip(&v) {
            let p: Point3<f64> = serde_json::from_value(j["position"].clone()).unwrap();
            assert_eq!(p, visit.position);
            assert_eq!(j["kind"], serde_json::to_value(visit.kind).unwrap());
            assert_eq!(j["extrude"], visit.extrude);
            assert_eq!(j["speed"].as_f64(), Some(visit.speed));
        }
    }
}
