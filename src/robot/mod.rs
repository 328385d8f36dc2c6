//! Robot cell: whether an arm can print the path, and how (issue 12). The path's visits become
//! nozzle poses in a placed part frame (the lab's base frame or an automatic placement), the free
//! rotation about the nozzle axis (and a tilt inside the path's cone) is chosen to keep the arm
//! away from its limits and singularities, travels rise above the printed part, and the whole
//! program is simulated in joint space at <= 1 mm / 1 deg: reach, absolute limits, singularity
//! margins, joint speeds, and the nozzle's and the arm's clearance to everything printed so far.
//! Every problem is reported, with where it is and what would fix it.

pub mod arm;
pub mod bvh;
pub mod cell;
pub mod collision;
pub mod distance;
pub mod free_rotation;
pub mod issues;
pub mod joints;
pub mod lean;
pub mod model;
pub mod opw;
pub mod placement;
pub mod simulate;
pub mod tilt;
pub mod tool;
pub mod travel;

pub use arm::{Arm, LinkRadii};
pub use cell::{BaseFrame, Cell, Placement};
pub use issues::{Issue, IssueKind, KindSummary, Level};
pub use opw::Configuration;
pub use simulate::Samples;
pub use tool::Tool;
pub use travel::{Motion, MotionKind};

use crate::error::{Error, Result};
use crate::lattice::Lattice;
use crate::monitor::Monitor;
use crate::path::Path;
use collision::Collider;
use free_rotation::{Candidate, Choice, Problem, Programme};
use model::{tcp_pose, Model};
use nalgebra::{Isometry3, Rotation3, Unit, Vector3};
use opw::Joints;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The margins a printable program keeps (robot-cell.md's goal table, rows 3-6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Margins {
    /// Distance from every absolute joint limit (deg).
    pub limit_deg: f64,
    /// |A5| from the wrist singularity (deg); visose/Robots errors only below 0.71.
    pub wrist_deg: f64,
    /// A3 from the stretched elbow (deg).
    pub elbow_deg: f64,
    /// Wrist centre from the A1 axis (mm).
    pub shoulder_mm: f64,
    /// Largest joint speed as a share of its limit at the programmed tool speed.
    pub speed_fraction: f64,
    /// Largest joint step per mm of path (deg/mm), A1..A6.
    pub step_deg_per_mm: [f64; 6],
}

impl Default for Margins {
    fn default() -> Self {
        Margins {
            limit_deg: 5.0,
            wrist_deg: 5.0,
            elbow_deg: 5.0,
            shoulder_mm: 50.0,
            speed_fraction: 0.5,
            step_deg_per_mm: [2.0, 2.0, 2.0, 5.0, 5.0, 5.0],
        }
    }
}

/// How finely the motions are sampled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Sampling {
    /// Longest step along a LIN (mm).
    pub max_step_mm: f64,
    /// Largest nozzle rotation per LIN step, and largest joint step of a PTP (deg).
    pub max_step_deg: f64,
}

impl Default for Sampling {
    fn default() -> Self {
        Sampling {
            max_step_mm: 1.0,
            max_step_deg: 1.0,
        }
    }
}

/// Everything the robot cell needs besides the path. The printing speeds and the tilt cone are
/// the path's (`PathOptions`), read from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotOptions {
    /// The arm (JSON: every field; default the KR6 R900 sixx).
    pub arm: Arm,
    pub tool: Tool,
    pub cell: Cell,
    pub placement: Placement,
    pub margins: Margins,
    pub sampling: Sampling,
    /// Use the free rotation about the nozzle axis (false: every visit keeps the exports'
    /// reference frame, as the programs are written today).
    pub free_rotation: bool,
    /// Tilt the nozzle inside the path's tilt cone where the rotation alone leaves a margin short.
    pub free_tilt: bool,
    /// Lean the nozzle away from the strut it lays, inside the path's tilt cone, where that strut
    /// would touch the nozzle above its free tip (a downward move), as far as the joints allow.
    pub free_lean: bool,
    /// Height of travels above the highest strut printed so far (mm).
    pub travel_clearance: f64,
    /// Orientation speed for reorienting steps (deg/s): KUKA's `$VEL.ORI1`, the KRL export's
    /// default 200.
    pub orientation_speed_deg_s: f64,
}

impl Default for RobotOptions {
    fn default() -> Self {
        RobotOptions {
            arm: Arm::kr6_r900_sixx(),
            tool: Tool::default(),
            cell: Cell::default(),
            placement: Placement::Auto,
            margins: Margins::default(),
            sampling: Sampling::default(),
            free_rotation: true,
            free_tilt: true,
            free_lean: true,
            travel_clearance: 30.0,
            orientation_speed_deg_s: 200.0,
        }
    }
}

/// Rotation steps per turn of the free rotation: 15 deg, finer than the margins it steers.
const ROTATION_BINS: usize = 24;
/// Largest change of the free rotation between consecutive visits of a run, in steps (30 deg
/// over a strut of >= 10 mm at 30 mm/s is A6 at under a tenth of its speed).
const ROTATION_WINDOW: usize = 2;
/// More samples than this is refused (memory of the per-sample arrays: about 20 GB).
const MAX_SAMPLES: f64 = 1.0e8;

impl RobotOptions {
    pub fn validate(&self) -> Result<()> {
        self.arm.validate()?;
        self.tool.validate()?;
        self.cell.validate()?;
        if let Placement::Base(b) = &self.placement {
            b.validate()?;
        }
        let reach = self.arm.a1 + self.arm.wrist_reach() + self.arm.c4;
        if self.tool.length >= reach {
            return invalid(format!(
                "tool.length {} mm is longer than the arm's reach ({reach:.0} mm to the flange)",
                self.tool.length
            ));
        }
        let m = &self.margins;
        for (name, v, most) in [
            ("limit_deg", m.limit_deg, 180.0),
            ("wrist_deg", m.wrist_deg, 180.0),
            ("elbow_deg", m.elbow_deg, 180.0),
            ("shoulder_mm", m.shoulder_mm, 10_000.0),
        ] {
            if !(v.is_finite() && (0.0..=most).contains(&v)) {
                return invalid(format!("margins.{name} must be in [0, {most}], got {v}"));
            }
        }
        if !(m.speed_fraction.is_finite() && m.speed_fraction > 0.0 && m.speed_fraction <= 1.0) {
            return invalid(format!(
                "margins.speed_fraction must be in (0, 1], got {}",
                m.speed_fraction
            ));
        }
        if let Some(j) = m.step_deg_per_mm.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return invalid(format!(
                "margins.step_deg_per_mm[{j}] must be > 0, got {}",
                m.step_deg_per_mm[j]
            ));
        }
        let s = &self.sampling;
        if !(s.max_step_mm.is_finite() && s.max_step_mm >= 0.01 && s.max_step_mm <= 100.0) {
            return invalid(format!(
                "sampling.max_step_mm must be in [0.01, 100] mm, got {}",
                s.max_step_mm
            ));
        }
        if !(s.max_step_deg.is_finite() && s.max_step_deg >= 0.01 && s.max_step_deg <= 45.0) {
            return invalid(format!(
                "sampling.max_step_deg must be in [0.01, 45] deg, got {}",
                s.max_step_deg
            ));
        }
        if !(self.travel_clearance.is_finite() && (0.0..=10_000.0).contains(&self.travel_clearance)) {
            return invalid(format!(
                "travel_clearance must be in [0, 10000] mm, got {}",
                self.travel_clearance
            ));
        }
        crate::error::require_positive("orientation_speed_deg_s", self.orientation_speed_deg_s)
    }
}

fn invalid<T>(message: String) -> Result<T> {
    Err(Error::InvalidArgument(message))
}

/// The placement used and how it was found.
#[derive(Debug, Clone, Serialize)]
pub struct PlacementReport {
    /// The part frame in the robot's base frame (KUKA `BASE_DATA`).
    pub base: BaseFrame,
    pub automatic: bool,
    /// Every visit is reachable at the placement (all configurations considered).
    pub feasible: bool,
    /// Visits out of reach, worst first (at most [`MISSES_LISTED`]), and how many in all.
    pub out_of_reach: Vec<placement::Miss>,
    pub out_of_reach_count: usize,
    /// Where nothing fits: the largest scale of the part that fits this arm, and the wrist-centre
    /// reach (mm, shoulder to wrist) an arm would need at this placement.
    pub suggested_scale: Option<f64>,
    pub required_wrist_reach_mm: Option<f64>,
    /// Placements simulated in full to pick this one.
    pub simulated: usize,
    pub message: String,
}

/// Visits listed in a placement report's `out_of_reach`.
pub const MISSES_LISTED: usize = 20;

/// Where a worst value is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Worst {
    pub value: f64,
    pub sample: u32,
    pub visit: u32,
    pub joint: Option<u8>,
}

/// The figures of a simulation.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub samples: usize,
    /// Share of samples reachable (IK and inside the absolute limits).
    pub reachable_share: f64,
    /// Configuration changes inside print runs and LIN travels (each impossible as a LIN), and
    /// at PTP travels (fine, with the retract).
    pub config_changes_in_runs: usize,
    pub config_changes_at_travels: usize,
    pub worst_limit_margin: Option<Worst>,
    pub worst_wrist: Option<Worst>,
    pub worst_elbow: Option<Worst>,
    pub worst_shoulder: Option<Worst>,
    /// Over LIN samples: the largest joint speed share of its limit and joint step per mm.
    pub max_speed_ratio: Option<Worst>,
    pub max_step_per_mm: Option<Worst>,
    pub min_nozzle_clearance: Option<Worst>,
    pub min_arm_clearance: Option<Worst>,
    pub min_plate_clearance: Option<Worst>,
    /// Program time at the programmed speeds (s).
    pub time_s: f64,
    pub errors: usize,
    pub warnings: usize,
    /// Wall time of the simulation itself, and of the placement search (s).
    pub simulation_s: f64,
    pub placement_s: f64,
}

/// The result: placement, per-visit states, motions, per-sample joints and margins, issues.
#[derive(Debug, Clone, Serialize)]
pub struct Simulation {
    pub placement: PlacementReport,
    /// Per visit: free rotation (deg, about tool Z from the reference frame of
    /// [`model::reference_frame`]), the nozzle axis used (x, y, z; the path's unless tilted),
    /// its tilt from the path's axis (deg), configuration bits and the sample it is reached at.
    pub visit_rotation_deg: Vec<f64>,
    pub visit_axis: Vec<f64>,
    pub visit_tilt_deg: Vec<f64>,
    pub visit_config: Vec<u8>,
    pub visit_sample: Vec<u32>,
    /// The program's motions (print LINs, lifts, PTP transfers, descents) with their poses.
    pub motions: Vec<Motion>,
    pub motion_end_sample: Vec<u32>,
    pub samples: Samples,
    pub issues: Vec<Issue>,
    pub issue_summary: Vec<KindSummary>,
    pub summary: Summary,
}

impl Simulation {
    /// Places the part (or takes the given base frame) and simulates the whole path.
    pub fn run(lattice: &Lattice, path: &Path, options: &RobotOptions, monitor: &Monitor) -> Result<Simulation> {
        options.validate()?;
        check_path(lattice, path, options)?;
        let started = Instant::now();
        let plate = options.cell.plate_rect(lattice.nodes.iter().map(|n| n.position));
        let model = Model::new(&options.arm, &options.tool.flange_to_tcp(), Isometry3::identity());
        let collider = Collider::new(lattice, &options.tool, lattice.options.strut_diameter, plate);
        match &options.placement {
            Placement::Base(b) => {
                let placed = model.placed(b.isometry());
                let mut sim = simulate_at(&placed, &collider, lattice, path, options, monitor)?;
                sim.placement = report(&placed, path, *b, false, 1, None)?;
                sim.summary.simulation_s = started.elapsed().as_secs_f64();
                Ok(sim)
            }
            Placement::Auto => {
                let centre = [(plate[0] + plate[2]) / 2.0, (plate[1] + plate[3]) / 2.0];
                let lifts = travel::lift_poses(lattice, path, options.travel_clearance);
                let part = placement::Part {
                    visits: &path.visits,
                    lifts: &lifts,
                    plate,
                    centre,
                };
                let c = &options.cell;
                let ranked = placement::search(&model, &part, c.plate_z, c.max_riser, &options.margins, monitor)?;
                let placement_s = started.elapsed().as_secs_f64();
                let leaders: Vec<BaseFrame> = ranked.iter().take(2).map(|cand| cand.base(centre)).collect();
                let simulate = |base: &BaseFrame, monitor: &Monitor| {
                    let placed = model.placed(base.isometry());
                    let t = Instant::now();
                    simulate_at(&placed, &collider, lattice, path, options, monitor).map(|mut sim| {
                        sim.summary.simulation_s = t.elapsed().as_secs_f64();
                        (sim, *base)
                    })
                };
                // The leaders are independent: the runner-up on a second thread, which polls the
                // cancel token and reports no progress of its own.
                let token = monitor.cancel_token();
                let (first, second) = std::thread::scope(|s| {
                    let second = leaders
                        .get(1)
                        .map(|base| s.spawn(move || simulate(base, &Monitor::new(&mut |_| {}, token))));
                    let first = leaders.first().map(|base| simulate(base, monitor)).transpose();
                    let second = second.map(|h| {
                        h.join()
                            .unwrap_or_else(|_| Err(Error::SolverFailed("a placement's simulation panicked".into())))
                    });
                    (first, second.transpose())
                });
                let mut best: Option<(Simulation, BaseFrame)> = first?;
                if let Some((sim, base)) = second? {
                    if best.as_ref().is_none_or(|(b, _)| better(&sim.summary, &b.summary)) {
                        best = Some((sim, base));
                    }
                }
                let (mut sim, base) = best.ok_or_else(|| {
                    Error::InvalidArgument(
                        "automatic placement found no position where the plate clears the arm's base".into(),
                    )
                })?;
                let placed = model.placed(base.isometry());
                let scale = if placement::reachable(ranked[0].score) {
                    None
                } else {
                    placement::fitting_scale(&model, &part, c.plate_z, c.max_riser, &options.margins)?
                };
                sim.placement = report(&placed, path, base, true, leaders.len(), scale)?;
                sim.summary.placement_s = placement_s;
                Ok(sim)
            }
        }
    }

    /// Axis values (deg) of the first sample: the pose above the first node that the program's
    /// first PTP (as E6AXIS) should go to, so the controller starts in the simulated configuration.
    pub fn first_joints_deg(&self) -> Option<[f64; 6]> {
        (!self.samples.is_empty()).then(|| self.samples.joints_of(0))
    }

    /// The nozzle orientation (part coordinates) at visit `v`: what the exports should write.
    pub fn visit_frame(&self, v: usize) -> Rotation3<f64> {
        let a = &self.visit_axis[3 * v..3 * v + 3];
        let axis = Unit::new_normalize(Vector3::new(a[0], a[1], a[2]));
        tcp_pose(
            &nalgebra::Point3::origin(),
            &axis,
            self.visit_rotation_deg[v].to_radians(),
        )
        .rotation
        .to_rotation_matrix()
    }

    /// Quadrants floor(q / 90 deg) of A1, A4 and A6 at a sample (ABB confdata cf1, cf4, cf6).
    pub fn quadrants(&self, sample: usize) -> [i32; 3] {
        let q = self.samples.joints_of(sample);
        [q[0], q[3], q[5]].map(|a| (a / 90.0).floor() as i32)
    }
}

/// Simulation `a` is better than `b`: more reachable, fewer configuration changes in runs, fewer
/// errors, then the larger worst margin.
fn better(a: &Summary, b: &Summary) -> bool {
    let key = |s: &Summary| {
        let worst = [s.worst_limit_margin, s.worst_wrist, s.worst_elbow]
            .iter()
            .flatten()
            .map(|w| w.value)
            .fold(f64::INFINITY, f64::min);
        (
            s.reachable_share,
            -(s.config_changes_in_runs as f64),
            -(s.errors as f64),
            worst,
        )
    };
    let (ka, kb) = (key(a), key(b));
    (ka.0, ka.1, ka.2, ka.3).partial_cmp(&(kb.0, kb.1, kb.2, kb.3)) == Some(std::cmp::Ordering::Greater)
}

fn report(
    model: &Model,
    path: &Path,
    base: BaseFrame,
    automatic: bool,
    simulated: usize,
    scale: Option<f64>,
) -> Result<PlacementReport> {
    let misses = placement::misses(model, &path.visits);
    let feasible = misses.is_empty();
    let required = misses.first().map(|m| model.arm.wrist_reach() + m.by_mm);
    let message = if feasible {
        "every visit is within reach".to_string()
    } else {
        let scale_text = scale.map_or("no scale down to 0.1 fits".into(), |s| {
            format!("the part fits at a scale of {s:.2}")
        });
        format!(
            "{} visits are out of reach, the worst (visit {}) by {:.0} mm: {scale_text}, or use an arm whose wrist centre reaches {:.0} mm from the shoulder (this one {:.0})",
            misses.len(),
            misses[0].visit,
            misses[0].by_mm,
            required.unwrap_or(0.0),
            model.arm.wrist_reach()
        )
    };
    Ok(PlacementReport {
        base,
        automatic,
        feasible,
        out_of_reach_count: misses.len(),
        out_of_reach: misses.into_iter().take(MISSES_LISTED).collect(),
        suggested_scale: if feasible { None } else { scale },
        required_wrist_reach_mm: if feasible { None } else { required },
        simulated,
        message,
    })
}

fn check_path(lattice: &Lattice, path: &Path, options: &RobotOptions) -> Result<()> {
    if path.visits.is_empty() {
        return Err(Error::EmptyResult("the path has no visit to simulate".into()));
    }
    if path.visit_strut.len() != path.visits.len() {
        return invalid(format!(
            "path has {} visits but {} visit struts",
            path.visits.len(),
            path.visit_strut.len()
        ));
    }
    let mut length = 0.0;
    for (i, v) in path.visits.iter().enumerate() {
        let finite = v.position.iter().chain(v.tool_axis.iter()).all(|x| x.is_finite());
        if !finite || v.tool_axis.norm() < 1e-9 {
            return invalid(format!("visit {i} has a non-finite position or no tool axis"));
        }
        if v.node as usize >= lattice.nodes.len() {
            return invalid(format!(
                "visit {i} names node {}, the lattice has {}",
                v.node,
                lattice.nodes.len()
            ));
        }
        if !(v.speed.is_finite() && v.speed > 0.0) {
            return invalid(format!("visit {i} has speed {} m/s", v.speed));
        }
        if let Some(s) = path.visit_strut[i] {
            if s as usize >= lattice.struts.len() {
                return invalid(format!(
                    "visit {i} prints strut {s}, the lattice has {}",
                    lattice.struts.len()
                ));
            }
        }
        if i > 0 {
            length += (v.position - path.visits[i - 1].position).norm();
        }
    }
    let estimate = length / options.sampling.max_step_mm + 2.0 * path.visits.len() as f64;
    if estimate > MAX_SAMPLES {
        return invalid(format!(
            "the path would give about {estimate:.0} samples (at most {MAX_SAMPLES:.0}): raise sampling.max_step_mm"
        ));
    }
    Ok(())
}

/// Chooses rotations (and tilts), plans the motions and simulates them at one placement.
fn simulate_at(
    model: &Model,
    collider: &Collider,
    lattice: &Lattice,
    path: &Path,
    options: &RobotOptions,
    monitor: &Monitor,
) -> Result<Simulation> {
    let visits = &path.visits;
    let (candidates, choices) = choose_axes(model, collider, path, options, monitor)?;
    let candidates = &candidates;
    let poses: Vec<Isometry3<f64>> = visits
        .iter()
        .zip(&choices)
        .zip(candidates)
        .map(|((v, c), cands)| tcp_pose(&v.position, &cands[c.candidate].axis, c.phi))
        .collect();
    let motions = travel::plan(lattice, path, &poses, options.travel_clearance);
    let targets: Vec<Option<Joints>> = motions
        .iter()
        .map(|m| match m.kind {
            MotionKind::Transfer => joints_at(model, &m.to, &choices[m.visit as usize]),
            _ => None,
        })
        .collect();
    let start = motions.first().and_then(|m| joints_at(model, &m.from, &choices[0]));
    let mut sim = simulate::Simulator::new(model, collider, lattice, options);
    let ends = sim.run(&motions, start, &targets, monitor)?;
    let mut visit_sample = vec![0u32; visits.len()];
    for (m, motion) in motions.iter().enumerate() {
        if matches!(motion.kind, MotionKind::Print | MotionKind::Descend) {
            visit_sample[motion.visit as usize] = ends[m];
        }
    }
    let samples = sim.samples;
    let issues = sim.issues.issues.clone();
    let issue_summary = sim.issues.summary();
    let summary = summarise(&samples, &motions, &issues);
    Ok(Simulation {
        placement: report(model, path, BaseFrame::from_isometry(&model.base), false, 1, None)?,
        visit_rotation_deg: choices.iter().map(|c| c.phi.to_degrees()).collect(),
        visit_axis: choices
            .iter()
            .zip(candidates)
            .flat_map(|(c, cands)| {
                let a = cands[c.candidate].axis;
                [a.x, a.y, a.z]
            })
            .collect(),
        visit_tilt_deg: choices
            .iter()
            .zip(candidates)
            .map(|(c, cands)| cands[c.candidate].tilt_deg)
            .collect(),
        visit_config: visit_sample.iter().map(|&s| samples.config[s as usize]).collect(),
        visit_sample,
        motion_end_sample: ends,
        motions,
        samples,
        issues,
        issue_summary,
        summary,
    })
}

/// Joint values at nozzle pose `tcp` in the configuration chosen for a visit, on the turns
/// nearest the programme's joints there.
/// Every visit's candidate axes and chosen state: the programme over the path's axes (and the
/// leans away from the struts being laid), then tilts where a margin is short, then the leans
/// taken back where the wrist turns within a move.
fn choose_axes(
    model: &Model,
    collider: &Collider,
    path: &Path,
    options: &RobotOptions,
    monitor: &Monitor,
) -> Result<(Vec<Vec<Candidate>>, Vec<Choice>)> {
    let visits = &path.visits;
    let run_start: Vec<bool> = visits.iter().enumerate().map(|(i, v)| i == 0 || !v.extrude).collect();
    let laying = options
        .free_lean
        .then(|| lean::Laying::new(path, collider.laying_angle_deg()));
    let touch = |v: usize, axis: &Vector3<f64>| laying.as_ref().map_or(0.0, |l| l.cost(v, axis));
    let mut candidates: Vec<Vec<Candidate>> = match &laying {
        Some(l) => l.candidates(),
        None => visits.iter().map(|v| vec![Candidate::own(v)]).collect(),
    };
    let programme = Programme {
        bins: if options.free_rotation { ROTATION_BINS } else { 1 },
        window: ROTATION_WINDOW,
        max_tilt_step_deg: tilt::STEP_DEG,
    };
    let base = Problem {
        model,
        visits,
        candidates: &[],
        run_start: &run_start,
        programme: &programme,
        margins: &options.margins,
    };
    let mut choices = free_rotation::choose(&base.on(&candidates), monitor)?;
    let tilted = options
        .free_tilt
        .then(|| tilt::candidates(model, path, &choices, &candidates, touch))
        .flatten();
    if let Some(t) = tilted {
        candidates = t.candidates;
        choices = free_rotation::rechoose(&base.on(&candidates), &choices, &t.windows, monitor)?;
    }
    for _ in 0..laying.as_ref().map_or(0, |_| lean::ROUNDS) {
        let turning = lean::wrist_turns(model, path, &candidates, &choices, &options.margins);
        if turning.is_empty() {
            break;
        }
        for &v in &turning {
            lean::take_back(&mut candidates[v]);
        }
        let windows = lean::windows(&turning, visits.len());
        choices = free_rotation::rechoose(&base.on(&candidates), &choices, &windows, monitor)?;
    }
    Ok((candidates, choices))
}

fn joints_at(model: &Model, tcp: &Isometry3<f64>, choice: &Choice) -> Option<Joints> {
    let sol = model.opw.inverse(&model.flange(tcp));
    match choice.config {
        Some(c) if sol.is_valid(c) => Some(joints::continued(&sol.joints[c.index()], &choice.joints)),
        _ => joints::nearest(&sol, &choice.joints, &model.inv_speed).map(|(_, q)| q),
    }
}

fn summarise(s: &Samples, motions: &[Motion], issues: &[Issue]) -> Summary {
    let n = s.len();
    let lin = |i: usize| motions[s.motion[i] as usize].kind != MotionKind::Transfer;
    let extreme = |values: &[f64], joints: Option<&[u8]>, max: bool, only_lin: bool| -> Option<Worst> {
        let mut best: Option<Worst> = None;
        for (i, &v) in values.iter().enumerate() {
            if v.is_nan() || (only_lin && !lin(i)) {
                continue;
            }
            let worse = best.is_none_or(|b| if max { v > b.value } else { v < b.value });
            if worse {
                best = Some(Worst {
                    value: v,
                    sample: i as u32,
                    visit: s.visit[i],
                    joint: joints.map(|j| j[i]),
                });
            }
        }
        best
    };
    let changes = |level: Level| {
        issues
            .iter()
            .filter(|i| i.kind == IssueKind::ConfigurationChange && i.level == level)
            .count()
    };
    Summary {
        samples: n,
        reachable_share: if n == 0 {
            0.0
        } else {
            s.reachable.iter().filter(|&&r| r).count() as f64 / n as f64
        },
        config_changes_in_runs: changes(Level::Error),
        config_changes_at_travels: changes(Level::Warning),
        worst_limit_margin: extreme(&s.limit_margin, Some(&s.limit_joint), false, false),
        worst_wrist: extreme(&s.wrist, None, false, false),
        worst_elbow: extreme(&s.elbow, None, false, false),
        worst_shoulder: extreme(&s.shoulder, None, false, false),
        max_speed_ratio: extreme(&s.speed_ratio, Some(&s.speed_joint), true, true),
        max_step_per_mm: extreme(&s.step_per_mm, None, true, true),
        min_nozzle_clearance: extreme(&s.nozzle_clearance, None, false, false),
        min_arm_clearance: extreme(&s.arm_clearance, None, false, false),
        min_plate_clearance: extreme(&s.plate_clearance, None, false, false),
        time_s: s.time.last().copied().unwrap_or(0.0),
        errors: issues.iter().filter(|i| i.level == Level::Error).count(),
        warnings: issues.iter().filter(|i| i.level == Level::Warning).count(),
        simulation_s: 0.0,
        placement_s: 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, LatticeOptions};
    use crate::monitor::CancelToken;
    use crate::path::PathOptions;

    /// A small Y-shaped part: 6 layers of trunk, two branches of 5, 20 mm apart, radius 30.
    fn y_part() -> (Lattice, Path) {
        let (layers, graph, order) = synthetic::y_tree(6, 5, 30.0, 20.0);
        let lattice = Lattice::build(
            &layers,
            &graph,
            &order,
            &LatticeOptions {
                node_interval: 20.0,
                ..Default::default()
            },
        )
        .unwrap();
        let path = Path::build(&lattice, &graph, &layers, &PathOptions::default()).unwrap();
        (lattice, path)
    }

    fn run(lattice: &Lattice, path: &Path, options: &RobotOptions) -> Simulation {
        Simulation::run(lattice, path, options, &Monitor::none()).unwrap()
    }

    #[test]
    fn an_automatically_placed_small_part_is_printable() {
        let (lattice, path) = y_part();
        let sim = run(&lattice, &path, &RobotOptions::default());
        let s = &sim.summary;
        assert!(
            sim.placement.feasible && sim.placement.automatic,
            "{}",
            sim.placement.message
        );
        assert_eq!(s.reachable_share, 1.0);
        assert_eq!(s.config_changes_in_runs, 0);
        assert!(s.worst_wrist.unwrap().value >= 5.0, "{:?}", s.worst_wrist);
        assert!(s.worst_limit_margin.unwrap().value >= 5.0, "{:?}", s.worst_limit_margin);
        assert!(s.max_speed_ratio.unwrap().value <= 0.5, "{:?}", s.max_speed_ratio);
        // Every visit is a sample; samples are at most 1 mm / 1 deg apart along LINs.
        assert_eq!(sim.visit_sample.len(), path.visits.len());
        for (v, &i) in sim.visit_sample.iter().enumerate() {
            assert_eq!(sim.samples.visit[i as usize], v as u32);
        }
        let print_len: f64 = path
            .visits
            .windows(2)
            .map(|w| (w[1].position - w[0].position).norm())
            .sum();
        assert!(
            s.samples as f64 >= print_len,
            "{} samples for {print_len} mm",
            s.samples
        );
        // The simulated joints put the nozzle where the path says, in the chosen frame.
        let model = Model::new(
            &RobotOptions::default().arm,
            &Tool::default().flange_to_tcp(),
            sim.placement.base.isometry(),
        );
        for v in (0..path.visits.len()).step_by(37) {
            let q = sim.samples.joints_of(sim.visit_sample[v] as usize).map(f64::to_radians);
            let tcp = model.tcp(&model.opw.forward(&q));
            assert!((tcp.translation.vector - path.visits[v].position.coords).norm() < 1e-6);
            let frame = sim.visit_frame(v);
            assert!((tcp.rotation.to_rotation_matrix().matrix() - frame.matrix()).norm() < 1e-6);
        }
        // The programme turned the nozzle (the path's frames alone are not what it kept).
        assert!(sim.visit_rotation_deg.iter().any(|&r| r != 0.0));
        let first = sim.first_joints_deg().unwrap();
        assert!(first.iter().all(|a| a.is_finite()));
        assert_eq!(sim.motions.first().map(|m| m.kind), Some(MotionKind::Descend));
        assert_eq!(sim.motions.last().map(|m| m.kind), Some(MotionKind::Lift));
        // The Y has one jump: a lift, a PTP transfer and a descent above everything printed.
        let transfers: Vec<&Motion> = sim.motions.iter().filter(|m| m.kind == MotionKind::Transfer).collect();
        assert_eq!(transfers.len(), 1);
        let top = path.visits.iter().map(|v| v.position.z).fold(0.0, f64::max);
        assert!(transfers[0].from.translation.z >= top);
    }

    #[test]
    fn leaning_away_from_the_laid_strut_touches_it_less_and_keeps_the_joint_goals() {
        let (lattice, path) = y_part();
        let leaning = run(&lattice, &path, &RobotOptions::default());
        let upright = RobotOptions {
            free_lean: false,
            placement: Placement::Base(leaning.placement.base),
            ..RobotOptions::default()
        };
        let upright = run(&lattice, &path, &upright);
        // Samples where the nozzle touches the strut it is laying.
        let on_laid = |sim: &Simulation| -> u32 {
            sim.issues
                .iter()
                .filter(|i| i.kind == IssueKind::NozzleCollision && i.other_strut.is_some() && i.other_strut == i.strut)
                .map(|i| i.last_sample - i.first_sample + 1)
                .sum()
        };
        let (before, after) = (on_laid(&upright), on_laid(&leaning));
        assert!(before > 100 && 2 * after < before, "{before} -> {after}");
        let s = &leaning.summary;
        assert_eq!((s.reachable_share, s.config_changes_in_runs), (1.0, 0));
        assert!(s.worst_wrist.unwrap().value >= 5.0, "{:?}", s.worst_wrist);
        assert!(s.worst_limit_margin.unwrap().value >= 5.0, "{:?}", s.worst_limit_margin);
        assert!(s.max_speed_ratio.unwrap().value <= 0.5, "{:?}", s.max_speed_ratio);
        // The leans stay inside the path's tilt cone, and some visits do lean.
        let tilt = |sim: &Simulation, v: usize| {
            let a = &sim.visit_axis[3 * v..3 * v + 3];
            Vector3::new(a[0], a[1], a[2]).angle(&-Vector3::z()).to_degrees()
        };
        let n = path.visits.len();
        assert!((0..n).all(|v| tilt(&leaning, v) <= path.options.max_tilt_deg + 1e-6));
        assert!((0..n).any(|v| (tilt(&leaning, v) - tilt(&upright, v)).abs() > 1.0));
    }

    /// The rotation programme's problem on the Y part, its own axes only, at the placement the
    /// cell finds.
    fn with_y_problem(check: impl FnOnce(&Problem, &Model)) {
        let (lattice, path) = y_part();
        let sim = run(&lattice, &path, &RobotOptions::default());
        let model = Model::new(
            &RobotOptions::default().arm,
            &Tool::default().flange_to_tcp(),
            sim.placement.base.isometry(),
        );
        let visits = &path.visits;
        let run_start: Vec<bool> = visits.iter().enumerate().map(|(i, v)| i == 0 || !v.extrude).collect();
        let candidates: Vec<Vec<Candidate>> = visits.iter().map(|v| vec![Candidate::own(v)]).collect();
        let programme = Programme {
            bins: ROTATION_BINS,
            window: ROTATION_WINDOW,
            max_tilt_step_deg: tilt::STEP_DEG,
        };
        let problem = Problem {
            model: &model,
            visits,
            candidates: &candidates,
            run_start: &run_start,
            programme: &programme,
            margins: &RobotOptions::default().margins,
        };
        check(&problem, &model);
    }

    #[test]
    fn choosing_again_inside_windows_keeps_the_best_path_between_its_own_states() {
        // On the same candidates the best path's stretch between two of its states is the best
        // path between them, so choosing again inside windows must give the first choice back.
        with_y_problem(|problem, _| {
            let n = problem.visits.len();
            let first = free_rotation::choose(problem, &Monitor::none()).unwrap();
            assert!(first.iter().all(|c| c.config.is_some()));
            let windows = [(0, 9), (n / 3, n / 3 + 40), (n / 2, n / 2 + 3), (n - 12, n - 1)];
            let again = free_rotation::rechoose(problem, &first, &windows, &Monitor::none()).unwrap();
            assert_eq!(again, first);
        });
    }

    #[test]
    fn the_chosen_joints_are_each_states_ik_on_the_turns_its_run_carries() {
        // The backtrack computes the chosen states' joints and scores again: each must be its
        // state's IK solution, on its best turns where a run starts and continued within one.
        with_y_problem(|problem, model| {
            let choices = free_rotation::choose(problem, &Monitor::none()).unwrap();
            let k = problem.programme.bins;
            for (v, c) in choices.iter().enumerate() {
                let r = (c.phi / std::f64::consts::TAU * k as f64).round() as usize;
                let axis = &problem.candidates[v][c.candidate].axis;
                let (sol, wrist) = model.rotation(&problem.visits[v].position, axis, k, r).unwrap();
                let base = sol.joints[c.config.unwrap().index()];
                let expected = match v > 0 && !problem.run_start[v] {
                    true => joints::continued(&base, &choices[v - 1].joints),
                    false => model.limits.best_turns(&base),
                };
                assert_eq!(c.joints, expected, "visit {v}");
                let score = model
                    .margins(&model.limits.best_turns(&base), &wrist)
                    .score(problem.margins);
                assert_eq!(c.score, score, "visit {v}");
            }
        });
    }

    #[test]
    fn the_placement_reaches_the_lifts_the_program_makes() {
        let (lattice, path) = y_part();
        let options = RobotOptions::default();
        let clearance = options.travel_clearance;
        let lifts = travel::lift_poses(&lattice, &path, clearance);
        // The lifts are where the program's lifts, transfers and descents go.
        let poses: Vec<Isometry3<f64>> = path
            .visits
            .iter()
            .map(|v| tcp_pose(&v.position, &Unit::new_normalize(v.tool_axis), 0.0))
            .collect();
        let motions = travel::plan(&lattice, &path, &poses, clearance);
        let lifted = |m: &Motion| match m.kind {
            MotionKind::Lift => Some(m.to.translation.vector),
            MotionKind::Descend | MotionKind::Transfer => Some(m.from.translation.vector),
            MotionKind::Print => None,
        };
        let ends: Vec<Vector3<f64>> = motions.iter().filter_map(lifted).collect();
        assert!(
            lifts.len() >= 4,
            "the start, a travel's two ends and the retract: {}",
            lifts.len()
        );
        assert_eq!(
            ends.len(),
            lifts.len() + lifts.len() / 2 - 1,
            "a transfer starts at each travel's lift"
        );
        for e in &ends {
            assert!(lifts.iter().any(|l| (l.position.coords - e).norm() < 1e-9), "{e}");
        }
        // The placement scores them: a lift out of reach makes a reachable placement unreachable.
        let model = Model::new(&options.arm, &options.tool.flange_to_tcp(), Isometry3::identity());
        let plate = options.cell.plate_rect(lattice.nodes.iter().map(|n| n.position));
        let centre = [(plate[0] + plate[2]) / 2.0, (plate[1] + plate[3]) / 2.0];
        let part = |lifts: &[crate::path::Visit]| -> f64 {
            let part = placement::Part {
                visits: &path.visits,
                lifts,
                plate,
                centre,
            };
            let all: Vec<usize> = (0..path.visits.len()).collect();
            let best = placement::search(&model, &part, 0.0, 0.0, &options.margins, &Monitor::none()).unwrap()[0];
            placement::score(&model, &part, &all, 8, &options.margins, best)
                .unwrap()
                .score
        };
        assert!(placement::reachable(part(&lifts)));
        let mut far = lifts.clone();
        far[0].position.z += 3000.0;
        assert!(!placement::reachable(part(&far)));
    }

    #[test]
    fn an_unreachable_placement_reports_every_miss_with_its_distance() {
        let (lattice, path) = y_part();
        let options = RobotOptions {
            placement: Placement::Base(BaseFrame {
                x: 2000.0,
                ..BaseFrame::default()
            }),
            ..RobotOptions::default()
        };
        let sim = run(&lattice, &path, &options);
        assert!(!sim.placement.feasible);
        assert_eq!(sim.placement.out_of_reach_count, path.visits.len());
        assert_eq!(sim.summary.reachable_share, 0.0);
        // The straight nozzle points down: the wrist centre is 180 mm above the tip. Its distance
        // from the shoulder (x 25, z 400) less the reach is the miss.
        let arm = Arm::kr6_r900_sixx();
        let expected = |p: &nalgebra::Point3<f64>| {
            let w = nalgebra::Point3::new(2000.0 + p.x, p.y, p.z + 180.0);
            (w.x.hypot(w.y) - 25.0).hypot(w.z - 400.0) - arm.wrist_reach()
        };
        for m in &sim.placement.out_of_reach {
            let v = &path.visits[m.visit as usize];
            let tilt = v.tool_axis.angle(&-Vector3::z());
            assert!((m.by_mm - expected(&v.position)).abs() < 180.0 * tilt + 1e-6, "{m:?}");
        }
        let reach: Vec<&Issue> = sim.issues.iter().filter(|i| i.kind == IssueKind::OutOfReach).collect();
        assert!(!reach.is_empty() && reach.iter().all(|i| i.margin < -500.0 && i.level == Level::Error));
        assert!(sim.placement.message.contains("out of reach"));
        assert!(sim.issue_summary.iter().any(|k| k.kind == IssueKind::OutOfReach));
    }

    #[test]
    fn a_wide_nozzle_over_the_lattice_collides_and_says_where() {
        let (lattice, path) = y_part();
        // A 60 mm-radius can around the nozzle from 5 mm up: it must sweep through the struts
        // printed beside every node.
        let options = RobotOptions {
            tool: Tool {
                profile: vec![[0.0, 1.0], [5.0, 60.0], [100.0, 60.0]],
                ..Tool::default()
            },
            ..RobotOptions::default()
        };
        let sim = run(&lattice, &path, &options);
        let hits: Vec<&Issue> = sim
            .issues
            .iter()
            .filter(|i| i.kind == IssueKind::NozzleCollision)
            .collect();
        assert!(hits.len() > 10, "{} collisions", hits.len());
        for h in &hits {
            assert!(h.margin < 0.0 && h.level == Level::Error);
            let other = h.other_strut.unwrap();
            // Only struts printed before (or the one being laid) can be hit.
            assert!(h.strut.is_none_or(|s| other <= s), "{h:?}");
        }
        let worst = sim.summary.min_nozzle_clearance.unwrap();
        assert!(worst.value < -40.0, "{worst:?}");
        // The default nozzle over the plate layer alone (flat struts meeting at its nodes) clears
        // everything: the node's own struts only touch the free tip.
        let n = 1 + path
            .visits
            .iter()
            .skip(1)
            .take_while(|v| v.position.z.abs() < 1e-9)
            .count();
        let mut flat = path.clone();
        flat.visits.truncate(n);
        flat.visit_strut.truncate(n);
        let fine = run(&lattice, &flat, &RobotOptions::default());
        let clear = fine.summary.min_nozzle_clearance.unwrap();
        assert!(n > 20 && clear.value > 0.0, "{n} visits: {clear:?}");
    }

    #[test]
    fn bad_options_and_cancel_are_errors_not_panics() {
        let (lattice, path) = y_part();
        let cases: Vec<(RobotOptions, &str)> = vec![
            (
                RobotOptions {
                    tool: Tool {
                        length: 1200.0,
                        profile: vec![[0.0, 0.0], [1200.0, 10.0]],
                        ..Tool::default()
                    },
                    ..RobotOptions::default()
                },
                "longer than the arm",
            ),
            (
                RobotOptions {
                    placement: Placement::Base(BaseFrame {
                        a: f64::NAN,
                        ..BaseFrame::default()
                    }),
                    ..RobotOptions::default()
                },
                "base frame",
            ),
            (
                RobotOptions {
                    margins: Margins {
                        speed_fraction: 0.0,
                        ..Margins::default()
                    },
                    ..RobotOptions::default()
                },
                "speed_fraction",
            ),
        ];
        for (options, text) in cases {
            let e = Simulation::run(&lattice, &path, &options, &Monitor::none())
                .unwrap_err()
                .to_string();
            assert!(e.contains(text), "{e}");
        }
        let json =
            r#"{"placement": {"base": {"x": 600, "y": 0, "z": 0, "a": 0, "b": 0, "c": 0}}, "tool": {"length": 120}}"#;
        let parsed: RobotOptions = serde_json::from_str(json).unwrap();
        assert_eq!(parsed.tool.length, 120.0);
        assert!(serde_json::from_str::<RobotOptions>(r#"{"robot": 1}"#).is_err());
        let mut broken = path.clone();
        broken.visits[3].position.x = f64::NAN;
        assert!(Simulation::run(&lattice, &broken, &RobotOptions::default(), &Monitor::none()).is_err());
        let token = CancelToken::default();
        token.cancel();
        let mut sink = |_: f64| {};
        let monitor = Monitor::new(&mut sink, Some(&token));
        assert_eq!(
            Simulation::run(&lattice, &path, &RobotOptions::default(), &monitor).unwrap_err(),
            Error::Cancelled
        );
    }
}
