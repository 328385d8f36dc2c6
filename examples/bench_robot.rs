//! Robot cell benchmark: the paper's three prototypes through the default pipeline, then placed
//! automatically on the KR6 R900 sixx and simulated (issue 12's figures), plus the IK's speed.
//!
//! `cargo run --release --example bench_robot -- [--heights 700,600,500] [--only NAME] [--issues N]
//!  [--density full|braced|sparse] [--by-move] [--no-lean]`
//!
//! Per prototype and height: visits, samples, share reachable, configuration changes inside print
//! runs (and at PTP travels), worst |A5|, worst joint-limit margin, largest joint speed as a share
//! of its limit at the programmed 0.03 m/s, nozzle / arm / plate clearance (mm, capped at 25),
//! errors and warnings, the placement found, and the time of the placement search and of one
//! simulation: `sim_s` while the runner-up placement is simulated on the other thread, `alone_s`
//! the same simulation again at the placement found with nothing beside it (the one-core figure). `--no-lean` keeps the nozzle on the path's axes (the robot option
//! `free_lean` off). `--by-move` adds, per strut kind and direction of the move (up, down,
//! level within 3 mm), the share of its samples where the nozzle touches a strut, and how many
//! samples of the nozzle's collision stretches are worst against the strut being laid.

use appg::lattice::WeaveDensity;
use appg::monitor::Monitor;
use appg::options::Vocabulary;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions};
use appg::robot::model::tcp_pose;
use appg::robot::opw::Opw;
use appg::robot::{Arm, IssueKind, Placement, RobotOptions, Simulation, Worst};
use nalgebra::{Point3, Unit, Vector3};
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut heights = vec![700.0];
    let mut issues = 0usize;
    let mut only: Option<String> = None;
    let mut options = PipelineOptions::default();
    let mut by_move = false;
    let mut robot = RobotOptions::default();
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--heights" => {
                heights = args[i + 1].split(',').map(str::parse).collect::<Result<_, _>>()?;
                i += 1;
            }
            "--only" => {
                only = Some(args[i + 1].clone());
                i += 1;
            }
            "--issues" => {
                issues = args[i + 1].parse()?;
                i += 1;
            }
            "--by-move" => by_move = true,
            "--no-lean" => robot.free_lean = false,
            "--density" => {
                options.lattice.density = WeaveDensity::ALL
                    .iter()
                    .copied()
                    .find(|d| d.name() == args[i + 1])
                    .ok_or_else(|| format!("--density: one of {}", WeaveDensity::listing()))?;
                i += 1;
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
        i += 1;
    }
    ik_speed();
    type Builder = fn(&PrototypeOptions) -> appg::Result<appg::Mesh>;
    let builders: [(&str, Builder); 3] = [
        ("two_branch", prototype::two_branch),
        ("multi_branch", prototype::multi_branch),
        ("multi_level", prototype::multi_level),
    ];
    println!(
        "\n{:<13} {:>6} {:>6} {:>7} {:>6} {:>5} {:>5} {:>13} {:>15} {:>14} {:>7} {:>7} {:>7} {:>4} {:>5} {:>27} {:>6} {:>6} {:>7}",
        "prototype", "height", "visits", "samples", "reach%", "cfgR", "cfgT", "min|A5|deg", "limit deg(A)", "speed/lim(A)", "nozzle", "arm", "plate", "err", "warn", "base x,y,z,A", "place", "sim_s", "alone_s"
    );
    for (name, build) in builders {
        if only.as_ref().is_some_and(|o| o != name) {
            continue;
        }
        for &height in &heights {
            let mesh = build(&PrototypeOptions {
                height,
                ..PrototypeOptions::default()
            })?;
            // A height whose branches are too thin for the lattice is a row, not the end of the run.
            let result = match pipeline::run(&mesh, &options) {
                Ok(r) => r,
                Err(e) => {
                    println!("{name:<13} {height:>6.0} the pipeline fails at this height: {e}");
                    continue;
                }
            };
            let sim = Simulation::run(&result.lattice, &result.path, &robot, &Monitor::none())?;
            let s = &sim.summary;
            let b = &sim.placement.base;
            let at_base = RobotOptions {
                placement: Placement::Base(*b),
                ..robot.clone()
            };
            let alone = Simulation::run(&result.lattice, &result.path, &at_base, &Monitor::none())?;
            println!(
                "{name:<13} {height:>6.0} {:>6} {:>7} {:>6.2} {:>5} {:>5} {:>13} {:>15} {:>14} {:>7} {:>7} {:>7} {:>4} {:>5} {:>27} {:>6.2} {:>6.3} {:>7.3}",
                result.path.visits.len(),
                s.samples,
                100.0 * s.reachable_share,
                s.config_changes_in_runs,
                s.config_changes_at_travels,
                value(s.worst_wrist, 1),
                joint_value(s.worst_limit_margin, 1),
                joint_value(s.max_speed_ratio, 3),
                value(s.min_nozzle_clearance, 2),
                value(s.min_arm_clearance, 1),
                value(s.min_plate_clearance, 1),
                s.errors,
                s.warnings,
                format!("{:.0},{:.0},{:.0},{:.1}", b.x, b.y, b.z, b.a),
                s.placement_s,
                s.simulation_s,
                alone.summary.simulation_s,
            );
            if !sim.placement.feasible {
                println!("    placement: {}", sim.placement.message);
            }
            for line in sim.issue_summary.iter().map(|k| &k.line) {
                println!("    {line}");
            }
            for issue in sim.issues.iter().take(issues) {
                println!("      {issue:?}");
            }
            if by_move {
                print_touches_by_move(&result.path, &sim);
            }
        }
    }
    Ok(())
}

/// Per strut kind and direction of the move into a visit, its samples and the share of them
/// with a negative nozzle clearance.
fn print_touches_by_move(path: &appg::path::Path, sim: &Simulation) {
    let mut rows: std::collections::BTreeMap<String, (usize, usize)> = Default::default();
    let s = &sim.samples;
    for i in 0..s.len() {
        let v = s.visit[i] as usize;
        if v == 0 {
            continue;
        }
        let dz = path.visits[v].position.z - path.visits[v - 1].position.z;
        let way = if dz > 3.0 {
            "up"
        } else if dz < -3.0 {
            "down"
        } else {
            "level"
        };
        let row = rows.entry(format!("{} {way}", path.visits[v].kind.name())).or_default();
        row.0 += 1;
        row.1 += usize::from(s.nozzle_clearance[i] < 0.0);
    }
    for (move_kind, (n, touching)) in rows {
        let share = 100.0 * touching as f64 / n as f64;
        println!("      {move_kind:<26} {n:>7} samples, nozzle touching in {share:5.1}%");
    }
    // Collision stretches whose worst sample is against the strut being laid.
    let (mut laid, mut all) = (0, 0);
    for i in sim.issues.iter().filter(|i| i.kind == IssueKind::NozzleCollision) {
        let n = i.last_sample - i.first_sample + 1;
        all += n;
        if i.other_strut.is_some() && i.other_strut == i.strut {
            laid += n;
        }
    }
    println!("      nozzle collision stretches: {all} samples, {laid} of them worst against the strut being laid");
}

fn value(w: Option<Worst>, digits: usize) -> String {
    w.map_or("-".into(), |w| format!("{:.*}@{}", digits, w.value, w.visit))
}

fn joint_value(w: Option<Worst>, digits: usize) -> String {
    w.map_or("-".into(), |w| {
        format!("{:.*}(A{})@{}", digits, w.value, w.joint.unwrap_or(0) + 1, w.visit)
    })
}

/// IK and FK per pose on one thread, over poses in front of the arm.
fn ik_speed() {
    let arm = Arm::kr6_r900_sixx();
    let opw = Opw::new(&arm);
    let n = 200_000;
    let down = Unit::new_normalize(Vector3::new(0.2, 0.1, -1.0));
    let poses: Vec<_> = (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            let tip = Point3::new(
                400.0 + 300.0 * t,
                -200.0 + 400.0 * (7.0 * t).fract(),
                100.0 + 500.0 * (13.0 * t).fract(),
            );
            tcp_pose(&tip, &down, 6.0 * t)
        })
        .collect();
    let t = Instant::now();
    let mut found = 0u32;
    for p in &poses {
        found += black_box(opw.inverse(black_box(p))).count();
    }
    let ik = t.elapsed().as_secs_f64() / n as f64;
    let q = [0.3, -1.2, 1.4, 0.2, 0.7, -0.4];
    let t = Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        let mut qi = q;
        qi[0] += i as f64 * 1e-6;
        acc += black_box(opw.forward(black_box(&qi))).translation.x;
    }
    let fk = t.elapsed().as_secs_f64() / n as f64;
    black_box(acc);
    println!(
        "IK: {:.3} us per pose (all 8 branches, {:.2} solutions on average); FK: {:.3} us; IK/FK = {:.2}",
        ik * 1e6,
        f64::from(found) / n as f64,
        fk * 1e6,
        ik / fk
    );
}
