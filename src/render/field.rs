//! The layers over the layer field (paper Fig. 4): the mesh as a depth-buffered raster coloured by
//! the field and shaded by each triangle's facing, with the visible parts of the layer curves
//! (the field's iso-lines) drawn over it as thinned polylines. Size: two panel rasters and the
//! curves within the vector budget (see the module `render`), whatever the mesh size.

use super::colour::{field_colour, Colour};
use super::legend::{canvas, captions, colour_bar, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, Panel, View};
use super::{thinned, DepthRaster, Item, Picture};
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
    let first = p.items.len();
    let rasters: Vec<DepthRaster> = panels
        .iter()
        .map(|panel| field_raster(mesh, field, panel, |v| (v - lo) / span))
        .collect();
    // The layer curves over the rasters, where the surface does not hide them.
    let mut lines = Vec::new();
    for (panel, raster) in panels.iter().zip(&rasters) {
        // A point on the surface is within the depth change across a few pixels of what the
        // raster shows there.
        let tolerance = (ISO_DEPTH_PX / panel.scale() + 0.5 * mesh.mean_edge_length()) as f32;
        for curve in &layers.curves {
            let closing = curve.closed.then(|| curve.points.first()).flatten();
            let mut run: Vec<[f32; 2]> = Vec::new();
            for q in curve.points.iter().chain(closing) {
                let at = panel.px(q);
                let seen = raster
                    .depth_at(at)
                    .is_none_or(|z| panel.depth(q) as f32 + tolerance >= z);
                if seen {
                    run.push(at);
                } else {
                    lines.extend(iso_line(std::mem::take(&mut run)));
                }
            }
            lines.extend(iso_line(run));
        }
    }
    p.items.extend(rasters.into_iter().map(DepthRaster::into_item));
    p.items.extend(lines);
    let end = p.items.len();
    p.bound_vectors(first..end, PANEL_AREA)?;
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

/// How many pixels' worth of depth a layer curve may lie behind the drawn surface and still show.
const ISO_DEPTH_PX: f64 = 3.0;

/// The mesh in one panel, coloured by `scaled(field)` in [0, 1] and shaded by each triangle's
/// facing.
fn field_raster(mesh: &Mesh, field: &[f64], panel: &Panel, scaled: impl Fn(f64) -> f64) -> DepthRaster {
    let mut raster = DepthRaster::new(panel.frame);
    let towards = panel.view.towards_viewer();
    for (t, tri) in mesh.triangles().iter().enumerate() {
        let corners = mesh.triangle_points(t);
        let n = mesh.triangle_cross(t);
        let facing = if n.norm() > 0.0 {
            (n.normalize().dot(&towards)).abs()
        } else {
            0.0
        };
        let shade = 0.55 + 0.45 * facing;
        raster.triangle(
            corners.map(|c| panel.px(&c)),
            corners.map(|c| panel.depth(&c)),
            tri.map(|v| scaled(field[v as usize])),
            |value| field_colour(value).shaded(shade),
        );
    }
    raster
}

/// One visible run of a layer curve as a line, thinned to about a pixel between points.
fn iso_line(run: Vec<[f32; 2]>) -> Option<Item> {
    let points = thinned(run);
    (points.len() >= 2).then(|| Item::Line {
        points,
        colour: Colour::rgb(20, 20, 20),
        width: 1.3,
        closed: false,
    })
}
