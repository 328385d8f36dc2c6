//! The robot cell simulation: the six joint trajectories over the program's time, each inside its
//! absolute limits with the required margin shaded, and the samples of error issues marked.

use super::colour::Colour;
use super::legend::{canvas, key_line, LEGEND_Y, PANEL_AREA};
use super::{Item, Picture, TextSize};
use crate::error::{Error, Result};
use crate::robot::{Arm, Level, Simulation};

/// The joint trajectories of `simulation` on `arm`, the band within `margin_deg` of each limit
/// shaded. Each trajectory is drawn as its per-pixel-column envelope, so the picture's size does
/// not grow with the samples.
pub fn robot_picture(simulation: &Simulation, arm: &Arm, margin_deg: f64) -> Result<Picture> {
    let samples = &simulation.samples;
    let n = samples.len();
    if n < 2 {
        return Err(Error::EmptyResult(
            "the simulation has fewer than two samples to draw".into(),
        ));
    }
    let s = &simulation.summary;
    let mut p = canvas(
        "Robot cell: joint trajectories over the program",
        &format!(
            "{} samples, {:.0} s; {} errors, {} warnings; |A5| >= {}",
            n,
            s.time_s,
            s.errors,
            s.warnings,
            s.worst_wrist.map_or("-".into(), |w| format!("{:.1} deg", w.value))
        ),
    );
    let [x0, y0, w, h] = PANEL_AREA;
    let (label_w, gap) = (150.0f32, 8.0f32);
    let row_h = (h - 5.0 * gap) / 6.0;
    let (plot_x, plot_w) = (x0 + label_w, w - label_w);
    let end_time = samples.time[n - 1].max(1e-9);
    let columns = plot_w.max(1.0) as usize;
    let column = |i: usize| ((samples.time[i] / end_time) * (columns - 1) as f64).round() as usize;
    let errors: Vec<u32> = simulation
        .issues
        .iter()
        .filter(|i| i.level == Level::Error)
        .map(|i| i.sample)
        .collect();
    for (j, limits) in arm.limits_deg.iter().enumerate() {
        let top = y0 + j as f32 * (row_h + gap);
        let (lo, hi) = (limits[0], limits[1]);
        let y = |q: f64| top + row_h * (1.0 - ((q - lo) / (hi - lo)).clamp(0.0, 1.0)) as f32;
        for band in [[hi - margin_deg, hi], [lo, lo + margin_deg]] {
            p.push(Item::Rect {
                min: [plot_x, y(band[1])],
                size: [plot_w, (y(band[0]) - y(band[1])).max(1.0)],
                fill: Colour::FLAT.with_alpha(50),
            });
        }
        p.push(Item::Line {
            points: vec![[plot_x, top], [plot_x, top + row_h], [plot_x + plot_w, top + row_h]],
            colour: Colour::GREY,
            width: 1.0,
            closed: false,
        });
        p.text([x0, top + row_h / 2.0 - 18.0], format!("A{}", j + 1), TextSize::Small);
        p.text([x0, top + row_h / 2.0], format!("[{lo:.0}, {hi:.0}]"), TextSize::Small);
        let mut envelope = vec![[f64::INFINITY, f64::NEG_INFINITY]; columns];
        for i in 0..n {
            let q = samples.joints[6 * i + j];
            let c = &mut envelope[column(i).min(columns - 1)];
            *c = [c[0].min(q), c[1].max(q)];
        }
        let points: Vec<[f32; 2]> = envelope
            .iter()
            .enumerate()
            .filter(|(_, c)| c[0] <= c[1])
            .flat_map(|(k, c)| [[plot_x + k as f32, y(c[0])], [plot_x + k as f32, y(c[1])]])
            .collect();
        p.push(Item::Line {
            points,
            colour: Colour::STEEP,
            width: 1.2,
            closed: false,
        });
        for &e in &errors {
            let e = e as usize;
            if e < n {
                p.push(Item::Disc {
                    centre: [plot_x + column(e) as f32, y(samples.joints[6 * e + j])],
                    radius: 2.0,
                    fill: Colour::FLAT,
                    outline: None,
                });
            }
        }
    }
    p.text(
        [plot_x + plot_w - 160.0, LEGEND_Y - 4.0],
        format!("time 0 .. {end_time:.0} s"),
        TextSize::Small,
    );
    let next = key_line(&mut p, [40.0, LEGEND_Y], Colour::STEEP, 1.5, "axis value (deg)");
    let next = key_line(
        &mut p,
        [40.0, next],
        Colour::FLAT.with_alpha(90),
        8.0,
        &format!("within {margin_deg} deg of a limit"),
    );
    key_line(&mut p, [40.0, next], Colour::FLAT, 3.0, "an error issue at that sample");
    Ok(p)
}
