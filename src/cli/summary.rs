//! What `run` and `demo` print: the Table 1 row (next to the paper's for the demo), the stage
//! times and the files; or, with `--json`, a machine-readable summary.

use appg::lattice::WeaveDensity;
use appg::options::Vocabulary;
use appg::path::Figures;
use appg::pipeline::PipelineResult;
use std::path::PathBuf;

/// The paper's Table 1 row for its method (APSP) on the 700 mm two-branch prototype, with the
/// path length per node it implies (106,739 mm / 2628 nodes); "-" where the paper gives nothing.
const PAPER: [(&str, &str); 8] = [
    ("CT (s)", "2.4"),
    ("L_path (mm)", "106739"),
    ("L_path / N_node (mm)", "40.6"),
    ("Time_unit (s)", "50"),
    ("N_layer (levels; curves)", "31"),
    ("N_node", "2628"),
    ("struts per node", "-"),
    ("mean L_strut (mm)", "-"),
];

/// One run's figures in the rows of [`PAPER`].
fn column(f: &Figures) -> [String; 8] {
    let per_node = |x: f64| x / f.n_node.max(1) as f64;
    [
        format!("{:.3}", f.ct_s),
        format!("{:.0}", f.l_path_mm),
        format!("{:.1}", per_node(f.l_path_mm)),
        format!("{:.1}", f.time_unit_s),
        format!("{}; {}", f.n_level, f.n_layer),
        f.n_node.to_string(),
        format!("{:.2}", per_node(f.n_strut as f64)),
        format!("{:.1}", f.mean_strut_mm),
    ]
}

/// Prints the Table 1 figures; the demo's table also has the runs at the other weave densities
/// (`compare`) and the paper's row.
pub fn print_table(r: &PipelineResult, compare: &[(WeaveDensity, Figures)]) {
    let f = &r.figures;
    let ours = column(f);
    if compare.is_empty() {
        println!("Table 1 figures                          appg");
        for ((name, _), value) in PAPER.iter().zip(&ours) {
            println!("  {name:<38} {value}");
        }
    } else {
        let mut head = format!(
            "{:<48} {:<11}",
            "Table 1 (700 mm two-branch, paper's parameters)", "full"
        );
        for (d, _) in compare {
            head += &format!(" {:<11}", d.name());
        }
        println!("{head} paper (APSP)");
        let others: Vec<[String; 8]> = compare.iter().map(|(_, f)| column(f)).collect();
        for (i, (name, paper)) in PAPER.iter().enumerate() {
            let mut line = format!("  {name:<46} {:<11}", ours[i]);
            for o in &others {
                line += &format!(" {:<11}", o[i]);
            }
            println!("{line} {paper}");
        }
        println!("  N_layer: the field's levels, then the curves over all branches (the paper does not say which its 31 counts)");
        for (d, f) in compare {
            let verdict = match f.n_violations {
                0 => "printable".to_string(),
                n => format!("NOT printable: {n} violations"),
            };
            println!(
                "  {}: {} struts, {} travels, {verdict}",
                d.name(),
                f.n_strut,
                f.n_travel
            );
        }
        println!("  full (the default, written below):");
    }
    println!(
        "  struts {} ({} mm extruded), travels {} ({:.0} mm), max tilt {:.1} deg",
        f.n_strut, f.extruded_mm as u64, f.n_travel, f.travel_mm, f.max_tilt_deg
    );
    println!(
        "  branch joints {} (a layer carrying several branches), merges {} (several branches carried into one)",
        r.lattice.joints.len(),
        r.lattice.merges.len()
    );
    let violations = &r.path.report.violations;
    if violations.is_empty() {
        println!("  printable: every strut in range, supported, tilt within the clamp");
    } else {
        println!("  NOT printable: {} violations (see result.json)", violations.len());
    }
    for line in checks(r) {
        println!("  {line}");
    }
    let stages: Vec<String> = r
        .timings
        .iter()
        .map(|t| format!("{} {:.1} ms", t.stage, t.seconds * 1e3))
        .collect();
    println!("  stage times: {}", stages.join(", "));
    for w in &r.warnings {
        println!("  warning: {w}");
    }
}

/// One line per check the run made: the robot cell's verdict with its worst figures and issue
/// totals, the structure's largest deflection.
fn checks(r: &PipelineResult) -> Vec<String> {
    let mut lines = Vec::new();
    if let Some(sim) = &r.robot {
        let s = &sim.summary;
        let b = &sim.placement.base;
        let worst = |w: Option<appg::robot::Worst>, unit: &str| {
            w.map_or("-".to_string(), |w| {
                format!("{:.1} {unit} at visit {}", w.value, w.visit)
            })
        };
        lines.push(format!(
            "robot cell: {} errors, {} warnings; base x {:.0} y {:.0} z {:.0} mm, A {:.1} deg ({}); {:.1}% reachable, \
             {} configuration changes in runs, |A5| >= {}, nozzle clearance {}, program {:.0} s",
            s.errors,
            s.warnings,
            b.x,
            b.y,
            b.z,
            b.a,
            if sim.placement.automatic { "automatic" } else { "given" },
            100.0 * s.reachable_share,
            s.config_changes_in_runs,
            worst(s.worst_wrist, "deg"),
            worst(s.min_nozzle_clearance, "mm"),
            s.time_s
        ));
        if !sim.placement.feasible {
            lines.push(format!("robot cell: {}", sim.placement.message));
        }
        lines.extend(sim.issue_summary.iter().map(|k| format!("robot cell: {}", k.line)));
    }
    if let Some(st) = &r.structure {
        let worst = st.worst.first().and_then(|&i| st.states[i].max_displacement);
        lines.push(format!(
            "structure: {} over {} states ({:.2} s); largest deflection {} (tolerance {} mm); {} states without support",
            if st.pass { "stands" } else { "does NOT stand" },
            st.states.len(),
            st.seconds,
            worst.map_or("-".to_string(), |p| format!("{:.3} mm at node {}", p.value, p.node)),
            st.tolerance,
            st.unstable.len()
        ));
    }
    lines
}

/// The files written, and the time that took (exports and pictures, outside CT).
pub fn print_files(written: &[(String, Vec<PathBuf>)], export_s: f64) {
    println!("Files (written in {export_s:.3} s, not part of CT):");
    for (what, paths) in written {
        let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        let shown = if names.len() > 4 {
            format!("{} ... ({} files)", names[..2].join(", "), names.len())
        } else {
            names.join(", ")
        };
        println!("  {what:<30} {shown}");
    }
}

/// The `--json` summary of a run.
pub fn json(r: &PipelineResult, written: &[(String, Vec<PathBuf>)], export_s: f64) -> serde_json::Value {
    let f = &r.figures;
    let files: Vec<String> = written
        .iter()
        .flat_map(|(_, p)| p.iter().map(|p| p.display().to_string()))
        .collect();
    serde_json::json!({
        "n_layer": f.n_layer,
        "n_node": f.n_node,
        "n_strut": f.n_strut,
        "l_path_mm": f.l_path_mm,
        "time_unit_s": f.time_unit_s,
        "mean_strut_mm": f.mean_strut_mm,
        "ct_s": f.ct_s,
        "export_s": export_s,
        "violations": r.path.report.violations,
        "printable": r.path.report.violations.is_empty(),
        "robot": r.robot.as_ref().map(|s| serde_json::json!({
            "errors": s.summary.errors,
            "warnings": s.summary.warnings,
            "feasible": s.placement.feasible,
            "base": s.placement.base,
        })),
        "structure": r.structure.as_ref().map(|s| serde_json::json!({
            "pass": s.pass,
            "max_displacement_mm": s.worst.first().and_then(|&i| s.states[i].max_displacement).map(|p| p.value),
        })),
        "timings": r.timings,
        "warnings": r.warnings,
        "files": files,
    })
}
