//! Lattice and Path on the prototypes and random trees: printable with default parameters.

use appg::dfs::Order;
use appg::graph_gen::{CurveGraph, TopologyClass, TopologyReport};
use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver};
use appg::lattice::StrutKind;
use appg::lattice::{node_division, Lattice, LatticeOptions, WeaveDensity};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::path::{Figures, Path, PathOptions};
use appg::prototype::{self, PrototypeOptions, Skeleton, SplitMix64};
use appg::slicing::{self, Layers, SliceOptions};
use appg::{curve_adjust, dfs, graph_gen, Mesh};
use nalgebra::Point3;
use std::collections::HashSet;
use std::f64::consts::TAU;

#[path = "../src/slicing/test_meshes.rs"]
#[allow(dead_code)]
mod test_meshes;

struct Built {
    layers: Layers,
    graph: CurveGraph,
    order: Order,
    lattice: Lattice,
    path: Path,
    density: WeaveDensity,
}

fn pipeline(mesh: &Mesh) -> Built {
    pipeline_at(mesh, WeaveDensity::Full)
}

fn pipeline_at(mesh: &Mesh, density: WeaveDensity) -> Built {
    pipeline_with(mesh, density, LatticeOptions::PAPER_LAYER_INTERVAL)
}

fn pipeline_with(mesh: &Mesh, density: WeaveDensity, interval: f64) -> Built {
    let ends = SourceSinks::select(mesh, &EndsOptions::default()).unwrap();
    let solver = HeatSolver::new(mesh, &HeatOptions::default()).unwrap();
    let field = solver.layer_field(&ends, &FieldOptions::equalised(interval)).unwrap();
    let sliced = slicing::slice(mesh, &field.values, field.layer_interval, &SliceOptions::default()).unwrap();
    let graph = graph_gen::build(mesh, &field.values, &sliced).unwrap();
    let order = dfs::dfs(&graph, &sliced).unwrap();
    let layers = curve_adjust::adjust(&sliced, &graph, &order).unwrap();
    let options = LatticeOptions {
        density,
        ..LatticeOptions::default()
    };
    let lattice = Lattice::build(&layers, &graph, &order, &options).unwrap();
    let path = Path::build(&lattice, &graph, &layers, &PathOptions::default()).unwrap();
    Built {
        layers,
        graph,
        order,
        lattice,
        path,
        density,
    }
}

/// Every claim of the issue on one built pipeline.
fn check(b: &Built, what: &str) {
    let report = &b.path.report;
    let shown: Vec<String> = report
        .violations
        .iter()
        .take(8)
        .map(|v| {
            let nodes = v.nodes.map(|n| {
                let node = &b.lattice.nodes[n as usize];
                format!("{n} {:?}{}", node.path, if node.external { "e" } else { "i" })
            });
            format!("{:?} strut {:?} nodes {nodes:?}", v.kind, v.strut)
        })
        .collect();
    assert!(
        report.is_printable(),
        "{what}: {} violations, first: {shown:#?}",
        report.violations.len()
    );
    // Every node reached, every strut printed exactly once, in the lattice's order.
    let printed: Vec<u32> = b.path.visit_strut.iter().flatten().copied().collect();
    assert_eq!(
        printed,
        (0..b.lattice.struts.len() as u32).collect::<Vec<_>>(),
        "{what}"
    );
    let reached: HashSet<u32> = b.path.visits.iter().map(|v| v.node).collect();
    assert_eq!(reached.len(), b.lattice.nodes.len(), "{what}: every node reached");
    // Travels only where the layer order jumps, between the layers that have nodes.
    let travels = b.path.visits.iter().skip(1).filter(|v| !v.extrude).count();
    let woven: Vec<u32> = b
        .order
        .curves
        .iter()
        .copied()
        .filter(|&c| !b.lattice.rings[c as usize].int.is_empty())
        .collect();
    let jumps = woven.windows(2).filter(|w| !b.graph.is_adjacent(w[0], w[1])).count();
    assert_eq!(travels, jumps, "{what}: travels vs order jumps");
    // The full weave lays all four types; the sparse one zigzags (Fig. 8a, c) alone, but for the
    // walks along a lower ring between layer steps.
    let (laid, absent): (&[StrutKind], &[StrutKind]) = match b.density {
        WeaveDensity::Full | WeaveDensity::Braced => (
            &[
                StrutKind::HorizontalZigzag,
                StrutKind::Horizontal,
                StrutKind::VerticalZigzag,
                StrutKind::InclinedZigzag,
            ],
            &[],
        ),
        WeaveDensity::Sparse => (
            &[StrutKind::HorizontalZigzag, StrutKind::VerticalZigzag],
            &[StrutKind::InclinedZigzag],
        ),
    };
    for kind in laid {
        assert!(
            b.lattice.struts.iter().any(|s| s.kind == *kind),
            "{what}: {kind:?} missing"
        );
    }
    for kind in absent {
        assert!(
            b.lattice.struts.iter().all(|s| s.kind != *kind),
            "{what}: {kind:?} laid"
        );
    }
    // Node counts change gradually within a branch; at each joint, children add up and every child
    // node has a parent node of its own, but for bridges over a deep crotch (see `check_joint`).
    for (i, branch) in b.graph.branches.iter().enumerate() {
        let counts: Vec<usize> = branch
            .curves
            .iter()
            .map(|&c| b.lattice.rings[c as usize].int.len())
            .collect();
        assert_eq!(counts[0], b.lattice.branch_nodes[i] as usize, "{what}: branch {i}");
        assert!(
            counts.windows(2).all(|w| node_division::transition_allowed(w[0], w[1])),
            "{what}: branch {i} counts {counts:?}"
        );
    }
    for joint in &b.lattice.joints {
        check_joint(b, joint, what);
    }
    // Smooth tool axis: the largest change between consecutive printed visits stays small.
    assert!(
        report.max_axis_step_deg < 5.0,
        "{what}: axis step {}",
        report.max_axis_step_deg
    );
    assert!(report.max_tilt_deg <= 30.0 + 1e-6, "{what}");
    let f = Figures::compute(&b.lattice, &b.path, &b.layers);
    assert_eq!(f.n_node, b.lattice.nodes.len());
    assert!(
        f.min_strut_mm >= 10.0 && f.max_strut_mm <= 80.0,
        "{what}: {} .. {}",
        f.min_strut_mm,
        f.max_strut_mm
    );
}

/// How many child nodes stand on each node of a joint's parent ring.
fn carried(l: &Lattice, joint: &appg::lattice::Joint) -> Vec<usize> {
    let mut used = vec![0usize; l.rings[joint.parent_curve as usize].int.len()];
    for &m in joint.children.iter().flat_map(|(_, base)| &base.columns) {
        used[m as usize] += 1;
    }
    used
}

/// A joint's children add up to its parent ring and each stands on distinct parent nodes, one
/// per child node; the few parent nodes carrying nodes of two children are bridges (a child node
/// out of reach of the node its contiguous arc would give it).
fn check_joint(b: &Built, joint: &appg::lattice::Joint, what: &str) {
    let what = format!("{what}: joint at curve {}", joint.parent_curve);
    for (_, base) in &joint.children {
        let mut own = base.columns.clone();
        own.sort();
        own.dedup();
        assert_eq!(
            own.len(),
            base.columns.len(),
            "{what}: a child's nodes on distinct parent nodes"
        );
    }
    let used = carried(&b.lattice, joint);
    assert_eq!(
        used.iter().sum::<usize>(),
        used.len(),
        "{what}: the children add up to the parent"
    );
    let shared = used.iter().filter(|&&u| u > 1).count();
    assert!(shared <= used.len() / 10, "{what}: {shared} shared parent nodes");
}

#[test]
fn two_branch_prototype_is_printable() {
    let mesh = prototype::two_branch(&PrototypeOptions::default()).unwrap();
    let built = pipeline(&mesh);
    check(&built, "two-branch");
    assert_eq!(built.lattice.joints.len(), 1);
    assert_eq!(built.lattice.joints[0].children.len(), 2);
}

#[test]
fn multi_branch_prototype_is_printable() {
    let mesh = prototype::multi_branch(&PrototypeOptions::default()).unwrap();
    check(&pipeline(&mesh), "multi-branch");
}

#[test]
fn a_four_child_joint_is_printable_at_every_density() {
    // The random trees' joints have two or three children (a four-way split of their skeletons
    // slices as two nearer splits); the four-branch prototype splits four ways in one layer.
    let o = PrototypeOptions {
        branch_count: 4,
        ..PrototypeOptions::default()
    };
    let mesh = prototype::multi_branch(&o).unwrap();
    for density in [WeaveDensity::Full, WeaveDensity::Braced, WeaveDensity::Sparse] {
        let built = pipeline_at(&mesh, density);
        let what = format!("four-branch prototype, {density:?}");
        check(&built, &what);
        let children: Vec<usize> = built.lattice.joints.iter().map(|j| j.children.len()).collect();
        assert_eq!(children, [4], "{what}");
    }
}

#[test]
fn multi_level_prototype_is_printable() {
    let mesh = prototype::multi_level(&PrototypeOptions::default()).unwrap();
    let built = pipeline(&mesh);
    check(&built, "multi-level");
    assert_eq!(built.lattice.joints.len(), 2, "two levels of joints");
}

/// What the random trees `seeds` show: the seeds failing [`check`] (with their violation counts),
/// the joints covered, by number of children, and the bridges (parent nodes carrying two children).
fn random_trees(seeds: impl Iterator<Item = u64>, interval: f64) -> (Vec<(u64, usize)>, Vec<usize>, usize) {
    let mut failing = vec![];
    let mut joints = vec![0usize; 8];
    let mut bridges = 0;
    for seed in seeds {
        let skeleton = prototype::random_skeleton(seed, 3);
        let mesh = prototype::from_skeleton(&skeleton, &PrototypeOptions::default()).unwrap();
        let built = pipeline_with(&mesh, WeaveDensity::Full, interval);
        let what = format!("random tree {seed} at {interval} mm");
        if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&built, &what))).is_err() {
            failing.push((seed, built.path.report.violations.len()));
        }
        for joint in &built.lattice.joints {
            joints[joint.children.len().min(7)] += 1;
            bridges += carried(&built.lattice, joint).iter().filter(|&&u| u > 1).count();
        }
    }
    (failing, joints, bridges)
}

#[test]
fn random_trees_are_printable() {
    // The 50 random trees of tests/topology.rs; the later ones whose deep crotches (a child's
    // first ring bridging over the inside of its parent's) once mapped child nodes across the
    // crotch; and those whose crotch repair once traded a long joint strut for a ring strut just
    // under 10 mm (173, 183, 334, 354, 377, 413, 479) or left one out of reach at a three-child
    // crotch (382), or whose layers crowd (468); and those whose bridge nodes were out of reach of
    // their whole arc at a three-child crotch (90, 239, 252, 323, 419: they stand on a neighbouring
    // arc's node now), or whose first two layers crowd inside and out (296: the slide turns the
    // external node too). About 50 s in the debug test profile; all 500 trees:
    // `every_random_tree_up_to_500`.
    let later = [
        71, 78, 90, 112, 127, 138, 173, 183, 239, 252, 296, 323, 334, 354, 377, 382, 413, 419, 468, 479,
    ];
    let interval = LatticeOptions::PAPER_LAYER_INTERVAL;
    let (mut failing, joints, bridges) = random_trees((0..50u64).chain(later), interval);
    // At 20 mm, tree 394's field puts two layers 62 mm apart under a three-child joint: five
    // neighbouring verticals of 80.4-82.5 mm, which slide back into range together; tree 239's
    // field peaks in a crotch between four children (see `the_top_of_a_dome_between_branches..`).
    failing.extend(random_trees([394, 239].into_iter(), 20.0).0);
    println!("joints covered by number of children: {joints:?}; bridges {bridges}");
    assert!(
        failing.is_empty(),
        "failing random trees (seed, violations): {failing:?}"
    );
    assert!(
        joints[2] > 0 && joints[3] > 0 && bridges > 0,
        "two- and three-child joints and bridges covered: {joints:?}, {bridges}"
    );
}

/// All of seeds 0..500 at the paper's 22 mm layers and at the library's 20 mm: every tree
/// printable (0 violations, every node reached, every strut printed once, every joint's children
/// on their own parent nodes but for bridges). Some
/// 5 minutes in release, too long for the debug suite:
/// `cargo test --release --test lattice_path -- --ignored --nocapture every_random_tree_up_to_500`
/// (`cargo run --release --example lattice_printability -- 500` prints each tree's violations).
#[test]
#[ignore]
fn every_random_tree_up_to_500() {
    for interval in [LatticeOptions::PAPER_LAYER_INTERVAL, 20.0] {
        let (failing, joints, bridges) = random_trees(0..500u64, interval);
        println!(
            "{interval} mm: {} of 500 random trees not printable: {failing:?}; joints covered by number of children: {joints:?}; bridges {bridges}",
            failing.len()
        );
        assert!(failing.is_empty(), "{interval} mm: (seed, violations): {failing:?}");
        assert!(joints[2] > 0 && joints[3] > 0 && bridges > 0, "{joints:?}, {bridges}");
    }
}

#[test]
fn the_top_of_a_dome_between_branches_is_left_without_nodes() {
    // Random tree 239 at 20 mm: between its four children the surface bulges into a dome whose
    // top the field slices as one 21.7 mm loop with nothing above it, too short for any ring of
    // 10 mm struts (its share of 4 nodes stood 3-9 mm apart). It gets no nodes and no share of
    // the parent ring, which its three other children share, and a warning names it.
    let mesh = prototype::from_skeleton(&prototype::random_skeleton(239, 3), &PrototypeOptions::default()).unwrap();
    let built = pipeline_with(&mesh, WeaveDensity::Full, 20.0);
    check(&built, "random tree 239 at 20 mm");
    let (g, l) = (&built.graph, &built.lattice);
    let empty: Vec<usize> = (0..l.rings.len()).filter(|&c| l.rings[c].int.is_empty()).collect();
    assert_eq!(empty.len(), 1, "{empty:?}");
    let dome = empty[0];
    assert!(
        g.upper[dome].is_empty() && g.lower[dome].len() == 1,
        "a leaf on one curve"
    );
    assert!(built.layers.curves[dome].length < 30.0);
    assert!(l.struts.iter().all(|s| s.curve as usize != dome));
    let parent = g.lower[dome][0];
    let joint = l.joints.iter().find(|j| j.parent_curve == parent).unwrap();
    assert_eq!(joint.children.len(), 3, "the dome takes no share");
    assert!(joint.children.iter().all(|(c, _)| *c as usize != dome));
    assert!(
        l.warnings
            .iter()
            .any(|w| w.starts_with(&format!("curve {dome} ")) && w.contains("left without nodes")),
        "{:?}",
        l.warnings
    );
}

#[test]
fn the_lighter_densities_are_printable_and_sparse_lays_the_papers_path_per_node() {
    let o = PrototypeOptions::default();
    let meshes = [
        ("two-branch".to_string(), prototype::two_branch(&o).unwrap()),
        ("multi-branch".to_string(), prototype::multi_branch(&o).unwrap()),
        ("multi-level".to_string(), prototype::multi_level(&o).unwrap()),
    ]
    .into_iter()
    .chain((0..12u64).map(|seed| {
        let mesh = prototype::from_skeleton(&prototype::random_skeleton(seed, 3), &o).unwrap();
        (format!("random tree {seed}"), mesh)
    }));
    for (what, mesh) in meshes {
        let sparse = pipeline_at(&mesh, WeaveDensity::Sparse);
        check(&sparse, &format!("{what}, sparse"));
        let braced = pipeline_at(&mesh, WeaveDensity::Braced);
        check(&braced, &format!("{what}, braced"));
        let full = pipeline(&mesh);
        let per_node = |b: &Built| b.lattice.struts.len() as f64 / b.lattice.nodes.len() as f64;
        for lighter in [&sparse, &braced] {
            assert_eq!(
                lighter.lattice.nodes.len(),
                full.lattice.nodes.len(),
                "{what}: the same nodes"
            );
        }
        // Full about 4.4, braced about 2.9 (above the 3 a rigid truss needs only near joints), sparse 1.5.
        assert!(
            per_node(&sparse) < 1.6 && (2.5..3.2).contains(&per_node(&braced)) && per_node(&full) > 4.0,
            "{what}: struts per node {:.2} / {:.2} / {:.2}",
            per_node(&sparse),
            per_node(&braced),
            per_node(&full)
        );
        if what == "two-branch" {
            // The paper's Table 1: 106,739 mm of path over 2628 nodes.
            let f = Figures::compute(&sparse.lattice, &sparse.path, &sparse.layers);
            let per_node_mm = f.l_path_mm / f.n_node as f64;
            let paper = 106_739.0 / 2628.0;
            assert!(
                (per_node_mm / paper - 1.0).abs() < 0.15,
                "{per_node_mm:.1} mm per node against the paper's {paper:.1}"
            );
        }
    }
}

#[test]
fn absurdly_many_nodes_are_refused_before_they_are_built() {
    // 0.05 mm layers on the 700 mm prototype: some 14,000 levels, over a million nodes.
    let mesh = prototype::two_branch(&PrototypeOptions::default()).unwrap();
    let mut options = appg::pipeline::PipelineOptions::default();
    options.field.spacing = appg::heat_method::LayerSpacing::Interval(0.05);
    let e = appg::pipeline::run(&mesh, &options).unwrap_err();
    assert!(matches!(e, appg::Error::InvalidArgument(_)), "{e}");
    assert!(e.to_string().contains("more than the maximum of 1000000"), "{e}");
}

/// Cyclic skeletons (genus = links), one of each kind: branches rejoining, a ring, handles.
fn cyclic_skeletons() -> Vec<(&'static str, Skeleton)> {
    let p = Point3::new;
    let mut out = Vec::new();
    // Two branches rejoining into one (a diamond), going on to one sink.
    let mut k = Skeleton::new(Point3::origin(), 70.0);
    let split = k.add_node(0, p(0.0, 0.0, 250.0), 65.0).unwrap();
    let a = k.add_node(split, p(150.0, 0.0, 450.0), 45.0).unwrap();
    let b = k.add_node(split, p(-150.0, 0.0, 450.0), 45.0).unwrap();
    let merge = k.add_node(a, p(0.0, 0.0, 650.0), 60.0).unwrap();
    k.add_link(b, merge).unwrap();
    k.add_node(merge, p(0.0, 0.0, 900.0), 55.0).unwrap();
    out.push(("two branches rejoining", k));
    // A trunk with a handle: a side tube leaving it and rejoining it higher up.
    let mut k = Skeleton::new(Point3::origin(), 70.0);
    let low = k.add_node(0, p(0.0, 0.0, 200.0), 65.0).unwrap();
    let high = k.add_node(low, p(0.0, 0.0, 700.0), 60.0).unwrap();
    let side = k.add_node(low, p(230.0, 0.0, 430.0), 40.0).unwrap();
    k.add_link(side, high).unwrap();
    k.add_node(high, p(0.0, 0.0, 900.0), 55.0).unwrap();
    out.push(("a trunk with a handle", k));
    // A round ring on a trunk: two arcs of three segments each, closing on top into an exit tube.
    let mut k = Skeleton::new(Point3::origin(), 65.0);
    let bottom = k.add_node(0, p(0.0, 0.0, 220.0), 60.0).unwrap();
    let (centre, radius) = (470.0, 250.0);
    let arc = |k: &mut Skeleton, side: f64| {
        let mut at = bottom;
        for step in 1..3 {
            let t = std::f64::consts::PI * (step as f64 / 3.0 - 0.5);
            at = k
                .add_node(at, p(side * radius * t.cos(), 0.0, centre + radius * t.sin()), 42.0)
                .unwrap();
        }
        at
    };
    let right = arc(&mut k, 1.0);
    let left = arc(&mut k, -1.0);
    let top = k.add_node(right, p(0.0, 0.0, centre + radius), 55.0).unwrap();
    k.add_link(left, top).unwrap();
    k.add_node(top, p(0.0, 0.0, centre + radius + 230.0), 50.0).unwrap();
    out.push(("a ring", k));
    // Three branches rejoining into one (genus 2, a three-way merge).
    let mut k = Skeleton::new(Point3::origin(), 75.0);
    let split = k.add_node(0, p(0.0, 0.0, 250.0), 70.0).unwrap();
    let arms: Vec<usize> = (0..3)
        .map(|i| {
            let phi = std::f64::consts::TAU * i as f64 / 3.0;
            k.add_node(split, p(170.0 * phi.cos(), 170.0 * phi.sin(), 470.0), 42.0)
                .unwrap()
        })
        .collect();
    let merge = k.add_node(arms[0], p(0.0, 0.0, 690.0), 70.0).unwrap();
    for &arm in &arms[1..] {
        k.add_link(arm, merge).unwrap();
    }
    k.add_node(merge, p(0.0, 0.0, 930.0), 60.0).unwrap();
    out.push(("three branches rejoining", k));
    // Two diamonds stacked (genus 2: split, merge, split, merge).
    let mut k = Skeleton::new(Point3::origin(), 70.0);
    let mut at = k.add_node(0, p(0.0, 0.0, 200.0), 65.0).unwrap();
    for level in 0..2 {
        let z = 200.0 + 380.0 * level as f64;
        let a = k.add_node(at, p(140.0, 0.0, z + 190.0), 42.0).unwrap();
        let b = k.add_node(at, p(-140.0, 0.0, z + 190.0), 42.0).unwrap();
        at = k.add_node(a, p(0.0, 0.0, z + 380.0), 62.0).unwrap();
        k.add_link(b, at).unwrap();
    }
    k.add_node(at, p(0.0, 0.0, 1200.0), 55.0).unwrap();
    out.push(("two diamonds stacked", k));
    // Three branches, two of them rejoining and the third open (a tree with one cycle).
    let mut k = Skeleton::new(Point3::origin(), 75.0);
    let split = k.add_node(0, p(0.0, 0.0, 250.0), 70.0).unwrap();
    let a = k.add_node(split, p(160.0, 90.0, 450.0), 42.0).unwrap();
    let b = k.add_node(split, p(160.0, -90.0, 450.0), 42.0).unwrap();
    k.add_node(split, p(-200.0, 0.0, 650.0), 45.0).unwrap();
    let merge = k.add_node(a, p(250.0, 0.0, 650.0), 55.0).unwrap();
    k.add_link(b, merge).unwrap();
    k.add_node(merge, p(300.0, 0.0, 850.0), 50.0).unwrap();
    out.push(("two of three branches rejoining", k));
    out
}

/// Every merge of the graph is articulated: each node of the merged layer stands on its own top
/// node, and the merged layer's step is woven down onto every top.
fn check_merges(built: &Built, what: &str) {
    let (g, l) = (&built.graph, &built.lattice);
    let merged: Vec<u32> = (0..g.n_curves as u32)
        .filter(|&c| g.lower[c as usize].len() > 1)
        .collect();
    let mut woven: Vec<u32> = l.merges.iter().map(|m| m.child_curve).collect();
    woven.sort();
    assert_eq!(woven, merged, "{what}: merges articulated");
    for merge in &l.merges {
        let n = l.rings[merge.child_curve as usize].int.len();
        let mut over: Vec<u32> = merge.parents.iter().flat_map(|(_, b)| b.columns.clone()).collect();
        over.sort();
        assert_eq!(
            over,
            (0..n as u32).collect::<Vec<_>>(),
            "{what}: merge at curve {}",
            merge.child_curve
        );
        for (top, _) in &merge.parents {
            let down = l.struts.iter().filter(|s| {
                s.curve == merge.child_curve
                    && s.kind == StrutKind::VerticalZigzag
                    && [s.a, s.b].iter().any(|&x| l.nodes[x as usize].curve == *top)
            });
            assert!(
                down.count() > 0,
                "{what}: merged curve {} woven onto top {top}",
                merge.child_curve
            );
        }
    }
}

#[test]
fn cyclic_meshes_are_printable_with_every_merge_woven() {
    let (mut n_merges, mut n_joints) = (0, 0);
    for (what, skeleton) in cyclic_skeletons() {
        let mesh = prototype::from_skeleton(&skeleton, &PrototypeOptions::default()).unwrap();
        assert_eq!(mesh.topology().genus(), skeleton.links().len() as i64, "{what}");
        for density in [WeaveDensity::Full, WeaveDensity::Braced, WeaveDensity::Sparse] {
            let built = pipeline_at(&mesh, density);
            let what = format!("{what}, {density:?}");
            let l = &built.lattice;
            assert_eq!(TopologyReport::new(&built.graph).class, TopologyClass::Cyclic, "{what}");
            check(&built, &what);
            check_merges(&built, &what);
            if density == WeaveDensity::Full {
                n_merges += l.merges.len();
                n_joints += l.joints.len();
            }
        }
    }
    // Six meshes of five kinds; the count guards against a mesh losing its cycles unnoticed.
    assert_eq!((n_merges, n_joints), (7, 8), "merges and joints covered");
}

#[test]
fn a_cup_between_five_branches_is_refused_naming_it() {
    // Five branches splitting at one point leave a cup between them at the default blend: a curve
    // above the plate with nothing beneath it, which merges into one branch and splits into all.
    let o = PrototypeOptions {
        branch_count: 5,
        ..PrototypeOptions::default()
    };
    let mesh = prototype::multi_branch(&o).unwrap();
    let e = appg::pipeline::run(&mesh, &appg::pipeline::PipelineOptions::default()).unwrap_err();
    assert!(matches!(e, appg::Error::Topology(_)), "{e}");
    let message = e.to_string();
    assert!(
        message.contains("has nothing beneath it") && message.contains("a cup in the surface near ("),
        "{message}"
    );
}

#[test]
fn the_genus_one_ring_is_printable_at_its_merge() {
    // The torus of tests/topology.rs, opened by one quad at its lowest and its highest point. Known
    // limit, not of merges: those two openings are 4-edge loops too small for the 10 nodes their
    // external spacing needs to stand 10 mm apart, so at the full and braced densities the
    // Horizontal struts of the plate layer and of the layer below the sink stay short (4 each).
    let q = test_meshes::ring_tube(250.0, 45.0, 64, 24, true);
    let mesh = Mesh::from_faces(q.positions.clone(), &q.quads, &q.face_sizes()).unwrap();
    for density in [WeaveDensity::Full, WeaveDensity::Braced, WeaveDensity::Sparse] {
        let built = pipeline_at(&mesh, density);
        let what = format!("genus-one ring, {density:?}");
        check_merges(&built, &what);
        assert_eq!(built.lattice.merges.len(), 1, "{what}");
        let (g, l) = (&built.graph, &built.lattice);
        let at_an_opening = |c: u32| g.lower[c as usize].is_empty() || g.upper[c as usize].is_empty();
        let away: Vec<_> = built
            .path
            .report
            .violations
            .iter()
            .filter(|v| {
                let strut = v.strut.map(|s| l.struts[s as usize]);
                !strut.is_some_and(|s| s.kind == StrutKind::Horizontal && at_an_opening(s.curve))
            })
            .collect();
        assert!(away.is_empty(), "{what}: {away:?}");
        assert!(built.path.report.violations.len() <= 8, "{what}");
        if density == WeaveDensity::Sparse {
            check(&built, &what);
        }
    }
}

/// A random tube whose 2 or 3 arms rejoin: a split at 200-300 mm, arms 140-200 mm out and
/// 170-260 mm up, the merge off the axis by up to 30 mm, an exit tube above it.
fn random_rejoining_skeleton(seed: u64) -> Skeleton {
    let mut r = SplitMix64::new(seed);
    let p = Point3::new;
    let root = r.range(60.0, 80.0);
    let mut k = Skeleton::new(Point3::origin(), root);
    let z_split = r.range(200.0, 300.0);
    let split = k.add_node(0, p(0.0, 0.0, z_split), 0.95 * root).unwrap();
    let arms = if r.next_f64() < 0.7 { 2 } else { 3 };
    let (phase, rise, spread) = (r.range(0.0, TAU), r.range(170.0, 260.0), r.range(140.0, 200.0));
    let ids: Vec<usize> = (0..arms)
        .map(|i| {
            let phi = phase + TAU * i as f64 / arms as f64 + r.range(-0.2, 0.2);
            let at = p(spread * phi.cos(), spread * phi.sin(), z_split + rise);
            k.add_node(split, at, r.range(38.0, 50.0)).unwrap()
        })
        .collect();
    let z_merge = z_split + 2.0 * rise + r.range(-30.0, 30.0);
    let at = p(r.range(-30.0, 30.0), r.range(-30.0, 30.0), z_merge);
    let merge = k.add_node(ids[0], at, root * r.range(0.8, 0.95)).unwrap();
    for &arm in &ids[1..] {
        k.add_link(arm, merge).unwrap();
    }
    k.add_node(merge, p(0.0, 0.0, z_merge + r.range(220.0, 300.0)), 0.8 * root)
        .unwrap();
    k
}

#[test]
fn random_rejoining_tubes_are_printable() {
    let mut printed = 0;
    for seed in 0..24u64 {
        let skeleton = random_rejoining_skeleton(seed);
        // A few draws bend an arm back more than the mesher allows; they are skipped.
        let Ok(mesh) = prototype::from_skeleton(&skeleton, &PrototypeOptions::default()) else {
            continue;
        };
        for density in [WeaveDensity::Full, WeaveDensity::Braced, WeaveDensity::Sparse] {
            let built = pipeline_at(&mesh, density);
            let what = format!("rejoining tube {seed}, {density:?}");
            check(&built, &what);
            check_merges(&built, &what);
            assert_eq!(built.lattice.merges.len(), 1, "{what}");
        }
        printed += 1;
    }
    assert!(printed >= 20, "only {printed} of 24 draws were valid");
}
