//! External nodes (paper 3.5): each internal node moved outward by the printable distance, along the
//! vector from its curve's centre (the paper) or along the surface normal (option).

use super::articulation::{newell_normal, RingPositions};
use super::node_division::CurveParam;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::options::Vocabulary;
use crate::slicing::Curve;
use nalgebra::{Point3, Vector3};

/// Direction along which external nodes are offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum OffsetMode {
    /// From the curve centre through the node, as the paper does, within the curve's mean plane:
    /// near a joint the curves are far from planar (the crotch points rise above the centre) and
    /// the unprojected vector would throw those external nodes up into the crotch.
    #[default]
    CentreVector,
    /// The mesh normal at the node, turned to point away from the curve centre.
    SurfaceNormal,
    /// The outward normal of the node ring within the curve's mean plane (perpendicular to the
    /// chord from the previous to the next node): on non-convex curves, such as the waisted curves
    /// just below a joint, centre vectors of neighbouring nodes cross and external nodes bunch up.
    CurveNormal,
}

impl Vocabulary for OffsetMode {
    const ALL: &'static [Self] = &[
        OffsetMode::CentreVector,
        OffsetMode::SurfaceNormal,
        OffsetMode::CurveNormal,
    ];
    const WHAT: &'static str = "offset mode";
}

/// The external position of each internal node of `curve`.
pub fn offset_nodes(
    curve_index: usize,
    curve: &Curve,
    nodes: &[(Point3<f64>, CurveParam)],
    distance: f64,
    mode: OffsetMode,
    normals: Option<&[Vector3<f64>]>,
) -> Result<Vec<Point3<f64>>> {
    let plane = newell_normal(&curve.points)
        .try_normalize(1e-12)
        .unwrap_or_else(Vector3::z);
    let m = nodes.len();
    nodes
        .iter()
        .enumerate()
        .map(|(k, &(p, param))| {
            let out = p - curve.centre;
            let radial = out - plane * out.dot(&plane);
            let dir = match (mode, normals) {
                (OffsetMode::CurveNormal, _) => (nodes[(k + 1) % m].0 - nodes[(k + m - 1) % m].0).cross(&plane),
                (_, None) => radial,
                (_, Some(n)) => {
                    let next = (param.segment + 1) % n.len();
                    let normal = n[param.segment] * (1.0 - param.t) + n[next] * param.t;
                    if normal.dot(&radial) < 0.0 {
                        -normal
                    } else {
                        normal
                    }
                }
            };
            dir.try_normalize(1e-9).map(|d| p + d * distance).ok_or_else(|| {
                Error::InvalidArgument(format!(
                    "curve {curve_index}, node {k}: no offset direction (node at the curve centre or zero normal)"
                ))
            })
        })
        .collect()
}

/// External nodes of a child's articulated base layer offset along the mean of their own and their
/// parent node's direction: at the crotch the child's own direction points into the other child
/// while the parent's points sideways, and either alone makes one of the external struts (down to
/// the parent, or up the child) span both offsets.
pub fn blend_base_offsets(child: &mut RingPositions, parent: &RingPositions, columns: &[u32], distance: f64) {
    for (k, &c) in columns.iter().enumerate() {
        let (Some(&int), Some(&ext), Some(&p_int), Some(&p_ext)) = (
            child.int.get(k),
            child.ext.get(k),
            parent.int.get(c as usize),
            parent.ext.get(c as usize),
        ) else {
            continue;
        };
        let own = (ext - int) / distance;
        let theirs = (p_ext - p_int) / distance;
        if let Some(dir) = (own + theirs).try_normalize(1e-6) {
            child.ext[k] = int + dir * distance;
        }
    }
}

/// The mesh normal at each point of `curve`: the area-weighted normal of the triangles of the
/// edge the point lies on.
pub fn curve_normals(mesh: &Mesh, curve_index: usize, curve: &Curve) -> Result<Vec<Vector3<f64>>> {
    let topo = mesh.topology();
    let edge_tris = topo.edge_triangles();
    curve
        .edges
        .iter()
        .enumerate()
        .map(|(i, &e)| {
            let tris = edge_tris.get(e as usize).ok_or_else(|| {
                Error::InvalidArgument(format!(
                    "curve {curve_index}, point {i}: edge {e} is not an edge of the mesh ({} edges)",
                    edge_tris.len()
                ))
            })?;
            Ok(tris
                .iter()
                .filter(|&&t| (t as usize) < mesh.n_triangles())
                .fold(Vector3::zeros(), |acc, &t| acc + mesh.triangle_cross(t as usize)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::node_division::divide;
    use crate::lattice::synthetic;

    #[test]
    fn centre_vector_offset_moves_nodes_radially_by_the_distance() {
        let layers = synthetic::tube(1, 50.0, 20.0, 64).0;
        let curve = &layers.curves[0];
        let nodes = divide(curve, 8);
        let ext = offset_nodes(0, curve, &nodes, 30.0, OffsetMode::CentreVector, None).unwrap();
        for (e, (p, _)) in ext.iter().zip(&nodes) {
            assert!(((e - curve.centre).norm() - 80.0).abs() < 1e-9);
            assert!(((e - p).norm() - 30.0).abs() < 1e-9);
        }
    }

    #[test]
    fn centre_vector_offset_stays_in_the_curve_plane() {
        let mut layers = synthetic::tube(1, 50.0, 20.0, 64).0;
        // Lift two opposite points (a saddle-like rise): their offsets stay horizontal.
        layers.curves[0].points[16].z += 15.0;
        layers.curves[0].points[48].z += 15.0;
        let curve = &layers.curves[0];
        let nodes = divide(curve, 4);
        let ext = offset_nodes(0, curve, &nodes, 30.0, OffsetMode::CentreVector, None).unwrap();
        assert!(nodes[1].0.z > 10.0, "node 1 sits on the raised point");
        assert!((ext[1].z - nodes[1].0.z).abs() < 1e-9 && ((ext[1] - nodes[1].0).norm() - 30.0).abs() < 1e-9);
    }

    #[test]
    fn curve_normal_offset_is_perpendicular_to_the_ring() {
        let layers = synthetic::tube(1, 50.0, 20.0, 64).0;
        let curve = &layers.curves[0];
        let nodes = divide(curve, 8);
        let ext = offset_nodes(0, curve, &nodes, 30.0, OffsetMode::CurveNormal, None).unwrap();
        for (k, e) in ext.iter().enumerate() {
            let chord = nodes[(k + 1) % 8].0 - nodes[(k + 7) % 8].0;
            assert!((e - nodes[k].0).dot(&chord).abs() < 1e-9);
            assert!(((e - curve.centre).norm() - 80.0).abs() < 1e-9, "outward on a circle");
        }
    }

    #[test]
    fn surface_normal_offset_is_turned_outward() {
        let layers = synthetic::tube(1, 50.0, 20.0, 16).0;
        let curve = &layers.curves[0];
        // Inward-pointing, tilted normals: the offset must still go outward.
        let normals: Vec<Vector3<f64>> = curve
            .points
            .iter()
            .map(|p| -(p - curve.centre) + Vector3::new(0.0, 0.0, 10.0))
            .collect();
        let nodes = divide(curve, 4);
        let ext = offset_nodes(0, curve, &nodes, 30.0, OffsetMode::SurfaceNormal, Some(&normals)).unwrap();
        for (e, (p, _)) in ext.iter().zip(&nodes) {
            assert!((e - curve.centre).norm() > (p - curve.centre).norm());
            assert!(e.z < p.z, "follows the (flipped) normal, not the radial vector");
        }
    }

    #[test]
    fn a_node_at_the_centre_is_an_error() {
        let mut layers = synthetic::tube(1, 50.0, 20.0, 16).0;
        layers.curves[0].centre = layers.curves[0].points[0];
        let nodes = divide(&layers.curves[0], 4);
        assert!(matches!(
            offset_nodes(0, &layers.curves[0], &nodes, 30.0, OffsetMode::CentreVector, None),
            Err(Error::InvalidArgument(_))
        ));
    }
}
