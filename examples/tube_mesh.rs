//! Writes an irregular (marching-tetrahedra) two-branch tube of about VERTICES vertices;
//! `--split` then splits every triangle in four at its edge midpoints (about four times the
//! vertices: issue 14's 1.17M-vertex case was a 294k contour split so).
//!
//! `cargo run --release --example tube_mesh -- VERTICES OUT.obj|OUT.ply|OUT.stl [--split]`

#[path = "support/tubes.rs"]
mod tubes;

use appg::mesh::io::{write_obj, write_ply, write_stl};
use appg::Mesh;
use std::collections::HashMap;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(n), Some(out)) = (args.get(1), args.get(2)) else {
        return Err("usage: tube_mesh VERTICES OUT.obj|OUT.ply|OUT.stl [--split]".into());
    };
    let mut mesh = tubes::irregular_tube(n.parse()?)?;
    if args.get(3).map(String::as_str) == Some("--split") {
        mesh = split_in_four(&mesh)?;
    }
    match out.rsplit('.').next() {
        Some("obj") => write_obj(&mesh, out)?,
        Some("ply") => write_ply(&mesh, out)?,
        Some("stl") => write_stl(&mesh, out)?,
        _ => return Err("the output must end in .obj, .ply or .stl".into()),
    }
    println!(
        "{out}: {} vertices, {} triangles, {} openings",
        mesh.n_vertices(),
        mesh.n_triangles(),
        mesh.boundary_loops().len()
    );
    Ok(())
}

/// Every triangle split in four at its edge midpoints (flat: the midpoints stay on the edges).
fn split_in_four(mesh: &Mesh) -> appg::Result<Mesh> {
    let mut positions = mesh.positions().to_vec();
    let mut midpoint: HashMap<(u32, u32), u32> = HashMap::new();
    let mut triangles = Vec::with_capacity(4 * mesh.n_triangles());
    for &[a, b, c] in mesh.triangles() {
        let mut mid = |u: u32, v: u32| {
            *midpoint.entry((u.min(v), u.max(v))).or_insert_with(|| {
                let p = nalgebra::center(&positions[u as usize], &positions[v as usize]);
                positions.push(p);
                (positions.len() - 1) as u32
            })
        };
        let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
        triangles.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    Mesh::from_triangles(positions, &triangles)
}
