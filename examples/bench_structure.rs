//! Structure benchmark: every layer state of the three prototypes, the per-layer deflection table,
//! the time for all states, what the reuse between states saves, and the worst deflection with
//! DFS and with LFS orders (plus the sibling-order search).
//!
//! `cargo run --release --example bench_structure -- [--repeat N] [--strut-states] [--no-search]
//!  [--only two_branch|multi_branch|multi_level]`
//!
//! Each prototype has the default `PrototypeOptions`; `appg::pipeline::run` with default options
//! (then `order: Lfs`) gives its lattices. The time for all states is the best of `--repeat` runs
//! (default 3) of `StructureReport::analyse`. The reference without reuse is measured in the same
//! run: per state, the prefix assembled from scratch (element matrices, pattern), faer's AMD on the
//! state's own node graph, symbolic analysis, factorisation and solve. `--strut-states` adds the
//! two-branch prototype's state after every strut.

use appg::dfs::OrderKind;
use appg::lattice::Lattice;
use appg::monitor::Monitor;
use appg::pipeline::{self, PipelineOptions, PipelineResult};
use appg::prototype::{self, PrototypeOptions};
use appg::structure::assembly::{Assembly, FrameInput};
use appg::structure::frame::{Beam, Section};
use appg::structure::solve::{node_order, Outcome, StateQuery, StateSolver};
use appg::structure::{compare_orders, suggest_sibling_order, StructureOptions, StructureReport};
use appg::Mesh;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let repeat: usize = match args.iter().position(|a| a == "--repeat") {
        Some(i) => args.get(i + 1).ok_or("--repeat N")?.parse()?,
        None => 3,
    };
    let strut_states = args.iter().any(|a| a == "--strut-states");
    let search = !args.iter().any(|a| a == "--no-search");
    let only = args.iter().position(|a| a == "--only").and_then(|i| args.get(i + 1));
    let po = PrototypeOptions::default();
    let prototypes: [(&str, Mesh); 3] = [
        ("two_branch", prototype::two_branch(&po)?),
        ("multi_branch", prototype::multi_branch(&po)?),
        ("multi_level", prototype::multi_level(&po)?),
    ];
    let options = StructureOptions::default();
    println!(
        "structure options: {} | machine threads: {}",
        serde_json::to_string(&options)?,
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    for (name, mesh) in prototypes.iter().filter(|(n, _)| only.is_none_or(|o| o == n)) {
        let dfs = pipeline::run(mesh, &PipelineOptions::default())?;
        let lfs = pipeline::run(
            mesh,
            &PipelineOptions {
                order: OrderKind::Lfs,
                ..Default::default()
            },
        )?;
        bench_prototype(name, &dfs, &lfs, &options, repeat, search)?;
    }
    if strut_states {
        let dfs = pipeline::run(&prototypes[0].1, &PipelineOptions::default())?;
        let o = StructureOptions {
            strut_states: true,
            ..Default::default()
        };
        let start = Instant::now();
        let report = StructureReport::analyse(&dfs.lattice, &o, &Monitor::none())?;
        let s = report.stats;
        let states = s.sweep_states + s.sparse_states;
        println!(
            "\ntwo_branch strut states: {states} states in {:.2} s ({:.2} ms per state), largest front {} nodes, {:.1} MB stored; worst {:.4} mm",
            start.elapsed().as_secs_f64(),
            1e3 * start.elapsed().as_secs_f64() / states as f64,
            s.largest_front,
            s.stored_values as f64 * 8e-6,
            report.worst_deflection()
        );
    }
    Ok(())
}

fn bench_prototype(
    name: &str,
    dfs: &PipelineResult,
    lfs: &PipelineResult,
    options: &StructureOptions,
    repeat: usize,
    search: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let lattice = &dfs.lattice;
    let (mut best, mut best_cpu) = (f64::INFINITY, f64::INFINITY);
    let mut report = None;
    for _ in 0..repeat.max(1) {
        let (start, cpu) = (Instant::now(), cpu_s());
        let r = StructureReport::analyse(lattice, options, &Monitor::none())?;
        best = best.min(start.elapsed().as_secs_f64());
        best_cpu = best_cpu.min(cpu_s() - cpu);
        report = Some(r);
    }
    let report = report.ok_or("no run")?;
    let s = report.stats;
    println!(
        "\n== {name}: {} nodes ({} on the plate), {} struts, {} layer states",
        lattice.nodes.len(),
        (0..lattice.nodes.len() as u32).filter(|&n| lattice.on_plate(n)).count(),
        lattice.struts.len(),
        report.states.len()
    );
    println!(
        "all layer states: {best:.3} s wall, {best_cpu:.3} s on the CPU (best of {repeat}); sweep: assembly {:.3} s, eliminations + fronts {:.3} s, substitutions {:.3} s; largest front {} nodes; {:.1} MB stored; smallest pivot share {:.1e}; {} states by the sparse solver",
        s.values_s,
        s.numeric_s,
        s.solve_s,
        s.largest_front,
        s.stored_values as f64 * 8e-6,
        s.min_pivot_ratio,
        s.sparse_states
    );
    println!(
        "layer  curve  {{branch;layer}}  max defl. (mm)  node   z (mm)   pass (tol {} mm)",
        report.tolerance
    );
    for l in &report.layers {
        let (d, node, z) = l.max_displacement.map_or((0.0, String::from("-"), 0.0), |p| {
            (p.value, p.node.to_string(), lattice.nodes[p.node as usize].position.z)
        });
        println!(
            "{:>5}  {:>5}  {{{};{}}}{:>9}  {:>14.5}  {:>5}  {:>7.1}   {}",
            l.layer, l.curve, l.path[0], l.path[1], "", d, node, z, l.pass
        );
    }
    for &i in &report.worst {
        let st = &report.states[i];
        let p = st.max_displacement.ok_or("worst without peak")?;
        let r = st.max_rotation.ok_or("worst without rotation")?;
        println!(
            "worst: state {i} (layer {}, {} struts): {:.5} mm at node {} {:?}, rotation {:.2e} rad at node {}, compliance {:.3e} N mm",
            st.layer,
            st.struts,
            p.value,
            p.node,
            lattice.nodes[p.node as usize].path,
            r.value,
            r.node,
            st.compliance.unwrap_or(0.0)
        );
    }
    println!("pass: {} ({} unstable states)", report.pass, report.unstable.len());

    reference_without_reuse(lattice, options, best_cpu, &report)?;

    let outcomes = compare_orders(
        &[("dfs", &dfs.lattice), ("lfs", &lfs.lattice)],
        options,
        &Monitor::none(),
    )?;
    for o in &outcomes {
        let w = o.worst.as_ref().ok_or("no worst state")?;
        let p = w.max_displacement.ok_or("no peak")?;
        println!(
            "order {}: worst {:.5} mm at node {} in state after {} struts (layer {}), stable {}, pass {}",
            o.name, p.value, p.node, w.struts, w.layer, o.stable, o.pass
        );
    }
    if search {
        let start = Instant::now();
        let lattice_options = dfs.lattice.options.clone();
        let mut build = |o: &appg::dfs::Order| Lattice::build(&dfs.layers, &dfs.graph, o, &lattice_options);
        let found = suggest_sibling_order(
            &dfs.graph,
            &dfs.layers,
            &dfs.order,
            &mut build,
            options,
            &Monitor::none(),
        )?;
        println!(
            "sibling search ({:.2} s): current {:.5} mm",
            start.elapsed().as_secs_f64(),
            found.current.worst_deflection()
        );
        for c in &found.candidates {
            println!("  {:.5} mm  {}", c.worst_deflection(), c.name);
        }
        match &found.suggestion {
            Some(s) => println!("  suggestion: {} (gain {:?} mm)", s.description, s.gain),
            None => println!("  no sibling order lowers the worst deflection"),
        }
    }
    Ok(())
}

/// The same layer states with the sparse solver: once with what it reuses between states (one
/// assembly and AMD order, running sums, symbolic analysis while the size holds) and once from
/// scratch per state (its own assembly, AMD, symbolic analysis, factorisation, solve). Checks the
/// peaks against the sweep's and prints the time ratios.
fn reference_without_reuse(
    lattice: &Lattice,
    options: &StructureOptions,
    sweep_cpu: f64,
    report: &StructureReport,
) -> Result<(), Box<dyn std::error::Error>> {
    let positions: Vec<_> = lattice.nodes.iter().map(|n| n.position).collect();
    let fixed: Vec<bool> = (0..lattice.nodes.len() as u32).map(|n| lattice.on_plate(n)).collect();
    let members: Vec<[u32; 2]> = lattice.struts.iter().map(|s| [s.a, s.b]).collect();
    let p = options.material.properties();
    let beam = Beam {
        young_modulus: p.young_modulus,
        shear_modulus: p.shear_modulus,
        section: Section::circular(lattice.options.strut_diameter),
    };
    let input = |n: usize| FrameInput {
        positions: &positions,
        fixed: &fixed,
        members: &members[..n],
        beam,
        weight: options.strut_weight(lattice.options.strut_diameter),
    };
    let peak = |u: &[f64]| {
        u.chunks_exact(6)
            .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
            .fold(0.0, f64::max)
    };
    let mut worst_gap: f64 = 0.0;
    let mut check = |outcome: Outcome, state: &appg::structure::State| {
        if let (Outcome::Solved(s), Some(p)) = (outcome, state.max_displacement) {
            worst_gap = worst_gap.max((peak(&s.u) - p.value).abs() / p.value);
        }
    };

    let (start, cpu) = (Instant::now(), cpu_s());
    let whole = Assembly::new(&input(members.len()))?;
    let order = node_order(&whole)?;
    let mut reused = StateSolver::new(&whole, &order)?;
    for state in &report.states {
        let ranks = whole.ranks_touched(state.struts);
        let decoupled = vec![false; ranks];
        let q = StateQuery {
            members: state.struts,
            ranks,
            decoupled: &decoupled,
            loads: &[],
        };
        check(reused.solve(&q)?, state);
    }
    let (reused_s, reused_cpu) = (start.elapsed().as_secs_f64(), cpu_s() - cpu);
    let rs = reused.stats;

    let (start, cpu) = (Instant::now(), cpu_s());
    let mut scratch_values = 0;
    for state in &report.states {
        let asm = Assembly::new(&input(state.struts))?;
        let order = node_order(&asm)?;
        let mut solver = StateSolver::new(&asm, &order)?;
        let decoupled = vec![false; asm.n_ranks()];
        let q = StateQuery {
            members: state.struts,
            ranks: asm.n_ranks(),
            decoupled: &decoupled,
            loads: &[],
        };
        check(solver.solve(&q)?, state);
        scratch_values += solver.stats.factor_values;
    }
    let (scratch_s, scratch_cpu) = (start.elapsed().as_secs_f64(), cpu_s() - cpu);
    let n = report.states.len() as f64;
    println!(
        "sparse per state, reusing assembly, AMD order, running sums and symbolic analyses: {reused_s:.3} s wall, {reused_cpu:.3} s CPU (symbolic {:.3} s, numeric {:.3} s, solve {:.3} s; factor {:.0}k values per state)",
        rs.symbolic_s,
        rs.numeric_s,
        rs.solve_s,
        rs.factor_values as f64 / n / 1e3
    );
    println!(
        "sparse per state from scratch: {scratch_s:.3} s wall, {scratch_cpu:.3} s CPU (factor {:.0}k values per state with its own AMD)",
        scratch_values as f64 / n / 1e3
    );
    println!(
        "CPU time: the sweep ({sweep_cpu:.3} s) is {:.1}x faster than sparse with reuse, {:.1}x than from scratch; the sparse reuse alone saves {:.2}x; peaks agree within {worst_gap:.1e}",
        reused_cpu / sweep_cpu,
        scratch_cpu / sweep_cpu,
        scratch_cpu / reused_cpu
    );
    Ok(())
}

/// CPU time of this thread (s): the machine is shared, so wall time alone says little. Linux's
/// schedstat gives nanoseconds on the CPU; elsewhere 0.
fn cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|t| t.parse::<f64>().ok()))
        .map_or(0.0, |ns| ns * 1e-9)
}
