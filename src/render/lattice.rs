//! The printed lattice, every strut coloured by its angle to the horizontal from red (flat) to
//! blue (the steepest), as in the paper's Fig. 12. Two overview panels (front and side) in thin
//! lines, where the whole part shows but single struts do not, and a detail of the lowest layers
//! at a larger scale, where each strut of the weave can be told apart; travels (extruder off) in
//! black over the struts, their ends marked. One line per move and panel, drawn into one image
//! past the vector budget (see the module `render`).

use super::colour::{angle_colour, Colour};
use super::legend::{canvas, captions, colour_bar, key_line, scale_bar, LEGEND_Y, PANEL_AREA};
use super::view::{layout, Panel, View};
use super::{Item, Picture, TextSize};
use crate::error::Result;
use crate::export::check_visits;
use crate::path::Visit;

/// Share of the part's height, from its lowest point, that the detail panel shows: on the
/// prototypes four to seven layers, whose struts are 3-4 px apart at the detail's scale.
const DETAIL_SHARE: f64 = 0.15;
/// Share of the panel area's width the two overview panels take; the detail takes the rest.
const OVERVIEW_SHARE: f32 = 0.56;
/// Line widths (px): overview struts, detail struts, travels.
const OVERVIEW_WIDTH: f32 = 0.6;
const DETAIL_WIDTH: f32 = 1.2;
const TRAVEL_WIDTH: f32 = 2.0;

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
    let n_struts = visits.iter().skip(1).filter(|v| v.extrude).count();
    let all: Vec<usize> = (1..visits.len()).collect();
    // The colour scale ends at the steepest strut, rounded up to 15 deg, so its blue end shows.
    let steepest = all
        .iter()
        .filter(|&&i| visits[i].extrude)
        .map(|&i| strut_angle_deg(&visits[i - 1].position, &visits[i].position))
        .fold(0.0, f64::max);
    let top = ((steepest / 15.0).ceil() * 15.0).clamp(15.0, 90.0);
    let [x, y, w, h] = PANEL_AREA;
    let overview_w = w * OVERVIEW_SHARE;
    let panels = layout(
        visits.iter().map(|v| &v.position),
        &[View::Front, View::Side],
        [x, y, overview_w, h],
        30.0,
    )?;
    let (z_lo, z_hi) = visits.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v.position.z), hi.max(v.position.z))
    });
    let z_cut = z_lo + DETAIL_SHARE * (z_hi - z_lo);
    let low: Vec<usize> = all
        .iter()
        .copied()
        .filter(|&i| visits[i - 1].position.z <= z_cut && visits[i].position.z <= z_cut)
        .collect();
    let band = if low.is_empty() { &all } else { &low };
    let band_points = band
        .iter()
        .flat_map(|&i| [&visits[i - 1].position, &visits[i].position]);
    let detail_area = [x + overview_w + 40.0, y, w - overview_w - 40.0, h];
    let detail = layout(band_points, &[View::Axonometric], detail_area, 0.0)?[0];
    let magnification = detail.scale() / panels[0].scale();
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
    detail_caption(
        &mut p,
        &detail,
        &format!(
            "axonometric detail: z up to {:.0} mm, {magnification:.1}x",
            z_cut - z_lo
        ),
    );
    let first = p.items.len();
    for panel in &panels {
        draw_moves(&mut p, panel, visits, &all, OVERVIEW_WIDTH, top);
    }
    draw_moves(&mut p, &detail, visits, band, DETAIL_WIDTH, top);
    let end = p.items.len();
    p.bound_vectors(first..end, PANEL_AREA)?;
    let ticks: Vec<(f64, String)> = (0..4)
        .map(|k| (k as f64 / 3.0, format!("{:.0}°", top * k as f64 / 3.0)))
        .collect();
    let next = colour_bar(&mut p, [40.0, LEGEND_Y], "strut angle to the horizontal", &ticks, |t| {
        angle_colour(t * top, top)
    });
    key_line(
        &mut p,
        [next, LEGEND_Y + 24.0],
        Colour::TEXT,
        TRAVEL_WIDTH,
        "travel (extruder off)",
    );
    scale_bar(&mut p, panels[0].scale());
    Ok(p)
}

/// The caption and frame line of the detail panel, as [`captions`] draws them for views.
fn detail_caption(p: &mut Picture, panel: &Panel, text: &str) {
    let [x, y, w, _] = panel.frame;
    p.text([x + 4.0, y - 26.0], text, TextSize::Small);
    p.push(Item::Line {
        points: vec![[x, y - 6.0], [x + w, y - 6.0]],
        colour: Colour::LIGHT,
        width: 1.0,
        closed: false,
    });
}

/// The moves into `visits[i]` for `i` in `moves`: struts far first (nearer ones over them), then
/// travels over every strut with a disc at each end.
fn draw_moves(p: &mut Picture, panel: &Panel, visits: &[Visit], moves: &[usize], width: f32, top: f64) {
    let ends = |i: usize| (&visits[i - 1].position, &visits[i].position);
    let mut struts: Vec<(f64, usize)> = moves
        .iter()
        .filter(|&&i| visits[i].extrude)
        .map(|&i| {
            let (a, b) = ends(i);
            (panel.depth(a) + panel.depth(b), i)
        })
        .collect();
    struts.sort_by(|a, b| a.0.total_cmp(&b.0));
    for &(_, i) in &struts {
        let (a, b) = ends(i);
        p.push(Item::Line {
            points: vec![panel.px(a), panel.px(b)],
            colour: angle_colour(strut_angle_deg(a, b), top),
            width,
            closed: false,
        });
    }
    for &i in moves.iter().filter(|&&i| !visits[i].extrude) {
        let (a, b) = ends(i);
        p.push(Item::Line {
            points: vec![panel.px(a), panel.px(b)],
            colour: Colour::TEXT,
            width: TRAVEL_WIDTH,
            closed: false,
        });
        for q in [a, b] {
            p.push(Item::Disc {
                centre: panel.px(q),
                radius: 2.5,
                fill: Colour::TEXT,
                outline: None,
            });
        }
    }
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
    fn every_move_in_both_overviews_and_the_low_moves_in_the_detail() {
        // A zigzag climbing 2 mm a visit, with a travel at the 10th.
        let mut v = visits();
        let template = v[1].clone();
        v = (0..20)
            .map(|i| Visit {
                node: i,
                position: nalgebra::Point3::new(10.0 * (i % 2) as f64, 0.0, 2.0 * i as f64),
                extrude: i != 0 && i != 10,
                ..template.clone()
            })
            .collect();
        let p = lattice_picture(&v).unwrap();
        let count = |w: f32| {
            p.items
                .iter()
                .filter(|i| matches!(i, Item::Line { width, .. } if *width == w))
                .count()
        };
        let is_strut = |i: usize| v[i].extrude;
        let struts = (1..v.len()).filter(|&i| is_strut(i)).count();
        let travels = v.len() - 1 - struts;
        assert_eq!(count(OVERVIEW_WIDTH), 2 * struts);
        let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), q| {
            (lo.min(q.position.z), hi.max(q.position.z))
        });
        let cut = lo + DETAIL_SHARE * (hi - lo);
        let low = (1..v.len())
            .filter(|&i| is_strut(i) && v[i - 1].position.z <= cut && v[i].position.z <= cut)
            .count();
        assert!(low > 0 && low < struts, "{low} of {struts} struts in the detail");
        assert_eq!(count(DETAIL_WIDTH), low);
        // Travels in both overviews (the legend's key line besides), each end marked.
        assert!(travels > 0);
        assert!(count(TRAVEL_WIDTH) > 2 * travels);
        let discs = p.items.iter().filter(|i| matches!(i, Item::Disc { .. })).count();
        assert!(discs >= 4 * travels, "{discs} discs for {travels} travels");
    }
}
