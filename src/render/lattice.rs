//! The printed lattice, every strut coloured by its angle to the horizontal from red (flat) to
//! blue (steep), as in the paper's Fig. 12; travels (extruder off) in light grey. One line per
//! move and view, drawn into one image past the vector budget (see the module `render`).

use super::colour::{angle_colour, Colour};
use super::legend::{canvas, captions, colour_bar, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, View};
use super::{Item, Picture};
use crate::error::Result;
use crate::export::check_visits;
use crate::path::Visit;

/// Angle of the segment a-b to the horizontal plane (degrees, 0..90).
pub fn strut_angle_deg(a: &nalgebra::Point3<f64>, b: &nalgebra::Point3<f64>) -> f64 {
    let d = b - a;
    let len = d.norm();
    if len > 0.0 {
        (d.z.abs() / len).clamp(0.0, 1.0).asin().to_degrees()
    } else {
        0.0
    }
}

/// The lattice picture of a printing path.
pub fn lattice_picture(visits: &[Visit]) -> Result<Picture> {
    check_visits(visits)?;
    let views = [View::Front, View::Side, View::Axonometric];
    let panels = layout(visits.iter().map(|v| &v.position), &views, PANEL_AREA, 30.0)?;
    let n_struts = visits.iter().skip(1).filter(|v| v.extrude).count();
    let mut p = canvas(
        "Lattice coloured by strut angle (paper Fig. 12)",
        &format!(
            "{} struts, {} travels, {} visits; orthographic views",
            n_struts,
            visits.len() - 1 - n_struts,
            visits.len()
        ),
    );
    captions(&mut p, &panels);
    let first = p.items.len();
    for panel in &panels {
        // Far struts first, so nearer ones are drawn over them.
        let mut moves: Vec<(f64, usize)> = (1..visits.len())
            .map(|i| {
                (
                    panel.depth(&visits[i - 1].position) + panel.depth(&visits[i].position),
                    i,
                )
            })
            .collect();
        moves.sort_by(|a, b| a.0.total_cmp(&b.0));
        for &(_, i) in &moves {
            let (a, b) = (&visits[i - 1], &visits[i]);
            let (colour, width) = if b.extrude {
                (angle_colour(strut_angle_deg(&a.position, &b.position)), 1.3)
            } else {
                (Colour::GREY.with_alpha(140), 0.8)
            };
            p.push(Item::Line {
                points: vec![panel.px(&a.position), panel.px(&b.position)],
                colour,
                width,
                closed: false,
            });
        }
    }
    let end = p.items.len();
    p.bound_vectors(first..end, PANEL_AREA)?;
    let ticks: Vec<(f64, String)> = [0.0, 30.0, 60.0, 90.0]
        .iter()
        .map(|&d| (d / 90.0, format!("{d}°")))
        .collect();
    let x = colour_bar(&mut p, [40.0, LEGEND_Y], "strut angle to the horizontal", &ticks, |t| {
        angle_colour(t * 90.0)
    });
    key_line(&mut p, [x, LEGEND_Y + 24.0], Colour::GREY, 1.5, "travel (extruder off)");
    scale_bar(&mut p, panels[0].scale());
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn angles() {
        let o = nalgebra::Point3::origin();
        assert!((strut_angle_deg(&o, &nalgebra::Point3::new(1.0, 0.0, 1.0)) - 45.0).abs() < 1e-12);
        assert_eq!(strut_angle_deg(&o, &nalgebra::Point3::new(0.0, 2.0, 0.0)), 0.0);
        assert_eq!(strut_angle_deg(&o, &o), 0.0);
    }

    #[test]
    fn every_move_in_every_view() {
        let v = visits();
        let p = lattice_picture(&v).unwrap();
        let count = |w: f32| {
            p.items
                .iter()
                .filter(|i| matches!(i, Item::Line { width, .. } if *width == w))
                .count()
        };
        let struts = v.iter().skip(1).filter(|v| v.extrude).count();
        assert_eq!(count(1.3), 3 * struts);
        assert_eq!(count(0.8), 3 * (v.len() - 1 - struts));
    }
}
