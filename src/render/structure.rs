//! The structure check: the worst partially printed state with every printed strut coloured by
//! how far its nodes move under self-weight, and the largest deflection of every layer step
//! against the tolerance as a plot.

use super::colour::{field_colour, Colour};
use super::legend::{canvas, captions, colour_bar, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, View};
use super::{Item, Picture, TextSize};
use crate::error::{Error, Result};
use crate::lattice::Lattice;
use crate::structure::StructureReport;

/// Share of the panel area the views take; the plot has the rest.
const VIEWS_SHARE: f32 = 0.62;

/// The picture of `report`'s worst state, whose node displacements (six per node, translation
/// first, mm) are `displacements` (from [`crate::structure::Analysis::displacements`]).
pub fn structure_picture(lattice: &Lattice, report: &StructureReport, displacements: &[[f64; 6]]) -> Result<Picture> {
    let worst = report
        .worst
        .first()
        .map(|&i| &report.states[i])
        .ok_or_else(|| Error::EmptyResult("the structure check has no state with a deflection to draw".into()))?;
    if displacements.len() != lattice.nodes.len() {
        return Err(Error::InvalidArgument(format!(
            "{} node displacements for a lattice of {} nodes",
            displacements.len(),
            lattice.nodes.len()
        )));
    }
    let moved: Vec<f64> = displacements
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .collect();
    let peak = worst.max_displacement.map_or(0.0, |p| p.value);
    let struts = &lattice.struts[..worst.struts];
    let mut p = canvas(
        "Structure: the worst printed state, coloured by displacement",
        &format!(
            "after {} of {} struts (layer step {}): {:.4} mm at most, tolerance {} mm; {}",
            worst.struts,
            lattice.struts.len(),
            worst.layer,
            peak,
            report.tolerance,
            if report.pass {
                "every state stands"
            } else {
                "NOT every state stands"
            }
        ),
    );
    let [x, y, w, h] = PANEL_AREA;
    let views_area = [x, y, w * VIEWS_SHARE, h];
    let positions = struts.iter().flat_map(|s| {
        [
            &lattice.nodes[s.a as usize].position,
            &lattice.nodes[s.b as usize].position,
        ]
    });
    let panels = layout(positions, &[View::Front, View::Axonometric], views_area, 30.0)?;
    captions(&mut p, &panels);
    let first = p.items.len();
    let scale = peak.max(1e-12);
    for panel in &panels {
        let mut order: Vec<(f64, usize)> = struts
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let (a, b) = (
                    &lattice.nodes[s.a as usize].position,
                    &lattice.nodes[s.b as usize].position,
                );
                (panel.depth(a) + panel.depth(b), i)
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, i) in &order {
            let s = struts[i];
            let t = (moved[s.a as usize] + moved[s.b as usize]) / (2.0 * scale);
            let (a, b) = (
                &lattice.nodes[s.a as usize].position,
                &lattice.nodes[s.b as usize].position,
            );
            p.push(Item::Line {
                points: vec![panel.px(a), panel.px(b)],
                colour: field_colour(t),
                width: 1.3,
                closed: false,
            });
        }
    }
    let end = p.items.len();
    p.bound_vectors(first..end, views_area)?;
    plot(
        &mut p,
        report,
        [
            x + w * VIEWS_SHARE + 40.0,
            y + 30.0,
            w * (1.0 - VIEWS_SHARE) - 60.0,
            h - 90.0,
        ],
    );
    let ticks: Vec<(f64, String)> = [0.0, 0.5, 1.0]
        .iter()
        .map(|&t| (t, format!("{:.3} mm", t * peak)))
        .collect();
    let next = colour_bar(
        &mut p,
        [40.0, LEGEND_Y],
        "node displacement (mean of the strut's ends)",
        &ticks,
        field_colour,
    );
    key_line(&mut p, [next, LEGEND_Y + 24.0], Colour::FLAT, 1.5, "tolerance (plot)");
    scale_bar(&mut p, panels[0].scale());
    Ok(p)
}

/// The largest deflection per layer step in printing order, inside `frame` (x, y, w, h); the
/// tolerance as a line when it is within the plot's range, failing steps in red.
fn plot(p: &mut Picture, report: &StructureReport, frame: [f32; 4]) {
    let [x, y, w, h] = frame;
    let values: Vec<Option<f64>> = report
        .layers
        .iter()
        .map(|l| l.max_displacement.map(|m| m.value))
        .collect();
    let top = values.iter().flatten().fold(0.0f64, |a, &b| a.max(b)).max(1e-12) * 1.1;
    let n = values.len().max(2) as f32 - 1.0;
    let at = |i: usize, v: f64| [x + w * i as f32 / n, y + h - h * (v / top).min(1.0) as f32];
    p.push(Item::Line {
        points: vec![[x, y], [x, y + h], [x + w, y + h]],
        colour: Colour::TEXT,
        width: 1.0,
        closed: false,
    });
    p.text([x, y - 24.0], "largest deflection per layer step (mm)", TextSize::Small);
    p.text([x + 6.0, y], format!("{top:.4}"), TextSize::Small);
    p.text(
        [x + w - 120.0, y + h + 6.0],
        format!("{} layer steps", values.len()),
        TextSize::Small,
    );
    let points: Vec<[f32; 2]> = values
        .iter()
        .enumerate()
        .map(|(i, v)| at(i, v.unwrap_or(0.0)))
        .collect();
    p.push(Item::Line {
        points: points.clone(),
        colour: Colour::STEEP,
        width: 1.5,
        closed: false,
    });
    for (l, point) in report.layers.iter().zip(&points) {
        if !l.pass {
            p.push(Item::Disc {
                centre: *point,
                radius: 3.5,
                fill: Colour::FLAT,
                outline: None,
            });
        }
    }
    if report.tolerance < top {
        let ty = at(0, report.tolerance)[1];
        p.push(Item::Line {
            points: vec![[x, ty], [x + w, ty]],
            colour: Colour::FLAT,
            width: 1.5,
            closed: false,
        });
    } else {
        p.text(
            [x + 6.0, y + 24.0],
            format!(
                "tolerance {} mm: above the plot, {:.0}x the largest",
                report.tolerance,
                report.tolerance / (top / 1.1)
            ),
            TextSize::Small,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, LatticeOptions};
    use crate::monitor::Monitor;
    use crate::structure::{Analysis, StructureOptions};

    #[test]
    fn the_worst_state_is_drawn_strut_by_strut_and_every_layer_step_plotted() {
        let (layers, graph, order) = synthetic::y_tree(3, 4, 40.0, 20.0);
        let lattice = Lattice::build(
            &layers,
            &graph,
            &order,
            &LatticeOptions {
                node_interval: 12.0,
                ..Default::default()
            },
        )
        .unwrap();
        let options = StructureOptions::default();
        let report = StructureReport::analyse(&lattice, &options, &Monitor::none()).unwrap();
        let worst = &report.states[report.worst[0]];
        let (_, u) = Analysis::new(&lattice, &options)
            .unwrap()
            .displacements(worst.struts)
            .unwrap();
        let p = structure_picture(&lattice, &report, &u).unwrap();
        let struts = p
            .items
            .iter()
            .filter(|i| matches!(i, Item::Line { width, .. } if *width == 1.3))
            .count();
        assert_eq!(struts, 2 * worst.struts, "every printed strut in both views");
        let plotted = p.items.iter().find_map(|i| match i {
            Item::Line { points, width, .. } if *width == 1.5 && points.len() > 2 => Some(points.len()),
            _ => None,
        });
        assert_eq!(plotted, Some(report.layers.len()));
        assert!(
            structure_picture(&lattice, &report, &u[1..]).is_err(),
            "displacements of another lattice"
        );
    }
}
