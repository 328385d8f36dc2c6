//! Printability of the lattice on the three prototypes and the random trees, with default
//! parameters: violations per kind and the strut length range.
//!
//! `cargo run --release --example lattice_printability -- [seeds]`

use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver};
use appg::lattice::{Lattice, LatticeOptions};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::path::{Path, PathOptions, ViolationKind};
use appg::prototype::{self, PrototypeOptions};
use appg::slicing::{self, SliceOptions};
use appg::{curve_adjust, dfs, graph_gen, Mesh, Result};

fn report(mesh: &Mesh) -> Result<String> {
    let interval = LatticeOptions::PAPER_LAYER_INTERVAL;
    let ends = SourceSinks::select(mesh, &EndsOptions::default())?;
    let field =
        HeatSolver::new(mesh, &HeatOptions::default())?.layer_field(&ends, &FieldOptions::equalised(interval))?;
    let sliced = slicing::slice(mesh, &field.values, field.layer_interval, &SliceOptions::default())?;
    let graph = graph_gen::build(mesh, &field.values, &sliced)?;
    let order = dfs::dfs(&graph, &sliced)?;
    let layers = curve_adjust::adjust(&sliced, &graph, &order)?;
    let lattice = Lattice::build(&layers, &graph, &order, &LatticeOptions::default())?;
    let path = Path::build(&lattice, &graph, &layers, &PathOptions::default())?;
    let r = &path.report;
    let short = r.count(|k| matches!(k, ViolationKind::LengthOutOfRange { length_mm, .. } if *length_mm < 10.0));
    let long = r.count(|k| matches!(k, ViolationKind::LengthOutOfRange { length_mm, .. } if *length_mm > 80.0));
    let other = r.violations.len() - short - long;
    let (min, max) = r
        .strut_lengths_mm
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &l| (a.min(l), b.max(l)));
    Ok(format!(
        "{:4} violations ({short} short, {long} long, {other} other); {} branches, {} nodes, struts {min:.1}..{max:.1} mm",
        r.violations.len(),
        graph.branches.len(),
        lattice.nodes.len()
    ))
}

fn main() {
    let seeds: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(12);
    let o = PrototypeOptions::default();
    let named = [
        ("two-branch", prototype::two_branch(&o)),
        ("multi-branch", prototype::multi_branch(&o)),
        ("multi-level", prototype::multi_level(&o)),
    ];
    let mut failing = 0;
    let mut line = |what: &str, mesh: Result<Mesh>| {
        let text = mesh.and_then(|m| report(&m)).unwrap_or_else(|e| format!("error: {e}"));
        if !text.starts_with("   0 ") {
            failing += 1;
        }
        println!("{what:>16}: {text}");
    };
    for (what, mesh) in named {
        line(what, mesh);
    }
    for seed in 0..seeds {
        let mesh = prototype::from_skeleton(&prototype::random_skeleton(seed, 3), &o);
        line(&format!("random tree {seed}"), mesh);
    }
    println!("{failing} of {} not printable", seeds + 3);
}
