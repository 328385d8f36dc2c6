//! The skeleton graph (paper Fig. 5): one node per layer curve at its centre, coloured by branch,
//! the graph edges, the branch joints (degree >= 3) and the leaves, over the faint layer curves
//! (thinned to about a pixel between points; all drawn into one image past the vector budget, see
//! the module `render`).

use super::colour::Colour;
use super::legend::{canvas, captions, key_disc, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, View};
use super::{thinned, Item, Picture, TextSize};
use crate::error::{Error, Result};
use crate::graph_gen::{CurveGraph, TopologyReport};
use crate::slicing::Layers;

/// Qualitative colours for branches (Tableau 10), reused cyclically.
const BRANCH_COLOURS: [Colour; 8] = [
    Colour::rgb(78, 121, 167),
    Colour::rgb(242, 142, 43),
    Colour::rgb(89, 161, 79),
    Colour::rgb(176, 122, 161),
    Colour::rgb(237, 201, 72),
    Colour::rgb(118, 183, 178),
    Colour::rgb(156, 117, 95),
    Colour::rgb(255, 157, 167),
];
const JOINT: Colour = Colour::rgb(200, 30, 30);

/// The skeleton picture of a curve graph over its layers.
pub fn skeleton_picture(layers: &Layers, graph: &CurveGraph) -> Result<Picture> {
    if graph.n_curves != layers.curves.len()
        || graph.lower.len() != graph.n_curves
        || graph.upper.len() != graph.n_curves
    {
        return Err(Error::InvalidArgument(format!(
            "the graph has {} curves but the layers have {}",
            graph.n_curves,
            layers.curves.len()
        )));
    }
    let centre = |c: u32| {
        layers.curves.get(c as usize).map(|k| k.centre).ok_or_else(|| {
            Error::InvalidArgument(format!("graph refers to curve {c}, there are {}", layers.curves.len()))
        })
    };
    let all_points = layers
        .curves
        .iter()
        .flat_map(|c| c.points.iter().chain(std::iter::once(&c.centre)));
    let panels = layout(all_points, &[View::Front, View::Side], PANEL_AREA, 40.0)?;
    let degree = |c: usize| graph.lower[c].len() + graph.upper[c].len();
    // Counted as the topology report counts them, so the picture and `appg topology` agree.
    let report = TopologyReport::new(graph);
    let mut p = canvas(
        "Skeleton graph of the layers (paper Fig. 5)",
        &format!(
            "{} nodes (layer centres), {} edges, {} joints, {} leaves (sink ends), {} roots (source ends), {} branches, {} cycles",
            graph.n_curves,
            graph.edges.len(),
            graph.joints.len(),
            report.n_leaves,
            report.n_roots,
            graph.branches.len(),
            graph.cycles.len()
        ),
    );
    captions(&mut p, &panels);
    let mut branch_of = vec![0usize; graph.n_curves];
    for (b, branch) in graph.branches.iter().enumerate() {
        for &c in &branch.curves {
            if let Some(slot) = branch_of.get_mut(c as usize) {
                *slot = b;
            }
        }
    }
    let first = p.items.len();
    for panel in &panels {
        for curve in &layers.curves {
            p.push(Item::Line {
                points: thinned(curve.points.iter().map(|q| panel.px(q))),
                colour: Colour::LIGHT,
                width: 1.0,
                closed: curve.closed,
            });
        }
        for &[a, b] in &graph.edges {
            p.push(Item::Line {
                points: vec![panel.px(&centre(a)?), panel.px(&centre(b)?)],
                colour: Colour::rgb(60, 60, 60),
                width: 2.0,
                closed: false,
            });
        }
        for (c, &branch) in branch_of.iter().enumerate() {
            let at = panel.px(&centre(c as u32)?);
            let (radius, fill, outline) = match degree(c) {
                d if d >= 3 => (7.0, JOINT, Some(Colour::TEXT)),
                1 => (5.5, Colour::rgb(255, 255, 255), Some(Colour::TEXT)),
                _ => (3.5, BRANCH_COLOURS[branch % BRANCH_COLOURS.len()], None),
            };
            p.push(Item::Disc {
                centre: at,
                radius,
                fill,
                outline,
            });
        }
    }
    let end = p.items.len();
    p.bound_vectors(first..end, PANEL_AREA)?;
    let x = 40.0;
    let mut y = LEGEND_Y;
    y = key_disc(
        &mut p,
        [x, y],
        BRANCH_COLOURS[0],
        3.5,
        None,
        "layer centre (node), coloured by branch",
    );
    key_disc(
        &mut p,
        [x, y],
        JOINT,
        7.0,
        Some(Colour::TEXT),
        "branch joint (degree >= 3)",
    );
    let x = 520.0;
    let y = key_disc(
        &mut p,
        [x, LEGEND_Y],
        Colour::rgb(255, 255, 255),
        5.5,
        Some(Colour::TEXT),
        "end: the source (root) or a sink (leaf)",
    );
    key_line(
        &mut p,
        [x, y],
        Colour::rgb(60, 60, 60),
        2.0,
        "graph edge (adjacent layers)",
    );
    branch_key(&mut p, graph.branches.len(), [1000.0, LEGEND_Y]);
    scale_bar(&mut p, panels[0].scale());
    Ok(p)
}

/// The branch colours and their branch numbers (colours repeat after the palette's length).
fn branch_key(p: &mut Picture, branches: usize, at: [f32; 2]) {
    p.text(at, "branches (by colour):", TextSize::Small);
    for (b, &fill) in BRANCH_COLOURS.iter().take(branches).enumerate() {
        let x = at[0] + 28.0 + 48.0 * b as f32;
        p.push(Item::Disc {
            centre: [x, at[1] + 36.0],
            radius: 6.0,
            fill,
            outline: None,
        });
        p.text([x + 9.0, at[1] + 27.0], b.to_string(), TextSize::Small);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_subtitle_counts_as_the_topology_report_and_every_branch_has_a_key() {
        let (layers, graph, _) = crate::lattice::synthetic::y_tree(6, 5, 30.0, 20.0);
        let p = skeleton_picture(&layers, &graph).unwrap();
        let report = TopologyReport::new(&graph);
        let texts: Vec<&str> = p
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Text { text, .. } => Some(text.as_str()),
                _ => None,
            })
            .collect();
        let counts = format!("{} leaves (sink ends), {} roots", report.n_leaves, report.n_roots);
        assert!(texts.iter().any(|t| t.contains(&counts)), "{texts:?}");
        assert_eq!((report.n_leaves, report.n_roots), (2, 1));
        for b in 0..graph.branches.len() {
            assert!(texts.contains(&b.to_string().as_str()), "branch {b} in the key");
        }
    }
}
