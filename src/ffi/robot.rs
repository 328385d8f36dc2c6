//! The robot cell through the ABI: the path simulated on an arm (reach, limits, singularities,
//! joint speeds, nozzle and arm collisions), with its placement, issues and joint values.

use super::args::{self, fill, fill_json, input, output, put_handle, Buffer, Cleared};
use super::error::{appg_error, free_handle, guard};
use super::export::{appg_export, export_format, made};
use super::lattice::appg_lattice;
use super::mirror::codes;
use super::monitor::{appg_monitor, stage};
use super::origin::belongs;
use super::path::appg_path;
use super::status::appg_status;
use crate::export::json::RobotSection;
use crate::options::{self, Vocabulary};
use crate::robot::{IssueKind, Level, RobotOptions, Simulation, Worst};
use libc::c_char;

/// `appg_robot_issue.kind`: no IK solution, the pose is beyond reach (margin: mm outside).
pub const APPG_ROBOT_ISSUE_OUT_OF_REACH: u32 = 0;
/// A joint beyond its absolute limit (margin: deg, negative).
pub const APPG_ROBOT_ISSUE_JOINT_LIMIT: u32 = 1;
/// A joint within the required margin of its limit (deg).
pub const APPG_ROBOT_ISSUE_NEAR_JOINT_LIMIT: u32 = 2;
/// abs(A5) below the required margin (deg).
pub const APPG_ROBOT_ISSUE_WRIST_SINGULARITY: u32 = 3;
/// A3 within the required margin of the stretched elbow (deg).
pub const APPG_ROBOT_ISSUE_ELBOW_SINGULARITY: u32 = 4;
/// The wrist centre within the required distance of the A1 axis (mm).
pub const APPG_ROBOT_ISSUE_SHOULDER_SINGULARITY: u32 = 5;
/// A configuration change: an error inside a LIN, a warning at a PTP travel.
pub const APPG_ROBOT_ISSUE_CONFIGURATION_CHANGE: u32 = 6;
/// A joint faster than the allowed share of its limit (margin: share over).
pub const APPG_ROBOT_ISSUE_JOINT_SPEED: u32 = 7;
/// A joint moves more per mm of path than allowed (margin: deg/mm over).
pub const APPG_ROBOT_ISSUE_JOINT_STEP: u32 = 8;
/// The nozzle hits a printed strut (margin: clearance, mm, negative).
pub const APPG_ROBOT_ISSUE_NOZZLE_COLLISION: u32 = 9;
/// The arm hits the printed part (mm).
pub const APPG_ROBOT_ISSUE_ARM_COLLISION: u32 = 10;
/// The arm or the nozzle goes below the plate (mm).
pub const APPG_ROBOT_ISSUE_PLATE_COLLISION: u32 = 11;
codes!(IssueKind {
    APPG_ROBOT_ISSUE_OUT_OF_REACH => IssueKind::OutOfReach,
    APPG_ROBOT_ISSUE_JOINT_LIMIT => IssueKind::JointLimit,
    APPG_ROBOT_ISSUE_NEAR_JOINT_LIMIT => IssueKind::NearJointLimit,
    APPG_ROBOT_ISSUE_WRIST_SINGULARITY => IssueKind::WristSingularity,
    APPG_ROBOT_ISSUE_ELBOW_SINGULARITY => IssueKind::ElbowSingularity,
    APPG_ROBOT_ISSUE_SHOULDER_SINGULARITY => IssueKind::ShoulderSingularity,
    APPG_ROBOT_ISSUE_CONFIGURATION_CHANGE => IssueKind::ConfigurationChange,
    APPG_ROBOT_ISSUE_JOINT_SPEED => IssueKind::JointSpeed,
    APPG_ROBOT_ISSUE_JOINT_STEP => IssueKind::JointStep,
    APPG_ROBOT_ISSUE_NOZZLE_COLLISION => IssueKind::NozzleCollision,
    APPG_ROBOT_ISSUE_ARM_COLLISION => IssueKind::ArmCollision,
    APPG_ROBOT_ISSUE_PLATE_COLLISION => IssueKind::PlateCollision,
});

/// `appg_robot_issue.level`: the program runs, but with less margin than asked for.
pub const APPG_LEVEL_WARNING: u32 = 0;
/// The program cannot run as simulated.
pub const APPG_LEVEL_ERROR: u32 = 1;
codes!(Level {
    APPG_LEVEL_WARNING => Level::Warning,
    APPG_LEVEL_ERROR => Level::Error,
});

/// "None" in the index fields of `appg_robot_issue` and `appg_structure_layer`.
pub const APPG_NONE: u32 = u32::MAX;

/// A simulated robot program. Immutable; shareable between threads.
pub struct appg_simulation {
    pub(crate) simulation: Simulation,
    /// The id of the path it simulated.
    pub(crate) path: u64,
}

/// The figures of a simulation (`appg_simulation_summary`). A worst value that does not exist
/// (no LIN move, no printed strut near) is NaN with its visit `APPG_NONE`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct appg_robot_summary {
    /// Every visit is reachable at the placement.
    pub feasible: u32,
    /// The placement was searched (1) or given (0).
    pub automatic: u32,
    /// The part frame in the robot's base frame as KUKA `BASE_DATA`: X, Y, Z (mm), A, B, C (deg).
    pub base: [f64; 6],
    pub samples: usize,
    /// Share of samples reachable, 0..1.
    pub reachable_share: f64,
    pub config_changes_in_runs: usize,
    pub config_changes_at_travels: usize,
    /// Smallest abs(A5) (deg) and its visit.
    pub worst_wrist_deg: f64,
    pub worst_wrist_visit: u32,
    /// Smallest distance to a joint limit (deg), its visit and joint (0 = A1).
    pub worst_limit_margin_deg: f64,
    pub worst_limit_visit: u32,
    pub worst_limit_joint: u32,
    /// Largest joint speed as a share of its limit, and its visit.
    pub max_speed_ratio: f64,
    pub max_speed_visit: u32,
    /// Smallest nozzle, arm and plate clearances (mm; negative: a collision) and their visits.
    pub min_nozzle_clearance_mm: f64,
    pub min_nozzle_visit: u32,
    pub min_arm_clearance_mm: f64,
    pub min_arm_visit: u32,
    pub min_plate_clearance_mm: f64,
    pub min_plate_visit: u32,
    /// Program time at the programmed speeds (s).
    pub time_s: f64,
    pub errors: usize,
    pub warnings: usize,
}

impl Cleared for appg_robot_summary {
    const CLEARED: Self = appg_robot_summary {
        feasible: 0,
        automatic: 0,
        base: [0.0; 6],
        samples: 0,
        reachable_share: 0.0,
        config_changes_in_runs: 0,
        config_changes_at_travels: 0,
        worst_wrist_deg: 0.0,
        worst_wrist_visit: 0,
        worst_limit_margin_deg: 0.0,
        worst_limit_visit: 0,
        worst_limit_joint: 0,
        max_speed_ratio: 0.0,
        max_speed_visit: 0,
        min_nozzle_clearance_mm: 0.0,
        min_nozzle_visit: 0,
        min_arm_clearance_mm: 0.0,
        min_arm_visit: 0,
        min_plate_clearance_mm: 0.0,
        min_plate_visit: 0,
        time_s: 0.0,
        errors: 0,
        warnings: 0,
    };
}

/// One problem over a stretch of samples of one move (`appg_simulation_issues`).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct appg_robot_issue {
    /// `APPG_ROBOT_ISSUE_*`.
    pub kind: u32,
    /// `APPG_LEVEL_*`.
    pub level: u32,
    /// The visit the move reaches, the strut it prints (`APPG_NONE` for travels), the joint
    /// (0 = A1; `APPG_NONE` where the kind is not about one joint) and the printed strut hit
    /// (`APPG_NONE` but for collisions).
    pub visit: u32,
    pub strut: u32,
    pub joint: u32,
    pub other_strut: u32,
    /// The sample of the worst margin, and the first and last sample of the stretch.
    pub sample: u32,
    pub first_sample: u32,
    pub last_sample: u32,
    /// The worst margin (unit by kind, see `APPG_ROBOT_ISSUE_*`).
    pub margin: f64,
}

/// Simulates `path` (sequenced from `lattice`) on a robot cell: places the part (the given base
/// frame or an automatic search), chooses the free rotation about the nozzle axis, and samples
/// every move at <= 1 mm / 1 deg for reach, absolute joint limits, singularities, joint speeds and
/// the nozzle's and the arm's clearance to everything printed so far. `options_json` is a JSON
/// object of the robot options as docs/options.md's "Robot cell options" lists them (fields
/// missing take their defaults: the KR6 R900 sixx, a 100 mm straight nozzle, automatic
/// placement), or NULL for all defaults. The printing speeds and tilt cone are the path's, the
/// strut diameter the lattice's. `monitor` (may be NULL) reports the placement search and the
/// simulation and can cancel them.
///
/// Nullability: `options_json`, `monitor` and `err` may be NULL. Ownership: on success `*out` is
/// new; free it with `appg_simulation_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_robot_simulate(
    lattice: *const appg_lattice,
    path: *const appg_path,
    options_json: *const c_char,
    monitor: *const appg_monitor,
    out: *mut *mut appg_simulation,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let (lattice, path) = (input(lattice, "lattice")?, input(path, "path")?);
        let options: RobotOptions = match options_json.is_null() {
            true => RobotOptions::default(),
            false => options::from_json("robot options", args::string(options_json, "options_json")?)?,
        };
        belongs(
            path.origin.lattice,
            lattice.origin.id,
            "the path was not sequenced from this lattice",
        )?;
        let simulation = stage(monitor, "robot cell", |m| {
            Simulation::run(&lattice.lattice, &path.path, &options, m)
        })?;
        put_handle(
            out,
            appg_simulation {
                simulation,
                path: path.origin.id,
            },
        );
        Ok(())
    })
}

/// Frees a simulation. NULL is a no-op; freeing twice is undefined.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_free(simulation: *mut appg_simulation) {
    free_handle(simulation)
}

fn worst(w: Option<Worst>) -> (f64, u32) {
    w.map_or((f64::NAN, APPG_NONE), |w| (w.value, w.visit))
}

/// The placement and the figures of the simulation. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_summary(
    simulation: *const appg_simulation,
    out: *mut appg_robot_summary,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let sim = &input(simulation, "simulation")?.simulation;
        let (s, p) = (&sim.summary, &sim.placement);
        let b = p.base;
        let (worst_wrist_deg, worst_wrist_visit) = worst(s.worst_wrist);
        let (worst_limit_margin_deg, worst_limit_visit) = worst(s.worst_limit_margin);
        let (max_speed_ratio, max_speed_visit) = worst(s.max_speed_ratio);
        let (min_nozzle_clearance_mm, min_nozzle_visit) = worst(s.min_nozzle_clearance);
        let (min_arm_clearance_mm, min_arm_visit) = worst(s.min_arm_clearance);
        let (min_plate_clearance_mm, min_plate_visit) = worst(s.min_plate_clearance);
        out.write(appg_robot_summary {
            feasible: u32::from(p.feasible),
            automatic: u32::from(p.automatic),
            base: [b.x, b.y, b.z, b.a, b.b, b.c],
            samples: s.samples,
            reachable_share: s.reachable_share,
            config_changes_in_runs: s.config_changes_in_runs,
            config_changes_at_travels: s.config_changes_at_travels,
            worst_wrist_deg,
            worst_wrist_visit,
            worst_limit_margin_deg,
            worst_limit_visit,
            worst_limit_joint: s.worst_limit_margin.and_then(|w| w.joint).map_or(APPG_NONE, u32::from),
            max_speed_ratio,
            max_speed_visit,
            min_nozzle_clearance_mm,
            min_nozzle_visit,
            min_arm_clearance_mm,
            min_arm_visit,
            min_plate_clearance_mm,
            min_plate_visit,
            time_s: s.time_s,
            errors: s.errors,
            warnings: s.warnings,
        });
        Ok(())
    })
}

/// Every issue the simulation found, in sample order; `*len` receives their count. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_issues(
    simulation: *const appg_simulation,
    issues: *mut appg_robot_issue,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(issues, capacity, len, "issues")?;
        let sim = &input(simulation, "simulation")?.simulation;
        let none = |v: Option<u32>| v.unwrap_or(APPG_NONE);
        let records: Vec<appg_robot_issue> = sim
            .issues
            .iter()
            .map(|i| appg_robot_issue {
                kind: i.kind.code(),
                level: i.level.code(),
                visit: i.visit,
                strut: none(i.strut),
                joint: none(i.joint.map(u32::from)),
                other_strut: none(i.other_strut),
                sample: i.sample,
                first_sample: i.first_sample,
                last_sample: i.last_sample,
                margin: i.margin,
            })
            .collect();
        fill(out, &records)
    })
}

/// The axis values A1..A6 (deg, absolute: turns kept) of every sample, six doubles per sample;
/// `*len` receives `6 * samples`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_joints(
    simulation: *const appg_simulation,
    joints: *mut f64,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(joints, capacity, len, "joints")?;
        fill(out, &input(simulation, "simulation")?.simulation.samples.joints)
    })
}

/// Per visit: the sample it is reached at (an index into `appg_simulation_joints`'s rows);
/// `*len` receives `n_visits`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_visit_samples(
    simulation: *const appg_simulation,
    samples: *mut u32,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(samples, capacity, len, "samples")?;
        fill(out, &input(simulation, "simulation")?.simulation.visit_sample)
    })
}

/// The export of `path` (the path the simulation ran) in `format` as simulated: the robot
/// programs (`APPG_EXPORT_KRL`, `APPG_EXPORT_RAPID`) start with a joint move to the simulated first
/// pose (no home with A5 = 0), hold every strut in the orientation the simulation chose, make every
/// travel its lift, joint transfer and descent, and carry the placement it assumed in the header;
/// the RAPID names the simulated configuration of every pose. The other formats are the path's.
/// `settings_json` as for `appg_path_export` (may be NULL).
///
/// Ownership: on success `*out` is new; free it with `appg_export_free`. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_export(
    simulation: *const appg_simulation,
    path: *const appg_path,
    format: u32,
    settings_json: *const c_char,
    out: *mut *mut appg_export,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = output(out, "out")?;
        let (sim, path) = (input(simulation, "simulation")?, input(path, "path")?);
        belongs(
            sim.path,
            path.origin.id,
            "the simulation ran another path than this one",
        )?;
        let format = export_format(format)?;
        let export = made(format, settings_json, &path.path, Some(&sim.simulation))?;
        put_handle(out, export);
        Ok(())
    })
}

/// The simulation as result.json's `robot` section (placement with its message, summary, issues
/// with their fixes, per-kind lines, start axes, per-visit rotation and tilt), NUL-terminated
/// UTF-8; `*len` receives the bytes with the NUL. Thread-safe.
#[no_mangle]
pub unsafe extern "C" fn appg_simulation_report_json(
    simulation: *const appg_simulation,
    text: *mut c_char,
    capacity: usize,
    len: *mut usize,
    err: *mut *mut appg_error,
) -> appg_status {
    guard(err, || {
        let out = Buffer::new(text, capacity, len, "text")?;
        fill_json(out, &RobotSection::of(&input(simulation, "simulation")?.simulation))
    })
}
