//! Times the heat method on a fine analytic tube and writes the mesh for `bench/heat_compare.py`.
//!
//! `cargo run --release --example bench_heat -- VERTICES OUT_DIR [--intrinsic-delaunay] [--irregular]`
//! builds an open cylinder of radius 10 mm and length 160 mm with about VERTICES vertices, solves
//! the distance from its bottom loop, writes `V.f64 F.u32 source.u32 exact.f64 ours.f64` (raw
//! little-endian) into OUT_DIR and prints one JSON line of figures. With `--intrinsic-delaunay`
//! the solver runs on the intrinsic Delaunay triangulation (for its cost). With `--irregular` the
//! cylinder is the implicit tube straight from marching tetrahedra (`prototype::contoured`:
//! slivers, valences 3 to 10 and more) instead of the regular analytic triangulation; the exact
//! distance from the bottom loop is the height either way.

use appg::heat_method::analytic::{cylinder, mean_relative_error, Analytic};
use appg::heat_method::{HeatOptions, HeatSolver};
use appg::prototype::{contoured, PrototypeOptions, Resolution, Skeleton};
use appg::Mesh;
use nalgebra::Point3;
use std::io::Write;
use std::path::Path;
use std::time::Instant;

const RADIUS: f64 = 10.0;
const LENGTH: f64 = 160.0;
const RESOLVES: usize = 7;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(n), Some(out)) = (args.get(1), args.get(2)) else {
        return Err("usage: bench_heat VERTICES OUT_DIR [--intrinsic-delaunay]".into());
    };
    let intrinsic_delaunay = args.iter().skip(3).any(|a| a == "--intrinsic-delaunay");
    let irregular = args.iter().skip(3).any(|a| a == "--irregular");
    let n: f64 = n.parse()?;
    let out = Path::new(out);
    std::fs::create_dir_all(out)?;
    // Vertices ~ area / (sqrt(3)/2 h^2).
    let h = (std::f64::consts::TAU * RADIUS * LENGTH / (0.75f64.sqrt() * n)).sqrt();
    let tube = if irregular {
        irregular_cylinder(n, h)?
    } else {
        cylinder(RADIUS, LENGTH, h)?
    };
    let mesh = &tube.mesh;
    let rss_mesh = peak_rss_mb();

    let options = HeatOptions {
        intrinsic_delaunay,
        ..HeatOptions::default()
    };
    let start = Instant::now();
    let solver = HeatSolver::new(mesh, &options)?;
    let precompute_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let d = solver.distance(&tube.source)?;
    let solve_s = start.elapsed().as_secs_f64();

    // Re-solves with new source sets: the top loop, and one vertex half way up.
    let top = mesh
        .boundary_loops()
        .iter()
        .find(|l| l.mean_z > 0.5 * LENGTH)
        .ok_or("no top loop")?
        .vertices
        .clone();
    let middle = (0..mesh.n_vertices() as u32)
        .min_by(|&a, &b| {
            (tube.exact[a as usize] - 80.0)
                .abs()
                .total_cmp(&(tube.exact[b as usize] - 80.0).abs())
        })
        .ok_or("empty mesh")?;
    let mut resolve = Vec::new();
    for k in 0..RESOLVES {
        let set = if k % 2 == 0 { top.clone() } else { vec![middle] };
        let start = Instant::now();
        let r = solver.distance(&set)?;
        resolve.push(start.elapsed().as_secs_f64());
        if r.iter().any(|x| !x.is_finite()) {
            return Err("non-finite re-solve".into());
        }
    }
    resolve.sort_by(f64::total_cmp);

    let finite = d.iter().all(|x| x.is_finite());
    let err = mean_relative_error(&d, &tube.exact);
    let max_abs = d
        .iter()
        .zip(&tube.exact)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    write_raw(
        &out.join("V.f64"),
        mesh.positions().iter().flat_map(|p| [p.x, p.y, p.z]),
    )?;
    write_raw_u32(&out.join("F.u32"), mesh.triangles().iter().flatten().copied())?;
    write_raw_u32(&out.join("source.u32"), tube.source.iter().copied())?;
    write_raw(&out.join("exact.f64"), tube.exact.iter().copied())?;
    write_raw(&out.join("ours.f64"), d.iter().copied())?;
    println!(
        "{}",
        serde_json::json!({
            "n_vertices": mesh.n_vertices(),
            "n_triangles": mesh.n_triangles(),
            "h": mesh.mean_edge_length(),
            "time_step": solver.time_step(),
            "time_step_factor_used": solver.time_step() / mesh.mean_edge_length().powi(2),
            "intrinsic_flips": solver.intrinsic_flips(),
            "precompute_s": precompute_s,
            "solve_s": solve_s,
            "resolve_median_s": resolve[RESOLVES / 2],
            "finite": finite,
            "mean_relative_error": err,
            "max_abs_error_mm": max_abs,
            "peak_rss_mb": peak_rss_mb(),
            "peak_rss_after_mesh_mb": rss_mesh,
        })
    );
    Ok(())
}

/// The contoured open cylinder of about `n` vertices (first tried at grid step `h`), its bottom
/// loop as the source and the height as the exact distance.
fn irregular_cylinder(n: f64, h: f64) -> Result<Analytic, Box<dyn std::error::Error>> {
    let mut skeleton = Skeleton::new(Point3::origin(), RADIUS);
    skeleton.add_node(0, Point3::new(0.0, 0.0, LENGTH), RADIUS)?;
    let at = |step: f64| {
        let options = PrototypeOptions {
            resolution: Resolution::EdgeLength(step),
            ..PrototypeOptions::default()
        };
        contoured(&skeleton, &options)
    };
    // The vertex count goes as 1 / step^2: one trial fixes the constant.
    let trial = at(h)?;
    let mesh: Mesh = at(h * (trial.n_vertices() as f64 / n).sqrt())?;
    let source = mesh
        .boundary_loops()
        .iter()
        .find(|l| l.mean_z < 0.5 * LENGTH)
        .ok_or("no bottom loop")?
        .vertices
        .clone();
    let exact = mesh.positions().iter().map(|p| p.z).collect();
    Ok(Analytic { mesh, source, exact })
}

fn write_raw(path: &Path, values: impl Iterator<Item = f64>) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    for v in values {
        w.write_all(&v.to_le_bytes())?;
    }
    w.flush()
}

fn write_raw_u32(path: &Path, values: impl Iterator<Item = u32>) -> std::io::Result<()> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path)?);
    for v in values {
        w.write_all(&v.to_le_bytes())?;
    }
    w.flush()
}

/// Peak resident set size of this process (VmHWM), in MB.
fn peak_rss_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}
