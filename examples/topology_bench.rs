//! Times Slicing, GraphGen, DFS/LFS and CurveAdjust on the two-branch prototype at several
//! resolutions, against building the mesh (validation + topology) from the same arrays in the same
//! run: the stages are linear in the mesh size, so their ratio to that reference stays flat.
//!
//! `nice cargo run --release --example topology_bench -- [segments_around_root ...]` (default 48 96 192)

use appg::curve_adjust::adjust;
use appg::dfs::{dfs, lfs};
use appg::graph_gen::{build, TopologyReport};
use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::prototype::{two_branch, PrototypeOptions, Resolution};
use appg::slicing::{slice, SliceOptions};
use appg::Mesh;
use std::time::Instant;

/// Median wall time of `runs` calls (ms).
fn median_ms<T>(runs: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(f());
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<u32> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let resolutions = if args.is_empty() { vec![48, 96, 192] } else { args };
    println!("segments vertices curves  mesh_ms  slice_ms graph_ms  dfs_ms  lfs_ms adjust_ms  total_ms  total/mesh");
    for segments in resolutions {
        let options = PrototypeOptions {
            resolution: Resolution::SegmentsAroundRoot(segments),
            ..PrototypeOptions::default()
        };
        let mesh = two_branch(&options)?;
        let ends = SourceSinks::select(&mesh, &EndsOptions::default())?;
        let field =
            HeatSolver::new(&mesh, &HeatOptions::default())?.layer_field(&ends, &FieldOptions::equalised(20.0))?;
        let f = &field.values;
        let runs = 15;
        let (positions, triangles) = (mesh.positions().to_vec(), mesh.triangles().to_vec());
        let mesh_ms = median_ms(runs, || Mesh::from_triangles(positions.clone(), &triangles));
        let slice_options = SliceOptions::default();
        let layers = slice(&mesh, f, field.layer_interval, &slice_options)?;
        let graph = build(&mesh, f, &layers)?;
        let order = dfs(&graph, &layers)?;
        let slice_ms = median_ms(runs, || slice(&mesh, f, field.layer_interval, &slice_options));
        let graph_ms = median_ms(runs, || build(&mesh, f, &layers));
        let dfs_ms = median_ms(runs, || dfs(&graph, &layers));
        let lfs_ms = median_ms(runs, || lfs(&graph, &layers));
        let adjust_ms = median_ms(runs, || adjust(&layers, &graph, &order));
        let total = slice_ms + graph_ms + dfs_ms + adjust_ms;
        println!(
            "{segments:8} {:8} {:6} {mesh_ms:8.3} {slice_ms:9.3} {graph_ms:8.3} {dfs_ms:7.3} {lfs_ms:7.3} {adjust_ms:9.3} \
             {total:9.3} {:11.2}",
            mesh.n_vertices(),
            layers.curves.len(),
            total / mesh_ms
        );
        let report = TopologyReport::new(&graph);
        println!(
            "         class {:?}, {} branches, {} jumps",
            report.class,
            report.n_branches,
            order.jumps.len()
        );
    }
    Ok(())
}
