//! Hand-built adjusted layers, graphs and orders for unit tests: a tube, a Y and a diamond.

use crate::dfs::Order;
use crate::graph_gen::{Branch, CurveGraph};
use crate::slicing::{Curve, Layers};
use nalgebra::Point3;

/// A counter-clockwise circle of `n` points with its seam at angle 0.
pub fn circle(centre: Point3<f64>, radius: f64, n: usize, level_index: u32, level: f64) -> Curve {
    let points: Vec<Point3<f64>> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            centre + nalgebra::Vector3::new(radius * a.cos(), radius * a.sin(), 0.0)
        })
        .collect();
    let length = (0..n).map(|i| (points[(i + 1) % n] - points[i]).norm()).sum();
    Curve {
        edges: vec![0; n],
        params: vec![0.0; n],
        points,
        closed: true,
        level_index,
        level,
        length,
        centre,
    }
}

/// The graph of branches given as lists of curve indices with their parents.
pub fn graph(n_curves: usize, branches: Vec<(Vec<u32>, Option<u32>)>) -> CurveGraph {
    let mut g = CurveGraph {
        n_curves,
        edges: vec![],
        lower: vec![vec![]; n_curves],
        upper: vec![vec![]; n_curves],
        joints: vec![],
        branches: vec![],
        curve_path: vec![[0, 0]; n_curves],
        cycles: vec![],
        junctions: vec![],
        warnings: vec![],
    };
    for (i, (curves, parent)) in branches.iter().enumerate() {
        for (j, &c) in curves.iter().enumerate() {
            g.curve_path[c as usize] = [i as u32, j as u32];
        }
        g.branches.push(Branch {
            curves: curves.clone(),
            parent: *parent,
            children: vec![],
        });
        if let Some(p) = parent {
            g.branches[*p as usize].children.push(i as u32);
        }
    }
    for b in 0..g.branches.len() {
        let curves = g.branches[b].curves.clone();
        let below = g.branches[b]
            .parent
            .and_then(|p| g.branches[p as usize].curves.last().copied());
        for (j, &c) in curves.iter().enumerate() {
            let lower = if j == 0 { below } else { Some(curves[j - 1]) };
            if let Some(l) = lower {
                g.edges.push([l, c]);
                g.lower[c as usize].push(l);
                g.upper[l as usize].push(c);
            }
        }
    }
    g.joints = (0..n_curves as u32)
        .filter(|&c| g.lower[c as usize].len() + g.upper[c as usize].len() >= 3)
        .collect();
    g
}

/// Order of the curves as given, with jumps where a curve does not follow its lower neighbour.
pub fn order(graph: &CurveGraph, layers: &Layers, curves: Vec<u32>) -> Order {
    let mut jumps = vec![];
    let mut travel = 0.0;
    for i in 1..curves.len() {
        if !graph.lower[curves[i] as usize].contains(&curves[i - 1]) {
            jumps.push(i);
            travel += (layers.curves[curves[i] as usize].centre - layers.curves[curves[i - 1] as usize].centre).norm();
        }
    }
    Order {
        curves,
        jumps,
        jump_travel: travel,
    }
}

/// A vertical tube of `n_layers` circles of `radius`, `spacing` apart, `points` points each.
pub fn tube(n_layers: usize, radius: f64, spacing: f64, points: usize) -> (Layers, CurveGraph, Order) {
    let curves: Vec<Curve> = (0..n_layers)
        .map(|j| {
            circle(
                Point3::new(0.0, 0.0, j as f64 * spacing),
                radius,
                points,
                j as u32,
                j as f64 * spacing,
            )
        })
        .collect();
    let layers = Layers {
        levels: curves.iter().map(|c| c.level).collect(),
        curves,
        warnings: vec![],
    };
    let g = graph(n_layers, vec![((0..n_layers as u32).collect(), None)]);
    let o = order(&g, &layers, (0..n_layers as u32).collect());
    (layers, g, o)
}

/// A Y: `root` circles of `radius`, then two leaning stacks of `child` circles of half the radius
/// whose first rings are 12 mm apart at the crotch. DFS order: root, left child, (jump) right child.
pub fn y_tree(root: usize, child: usize, radius: f64, spacing: f64) -> (Layers, CurveGraph, Order) {
    let mut curves = vec![];
    for j in 0..root {
        let z = j as f64 * spacing;
        curves.push(circle(Point3::new(0.0, 0.0, z), radius, 96, j as u32, z));
    }
    let mut branches = vec![((0..root as u32).collect::<Vec<u32>>(), None)];
    for side in [-1.0, 1.0] {
        let mut ids = vec![];
        for j in 0..child {
            let level = root + j;
            let z = level as f64 * spacing;
            let x = side * (radius / 2.0 + 6.0 + 4.0 * j as f64);
            ids.push(curves.len() as u32);
            curves.push(circle(Point3::new(x, 0.0, z), radius / 2.0, 64, level as u32, z));
        }
        branches.push((ids, Some(0)));
    }
    let n = curves.len();
    let layers = Layers {
        levels: (0..root + child).map(|j| j as f64 * spacing).collect(),
        curves,
        warnings: vec![],
    };
    let g = graph(n, branches);
    let o = order(&g, &layers, (0..n as u32).collect());
    (layers, g, o)
}

/// A diamond: the Y of [`y_tree`] (`n` layers per branch), its children going straight up and
/// merging into `n` circles of the root's radius above them. DFS order: root, left child, (jump)
/// right child, merged branch (a child of the left one, as graph_gen numbers a merge).
pub fn diamond(n: usize, radius: f64, spacing: f64) -> (Layers, CurveGraph, Order) {
    let (mut layers, graph_y, _) = y_tree(n, n, radius, spacing);
    let mut branches: Vec<(Vec<u32>, Option<u32>)> =
        graph_y.branches.iter().map(|b| (b.curves.clone(), b.parent)).collect();
    for b in &branches[1..] {
        let x = layers.curves[b.0[0] as usize].centre.x;
        for &c in &b.0 {
            let curve = &mut layers.curves[c as usize];
            let shift = nalgebra::Vector3::new(x - curve.centre.x, 0.0, 0.0);
            curve.points.iter_mut().for_each(|p| *p += shift);
            curve.centre += shift;
        }
    }
    let mut merged = vec![];
    for j in 0..n {
        let level = 2 * n + j;
        let z = level as f64 * spacing;
        merged.push(layers.curves.len() as u32);
        layers
            .curves
            .push(circle(Point3::new(0.0, 0.0, z), radius, 96, level as u32, z));
        layers.levels.push(z);
    }
    branches.push((merged.clone(), Some(1)));
    let mut g = graph(layers.curves.len(), branches);
    let right_top = *g.branches[2].curves.last().unwrap_or(&0);
    g.edges.push([right_top, merged[0]]);
    g.lower[merged[0] as usize].push(right_top);
    g.upper[right_top as usize].push(merged[0]);
    g.joints.push(merged[0]);
    let o = order(&g, &layers, (0..layers.curves.len() as u32).collect());
    (layers, g, o)
}
