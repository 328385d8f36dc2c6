//! The nozzle: its TCP frame on the flange and its collision shape, a stack of truncated cones
//! around the nozzle axis from the tip up (a radius profile; see `distance::Solid`).

use crate::error::{Error, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// The extruder's nozzle. Tool Z is the nozzle axis, pointing out of the tip (the path's
/// `tool_axis`); the TCP is the tip.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tool {
    /// Flange to tip along the nozzle axis (mm). The lab check used a 100 mm straight
    /// nozzle.
    pub length: f64,
    /// Angle of the nozzle axis from the flange Z axis, about the flange Y axis (deg); the axis
    /// passes through the flange centre.
    pub tilt_deg: f64,
    /// Collision profile: `[distance from the tip along the axis, radius]` (mm), from the tip up,
    /// the radius linear in between. Default: Choreo's extruder model (yijiangh/choreo,
    /// `ExtruderCone.cpp`): a cone of 30 deg half-angle over the first 20 mm, then a cylinder of
    /// its end radius, here up to the flange.
    pub profile: Vec<[f64; 2]>,
    /// Length of the tip (mm) that is not checked against the struts meeting at the node the
    /// nozzle leaves or reaches (the strut being laid among them): there the hot tip sits in the
    /// node by design. Default: one strut diameter, the size of the node.
    pub free_tip: f64,
}

impl Default for Tool {
    fn default() -> Self {
        let r = 20.0 * 30f64.to_radians().tan();
        Tool {
            length: 100.0,
            tilt_deg: 0.0,
            profile: vec![[0.0, 0.0], [20.0, r], [100.0, r]],
            free_tip: 2.0,
        }
    }
}

/// Longest nozzle accepted (mm).
const MAX_TOOL_MM: f64 = 5_000.0;

impl Tool {
    pub fn validate(&self) -> Result<()> {
        if !(self.length.is_finite() && self.length > 0.0 && self.length <= MAX_TOOL_MM) {
            return bad(format!(
                "tool.length must be in (0, {MAX_TOOL_MM}] mm, got {}",
                self.length
            ));
        }
        if !(self.tilt_deg.is_finite() && self.tilt_deg.abs() <= 90.0) {
            return bad(format!("tool.tilt_deg must be within +-90 deg, got {}", self.tilt_deg));
        }
        if self.profile.len() < 2 {
            return bad(format!(
                "tool.profile needs at least 2 points, got {}",
                self.profile.len()
            ));
        }
        for (i, &[h, r]) in self.profile.iter().enumerate() {
            if !(h.is_finite() && r.is_finite() && (0.0..=MAX_TOOL_MM).contains(&h) && (0.0..=MAX_TOOL_MM).contains(&r))
            {
                return bad(format!(
                    "tool.profile[{i}] = [{h}, {r}] must be finite, >= 0 and at most {MAX_TOOL_MM} mm"
                ));
            }
            if i == 0 && h != 0.0 {
                return bad(format!(
                    "tool.profile must start at the tip (distance 0), starts at {h}"
                ));
            }
            if i > 0 && h <= self.profile[i - 1][0] {
                return bad(format!("tool.profile distances must increase, point {i} is at {h} mm"));
            }
        }
        let top = self.profile[self.profile.len() - 1][0];
        if !(self.free_tip.is_finite() && self.free_tip >= 0.0 && self.free_tip < top) {
            return bad(format!(
                "tool.free_tip must be in [0, {top}) mm (the profile's length), got {}",
                self.free_tip
            ));
        }
        Ok(())
    }

    /// The TCP in the flange frame.
    pub fn flange_to_tcp(&self) -> Isometry3<f64> {
        let rot = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.tilt_deg.to_radians());
        Isometry3::from_parts(Translation3::from(rot * Vector3::new(0.0, 0.0, self.length)), rot)
    }
}

fn bad(message: String) -> Result<()> {
    Err(Error::InvalidArgument(message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tcp_is_the_tip_along_the_tilted_axis() {
        let straight = Tool::default();
        straight.validate().unwrap();
        let t = straight.flange_to_tcp();
        assert!((t.translation.vector - Vector3::new(0.0, 0.0, 100.0)).norm() < 1e-12);
        let tilted = Tool {
            tilt_deg: 30.0,
            ..Tool::default()
        };
        let t = tilted.flange_to_tcp();
        assert!((t.translation.vector - Vector3::new(50.0, 0.0, 100.0 * 0.75f64.sqrt())).norm() < 1e-9);
        // Tool Z is the nozzle axis: the tip lies on it.
        assert!((t.rotation * Vector3::z() * 100.0 - t.translation.vector).norm() < 1e-9);
        assert!((straight.profile[1][1] - 11.547).abs() < 1e-3);
    }

    #[test]
    fn bad_tools_name_the_field() {
        let cases: [(Tool, &str); 5] = [
            (
                Tool {
                    length: f64::NAN,
                    ..Tool::default()
                },
                "tool.length",
            ),
            (
                Tool {
                    tilt_deg: 120.0,
                    ..Tool::default()
                },
                "tool.tilt_deg",
            ),
            (
                Tool {
                    profile: vec![[0.0, 1.0], [0.0, 2.0]],
                    ..Tool::default()
                },
                "increase",
            ),
            (
                Tool {
                    profile: vec![[1.0, 1.0], [5.0, 2.0]],
                    ..Tool::default()
                },
                "start at the tip",
            ),
            (
                Tool {
                    free_tip: 100.0,
                    ..Tool::default()
                },
                "tool.free_tip",
            ),
        ];
        for (tool, field) in cases {
            let e = tool.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }
}
