//! Hand-built stage results for the export and picture tests: a cylinder with a height field,
//! a Y-shaped stack of layers with its graph, and a woven path over it with every strut kind,
//! tilted tool axes, two speeds and dwells.
#![allow(dead_code)]

use appg::graph_gen::{Branch, CurveGraph};
use appg::lattice::StrutKind;
use appg::path::Visit;
use appg::slicing::{Curve, Layers};
use appg::Mesh;
use nalgebra::{Point3, Rotation3, Vector3};
use std::f64::consts::TAU;

pub fn circle(centre: Point3<f64>, axis: Vector3<f64>, radius: f64, n: usize, level_index: u32) -> Curve {
    let rot = Rotation3::rotation_between(&Vector3::z(), &axis).unwrap_or_else(Rotation3::identity);
    let points: Vec<Point3<f64>> = (0..n)
        .map(|k| {
            let a = TAU * k as f64 / n as f64;
            centre + rot * Vector3::new(radius * a.cos(), radius * a.sin(), 0.0)
        })
        .collect();
    Curve {
        edges: (0..n as u32).collect(),
        params: vec![0.5; n],
        closed: true,
        level_index,
        level: 20.0 * level_index as f64,
        length: TAU * radius,
        centre,
        points,
    }
}

/// An open cylinder r = 60, h = 300, its height field and a layer every 20 mm.
pub fn tube() -> (Mesh, Vec<f64>, Layers) {
    let (n_around, n_rings) = (32usize, 31usize);
    let mut positions = Vec::new();
    for j in 0..n_rings {
        for k in 0..n_around {
            let a = TAU * k as f64 / n_around as f64;
            positions.push(Point3::new(60.0 * a.cos(), 60.0 * a.sin(), 10.0 * j as f64));
        }
    }
    let id = |j: usize, k: usize| (j * n_around + k % n_around) as u32;
    let mut triangles = Vec::new();
    for j in 0..n_rings - 1 {
        for k in 0..n_around {
            triangles.push([id(j, k), id(j, k + 1), id(j + 1, k + 1)]);
            triangles.push([id(j, k), id(j + 1, k + 1), id(j + 1, k)]);
        }
    }
    let field: Vec<f64> = positions.iter().map(|p| p.z).collect();
    let mesh = Mesh::from_triangles(positions, &triangles).expect("cylinder is a valid mesh");
    let curves: Vec<Curve> = (0..16)
        .map(|j| circle(Point3::new(0.0, 0.0, 20.0 * j as f64), Vector3::z(), 60.0, 64, j))
        .collect();
    let layers = Layers {
        levels: curves.iter().map(|c| c.level).collect(),
        curves,
        warnings: vec![],
    };
    (mesh, field, layers)
}

/// A root of 5 layers splitting into two branches of 5 layers tilted +-25 degrees.
pub fn y_layers() -> (Layers, CurveGraph) {
    let mut curves = Vec::new();
    for j in 0..5 {
        curves.push(circle(
            Point3::new(0.0, 0.0, 40.0 * j as f64),
            Vector3::z(),
            80.0,
            48,
            j,
        ));
    }
    let top = Point3::new(0.0, 0.0, 160.0);
    for side in [-1.0, 1.0] {
        let axis = Vector3::new(side * 25f64.to_radians().sin(), 0.0, 25f64.to_radians().cos());
        for j in 1..=5 {
            let c = top + axis * 40.0 * j as f64 + Vector3::new(side * 40.0, 0.0, 0.0);
            curves.push(circle(c, axis, 45.0, 32, 4 + j));
        }
    }
    let n = curves.len();
    let mut edges = vec![];
    for c in 0..4u32 {
        edges.push([c, c + 1]);
    }
    for b in 0..2u32 {
        let first = 5 + 5 * b;
        edges.push([4, first]);
        for c in first..first + 4 {
            edges.push([c, c + 1]);
        }
    }
    let mut lower = vec![vec![]; n];
    let mut upper = vec![vec![]; n];
    for &[a, b] in &edges {
        upper[a as usize].push(b);
        lower[b as usize].push(a);
    }
    let branches = vec![
        Branch {
            curves: (0..5).collect(),
            parent: None,
            children: vec![1, 2],
        },
        Branch {
            curves: (5..10).collect(),
            parent: Some(0),
            children: vec![],
        },
        Branch {
            curves: (10..15).collect(),
            parent: Some(0),
            children: vec![],
        },
    ];
    let mut curve_path = vec![[0u32, 0u32]; n];
    for (b, br) in branches.iter().enumerate() {
        for (j, &c) in br.curves.iter().enumerate() {
            curve_path[c as usize] = [b as u32, j as u32];
        }
    }
    let graph = CurveGraph {
        n_curves: n,
        edges,
        lower,
        upper,
        joints: vec![4],
        branches,
        curve_path,
        cycles: vec![],
        junctions: vec![],
        warnings: vec![],
    };
    let layers = Layers {
        levels: (0..10).map(|j| 40.0 * j as f64).collect(),
        curves,
        warnings: vec![],
    };
    (layers, graph)
}

fn visit(position: Point3<f64>, axis: Vector3<f64>, kind: StrutKind, speed: f64, dwell: f64) -> Visit {
    Visit {
        node: 0,
        position,
        tool_axis: axis.normalize(),
        kind,
        extrude: kind != StrutKind::Travel,
        speed,
        dwell,
    }
}

/// A woven path over `layers`, branch by branch: per layer a horizontal zigzag between internal
/// and external nodes, the internal ring, then vertical and inclined zigzags up to the next
/// layer; a travel to the start of each branch. The tool axis leans with the branch.
pub fn woven_path(layers: &Layers, graph: &CurveGraph, nodes_per_layer: usize) -> Vec<Visit> {
    let mut visits = Vec::new();
    for branch in &graph.branches {
        for (j, &c) in branch.curves.iter().enumerate() {
            let curve = &layers.curves[c as usize];
            let axis_up = graph.upper[c as usize]
                .first()
                .map(|&u| layers.curves[u as usize].centre - curve.centre)
                .unwrap_or_else(|| curve.centre - layers.curves[graph.lower[c as usize][0] as usize].centre)
                .normalize();
            let axis = -axis_up;
            let step = curve.points.len() / nodes_per_layer;
            let internal: Vec<Point3<f64>> = (0..nodes_per_layer).map(|k| curve.points[k * step]).collect();
            let external: Vec<Point3<f64>> = internal
                .iter()
                .map(|p| p + (p - curve.centre).normalize() * 30.0)
                .collect();
            if j == 0 {
                visits.push(visit(
                    internal[0] + Vector3::new(0.0, 0.0, 20.0),
                    axis,
                    StrutKind::Travel,
                    0.1,
                    0.0,
                ));
            }
            for (i, e) in internal.iter().zip(&external) {
                visits.push(visit(*i, axis, StrutKind::HorizontalZigzag, 0.03, 0.0));
                visits.push(visit(*e, axis, StrutKind::HorizontalZigzag, 0.03, 0.0));
            }
            for p in &internal {
                visits.push(visit(*p, axis, StrutKind::Horizontal, 0.03, 0.0));
            }
            if let Some(&next) = branch.curves.get(j + 1) {
                let up = &layers.curves[next as usize];
                let up_pt = |k: usize| up.points[k * (up.points.len() / nodes_per_layer)];
                for (k, i) in internal.iter().enumerate() {
                    visits.push(visit(up_pt(k), axis, StrutKind::VerticalZigzag, 0.03, 0.4));
                    visits.push(visit(*i, axis, StrutKind::VerticalZigzag, 0.03, 0.0));
                }
                let up_ext = |k: usize| up_pt(k) + (up_pt(k) - up.centre).normalize() * 30.0;
                visits.push(visit(up_ext(0), axis, StrutKind::InclinedZigzag, 0.025, 0.0));
            }
        }
    }
    if let Some(first) = visits.first_mut() {
        first.kind = StrutKind::Travel;
        first.extrude = false;
    }
    for (i, v) in visits.iter_mut().enumerate() {
        v.node = i as u32;
    }
    visits
}
