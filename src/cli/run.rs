//! `appg run` and `appg demo`: the whole pipeline, every export, the summary.

use super::progress::Progress;
use super::{outputs, summary};
use appg::export::json::BulkPlacement;
use appg::export::settings::ExportSettings;
use appg::lattice::WeaveDensity;
use appg::options::Vocabulary;
use appg::path::Figures;
use appg::pipeline::{run_monitored, PipelineOptions, PipelineResult};
use appg::prototype::{Preset, PrototypeOptions};
use appg::{Mesh, Result};
use std::path::Path;

/// Where and how a run reports: its output directory, where the field goes, the summary's form.
pub struct Report<'a> {
    pub out: &'a Path,
    pub bulk: BulkPlacement,
    /// A JSON summary on stdout instead of the table.
    pub json: bool,
    /// The demo's table: appg's figures next to these (the same run at other weave densities)
    /// and the paper's Table 1 row; none for a plain run.
    pub compare: &'a [(WeaveDensity, Figures)],
}

fn run_mesh(
    mesh: &Mesh,
    options: &PipelineOptions,
    settings: &ExportSettings,
    report: &Report,
    progress: &Progress,
) -> Result<Verdict> {
    let result = run_monitored(mesh, options, &mut |p| progress.report(&p), None)?;
    progress.note(&format!("writing exports into {}", report.out.display()));
    // CT counts the stages only; the exports and pictures are timed apart.
    let started = std::time::Instant::now();
    let written = outputs::write_all(report.out, mesh, options, settings, &result, report.bulk)?;
    let export_s = started.elapsed().as_secs_f64();
    if report.json {
        println!("{}", summary::json(&result, &written, export_s));
    } else {
        summary::print_table(&result, report.compare);
        summary::print_files(&written, export_s);
    }
    Ok(Verdict::of(&result))
}

/// What a finished run says about printing: the checks that failed (none: printable). A run with
/// failed checks still writes every output; its exit code (3) lets a script tell.
pub struct Verdict {
    pub failed: Vec<String>,
}

impl Verdict {
    pub fn printable() -> Verdict {
        Verdict { failed: Vec::new() }
    }

    fn of(r: &PipelineResult) -> Verdict {
        let mut failed = Vec::new();
        let violations = r.path.report.violations.len();
        if violations > 0 {
            failed.push(format!("the path has {violations} violations"));
        }
        if let Some(sim) = r.robot.as_ref().filter(|s| s.summary.errors > 0) {
            failed.push(format!("the robot cell found {} errors", sim.summary.errors));
        }
        if let Some(st) = r.structure.as_ref().filter(|s| !s.pass) {
            let worst = st.worst.first().and_then(|&i| st.states[i].max_displacement);
            let why = match (st.unstable.len(), worst) {
                (0, Some(p)) => format!("deflects {:.2} mm at node {}", p.value, p.node),
                (n, _) => format!("{n} states without support"),
            };
            failed.push(format!(
                "the structure check failed: it {why}, tolerance {} mm",
                st.tolerance
            ));
        }
        Verdict { failed }
    }
}

pub fn run(
    mesh: &Path,
    options: &PipelineOptions,
    settings: &ExportSettings,
    report: &Report,
    progress: &Progress,
) -> Result<Verdict> {
    progress.note(&format!("reading {}", mesh.display()));
    let mesh = Mesh::load(mesh)?;
    run_mesh(&mesh, options, settings, report, progress)
}

/// The README's main job: the paper's experiment on the 700 mm two-branch prototype, at the
/// default (full) weave density, with the other densities' figures next to it.
pub fn demo(out: &Path, progress: &Progress) -> Result<Verdict> {
    progress.note("building the two-branch prototype (700 mm)");
    let mesh = Preset::TwoBranch.build(&PrototypeOptions::default(), &appg::monitor::Monitor::none())?;
    std::fs::create_dir_all(out).map_err(|e| appg::Error::Io {
        path: out.display().to_string(),
        message: format!("cannot create the output directory: {e}"),
    })?;
    let mesh_path = out.join("two_branch.obj");
    super::prototype::write_mesh(&mesh, &mesh_path)?;
    progress.note("the other weave densities, for their columns");
    let compare = WeaveDensity::ALL[1..]
        .iter()
        .map(|&d| {
            Ok((
                d,
                appg::pipeline::run(&mesh, &PipelineOptions::paper_experiment(d))?.figures,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    let verdict = run_mesh(
        &mesh,
        &PipelineOptions::paper_experiment(WeaveDensity::Full),
        &ExportSettings::default(),
        &Report {
            out,
            bulk: BulkPlacement::Companion,
            json: false,
            compare: &compare,
        },
        progress,
    )?;
    println!("  {:<30} {}", "input mesh", mesh_path.display());
    println!("Picture of the lattice: {}", out.join("lattice.png").display());
    Ok(verdict)
}
