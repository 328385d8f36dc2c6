//! The whole pipeline in one call, for hosts that want one step.

use super::args::{self, input, output, put_handle};
use super::error::{appg_error, guard};
use super::mesh::appg_mesh;
use super::monitor::{self, appg_monitor};
use super::origin::Origin;
use super::path::{appg_path, Checks};
use super::status::appg_status;
use crate::pipeline::{self, PipelineOptions};
use libc::c_char;

/// Runs the whole pipeline on `mesh` (source/sinks, heat method, slicing, graph, order, curve
/// adjust, lattice, path) for hosts that want one step. `options_json` is a JSON object of the
/// stages' options, nested by stage as docs/options.md lists them (fields missing take their
/// defaults, unknown ones are INVALID_ARGUMENT; e.g. `{"field": {"spacing": {"interval": 15}}}`
/// or `{"lattice": {"strut_min": 14}, "heat": {"intrinsic_delaunay": true}}`), or NULL for all
/// defaults. `{"robot": {}, "structure": {}}` also runs the robot cell and structure checks
/// after the path; `appg_path_checks_json` returns their reports. `monitor` (may be NULL) receives each stage's start and the fractions of the long
/// stages, with the stage's index in the pipeline; its cancel token stops the run within the
/// running stage (the longest step that cannot be interrupted is one Cholesky factorisation,
/// about 1 s at 300k vertices).
///
/// Ownership: on success `*out` is the path; free it with `appg_path_free`; on failure `*out` is
/// NULL. Thread-safe: several threads may run pipelines on one mesh at once, with bit-identical
/// results.
#[no_mangle]
pub unsafe extern "C" fn appg_pipeline_run(
    mesh: *const appg_mesh,
    options_json: *const c_char,
    monitor: *const appg_monitor,
    out: *mut *mut appg_path,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let mesh = input(mesh, "mesh")?;
        let options = if options_json.is_null() {
            PipelineOptions::default()
        } else {
            PipelineOptions::from_json(args::string(options_json, "options_json")?)?
        };
        let result = monitor::pipeline(monitor, |report, cancel| {
            pipeline::run_monitored(&mesh.mesh, &options, report, cancel)
        })?;
        put_handle(
            out,
            appg_path {
                path: result.path,
                figures: result.figures,
                checks: Checks {
                    robot: result.robot,
                    structure: result.structure,
                },
                origin: Origin::on(&mesh.origin),
            },
        );
        Ok(())
    })
}
