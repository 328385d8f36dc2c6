//! Joint-space simulation of the planned motions, sample by sample: LIN motions sampled at
//! <= `max_step_mm` and <= `max_step_deg` of nozzle rotation with the IK solution nearest the
//! previous sample (what the controller's continuous motion does, so a branch change shows up as
//! one), PTP travels interpolated in joint space; at every sample the margins, joint speeds and
//! steps, and the nozzle, arm and plate clearances, each finding reported to the collector.

use super::collision::{Capsule, Collider, Laying, Nozzle, NozzleTracker, Tracked, ARM_CAP};
use super::issues::{At, Collector, IssueKind, Level};
use super::joints::nearest_pose;
use super::model::{lin_pose, Model};
use super::opw::{Configuration, Joints};
use super::travel::{Motion, MotionKind};
use super::RobotOptions;
use crate::error::Result;
use crate::lattice::Lattice;
use crate::monitor::Monitor;
use nalgebra::{Isometry3, Point3, Vector3};
use serde::Serialize;

/// Per-sample results as flat arrays (index = sample; `joints` has 6 values per sample).
/// Quantities that do not exist at an unreachable sample are NaN (JSON null).
#[derive(Debug, Clone, Default, Serialize)]
pub struct Samples {
    /// Axis values A1..A6 (deg), absolute (turns kept).
    pub joints: Vec<f64>,
    /// Time since the first sample at the programmed speeds (s).
    pub time: Vec<f64>,
    /// The motion (index into `Simulation::motions`) and the visit it serves.
    pub motion: Vec<u32>,
    pub visit: Vec<u32>,
    /// An IK solution exists and the joints are inside their absolute limits.
    pub reachable: Vec<bool>,
    /// Configuration bits (see [`Configuration`]).
    pub config: Vec<u8>,
    /// Smallest distance to a joint limit (deg) and its joint (0 = A1).
    pub limit_margin: Vec<f64>,
    pub limit_joint: Vec<u8>,
    /// |A5| (deg), A3's distance from the stretched elbow (deg), wrist centre from the A1 axis (mm).
    pub wrist: Vec<f64>,
    pub elbow: Vec<f64>,
    pub shoulder: Vec<f64>,
    /// Largest joint step per mm of path (deg/mm; 0 for PTP and pure rotations).
    pub step_per_mm: Vec<f64>,
    /// Largest joint speed as a share of its limit, and that joint.
    pub speed_ratio: Vec<f64>,
    pub speed_joint: Vec<u8>,
    /// Clearances (mm, capped at [`super::collision::NOZZLE_CAP`] and [`super::collision::ARM_CAP`]).
    pub nozzle_clearance: Vec<f64>,
    pub arm_clearance: Vec<f64>,
    pub plate_clearance: Vec<f64>,
}

impl Samples {
    pub fn len(&self) -> usize {
        self.time.len()
    }
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// Joint values of sample `i` (deg).
    pub fn joints_of(&self, i: usize) -> [f64; 6] {
        std::array::from_fn(|j| self.joints[6 * i + j])
    }
}

/// What one sample found, before it is stored.
struct Found {
    q: Joints,
    config: Configuration,
    reachable: bool,
    dt: f64,
    ds: f64,
    tcp: Isometry3<f64>,
    ptp: bool,
}

/// The simulation's state between samples.
pub struct Simulator<'a> {
    model: &'a Model,
    collider: &'a Collider,
    lattice: &'a Lattice,
    options: &'a RobotOptions,
    pub samples: Samples,
    pub issues: Collector,
    q: Joints,
    config: Configuration,
    time: f64,
    /// The clearances carried between samples, and the previous sample's shapes.
    nozzle: NozzleTracker,
    arm: [Tracked; 3],
    laid: Laid,
    last: Option<(Nozzle, [Capsule; 3])>,
}

/// The arm's clearance to the strut being laid, kept over its motion like [`Tracked`]'s: a
/// lower bound less how far the strut and the links moved since, computed again below the cap.
#[derive(Debug, Default)]
struct Laid {
    motion: Option<u32>,
    low: f64,
    moved: f64,
}

impl Laid {
    fn clearance(&mut self, motion: u32, moved: f64, exact: impl FnOnce() -> f64) -> f64 {
        self.moved += moved;
        if self.motion == Some(motion) && self.low - self.moved >= ARM_CAP {
            return ARM_CAP;
        }
        let low = exact();
        *self = Laid {
            motion: Some(motion),
            low,
            moved: 0.0,
        };
        low.min(ARM_CAP)
    }
}

impl<'a> Simulator<'a> {
    pub fn new(model: &'a Model, collider: &'a Collider, lattice: &'a Lattice, options: &'a RobotOptions) -> Self {
        Simulator {
            model,
            collider,
            lattice,
            options,
            samples: Samples::default(),
            issues: Collector::new(),
            q: [0.0; 6],
            config: Configuration(0),
            time: 0.0,
            nozzle: NozzleTracker::default(),
            arm: [Tracked::default(); 3],
            laid: Laid::default(),
            last: None,
        }
    }

    /// Runs every motion from joint values `start` at the first motion's start pose (None: that
    /// pose is out of reach); returns each motion's last sample.
    pub fn run(
        &mut self,
        motions: &[Motion],
        start: Option<Joints>,
        targets: &[Option<Joints>],
        monitor: &Monitor,
    ) -> Result<Vec<u32>> {
        let mut ends = Vec::with_capacity(motions.len());
        if let Some(first) = motions.first() {
            match start {
                Some(q) => {
                    self.q = q;
                    self.config = self.model.opw.configuration(&q);
                    let found = Found {
                        q,
                        config: self.config,
                        reachable: self.model.limits.contains(&q),
                        dt: 0.0,
                        ds: 0.0,
                        tcp: first.from,
                        ptp: false,
                    };
                    self.record(first, 0, found);
                }
                None => self.unreachable(first, 0, &first.from, 0.0),
            }
        }
        for (m, motion) in motions.iter().enumerate() {
            if m % 64 == 0 {
                monitor.checkpoint(m, motions.len())?;
            }
            match motion.kind {
                MotionKind::Transfer => self.ptp(motion, m as u32, targets[m]),
                _ => self.lin(motion, m as u32),
            }
            ends.push(self.samples.len() as u32 - 1);
        }
        Ok(ends)
    }

    /// A sample whose pose has no IK solution: the joints hold, the miss is reported.
    fn unreachable(&mut self, motion: &Motion, m: u32, tcp: &Isometry3<f64>, dt: f64) {
        let wrist = self.model.opw.wrist_centre(&self.model.flange(tcp));
        let miss = self
            .model
            .opw
            .reach_margins(&wrist)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        let at = self.at(motion, m);
        self.issues
            .report(IssueKind::OutOfReach, Level::Error, None, miss.min(0.0), None, at);
        self.push_unreachable(motion, m, dt);
    }

    fn lin(&mut self, motion: &Motion, m: u32) {
        let (a, b) = (&motion.from, &motion.to);
        let dist = (b.translation.vector - a.translation.vector).norm();
        let angle = a.rotation.angle_to(&b.rotation).to_degrees();
        let s = &self.options.sampling;
        let n = ((dist / s.max_step_mm).ceil().max((angle / s.max_step_deg).ceil()) as usize).max(1);
        let ori = self.options.orientation_speed_deg_s;
        let dt = (dist / n as f64 / motion.speed).max(angle / n as f64 / ori);
        for i in 1..=n {
            let tcp = lin_pose(a, b, i as f64 / n as f64);
            let flange = self.model.flange(&tcp);
            let found = match nearest_pose(&self.model.opw, &flange, self.config, &self.q, &self.model.inv_speed) {
                Some((config, q)) => Found {
                    q,
                    config,
                    reachable: self.model.limits.contains(&q),
                    dt,
                    ds: dist / n as f64,
                    tcp,
                    ptp: false,
                },
                None => {
                    self.unreachable(motion, m, &tcp, dt);
                    continue;
                }
            };
            self.record(motion, m, found);
        }
    }

    fn ptp(&mut self, motion: &Motion, m: u32, target: Option<Joints>) {
        let Some(to) = target else {
            self.unreachable(motion, m, &motion.to, 0.0);
            return;
        };
        let from = self.q;
        let widest = (0..6).map(|j| (to[j] - from[j]).abs()).fold(0.0, f64::max).to_degrees();
        let n = ((widest / self.options.sampling.max_step_deg).ceil() as usize).max(1);
        let fraction = self.options.margins.speed_fraction;
        let lead = (0..6)
            .map(|j| (to[j] - from[j]).abs() * self.model.inv_speed[j])
            .fold(0.0, f64::max);
        let dt = (lead / n as f64 / fraction).max(1e-6);
        for i in 1..=n {
            let f = i as f64 / n as f64;
            let q: Joints = std::array::from_fn(|j| from[j] + f * (to[j] - from[j]));
            let tcp = self.model.tcp(&self.model.opw.forward(&q));
            let found = Found {
                q,
                config: self.model.opw.configuration(&q),
                reachable: self.model.limits.contains(&q),
                dt,
                ds: 0.0,
                tcp,
                ptp: true,
            };
            self.record(motion, m, found);
        }
    }

    fn at(&self, motion: &Motion, m: u32) -> At {
        At {
            sample: self.samples.len() as u32,
            motion: m,
            visit: motion.visit,
            strut: motion.laying,
        }
    }

    fn push_unreachable(&mut self, motion: &Motion, m: u32, dt: f64) {
        self.time += dt;
        let s = &mut self.samples;
        s.joints.extend(self.q.map(f64::to_degrees));
        s.time.push(self.time);
        s.motion.push(m);
        s.visit.push(motion.visit);
        s.reachable.push(false);
        s.config.push(self.config.0);
        s.limit_joint.push(0);
        s.speed_joint.push(0);
        for v in [
            &mut s.limit_margin,
            &mut s.wrist,
            &mut s.elbow,
            &mut s.shoulder,
            &mut s.step_per_mm,
            &mut s.speed_ratio,
            &mut s.nozzle_clearance,
            &mut s.arm_clearance,
            &mut s.plate_clearance,
        ] {
            v.push(f64::NAN);
        }
    }

    fn record(&mut self, motion: &Motion, m: u32, f: Found) {
        let at = self.at(motion, m);
        let req = &self.options.margins;
        let points = self.model.opw.points(&f.q);
        let margins = self.model.margins(&f.q, &points.wrist);
        let (worst, worst_joint) = margins.worst_limit();
        for j in 0..6 {
            let l = margins.limit[j];
            if l < 0.0 {
                self.issues
                    .report(IssueKind::JointLimit, Level::Error, Some(j as u8), l, None, at);
            } else if l < req.limit_deg {
                self.issues
                    .report(IssueKind::NearJointLimit, Level::Warning, Some(j as u8), l, None, at);
            }
        }
        for (kind, value, need) in [
            (IssueKind::WristSingularity, margins.wrist, req.wrist_deg),
            (IssueKind::ElbowSingularity, margins.elbow, req.elbow_deg),
            (IssueKind::ShoulderSingularity, margins.shoulder, req.shoulder_mm),
        ] {
            if value < need {
                self.issues.report(kind, Level::Warning, None, value, None, at);
            }
        }
        if f.config != self.config && !self.samples.is_empty() {
            let level = if f.ptp { Level::Warning } else { Level::Error };
            self.issues
                .report(IssueKind::ConfigurationChange, level, None, 0.0, None, at);
        }
        // Joint speeds and steps of the move from the previous sample.
        let (mut ratio, mut ratio_joint, mut step) = (0.0f64, 0usize, 0.0f64);
        if f.dt > 0.0 {
            for j in 0..6 {
                let dq = (f.q[j] - self.q[j]).abs();
                let r = dq * self.model.inv_speed[j] / f.dt;
                if r > ratio {
                    (ratio, ratio_joint) = (r, j);
                }
                if !f.ptp && f.ds > 1e-9 {
                    let per_mm = dq.to_degrees() / f.ds;
                    step = step.max(per_mm);
                    if per_mm > req.step_deg_per_mm[j] {
                        let over = req.step_deg_per_mm[j] - per_mm;
                        self.issues
                            .report(IssueKind::JointStep, Level::Warning, Some(j as u8), over, None, at);
                    }
                }
            }
            if !f.ptp && ratio > req.speed_fraction {
                let level = if ratio > 1.0 { Level::Error } else { Level::Warning };
                self.issues.report(
                    IssueKind::JointSpeed,
                    level,
                    Some(ratio_joint as u8),
                    req.speed_fraction - ratio,
                    None,
                    at,
                );
            }
        }
        // Clearances, in part coordinates.
        let nozzle = Nozzle {
            tip: Point3::from(f.tcp.translation.vector),
            up: -(f.tcp.rotation * Vector3::z()),
        };
        let to_part = |p: Point3<f64>| self.model.base_inv * p;
        let r = &self.model.arm.link_radii;
        let links: [Capsule; 3] = [
            (to_part(points.shoulder), to_part(points.elbow), r.upper_arm),
            (to_part(points.forearm), to_part(points.wrist), r.forearm),
            (to_part(points.wrist), to_part(points.flange), r.wrist),
        ];
        let laying = motion.laying.map(|strut| Laying {
            strut,
            from: self.lattice.nodes[self.lattice.struts[strut as usize].a as usize].position,
        });
        let collider = self.collider;
        // How far each link moved since the previous sample (a capsule's points no further than
        // its ends).
        let previous = self.last.map(|(n, _)| n);
        let moved_links: [f64; 3] = match &self.last {
            Some((_, l)) => std::array::from_fn(|i| (l[i].0 - links[i].0).norm().max((l[i].1 - links[i].1).norm())),
            None => [0.0; 3],
        };
        self.last = Some((nozzle, links));
        let (nozzle_clearance, nozzle_hit) =
            self.nozzle
                .update(collider, &nozzle, motion.done, laying, motion.nodes, m);
        // Each link is tracked on its own: the upper arm hardly moves while the wrist swings.
        let (mut arm, mut arm_hit) = (ARM_CAP, None);
        for (i, link) in links.iter().enumerate() {
            let link = std::slice::from_ref(link);
            let (d, hit) = self.arm[i].update(
                ARM_CAP,
                moved_links[i],
                motion.done,
                |added| collider.arm_struts(link, added),
                |cap| collider.arm_printed(link, motion.done, cap),
            );
            if d < arm {
                (arm, arm_hit) = (d, hit);
            }
        }
        if let Some(l) = laying {
            // One end of the strut being laid stays, the other is the tip: none of its points
            // moves further than the tip.
            let tip_step = previous.map_or(0.0, |n| (nozzle.tip - n.tip).norm());
            let moved = tip_step + moved_links.iter().fold(0.0, |a: f64, &b| a.max(b));
            let d = self
                .laid
                .clearance(m, moved, || collider.arm_laying(&links, l, &nozzle.tip));
            if d < arm {
                (arm, arm_hit) = (d, Some(l.strut));
            }
        }
        let plate = collider.plate(&links, &nozzle);
        for (kind, d, hit) in [
            (IssueKind::NozzleCollision, nozzle_clearance, nozzle_hit),
            (IssueKind::ArmCollision, arm, arm_hit),
            (IssueKind::PlateCollision, plate, None),
        ] {
            if d < 0.0 {
                self.issues.report(kind, Level::Error, None, d, hit, at);
            }
        }
        self.time += f.dt;
        self.q = f.q;
        self.config = f.config;
        let s = &mut self.samples;
        s.joints.extend(f.q.map(f64::to_degrees));
        s.time.push(self.time);
        s.motion.push(m);
        s.visit.push(motion.visit);
        s.reachable.push(f.reachable);
        s.config.push(f.config.0);
        s.limit_margin.push(worst);
        s.limit_joint.push(worst_joint as u8);
        s.wrist.push(margins.wrist);
        s.elbow.push(margins.elbow);
        s.shoulder.push(margins.shoulder);
        s.step_per_mm.push(step);
        s.speed_ratio.push(ratio);
        s.speed_joint.push(ratio_joint as u8);
        s.nozzle_clearance.push(nozzle_clearance);
        s.arm_clearance.push(arm);
        s.plate_clearance.push(plate);
    }
}
