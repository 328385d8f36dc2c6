//! Slicing -> GraphGen -> DFS -> CurveAdjust on the prototypes, on random skeleton trees and on a
//! genus-1 ring, with the heat method's equalised field.

#[path = "../src/slicing/test_meshes.rs"]
#[allow(dead_code)]
mod test_meshes;

use appg::curve_adjust::adjust;
use appg::dfs::{self, Order};
use appg::graph_gen::{self, CurveGraph, TopologyClass, TopologyReport};
use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver, LayerField};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::prototype::{self, PrototypeOptions, Resolution, Skeleton};
use appg::slicing::{self, Layers, SliceOptions};
use appg::Mesh;
use std::collections::HashSet;

const INTERVAL: f64 = 20.0;
/// The lattice's node interval: consecutive seams of a branch must be closer than this (mm).
const NODE_INTERVAL: f64 = 40.0;

struct Run {
    mesh: Mesh,
    ends: SourceSinks,
    field: LayerField,
    layers: Layers,
    graph: CurveGraph,
    report: TopologyReport,
    dfs: Order,
    lfs: Order,
    adjusted: Layers,
}

fn run(mesh: Mesh) -> Run {
    let ends = SourceSinks::select(&mesh, &EndsOptions::default()).unwrap();
    let solver = HeatSolver::new(&mesh, &HeatOptions::default()).unwrap();
    let field = solver.layer_field(&ends, &FieldOptions::equalised(INTERVAL)).unwrap();
    let layers = slicing::slice(&mesh, &field.values, field.layer_interval, &SliceOptions::default()).unwrap();
    let graph = graph_gen::build(&mesh, &field.values, &layers).unwrap();
    let report = TopologyReport::new(&graph);
    let dfs = dfs::dfs(&graph, &layers).unwrap();
    let lfs = dfs::lfs(&graph, &layers).unwrap();
    let adjusted = adjust(&layers, &graph, &dfs).unwrap();
    Run {
        mesh,
        ends,
        field,
        layers,
        graph,
        report,
        dfs,
        lfs,
        adjusted,
    }
}

/// Every curve closed, every point on its mesh edge with the field there equal to its level.
fn check_curves(r: &Run) {
    let edges = r.mesh.topology().edges();
    let pos = r.mesh.positions();
    let f = &r.field.values;
    for (c, curve) in r.layers.curves.iter().enumerate() {
        assert!(curve.closed, "curve {c} is open");
        for i in 0..curve.points.len() {
            let [a, b] = edges[curve.edges[i] as usize];
            let t = curve.params[i];
            assert!((0.0..=1.0).contains(&t));
            let on_edge = pos[a as usize] + (pos[b as usize] - pos[a as usize]) * t;
            assert!(
                (on_edge - curve.points[i]).norm() < 1e-9,
                "curve {c} point {i} is off its edge"
            );
            let value = (1.0 - t) * f[a as usize] + t * f[b as usize];
            let scale = curve.level.abs().max(INTERVAL);
            assert!(
                (value - curve.level).abs() <= 1e-9 * scale,
                "curve {c} point {i}: field {value} on level {}",
                curve.level
            );
        }
    }
}

/// Both orders are printable; DFS is also the paper's order.
fn check_orders(r: &Run) {
    dfs::check(&r.graph, &r.dfs.curves, dfs::OrderRules::Paper).unwrap();
    dfs::check(&r.graph, &r.dfs.curves, dfs::OrderRules::Printable).unwrap();
    dfs::check(&r.graph, &r.lfs.curves, dfs::OrderRules::Printable).unwrap();
    assert!(r.dfs.jump_travel <= r.lfs.jump_travel);
}

/// Seams of consecutive curves of a branch within a node interval; normals agree along every edge.
fn check_adjusted(r: &Run) {
    let curves = &r.adjusted.curves;
    for b in &r.graph.branches {
        for w in b.curves.windows(2) {
            let d = (curves[w[0] as usize].points[0] - curves[w[1] as usize].points[0]).norm();
            assert!(
                d < NODE_INTERVAL,
                "seams of curves {} and {} are {d:.1} mm apart",
                w[0],
                w[1]
            );
        }
    }
    for &[l, u] in &r.graph.edges {
        let dot = curves[l as usize].area_vector().dot(&curves[u as usize].area_vector());
        assert!(dot > 0.0, "curves {l} and {u} run opposite ways");
    }
}

/// Each sink loop is the top layer of a leaf branch, a whole number of layers up, reached through
/// one curve per level.
fn check_sinks_on_whole_layers(r: &Run) {
    let edges = r.mesh.topology().edges();
    let mut seen = HashSet::new();
    for (i, sink) in r.ends.sinks.iter().enumerate() {
        let sink: HashSet<u32> = sink.iter().copied().collect();
        let at_sink = |c: &slicing::Curve| {
            (0..c.points.len()).all(|k| {
                let [a, b] = edges[c.edges[k] as usize];
                (c.params[k] == 0.0 && sink.contains(&a)) || (c.params[k] == 1.0 && sink.contains(&b))
            })
        };
        let leaf = r
            .report
            .leaves
            .iter()
            .copied()
            .find(|&c| at_sink(&r.layers.curves[c as usize]))
            .unwrap_or_else(|| panic!("sink {i} is no layer"));
        assert!(seen.insert(leaf));
        let top = &r.layers.curves[leaf as usize];
        assert_eq!(top.level_index, r.field.sink_layers[i], "sink {i}");
        assert!((top.level - r.field.sink_values[i]).abs() <= 1e-9 * top.level);
        let (mut c, mut steps) = (leaf, 0u32);
        while let Some(&l) = r.graph.lower[c as usize].first() {
            assert_eq!(
                r.layers.curves[l as usize].level_index + 1,
                r.layers.curves[c as usize].level_index
            );
            c = l;
            steps += 1;
        }
        assert_eq!(
            steps, r.field.sink_layers[i],
            "sink {i}: one curve per level from the source"
        );
    }
}

/// Nodes with two or more children.
fn skeleton_joints(k: &Skeleton) -> Vec<usize> {
    (0..k.nodes().len()).filter(|&i| k.children(i).len() >= 2).collect()
}

fn skeleton_depth(k: &Skeleton, i: usize) -> usize {
    let children = k.children(i);
    usize::from(children.len() >= 2) + children.iter().map(|&c| skeleton_depth(k, c)).max().unwrap_or(0)
}

fn expected_class(k: &Skeleton) -> TopologyClass {
    let joints = skeleton_joints(k);
    let binary = joints.iter().all(|&j| k.children(j).len() == 2);
    match (skeleton_depth(k, 0), binary) {
        (0, _) => TopologyClass::SingleTube,
        (1, true) => TopologyClass::TwoBranch,
        (1, false) => TopologyClass::MultiBranch,
        (_, true) => TopologyClass::MultiLevelBranch,
        (_, false) => TopologyClass::Combination,
    }
}

/// The graph is a tree matching the skeleton: junctions with the joints' child counts, depth,
/// branch count, and one leaf branch ending at each skeleton leaf.
fn check_against_skeleton(r: &Run, k: &Skeleton) {
    let g = &r.graph;
    let rep = &r.report;
    assert!(g.cycles.is_empty());
    assert_eq!((rep.n_roots, g.edges.len()), (1, g.n_curves - 1), "a connected tree");
    let joints = skeleton_joints(k);
    let mut want: Vec<usize> = joints.iter().map(|&j| k.children(j).len()).collect();
    let mut got: Vec<usize> = g.junctions.iter().map(|j| j.outgoing.len()).collect();
    want.sort_unstable();
    got.sort_unstable();
    assert_eq!(got, want, "junction sizes");
    assert_eq!(rep.depth, skeleton_depth(k, 0));
    assert_eq!(rep.n_skeleton_branches, 1 + want.iter().sum::<usize>());
    assert_eq!(rep.n_leaves, k.leaves().len());
    assert_eq!(rep.class, expected_class(k));
    let mut matched = HashSet::new();
    for &leaf in &rep.leaves {
        let centre = r.layers.curves[leaf as usize].centre;
        let (node, d) = k
            .leaves()
            .into_iter()
            .map(|n| (n, (k.nodes()[n].position - centre).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!(
            d < k.nodes()[node].radius,
            "leaf curve {leaf} is {d:.1} mm from skeleton leaf {node}"
        );
        assert!(matched.insert(node));
    }
}

fn check_all(r: &Run, k: &Skeleton) {
    check_curves(r);
    check_against_skeleton(r, k);
    check_orders(r);
    check_adjusted(r);
    check_sinks_on_whole_layers(r);
}

#[test]
fn two_branch_prototype() {
    let o = PrototypeOptions::default();
    let r = run(prototype::two_branch(&o).unwrap());
    check_all(&r, &prototype::two_branch_skeleton(o.height).unwrap());
    assert_eq!(r.report.class, TopologyClass::TwoBranch);
    assert_eq!(r.dfs.jumps.len(), 1);
}

#[test]
fn multi_branch_prototype() {
    let o = PrototypeOptions::default();
    let r = run(prototype::multi_branch(&o).unwrap());
    check_all(&r, &prototype::multi_branch_skeleton(o.height, o.branch_count).unwrap());
    assert_eq!(r.report.class, TopologyClass::MultiBranch);
}

#[test]
fn multi_level_prototype() {
    let o = PrototypeOptions::default();
    let r = run(prototype::multi_level(&o).unwrap());
    check_all(&r, &prototype::multi_level_skeleton(o.height).unwrap());
    assert_eq!(r.report.class, TopologyClass::MultiLevelBranch);
}

fn random_trees(seeds: std::ops::Range<u64>) {
    let options = PrototypeOptions {
        resolution: Resolution::EdgeLength(prototype::RANDOM_SKELETON_MAX_EDGE),
        ..PrototypeOptions::default()
    };
    // Seed 37's skeleton cannot be remeshed at this edge length: from_skeleton reports it
    // (`prototype_seed_37_ends_with_a_clear_error`), so it is left out here.
    for seed in seeds.filter(|&s| s != KNOWN_BAD_PROTOTYPE_SEED) {
        let k = prototype::random_skeleton(seed, 3);
        let r = run(prototype::from_skeleton(&k, &options).unwrap());
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check_all(&r, &k)));
        assert!(result.is_ok(), "random skeleton {seed} failed (report {:?})", r.report);
    }
}

const KNOWN_BAD_PROTOTYPE_SEED: u64 = 37;

// 50 random trees in five groups, so the test harness can run them in parallel.

#[test]
fn prototype_seed_37_ends_with_a_clear_error() {
    // Its edge splits used to run away without bound; the remesh now stops with an error.
    let options = PrototypeOptions {
        resolution: Resolution::EdgeLength(prototype::RANDOM_SKELETON_MAX_EDGE),
        ..PrototypeOptions::default()
    };
    let k = prototype::random_skeleton(KNOWN_BAD_PROTOTYPE_SEED, 3);
    let e = prototype::from_skeleton(&k, &options).unwrap_err().to_string();
    assert!(e.contains("the prototype remesh does not converge"), "{e}");
}

#[test]
fn random_trees_0() {
    random_trees(0..10);
}
#[test]
fn random_trees_1() {
    random_trees(10..20);
}
#[test]
fn random_trees_2() {
    random_trees(20..30);
}
#[test]
fn random_trees_3() {
    random_trees(30..40);
}
#[test]
fn random_trees_4() {
    random_trees(40..50);
}

#[test]
fn genus_one_ring_is_cyclic_and_ordered_as_a_dag() {
    let q = test_meshes::ring_tube(250.0, 45.0, 64, 24, true);
    let mesh = Mesh::from_faces(q.positions.clone(), &q.quads, &q.face_sizes()).unwrap();
    assert_eq!(mesh.topology().genus(), 1);
    let r = run(mesh);
    check_curves(&r);
    let g = &r.graph;
    assert_eq!(r.report.class, TopologyClass::Cyclic);
    assert_eq!(g.cycles.len(), 1);
    let split = *g.joints.iter().find(|&&j| g.upper[j as usize].len() == 2).unwrap();
    let merge = *g.joints.iter().find(|&&j| g.lower[j as usize].len() == 2).unwrap();
    assert!(g.cycles[0].contains(&split) && g.cycles[0].contains(&merge));
    check_orders(&r);
    let at = |c: u32| r.dfs.curves.iter().position(|&x| x == c).unwrap();
    assert!(g.lower[merge as usize].iter().all(|&l| at(l) < at(merge)));
    check_adjusted(&r);
    check_sinks_on_whole_layers(&r);
}
