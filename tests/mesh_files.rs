//! Mesh files as users have them: a Rhino-style OBJ tube with compas_slicer boundary files.

use appg::mesh::{io, EndsOptions, SourceSelection, SourceSinks};
use appg::Mesh;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

#[test]
fn rhino_obj_with_compas_slicer_boundaries() {
    let mesh = Mesh::load(data("tube.obj")).unwrap();
    assert_eq!((mesh.n_vertices(), mesh.n_faces(), mesh.n_triangles()), (60, 48, 96));
    assert_eq!(mesh.topology().genus(), 0);
    let low = io::read_vertex_set_json(data("boundaryLOW.json")).unwrap();
    let high = io::read_vertex_set_json(data("boundaryHIGH.json")).unwrap();
    let chosen = SourceSinks::select(
        &mesh,
        &EndsOptions {
            source: SourceSelection::Vertices(low.clone()),
            sinks: Some(high.clone()),
        },
    )
    .unwrap();
    let auto = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
    // The user's files and the automatic choice agree: base at z = 0, one sink at the top.
    assert_eq!(chosen.source_loop, auto.source_loop);
    assert_eq!(chosen.sink_loops, auto.sink_loops);
    let base = &mesh.boundary_loops()[auto.source_loop.unwrap()];
    assert_eq!(base.mean_z, 0.0);
    let mut base_vertices = base.vertices.clone();
    base_vertices.sort_unstable();
    assert_eq!(base_vertices, low);
}

#[test]
fn written_files_read_back_the_same_mesh() {
    let mesh = Mesh::load(data("tube.obj")).unwrap();
    let dir = std::env::temp_dir().join(format!("appg-mesh-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (obj, ply) = (dir.join("out.obj"), dir.join("out.ply"));
    io::write_obj(&mesh, &obj).unwrap();
    io::write_ply(&mesh, &ply).unwrap();
    for path in [&obj, &ply] {
        let back = Mesh::load(path).unwrap();
        assert_eq!(back.positions(), mesh.positions(), "{}", path.display());
        assert_eq!(back.polygons(), mesh.polygons(), "{}", path.display());
        assert_eq!(back.triangles(), mesh.triangles(), "{}", path.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
