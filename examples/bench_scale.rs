//! Scaling benchmark: the whole pipeline on irregular (marching-tetrahedra) two-branch tubes of
//! 5k to 2M vertices, each size in its own process (so the peak memory is that size's), every
//! stage's wall time, the three pictures, and each stage's growth exponent (the slope of
//! log time against log vertices between consecutive sizes).
//!
//! `cargo run --release --example bench_scale -- [SIZES]` (default 5000,50000,300000,1000000,2000000)

#[path = "support/process.rs"]
mod process;
#[path = "support/tubes.rs"]
mod tubes;

use appg::pipeline::{run, PipelineOptions};
use appg::render::{field_picture, lattice_picture, skeleton_picture, Picture};
use serde_json::{json, Value};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if let (Some("--one"), Some(n)) = (args.get(1).map(String::as_str), args.get(2)) {
        println!("{}", one(n.parse()?)?);
        return Ok(());
    }
    let sizes: Vec<f64> = args
        .get(1)
        .map_or("5000,50000,300000,1000000,2000000", String::as_str)
        .split(',')
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    let exe = std::env::current_exe()?;
    let mut rows: Vec<Value> = Vec::new();
    for n in sizes {
        let out = std::process::Command::new(&exe)
            .args(["--one", &n.to_string()])
            .output()?;
        if !out.status.success() {
            eprintln!("{n}: {}", String::from_utf8_lossy(&out.stderr));
            continue;
        }
        let row: Value = serde_json::from_slice(&out.stdout)?;
        eprintln!("{row}");
        rows.push(row);
    }
    print_table(&rows);
    Ok(())
}

/// One size: the pipeline and the pictures, timed; one JSON object.
fn one(n: f64) -> Result<Value, Box<dyn std::error::Error>> {
    let mesh = tubes::irregular_tube(n)?;
    let built_mb = process::status_mb("VmHWM:");
    let (wall, cpu) = (Instant::now(), process::cpu_seconds());
    let r = run(&mesh, &PipelineOptions::default())?;
    let mut stages: Vec<(String, f64)> = r.timings.iter().map(|t| (t.stage.to_string(), t.seconds)).collect();
    stages.push(("all stages (wall)".into(), wall.elapsed().as_secs_f64()));
    stages.push(("all stages (CPU)".into(), process::cpu_seconds() - cpu));
    let pipeline_mb = process::status_mb("VmHWM:");
    let pictures: [(&str, &dyn Fn() -> appg::Result<Picture>); 3] = [
        ("field picture", &|| field_picture(&mesh, &r.field.values, &r.layers)),
        ("lattice picture", &|| lattice_picture(&r.path.visits)),
        ("skeleton picture", &|| skeleton_picture(&r.layers, &r.graph)),
    ];
    let mut sizes = Vec::new();
    for (name, make) in pictures {
        let t = Instant::now();
        let picture = make()?;
        let (mut png, mut svg) = (Vec::new(), Vec::new());
        picture.write_png(&mut png)?;
        picture.write_svg(&mut svg)?;
        stages.push((format!("{name} (PNG + SVG)"), t.elapsed().as_secs_f64()));
        sizes.push(json!({"picture": name, "png_bytes": png.len(), "svg_bytes": svg.len()}));
    }
    Ok(json!({
        "vertices": mesh.n_vertices(),
        "triangles": mesh.n_triangles(),
        "nodes": r.figures.n_node,
        "stages": stages,
        "pictures": sizes,
        "peak_mb_mesh_built": built_mb,
        "peak_mb_pipeline": pipeline_mb,
        "peak_mb": process::status_mb("VmHWM:"),
    }))
}

fn print_table(rows: &[Value]) {
    let Some(first) = rows.first() else { return };
    let names: Vec<String> = first["stages"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|s| s[0].as_str().map(String::from))
        .collect();
    let n = |r: &Value| r["vertices"].as_f64().unwrap_or(f64::NAN);
    let seconds = |r: &Value, stage: &str| {
        r["stages"]
            .as_array()
            .and_then(|s| s.iter().find(|x| x[0] == stage))
            .and_then(|x| x[1].as_f64())
            .unwrap_or(f64::NAN)
    };
    print!("\n| stage |");
    rows.iter().for_each(|r| print!(" {:.0}k s |", n(r) / 1e3));
    rows.windows(2)
        .for_each(|w| print!(" exp {:.0}k-{:.0}k |", n(&w[0]) / 1e3, n(&w[1]) / 1e3));
    println!("\n|---|{}", "---|".repeat(2 * rows.len() - 1));
    for name in &names {
        print!("| {name} |");
        rows.iter().for_each(|r| print!(" {:.3} |", seconds(r, name)));
        for w in rows.windows(2) {
            let (t0, t1) = (seconds(&w[0], name), seconds(&w[1], name));
            // Below 5 ms the timer measures noise, not growth.
            match t0 > 5e-3 && t1 > 5e-3 {
                true => print!(" {:.2} |", (t1 / t0).ln() / (n(&w[1]) / n(&w[0])).ln()),
                false => print!(" - |"),
            }
        }
        println!();
    }
    for key in ["peak_mb_mesh_built", "peak_mb_pipeline", "peak_mb"] {
        print!("| {key} |");
        rows.iter()
            .for_each(|r| print!(" {:.0} |", r[key].as_f64().unwrap_or(f64::NAN)));
        println!("{}", " |".repeat(rows.len() - 1));
    }
    for r in rows {
        let sizes: Vec<String> = r["pictures"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|p| {
                format!(
                    "{} PNG {:.2} MB / SVG {:.2} MB",
                    p["picture"].as_str().unwrap_or("?"),
                    p["png_bytes"].as_f64().unwrap_or(0.0) / 1e6,
                    p["svg_bytes"].as_f64().unwrap_or(0.0) / 1e6
                )
            })
            .collect();
        println!("{:.0} vertices: {}", n(r), sizes.join("; "));
    }
}
