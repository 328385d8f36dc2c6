//! The levels to slice at: even spacing from the field's minimum, the top snapped onto the maximum,
//! and every level moved off the saddle values of the field.
//!
//! A level through (or within a hair of) a saddle vertex gives a figure-8 or a loop pinched to a
//! thin waist. Saddles are found combinatorially (the link of an interior vertex changes sign at
//! least four times, ties broken by vertex index), and a level closer than the clearance to a saddle
//! value is moved to the nearest value clear of all saddles. A level holding a boundary loop (the
//! source, a sink) is never moved: it must stay a layer. Boundary vertices are not tested: a level
//! meeting the boundary gives an open curve, which is reported instead.

use super::marching::on_level_tolerance;
use super::SliceOptions;
use crate::error::{Error, Result};
use crate::mesh::Mesh;

/// A top level this close to the field maximum (fraction of the interval) is snapped onto it.
const TOP_SNAP: f64 = 1e-6;

/// The levels chosen for a field.
#[derive(Debug, Clone)]
pub struct Plan {
    pub levels: Vec<f64>,
    pub interval: f64,
}

/// Chooses the levels every `interval` (options already validated); `warnings` receives every
/// level that was moved.
pub fn plan(
    mesh: &Mesh,
    field: &[f64],
    interval: f64,
    options: &SliceOptions,
    warnings: &mut Vec<String>,
) -> Result<Plan> {
    crate::error::require_positive("layer interval", interval)?;
    let (lo, hi) = field_range(mesh, field)?;
    let levels = even_levels(lo, hi, interval, options)?;
    let levels = nudge_off_saddles(mesh, field, levels, options.saddle_clearance * interval, warnings);
    Ok(Plan { levels, interval })
}

/// Field range over the vertices the faces use.
fn field_range(mesh: &Mesh, field: &[f64]) -> Result<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for tri in mesh.triangles() {
        for &v in tri {
            let f = field[v as usize];
            lo = lo.min(f);
            hi = hi.max(f);
        }
    }
    if lo > hi {
        return Err(Error::EmptyResult("the mesh has no triangle to slice".into()));
    }
    Ok((lo, hi))
}

fn even_levels(lo: f64, hi: f64, interval: f64, options: &SliceOptions) -> Result<Vec<f64>> {
    if hi == lo {
        return Ok(vec![lo]);
    }
    if interval >= hi - lo {
        return Err(Error::InvalidArgument(format!(
            "layer interval {interval} is not shorter than the whole field range {lo} .. {hi}: no layer would lie \
             above the source"
        )));
    }
    let steps = ((hi - lo) / interval + TOP_SNAP).floor();
    if !steps.is_finite() || steps + 1.0 > options.max_layers as f64 {
        return Err(Error::InvalidArgument(format!(
            "layer interval {interval} over the field range {lo} .. {hi} gives {} layers, more than the maximum of {}",
            steps + 1.0,
            options.max_layers
        )));
    }
    let n = steps as usize + 1;
    let mut levels: Vec<f64> = (0..n).map(|k| lo + k as f64 * interval).collect();
    if let Some(top) = levels.last_mut() {
        if (hi - *top).abs() <= TOP_SNAP * interval {
            *top = hi;
        }
    }
    Ok(levels)
}

/// Values of the interior saddle vertices, ascending, with the vertex.
fn saddles(mesh: &Mesh, field: &[f64]) -> Vec<(f64, u32)> {
    let topo = mesh.topology();
    let mut boundary = vec![false; mesh.n_vertices()];
    for (e, &[a, b]) in topo.edges().iter().enumerate() {
        if topo.is_boundary_edge(e) {
            boundary[a as usize] = true;
            boundary[b as usize] = true;
        }
    }
    let higher = |a: u32, v: u32| (field[a as usize], a) > (field[v as usize], v);
    // Sign changes around each vertex's link: one per link edge whose ends lie on different sides.
    let mut changes = vec![0u32; mesh.n_vertices()];
    for tri in mesh.triangles() {
        for i in 0..3 {
            let (v, a, b) = (tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3]);
            if higher(a, v) != higher(b, v) {
                changes[v as usize] += 1;
            }
        }
    }
    let mut out: Vec<(f64, u32)> = (0..mesh.n_vertices())
        .filter(|&v| !boundary[v] && changes[v] >= 4)
        .map(|v| (field[v], v as u32))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// The saddle nearest to `level` strictly within `clearance` of it.
fn conflicting(saddles: &[(f64, u32)], level: f64, clearance: f64) -> Option<(f64, u32)> {
    let start = saddles.partition_point(|s| s.0 <= level - clearance);
    saddles[start..]
        .iter()
        .take_while(|s| s.0 < level + clearance)
        .min_by(|a, b| (a.0 - level).abs().total_cmp(&(b.0 - level).abs()))
        .copied()
}

fn nudge_off_saddles(
    mesh: &Mesh,
    field: &[f64],
    mut levels: Vec<f64>,
    clearance: f64,
    warnings: &mut Vec<String>,
) -> Vec<f64> {
    if clearance <= 0.0 {
        return levels;
    }
    let saddles = saddles(mesh, field);
    let pinned = boundary_values(mesh, field);
    let tol = on_level_tolerance(field, &levels);
    for k in 0..levels.len() {
        let level = levels[k];
        let Some((s, v)) = conflicting(&saddles, level, clearance) else {
            continue;
        };
        let i = pinned.partition_point(|&b| b < level - tol);
        if pinned.get(i).is_some_and(|&b| b <= level + tol) {
            warnings.push(format!(
                "level {k} ({level}) holds a boundary loop and stays, though the saddle at vertex {v} \
                 (field {s}) lies within {clearance} of it"
            ));
            continue;
        }
        let below = if k > 0 { levels[k - 1] } else { f64::NEG_INFINITY };
        let above = levels.get(k + 1).copied().unwrap_or(f64::INFINITY);
        // The nearest value clear of every saddle: just past one of the saddles around the level.
        let lo = saddles.partition_point(|x| x.0 < (level - 4.0 * clearance).max(below));
        let best = saddles[lo..]
            .iter()
            .take_while(|x| x.0 < (level + 4.0 * clearance).min(above))
            .flat_map(|x| [x.0 - clearance, x.0 + clearance])
            .filter(|&c| c > below && c < above && conflicting(&saddles, c, clearance).is_none())
            .min_by(|a, b| (a - level).abs().total_cmp(&(b - level).abs()));
        match best {
            Some(moved) => {
                warnings.push(format!(
                    "level {k} moved from {level} to {moved}: the saddle at vertex {v} (field {s}) lay within \
                     {clearance} of it"
                ));
                levels[k] = moved;
            }
            None => warnings.push(format!(
                "level {k} ({level}) stays within {clearance} of the saddle at vertex {v} (field {s}): saddles \
                 too dense to clear; the curves there may be pinched"
            )),
        }
    }
    levels
}

/// Field values of the boundary vertices, ascending: levels through them hold a source or sink loop.
fn boundary_values(mesh: &Mesh, field: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = mesh
        .boundary_loops()
        .iter()
        .flat_map(|l| l.vertices.iter().map(|&v| field[v as usize]))
        .collect();
    out.sort_by(f64::total_cmp);
    out
}
