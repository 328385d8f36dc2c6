//! Prints vertex counts, triangle quality and generation time of the three prototypes at several
//! resolutions (target edge lengths in mm, default: 9.16 = 48 segments around the root).
//!
//! `cargo run --release --example prototype_figures -- [edge_mm ...]`

use appg::mesh::{EndsOptions, SourceSinks};
use appg::prototype::{self, quality::TriangleQuality, PrototypeOptions, Resolution};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let edges: Vec<f64> = std::env::args().skip(1).map(|a| a.parse()).collect::<Result<_, _>>()?;
    let resolutions: Vec<Resolution> = if edges.is_empty() {
        vec![Resolution::SegmentsAroundRoot(48)]
    } else {
        edges.into_iter().map(Resolution::EdgeLength).collect()
    };
    println!(
        "prototype     edge_mm  vertices triangles  time_s  min_angle mean_min_angle <20deg  max_aspect non_delaunay sinks genus"
    );
    for resolution in resolutions {
        let options = PrototypeOptions {
            resolution,
            ..PrototypeOptions::default()
        };
        type Builder = fn(&PrototypeOptions) -> appg::Result<appg::Mesh>;
        let builders: [(&str, Builder); 3] = [
            ("two_branch", prototype::two_branch),
            ("multi_branch", prototype::multi_branch),
            ("multi_level", prototype::multi_level),
        ];
        for (name, build) in builders {
            let start = Instant::now();
            let mesh = build(&options)?;
            let seconds = start.elapsed().as_secs_f64();
            let q = TriangleQuality::of(&mesh);
            let ss = SourceSinks::select(&mesh, &EndsOptions::default())?;
            println!(
                "{name:<13} {:>7.3} {:>9} {:>9} {:>7.2} {:>10.1} {:>14.1} {:>6.3} {:>11.2} {:>12} {:>5} {:>5}",
                mesh.mean_edge_length(),
                mesh.n_vertices(),
                mesh.n_triangles(),
                seconds,
                q.min_angle_deg,
                q.mean_min_angle_deg,
                q.below_20_deg,
                q.max_aspect_ratio,
                q.non_delaunay_edges,
                ss.sinks.len(),
                mesh.topology().genus()
            );
        }
    }
    Ok(())
}
