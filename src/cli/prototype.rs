//! `appg prototype`: the paper's three input meshes (Fig. 1), written to a mesh file.

use appg::mesh::io::{write_obj, write_ply, write_stl};
use appg::options::Vocabulary;
use appg::prototype::{Preset, PrototypeOptions, Resolution};
use appg::{Error, Mesh, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// The presets' names on the command line: the library's, written with dashes.
fn preset_names() -> Vec<String> {
    Preset::ALL.iter().map(|p| p.name().replace('_', "-")).collect()
}

fn parse_preset(name: &str) -> std::result::Result<Preset, String> {
    Preset::ALL
        .iter()
        .copied()
        .find(|p| p.name().replace('_', "-") == name)
        .ok_or_else(|| format!("{name:?} is not a prototype: give one of {}", preset_names().join(", ")))
}

#[derive(Args)]
pub struct PrototypeArgs {
    /// two-branch, multi-branch or multi-level.
    #[arg(value_parser = parse_preset)]
    kind: Preset,
    /// Height (mm).
    #[arg(long)]
    height: Option<f64>,
    /// Number of branches of multi-branch (2..=6).
    #[arg(long)]
    branches: Option<usize>,
    /// Target edge length (mm) instead of the default resolution.
    #[arg(long, conflicts_with = "segments")]
    edge_length: Option<f64>,
    /// Number of edges around the root tube instead of the default resolution.
    #[arg(long)]
    segments: Option<u32>,
    /// Output mesh file (.obj, .ply or .stl).
    #[arg(short, long)]
    out: PathBuf,
}

/// The prototype options the flags ask for (the defaults otherwise).
fn options(args: &PrototypeArgs) -> PrototypeOptions {
    let defaults = PrototypeOptions::default();
    let resolution = match (args.edge_length, args.segments) {
        (Some(e), _) => Resolution::EdgeLength(e),
        (None, Some(n)) => Resolution::SegmentsAroundRoot(n),
        (None, None) => defaults.resolution,
    };
    PrototypeOptions {
        height: args.height.unwrap_or(defaults.height),
        branch_count: args.branches.unwrap_or(defaults.branch_count),
        resolution,
        ..defaults
    }
}

/// Writes `mesh` in the format its extension names.
pub fn write_mesh(mesh: &Mesh, path: &Path) -> Result<()> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("obj") => write_obj(mesh, path),
        Some("ply") => write_ply(mesh, path),
        Some("stl") => write_stl(mesh, path),
        _ => Err(Error::InvalidArgument(format!(
            "{}: unknown mesh file type; use .obj, .ply or .stl",
            path.display()
        ))),
    }
}

pub fn run(args: &PrototypeArgs) -> Result<()> {
    let mesh = args.kind.build(&options(args), &appg::monitor::Monitor::none())?;
    write_mesh(&mesh, &args.out)?;
    println!(
        "{}: {} vertices, {} triangles, {} boundary loops",
        args.out.display(),
        mesh.n_vertices(),
        mesh.n_triangles(),
        mesh.boundary_loops().len()
    );
    Ok(())
}
