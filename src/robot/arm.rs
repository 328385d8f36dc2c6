//! The arm: an OPW manipulator (ortho-parallel base, spherical wrist; Brandstoetter, Angerer and
//! Hofbaur 2014) with its joint conventions, absolute joint limits, joint speed limits and the link
//! capsules the collision check uses.
//!
//! Conventions: lengths in mm, angles in degrees (as a KUKA controller shows them). The OPW angle
//! of joint i is `theta_i = sign_i * q_i - offset_i` for the controller's axis value `q_i`. Limits
//! are absolute: A4 +-185 and A6 +-350 span more than a turn, and a value outside them is refused,
//! not wrapped.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Radii of the capsules that stand for the moving links in the collision check (mm), each around
/// the segment between two joint points of the forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkRadii {
    /// A2 axis to A3 axis.
    pub upper_arm: f64,
    /// A3 axis (after the A3-A4 offset) to the wrist centre.
    pub forearm: f64,
    /// Wrist centre to the flange.
    pub wrist: f64,
    /// The fixed base and A1 column, a vertical cylinder around the A1 axis that the plate must
    /// stay out of.
    pub base: f64,
}

/// An OPW arm. Every field is required in JSON (no field silently taken from a preset).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arm {
    pub name: String,
    /// OPW lengths (mm): shoulder offset a1, elbow offset a2, lateral offset b, base height c1,
    /// upper arm c2, forearm c3, wrist-to-flange c4.
    pub a1: f64,
    pub a2: f64,
    pub b: f64,
    pub c1: f64,
    pub c2: f64,
    pub c3: f64,
    pub c4: f64,
    /// Joint offsets (deg): `theta = sign * q - offset`.
    pub offsets_deg: [f64; 6],
    /// Joint direction signs, each +1 or -1.
    pub signs: [i8; 6],
    /// Absolute joint limits `[min, max]` (deg).
    pub limits_deg: [[f64; 2]; 6],
    /// Joint speed limits (deg/s).
    pub max_speed_deg_s: [f64; 6],
    pub link_radii: LinkRadii,
}

/// Longest arm length accepted (mm): ten times the largest industrial arms' reach; more is a unit
/// mistake (metres typed as millimetres the other way round).
const MAX_LENGTH_MM: f64 = 50_000.0;

impl Arm {
    /// The names [`Arm::preset`] knows.
    pub const PRESETS: [&'static str; 1] = ["kuka_kr6_r900_sixx"];

    /// KUKA KR 6 R900 sixx (KR AGILUS), the paper's arm (section 4.1). OPW parameters, offsets,
    /// signs, limits and speeds from ../shared/reference/robot-programs.md (KUKA's data sheet
    /// values, the OPW form as robot-cell.md gives it), checked against an independent model, the
    /// ROS-Industrial kuka_experimental URDF (`kuka_kr6_support/urdf/kr6r900sixx_macro.xacro`),
    /// in the tests of `opw.rs`. Not the
    /// KR 6 R900-2 (a2 -25, c4 90). The link radii are estimates (no published collision
    /// geometry); they are generous so a collision-free result has some slack: measure your arm.
    pub fn kr6_r900_sixx() -> Arm {
        Arm {
            name: "kuka_kr6_r900_sixx".into(),
            a1: 25.0,
            a2: -35.0,
            b: 0.0,
            c1: 400.0,
            c2: 455.0,
            c3: 420.0,
            c4: 80.0,
            offsets_deg: [0.0, -90.0, 0.0, 0.0, 0.0, 0.0],
            signs: [-1, 1, 1, -1, 1, -1],
            limits_deg: [
                [-170.0, 170.0],
                [-190.0, 45.0],
                [-120.0, 156.0],
                [-185.0, 185.0],
                [-120.0, 120.0],
                [-350.0, 350.0],
            ],
            max_speed_deg_s: [360.0, 300.0, 360.0, 381.0, 388.0, 615.0],
            link_radii: LinkRadii {
                upper_arm: 75.0,
                forearm: 60.0,
                wrist: 50.0,
                base: 170.0,
            },
        }
    }

    /// A preset by name (see [`Arm::PRESETS`]).
    pub fn preset(name: &str) -> Result<Arm> {
        match name {
            "kuka_kr6_r900_sixx" => Ok(Arm::kr6_r900_sixx()),
            _ => Err(Error::InvalidArgument(format!(
                "unknown arm preset '{name}'; known: {}",
                Arm::PRESETS.join(", ")
            ))),
        }
    }

    /// An arm from its JSON description (every field required), validated.
    pub fn from_json(text: &str) -> Result<Arm> {
        let arm: Arm = serde_json::from_str(text).map_err(|e| Error::InvalidArgument(format!("arm JSON: {e}")))?;
        arm.validate()?;
        Ok(arm)
    }

    /// Refuses parameters no arm has, naming the field.
    pub fn validate(&self) -> Result<()> {
        let lengths = [
            ("a1", self.a1),
            ("a2", self.a2),
            ("b", self.b),
            ("c1", self.c1),
            ("c2", self.c2),
            ("c3", self.c3),
            ("c4", self.c4),
        ];
        for (name, v) in lengths {
            if !(v.is_finite() && v.abs() <= MAX_LENGTH_MM) {
                return bad(format!(
                    "arm.{name} must be a finite length within +-{MAX_LENGTH_MM} mm, got {v}"
                ));
            }
        }
        for (name, v) in [("c2", self.c2), ("c3", self.c3)] {
            if v <= 0.0 {
                return bad(format!("arm.{name} must be > 0 mm (a link length), got {v}"));
            }
        }
        if self.c4 < 0.0 {
            return bad(format!("arm.c4 must be >= 0 mm, got {}", self.c4));
        }
        for i in 0..6 {
            let o = self.offsets_deg[i];
            if !(o.is_finite() && o.abs() <= 360.0) {
                return bad(format!("arm.offsets_deg[{i}] must be finite within +-360, got {o}"));
            }
            if self.signs[i] != 1 && self.signs[i] != -1 {
                return bad(format!("arm.signs[{i}] must be 1 or -1, got {}", self.signs[i]));
            }
            let [lo, hi] = self.limits_deg[i];
            if !(lo.is_finite() && hi.is_finite() && lo < hi && hi - lo <= 720.0) {
                return bad(format!(
                    "arm.limits_deg[{i}] must be finite with min < max and a span of at most 720 deg, got [{lo}, {hi}]"
                ));
            }
            let v = self.max_speed_deg_s[i];
            if !(v.is_finite() && v > 0.0 && v <= 1e5) {
                return bad(format!("arm.max_speed_deg_s[{i}] must be in (0, 1e5] deg/s, got {v}"));
            }
        }
        let r = &self.link_radii;
        for (name, v) in [
            ("upper_arm", r.upper_arm),
            ("forearm", r.forearm),
            ("wrist", r.wrist),
            ("base", r.base),
        ] {
            if !(v.is_finite() && (0.0..=MAX_LENGTH_MM).contains(&v)) {
                return bad(format!(
                    "arm.link_radii.{name} must be a finite radius >= 0 mm, got {v}"
                ));
            }
        }
        Ok(())
    }

    /// Shoulder-to-wrist-centre distance with the elbow stretched (mm): the reach of the wrist
    /// centre around the A2 axis.
    pub fn wrist_reach(&self) -> f64 {
        self.c2 + self.forearm_length()
    }

    /// A3 axis to wrist centre (mm).
    pub fn forearm_length(&self) -> f64 {
        self.a2.hypot(self.c3)
    }

    /// The controller's A3 value (deg) at which the elbow is stretched: the elbow singularity and
    /// the point where KUKA's status bit 1 flips (+4.76 deg for the KR6 R900 sixx).
    pub fn stretched_elbow_deg(&self) -> f64 {
        let theta = -self.a2.atan2(self.c3).to_degrees();
        (theta + self.offsets_deg[2]) * f64::from(self.signs[2])
    }

    /// Distance of joint value `q` (deg) from the nearer limit of joint `j` (deg; negative outside).
    pub fn limit_margin(&self, j: usize, q: f64) -> f64 {
        let [lo, hi] = self.limits_deg[j];
        (q - lo).min(hi - q)
    }
}

fn bad(message: String) -> Result<()> {
    Err(Error::InvalidArgument(message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sixx_preset_has_the_reference_facts() {
        let arm = Arm::preset("kuka_kr6_r900_sixx").unwrap();
        arm.validate().unwrap();
        // robot-cell.md: shoulder to wrist 876.5 mm stretched, elbow singular at A3 = +4.76 deg.
        assert!((arm.wrist_reach() - 876.46).abs() < 0.01, "{}", arm.wrist_reach());
        assert!(
            (arm.stretched_elbow_deg() - 4.764).abs() < 1e-3,
            "{}",
            arm.stretched_elbow_deg()
        );
        // robot-programs.md: reach to the wrist centre 25 + 455 + sqrt(35^2 + 420^2) = 901.46.
        assert!((arm.a1 + arm.wrist_reach() - 901.46).abs() < 0.01);
        assert_eq!(arm.limit_margin(5, 340.0), 10.0);
        assert_eq!(arm.limit_margin(5, 400.0), -50.0);
        assert!(Arm::preset("kuka_kr6_r900_2")
            .unwrap_err()
            .to_string()
            .contains("known"));
    }

    #[test]
    fn json_round_trips_and_bad_fields_are_named() {
        let arm = Arm::kr6_r900_sixx();
        let text = serde_json::to_string(&arm).unwrap();
        assert_eq!(Arm::from_json(&text).unwrap(), arm);
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["c2"] = serde_json::json!(-455.0);
        let e = Arm::from_json(&v.to_string()).unwrap_err().to_string();
        assert!(e.contains("arm.c2"), "{e}");
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["signs"][3] = serde_json::json!(2);
        assert!(Arm::from_json(&v.to_string())
            .unwrap_err()
            .to_string()
            .contains("arm.signs[3]"));
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["limits_deg"][5] = serde_json::json!([350.0, -350.0]);
        assert!(Arm::from_json(&v.to_string())
            .unwrap_err()
            .to_string()
            .contains("limits_deg[5]"));
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["elbow"] = serde_json::json!(1.0);
        assert!(Arm::from_json(&v.to_string())
            .unwrap_err()
            .to_string()
            .contains("elbow"));
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v.as_object_mut().unwrap().remove("c4");
        assert!(Arm::from_json(&v.to_string()).unwrap_err().to_string().contains("c4"));
        let mut a = Arm::kr6_r900_sixx();
        a.max_speed_deg_s[1] = f64::NAN;
        assert!(a.validate().unwrap_err().to_string().contains("max_speed_deg_s[1]"));
    }
}
