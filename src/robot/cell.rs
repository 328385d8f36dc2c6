//! The cell around the arm: the build plate, the printed struts' size, and where the part sits
//! (the base frame, KUKA's `BASE_DATA`).

use crate::error::{Error, Result};
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Build plate and printed material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Cell {
    /// Build plate rectangle `[x_min, y_min, x_max, y_max]` in part coordinates (mm) at the part's
    /// z = 0; `None`: the part's footprint grown by `plate_margin`.
    pub plate: Option<[f64; 4]>,
    pub plate_margin: f64,
    /// Height of the plate top in the robot's base frame for automatic placement (mm): 0 puts the
    /// plate on the arm's mounting surface.
    pub plate_z: f64,
    /// Highest riser automatic placement may put under the plate (mm); 0 keeps it at `plate_z`.
    pub max_riser: f64,
}

impl Default for Cell {
    fn default() -> Self {
        Cell {
            plate: None,
            plate_margin: 30.0,
            plate_z: 0.0,
            max_riser: 0.0,
        }
    }
}

/// Largest cell dimension accepted (mm).
const MAX_CELL_MM: f64 = 100_000.0;

impl Cell {
    pub fn validate(&self) -> Result<()> {
        if let Some(p) = self.plate {
            if !(p.iter().all(|v| v.is_finite() && v.abs() <= MAX_CELL_MM) && p[0] < p[2] && p[1] < p[3]) {
                return bad(format!(
                    "cell.plate must be finite [x_min, y_min, x_max, y_max] with min < max, got {p:?}"
                ));
            }
        }
        for (name, v, lo) in [
            ("plate_margin", self.plate_margin, 0.0),
            ("plate_z", self.plate_z, -MAX_CELL_MM),
            ("max_riser", self.max_riser, 0.0),
        ] {
            if !(v.is_finite() && v >= lo && v <= MAX_CELL_MM) {
                return bad(format!(
                    "cell.{name} must be finite in [{lo}, {MAX_CELL_MM}] mm, got {v}"
                ));
            }
        }
        Ok(())
    }

    /// The plate rectangle for a part whose nodes are `points`.
    pub fn plate_rect(&self, points: impl Iterator<Item = Point3<f64>>) -> [f64; 4] {
        if let Some(p) = self.plate {
            return p;
        }
        let mut r = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for p in points {
            r = [r[0].min(p.x), r[1].min(p.y), r[2].max(p.x), r[3].max(p.y)];
        }
        let m = self.plate_margin;
        [r[0] - m, r[1] - m, r[2] + m, r[3] + m]
    }
}

/// Where the part sits: the lab's measured base frame, or found by [`super::placement`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    #[default]
    Auto,
    /// The part frame in the robot's base frame, as KUKA `BASE_DATA`.
    Base(BaseFrame),
}

/// A frame as KUKA writes it: `{X, Y, Z}` mm and `{A, B, C}` deg with R = Rz(A) Ry(B) Rx(C).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct BaseFrame {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

impl BaseFrame {
    pub fn validate(&self) -> Result<()> {
        let v = [self.x, self.y, self.z, self.a, self.b, self.c];
        if !v.iter().all(|x| x.is_finite()) || v[..3].iter().any(|x| x.abs() > MAX_CELL_MM) {
            return bad(format!(
                "placement base frame must be finite with |X|, |Y|, |Z| <= {MAX_CELL_MM} mm, got {v:?}"
            ));
        }
        Ok(())
    }

    pub fn isometry(&self) -> Isometry3<f64> {
        let r = Rotation3::from_euler_angles(self.c.to_radians(), self.b.to_radians(), self.a.to_radians());
        Isometry3::from_parts(
            Translation3::new(self.x, self.y, self.z),
            UnitQuaternion::from_rotation_matrix(&r),
        )
    }

    pub fn from_isometry(t: &Isometry3<f64>) -> BaseFrame {
        // nalgebra's (roll, pitch, yaw) are KUKA's (C, B, A).
        let (c, b, a) = t.rotation.euler_angles();
        let v = t.translation.vector;
        BaseFrame {
            x: v.x,
            y: v.y,
            z: v.z,
            a: a.to_degrees(),
            b: b.to_degrees(),
            c: c.to_degrees(),
        }
    }

    /// A part turned by `yaw` (deg) about its z axis through `centre` (part xy, mm), with that
    /// centre put at `at` in the robot's base frame.
    pub fn placed(centre: [f64; 2], at: Point3<f64>, yaw: f64) -> BaseFrame {
        let rot = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians());
        let shift = rot * Vector3::new(centre[0], centre[1], 0.0);
        BaseFrame::from_isometry(&Isometry3::from_parts(Translation3::from(at.coords - shift), rot))
    }
}

fn bad(message: String) -> Result<()> {
    Err(Error::InvalidArgument(message))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_frames_are_kuka_zyx_and_round_trip() {
        let f = BaseFrame {
            x: 500.0,
            y: -20.0,
            z: 10.0,
            a: 35.0,
            b: -20.0,
            c: 110.0,
        };
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 35f64.to_radians())
            * Rotation3::from_axis_angle(&Vector3::y_axis(), (-20f64).to_radians())
            * Rotation3::from_axis_angle(&Vector3::x_axis(), 110f64.to_radians());
        assert!((f.isometry().rotation.to_rotation_matrix().matrix() - r.matrix()).norm() < 1e-12);
        let g = BaseFrame::from_isometry(&f.isometry());
        for (a, b) in [(f.x, g.x), (f.a, g.a), (f.b, g.b), (f.c, g.c)] {
            assert!((a - b).abs() < 1e-9);
        }
        let p = BaseFrame::placed([10.0, 20.0], Point3::new(600.0, 0.0, 0.0), 90.0);
        let centre = p.isometry() * Point3::new(10.0, 20.0, 0.0);
        assert!((centre - Point3::new(600.0, 0.0, 0.0)).norm() < 1e-9);
        assert!((p.a - 90.0).abs() < 1e-9);
        assert!(BaseFrame { z: f64::NAN, ..f }.validate().is_err());
    }

    #[test]
    fn plate_defaults_to_the_grown_footprint() {
        let cell = Cell::default();
        let pts = [Point3::new(-10.0, 0.0, 0.0), Point3::new(40.0, 25.0, 300.0)];
        assert_eq!(cell.plate_rect(pts.into_iter()), [-40.0, -30.0, 70.0, 55.0]);
        let bad = Cell {
            plate: Some([0.0, 0.0, -1.0, 5.0]),
            ..Cell::default()
        };
        assert!(bad.validate().unwrap_err().to_string().contains("cell.plate"));
    }
}
