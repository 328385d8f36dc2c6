//! Builds many random skeletons at several resolutions and reports every failure.
//!
//! `cargo run --release --example random_stress -- <seeds> <edge_mm>...`

use appg::prototype::{self, PrototypeOptions, Resolution};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(200);
    let edges: Vec<f64> = args.iter().skip(1).filter_map(|s| s.parse().ok()).collect();
    let edges = if edges.is_empty() { vec![15.0, 8.0] } else { edges };
    for edge in edges {
        let options = PrototypeOptions {
            resolution: Resolution::EdgeLength(edge),
            ..PrototypeOptions::default()
        };
        let (mut ok, mut nodes, mut leaves) = (0, 0, 0);
        for seed in 0..seeds {
            let k = prototype::random_skeleton(seed, 3);
            nodes += k.nodes().len();
            leaves += k.leaves().len();
            match prototype::from_skeleton(&k, &options) {
                Ok(m) if m.boundary_loops().len() == k.leaves().len() + 1 && m.topology().genus() == 0 => ok += 1,
                Ok(m) => println!(
                    "seed {seed}: {} loops, genus {}",
                    m.boundary_loops().len(),
                    m.topology().genus()
                ),
                Err(e) => println!("seed {seed}: {e}"),
            }
        }
        println!(
            "edge {edge} mm: {ok}/{seeds} valid; mean {:.1} nodes, {:.1} sinks per skeleton",
            nodes as f64 / seeds as f64,
            leaves as f64 / seeds as f64
        );
    }
}
