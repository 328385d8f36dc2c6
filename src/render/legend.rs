//! The furniture every figure shares: title, panel captions, colour bar, key entries, scale bar.

use super::colour::Colour;
use super::view::Panel;
use super::{text_width, Item, Picture, TextSize};

pub const WIDTH: u32 = 1500;
pub const HEIGHT: u32 = 900;
/// Where the panels go: below the title, above the legend.
pub const PANEL_AREA: [f32; 4] = [20.0, 100.0, WIDTH as f32 - 40.0, HEIGHT as f32 - 100.0 - 110.0];
pub const LEGEND_Y: f32 = HEIGHT as f32 - 90.0;

/// A blank figure with its title and a one-line subtitle.
pub fn canvas(title: &str, subtitle: &str) -> Picture {
    let mut p = Picture::new(WIDTH, HEIGHT);
    p.text([20.0, 16.0], title, TextSize::Title);
    p.text([20.0, 48.0], subtitle, TextSize::Small);
    p
}

/// Each panel's caption above it and a thin frame line under the caption.
pub fn captions(p: &mut Picture, panels: &[Panel]) {
    for panel in panels {
        let [x, y, w, _] = panel.frame;
        p.text([x + 4.0, y - 26.0], panel.view.title(), TextSize::Small);
        p.push(Item::Line {
            points: vec![[x, y - 6.0], [x + w, y - 6.0]],
            colour: Colour::LIGHT,
            width: 1.0,
            closed: false,
        });
    }
}

/// A horizontal colour bar at (x, y) with tick labels; returns the x after it.
pub fn colour_bar(
    p: &mut Picture,
    at: [f32; 2],
    label: &str,
    ticks: &[(f64, String)],
    colour: impl Fn(f64) -> Colour,
) -> f32 {
    let (w, h, steps) = (300.0f32, 16.0f32, 60);
    p.text(at, label, TextSize::Small);
    let y = at[1] + 24.0;
    for i in 0..steps {
        let t = (i as f64 + 0.5) / steps as f64;
        p.push(Item::Rect {
            min: [at[0] + w * i as f32 / steps as f32, y],
            size: [w / steps as f32 + 0.5, h],
            fill: colour(t),
        });
    }
    for (t, text) in ticks {
        let x = at[0] + w * *t as f32;
        p.push(Item::Line {
            points: vec![[x, y + h], [x, y + h + 5.0]],
            colour: Colour::TEXT,
            width: 1.0,
            closed: false,
        });
        p.text(
            [x - text_width(text, TextSize::Small) / 2.0, y + h + 6.0],
            text.clone(),
            TextSize::Small,
        );
    }
    at[0] + w.max(text_width(label, TextSize::Small)) + 50.0
}

/// A key entry: a short line sample (or a disc when `disc` is given) and its text; returns the
/// y of the next entry.
pub fn key_line(p: &mut Picture, at: [f32; 2], colour: Colour, width: f32, text: &str) -> f32 {
    p.push(Item::Line {
        points: vec![[at[0], at[1] + 9.0], [at[0] + 34.0, at[1] + 9.0]],
        colour,
        width,
        closed: false,
    });
    p.text([at[0] + 44.0, at[1]], text, TextSize::Small);
    at[1] + 24.0
}

pub fn key_disc(p: &mut Picture, at: [f32; 2], fill: Colour, radius: f32, outline: Option<Colour>, text: &str) -> f32 {
    p.push(Item::Disc {
        centre: [at[0] + 17.0, at[1] + 9.0],
        radius,
        fill,
        outline,
    });
    p.text([at[0] + 44.0, at[1]], text, TextSize::Small);
    at[1] + 24.0
}

/// A scale bar of a round length near 120 px, at the bottom right.
pub fn scale_bar(p: &mut Picture, scale_px_per_mm: f64) {
    let target_mm = 120.0 / scale_px_per_mm.max(1e-9);
    let step = [1.0, 2.0, 5.0]
        .iter()
        .flat_map(|m| (-2..6).map(move |e| m * 10f64.powi(e)))
        .filter(|&l| l <= target_mm)
        .fold(1e-2, f64::max);
    let len = (step * scale_px_per_mm) as f32;
    let (x, y) = (WIDTH as f32 - 40.0 - len, LEGEND_Y + 30.0);
    p.push(Item::Line {
        points: vec![[x, y - 5.0], [x, y], [x + len, y], [x + len, y - 5.0]],
        colour: Colour::TEXT,
        width: 2.0,
        closed: false,
    });
    let text = format!("{step} mm");
    p.text(
        [x + len / 2.0 - text_width(&text, TextSize::Small) / 2.0, y + 6.0],
        text,
        TextSize::Small,
    );
}
