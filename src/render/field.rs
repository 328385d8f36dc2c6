//! The layers over the layer field (paper Fig. 4): mesh triangles coloured by the field, shaded
//! by their facing, with the layer curves drawn in depth order among them.

use super::colour::{field_colour, Colour};
use super::legend::{canvas, captions, colour_bar, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, View};
use super::{Item, Picture};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::slicing::Layers;

/// The field picture: `field` has one value per mesh vertex.
pub fn field_picture(mesh: &Mesh, field: &[f64], layers: &Layers) -> Result<Picture> {
    if field.len() != mesh.n_vertices() {
        return Err(Error::InvalidArgument(format!(
            "the field has {} values but the mesh has {} vertices",
            field.len(),
            mesh.n_vertices()
        )));
    }
    if let Some(v) = field.iter().position(|f| !f.is_finite()) {
        return Err(Error::InvalidArgument(format!("the field is not finite at vertex {v}")));
    }
    let (lo, hi) = field
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &f| (a.min(f), b.max(f)));
    let span = (hi - lo).max(1e-12);
    let views = [View::Front, View::Axonometric];
    let panels = layout(mesh.positions().iter(), &views, PANEL_AREA, 40.0)?;
    let mut p = canvas(
        "Layer field and layers (paper Fig. 4)",
        &format!(
            "field {:.1}..{:.1} mm over {} vertices; {} layer curves on {} levels",
            lo,
            hi,
            mesh.n_vertices(),
            layers.curves.len(),
            layers.levels.len()
        ),
    );
    captions(&mut p, &panels);
    for panel in &panels {
        let towards = panel.view.towards_viewer();
        // (depth, item): triangles and curve segments sorted together, far first.
        let mut items: Vec<(f64, Item)> = Vec::with_capacity(mesh.n_triangles());
        for (t, tri) in mesh.triangles().iter().enumerate() {
            let corners = mesh.triangle_points(t);
            let n = mesh.triangle_cross(t);
            let facing = if n.norm() > 0.0 {
                (n.normalize().dot(&towards)).abs()
            } else {
                0.0
            };
            let value = tri.iter().map(|&v| field[v as usize]).sum::<f64>() / 3.0;
            let depth = corners.iter().map(|c| panel.depth(c)).sum::<f64>() / 3.0;
            items.push((
                depth,
                Item::Polygon {
                    points: corners.iter().map(|c| panel.px(c)).collect(),
                    fill: field_colour((value - lo) / span).shaded(0.55 + 0.45 * facing),
                },
            ));
        }
        // A curve segment lies on the surface: nudge it towards the viewer so it wins the tie.
        let bias = mesh.mean_edge_length() * 0.5;
        for curve in &layers.curves {
            let n = curve.points.len();
            let segments = if curve.closed { n } else { n.saturating_sub(1) };
            for i in 0..segments {
                let (a, b) = (&curve.points[i], &curve.points[(i + 1) % n]);
                items.push((
                    (panel.depth(a) + panel.depth(b)) / 2.0 + bias,
                    Item::Line {
                        points: vec![panel.px(a), panel.px(b)],
                        colour: Colour::rgb(20, 20, 20),
                        width: 1.3,
                        closed: false,
                    },
                ));
            }
        }
        items.sort_by(|a, b| a.0.total_cmp(&b.0));
        p.items.extend(items.into_iter().map(|(_, item)| item));
    }
    let ticks: Vec<(f64, String)> = (0..=4)
        .map(|i| (i as f64 / 4.0, format!("{:.0}", lo + span * i as f64 / 4.0)))
        .collect();
    let x = colour_bar(
        &mut p,
        [40.0, LEGEND_Y],
        "layer field (mm from the source)",
        &ticks,
        field_colour,
    );
    key_line(
        &mut p,
        [x, LEGEND_Y + 24.0],
        Colour::rgb(20, 20, 20),
        1.5,
        "layer curve (iso-line)",
    );
    scale_bar(&mut p, panels[0].scale());
    Ok(p)
}
