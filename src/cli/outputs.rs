//! Writes every export and picture of a run into one directory.

use appg::export::krl::KrlProgram;
use appg::export::settings::ExportSettings;
use appg::export::{csv, gcode, obj, ply, rapid};
use appg::pipeline::{PipelineOptions, PipelineResult};
use appg::render::{field_picture, lattice_picture, skeleton_picture, Picture};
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

/// Writes everything into `dir` (created if missing); returns what was written, by kind.
pub fn write_all(
    dir: &Path,
    mesh: &Mesh,
    options: &PipelineOptions,
    settings: &ExportSettings,
    r: &PipelineResult,
) -> Result<Vec<(String, Vec<PathBuf>)>> {
    std::fs::create_dir_all(dir).map_err(|e| Error::Io {
        path: dir.display().to_string(),
        message: format!("cannot create the output directory: {e}"),
    })?;
    let visits = &r.path.visits;
    let mut written = Vec::new();
    let doc = r.document(mesh, options);
    written.push((
        "result (JSON)".to_string(),
        vec![write_file(&dir.join("result.json"), |w| doc.write(w))?],
    ));
    let krl = KrlProgram::new(visits, &settings.krl)?;
    written.push(("KUKA KRL".into(), krl.write_dir(dir)?));
    let rapid_path = dir.join(format!("{}.mod", settings.rapid.module));
    written.push((
        "ABB RAPID".into(),
        vec![write_file(&rapid_path, |w| rapid::write(visits, &settings.rapid, w))?],
    ));
    written.push((
        "G-code (5-axis, RTCP)".into(),
        vec![write_file(&dir.join("appg_print.gcode"), |w| {
            gcode::write(visits, &settings.gcode, w)
        })?],
    ));
    written.push((
        "path visits (CSV)".into(),
        vec![write_file(&dir.join("path.csv"), |w| csv::write(visits, w))?],
    ));
    written.push((
        "struts and layers (OBJ, PLY)".into(),
        vec![
            write_file(&dir.join("lattice.obj"), |w| {
                obj::write(visits, Some(&r.layers), Some(&r.graph), w)
            })?,
            write_file(&dir.join("lattice.ply"), |w| ply::write(visits, Some(&r.layers), w))?,
        ],
    ));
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
    Ok(written)
}
