//! Wavefront OBJ polylines for Rhino: one group per strut kind (`g horizontal_zigzag`, ...) and
//! one group `layers` holding each layer curve as an object named by its `{branch;layer}` path.
//! Rhino's OBJ import can map groups to layers, so each kind lands on its own layer.

use super::{check_visits, kind_runs, layer_name, write_error};
use crate::error::Result;
use crate::graph_gen::CurveGraph;
use crate::lattice::StrutKind;
use crate::options::Vocabulary;
use crate::path::Visit;
use crate::slicing::Layers;
use nalgebra::Point3;
use std::io::Write;

/// Writes the struts of `visits` (grouped by kind) and, when given, the layer curves.
pub fn write(visits: &[Visit], layers: Option<&Layers>, graph: Option<&CurveGraph>, out: &mut dyn Write) -> Result<()> {
    check_visits(visits)?;
    let mut s = format!(
        "# appg {}: struts by kind and layer curves\n",
        env!("CARGO_PKG_VERSION")
    );
    let mut n_vertices = 0usize;
    let mut polyline = |s: &mut String, points: &[Point3<f64>], closed: bool| {
        for p in points {
            *s += &format!("v {} {} {}\n", p.x, p.y, p.z);
        }
        *s += "l";
        for i in 1..=points.len() {
            *s += &format!(" {}", n_vertices + i);
        }
        if closed {
            *s += &format!(" {}", n_vertices + 1);
        }
        s.push('\n');
        n_vertices += points.len();
    };
    let runs = kind_runs(visits);
    for &kind in StrutKind::ALL {
        let mut first = true;
        for (i, (_, points)) in runs.iter().enumerate().filter(|(_, r)| r.0 == kind) {
            if first {
                s += &format!("g {}\n", kind.name());
                first = false;
            }
            s += &format!("o {}_{i}\n", kind.name());
            polyline(&mut s, points, false);
        }
    }
    if let Some(layers) = layers {
        s += "g layers\n";
        for (c, curve) in layers.curves.iter().enumerate().filter(|(_, c)| c.points.len() >= 2) {
            s += &format!("o {}\n", layer_name(c, graph));
            polyline(&mut s, &curve.points, curve.closed);
        }
    }
    out.write_all(s.as_bytes()).map_err(write_error("OBJ"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn groups_and_indices() {
        let v = visits();
        let layers = Layers {
            levels: vec![0.0],
            curves: vec![crate::slicing::Curve {
                points: vec![Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)],
                edges: vec![0, 1, 2],
                params: vec![0.5; 3],
                closed: true,
                level_index: 0,
                level: 0.0,
                length: 3.41,
                centre: Point3::new(0.3, 0.3, 0.0),
            }],
            warnings: vec![],
        };
        let mut buf = Vec::new();
        write(&v, Some(&layers), None, &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        let n_v = s.lines().filter(|l| l.starts_with("v ")).count();
        for l in s.lines().filter(|l| l.starts_with("l ")) {
            assert!(l[2..].split(' ').all(|i| (1..=n_v).contains(&i.parse().unwrap())));
        }
        assert_eq!(s.matches("g travel").count(), 1);
        assert!(s.contains("g layers\no layer_0\n"));
        // The closed layer repeats its first vertex.
        let last = s.lines().last().unwrap();
        let idx: Vec<&str> = last[2..].split(' ').collect();
        assert_eq!(idx.first(), idx.last());
    }
}
