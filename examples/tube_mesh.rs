//! Writes an irregular (marching-tetrahedra) two-branch tube of about VERTICES vertices.
//!
//! `cargo run --release --example tube_mesh -- VERTICES OUT.obj|OUT.ply|OUT.stl`

#[path = "support/tubes.rs"]
mod tubes;

use appg::mesh::io::{write_obj, write_ply, write_stl};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(n), Some(out)) = (args.get(1), args.get(2)) else {
        return Err("usage: tube_mesh VERTICES OUT.obj|OUT.ply|OUT.stl".into());
    };
    let mesh = tubes::irregular_tube(n.parse()?)?;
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
