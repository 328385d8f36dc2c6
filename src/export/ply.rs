//! ASCII PLY of the struts and layer curves as vertices and edges, each edge with a `kind`
//! property: 0-4 the strut kinds in [`StrutKind::ALL`] order, 5 a layer-curve segment.

use super::{check_visits, kind_runs, write_error};
use crate::error::Result;
use crate::lattice::StrutKind;
use crate::options::Vocabulary;
use crate::path::Visit;
use crate::slicing::Layers;
use std::io::Write;

/// The `kind` value of layer-curve edges.
pub const LAYER_KIND: u8 = StrutKind::ALL.len() as u8;

/// Writes the struts of `visits` and, when given, the layer curves.
pub fn write(visits: &[Visit], layers: Option<&Layers>, out: &mut dyn Write) -> Result<()> {
    check_visits(visits)?;
    let mut vertices = Vec::new();
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut kinds: Vec<u8> = Vec::new();
    for (kind, points) in kind_runs(visits) {
        let base = vertices.len();
        vertices.extend(points.iter().copied());
        for i in 1..points.len() {
            edges.push([base + i - 1, base + i]);
            kinds.push(kind.code() as u8);
        }
    }
    for curve in layers.map_or(&[][..], |l| &l.curves[..]) {
        let base = vertices.len();
        let n = curve.points.len();
        vertices.extend(curve.points.iter().copied());
        let n_edges = if curve.closed && n > 2 { n } else { n.saturating_sub(1) };
        for i in 0..n_edges {
            edges.push([base + i, base + (i + 1) % n]);
            kinds.push(LAYER_KIND);
        }
    }
    let mut s = String::from("ply\nformat ascii 1.0\n");
    s += &format!("comment appg {}: struts and layer curves\n", env!("CARGO_PKG_VERSION"));
    for &k in StrutKind::ALL {
        s += &format!("comment kind {} = {}\n", k.code(), k.name());
    }
    s += &format!("comment kind {LAYER_KIND} = layer\n");
    s += &format!(
        "element vertex {}\nproperty double x\nproperty double y\nproperty double z\n",
        vertices.len()
    );
    s += &format!(
        "element edge {}\nproperty int vertex1\nproperty int vertex2\nproperty uchar kind\nend_header\n",
        edges.len()
    );
    for p in &vertices {
        s += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    for (e, k) in edges.iter().zip(&kinds) {
        s += &format!("{} {} {k}\n", e[0], e[1]);
    }
    out.write_all(s.as_bytes()).map_err(write_error("PLY"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn header_counts_match_body() {
        let v = visits();
        let mut buf = Vec::new();
        write(&v, None, &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        let count = |el: &str| -> usize {
            let line = s.lines().find(|l| l.starts_with(&format!("element {el} "))).unwrap();
            line.rsplit(' ').next().unwrap().parse().unwrap()
        };
        let body: Vec<&str> = s.split("end_header\n").nth(1).unwrap().lines().collect();
        assert_eq!(count("vertex") + count("edge"), body.len());
        assert_eq!(count("edge"), v.len() - 1, "one edge per move");
        let travel_edges = body[count("vertex")..].iter().filter(|l| l.ends_with(" 4")).count();
        assert_eq!(travel_edges, 1);
    }
}
