//! Triangle quality figures of a mesh: corner angles and aspect ratios.

use crate::mesh::Mesh;
use serde::Serialize;

/// Quality over all triangles. Aspect ratio: longest edge over the shortest altitude, scaled so an
/// equilateral triangle has 1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriangleQuality {
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    /// Mean over triangles of their smallest angle.
    pub mean_min_angle_deg: f64,
    pub max_aspect_ratio: f64,
    pub mean_aspect_ratio: f64,
    /// Share of triangles whose smallest angle is below 20 degrees.
    pub below_20_deg: f64,
    pub min_edge: f64,
    pub max_edge: f64,
    /// Interior edges whose opposite angles add up past pi: negative cotan weights for the heat method.
    pub non_delaunay_edges: usize,
}

impl TriangleQuality {
    pub fn of(mesh: &Mesh) -> TriangleQuality {
        let mut q = TriangleQuality {
            min_angle_deg: 180.0,
            max_angle_deg: 0.0,
            mean_min_angle_deg: 0.0,
            max_aspect_ratio: 0.0,
            mean_aspect_ratio: 0.0,
            below_20_deg: 0.0,
            min_edge: f64::INFINITY,
            max_edge: 0.0,
            non_delaunay_edges: 0,
        };
        let n = mesh.n_triangles().max(1) as f64;
        for t in 0..mesh.n_triangles() {
            let p = mesh.triangle_points(t);
            let e = [(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()];
            let mut angles = [0.0f64; 3];
            for (i, a) in angles.iter_mut().enumerate() {
                *a = (p[(i + 1) % 3] - p[i]).angle(&(p[(i + 2) % 3] - p[i])).to_degrees();
            }
            let amin = angles.iter().copied().fold(180.0, f64::min);
            let amax = angles.iter().copied().fold(0.0, f64::max);
            let longest = e.iter().copied().fold(0.0, f64::max);
            let area2 = mesh.triangle_cross(t).norm();
            let aspect = longest * longest / area2 * (3f64.sqrt() / 2.0);
            q.min_angle_deg = q.min_angle_deg.min(amin);
            q.max_angle_deg = q.max_angle_deg.max(amax);
            q.mean_min_angle_deg += amin / n;
            q.max_aspect_ratio = q.max_aspect_ratio.max(aspect);
            q.mean_aspect_ratio += aspect / n;
            if amin < 20.0 {
                q.below_20_deg += 1.0 / n;
            }
            q.min_edge = e.iter().copied().fold(q.min_edge, f64::min);
            q.max_edge = e.iter().copied().fold(q.max_edge, f64::max);
        }
        q.non_delaunay_edges = non_delaunay_edges(mesh);
        q
    }
}

fn non_delaunay_edges(mesh: &Mesh) -> usize {
    let topo = mesh.topology();
    let p = mesh.positions();
    let opposite_angle = |t: u32, [a, b]: [u32; 2]| {
        let tri = mesh.triangles()[t as usize];
        let c = tri.into_iter().find(|&v| v != a && v != b).unwrap_or(a);
        let o = p[c as usize];
        (p[a as usize] - o).angle(&(p[b as usize] - o))
    };
    (0..topo.edges().len())
        .filter(|&e| !topo.is_boundary_edge(e))
        .filter(|&e| {
            let [t1, t2] = topo.edge_triangles()[e];
            let edge = topo.edges()[e];
            opposite_angle(t1, edge) + opposite_angle(t2, edge) > std::f64::consts::PI + 1e-9
        })
        .count()
}
