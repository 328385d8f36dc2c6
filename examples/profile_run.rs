//! `appg run` taken apart: the same load, pipeline, exports and pictures as the CLI (its
//! `outputs::write_all`, in the same order), each timed, with the resident memory after it.
//!
//! `cargo run --release --example profile_run -- MESH OUT_DIR` prints a markdown table: wall and
//! CPU seconds per step, resident MB after the step, peak MB so far, and the bytes written.

#[path = "support/process.rs"]
mod process;

use appg::export::json::{
    layer_point_rows, BulkPlacement, ResultDocument, FIELD_FILE, LAYER_POINTS_FILE, LAYER_POINT_COLUMNS,
};
use appg::export::npy;
use appg::export::settings::ExportSettings;
use appg::export::{ExportFormat, ExportInput};
use appg::options::Vocabulary;
use appg::pipeline::{run, PipelineOptions};
use appg::render::{field_picture, lattice_picture, skeleton_picture, Picture};
use appg::Mesh;
use process::{cpu_seconds, status_mb};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;
use std::time::Instant;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(mesh_path), Some(out)) = (args.get(1), args.get(2)) else {
        return Err("usage: profile_run MESH OUT_DIR".into());
    };
    let dir = Path::new(out);
    std::fs::create_dir_all(dir)?;
    let mut table = Table::default();
    let start = Instant::now();
    let mesh = table.step("load mesh", || Ok(Mesh::load(mesh_path)?))?;
    let options = PipelineOptions::default();
    let settings = ExportSettings::default();
    let r = table.step("pipeline (all stages)", || Ok(run(&mesh, &options)?))?;
    for t in &r.timings {
        println!("  stage {:<28} {:>8.3} s", t.stage, t.seconds);
    }
    let visits = &r.path.visits;
    let file = |name: &str, write: &dyn Fn(&mut dyn Write) -> appg::Result<()>| -> Res<u64> {
        let path = dir.join(name);
        let mut w = BufWriter::new(File::create(&path)?);
        write(&mut w)?;
        w.flush()?;
        Ok(std::fs::metadata(&path)?.len())
    };
    let doc = ResultDocument::of_run(&r, &mesh, &options, BulkPlacement::Companion);
    table.sized("result.json", || file("result.json", &|w| doc.write(w)))?;
    table.sized(FIELD_FILE, || {
        file(FIELD_FILE, &|w| npy::write(&r.field.values, FIELD_FILE, w))
    })?;
    table.sized(LAYER_POINTS_FILE, || {
        let rows = layer_point_rows(&r.layers);
        file(LAYER_POINTS_FILE, &|w| {
            npy::write_rows(&rows, LAYER_POINT_COLUMNS.len(), LAYER_POINTS_FILE, w)
        })
    })?;
    let input = ExportInput {
        path: &r.path,
        layers: Some(&r.layers),
        graph: Some(&r.graph),
        simulation: r.robot.as_ref(),
    };
    for &format in ExportFormat::ALL {
        table.sized(format.title(), || {
            let files = format.files(input, &settings)?;
            let paths = format.write_dir(&files, &settings, dir)?;
            Ok(paths.iter().map(|p| std::fs::metadata(p).map_or(0, |m| m.len())).sum())
        })?;
    }
    let pictures: [(&str, &dyn Fn() -> appg::Result<Picture>); 3] = [
        ("lattice", &|| lattice_picture(visits)),
        ("skeleton", &|| skeleton_picture(&r.layers, &r.graph)),
        ("field", &|| field_picture(&mesh, &r.field.values, &r.layers)),
    ];
    for (name, make) in pictures {
        let picture = table.step(&format!("{name} picture (items)"), || Ok(make()?))?;
        table.sized(&format!("{name}.png"), || {
            file(&format!("{name}.png"), &|w| picture.write_png(w))
        })?;
        table.sized(&format!("{name}.svg"), || {
            file(&format!("{name}.svg"), &|w| picture.write_svg(w))
        })?;
    }
    println!("\n| step | wall s | CPU s | RSS after MB | peak MB | written MB |\n|---|---|---|---|---|---|");
    for row in &table.rows {
        println!(
            "| {} | {:.3} | {:.3} | {:.0} | {:.0} | {} |",
            row.0,
            row.1,
            row.2,
            row.3,
            row.4,
            if row.5 > 0 {
                format!("{:.1}", row.5 as f64 / 1e6)
            } else {
                String::new()
            }
        );
    }
    println!(
        "| total | {:.3} | {:.3} | | {:.0} | {:.1} |",
        start.elapsed().as_secs_f64(),
        table.rows.iter().map(|r| r.2).sum::<f64>(),
        status_mb("VmHWM:"),
        table.rows.iter().map(|r| r.5).sum::<u64>() as f64 / 1e6
    );
    Ok(())
}

/// Rows: step, wall s, CPU s, RSS MB after, peak MB, bytes written.
#[derive(Default)]
struct Table {
    rows: Vec<(String, f64, f64, f64, f64, u64)>,
}

impl Table {
    fn step<T>(&mut self, name: &str, f: impl FnOnce() -> Res<T>) -> Res<T> {
        let (wall, cpu) = (Instant::now(), cpu_seconds());
        let value = f()?;
        self.rows.push((
            name.to_string(),
            wall.elapsed().as_secs_f64(),
            cpu_seconds() - cpu,
            status_mb("VmRSS:"),
            status_mb("VmHWM:"),
            0,
        ));
        Ok(value)
    }

    fn sized(&mut self, name: &str, f: impl FnOnce() -> Res<u64>) -> Res<()> {
        let bytes = self.step(name, f)?;
        if let Some(row) = self.rows.last_mut() {
            row.5 = bytes;
        }
        Ok(())
    }
}
