//! Pipeline benchmark, mesh -> path, every stage timed, and the Table 1 row of the two-branch
//! prototype next to the paper's.
//!
//! `cargo run --release --example bench_pipeline -- [--layer-interval MM] [--node-interval MM]
//!  [--repeat N] [--mesh FILE] [--large EDGE_MM] [--large-node-interval MM]`
//!
//! The first part runs the paper's 700 mm two-branch prototype (best of `--repeat` runs per stage),
//! or with `--mesh FILE` that mesh, read as `appg run` reads it: with `--repeat 1`, the library in
//! the state the command line starts its stages in (building the prototype first warms the
//! process: on a 2-core VM its heat precompute then takes 7.9-8.3 ms, against 8.4-12.8 ms straight
//! after reading the same mesh from a file).
//! `--large` adds the same prototype meshed at EDGE_MM (0.9 gives ~300k vertices) with a lattice of
//! about 100k nodes (strut range scaled with the node interval), and prints each stage's growth
//! against the small run.

use appg::curve_adjust;
use appg::dfs;
use appg::graph_gen;
use appg::heat_method::{FieldKind, FieldOptions, HeatOptions, HeatSolver, LayerSpacing};
use appg::lattice::{Lattice, LatticeOptions};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::path::{Figures, Path, PathOptions};
use appg::prototype::{self, PrototypeOptions, Resolution};
use appg::slicing::{self, SliceOptions};
use appg::Mesh;
use std::time::Instant;

const STAGES: [&str; 10] = [
    "source_sinks",
    "heat_factor",
    "layer_field",
    "slice",
    "graph_gen",
    "dfs",
    "curve_adjust",
    "lattice",
    "path",
    "figures",
];

struct Run {
    seconds: [f64; 10],
    figures: Figures,
    joints_max_mm: f64,
}

/// `scale` shrinks the printable strut range and the offset with the node interval (the path checks
/// the lattice's range), so a fine lattice is the paper's lattice at a smaller size.
fn run(mesh: &Mesh, layer_interval: f64, node_interval: f64, scale: f64) -> appg::Result<Run> {
    let (strut_min, strut_max) = (10.0 * scale, 80.0 * scale);
    let mut seconds = [0.0; 10];
    let mut t = Instant::now();
    let mut lap = |i: usize| {
        seconds[i] = t.elapsed().as_secs_f64();
        t = Instant::now();
    };
    let ends = SourceSinks::select(mesh, &EndsOptions::default())?;
    lap(0);
    let solver = HeatSolver::new(mesh, &HeatOptions::default())?;
    lap(1);
    let spacing = FieldOptions {
        kind: FieldKind::Equalised,
        spacing: LayerSpacing::Interval(layer_interval),
    };
    let field = solver.layer_field(&ends, &spacing)?;
    lap(2);
    let layers = slicing::slice(mesh, &field.values, field.layer_interval, &SliceOptions::default())?;
    lap(3);
    let graph = graph_gen::build(mesh, &field.values, &layers)?;
    lap(4);
    let order = dfs::dfs(&graph, &layers)?;
    lap(5);
    let adjusted = curve_adjust::adjust(&layers, &graph, &order)?;
    lap(6);
    let lattice = Lattice::build(
        &adjusted,
        &graph,
        &order,
        &LatticeOptions {
            node_interval,
            offset: LatticeOptions::default().offset * scale,
            strut_min,
            strut_max,
            ..Default::default()
        },
    )?;
    lap(7);
    let path = Path::build(&lattice, &graph, &adjusted, &PathOptions::default())?;
    lap(8);
    let mut figures = Figures::compute(&lattice, &path, &adjusted);
    lap(9);
    figures.ct_s = seconds.iter().sum();
    let joints_max_mm = lattice
        .joints
        .iter()
        .flat_map(|j| j.children.iter().map(|c| c.1.max_distance))
        .fold(0.0, f64::max);
    Ok(Run {
        seconds,
        figures,
        joints_max_mm,
    })
}

fn best_of(mesh: &Mesh, layer_interval: f64, node_interval: f64, repeat: usize) -> appg::Result<Run> {
    let mut best = run(mesh, layer_interval, node_interval, 1.0)?;
    for _ in 1..repeat {
        let next = run(mesh, layer_interval, node_interval, 1.0)?;
        for (b, n) in best.seconds.iter_mut().zip(next.seconds) {
            *b = b.min(n);
        }
    }
    best.figures.ct_s = best.seconds.iter().sum();
    Ok(best)
}

fn arg(args: &[String], name: &str) -> Option<f64> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

fn print_stages(label: &str, mesh: &Mesh, r: &Run, reference: Option<&Run>) {
    println!(
        "\n{label}: {} vertices, {} nodes, {} struts",
        mesh.n_vertices(),
        r.figures.n_node,
        r.figures.n_strut
    );
    println!("{:<14} {:>11} {:>8}", "stage", "ms", "growth");
    for (i, name) in STAGES.iter().enumerate() {
        let growth = reference.map_or(String::new(), |s| {
            format!("{:.1}x", r.seconds[i] / s.seconds[i].max(1e-9))
        });
        println!("{name:<14} {:>11.3} {growth:>8}", r.seconds[i] * 1e3);
    }
    let growth = reference.map_or(String::new(), |s| format!("{:.1}x", r.figures.ct_s / s.figures.ct_s));
    println!("{:<14} {:>11.3} {growth:>8}", "total", r.figures.ct_s * 1e3);
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let layer_interval = arg(&args, "--layer-interval").unwrap_or(LatticeOptions::PAPER_LAYER_INTERVAL);
    let node_interval = arg(&args, "--node-interval").unwrap_or(LatticeOptions::default().node_interval);
    let repeat = arg(&args, "--repeat").map_or(5, |r| r as usize).max(1);
    let t = Instant::now();
    let file = args.iter().position(|a| a == "--mesh").and_then(|i| args.get(i + 1));
    let (mesh, label) = match file {
        Some(file) => (Mesh::load(file)?, file.as_str()),
        None => (
            prototype::two_branch(&PrototypeOptions::default())?,
            "two-branch 700 mm",
        ),
    };
    println!(
        "{label}: {} in {:.3} s (not part of CT)",
        if file.is_some() { "read" } else { "built" },
        t.elapsed().as_secs_f64()
    );
    let small = best_of(&mesh, layer_interval, node_interval, repeat)?;
    print_stages(label, &mesh, &small, None);
    let f = &small.figures;
    println!(
        "\nTable 1 (layer interval {layer_interval} mm, node interval {node_interval} mm, offset 30 mm, 0.03 m/s)"
    );
    println!(
        "{:<8} {:>9} {:>12} {:>14} {:>8} {:>7} {:>14}",
        "", "CT (s)", "L_path (mm)", "Time_unit (s)", "N_layer", "N_node", "mean L_strut"
    );
    println!(
        "{:<8} {:>9} {:>12} {:>14} {:>8} {:>7} {:>14}",
        "paper", "2.4", "106,739", "50", "31", "2628", "-"
    );
    println!(
        "{:<8} {:>9.4} {:>12.0} {:>14.1} {:>8} {:>7} {:>14.1}",
        "appg", f.ct_s, f.l_path_mm, f.time_unit_s, f.n_layer, f.n_node, f.mean_strut_mm
    );
    println!(
        "levels {}, height {:.1} mm, struts {} (a {}, b {}, c {}, d {}), strut {:.1}..{:.1} mm, travel {:.0} mm in {} moves",
        f.n_level,
        f.height_mm,
        f.n_strut,
        f.struts_per_type.horizontal_zigzag,
        f.struts_per_type.horizontal,
        f.struts_per_type.vertical_zigzag,
        f.struts_per_type.inclined_zigzag,
        f.min_strut_mm,
        f.max_strut_mm,
        f.travel_mm,
        f.n_travel
    );
    println!(
        "max tilt {:.2} deg, max axis step {:.2} deg, joint correspondences <= {:.1} mm, violations {}",
        f.max_tilt_deg, f.max_axis_step_deg, small.joints_max_mm, f.n_violations
    );
    let hist: Vec<String> = f
        .angle_histogram
        .iter()
        .map(|b| format!("{}-{}:{}", b.from_deg, b.to_deg, b.count))
        .collect();
    println!("strut angle to horizontal (deg): {}", hist.join(" "));

    if let Some(edge) = arg(&args, "--large") {
        let large_node = arg(&args, "--large-node-interval").unwrap_or(node_interval / 6.0);
        let large_layer = arg(&args, "--large-layer-interval").unwrap_or(layer_interval / 6.0);
        let t = Instant::now();
        let options = PrototypeOptions {
            resolution: Resolution::EdgeLength(edge),
            ..PrototypeOptions::default()
        };
        let big = prototype::two_branch(&options)?;
        println!(
            "\nlarge mesh ({edge} mm edges) built in {:.1} s (not part of CT)",
            t.elapsed().as_secs_f64()
        );
        let r = run(&big, large_layer, large_node, large_node / node_interval)?;
        print_stages(
            &format!("two-branch, layer {large_layer:.2} mm, node {large_node:.2} mm"),
            &big,
            &r,
            Some(&small),
        );
        println!(
            "size growth: vertices {:.1}x, nodes {:.1}x, violations {}",
            big.n_vertices() as f64 / mesh.n_vertices() as f64,
            r.figures.n_node as f64 / small.figures.n_node as f64,
            r.figures.n_violations
        );
    }
    Ok(())
}
