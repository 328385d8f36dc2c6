//! Closed-form forward and inverse kinematics of an OPW arm (Brandstoetter, Angerer, Hofbaur 2014,
//! "An analytical solution of the inverse kinematics problem of industrial serial manipulators
//! with an ortho-parallel basis and a spherical wrist"): all eight solutions, no allocation.
//!
//! Joint vectors are the controller's axis values in radians. Solution `i` of [`Solutions`] has
//! the [`Configuration`] with bits `i`: bit 0 the wrist centre behind the A1 axis, bit 1 the
//! elbow below its stretched angle, bit 2 the wrist flipped (OPW theta5 < 0). The IK returns
//! each angle in (-pi, pi]; which turn of A4/A6 to use is [`super::joints`]' choice.

use super::arm::Arm;
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::f64::consts::{PI, TAU};

/// Controller axis values A1..A6 (radians).
pub type Joints = [f64; 6];

/// An arm/elbow/wrist configuration: which of the eight IK branches a joint vector is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Configuration(pub u8);

impl Configuration {
    pub const ALL: [Configuration; 8] = [
        Configuration(0),
        Configuration(1),
        Configuration(2),
        Configuration(3),
        Configuration(4),
        Configuration(5),
        Configuration(6),
        Configuration(7),
    ];
    /// The wrist centre lies behind the A1 axis (KUKA status bit 0, "overhead").
    pub fn back(self) -> bool {
        self.0 & 1 != 0
    }
    /// A3 below its stretched-elbow angle (KUKA status bit 1 is set from the same comparison).
    pub fn elbow_down(self) -> bool {
        self.0 & 2 != 0
    }
    /// OPW theta5 < 0 (KUKA status bit 2: the sign of A5).
    pub fn wrist_flipped(self) -> bool {
        self.0 & 4 != 0
    }
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// The IK solutions of one pose, indexed by configuration; `valid` has bit i set when solution i
/// exists (the pose is within the geometric reach of that branch; limits are not checked here).
#[derive(Debug, Clone, Copy)]
pub struct Solutions {
    pub joints: [Joints; 8],
    pub valid: u8,
}

impl Solutions {
    pub fn is_valid(&self, c: Configuration) -> bool {
        self.valid & (1 << c.0) != 0
    }
    pub fn count(&self) -> u32 {
        self.valid.count_ones()
    }
    /// The valid solutions with their configurations.
    pub fn iter(&self) -> impl Iterator<Item = (Configuration, &Joints)> + '_ {
        Configuration::ALL
            .iter()
            .filter(|c| self.is_valid(**c))
            .map(|&c| (c, &self.joints[c.index()]))
    }
}

/// How far a pose's solutions in other configurations are from one of its solutions, per joint
/// (rad, on the circle): the other shoulder side's A1 and the other elbow's A3 (on the same
/// side). The other wrist (same side and elbow) is pi away in A4 and in A6: the wrist flip.
#[derive(Debug, Clone, Copy)]
pub struct Gaps {
    pub shoulder: f64,
    pub elbow: f64,
}

/// Joint points of a pose (mm, robot base frame): the segments between them carry the link
/// capsules.
#[derive(Debug, Clone, Copy)]
pub struct ArmPoints {
    /// On the A2 axis.
    pub shoulder: Point3<f64>,
    /// On the A3 axis.
    pub elbow: Point3<f64>,
    /// On the A4 axis, level with the elbow (after the A3-A4 offset a2).
    pub forearm: Point3<f64>,
    pub wrist: Point3<f64>,
    pub flange: Point3<f64>,
}

/// An arm's kinematics, precomputed from its [`Arm`] parameters.
#[derive(Debug, Clone)]
pub struct Opw {
    a1: f64,
    a2: f64,
    b: f64,
    c1: f64,
    c2: f64,
    c4: f64,
    /// Forearm length sqrt(a2^2 + c3^2) and its angle atan2(a2, c3).
    k: f64,
    psi3: f64,
    offsets: [f64; 6],
    signs: [f64; 6],
}

/// An acos argument this far past +-1 is rounding at a stretched or folded elbow, not a miss.
const ACOS_SLACK: f64 = 1e-10;
/// Below this sin(theta5) the wrist is singular: theta4 + theta6 is all the pose fixes.
const WRIST_SINGULAR: f64 = 1e-12;

/// `x` wrapped into (-pi, pi].
pub fn wrap(x: f64) -> f64 {
    // Most angles are in range already; the formula gives them back unchanged, bit for bit.
    if x > -PI && x <= PI {
        return x;
    }
    let y = x - TAU * ((x + PI) / TAU).floor();
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

/// Rz(a) Ry(b): the arm's rotation up to the forearm.
fn rz_ry(a: f64, b: f64) -> Matrix3<f64> {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    Matrix3::new(ca * cb, -sa, ca * sb, sa * cb, ca, sa * sb, -sb, 0.0, cb)
}

/// Rz(a) Ry(b) Rz(c): the spherical wrist.
fn zyz(a: f64, b: f64, c: f64) -> Matrix3<f64> {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let (sc, cc) = c.sin_cos();
    Matrix3::new(
        ca * cb * cc - sa * sc,
        -ca * cb * sc - sa * cc,
        ca * sb,
        sa * cb * cc + ca * sc,
        -sa * cb * sc + ca * cc,
        sa * sb,
        -sb * cc,
        sb * sc,
        cb,
    )
}

fn acos_checked(x: f64) -> Option<f64> {
    if x.abs() <= 1.0 + ACOS_SLACK {
        Some(x.clamp(-1.0, 1.0).acos())
    } else {
        None
    }
}

impl Opw {
    pub fn new(arm: &Arm) -> Opw {
        Opw {
            a1: arm.a1,
            a2: arm.a2,
            b: arm.b,
            c1: arm.c1,
            c2: arm.c2,
            c4: arm.c4,
            k: arm.a2.hypot(arm.c3),
            psi3: arm.a2.atan2(arm.c3),
            offsets: arm.offsets_deg.map(f64::to_radians),
            signs: arm.signs.map(f64::from),
        }
    }

    fn thetas(&self, q: &Joints) -> [f64; 6] {
        std::array::from_fn(|i| self.signs[i] * q[i] - self.offsets[i])
    }

    /// The flange pose (mm) of joint values `q`.
    pub fn forward(&self, q: &Joints) -> Isometry3<f64> {
        let (rot, flange, _) = self.forward_parts(&self.thetas(q));
        Isometry3::from_parts(
            Translation3::from(flange.coords),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rot)),
        )
    }

    /// Flange rotation and position, and the wrist centre, of OPW angles `t`.
    fn forward_parts(&self, t: &[f64; 6]) -> (Matrix3<f64>, Point3<f64>, Point3<f64>) {
        let (wrist, r0c) = self.wrist_and_arm_rotation(t);
        let rot = r0c * zyz(t[3], t[4], t[5]);
        let flange = wrist + rot.column(2) * self.c4;
        (rot, flange, wrist)
    }

    /// The wrist centre and the rotation of the forearm frame, Rz(theta1) Ry(theta2 + theta3).
    fn wrist_and_arm_rotation(&self, t: &[f64; 6]) -> (Point3<f64>, Matrix3<f64>) {
        let t23 = t[1] + t[2];
        let (s2, c2) = t[1].sin_cos();
        let (sk, ck) = (t23 + self.psi3).sin_cos();
        let cx1 = self.c2 * s2 + self.k * sk + self.a1;
        let cz1 = self.c2 * c2 + self.k * ck;
        let (s1, c1) = t[0].sin_cos();
        let wrist = Point3::new(cx1 * c1 - self.b * s1, cx1 * s1 + self.b * c1, cz1 + self.c1);
        (wrist, rz_ry(t[0], t23))
    }

    /// The joint points of `q` (mm).
    pub fn points(&self, q: &Joints) -> ArmPoints {
        let t = self.thetas(q);
        let (_, flange, wrist) = self.forward_parts(&t);
        let (s1, c1) = t[0].sin_cos();
        let shoulder = Point3::new(self.a1 * c1 - self.b * s1, self.a1 * s1 + self.b * c1, self.c1);
        let (s2, c2) = t[1].sin_cos();
        let elbow = shoulder + Vector3::new(c1 * self.c2 * s2, s1 * self.c2 * s2, self.c2 * c2);
        let forearm = elbow + rz_ry(t[0], t[1] + t[2]).column(0) * self.a2;
        ArmPoints {
            shoulder,
            elbow,
            forearm,
            wrist,
            flange,
        }
    }

    /// The wrist centre of a flange pose (mm).
    pub fn wrist_centre(&self, flange: &Isometry3<f64>) -> Point3<f64> {
        Point3::from(flange.translation.vector - flange.rotation * Vector3::new(0.0, 0.0, self.c4))
    }

    /// How far the wrist centre `c` is inside the reach of the shoulder side (front, back) (mm):
    /// the smaller distance to the stretched and the folded elbow; negative when out of reach.
    pub fn reach_margins(&self, c: &Point3<f64>) -> [f64; 2] {
        let rr = c.x * c.x + c.y * c.y - self.b * self.b;
        let nx1 = rr.max(0.0).sqrt() - self.a1;
        let dz = c.z - self.c1;
        let (hi, lo) = (self.c2 + self.k, (self.c2 - self.k).abs());
        let lateral_miss = (-rr).max(0.0).sqrt();
        [nx1, nx1 + 2.0 * self.a1].map(|x| {
            let s = x.hypot(dz);
            (hi - s).min(s - lo) - lateral_miss
        })
    }

    /// The wrist centre's distance from the A1 axis (mm): the shoulder singularity is at 0.
    pub fn shoulder_distance(&self, c: &Point3<f64>) -> f64 {
        (c.x * c.x + c.y * c.y - self.b * self.b).max(0.0).sqrt()
    }

    /// Every IK solution of the flange pose (mm).
    pub fn inverse(&self, flange: &Isometry3<f64>) -> Solutions {
        self.solve(flange, u8::MAX).0
    }

    /// The IK solution of the flange pose in configuration `c`, if any, and how far the other
    /// configurations' solutions are from it.
    pub fn inverse_in(&self, flange: &Isometry3<f64>, c: Configuration) -> Option<(Joints, Gaps)> {
        let (sol, gaps) = self.solve(flange, 1 << c.0);
        sol.is_valid(c).then_some((sol.joints[c.index()], gaps))
    }

    /// The solutions whose configuration bits are in `wanted`, and the gaps of the last shoulder
    /// side solved.
    fn solve(&self, flange: &Isometry3<f64>, wanted: u8) -> (Solutions, Gaps) {
        // The configuration indices of each back / elbow bit value (see `Configuration`).
        const BACK: [u8; 2] = [0x55, 0xAA];
        const ELBOW: [u8; 2] = [0x33, 0xCC];
        let mut out = Solutions {
            joints: [[0.0; 6]; 8],
            valid: 0,
        };
        let mut gaps = Gaps {
            shoulder: 0.0,
            elbow: 0.0,
        };
        let r = *flange.rotation.to_rotation_matrix().matrix();
        let c = self.wrist_centre(flange);
        let rr = c.x * c.x + c.y * c.y - self.b * self.b;
        if rr < 0.0 {
            return (out, gaps);
        }
        let nx1 = rr.sqrt() - self.a1;
        let dz = c.z - self.c1;
        let base = c.y.atan2(c.x);
        let side = self.b.atan2(nx1 + self.a1);
        let k2 = self.k * self.k;
        let c22 = self.c2 * self.c2;
        // Front (theta1 = base - side) and back (theta1 = base + side - pi) shoulder.
        let sides = [
            (base - side, nx1, nx1.atan2(dz)),
            (base + side - PI, nx1 + 2.0 * self.a1, -(nx1 + 2.0 * self.a1).atan2(dz)),
        ];
        gaps.shoulder = wrap(2.0 * side - PI).abs();
        for (back, &(t1, x, beta)) in sides.iter().enumerate() {
            if wanted & BACK[back] == 0 {
                continue;
            }
            let s2 = x * x + dz * dz;
            let s = s2.sqrt();
            let (Some(g2), Some(g3)) = (
                acos_checked((s2 + c22 - k2) / (2.0 * s * self.c2)),
                acos_checked((s2 - c22 - k2) / (2.0 * self.c2 * self.k)),
            ) else {
                continue;
            };
            gaps.elbow = wrap(2.0 * g3).abs();
            for (elbow_down, elbow_bits) in ELBOW.iter().enumerate() {
                if wanted & BACK[back] & elbow_bits == 0 {
                    continue;
                }
                let e = if elbow_down == 0 { 1.0 } else { -1.0 };
                let t2 = beta - e * g2;
                let t3 = e * g3 - self.psi3;
                // M = (Rz(t1) Ry(t2 + t3))^T R, the wrist's rotation; only the entries used.
                let a = rz_ry(t1, t2 + t3);
                let m = |i: usize, j: usize| a.column(i).dot(&r.column(j));
                let m = Matrix3::new(m(0, 0), 0.0, m(0, 2), m(1, 0), 0.0, m(1, 2), m(2, 0), m(2, 1), m(2, 2));
                let sin5 = (m[(0, 2)] * m[(0, 2)] + m[(1, 2)] * m[(1, 2)]).sqrt();
                let t5 = sin5.atan2(m[(2, 2)]);
                let (t4, t6) = if sin5 > WRIST_SINGULAR {
                    (m[(1, 2)].atan2(m[(0, 2)]), m[(2, 1)].atan2(-m[(2, 0)]))
                } else {
                    // theta5 = 0: only theta4 + theta6 is fixed; put it all on theta6.
                    (0.0, m[(1, 0)].atan2(m[(0, 0)]))
                };
                for flip in 0..2 {
                    let t = if flip == 0 {
                        [t1, t2, t3, t4, t5, t6]
                    } else {
                        [t1, t2, t3, t4 + PI, -t5, t6 + PI]
                    };
                    let i = back | (elbow_down << 1) | (flip << 2);
                    if wanted & (1 << i) != 0 {
                        out.joints[i] = std::array::from_fn(|j| wrap((t[j] + self.offsets[j]) * self.signs[j]));
                        out.valid |= 1 << i;
                    }
                }
            }
        }
        (out, gaps)
    }

    /// The configuration joint values `q` are on.
    pub fn configuration(&self, q: &Joints) -> Configuration {
        let t = self.thetas(q);
        let cx1 = self.c2 * t[1].sin() + self.k * (t[1] + t[2] + self.psi3).sin() + self.a1;
        let back = cx1 < 0.0;
        let elbow_down = wrap(t[2] + self.psi3) < 0.0;
        let flipped = wrap(t[4]) < 0.0;
        Configuration(back as u8 | (elbow_down as u8) << 1 | (flipped as u8) << 2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::prototype::SplitMix64;

    /// An independent model: the ROS-Industrial URDF of the KR6 R900 sixx
    /// (ros-industrial/kuka_experimental, kuka_kr6_support/urdf/kr6r900sixx_macro.xacro): joint
    /// origins (mm) and axes in the parent link frame, axis values in the controller's convention,
    /// and the fixed tool0 ($FLANGE) rotation of 90 deg about Y.
    fn urdf_flange(q: &Joints) -> Isometry3<f64> {
        let joints: [([f64; 3], [f64; 3]); 6] = [
            ([0.0, 0.0, 400.0], [0.0, 0.0, -1.0]),
            ([25.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([455.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([0.0, 0.0, 35.0], [-1.0, 0.0, 0.0]),
            ([420.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
            ([80.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
        ];
        let mut t = Isometry3::identity();
        for (i, (o, a)) in joints.iter().enumerate() {
            let axis = nalgebra::Unit::new_normalize(Vector3::from(*a));
            t *= Isometry3::from_parts(
                Translation3::new(o[0], o[1], o[2]),
                UnitQuaternion::from_axis_angle(&axis, q[i]),
            );
        }
        t * Isometry3::rotation(Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0))
    }

    fn random_joints(arm: &Arm, rng: &mut SplitMix64) -> Joints {
        std::array::from_fn(|j| rng.range(arm.limits_deg[j][0], arm.limits_deg[j][1]).to_radians())
    }

    fn pose_error(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
        let p = (a.translation.vector - b.translation.vector).norm();
        let r = (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix()).norm();
        (p, r)
    }

    #[test]
    fn home_is_the_reference_flange_pose() {
        let opw = Opw::new(&Arm::kr6_r900_sixx());
        let home = [0.0, -90.0, 90.0, 0.0, 0.0, 0.0].map(f64::to_radians);
        let f = opw.forward(&home);
        // robot-programs.md: {X 525, Y 0, Z 890, A 0, B 90, C 0}; B 90 is Ry(90 deg).
        assert!(
            (f.translation.vector - Vector3::new(525.0, 0.0, 890.0)).norm() < 1e-9,
            "{f}"
        );
        let ry90 = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
        assert!((f.rotation.to_rotation_matrix().matrix() - ry90.matrix()).norm() < 1e-12);
        let p = opw.points(&home);
        assert!((p.wrist - Point3::new(445.0, 0.0, 890.0)).norm() < 1e-9);
        assert!((p.elbow - Point3::new(25.0, 0.0, 855.0)).norm() < 1e-9);
        assert!((p.forearm - Point3::new(25.0, 0.0, 890.0)).norm() < 1e-9);
        // HOME has A5 = 0: a singular wrist, still solved, HOME among the solutions.
        let s = opw.inverse(&f);
        assert!(s
            .iter()
            .any(|(_, q)| q.iter().zip(&home).all(|(a, b)| (a - b).abs() < 1e-9)));
    }

    #[test]
    fn forward_kinematics_matches_the_urdf_chain() {
        let arm = Arm::kr6_r900_sixx();
        let opw = Opw::new(&arm);
        let mut rng = SplitMix64::new(12);
        for _ in 0..10_000 {
            let q = random_joints(&arm, &mut rng);
            let (p, r) = pose_error(&opw.forward(&q), &urdf_flange(&q));
            assert!(p < 1e-9 && r < 1e-12, "{q:?}: {p} mm, {r}");
        }
    }

    #[test]
    fn ik_round_trip_finds_every_solution_and_the_original() {
        let arm = Arm::kr6_r900_sixx();
        let opw = Opw::new(&arm);
        let mut rng = SplitMix64::new(7);
        let (mut worst_p, mut worst_r, mut worst_q) = (0.0f64, 0.0f64, 0.0f64);
        let mut total = 0;
        for _ in 0..10_000 {
            let q = random_joints(&arm, &mut rng);
            let pose = opw.forward(&q);
            let s = opw.inverse(&pose);
            total += s.count();
            // Bits 0/1 (shoulder, elbow) come in wrist pairs; the branch of q must be there.
            assert_eq!(s.count() % 2, 0);
            for (_, sol) in s.iter() {
                let (p, r) = pose_error(&opw.forward(sol), &pose);
                worst_p = worst_p.max(p);
                worst_r = worst_r.max(r);
            }
            let c = opw.configuration(&q);
            assert!(s.is_valid(c), "{q:?}: configuration {c:?} missing");
            let d = s.joints[c.index()]
                .iter()
                .zip(&q)
                .map(|(a, b)| wrap(a - b).abs())
                .fold(0.0, f64::max);
            worst_q = worst_q.max(d);
            assert_eq!(opw.configuration(&s.joints[c.index()]), c);
        }
        assert!(worst_p < 1e-6, "position error {worst_p} mm");
        assert!(worst_r < 1e-9, "orientation error {worst_r}");
        assert!(worst_q < 1e-6, "original joints off by {worst_q} rad");
        // A random pose within the limits is reachable on most of the 8 branches.
        assert!(total > 10_000 * 4, "{total}");
    }

    #[test]
    fn reach_margin_is_the_distance_to_the_stretched_elbow() {
        let arm = Arm::kr6_r900_sixx();
        let opw = Opw::new(&arm);
        // Stretched horizontally forward: wrist centre at (25 + 876.46, 0, 400).
        let reach = arm.wrist_reach();
        let c = Point3::new(25.0 + reach + 10.0, 0.0, 400.0);
        assert!((opw.reach_margins(&c)[0] + 10.0).abs() < 1e-9);
        let flange = Isometry3::translation(c.x, c.y, c.z + arm.c4);
        assert_eq!(
            opw.inverse(&flange).valid & 0b0101_0101,
            0,
            "front branches out of reach"
        );
        let c = Point3::new(25.0 + reach - 10.0, 0.0, 400.0);
        assert!((opw.reach_margins(&c)[0] - 10.0).abs() < 1e-9);
        assert!((opw.shoulder_distance(&c) - (reach + 15.0)).abs() < 1e-9);
        assert!(wrap(3.0 * PI) == PI && wrap(-PI) == PI && (wrap(0.5) - 0.5).abs() < 1e-15);
        // The in-range shortcut is the formula's own value, bit for bit, up to the ends.
        let formula = |x: f64| {
            let y = x - TAU * ((x + PI) / TAU).floor();
            if y <= -PI {
                y + TAU
            } else {
                y
            }
        };
        let ends = [PI, -PI].map(|e| [e.next_down(), e, e.next_up()]);
        let inside = (0..=10_000).map(|i| -PI + TAU * f64::from(i) / 10_000.0);
        for x in ends.into_iter().flatten().chain(inside) {
            assert_eq!(wrap(x).to_bits(), formula(x).to_bits(), "{x}");
        }
    }
}
