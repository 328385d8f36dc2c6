//! Writes every export and picture of a run into one directory.

use appg::export::json::{
    layer_point_rows, BulkPlacement, ResultDocument, FIELD_FILE, LAYER_POINTS_FILE, LAYER_POINT_COLUMNS,
};
use appg::export::npy;
use appg::export::settings::ExportSettings;
use appg::export::{ExportFormat, ExportInput};
use appg::options::Vocabulary;
use appg::pipeline::{PipelineOptions, PipelineResult};
use appg::render::{
    cell_picture, field_picture, lattice_picture, robot_picture, skeleton_picture, structure_picture, Picture,
};
use appg::structure::Analysis;
use appg::{Error, Mesh, Result};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Creates `path` and hands a buffered writer to `write`.
fn write_file(path: &Path, write: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<PathBuf> {
    let io_err = |e: std::io::Error| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let mut out = BufWriter::new(File::create(path).map_err(io_err)?);
    write(&mut out)?;
    out.flush().map_err(io_err)?;
    Ok(path.to_path_buf())
}

fn pictures(dir: &Path, name: &str, picture: &Picture) -> Result<[PathBuf; 2]> {
    Ok([
        write_file(&dir.join(format!("{name}.png")), |w| picture.write_png(w))?,
        write_file(&dir.join(format!("{name}.svg")), |w| picture.write_svg(w))?,
    ])
}

/// Writes everything into `dir` (created if missing), the bulk (field, layer points) inline in
/// result.json or next to it; returns what was written, by kind.
pub fn write_all(
    dir: &Path,
    mesh: &Mesh,
    options: &PipelineOptions,
    settings: &ExportSettings,
    r: &PipelineResult,
    bulk: BulkPlacement,
) -> Result<Vec<(String, Vec<PathBuf>)>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::Io {
        path: dir.display().to_string(),
        message: format!("cannot create the output directory: {e}"),
    })?;
    let visits = &r.path.visits;
    let mut written = Vec::new();
    let doc = ResultDocument::of_run(r, mesh, options, bulk);
    let mut files = vec![write_file(&dir.join("result.json"), |w| doc.write(w))?];
    if bulk == BulkPlacement::Companion {
        files.push(write_file(&dir.join(FIELD_FILE), |w| {
            npy::write(&r.field.values, FIELD_FILE, w)
        })?);
        files.push(write_file(&dir.join(LAYER_POINTS_FILE), |w| {
            npy::write_rows(
                &layer_point_rows(&r.layers),
                LAYER_POINT_COLUMNS.len(),
                LAYER_POINTS_FILE,
                w,
            )
        })?);
    }
    written.push(("result (JSON; the field and layer points as .npy)".to_string(), files));
    let input = ExportInput {
        path: &r.path,
        layers: Some(&r.layers),
        graph: Some(&r.graph),
        simulation: r.robot.as_ref(),
    };
    for &format in ExportFormat::ALL {
        let files = format.files(input, settings)?;
        written.push((format.title().to_string(), format.write_dir(&files, settings, dir)?));
    }
    written.push((
        "lattice picture (Fig. 12)".into(),
        pictures(dir, "lattice", &lattice_picture(visits)?)?.to_vec(),
    ));
    written.push((
        "skeleton picture (Fig. 5)".into(),
        pictures(dir, "skeleton", &skeleton_picture(&r.layers, &r.graph)?)?.to_vec(),
    ));
    written.push((
        "field picture (Fig. 4)".into(),
        pictures(dir, "field", &field_picture(mesh, &r.field.values, &r.layers)?)?.to_vec(),
    ));
    if let (Some(sim), Some(robot)) = (&r.robot, &options.robot) {
        let picture = robot_picture(sim, &robot.arm, robot.margins.limit_deg)?;
        written.push(("robot picture".into(), pictures(dir, "robot", &picture)?.to_vec()));
        let picture = cell_picture(sim, &r.path, robot)?;
        written.push(("robot cell picture".into(), pictures(dir, "cell", &picture)?.to_vec()));
    }
    if let (Some(report), Some(structure)) = (&r.structure, &options.structure) {
        if let Some(&worst) = report.worst.first() {
            // The worst state solved once more, alone, for the displacement of every node.
            let (_, u) = Analysis::new(&r.lattice, structure)?.displacements(report.states[worst].struts)?;
            let picture = structure_picture(&r.lattice, report, &u)?;
            written.push((
                "structure picture".into(),
                pictures(dir, "structure", &picture)?.to_vec(),
            ));
        }
    }
    Ok(written)
}
