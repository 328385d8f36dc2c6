//! The heat method on the paper's prototypes: distances agree with a reference geodesic and with
//! the skeleton, and the layer fields have the properties the slicer relies on.

use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::prototype::{self, two_branch_skeleton, PrototypeOptions, Resolution, Skeleton};

#[path = "support/steiner.rs"]
mod steiner;

/// Points per edge of the reference geodesic's graph, and of a coarser graph that shows it has
/// converged: the worst sink point moves 0.41 / 0.11% from k = 4 / 8 to 16, and 0.04% from 16 to 32.
/// At 32 the reference lies 0.010 to 0.015% above MMP at every sink point.
const COARSE_POINTS_PER_EDGE: usize = 16;
const REFERENCE_POINTS_PER_EDGE: usize = 32;

/// Two separate claims. The heat distance is the surface geodesic: at every sink-loop point it is
/// within 1% of a reference geodesic (Dijkstra on a Steiner-point graph, an upper bound of the exact
/// polyhedral distance) whose own convergence is checked. And the surface geodesic is shorter than the
/// skeleton's centre line because it cuts the inside of the 25 degree bends: the reference lies below
/// the skeleton length at every sink point, its mean within 3.5%, so no correct distance is within 1%
/// of the skeleton everywhere on this fat tube. For the record, the exact distance (MMP, libigl
/// `exact_geodesic`) averages 721.8 mm over each sink loop against 742.8 mm along the skeleton (-2.8%)
/// and spans 712.0 to 740.7 mm around the loop.
#[test]
fn two_branch_sink_distances_match_the_geodesic_and_the_skeleton() {
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(40),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::two_branch(&options).unwrap();
    let skeleton = two_branch_skeleton(options.height).unwrap();
    let ends = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
    let heat = solver.distance(&ends.source).unwrap();
    let coarse = steiner::SteinerGraph::new(&mesh, COARSE_POINTS_PER_EDGE).distance(&ends.source);
    let reference = steiner::SteinerGraph::new(&mesh, REFERENCE_POINTS_PER_EDGE).distance(&ends.source);
    let nodes = skeleton.nodes();
    let mut means = Vec::new();
    for sink in &ends.sinks {
        let at = |field: &[f64]| -> Vec<f64> { sink.iter().map(|&v| field[v as usize]).collect() };
        let (heat, coarse, reference) = (at(&heat), at(&coarse), at(&reference));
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

        let heat_error = worst_relative_difference(&heat, &reference);
        let reference_change = worst_relative_difference(&coarse, &reference);
        let (mean, ..) = spread(&heat);
        let off_skeleton = heat.iter().map(|x| (x / along - 1.0).abs()).fold(0.0, f64::max);
        let (reference_mean, reference_min, reference_max) = spread(&reference);
        println!(
            "leaf {leaf}: skeleton {along:.2} mm; heat mean {mean:.2} mm, worst point {:.3}% off the \
             reference; reference (k = {REFERENCE_POINTS_PER_EDGE}) mean {reference_mean:.2}, min \
             {reference_min:.2}, max {reference_max:.2} mm, worst point {:.3}% off k = \
             {COARSE_POINTS_PER_EDGE}",
            100.0 * heat_error,
            100.0 * reference_change
        );
        assert!(
            heat_error < 0.01,
            "leaf {leaf}: a sink point is {:.2}% off the reference geodesic",
            100.0 * heat_error
        );
        assert!(
            reference_change < 0.001,
            "leaf {leaf}: the reference has not converged, a sink point moves {:.3}%",
            100.0 * reference_change
        );
        // An upper bound of the exact distance below the skeleton: the shortcut is the geometry's.
        assert!(
            reference_max < along,
            "leaf {leaf}: reference {reference_max} above skeleton {along}"
        );
        assert!(
            off_skeleton < 0.05,
            "leaf {leaf}: a sink point is {:.2}% off the skeleton",
            100.0 * off_skeleton
        );
        for (name, value) in [("heat", mean), ("reference", reference_mean)] {
            assert!(
                value < along && value / along > 0.965,
                "leaf {leaf}: {name} mean {value} vs skeleton {along}"
            );
        }
        means.push(mean);
    }
    assert!(
        (means[0] / means[1] - 1.0).abs() < 0.005,
        "symmetric sinks differ: {means:?}"
    );
}

/// The same two-branch skeleton with radii a fifth of the prototype's: the bends' shortcut (about
/// the radius times the bend angle) shrinks with the radius, and every sink point lies within 1% of
/// the skeleton length. (A loop source lets every geodesic take the inside of the bend and wind
/// round to its end point almost for free, so the sink loop stays an isoline, below the skeleton by
/// about r * theta: 0.7% here, 2.8% on the prototype.)
#[test]
fn slender_two_branch_sinks_are_within_one_percent_of_the_skeleton() {
    let scale = 0.2;
    let full = two_branch_skeleton(700.0).unwrap();
    let nodes = full.nodes();
    let mut slender = Skeleton::new(nodes[0].position, scale * nodes[0].radius);
    for node in &nodes[1..] {
        slender
            .add_node(node.parent.unwrap(), node.position, scale * node.radius)
            .unwrap();
    }
    let options = PrototypeOptions {
        resolution: Resolution::EdgeLength(2.5),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::from_skeleton(&slender, &options).unwrap();
    let ends = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
    let d = HeatSolver::new(&mesh, &HeatOptions::default())
        .unwrap()
        .distance(&ends.source)
        .unwrap();
    assert_eq!(ends.sinks.len(), 2);
    for leaf in slender.leaves() {
        let mut along = 0.0;
        let mut n = leaf;
        while let Some(p) = nodes[n].parent {
            along += (nodes[n].position - nodes[p].position).norm();
            n = p;
        }
        let sink = ends
            .sinks
            .iter()
            .find(|s| {
                (mesh.positions()[s[0] as usize] - nodes[leaf].position).norm() < 2.0 * nodes[leaf].radius * scale
            })
            .expect("a sink loop at every leaf");
        let values: Vec<f64> = sink.iter().map(|&v| d[v as usize]).collect();
        let (mean, min, max) = spread(&values);
        println!("leaf {leaf}: skeleton {along:.2} mm, sink mean {mean:.2}, min {min:.2}, max {max:.2} mm");
        let worst = values.iter().map(|x| (x / along - 1.0).abs()).fold(0.0, f64::max);
        assert!(
            worst < 0.01,
            "leaf {leaf}: a sink point is {:.2}% off the skeleton",
            100.0 * worst
        );
        assert!(
            max < along,
            "leaf {leaf}: the bend's shortcut must keep every point below the skeleton"
        );
    }
}

/// The reference on a sheet folded 90 degrees/// The reference on a sheet folded 90 degrees along x = 0 (z = |x|): the surface unfolds onto a
/// rectangle, where the geodesic is the straight line, so the distance is known exactly. The
/// reference must never undercut it and must come within 0.1%.
#[test]
fn steiner_reference_is_the_unfolded_distance_on_a_folded_sheet() {
    let n = 10;
    let position = |i: usize, j: usize| {
        let x = 20.0 * i as f64 / n as f64 - 10.0;
        nalgebra::Point3::new(x, 20.0 * j as f64 / n as f64, x.abs())
    };
    let positions: Vec<_> = (0..=n).flat_map(|j| (0..=n).map(move |i| position(i, j))).collect();
    let id = |i: usize, j: usize| (j * (n + 1) + i) as u32;
    let triangles: Vec<[u32; 3]> = (0..n)
        .flat_map(|j| {
            (0..n).flat_map(move |i| {
                [
                    [id(i, j), id(i + 1, j), id(i + 1, j + 1)],
                    [id(i, j), id(i + 1, j + 1), id(i, j + 1)],
                ]
            })
        })
        .collect();
    let unfolded = |p: &nalgebra::Point3<f64>| nalgebra::Point2::new(p.x.signum() * p.x.hypot(p.z), p.y);
    let mesh = appg::Mesh::from_triangles(positions, &triangles).unwrap();
    let reference = steiner::SteinerGraph::new(&mesh, REFERENCE_POINTS_PER_EDGE).distance(&[id(0, 0)]);
    let source = unfolded(&mesh.positions()[id(0, 0) as usize]);
    for (p, r) in mesh.positions().iter().zip(&reference) {
        let exact = (unfolded(p) - source).norm();
        assert!(
            *r >= exact - 1e-9 && *r <= exact * 1.001,
            "at {p}: reference {r}, exact {exact}"
        );
    }
}

/// Mean, min and max.
fn spread(values: &[f64]) -> (f64, f64, f64) {
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (mean, min, max)
}

/// The prototypes' remesher flips to Delaunay itself, so the intrinsic Delaunay option finds nothing
/// to flip there and gives the same distances (the option is for poor triangulations; see the
/// sheared-sheet test in `solver.rs`).
#[test]
fn the_prototypes_are_already_intrinsic_delaunay() {
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(40),
        ..PrototypeOptions::default()
    };
    let intrinsic = HeatOptions {
        intrinsic_delaunay: true,
        ..HeatOptions::default()
    };
    for (name, mesh) in [
        ("two-branch", prototype::two_branch(&options).unwrap()),
        ("multi-branch", prototype::multi_branch(&options).unwrap()),
        ("multi-level", prototype::multi_level(&options).unwrap()),
    ] {
        let ends = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
        let own = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
        let flipped = HeatSolver::new(&mesh, &intrinsic).unwrap();
        assert_eq!(flipped.intrinsic_flips(), 0, "{name}");
        let (a, b) = (
            own.distance(&ends.source).unwrap(),
            flipped.distance(&ends.source).unwrap(),
        );
        let far = a.iter().copied().fold(0.0, f64::max);
        let change = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(change < 1e-9 * far, "{name}: distances differ by {change} mm");
    }
}

/// The largest `|a / b - 1|` over paired values.
fn worst_relative_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a / b - 1.0).abs()).fold(0.0, f64::max)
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
        let ends = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
        let solver = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
        let interval = 7.0;
        let f = solver.layer_field(&ends, &FieldOptions::equalised(interval)).unwrap();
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
