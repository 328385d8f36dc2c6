//! Orthographic views and their layout side by side at one common scale (so lengths compare
//! between panels), z up.

use crate::error::{Error, Result};
use nalgebra::{Point3, Vector3};

/// An orthographic view direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Looking along +Y: x right, z up.
    Front,
    /// Looking along -X: y right, z up.
    Side,
    /// From 35 deg round and 25 deg up: both horizontal axes visible.
    Axonometric,
}

impl View {
    pub fn title(self) -> &'static str {
        match self {
            View::Front => "front (x-z)",
            View::Side => "side (y-z)",
            View::Axonometric => "axonometric",
        }
    }

    /// The view's right, up and towards-the-viewer unit vectors.
    fn basis(self) -> [Vector3<f64>; 3] {
        match self {
            View::Front => [Vector3::x(), Vector3::z(), -Vector3::y()],
            View::Side => [Vector3::y(), Vector3::z(), Vector3::x()],
            View::Axonometric => {
                let (az, el) = (35f64.to_radians(), 25f64.to_radians());
                let right = Vector3::new(az.cos(), az.sin(), 0.0);
                let towards = Vector3::new(az.sin(), -az.cos(), 0.0);
                let up = Vector3::z() * el.cos() - towards * el.sin();
                [right, up, towards * el.cos() + Vector3::z() * el.sin()]
            }
        }
    }

    /// (right, up, depth): larger depth is nearer the viewer.
    pub fn project(self, p: &Point3<f64>) -> [f64; 3] {
        let [r, u, t] = self.basis();
        [p.coords.dot(&r), p.coords.dot(&u), p.coords.dot(&t)]
    }

    /// Unit vector towards the viewer, for shading.
    pub fn towards_viewer(self) -> Vector3<f64> {
        self.basis()[2]
    }
}

/// One view placed on the canvas.
#[derive(Debug, Clone, Copy)]
pub struct Panel {
    pub view: View,
    /// Pixel box of the panel: x, y, width, height.
    pub frame: [f32; 4],
    scale: f64,
    /// Projected (right, up) that maps to the panel's centre.
    centre: [f64; 2],
}

impl Panel {
    /// Pixel position of a point (y down).
    pub fn px(&self, p: &Point3<f64>) -> [f32; 2] {
        let [u, v, _] = self.view.project(p);
        let cx = self.frame[0] as f64 + self.frame[2] as f64 / 2.0;
        let cy = self.frame[1] as f64 + self.frame[3] as f64 / 2.0;
        [
            (cx + (u - self.centre[0]) * self.scale) as f32,
            (cy - (v - self.centre[1]) * self.scale) as f32,
        ]
    }

    pub fn depth(&self, p: &Point3<f64>) -> f64 {
        self.view.project(p)[2]
    }

    /// Pixels per millimetre.
    pub fn scale(&self) -> f64 {
        self.scale
    }
}

/// Lays `views` out left to right inside `area` (x, y, width, height), fitting every point, at
/// the largest scale common to all panels.
pub fn layout<'a>(
    points: impl Iterator<Item = &'a Point3<f64>> + Clone,
    views: &[View],
    area: [f32; 4],
    gap: f32,
) -> Result<Vec<Panel>> {
    let n = views.len().max(1) as f32;
    let panel_w = ((area[2] - gap * (n - 1.0)) / n) as f64;
    let panel_h = area[3] as f64;
    let mut boxes = Vec::new();
    for &view in views {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in points.clone() {
            let q = view.project(p);
            for i in 0..2 {
                lo[i] = lo[i].min(q[i]);
                hi[i] = hi[i].max(q[i]);
            }
        }
        if !(lo[0].is_finite() && hi[0].is_finite() && lo[1].is_finite() && hi[1].is_finite()) {
            return Err(Error::EmptyResult("nothing finite to draw".into()));
        }
        boxes.push((lo, hi));
    }
    let margin = 0.92;
    let scale = boxes
        .iter()
        .map(|(lo, hi)| {
            let du = (hi[0] - lo[0]).max(1e-9);
            let dv = (hi[1] - lo[1]).max(1e-9);
            (panel_w / du).min(panel_h / dv) * margin
        })
        .fold(f64::INFINITY, f64::min);
    Ok(views
        .iter()
        .zip(&boxes)
        .enumerate()
        .map(|(i, (&view, (lo, hi)))| Panel {
            view,
            frame: [
                area[0] + i as f32 * (panel_w as f32 + gap),
                area[1],
                panel_w as f32,
                area[3],
            ],
            scale,
            centre: [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0],
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panels_share_a_scale_and_keep_points_inside() {
        let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(100.0, 50.0, 700.0)];
        let panels = layout(
            pts.iter(),
            &[View::Front, View::Side, View::Axonometric],
            [0.0, 0.0, 900.0, 600.0],
            10.0,
        )
        .unwrap();
        for p in &panels {
            for q in &pts {
                let [x, y] = p.px(q);
                assert!(x >= p.frame[0] && x <= p.frame[0] + p.frame[2], "{x} in {:?}", p.frame);
                assert!(y >= p.frame[1] && y <= p.frame[1] + p.frame[3]);
            }
        }
        // z up: the top point is drawn higher (smaller y).
        assert!(panels[0].px(&pts[1])[1] < panels[0].px(&pts[0])[1]);
        assert!(panels.iter().all(|p| p.scale() == panels[0].scale()));
        assert!(layout(
            [Point3::new(f64::NAN, 0.0, 0.0)].iter(),
            &[View::Front],
            [0.0, 0.0, 9.0, 9.0],
            0.0
        )
        .is_err());
    }

    #[test]
    fn axonometric_basis_is_orthonormal() {
        let [r, u, t] = View::Axonometric.basis();
        assert!((r.cross(&u) - t).norm() < 1e-12 || (r.cross(&u) + t).norm() < 1e-12);
        assert!(r.dot(&u).abs() < 1e-12 && u.dot(&t).abs() < 1e-12 && (u.norm() - 1.0).abs() < 1e-12);
    }
}
