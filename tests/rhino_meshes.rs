//! Meshes as Rhino hands them over: triangles stored as quads `A, B, C, C`, unwelded seams
//! (duplicate vertices), and documents in other units than mm.

use appg::mesh::{LengthUnit, Mesh, MeshOptions, MeshWarning};
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions, Resolution};
use nalgebra::Point3;

fn prototype() -> Mesh {
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(24),
        ..PrototypeOptions::default()
    };
    prototype::two_branch(&options).unwrap()
}

/// The mesh's triangles as Rhino's quads `A, B, C, C`.
fn as_rhino_quads(mesh: &Mesh) -> (Vec<u32>, Vec<u32>) {
    let indices = mesh.triangles().iter().flat_map(|&[a, b, c]| [a, b, c, c]).collect();
    (indices, vec![4; mesh.n_triangles()])
}

#[test]
fn triangles_stored_as_quads_a_b_c_c_are_triangles() {
    let mesh = prototype();
    let (indices, sizes) = as_rhino_quads(&mesh);
    let rhino = Mesh::from_faces(mesh.positions().to_vec(), &indices, &sizes).unwrap();
    assert_eq!(rhino.triangles(), mesh.triangles());
    assert_eq!(rhino.n_faces(), mesh.n_triangles());
    assert!(rhino.warnings().is_empty(), "{:?}", rhino.warnings());
}

/// The prototype with a seam: a slit along the trunk where the faces whose centroid lies at x > 0
/// meet the others on the side y > 0, in the middle third of the height; the faces at x > 0 get
/// their own copies of the slit's vertices, as an unwelded Rhino mesh has them.
fn unwelded(mesh: &Mesh) -> (Vec<Point3<f64>>, Vec<u32>, usize) {
    let mut positions = mesh.positions().to_vec();
    let right: Vec<bool> = mesh
        .triangles()
        .iter()
        .map(|t| t.iter().map(|&v| positions[v as usize].x).sum::<f64>() > 0.0)
        .collect();
    let mut sides = vec![[false; 2]; positions.len()];
    for (t, &r) in mesh.triangles().iter().zip(&right) {
        for &v in t {
            sides[v as usize][usize::from(r)] = true;
        }
    }
    let (low, high) = positions
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.z), h.max(p.z)));
    let third = (high - low) / 3.0;
    let on_slit: Vec<bool> = positions
        .iter()
        .zip(&sides)
        .map(|(p, s)| *s == [true, true] && p.y > 0.0 && p.z > low + third && p.z < high - third)
        .collect();
    let mut copy = vec![None; positions.len()];
    let mut indices = Vec::new();
    for (t, &r) in mesh.triangles().iter().zip(&right) {
        for &v in t {
            let v = v as usize;
            if r && on_slit[v] {
                let c = *copy[v].get_or_insert_with(|| {
                    positions.push(positions[v]);
                    positions.len() - 1
                });
                indices.push(c as u32);
            } else {
                indices.push(v as u32);
            }
        }
    }
    let duplicated = copy.iter().flatten().count();
    (positions, indices, duplicated)
}

#[test]
fn an_unwelded_seam_is_welded_with_a_tolerance_and_named_without() {
    let mesh = prototype();
    let (positions, indices, duplicated) = unwelded(&mesh);
    let sizes = vec![3; indices.len() / 3];
    // The seam splits the tube: without a weld the mesh builds (open along the seam), but says why.
    match Mesh::from_faces(positions.clone(), &indices, &sizes) {
        Ok(loose) => {
            let coincident = loose.warnings().iter().find_map(|w| match w {
                MeshWarning::CoincidentVertices { pairs, first } => Some((*pairs, *first)),
                _ => None,
            });
            let (pairs, [a, b]) = coincident.unwrap_or_else(|| {
                panic!(
                    "no coincident warning ({duplicated} duplicated): {:?}",
                    loose.warnings()
                )
            });
            assert!(pairs > 0 && pairs <= duplicated);
            assert_eq!(positions[a as usize], positions[b as usize]);
        }
        Err(e) => panic!("the unwelded mesh should build and warn, got {e}"),
    }
    let welded = Mesh::from_faces_with(
        positions,
        &indices,
        &sizes,
        &MeshOptions {
            weld_tolerance: 1e-6,
            ..MeshOptions::default()
        },
    )
    .unwrap();
    assert_eq!(welded.boundary_loops().len(), mesh.boundary_loops().len());
    assert_eq!(welded.triangles(), mesh.triangles(), "welded back into the original");
    assert!(welded
        .warnings()
        .iter()
        .any(|w| matches!(w, MeshWarning::Welded { count } if *count == duplicated)));
    let e = Mesh::from_faces_with(
        mesh.positions().to_vec(),
        &[0, 1, 2],
        &[3],
        &MeshOptions {
            weld_tolerance: f64::NAN,
            ..MeshOptions::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("weld_tolerance"), "{e}");
}

#[test]
fn a_mesh_in_metres_gives_the_lattice_of_the_same_mesh_in_millimetres() {
    let mm = prototype();
    let metres: Vec<Point3<f64>> = mm.positions().iter().map(|p| p / 1000.0).collect();
    let flat: Vec<u32> = mm.triangles().iter().flatten().copied().collect();
    let in_metres = Mesh::from_faces_with(
        metres,
        &flat,
        &vec![3; mm.n_triangles()],
        &MeshOptions {
            unit: LengthUnit::Metre,
            ..MeshOptions::default()
        },
    )
    .unwrap();
    assert_eq!(in_metres.unit(), LengthUnit::Metre);
    for (a, b) in in_metres.positions().iter().zip(mm.positions()) {
        assert!(
            (a - b).norm() <= 1e-9 * b.coords.norm().max(1.0),
            "converted once, to mm"
        );
    }
    let options = PipelineOptions::default();
    let (a, b) = (
        pipeline::run(&in_metres, &options).unwrap(),
        pipeline::run(&mm, &options).unwrap(),
    );
    assert_eq!(a.lattice.nodes.len(), b.lattice.nodes.len());
    assert_eq!(a.lattice.struts.len(), b.lattice.struts.len());
    let worst = a
        .lattice
        .nodes
        .iter()
        .zip(&b.lattice.nodes)
        .map(|(p, q)| (p.position - q.position).norm())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "the same lattice, nodes within {worst} mm");
    assert_eq!(a.path.report.violations.len(), b.path.report.violations.len());
}
