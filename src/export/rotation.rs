//! Tool orientation in the conventions of the exports: the tool frame of a visit, KUKA's
//! Z-Y'-X'' Euler angles, ABB's w-first quaternion and a 5-axis head's A/B angles.
//! nalgebra does the rotation algebra; this file only fixes the conventions.

use crate::error::{Error, Result};
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};

/// The tool frame of a visit: tool Z along the nozzle axis, tool X the world X axis projected
/// onto the plane normal to it (world Y when the axis is near world X), so that a nozzle that
/// keeps pointing down keeps its frame and the robot's last axis does not spin.
pub fn tool_frame(tool_axis: &Vector3<f64>) -> Result<Rotation3<f64>> {
    let z = Unit::try_new(*tool_axis, 1e-9)
        .ok_or_else(|| Error::InvalidArgument(format!("tool axis {tool_axis:?} has no direction")))?;
    let reference = if z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let x = (reference - z.into_inner() * reference.dot(&z)).normalize();
    let y = z.cross(&x);
    Ok(Rotation3::from_basis_unchecked(&[x, y, z.into_inner()]))
}

/// KUKA `{A, B, C}` in degrees: R = Rz(A) Ry(B) Rx(C). C is reported in (-180, 180], so the
/// straight-down nozzle reads C 180 rather than -180.
pub fn krl_abc(frame: &Rotation3<f64>) -> [f64; 3] {
    // nalgebra's (roll, pitch, yaw) are exactly KUKA's (C, B, A).
    let (roll, pitch, yaw) = frame.euler_angles();
    [yaw, pitch, roll].map(|r| {
        let d = r.to_degrees();
        if d <= -180.0 + 1e-9 {
            d + 360.0
        } else {
            d
        }
    })
}

/// The rotation of KUKA angles `{A, B, C}` (degrees), the inverse of [`krl_abc`].
pub fn from_krl_abc(abc: [f64; 3]) -> Rotation3<f64> {
    let [a, b, c] = abc.map(f64::to_radians);
    Rotation3::from_euler_angles(c, b, a)
}

/// ABB quaternion `[q1, q2, q3, q4]` = `[w, x, y, z]`, with w >= 0 (the sign RAPID prints).
pub fn quaternion_wxyz(frame: &Rotation3<f64>) -> [f64; 4] {
    let q = UnitQuaternion::from_rotation_matrix(frame);
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    [s * q.w, s * q.i, s * q.j, s * q.k]
}

/// A 5-axis head's rotary angles `[A, B]` in degrees for a nozzle axis: A about world X, B about
/// world Y, applied as axis = Rx(A) Ry(B) (0, 0, -1); A = B = 0 points the nozzle straight down.
pub fn head_ab(tool_axis: &Vector3<f64>) -> [f64; 2] {
    let d = tool_axis.normalize();
    let b = (-d.x).atan2((d.y * d.y + d.z * d.z).sqrt());
    let a = d.y.atan2(-d.z);
    [a.to_degrees(), b.to_degrees()]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
    }

    #[test]
    fn nozzle_down_is_a0_b0_c180() {
        let f = tool_frame(&Vector3::new(0.0, 0.0, -1.0)).unwrap();
        assert!((f * Vector3::x() - Vector3::x()).norm() < 1e-12, "tool X stays world X");
        assert!(close(krl_abc(&f), [0.0, 0.0, 180.0]), "{:?}", krl_abc(&f));
    }

    #[test]
    fn tilted_30_about_y_is_b30() {
        let down = Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let tilt = Rotation3::from_axis_angle(&Vector3::y_axis(), 30f64.to_radians());
        let axis = tilt * down * Vector3::z();
        let abc = krl_abc(&tool_frame(&axis).unwrap());
        assert!(close(abc, [0.0, 30.0, 180.0]), "{abc:?}");
        let ab = head_ab(&axis);
        assert!((ab[0]).abs() < 1e-9 && (ab[1] - 30.0).abs() < 1e-9, "{ab:?}");
    }

    #[test]
    fn krl_angles_are_z_y_x_intrinsic() {
        // Build R = Rz(A) Ry(B) Rx(C) from elementary rotations and read the angles back.
        let (a, b, c) = (35.0f64, -20.0f64, 110.0f64);
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), a.to_radians())
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b.to_radians())
            * Rotation3::from_axis_angle(&Vector3::x_axis(), c.to_radians());
        assert!(close(krl_abc(&r), [a, b, c]));
        assert!((from_krl_abc([a, b, c]).matrix() - r.matrix()).norm() < 1e-12);
    }

    #[test]
    fn frames_keep_the_axis_and_are_right_handed() {
        for axis in [
            Vector3::new(0.3, -0.2, -0.9),
            Vector3::new(0.95, 0.1, -0.2),
            Vector3::new(0.0, 0.0, 1.0),
        ] {
            let axis = axis.normalize();
            let f = tool_frame(&axis).unwrap();
            assert!((f * Vector3::z() - axis).norm() < 1e-12);
            assert!((f.matrix().determinant() - 1.0).abs() < 1e-12);
            let back = from_krl_abc(krl_abc(&f));
            assert!((back.matrix() - f.matrix()).norm() < 1e-9);
            let [a, b] = head_ab(&axis);
            let head = Rotation3::from_axis_angle(&Vector3::x_axis(), a.to_radians())
                * Rotation3::from_axis_angle(&Vector3::y_axis(), b.to_radians());
            assert!((head * -Vector3::z() - axis).norm() < 1e-12);
        }
        assert!(tool_frame(&Vector3::zeros()).is_err());
    }

    #[test]
    fn quaternion_w_first() {
        let f = tool_frame(&-Vector3::z()).unwrap();
        let q = quaternion_wxyz(&f);
        // 180 deg about X: [0, 1, 0, 0].
        assert!(
            q.iter().zip([0.0, 1.0, 0.0, 0.0]).all(|(x, y)| (x - y).abs() < 1e-12),
            "{q:?}"
        );
        let r = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0);
        let q = quaternion_wxyz(&r);
        assert!((q[0] - 0.5f64.cos()).abs() < 1e-12 && (q[3] - 0.5f64.sin()).abs() < 1e-12);
    }
}
