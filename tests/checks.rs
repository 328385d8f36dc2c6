//! The checks after the path, run by the pipeline when its options ask for them: the robot cell
//! simulation and the structure check of every printed state, and their sections of result.json.

use appg::export::json::ResultDocument;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions};
use appg::robot::{Level, RobotOptions};
use appg::structure::{StructureOptions, StructureReport};

fn checked_run() -> (appg::Mesh, PipelineOptions, pipeline::PipelineResult) {
    let mesh = prototype::two_branch(&PrototypeOptions {
        height: 350.0,
        ..PrototypeOptions::default()
    })
    .unwrap();
    let options = PipelineOptions::from_json(r#"{"robot": {}, "structure": {}}"#).unwrap();
    assert_eq!(options.robot, Some(RobotOptions::default()));
    assert_eq!(options.structure, Some(StructureOptions::default()));
    let result = pipeline::run(&mesh, &options).unwrap();
    (mesh, options, result)
}

#[test]
fn the_pipeline_runs_the_checks_it_is_asked_for_and_reports_them() {
    let (mesh, options, r) = checked_run();
    let stages: Vec<&str> = r.timings.iter().map(|t| t.stage.as_str()).collect();
    assert_eq!(&stages[stages.len() - 2..], ["robot cell", "structure"]);

    let sim = r.robot.as_ref().expect("robot section");
    let visits = r.path.visits.len();
    assert_eq!(sim.visit_rotation_deg.len(), visits);
    assert!(sim.summary.samples >= visits, "at least one sample per visit");
    assert!(
        sim.placement.feasible && sim.summary.reachable_share == 1.0,
        "{}",
        sim.placement.message
    );
    assert_eq!(
        sim.issue_summary.iter().map(|k| k.records).sum::<usize>(),
        sim.issues.len(),
        "every issue record is counted by its kind"
    );
    let errors = sim.issues.iter().filter(|i| i.level == Level::Error).count();
    assert_eq!(sim.summary.errors, errors);
    assert!(sim
        .issues
        .iter()
        .all(|i| (i.visit as usize) < visits && i.first_sample <= i.last_sample));

    // One state per printed layer step, in the order's sequence.
    let st = r.structure.as_ref().expect("structure section");
    assert_eq!(st.layers.len(), r.order.curves.len());
    let curves: Vec<u32> = st.layers.iter().map(|l| l.curve).collect();
    assert_eq!(curves, r.order.curves);
    assert_eq!(st.states.len(), r.order.curves.len());
    // The same check alone on the same lattice gives the same states.
    let alone = StructureReport::analyse(
        &r.lattice,
        &StructureOptions::default(),
        &appg::monitor::Monitor::none(),
    )
    .unwrap();
    assert_eq!(alone.states, st.states);

    let doc = serde_json::to_value(ResultDocument::of_run(&r, &mesh, &options)).unwrap();
    assert_eq!(doc["robot"]["summary"]["errors"], errors);
    assert_eq!(doc["robot"]["visit_rotation_deg"].as_array().unwrap().len(), visits);
    assert!(
        doc["robot"].get("samples").is_none(),
        "per-sample arrays stay out of result.json"
    );
    assert_eq!(doc["structure"]["states"].as_array().unwrap().len(), st.states.len());
    assert_eq!(doc["options"]["structure"]["tolerance"], 1.5);
}

#[test]
fn without_the_checks_asked_for_the_run_has_none() {
    let mesh = prototype::two_branch(&PrototypeOptions {
        height: 300.0,
        ..PrototypeOptions::default()
    })
    .unwrap();
    let r = pipeline::run(&mesh, &PipelineOptions::default()).unwrap();
    assert!(r.robot.is_none() && r.structure.is_none());
    assert!(r
        .timings
        .iter()
        .all(|t| t.stage != "robot cell" && t.stage != "structure"));
}

#[test]
fn bad_check_options_are_refused_by_their_place_before_any_stage_runs() {
    for (json, says) in [
        (r#"{"robot": {"tool": {"length": -1}}}"#, "robot.tool.length"),
        (
            r#"{"robot": {"margins": {"speed_fraction": 2}}}"#,
            "robot.margins.speed_fraction",
        ),
        (r#"{"structure": {"tolerance": 0}}"#, "structure.tolerance"),
        (r#"{"structure": {"material": "steel"}}"#, "unknown variant `steel`"),
        (r#"{"robot": {"arm": {"name": "kr6"}}}"#, "missing field"),
    ] {
        let e = PipelineOptions::from_json(json).unwrap_err().to_string();
        assert!(e.contains(says), "{json}: {e}");
    }
}
