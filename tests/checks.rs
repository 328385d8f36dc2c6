//! The checks after the path, run by the pipeline when its options ask for them: the robot cell
//! simulation and the structure check of every printed state, and their sections of result.json.

use appg::export::json::{BulkPlacement, ResultDocument};
use appg::export::settings::ExportSettings;
use appg::export::{ExportFile, ExportFormat, ExportInput};
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions};
use appg::robot::model::Model;
use appg::robot::MotionKind;
use appg::robot::{Level, RobotOptions};
use appg::structure::{StructureOptions, StructureReport};
use nalgebra::{Isometry3, Quaternion, Rotation3, UnitQuaternion, Vector3};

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

    let doc = serde_json::to_value(ResultDocument::of_run(&r, &mesh, &options, BulkPlacement::Inline)).unwrap();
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

/// The files of the run's path in `format` as its robot cell simulation ran it.
fn simulated_export(r: &pipeline::PipelineResult, format: ExportFormat, settings: &ExportSettings) -> Vec<ExportFile> {
    let input = ExportInput {
        path: &r.path,
        layers: None,
        graph: None,
        simulation: r.robot.as_ref(),
    };
    format.files(input, settings).unwrap()
}

/// The `{X .., Y .., Z .., A .., B .., C ..}` numbers of a KRL line.
fn numbers(line: &str) -> Vec<f64> {
    line.split(['{', '}', ','])
        .filter_map(|f| f.split_whitespace().nth(1)?.parse().ok())
        .collect()
}

#[test]
fn the_krl_of_a_simulated_path_is_the_simulated_program() {
    let (_, _, r) = checked_run();
    let sim = r.robot.as_ref().unwrap();
    let settings = ExportSettings {
        krl: appg::export::krl::KrlOptions {
            max_moves_per_file: usize::MAX,
            ..Default::default()
        },
        ..Default::default()
    };
    let files = simulated_export(&r, ExportFormat::Krl, &settings);
    let (src, dat) = (&files[0].text, &files[1].text);
    // It starts at the simulated first pose, not at a home with A5 = 0.
    assert!(src.contains("PTP APPG_START"), "{}", &src[..400]);
    let start_line = dat.lines().find(|l| l.contains("APPG_START=")).unwrap();
    let start = numbers(start_line);
    let first = sim.first_joints_deg().unwrap();
    for (a, b) in start.iter().zip(first) {
        assert!((a - b).abs() < 1e-3, "{start:?} vs {first:?}");
    }
    assert!(
        start[4].abs() > 1.0,
        "A5 of the start is off the wrist singularity: {start:?}"
    );
    // One LIN per printing, lift and descent motion, one PTP per transfer (plus start and end).
    let lins: Vec<&str> = src.lines().filter(|l| l.trim_start().starts_with("LIN ")).collect();
    let transfers = sim.motions.iter().filter(|m| m.kind == MotionKind::Transfer).count();
    assert_eq!(lins.len(), sim.motions.len() - transfers);
    assert_eq!(
        src.lines().filter(|l| l.trim_start().starts_with("PTP ")).count(),
        transfers + 2
    );
    // Every printing LIN holds the nozzle axis the simulation chose for its visit.
    let lin_motions = sim.motions.iter().filter(|m| m.kind != MotionKind::Transfer);
    let mut checked = 0;
    for (line, m) in lins.iter().zip(lin_motions) {
        if m.kind != MotionKind::Print {
            continue;
        }
        let n = numbers(line);
        let frame = Rotation3::from_euler_angles(n[5].to_radians(), n[4].to_radians(), n[3].to_radians());
        let axis = frame * Vector3::z();
        let v = m.visit as usize;
        let chosen = Vector3::new(
            sim.visit_axis[3 * v],
            sim.visit_axis[3 * v + 1],
            sim.visit_axis[3 * v + 2],
        );
        assert!(
            (axis - chosen.normalize()).norm() < 1e-4,
            "visit {v}: {axis:?} vs {chosen:?}"
        );
        checked += 1;
    }
    assert!(checked > 100, "{checked} printing moves checked");
}

/// The numbers of every `[...]` group of a RAPID robtarget `[[x,y,z],[q1..q4],[cf1,cf4,cf6,cfx],..]`.
fn robtarget(line: &str) -> Option<(Vector3<f64>, UnitQuaternion<f64>, [i32; 4])> {
    let start = line.find("[[")?;
    let groups: Vec<Vec<f64>> = line[start..]
        .split(']')
        .take(3)
        .map(|g| g.split(['[', ',']).filter_map(|x| x.trim().parse().ok()).collect())
        .collect();
    let [p, q, c] = [&groups[0], &groups[1], &groups[2]];
    let q = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
    Some((
        Vector3::new(p[0], p[1], p[2]),
        q,
        [c[0], c[1], c[2], c[3]].map(|v| v as i32),
    ))
}

#[test]
fn the_rapid_of_a_simulated_path_names_the_simulated_configuration_of_every_pose() {
    let (_, options, r) = checked_run();
    let (sim, robot) = (r.robot.as_ref().unwrap(), options.robot.as_ref().unwrap());
    let settings = ExportSettings {
        rapid: appg::export::rapid::RapidOptions {
            zone: "z200".into(),
            ..Default::default()
        },
        ..Default::default()
    };
    let module = &simulated_export(&r, ExportFormat::Rapid, &settings)[0].text;
    assert!(
        module.contains("ConfL \\On;"),
        "a simulated program monitors its configurations"
    );
    assert!(module.contains("MoveAbsJ appg_start, v100, fine"));
    assert!(
        module.contains("! zone z200 lowered to "),
        "the zone is bounded by the shortest move"
    );
    let transfers = sim.motions.iter().filter(|m| m.kind == MotionKind::Transfer).count();
    assert_eq!(module.matches("MoveAbsJ [[").count(), transfers);

    // The confdata pick exactly the simulated joints out of every IK solution and every turn.
    let model = Model::new(&robot.arm, &robot.tool.flange_to_tcp(), sim.placement.base.isometry());
    let lines = module
        .lines()
        .filter(|l| l.contains("MoveL [[") || l.contains("TriggL [["));
    let lin_motions = sim
        .motions
        .iter()
        .zip(&sim.motion_end_sample)
        .filter(|(m, _)| m.kind != MotionKind::Transfer);
    let mut checked = 0;
    for (line, (_, &end)) in lines.zip(lin_motions).step_by(7) {
        let (p, q, conf) = robtarget(line).unwrap();
        let flange = model.flange(&Isometry3::from_parts(p.into(), q));
        let simulated = sim.samples.joints_of(end as usize);
        let mut matching = Vec::new();
        for (_, joints) in model.opw.inverse(&flange).iter() {
            let deg = joints.map(f64::to_degrees);
            for turns in 0..27 {
                let mut a = deg;
                for (k, j) in [0, 3, 5].into_iter().enumerate() {
                    a[j] += 360.0 * ((turns / 3usize.pow(k as u32)) % 3) as f64 - 360.0;
                }
                let config = model.opw.configuration(&a.map(f64::to_radians));
                let cfx = 4 * i32::from(config.back()) + 2 * i32::from(config.elbow_down()) + i32::from(a[4] < 0.0);
                let quadrants = [a[0], a[3], a[5]].map(|x| (x / 90.0).floor() as i32);
                if quadrants == conf[..3] && cfx == conf[3] {
                    matching.push(a);
                }
            }
        }
        assert_eq!(matching.len(), 1, "{line}: {matching:?}");
        let error = matching[0]
            .iter()
            .zip(simulated)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(error < 1e-3, "{line}: {:?} vs the simulated {simulated:?}", matching[0]);
        checked += 1;
    }
    assert!(checked > 50, "{checked} poses checked");
}

#[test]
fn the_pictures_of_the_checks_show_every_joint_and_every_layer_step() {
    let (_, options, r) = checked_run();
    let (sim, robot) = (r.robot.as_ref().unwrap(), options.robot.as_ref().unwrap());
    let picture = appg::render::robot_picture(sim, &robot.arm, robot.margins.limit_deg).unwrap();
    let trajectories: Vec<usize> = picture
        .items
        .iter()
        .filter_map(|i| match i {
            appg::render::Item::Line { points, width, .. } if *width == 1.2 => Some(points.len()),
            _ => None,
        })
        .collect();
    assert_eq!(trajectories.len(), 6, "one trajectory per joint");
    // Bounded by the picture's columns, not by the samples.
    assert!(
        trajectories.iter().all(|&n| n > 100 && n <= 2 * 1500),
        "{trajectories:?}"
    );
    let mut svg = Vec::new();
    picture.write_svg(&mut svg).unwrap();
    assert!(svg.len() < 10_000_000, "{} bytes", svg.len());

    // The cell: the part inside the wrist centre's reach seen from above, errors marked.
    let cell = appg::render::cell_picture(sim, &r.path, robot).unwrap();
    let reach: Vec<&Vec<[f32; 2]>> = cell
        .items
        .iter()
        .filter_map(|i| match i {
            appg::render::Item::Line {
                points, closed: true, ..
            } => Some(points),
            _ => None,
        })
        .collect();
    let circle = reach[0];
    let centre = circle
        .iter()
        .fold([0.0f32; 2], |c, p| [c[0] + p[0], c[1] + p[1]])
        .map(|c| c / circle.len() as f32);
    let radius = ((circle[0][0] - centre[0]).powi(2) + (circle[0][1] - centre[1]).powi(2)).sqrt();
    let dots: Vec<[f32; 2]> = cell
        .items
        .iter()
        .filter_map(|i| match i {
            appg::render::Item::Disc { centre, radius, .. } if *radius == 1.5 => Some(*centre),
            _ => None,
        })
        .collect();
    assert!(dots.len() >= 200 && dots.len() <= 2 * 4000, "{} part dots", dots.len());
    let top_view = dots.iter().step_by(2);
    assert!(
        top_view
            .clone()
            .all(|d| ((d[0] - centre[0]).powi(2) + (d[1] - centre[1]).powi(2)).sqrt() <= radius + 1.0),
        "a feasible placement keeps every visit inside the reach"
    );
    let marks = cell
        .items
        .iter()
        .filter(|i| matches!(i, appg::render::Item::Disc { radius, .. } if *radius == 4.0))
        .count();
    let mut error_visits: Vec<u32> = sim
        .issues
        .iter()
        .filter(|i| i.level == Level::Error)
        .map(|i| i.visit)
        .collect();
    error_visits.sort_unstable();
    error_visits.dedup();
    let n = error_visits.len();
    let shown = n.div_ceil(n.div_ceil(400).max(1));
    assert_eq!(
        marks,
        2 * shown + 1,
        "both views mark the error visits, at most 400 (and the key)"
    );

    let st = r.structure.as_ref().unwrap();
    let worst = &st.states[st.worst[0]];
    let (_, u) = appg::structure::Analysis::new(&r.lattice, options.structure.as_ref().unwrap())
        .unwrap()
        .displacements(worst.struts)
        .unwrap();
    let peak = u
        .iter()
        .map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt())
        .fold(0.0, f64::max);
    assert!(
        (peak - worst.max_displacement.unwrap().value).abs() < 1e-9 * peak.max(1.0),
        "the state solved alone is the swept one"
    );
    let picture = appg::render::structure_picture(&r.lattice, st, &u).unwrap();
    let mut png = Vec::new();
    picture.write_png(&mut png).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}
