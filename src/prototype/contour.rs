//! Marching tetrahedra of the implicit tube on a regular grid, evaluated two z-layers at a time.
//!
//! The cube split into six tetrahedra around its main diagonal (Kuhn/Freudenthal) is the same in
//! every cell, so neighbouring cells share faces exactly: the output is a closed, watertight,
//! 2-manifold triangle mesh for any field without zeros at grid points (zeros count as outside).

use super::implicit::{TubeField, FAR};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// The six tetrahedra of a cube; corner bits: x = 1, y = 2, z = 4. Each is a monotone path 0 -> 7.
const TETS: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];
/// Crossing points stay this far (fraction of a grid edge) from grid points, so no triangle collapses.
const CROSSING_MARGIN: f64 = 0.02;

/// A closed triangle soup with shared vertices.
pub(crate) struct Surface {
    pub positions: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

/// Contours `field < 0` over the box [lo, hi] with grid step `h`.
pub(crate) fn marching_tetrahedra(field: &TubeField, lo: Point3<f64>, hi: Point3<f64>, h: f64) -> Surface {
    let n = |i: usize| ((hi[i] - lo[i]) / h).ceil() as usize + 1;
    let (nx, ny, nz) = (n(0), n(1), n(2));
    let point = |x: usize, y: usize, z: usize| lo + Vector3::new(x as f64, y as f64, z as f64) * h;
    let mut below = vec![FAR; nx * ny];
    let mut above = vec![FAR; nx * ny];
    evaluate_layer(field, &mut below, 0, nx, ny, lo, h);
    let mut out = Surface {
        positions: Vec::new(),
        triangles: Vec::new(),
    };
    let mut crossing: HashMap<u64, u32> = HashMap::new();
    for z in 0..nz - 1 {
        evaluate_layer(field, &mut above, z + 1, nx, ny, lo, h);
        for y in 0..ny - 1 {
            for x in 0..nx - 1 {
                let mut v = [0.0; 8];
                for (c, slot) in v.iter_mut().enumerate() {
                    let (dx, dy, dz) = (c & 1, (c >> 1) & 1, (c >> 2) & 1);
                    let layer = if dz == 0 { &below } else { &above };
                    *slot = layer[(y + dy) * nx + x + dx];
                }
                let inside = v.iter().filter(|&&f| f < 0.0).count();
                if inside == 0 || inside == 8 {
                    continue;
                }
                let corner = |c: usize| point(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
                let base = |c: usize| ((z + ((c >> 2) & 1)) * ny + y + ((c >> 1) & 1)) * nx + x + (c & 1);
                let mut vertex = |positions: &mut Vec<Point3<f64>>, c1: usize, c2: usize| -> u32 {
                    // Key the crossing by its grid edge, from the corner whose bits are a subset of the other's.
                    let (a, b) = if c1 & c2 == c1 { (c1, c2) } else { (c2, c1) };
                    let key = (base(a) as u64) << 3 | (b ^ a) as u64;
                    *crossing.entry(key).or_insert_with(|| {
                        let t = (v[a] / (v[a] - v[b])).clamp(CROSSING_MARGIN, 1.0 - CROSSING_MARGIN);
                        positions.push(corner(a) + (corner(b) - corner(a)) * t);
                        (positions.len() - 1) as u32
                    })
                };
                for tet in TETS {
                    let (ins, outs): (Vec<usize>, Vec<usize>) = tet.iter().partition(|&&c| v[c] < 0.0);
                    let pos = &mut out.positions;
                    let polygon: Vec<u32> = match (ins.len(), outs.len()) {
                        (1, 3) => outs.iter().map(|&o| vertex(pos, ins[0], o)).collect(),
                        (3, 1) => ins.iter().map(|&i| vertex(pos, i, outs[0])).collect(),
                        (2, 2) => vec![
                            vertex(pos, ins[0], outs[0]),
                            vertex(pos, ins[0], outs[1]),
                            vertex(pos, ins[1], outs[1]),
                            vertex(pos, ins[1], outs[0]),
                        ],
                        _ => continue,
                    };
                    let centre =
                        |cs: &[usize]| cs.iter().map(|&c| corner(c).coords).sum::<Vector3<f64>>() / cs.len() as f64;
                    let outward = centre(&outs) - centre(&ins);
                    for k in 1..polygon.len() - 1 {
                        let mut tri = [polygon[0], polygon[k], polygon[k + 1]];
                        let [p0, p1, p2] = tri.map(|i| out.positions[i as usize]);
                        if (p1 - p0).cross(&(p2 - p0)).dot(&outward) < 0.0 {
                            tri.swap(1, 2);
                        }
                        out.triangles.push(tri);
                    }
                }
            }
        }
        std::mem::swap(&mut below, &mut above);
    }
    out
}

/// Fills one z-layer: each part only touches the grid points inside its bounding box.
fn evaluate_layer(field: &TubeField, values: &mut [f64], z: usize, nx: usize, ny: usize, lo: Point3<f64>, h: f64) {
    values.fill(FAR);
    let zc = lo.z + z as f64 * h;
    let index_range = |a: f64, b: f64, o: f64, n: usize| {
        let first = ((a - o) / h).ceil().max(0.0) as usize;
        let last = (((b - o) / h).floor().max(-1.0) + 1.0) as usize;
        first..last.min(n)
    };
    for part in &field.parts {
        if zc < part.lo.z || zc > part.hi.z {
            continue;
        }
        for y in index_range(part.lo.y, part.hi.y, lo.y, ny) {
            for x in index_range(part.lo.x, part.hi.x, lo.x, nx) {
                let p = lo + Vector3::new(x as f64 * h, y as f64 * h, zc - lo.z);
                let slot = &mut values[y * nx + x];
                *slot = field.combine(*slot, part, &p);
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::prototype::Skeleton;
    use std::collections::HashMap;

    /// A 100 mm column of radius 20 with its 30 mm extension below z = 0 and above z = 100.
    pub(crate) fn column_surface(h: f64) -> (TubeField, Surface) {
        let mut k = Skeleton::new(Point3::origin(), 20.0);
        k.add_node(0, Point3::new(0.0, 0.0, 100.0), 20.0).unwrap();
        let field = TubeField::new(&k, 5.0, 3.0 * h, 10.0);
        let lo = Point3::new(-30.0, -30.0, -80.0);
        let hi = Point3::new(30.0, 30.0, 180.0);
        let s = marching_tetrahedra(&field, lo, hi, h);
        (field, s)
    }

    /// Each directed edge once and its reverse once: closed, manifold along edges, consistently oriented.
    pub(crate) fn assert_closed_oriented(positions: &[Point3<f64>], triangles: &[[u32; 3]]) {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for t in triangles {
            for i in 0..3 {
                *directed.entry((t[i], t[(i + 1) % 3])).or_default() += 1;
            }
        }
        for (&(a, b), &n) in &directed {
            assert_eq!(n, 1, "directed edge {a}->{b} used {n} times");
            assert_eq!(directed.get(&(b, a)), Some(&1), "edge {a}-{b} has no opposite");
        }
        let (v, e, f) = (
            positions.len() as i64,
            directed.len() as i64 / 2,
            triangles.len() as i64,
        );
        assert_eq!(v - e + f, 2, "Euler characteristic of a sphere");
    }

    pub(crate) fn volume(positions: &[Point3<f64>], triangles: &[[u32; 3]]) -> f64 {
        triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn contour_is_a_closed_outward_sphere() {
        let (_, s) = column_surface(2.0);
        assert_closed_oriented(&s.positions, &s.triangles);
        // Each extension is 10 mm + one radius long: a cylinder from z = -30 to z = 130, sphere caps.
        let exact = std::f64::consts::PI * 400.0 * 160.0 + 4.0 / 3.0 * std::f64::consts::PI * 8000.0;
        let v = volume(&s.positions, &s.triangles);
        assert!((v / exact - 1.0).abs() < 0.005, "volume {v} vs {exact}");
    }
}
