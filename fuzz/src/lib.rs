//! Checks shared by the fuzz targets and by the main crate's regression replay
//! (`tests/fuzz_regressions.rs` includes this file).

use appg::mesh::io::{self, PolygonSoup};
use appg::mesh::{SourceSelection, SourceSinks};
use appg::{Mesh, Result};

/// A fuzz target's body.
pub type Target = fn(&[u8]);

/// Every fuzz target by name, as the regression replay runs them.
pub const TARGETS: [(&str, Target); 4] = [
    ("parse_obj", parse_obj),
    ("parse_ply", parse_ply),
    ("parse_stl", parse_stl),
    ("mesh_from_flat", mesh_from_flat),
];

pub fn parse_obj(data: &[u8]) {
    check_soup(io::parse_obj(data, "fuzz.obj"));
}

pub fn parse_ply(data: &[u8]) {
    check_soup(io::parse_ply(data, "fuzz.ply"));
}

pub fn parse_stl(data: &[u8]) {
    check_soup(io::parse_stl(data, "fuzz.stl"));
}

/// Builds a mesh from flat arrays decoded from the bytes (see [`flat_arrays`]).
pub fn mesh_from_flat(data: &[u8]) {
    let (xyz, indices, sizes) = flat_arrays(data);
    check_mesh(Mesh::from_flat(&xyz, &indices, &sizes), &indices, &sizes);
}

/// A parser's result: soup it returns must be index-valid, and building a mesh from it must
/// not panic; a mesh that builds must give back its faces.
pub fn check_soup(result: Result<PolygonSoup>) {
    let Ok((positions, indices, sizes)) = result else {
        return;
    };
    let n = positions.len();
    assert!(
        indices.iter().all(|&v| (v as usize) < n),
        "a parser returned an index out of range"
    );
    assert_eq!(sizes.iter().map(|&s| s as usize).sum::<usize>(), indices.len());
    check_mesh(Mesh::from_faces(positions, &indices, &sizes), &indices, &sizes);
}

/// Flat arrays decoded from bytes so that small meshes with shared vertices are likely:
/// byte 0 sets the vertex count, then 3 bytes per vertex (on a coarse grid, with NaN and
/// infinity among the values), then faces as a size byte followed by that many index bytes
/// (indices may point past the vertices).
pub fn flat_arrays(data: &[u8]) -> (Vec<f64>, Vec<u32>, Vec<u32>) {
    let Some((&head, rest)) = data.split_first() else {
        return Default::default();
    };
    let nv = (head % 32) as usize;
    let (coords, faces) = rest.split_at((3 * nv).min(rest.len()));
    let xyz = coords
        .iter()
        .map(|&b| match b {
            255 => f64::NAN,
            254 => f64::INFINITY,
            253 => 1e300,
            b => (b as f64 - 128.0) / 8.0,
        })
        .collect();
    let (mut indices, mut sizes) = (Vec::new(), Vec::new());
    let mut it = faces.iter();
    while let Some(&s) = it.next() {
        let size = (s % 7) as usize;
        sizes.push(size as u32);
        indices.extend(it.by_ref().take(size).map(|&b| (b as usize % (nv + 2)) as u32));
    }
    (xyz, indices, sizes)
}

/// On success, exercises what later stages read.
fn check_mesh(mesh: Result<Mesh>, indices: &[u32], sizes: &[u32]) {
    let Ok(mesh) = mesh else { return };
    assert_eq!(
        mesh.polygons(),
        (indices.to_vec(), sizes.to_vec()),
        "faces do not come back"
    );
    assert!(!mesh.boundary_loops().is_empty());
    for l in mesh.boundary_loops() {
        assert!(
            l.vertices.len() >= 3
                && l.normal.iter().chain(l.centroid.iter()).all(|c| c.is_finite())
                && l.perimeter.is_finite(),
            "bad loop {l:?}"
        );
    }
    // No degenerate face and no coordinate near f64's limit passes validation.
    let area = mesh.area();
    assert!(area > 0.0 && area.is_finite(), "area {area}");
    assert!(mesh.mean_edge_length() > 0.0);
    let _ = SourceSinks::select(&mesh, &SourceSelection::Auto, None);
}
