//! Mesh reader speed: an irregular tube of about VERTICES vertices written as OBJ, binary PLY and
//! binary STL, then each file parsed from memory (`parse_*`: the reader alone) and loaded from disk
//! (`Mesh::load`: read, parse, build and check the mesh). Best of REPEAT runs, CPU and wall time.
//!
//! `cargo run --release --example bench_read -- [VERTICES] [REPEAT] [DIR]` (default 1170000, 3,
//! target/read-bench)

#[path = "support/process.rs"]
mod process;
#[path = "support/tubes.rs"]
mod tubes;

use appg::mesh::io::{parse_obj, parse_ply, parse_stl, write_obj, write_ply_binary, write_stl};
use appg::Mesh;
use process::cpu_seconds;
use std::path::Path;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let n: f64 = args.get(1).map_or(Ok(1_170_000.0), |s| s.parse())?;
    let repeat: usize = args.get(2).map_or(Ok(3), |s| s.parse())?;
    let dir = Path::new(args.get(3).map_or("target/read-bench", String::as_str)).to_path_buf();
    std::fs::create_dir_all(&dir)?;
    let mesh = tubes::irregular_tube(n)?;
    println!(
        "irregular tube: {} vertices, {} triangles",
        mesh.n_vertices(),
        mesh.n_triangles()
    );
    println!("| file | MB | parse CPU s | parse wall s | parse MB/s | load (parse + mesh) wall s |\n|---|---|---|---|---|---|");
    type Parse = fn(&[u8], &str) -> appg::Result<appg::mesh::io::PolygonSoup>;
    let formats: [(&str, Parse); 3] = [
        ("tube.obj", parse_obj),
        ("tube.ply", parse_ply),
        ("tube.stl", parse_stl),
    ];
    for (name, parse) in formats {
        let path = dir.join(name);
        match name {
            "tube.obj" => write_obj(&mesh, &path)?,
            "tube.ply" => write_ply_binary(&mesh, &path)?,
            _ => write_stl(&mesh, &path)?,
        }
        let data = std::fs::read(&path)?;
        let (mut cpu, mut wall, mut load) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for _ in 0..repeat {
            let (c, w) = (cpu_seconds(), Instant::now());
            let soup = parse(&data, name)?;
            wall = wall.min(w.elapsed().as_secs_f64());
            cpu = cpu.min(cpu_seconds() - c);
            if soup.0.len() < mesh.n_vertices() / 2 {
                return Err(format!("{name}: only {} vertices read", soup.0.len()).into());
            }
            drop(soup);
            let w = Instant::now();
            let loaded = Mesh::load(&path)?;
            load = load.min(w.elapsed().as_secs_f64());
            if loaded.n_triangles() != mesh.n_triangles() {
                return Err(format!("{name}: {} triangles loaded", loaded.n_triangles()).into());
            }
        }
        let mb = data.len() as f64 / 1e6;
        println!(
            "| {name} | {mb:.1} | {cpu:.3} | {wall:.3} | {:.0} | {load:.3} |",
            mb / wall
        );
    }
    Ok(())
}
