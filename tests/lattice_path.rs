//! Lattice and Path on the prototypes and random trees: printable with default parameters.

use appg::dfs::Order;
use appg::graph_gen::CurveGraph;
use appg::heat_method::{FieldOptions, HeatOptions, HeatSolver};
use appg::lattice::StrutKind;
use appg::lattice::{node_division, Lattice, LatticeOptions, WeaveDensity};
use appg::mesh::{EndsOptions, SourceSinks};
use appg::path::{Figures, Path, PathOptions};
use appg::prototype::{self, PrototypeOptions};
use appg::slicing::{self, Layers, SliceOptions};
use appg::{curve_adjust, dfs, graph_gen, Mesh};
use std::collections::HashSet;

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
    let interval = LatticeOptions::PAPER_LAYER_INTERVAL;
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
    // Travels only where the layer order jumps.
    let travels = b.path.visits.iter().skip(1).filter(|v| !v.extrude).count();
    assert_eq!(travels, b.order.jumps.len(), "{what}: travels vs order jumps");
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
    // base node has its own parent node.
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
        let n_parent = b.lattice.rings[joint.parent_curve as usize].int.len();
        let mut used: Vec<u32> = joint
            .children
            .iter()
            .flat_map(|(_, base)| base.columns.clone())
            .collect();
        assert_eq!(used.len(), n_parent, "{what}: joint at curve {}", joint.parent_curve);
        used.sort();
        used.dedup();
        assert_eq!(used.len(), n_parent, "{what}: each parent node bases one child node");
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
fn multi_level_prototype_is_printable() {
    let mesh = prototype::multi_level(&PrototypeOptions::default()).unwrap();
    let built = pipeline(&mesh);
    check(&built, "multi-level");
    assert_eq!(built.lattice.joints.len(), 2, "two levels of joints");
}

/// Seeds of `prototype::random_skeleton(seed, 3)` not printable yet, with why: at each, a
/// three-child joint where one child's first ring bridges over the parent's inside past another
/// crotch, so a bridge node lies 80-106 mm from every parent node of its contiguous arc (its nearest
/// parent node, 16-40 mm away, belongs to another child's arc); 296: a child's first two layers
/// 9.6 mm apart at one column. `every_random_tree_up_to_500` fails when this list is not exact.
const KNOWN_UNPRINTABLE_TREES: [u64; 6] = [90, 239, 252, 296, 323, 419];

/// What the random trees `seeds` show: the seeds failing [`check`] (with their violation counts),
/// and the joints covered, by number of children.
fn random_trees(seeds: impl Iterator<Item = u64>) -> (Vec<(u64, usize)>, Vec<usize>) {
    let mut failing = vec![];
    let mut joints = vec![0usize; 8];
    for seed in seeds {
        let skeleton = prototype::random_skeleton(seed, 3);
        let mesh = prototype::from_skeleton(&skeleton, &PrototypeOptions::default()).unwrap();
        let built = pipeline(&mesh);
        let what = format!("random tree {seed}");
        if std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&built, &what))).is_err() {
            failing.push((seed, built.path.report.violations.len()));
        }
        for joint in &built.lattice.joints {
            joints[joint.children.len().min(7)] += 1;
        }
    }
    (failing, joints)
}

#[test]
fn random_trees_are_printable() {
    // The 50 random trees of tests/topology.rs; the later ones whose deep crotches (a child's
    // first ring bridging over the inside of its parent's) once mapped child nodes across the
    // crotch; and those whose crotch repair once traded a long joint strut for a ring strut just
    // under 10 mm (173, 183, 334, 354, 377, 413, 479) or left one out of reach at a three-child
    // crotch (382), or whose layers crowd (468). About 45 s in the debug test profile; all 500
    // trees: `every_random_tree_up_to_500`.
    let later = [71, 78, 112, 127, 138, 173, 183, 334, 354, 377, 382, 413, 468, 479];
    let (failing, joints) = random_trees((0..50u64).chain(later));
    println!("joints covered by number of children: {joints:?}");
    assert!(
        failing.is_empty(),
        "failing random trees (seed, violations): {failing:?}"
    );
    assert!(
        joints[2] > 0 && joints[3] > 0,
        "two- and three-child joints covered: {joints:?}"
    );
}

/// All of seeds 0..500: every tree but [`KNOWN_UNPRINTABLE_TREES`] printable (0 violations, every
/// node reached, every strut printed once, every joint's parent nodes each basing one child node),
/// and those exactly. Some 2 minutes in release, too long for the debug suite:
/// `cargo test --release --test lattice_path -- --ignored --nocapture every_random_tree_up_to_500`
/// (`cargo run --release --example lattice_printability -- 500` prints each tree's violations).
#[test]
#[ignore]
fn every_random_tree_up_to_500() {
    let (failing, joints) = random_trees(0..500u64);
    let seeds: Vec<u64> = failing.iter().map(|f| f.0).collect();
    println!(
        "{} of 500 random trees not printable: {failing:?}; joints covered by number of children: {joints:?}",
        failing.len()
    );
    assert_eq!(seeds, KNOWN_UNPRINTABLE_TREES, "(seed, violations): {failing:?}");
    assert!(joints[2] > 0 && joints[3] > 0, "{joints:?}");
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
