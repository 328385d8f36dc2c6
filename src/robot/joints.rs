//! Turn-aware joint values: the IK gives each angle in (-pi, pi]; the controller's axis value is
//! that angle plus whole turns. Continuity picks the turn nearest the previous value, a fresh
//! start the turn with the most limit margin; limits are then checked on the absolute values, so
//! an A6 that winds past +-350 deg is a limit violation, never wrapped away.

use super::opw::{wrap, Configuration, Joints, Opw, Solutions};
use nalgebra::Isometry3;
use std::f64::consts::{PI, TAU};

/// Absolute joint limits in radians.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub lo: [f64; 6],
    pub hi: [f64; 6],
}

impl Limits {
    pub fn from_deg(limits: &[[f64; 2]; 6]) -> Limits {
        Limits {
            lo: limits.map(|l| l[0].to_radians()),
            hi: limits.map(|l| l[1].to_radians()),
        }
    }

    /// Distance of `q[j]` to the nearer limit of joint j (rad; negative outside).
    pub fn margin(&self, j: usize, q: f64) -> f64 {
        (q - self.lo[j]).min(self.hi[j] - q)
    }

    pub fn contains(&self, q: &Joints) -> bool {
        (0..6).all(|j| self.margin(j, q[j]) >= 0.0)
    }

    /// The turn of angle `a` (within two turns) with the most limit margin for joint j, inside
    /// the limits or not: the margin is the half range less the distance from the range's
    /// centre, so it is the turn nearest that centre.
    pub fn best_turn(&self, j: usize, a: f64) -> f64 {
        let centre = 0.5 * (self.lo[j] + self.hi[j]);
        a + ((centre - a) / TAU).round().clamp(-2.0, 2.0) * TAU
    }

    /// `q` with every joint on its best turn: where a motion starts without a previous pose.
    pub fn best_turns(&self, q: &Joints) -> Joints {
        std::array::from_fn(|j| self.best_turn(j, q[j]))
    }
}

/// The turn of angle `a` nearest `previous`: what a continuous motion reaches.
#[inline]
pub fn nearest_turn(a: f64, previous: f64) -> f64 {
    previous + wrap(a - previous)
}

/// `q` continued from `previous`, every joint on its nearest turn.
#[inline]
pub fn continued(q: &Joints, previous: &Joints) -> Joints {
    std::array::from_fn(|j| nearest_turn(q[j], previous[j]))
}

/// Weighted squared joint distance: joints scaled by 1/speed limit, so the nearest solution is
/// the one the arm reaches soonest.
pub fn distance2(a: &Joints, b: &Joints, inv_speed: &[f64; 6]) -> f64 {
    (0..6).map(|j| ((a[j] - b[j]) * inv_speed[j]).powi(2)).sum()
}

/// The solution nearest `previous` (continued onto its turns), with its configuration.
pub fn nearest(solutions: &Solutions, previous: &Joints, inv_speed: &[f64; 6]) -> Option<(Configuration, Joints)> {
    solutions
        .iter()
        .map(|(c, q)| (c, continued(q, previous)))
        .min_by(|a, b| distance2(&a.1, previous, inv_speed).total_cmp(&distance2(&b.1, previous, inv_speed)))
}

/// The solution of flange pose `flange` nearest `previous`, as [`nearest`] finds it, from the IK
/// of configuration `config` alone where that is proof enough: a solution in another
/// configuration is a gap away from this one in A1, A3 or A4 and A6 (see
/// [`Gaps`](super::opw::Gaps)), so at least
/// that gap less this solution's own step in the joint away from `previous`.
pub fn nearest_pose(
    opw: &Opw,
    flange: &Isometry3<f64>,
    config: Configuration,
    previous: &Joints,
    inv_speed: &[f64; 6],
) -> Option<(Configuration, Joints)> {
    if let Some((q, gaps)) = opw.inverse_in(flange, config) {
        let q = continued(&q, previous);
        let apart = |gap: f64, j: usize| ((gap - (q[j] - previous[j]).abs()).max(0.0) * inv_speed[j]).powi(2);
        let others = apart(gaps.shoulder, 0)
            .min(apart(gaps.elbow, 2))
            .min(apart(PI, 3) + apart(PI, 5));
        if distance2(&q, previous, inv_speed) < others {
            return Some((config, q));
        }
    }
    nearest(&opw.inverse(flange), previous, inv_speed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::arm::Arm;
    use crate::robot::opw::Opw;

    fn deg(q: [f64; 6]) -> Joints {
        q.map(f64::to_radians)
    }

    #[test]
    fn the_best_turn_has_the_most_margin_of_the_five_nearest() {
        let limits = Limits::from_deg(&Arm::kr6_r900_sixx().limits_deg);
        let mut rng = crate::prototype::SplitMix64::new(7);
        for _ in 0..2000 {
            let (j, a) = ((rng.range(0.0, 6.0) as usize).min(5), rng.range(-7.0, 7.0));
            let brute = (-2..=2)
                .map(|k| limits.margin(j, a + f64::from(k) * TAU))
                .fold(f64::NEG_INFINITY, f64::max);
            let got = limits.best_turn(j, a);
            assert!((limits.margin(j, got) - brute).abs() < 1e-12, "A{} at {a}", j + 1);
            assert!((wrap(got) - wrap(a)).abs() < 1e-9, "a turn of {a}");
        }
    }

    #[test]
    fn a6_at_400_deg_is_refused_not_wrapped() {
        let limits = Limits::from_deg(&Arm::kr6_r900_sixx().limits_deg);
        let q = deg([0.0, -90.0, 90.0, 0.0, 30.0, 400.0]);
        assert!(!limits.contains(&q));
        assert!((limits.margin(5, q[5]).to_degrees() + 50.0).abs() < 1e-9);
        // Continuity from A6 = 340 deg reaches 400, not its wrapped 40.
        assert!((nearest_turn(40f64.to_radians(), 340f64.to_radians()).to_degrees() - 400.0).abs() < 1e-9);
        // A fresh start takes the turn with the most margin: 40, and -100 for 260.
        assert!((limits.best_turn(5, 400f64.to_radians()).to_degrees() - 40.0).abs() < 1e-9);
        assert!((limits.best_turn(5, 260f64.to_radians()).to_degrees() + 100.0).abs() < 1e-9);
        // A4 spans 370 deg: 178 and -182 are both inside, continuity decides.
        let a4 = 178f64.to_radians();
        assert!(limits.margin(3, a4 - TAU) > 0.0);
        assert!((nearest_turn(a4, (-175f64).to_radians()).to_degrees() + 182.0).abs() < 1e-9);
        assert!((nearest_turn(a4, 170f64.to_radians()).to_degrees() - 178.0).abs() < 1e-9);
    }

    #[test]
    fn the_nearest_solution_keeps_the_configuration_and_the_turn() {
        let arm = Arm::kr6_r900_sixx();
        let opw = Opw::new(&arm);
        let inv: [f64; 6] = arm.max_speed_deg_s.map(|v| 1.0 / v.to_radians());
        // A4 past +180 on its second turn: the IK says -175, continuity says 185 - 0.5 = 184.5.
        let prev = deg([10.0, -60.0, 80.0, 184.0, 40.0, -300.0]);
        let next = deg([10.5, -60.2, 80.1, 184.5, 40.2, -300.5]);
        let s = opw.inverse(&opw.forward(&next));
        let (c, q) = nearest(&s, &prev, &inv).unwrap();
        assert_eq!(c, opw.configuration(&next));
        assert!(q.iter().zip(&next).all(|(a, b)| (a - b).abs() < 1e-9), "{q:?}");
        assert!(Limits::from_deg(&arm.limits_deg).contains(&q));
    }

    #[test]
    fn the_ik_of_one_configuration_finds_the_nearest_solution_or_asks_for_all() {
        let arm = Arm::kr6_r900_sixx();
        let opw = Opw::new(&arm);
        let inv: [f64; 6] = arm.max_speed_deg_s.map(|v| 1.0 / v.to_radians());
        let mut rng = crate::prototype::SplitMix64::new(17);
        for i in 0..3000 {
            let q: Joints =
                std::array::from_fn(|j| rng.range(-170.0, 170.0).to_radians() * [1.0, 0.6, 0.8, 1.0, 0.9, 1.0][j]);
            // Small steps (a sampled motion) and jumps, after which another branch may be nearer.
            let size = [0.5, 20.0, 120.0][i % 3];
            let prev: Joints = std::array::from_fn(|j| q[j] + rng.range(-size, size).to_radians());
            let flange = opw.forward(&q);
            let all = nearest(&opw.inverse(&flange), &prev, &inv);
            let config = opw.configuration(&prev);
            let got = nearest_pose(&opw, &flange, config, &prev, &inv);
            assert_eq!(got.map(|g| g.0), all.map(|a| a.0), "pose {i}");
            if let (Some(g), Some(a)) = (got, all) {
                assert!(g.1.iter().zip(&a.1).all(|(x, y)| (x - y).abs() < 1e-12), "pose {i}");
            }
        }
    }
}
