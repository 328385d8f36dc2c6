//! The arm, its nozzle and the part's base frame as one model: a nozzle pose in part coordinates
//! to flange pose, IK solutions and the margins of a joint vector.

use super::arm::Arm;
use super::joints::Limits;
use super::opw::{wrap, Joints, Opw, Solutions};
use super::Margins;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use std::f64::consts::TAU;

/// Shoulder margin (mm) that counts as one degree of joint margin when margins are compared.
pub const SHOULDER_MM_PER_DEG: f64 = 10.0;

/// The nozzle frame of a visit before its free rotation: tool Z along the axis, tool X the part's
/// X axis projected onto the plane normal to it (its Y when the axis is near X). The same frame
/// the KRL/RAPID exports write (`export::rotation::tool_frame`), so a rotation `phi` about tool Z
/// found here is a rotation from what they write today.
pub fn reference_frame(axis: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    let z = axis.into_inner();
    let reference = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = (reference - z * reference.dot(&z)).normalize();
    Rotation3::from_basis_unchecked(&[x, z.cross(&x), z])
}

/// The nozzle pose (part coordinates) of a tip position, axis and free rotation `phi` (rad).
pub fn tcp_pose(tip: &Point3<f64>, axis: &Unit<Vector3<f64>>, phi: f64) -> Isometry3<f64> {
    let rot = reference_frame(axis) * Rotation3::from_axis_angle(&Vector3::z_axis(), phi);
    Isometry3::from_parts(
        Translation3::from(tip.coords),
        UnitQuaternion::from_rotation_matrix(&rot),
    )
}

/// The pose a fraction `f` of the way along a straight move from `a` to `b`: the position
/// interpolated linearly, the orientation by slerp (what the controller's LIN does).
pub fn lin_pose(a: &Isometry3<f64>, b: &Isometry3<f64>, f: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(a.translation.vector.lerp(&b.translation.vector, f)),
        a.rotation.try_slerp(&b.rotation, f, 1e-12).unwrap_or(b.rotation),
    )
}

/// How far a joint vector is from trouble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseMargins {
    /// Distance of each joint from its nearer limit (deg; negative outside).
    pub limit: [f64; 6],
    /// |theta5| (deg): the wrist singularity is at 0.
    pub wrist: f64,
    /// Distance of A3 from the stretched elbow (deg).
    pub elbow: f64,
    /// Wrist centre's distance from the A1 axis (mm).
    pub shoulder: f64,
}

impl PoseMargins {
    /// The smallest limit margin and its joint.
    pub fn worst_limit(&self) -> (f64, usize) {
        (0..6)
            .map(|j| (self.limit[j], j))
            .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
    }

    /// The worst margin over the checks, each less its requirement (deg; the shoulder's mm
    /// count [`SHOULDER_MM_PER_DEG`] to the degree): >= 0 when every requirement holds.
    pub fn score(&self, req: &Margins) -> f64 {
        (self.worst_limit().0 - req.limit_deg)
            .min(self.wrist - req.wrist_deg)
            .min(self.elbow - req.elbow_deg)
            .min((self.shoulder - req.shoulder_mm) / SHOULDER_MM_PER_DEG)
    }

    /// A cost that grows as margins shrink towards and below their requirements; zero once every
    /// margin is [`SOFT_ZONE_DEG`] past its requirement, so it only steers where it matters.
    pub fn penalty(&self, req: &Margins) -> f64 {
        self.penalty_from(self.head_penalty(req), req)
    }

    /// The penalty's share of A1 to A5's limits: what the rotations of a nozzle on the flange
    /// axis share (they turn A6 alone).
    pub fn head_penalty(&self, req: &Margins) -> f64 {
        let mut p = 0.0;
        for &m in &self.limit[..5] {
            p += barrier(m, req.limit_deg);
        }
        p
    }

    /// The penalty from its [`PoseMargins::head_penalty`], the same sum to the last bit.
    pub fn penalty_from(&self, head: f64, req: &Margins) -> f64 {
        self.floor_from(head + barrier(self.limit[5], req.limit_deg), req)
    }

    /// `p` plus the terms after the joint limits: from the head, what
    /// [`PoseMargins::penalty_from`] is at least whatever A6's margin (its terms are >= 0 and
    /// rounding keeps the order).
    pub fn floor_from(&self, p: f64, req: &Margins) -> f64 {
        p + barrier(self.wrist, req.wrist_deg)
            + barrier(self.elbow, req.elbow_deg)
            + barrier(
                self.shoulder / SHOULDER_MM_PER_DEG,
                req.shoulder_mm / SHOULDER_MM_PER_DEG,
            )
    }
}

/// Margin past its requirement (deg) from which a margin costs nothing.
pub const SOFT_ZONE_DEG: f64 = 10.0;
/// Cost per degree below a requirement, beyond the quadratic zone: one degree of violation
/// outweighs the whole soft zone of a margin.
const HARD_PER_DEG: f64 = 1000.0;

fn barrier(m: f64, req: f64) -> f64 {
    let soft = (req + SOFT_ZONE_DEG - m).max(0.0);
    soft * soft + HARD_PER_DEG * (req - m).max(0.0)
}

/// The arm, nozzle and base frame, precomputed.
#[derive(Debug, Clone)]
pub struct Model {
    pub arm: Arm,
    pub opw: Opw,
    pub limits: Limits,
    /// 1 / speed limit per joint (s/rad).
    pub inv_speed: [f64; 6],
    /// The part frame in the robot's base frame, and its inverse.
    pub base: Isometry3<f64>,
    pub base_inv: Isometry3<f64>,
    /// The flange in the nozzle (TCP) frame.
    pub tcp_to_flange: Isometry3<f64>,
    /// OPW theta3 of the stretched elbow (rad).
    stretched: f64,
    /// A6's sign when the nozzle lies on the flange axis: a rotation about it then turns A6 only.
    axial: Option<f64>,
}

impl Model {
    pub fn new(arm: &Arm, flange_to_tcp: &Isometry3<f64>, base: Isometry3<f64>) -> Model {
        Model {
            arm: arm.clone(),
            opw: Opw::new(arm),
            limits: Limits::from_deg(&arm.limits_deg),
            inv_speed: arm.max_speed_deg_s.map(|v| 1.0 / v.to_radians()),
            base,
            base_inv: base.inverse(),
            tcp_to_flange: flange_to_tcp.inverse(),
            stretched: -arm.a2.atan2(arm.c3),
            axial: (flange_to_tcp.rotation.angle() < 1e-12 && flange_to_tcp.translation.vector.xy().norm() < 1e-9)
                .then_some(f64::from(arm.signs[5])),
        }
    }

    /// Whether a rotation of the nozzle about its own axis turns A6 alone (the nozzle lies on
    /// the flange axis): [`Model::rotations`] then gives every rotation the same A1 to A5 and
    /// wrist centre.
    pub fn turns_a6_alone(&self) -> bool {
        self.axial.is_some()
    }

    /// The IK solutions and wrist centre of the nozzle at `tip` along `axis` for `bins` rotations
    /// about it, in turn: one IK in all when the nozzle is on the flange axis.
    pub fn rotations(
        &self,
        tip: &Point3<f64>,
        axis: &Unit<Vector3<f64>>,
        bins: usize,
        each: impl FnMut(usize, &Solutions, &Point3<f64>),
    ) {
        self.rotations_in(tip, axis, bins, 0..bins, each)
    }

    /// Rotation `r` of [`Model::rotations`] alone, the same to the last bit.
    pub fn rotation(
        &self,
        tip: &Point3<f64>,
        axis: &Unit<Vector3<f64>>,
        bins: usize,
        r: usize,
    ) -> Option<(Solutions, Point3<f64>)> {
        let mut out = None;
        self.rotations_in(tip, axis, bins, r..r + 1, |_, sol, wrist| out = Some((*sol, *wrist)));
        out
    }

    fn rotations_in(
        &self,
        tip: &Point3<f64>,
        axis: &Unit<Vector3<f64>>,
        bins: usize,
        rs: std::ops::Range<usize>,
        mut each: impl FnMut(usize, &Solutions, &Point3<f64>),
    ) {
        let phi = |r: usize| TAU * r as f64 / bins as f64;
        if let Some(sign6) = self.axial {
            let flange = self.flange(&tcp_pose(tip, axis, 0.0));
            let wrist = self.opw.wrist_centre(&flange);
            let first = self.opw.inverse(&flange);
            for r in rs {
                let mut sol = first;
                for q in &mut sol.joints {
                    q[5] = wrap(q[5] + sign6 * phi(r));
                }
                each(r, &sol, &wrist);
            }
        } else {
            for r in rs {
                let flange = self.flange(&tcp_pose(tip, axis, phi(r)));
                each(r, &self.opw.inverse(&flange), &self.opw.wrist_centre(&flange));
            }
        }
    }

    /// The same arm and tool on another base frame.
    pub fn placed(&self, base: Isometry3<f64>) -> Model {
        Model {
            base,
            base_inv: base.inverse(),
            ..self.clone()
        }
    }

    /// The flange pose (robot base frame) that puts the nozzle at `tcp` (part frame).
    pub fn flange(&self, tcp: &Isometry3<f64>) -> Isometry3<f64> {
        self.base * tcp * self.tcp_to_flange
    }

    /// The nozzle pose (part frame) of a flange pose.
    pub fn tcp(&self, flange: &Isometry3<f64>) -> Isometry3<f64> {
        self.base_inv * flange * self.tcp_to_flange.inverse()
    }

    /// Distance of joint j at absolute value `x` (rad) from its nearer limit (deg).
    pub fn limit_margin_deg(&self, j: usize, x: f64) -> f64 {
        self.limits.margin(j, x).to_degrees()
    }

    /// Margins of joint values `q` (absolute, rad) whose wrist centre is `wrist`.
    pub fn margins(&self, q: &Joints, wrist: &Point3<f64>) -> PoseMargins {
        let theta = |j: usize| f64::from(self.arm.signs[j]) * q[j] - self.arm.offsets_deg[j].to_radians();
        PoseMargins {
            limit: std::array::from_fn(|j| self.limit_margin_deg(j, q[j])),
            wrist: wrap(theta(4)).abs().to_degrees(),
            elbow: wrap(theta(2) - self.stretched).abs().to_degrees(),
            shoulder: self.opw.shoulder_distance(wrist),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::tool::Tool;

    #[test]
    fn one_rotation_is_the_same_as_among_all_to_the_last_bit() {
        let arm = Arm::kr6_r900_sixx();
        let tip = Point3::new(600.0, 80.0, 200.0);
        let axis = Unit::new_normalize(Vector3::new(0.2, -0.1, -1.0));
        // On the flange axis (one IK for all rotations) and tilted off it (one IK each).
        for tool in [
            Tool::default(),
            Tool {
                tilt_deg: 30.0,
                ..Tool::default()
            },
        ] {
            let m = Model::new(&arm, &tool.flange_to_tcp(), Isometry3::identity());
            let mut all = Vec::new();
            m.rotations(&tip, &axis, 24, |_, sol, wrist| all.push((sol.joints, *wrist)));
            for (r, (joints, wrist)) in all.iter().enumerate() {
                let (sol, w) = m.rotation(&tip, &axis, 24, r).unwrap();
                assert_eq!(
                    (&sol.joints, &w),
                    (joints, wrist),
                    "tilt {} rotation {r}",
                    tool.tilt_deg
                );
            }
        }
    }

    #[test]
    fn the_reference_frame_points_down_with_x_kept_and_margins_read_the_joints() {
        let down = Unit::new_normalize(Vector3::new(0.0, 0.0, -1.0));
        let f = reference_frame(&down);
        assert!((f * Vector3::x() - Vector3::x()).norm() < 1e-12 && (f * Vector3::z() + Vector3::z()).norm() < 1e-12);
        let t = tcp_pose(&Point3::new(1.0, 2.0, 3.0), &down, std::f64::consts::FRAC_PI_2);
        assert!(
            (t.rotation * Vector3::x() + Vector3::y()).norm() < 1e-12,
            "phi turns tool X about tool Z (-Z)"
        );
        let arm = Arm::kr6_r900_sixx();
        let m = Model::new(&arm, &Tool::default().flange_to_tcp(), Isometry3::identity());
        let q = [10.0, -90.0, 90.0, 0.0, -3.0, 345.0].map(f64::to_radians);
        let pm = m.margins(&q, &m.opw.points(&q).wrist);
        assert!((pm.limit[5] - 5.0).abs() < 1e-9 && (pm.wrist - 3.0).abs() < 1e-9);
        assert!((pm.elbow - (90.0 - arm.stretched_elbow_deg())).abs() < 1e-9);
        assert!((pm.shoulder - 445.0).abs() < 1e-9);
        assert_eq!(pm.worst_limit(), (pm.limit[5], 5));
        let req = Margins::default();
        assert!((pm.score(&req) - (3.0 - req.wrist_deg)).abs() < 1e-9);
        assert!(pm.penalty(&req) > HARD_PER_DEG * 2.0 - 1e-9);
        // The one-IK shortcut of a nozzle on the flange axis gives the same solutions.
        let tilted = Model::new(
            &arm,
            &Tool {
                tilt_deg: 1e-3,
                ..Tool::default()
            }
            .flange_to_tcp(),
            Isometry3::identity(),
        );
        let tip = Point3::new(550.0, 80.0, 150.0);
        let axis = Unit::new_normalize(Vector3::new(0.1, -0.2, -1.0));
        let mut fast = Vec::new();
        m.rotations(&tip, &axis, 6, |_, s, _| fast.push(*s));
        let mut slow = Vec::new();
        let exact = Model {
            axial: None,
            ..m.clone()
        };
        exact.rotations(&tip, &axis, 6, |_, s, _| slow.push(*s));
        for (f, s) in fast.iter().zip(&slow) {
            assert_eq!(f.valid, s.valid);
            for (a, b) in f.joints.iter().zip(&s.joints) {
                assert!(a.iter().zip(b).all(|(x, y)| wrap(x - y).abs() < 1e-9), "{a:?} {b:?}");
            }
        }
        assert!(tilted.axial.is_none() && m.axial.is_some());
        // The flange of a nozzle pose gives the nozzle pose back.
        let tcp = tcp_pose(&Point3::new(500.0, 0.0, 200.0), &down, 0.3);
        assert!((m.tcp(&m.flange(&tcp)).translation.vector - tcp.translation.vector).norm() < 1e-9);
    }
}
