//! Meshes built in tests before (and besides) the prototypes: raw positions and quads, so that both
//! unit tests and `tests/` can include this file.

use nalgebra::Point3;
use std::f64::consts::PI;

/// Positions and quad faces (flat indices, 4 per face).
pub struct Quads {
    pub positions: Vec<Point3<f64>>,
    pub quads: Vec<u32>,
}

impl Quads {
    pub fn face_sizes(&self) -> Vec<u32> {
        vec![4; self.quads.len() / 4]
    }
}

/// An open vertical cylinder of radius `r` and height `h`, `n` quads around and `m` rings of quads.
pub fn cylinder(r: f64, h: f64, n: u32, m: u32) -> Quads {
    let mut positions = Vec::new();
    for j in 0..=m {
        for i in 0..n {
            let a = 2.0 * PI * i as f64 / n as f64;
            positions.push(Point3::new(r * a.cos(), r * a.sin(), h * j as f64 / m as f64));
        }
    }
    let id = |i: u32, j: u32| j * n + i % n;
    let mut quads = Vec::new();
    for j in 0..m {
        for i in 0..n {
            quads.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    Quads { positions, quads }
}

/// A ring tube (torus of radii `big` and `small`) standing upright in the x-z plane.
///
/// `full`: the whole ring with one quad removed at its lowest and one at its highest point: a tube
/// that splits into two and merges again (genus 1). Otherwise the lower half (a U: one quad removed
/// at the bottom, both arms ending at z = 0): a two-branch tube. `nu` quads along the ring
/// (`full`: even; half: odd, over the half ring), `nv` around the tube.
pub fn ring_tube(big: f64, small: f64, nu: u32, nv: u32, full: bool) -> Quads {
    let dv = 2.0 * PI / nv as f64;
    let (rows, du, u0) = if full {
        (nu, 2.0 * PI / nu as f64, -PI / 2.0 + PI / nu as f64)
    } else {
        (nu + 1, PI / nu as f64, -PI)
    };
    let mut positions = Vec::new();
    for i in 0..rows {
        let u = u0 + i as f64 * du;
        for j in 0..nv {
            let v = (j as f64 + 0.5) * dv;
            let w = big + small * v.cos();
            positions.push(Point3::new(w * u.cos(), small * v.sin(), w * u.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % rows) * nv + j % nv;
    // The quads spanning the bottom (u = -pi/2) and top (u = pi/2) of the outer equator (v = 0).
    let (bottom, top) = if full {
        ((nu - 1, nv - 1), Some((nu / 2 - 1, nv - 1)))
    } else {
        (((nu - 1) / 2, nv - 1), None)
    };
    let mut quads = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            if (i, j) == bottom || Some((i, j)) == top {
                continue;
            }
            quads.extend([id(i, j), id(i, j + 1), id(i + 1, j + 1), id(i + 1, j)]);
        }
    }
    Quads { positions, quads }
}
