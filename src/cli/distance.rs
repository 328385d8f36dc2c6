//! `appg distance`: the heat method alone, for benchmarking against other implementations.

use appg::heat_method::{timed_distance, HeatOptions};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::{Error, Mesh, Result};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Args)]
pub struct DistanceArgs {
    /// Mesh file (.obj, .ply, .stl).
    mesh: PathBuf,
    /// Source vertices: a JSON list file, or auto (the lowest boundary loop).
    #[arg(long, default_value = "auto")]
    sources: String,
    /// Output file: one distance per vertex per line.
    #[arg(short, long)]
    out: PathBuf,
}

pub fn run(args: &DistanceArgs, heat: &HeatOptions) -> Result<()> {
    let mesh = Mesh::load(&args.mesh)?;
    let sources = if args.sources == "auto" {
        SourceSinks::select(&mesh, &EndsOptions::default())?.source
    } else {
        appg::mesh::io::read_vertex_set_json(&args.sources)?
    };
    let d = timed_distance(&mesh, &sources, heat)?;
    let io_err = |e: std::io::Error| Error::Io {
        path: args.out.display().to_string(),
        message: e.to_string(),
    };
    let mut text = String::with_capacity(d.distance.len() * 20);
    for v in &d.distance {
        text += &format!("{v}\n");
    }
    std::fs::File::create(&args.out)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(io_err)?;
    println!(
        "{}",
        serde_json::json!({
            "n_vertices": mesh.n_vertices(),
            "n_sources": sources.len(),
            "precompute_s": d.precompute_s,
            "solve_s": d.solve_s,
            "time_step": d.time_step,
            "intrinsic_flips": d.intrinsic_flips,
        })
    );
    Ok(())
}
