//! The robot cell seen from above and from the side: the arm's reach, the plate and the part
//! where the placement put them, and the visits of the error issues marked, so a lab sees at a
//! glance whether the part sits well in the workspace and where it does not fit.

use super::colour::Colour;
use super::legend::{canvas, key_disc, key_line, LEGEND_Y, PANEL_AREA};
use super::{Item, Picture, TextSize};
use crate::error::{Error, Result};
use crate::path::Path;
use crate::robot::{Level, RobotOptions, Simulation};
use nalgebra::Point3;
use std::f64::consts::TAU;

/// Part points drawn at most (the visits, evenly thinned): the picture does not grow with the path.
const MAX_POINTS: usize = 4000;
/// Error visits marked at most.
const MAX_MARKS: usize = 400;

/// A panel's world window mapped onto its pixel box at one scale for both axes.
struct Window {
    frame: [f32; 4],
    min: [f64; 2],
    scale: f64,
}

impl Window {
    fn new(frame: [f32; 4], min: [f64; 2], max: [f64; 2]) -> Window {
        let scale = (frame[2] as f64 / (max[0] - min[0])).min(frame[3] as f64 / (max[1] - min[1]));
        Window { frame, min, scale }
    }

    /// World (right, up) to pixels.
    fn at(&self, u: f64, v: f64) -> [f32; 2] {
        [
            self.frame[0] + ((u - self.min[0]) * self.scale) as f32,
            self.frame[1] + self.frame[3] - ((v - self.min[1]) * self.scale) as f32,
        ]
    }

    /// A circle, or with `right_half` its right half (a distance from an axis is never negative).
    fn circle(&self, centre: [f64; 2], radius: f64, right_half: bool, p: &mut Picture) {
        let steps = if right_half { 180 } else { 360 };
        let points = (0..=steps)
            .map(|k| {
                let t = TAU * k as f64 / 360.0 - TAU / 4.0;
                self.at(centre[0] + radius * t.cos(), centre[1] + radius * t.sin())
            })
            .collect();
        p.push(Item::Line {
            points,
            colour: Colour::GREY,
            width: 1.5,
            closed: !right_half,
        });
    }

    fn dot(&self, u: f64, v: f64, radius: f32, fill: Colour, p: &mut Picture) {
        p.push(Item::Disc {
            centre: self.at(u, v),
            radius,
            fill,
            outline: None,
        });
    }
}

/// The cell of `simulation` (which ran `path` with `options`): a top view (robot X right, Y up)
/// and a side view (distance from the A1 axis right, Z up) at one scale.
pub fn cell_picture(simulation: &Simulation, path: &Path, options: &RobotOptions) -> Result<Picture> {
    if path.visits.is_empty() {
        return Err(Error::EmptyResult("the path has no visit to place in the cell".into()));
    }
    let arm = &options.arm;
    let base = simulation.placement.base.isometry();
    let robot: Vec<Point3<f64>> = path.visits.iter().map(|v| base * v.position).collect();
    let plate = options.cell.plate_rect(path.visits.iter().map(|v| v.position));
    let corners: Vec<Point3<f64>> = [[0, 1], [2, 1], [2, 3], [0, 3]]
        .iter()
        .map(|&[i, j]| base * Point3::new(plate[i], plate[j], 0.0))
        .collect();
    let reach = arm.wrist_reach();
    // A nozzle pointing down has its tip this far below the wrist centre.
    let drop = arm.c4 + options.tool.length;
    let radial = arm.a1 + reach;
    let tip_centre = [arm.a1, arm.c1 - drop];
    let (z_lo, z_hi) = corners
        .iter()
        .chain(&robot)
        .fold((tip_centre[1] - reach, arm.c1 + reach), |(lo, hi), p| {
            (lo.min(p.z), hi.max(p.z))
        });

    let feasible = if simulation.placement.feasible {
        "every visit in reach"
    } else {
        "visits out of reach"
    };
    let b = simulation.placement.base;
    let mut p = canvas(
        &format!("Robot cell: {} with the part placed", arm.name),
        &format!(
            "base X {:.0} Y {:.0} Z {:.0} A {:.1} ({}); {}; {} errors",
            b.x,
            b.y,
            b.z,
            b.a,
            if simulation.placement.automatic {
                "automatic"
            } else {
                "given"
            },
            feasible,
            simulation.summary.errors
        ),
    );
    let [x0, y0, w, h] = PANEL_AREA;
    let gap = 40.0f32;
    let half = (w - gap) / 2.0;
    let top = Window::new([x0, y0 + 30.0, half, h - 30.0], [-radial, -radial], [radial, radial]);
    let side = Window::new(
        [x0 + half + gap, y0 + 30.0, half, h - 30.0],
        [-0.1 * radial, z_lo - 20.0],
        [radial * 1.05, z_hi + 20.0],
    );
    p.text([x0, y0], "top (robot x-y)", TextSize::Small);
    p.text([x0 + half + gap, y0], "side (distance from A1, z)", TextSize::Small);

    // Reach: the wrist centre's furthest circle about A1, and in the side view the tip's region
    // with the nozzle pointing down (the wrist centre within reach of the shoulder).
    top.circle([0.0, 0.0], radial, false, &mut p);
    side.circle(tip_centre, reach, true, &mut p);
    top.dot(
        0.0,
        0.0,
        (arm.link_radii.base * top.scale) as f32,
        Colour::LIGHT,
        &mut p,
    );
    side.dot(0.0, arm.c1, 5.0, Colour::TEXT, &mut p);
    p.push(Item::Rect {
        min: side.at(-arm.link_radii.base, arm.c1),
        size: [
            (2.0 * arm.link_radii.base * side.scale) as f32,
            (arm.c1 * side.scale) as f32,
        ],
        fill: Colour::LIGHT,
    });
    let outline: Vec<[f32; 2]> = corners.iter().map(|c| top.at(c.x, c.y)).collect();
    p.push(Item::Polygon {
        points: outline,
        fill: Colour::FLAT.with_alpha(40),
    });
    let r = |q: &Point3<f64>| q.x.hypot(q.y);
    let (r_lo, r_hi) = corners
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), c| (lo.min(r(c)), hi.max(r(c))));
    p.push(Item::Line {
        points: vec![side.at(r_lo, corners[0].z), side.at(r_hi, corners[0].z)],
        colour: Colour::FLAT,
        width: 3.0,
        closed: false,
    });

    let step = robot.len().div_ceil(MAX_POINTS).max(1);
    for q in robot.iter().step_by(step) {
        top.dot(q.x, q.y, 1.5, Colour::STEEP.with_alpha(120), &mut p);
        side.dot(r(q), q.z, 1.5, Colour::STEEP.with_alpha(120), &mut p);
    }
    let mut marked: Vec<u32> = simulation
        .issues
        .iter()
        .filter(|i| i.level == Level::Error)
        .map(|i| i.visit)
        .chain(simulation.placement.out_of_reach.iter().map(|m| m.visit))
        .collect();
    marked.sort_unstable();
    marked.dedup();
    let mark_step = marked.len().div_ceil(MAX_MARKS).max(1);
    for &v in marked.iter().step_by(mark_step) {
        let q = robot[(v as usize).min(robot.len() - 1)];
        top.dot(q.x, q.y, 4.0, Colour::FLAT, &mut p);
        side.dot(r(&q), q.z, 4.0, Colour::FLAT, &mut p);
    }

    let y = key_line(
        &mut p,
        [x0, LEGEND_Y],
        Colour::GREY,
        1.5,
        "wrist centre reach (top); nozzle-down tip reach (side)",
    );
    key_line(&mut p, [x0, y], Colour::FLAT, 3.0, "plate");
    let y = key_disc(&mut p, [x0 + 700.0, LEGEND_Y], Colour::STEEP, 3.0, None, "visits");
    key_disc(
        &mut p,
        [x0 + 700.0, y],
        Colour::FLAT,
        4.0,
        None,
        "visits with an error or out of reach",
    );
    Ok(p)
}
