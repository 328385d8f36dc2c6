//! The heat method on the paper's prototypes: distances agree with the skeleton, and the layer
//! fields have the properties the slicer relies on.

use appg::heat_method::{FieldKind, HeatOptions, HeatSolver};
use appg::mesh::{SourceSelection, SourceSinks};
use appg::prototype::{self, two_branch_skeleton, PrototypeOptions, Resolution};

/// The surface geodesic is shorter than the skeleton's centre line: it cuts the inside of the 25
/// degree bends. On this mesh the exact polyhedral distance (MMP, libigl `exact_geodesic`) averages
/// 721.8 mm over each sink loop against 742.8 mm along the skeleton (-2.8%), and spans 711.9 to
/// 741.4 mm around the loop; our mean is 726.7 mm. So the skeleton bounds the distance from above,
/// within 3.5%, and the mirror-symmetric sinks must agree with each other.
#[test]
fn two_branch_sink_distances_match_the_skeleton() {
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(40),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::two_branch(&options).unwrap();
    let skeleton = two_branch_skeleton(options.height).unwrap();
    let ends = SourceSinks::select(&mesh, &SourceSelection::Auto, None).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
    let d = solver.distance(&ends.source).unwrap();
    let nodes = skeleton.nodes();
    let mut means = Vec::new();
    for sink in &ends.sinks {
        let centroid = sink.iter().fold(nalgebra::Vector3::zeros(), |a, &v| {
            a + mesh.positions()[v as usize].coords
        }) / sink.len() as f64;
        // The leaf this loop closes, and the length of the skeleton path to it.
        let leaf = skeleton
            .leaves()
            .into_iter()
            .min_by(|&a, &b| {
                (nodes[a].position.coords - centroid)
                    .norm()
                    .total_cmp(&(nodes[b].position.coords - centroid).norm())
            })
            .unwrap();
        let mut along = 0.0;
        let mut n = leaf;
        while let Some(p) = nodes[n].parent {
            along += (nodes[n].position - nodes[p].position).norm();
            n = p;
        }
        let values: Vec<f64> = sink.iter().map(|&v| d[v as usize]).collect();
        let mean = values.iter().sum::<f64>() / values.len() as f64;
        let worst = values.iter().map(|x| (x / along - 1.0).abs()).fold(0.0, f64::max);
        println!(
            "leaf {leaf}: skeleton {along:.2} mm, sink mean {mean:.2} mm, worst point {:.3}%",
            100.0 * worst
        );
        assert!(
            mean < along && mean / along > 0.965,
            "leaf {leaf}: mean {mean} vs skeleton {along}"
        );
        assert!(
            worst < 0.05,
            "leaf {leaf}: a sink point is {:.2}% off the skeleton",
            100.0 * worst
        );
        means.push(mean);
    }
    assert!(
        (means[0] / means[1] - 1.0).abs() < 0.005,
        "symmetric sinks differ: {means:?}"
    );
}

#[test]
fn equalised_field_on_the_prototypes_has_iso_sinks_whole_layers_and_no_extra_extrema() {
    let options = PrototypeOptions {
        // At 32 segments the two-branch mesh has a folded vertex (its one-ring lies above it), which
        // every field reports as an interior minimum.
        resolution: Resolution::SegmentsAroundRoot(40),
        ..PrototypeOptions::default()
    };
    for (name, mesh) in [
        ("two-branch", prototype::two_branch(&options).unwrap()),
        ("multi-level", prototype::multi_level(&options).unwrap()),
    ] {
        let ends = SourceSinks::select(&mesh, &SourceSelection::Auto, None).unwrap();
        let solver = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
        let interval = 7.0;
        let f = solver.layer_field(&ends, FieldKind::Equalised, interval).unwrap();
        assert!(f.warnings.is_empty(), "{name}: {:?}", f.warnings);
        for (i, sink) in ends.sinks.iter().enumerate() {
            assert!(
                sink.iter().all(|&v| f.values[v as usize] == f.sink_values[i]),
                "{name}: sink {i} not iso"
            );
            let layers = f.sink_values[i] / interval;
            assert!(
                (layers - layers.round()).abs() < 1e-9,
                "{name}: sink {i} at {layers} layers"
            );
            assert!((f.sink_values[i] - f.sink_distances[i]).abs() <= 0.5 * interval + 1e-9);
        }
        assert!(ends.source.iter().all(|&v| f.values[v as usize] == 0.0));
        println!(
            "{name}: sink layers {:?}, distances {:?}",
            f.sink_layers, f.sink_distances
        );
    }
}
