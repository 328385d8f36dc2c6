//! The prototype meshes: the paper's three inputs and random skeletons build into open, manifold,
//! genus-0 tubes whose boundary loops lie where the skeleton says.

use appg::mesh::{EndsOptions, SourceSinks};
use appg::prototype::{self, PrototypeOptions, Resolution, Skeleton, TubeEnd};
use appg::Mesh;

/// Checks topology and that every skeleton end has its own boundary loop in the right place.
fn check_against_skeleton(mesh: &Mesh, skeleton: &Skeleton, what: &str) {
    assert_eq!(mesh.topology().genus(), 0, "{what}: genus");
    let ends = skeleton.ends();
    let loops = mesh.boundary_loops();
    assert_eq!(loops.len(), ends.len(), "{what}: one boundary loop per tube end");
    let ss = SourceSinks::select(mesh, &EndsOptions::default()).unwrap();
    assert_eq!(ss.sinks.len(), ends.len() - 1, "{what}: sinks");
    let source = &loops[ss.source_loop.unwrap()];
    assert!(
        source.mean_z.abs() < 1e-9,
        "{what}: source at z = 0, got {}",
        source.mean_z
    );
    assert!(
        source.normal.z < -0.9999,
        "{what}: source faces down: {:?}",
        source.normal
    );
    let edge = mesh.mean_edge_length();
    for end in &ends {
        let l = nearest_loop(mesh, end);
        let off = (l.centroid - end.center).norm();
        assert!(
            off < 0.02 * end.radius,
            "{what}: loop of node {} is {off} mm off its end point",
            end.node
        );
        assert!(
            l.normal.dot(&end.direction) > 0.9999,
            "{what}: loop normal {:?} vs {:?}",
            l.normal,
            end.direction
        );
        assert!(
            l.max_plane_deviation < 1e-9 * end.radius.max(1.0),
            "{what}: loop not planar: {}",
            l.max_plane_deviation
        );
        let radius = l.perimeter / std::f64::consts::TAU;
        // A polygon inscribed in the circle is a little shorter: allow the chord deficit of the edge length.
        let chord = (edge / end.radius).powi(2) / 24.0 + 0.01;
        assert!(
            (radius / end.radius - 1.0).abs() < chord,
            "{what}: loop radius {radius} vs skeleton {} at node {}",
            end.radius,
            end.node
        );
    }
    // Outward orientation: the signed volume enclosed together with the planar caps is positive.
    assert!(signed_volume_with_caps(mesh) > 0.0, "{what}: faces point inward");
}

fn nearest_loop<'a>(mesh: &'a Mesh, end: &TubeEnd) -> &'a appg::mesh::BoundaryLoop {
    mesh.boundary_loops()
        .iter()
        .min_by(|a, b| {
            (a.centroid - end.center)
                .norm()
                .total_cmp(&(b.centroid - end.center).norm())
        })
        .unwrap()
}

/// Volume by the divergence theorem; each opening is closed by a fan from its centroid.
fn signed_volume_with_caps(mesh: &Mesh) -> f64 {
    let p = mesh.positions();
    let mut v = 0.0;
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|i| p[i as usize].coords);
        v += a.dot(&b.cross(&c)) / 6.0;
    }
    for l in mesh.boundary_loops() {
        let m = l.vertices.len();
        for i in 0..m {
            // The boundary runs along the faces' orientation; the cap runs against it.
            let (a, b) = (
                p[l.vertices[(i + 1) % m] as usize].coords,
                p[l.vertices[i] as usize].coords,
            );
            v += l.centroid.coords.dot(&a.cross(&b)) / 6.0;
        }
    }
    v
}

#[test]
fn two_branch_has_one_source_two_sinks() {
    let o = PrototypeOptions::default();
    let m = prototype::two_branch(&o).unwrap();
    check_against_skeleton(&m, &prototype::two_branch_skeleton(700.0).unwrap(), "two_branch");
    assert_eq!(m.boundary_loops().len(), 3);
    let (lo, hi) = m.bounding_box();
    assert!(lo.z.abs() < 1e-9 && hi.z > 700.0 && hi.z < 760.0, "height: {lo} {hi}");
}

#[test]
fn multi_branch_has_three_or_four_sinks() {
    for count in [3, 4] {
        let o = PrototypeOptions {
            branch_count: count,
            ..PrototypeOptions::default()
        };
        let m = prototype::multi_branch(&o).unwrap();
        check_against_skeleton(
            &m,
            &prototype::multi_branch_skeleton(700.0, count).unwrap(),
            "multi_branch",
        );
        assert_eq!(m.boundary_loops().len(), count + 1);
    }
}

#[test]
fn multi_level_has_three_sinks() {
    let o = PrototypeOptions::default();
    let m = prototype::multi_level(&o).unwrap();
    check_against_skeleton(&m, &prototype::multi_level_skeleton(700.0).unwrap(), "multi_level");
    assert_eq!(m.boundary_loops().len(), 4);
}

#[test]
fn random_skeletons_build_valid_meshes() {
    let o = PrototypeOptions {
        resolution: Resolution::EdgeLength(12.0),
        ..PrototypeOptions::default()
    };
    for seed in 0..50u64 {
        let k = prototype::random_skeleton(seed, 3);
        let m = prototype::from_skeleton(&k, &o).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        check_against_skeleton(&m, &k, &format!("seed {seed}"));
    }
}

#[test]
fn same_input_gives_bit_identical_mesh() {
    let o = PrototypeOptions::default();
    let (a, b) = (prototype::multi_level(&o).unwrap(), prototype::multi_level(&o).unwrap());
    assert_eq!(a.triangles(), b.triangles());
    let bits = |m: &Mesh| {
        m.positions()
            .iter()
            .flat_map(|p| p.iter().map(|x| x.to_bits()))
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    let k = prototype::random_skeleton(99, 3);
    assert_eq!(k, prototype::random_skeleton(99, 3));
}

#[test]
fn resolution_controls_vertex_count() {
    let coarse = prototype::two_branch(&PrototypeOptions {
        resolution: Resolution::EdgeLength(16.0),
        ..PrototypeOptions::default()
    })
    .unwrap();
    let fine = prototype::two_branch(&PrototypeOptions {
        resolution: Resolution::EdgeLength(8.0),
        ..PrototypeOptions::default()
    })
    .unwrap();
    let ratio = fine.n_vertices() as f64 / coarse.n_vertices() as f64;
    assert!(
        (3.0..5.0).contains(&ratio),
        "halving the edge length should give ~4x vertices, got {ratio}"
    );
    assert!(
        (coarse.mean_edge_length() / 16.0 - 1.0).abs() < 0.2,
        "{}",
        coarse.mean_edge_length()
    );
}

#[test]
fn prototypes_round_trip_through_obj() {
    let dir = std::env::temp_dir().join(format!("appg-prototypes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let o = PrototypeOptions::default();
    let cases = [
        ("two_branch", prototype::two_branch(&o).unwrap(), 2),
        ("multi_branch", prototype::multi_branch(&o).unwrap(), 3),
        ("multi_level", prototype::multi_level(&o).unwrap(), 3),
    ];
    for (name, mesh, sinks) in cases {
        let path = dir.join(format!("{name}.obj"));
        appg::mesh::io::write_obj(&mesh, &path).unwrap();
        let back = Mesh::load(&path).unwrap();
        assert_eq!(back.n_vertices(), mesh.n_vertices(), "{name}");
        assert_eq!(back.triangles(), mesh.triangles(), "{name}");
        // Full-precision coordinates: the same positions, bit for bit.
        assert_eq!(back.positions(), mesh.positions(), "{name}");
        assert_eq!(back.topology().genus(), 0, "{name}");
        let ss = SourceSinks::select(&back, &EndsOptions::default()).unwrap();
        assert_eq!(ss.sinks.len(), sinks, "{name}");
        assert!(ss.warnings.is_empty(), "{name}: {:?}", ss.warnings);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
