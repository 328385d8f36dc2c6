//! Crotch repair: at a joint the layers crowd together (a child's first layer passes within a few
//! millimetres of the parent's top on one side) and the offset directions of vertically linked
//! external nodes converge or diverge, so some struts there leave the printable range whatever the
//! node counts. Each external node of such a strut is turned, keeping its offset distance, to the
//! nearby direction (within the ring plane and tilted out of it) that brings its struts back.
//! Where two internal nodes crowd (the layers themselves closer than the shortest strut), the
//! node is slid a little along its curve instead, its external node with it or, where the
//! external layers crowd as well, turned at its new place. Where several neighbouring struts
//! between two layers are out of range at once (the field stretching the layers apart), their
//! nodes slide together, tapering off either side.

use super::weaving::Strut;
use super::CurveRing;
use crate::slicing::Curve;
use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};
use std::collections::HashSet;

/// Turns within the ring plane (degrees), smallest first so ties keep the node closest to its
/// original direction.
const TURNS_DEG: [f64; 11] = [0.0, 8.0, -8.0, 16.0, -16.0, 25.0, -25.0, 35.0, -35.0, 50.0, -50.0];
/// Tilts out of the ring plane (degrees).
const TILTS_DEG: [f64; 7] = [0.0, 12.0, -12.0, 25.0, -25.0, 40.0, -40.0];
/// Passes over the remaining out-of-range struts: a turned node can push a neighbour's strut out.
const PASSES: usize = 4;
/// Share of the range kept clear at both ends, so repaired struts do not sit on the bound.
const MARGIN: f64 = 0.02;
/// Largest share of out-of-range struts the repair takes on: beyond it the options do not fit the
/// geometry (say, a layer interval below the shortest strut), no local turn can help, and trying
/// would cost a search per node of the whole lattice.
const MAX_REPAIR_SHARE: f64 = 0.05;
/// Out-of-range struts repaired whatever their share (a small lattice with one bad crotch).
const ALWAYS_REPAIRED: usize = 16;
/// Slides of an internal node along its curve, in shares of its layer's node spacing, smallest
/// first. Steps of 0.05: a slide trading a long strut for a ring strut often has only a few
/// millimetres to spare between the two bounds.
const SLIDES: [f64; 16] = [
    0.05, -0.05, 0.1, -0.1, 0.15, -0.15, 0.2, -0.2, 0.25, -0.25, 0.3, -0.3, 0.35, -0.35, 0.4, -0.4,
];
/// Slides of a run of internal nodes, in shares of the node spacing: further than one node's
/// ([`SLIDES`]), since the ring struts stretch only at the run's two ends.
const RUN_SLIDES: [f64; 32] = [
    0.05, -0.05, 0.1, -0.1, 0.15, -0.15, 0.2, -0.2, 0.25, -0.25, 0.3, -0.3, 0.35, -0.35, 0.4, -0.4, 0.45, -0.45, 0.5,
    -0.5, 0.55, -0.55, 0.6, -0.6, 0.65, -0.65, 0.7, -0.7, 0.75, -0.75, 0.8, -0.8,
];
/// Columns either side of a sliding run that slide with it, less the further out.
const TAPER: usize = 3;
/// How a search weighs a strut's length: its excess over the margin inside the range, plus
/// `out_of_range` times its excess over the range itself and, once out of it, `per_violation_mm`
/// more. The plain margin excess lets a move put one strut a little out of range to bring another
/// into the margin; weighting the range and counting violations stops that, but also makes the
/// greedy search stop sooner. No one weighting repairs every crotch, so [`repair`] tries each.
#[derive(Debug, Clone, Copy)]
struct Weights {
    out_of_range: f64,
    per_violation_mm: f64,
}

const WEIGHTINGS: [Weights; 3] = [
    Weights {
        out_of_range: 0.0,
        per_violation_mm: 0.0,
    },
    Weights {
        out_of_range: 100.0,
        per_violation_mm: 0.0,
    },
    Weights {
        out_of_range: 100.0,
        per_violation_mm: 2.0,
    },
];

/// What the repair reads besides the positions it moves.
pub struct RepairInput<'a> {
    pub struts: &'a [Strut],
    pub rings: &'a [CurveRing],
    /// The curves the rings lie on (index as in `rings`), divided from their seams.
    pub curves: &'a [Curve],
    /// Per curve, the unit normal of its mean plane.
    pub normals: &'a [Vector3<f64>],
    pub offset: f64,
    pub strut_min: f64,
    pub strut_max: f64,
}

/// Turns the external nodes of out-of-range struts and slides internal ones; returns how many
/// nodes moved. Each of [`WEIGHTINGS`] is tried from the same start and the result with the fewest
/// struts out of range kept (the first of them on a tie).
pub fn repair(positions: &mut [Point3<f64>], input: &RepairInput) -> usize {
    let (lo, hi) = (input.strut_min, input.strut_max);
    let out_of_range = |p: &[Point3<f64>]| {
        input
            .struts
            .iter()
            .filter(|s| !(lo..=hi).contains(&(p[s.b as usize] - p[s.a as usize]).norm()))
            .count()
    };
    let before = out_of_range(positions);
    if before == 0 || before as f64 > (MAX_REPAIR_SHARE * input.struts.len() as f64).max(ALWAYS_REPAIRED as f64) {
        return 0;
    }
    let mut best: Option<(usize, usize, Vec<Point3<f64>>)> = None;
    for weights in WEIGHTINGS {
        let mut tried = positions.to_vec();
        let moved = repair_weighted(&mut tried, input, weights);
        let left = out_of_range(&tried);
        if best.as_ref().is_none_or(|b| left < b.0) {
            best = Some((left, moved, tried));
        }
        if left == 0 {
            break;
        }
    }
    match best {
        Some((_, moved, tried)) => {
            positions.copy_from_slice(&tried);
            moved
        }
        None => 0,
    }
}

/// [`repair`] with one weighting of the strut lengths.
fn repair_weighted(positions: &mut [Point3<f64>], input: &RepairInput, weights: Weights) -> usize {
    let n = positions.len();
    let mut incident: Vec<Vec<u32>> = vec![vec![]; n];
    for s in input.struts {
        incident[s.a as usize].push(s.b);
        incident[s.b as usize].push(s.a);
    }
    // Per external node: its internal node and its curve.
    let mut anchor: Vec<Option<(u32, usize)>> = vec![None; n];
    for (c, ring) in input.rings.iter().enumerate() {
        for (&e, &i) in ring.ext.iter().zip(&ring.int) {
            anchor[e as usize] = Some((i, c));
        }
    }
    let (lo, hi) = (input.strut_min, input.strut_max);
    let (lo_aim, hi_aim) = (lo * (1.0 + MARGIN), hi * (1.0 - MARGIN));
    let excess = |len: f64| {
        let margin = (lo_aim - len).max(0.0) + (len - hi_aim).max(0.0);
        let out = (lo - len).max(0.0) + (len - hi).max(0.0);
        let count = if out > 0.0 { weights.per_violation_mm } else { 0.0 };
        margin + weights.out_of_range * (out + count)
    };
    let mut moved = vec![false; n];
    for _ in 0..PASSES {
        let mut bad: Vec<u32> = input
            .struts
            .iter()
            .filter(|s| {
                let len = (positions[s.b as usize] - positions[s.a as usize]).norm();
                !(lo..=hi).contains(&len)
            })
            .flat_map(|s| [s.a, s.b])
            .filter(|&v| anchor[v as usize].is_some())
            .collect();
        bad.sort_unstable();
        bad.dedup();
        let mut changed = false;
        for e in bad {
            let Some((i, c)) = anchor[e as usize] else {
                continue;
            };
            let cost = |p: Point3<f64>| -> f64 {
                incident[e as usize]
                    .iter()
                    .map(|&o| excess((positions[o as usize] - p).norm()))
                    .sum()
            };
            let current = cost(positions[e as usize]);
            let normal = input.normals.get(c).copied().unwrap_or_else(Vector3::z);
            let turned = best_turn(positions[i as usize], positions[e as usize], normal, input.offset, cost);
            let Some(best) = turned else {
                continue;
            };
            if best.0 < current - 1e-9 {
                positions[e as usize] = best.1;
                moved[e as usize] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    slide_internal_nodes(positions, input, &incident, &mut moved, &excess);
    moved.iter().filter(|&&m| m).count()
}

/// Where among the turns of [`TURNS_DEG`] (in the ring plane, about the curve's `normal`) and the
/// tilts of [`TILTS_DEG`] (out of it) the external node at `ext` goes, kept `offset` from its
/// internal node at `base`, for the least `cost`, and that cost (a tie keeps the smaller turn);
/// `None` when its direction is degenerate.
fn best_turn(
    base: Point3<f64>,
    ext: Point3<f64>,
    normal: Vector3<f64>,
    offset: f64,
    cost: impl Fn(Point3<f64>) -> f64,
) -> Option<(f64, Point3<f64>)> {
    let d0 = (ext - base).try_normalize(1e-9)?;
    let side = normal.cross(&d0).try_normalize(1e-9).map(Unit::new_unchecked)?;
    let plane_axis = Unit::new_normalize(normal);
    let mut best: Option<(f64, Point3<f64>)> = None;
    for tilt in TILTS_DEG {
        for turn in TURNS_DEG {
            let rotation = UnitQuaternion::from_axis_angle(&plane_axis, turn.to_radians())
                * UnitQuaternion::from_axis_angle(&side, -tilt.to_radians());
            let p = base + rotation * d0 * offset;
            let c = cost(p);
            if best.is_none_or(|b| c < b.0 - 1e-9) {
                best = Some((c, p));
            }
            if c <= 0.0 {
                return best;
            }
        }
    }
    best
}

/// Slides each internal node of a strut still out of range along its curve to the nearby place
/// of least range excess over both nodes' struts, its external node going with it or turned there
/// (the layers crowd on the external side too, where the internal pair needs the room).
fn slide_internal_nodes(
    positions: &mut [Point3<f64>],
    input: &RepairInput,
    incident: &[Vec<u32>],
    moved: &mut [bool],
    excess: &dyn Fn(f64) -> f64,
) {
    let mut place: Vec<Option<(usize, usize, u32)>> = vec![None; positions.len()];
    for (c, ring) in input.rings.iter().enumerate() {
        for (k, (&i, &e)) in ring.int.iter().zip(&ring.ext).enumerate() {
            place[i as usize] = Some((c, k, e));
        }
    }
    let sliding = Sliding {
        input,
        incident,
        excess,
        place,
    };
    // Several passes: a slide can push a ring neighbour's strut short, which that neighbour's own
    // slide in the next pass may bring back.
    let passes = |positions: &mut [Point3<f64>], moved: &mut [bool]| {
        for _ in 0..PASSES {
            if !sliding.pass(positions, moved) {
                break;
            }
        }
    };
    passes(positions, moved);
    // A run's slide leaves single struts to mend at its ends.
    if sliding.runs(positions, moved) {
        passes(positions, moved);
    }
}

/// What the slides read: the struts' ends and weights, and per internal node its curve, column and
/// external node.
struct Sliding<'a> {
    input: &'a RepairInput<'a>,
    incident: &'a [Vec<u32>],
    excess: &'a dyn Fn(f64) -> f64,
    place: Vec<Option<(usize, usize, u32)>>,
}

impl Sliding<'_> {
    /// Slides each run of internal nodes at consecutive columns of one curve whose struts are still
    /// out of range together, their external nodes with them: where the field stretches two layers
    /// apart, several neighbouring struts between them are a little long at once, and a node slid
    /// alone only trades its strut for a ring strut.
    fn runs(&self, positions: &mut [Point3<f64>], moved: &mut [bool]) -> bool {
        let Sliding {
            input,
            incident,
            excess,
            place,
        } = self;
        let mut changed = false;
        let mut bad: Vec<(usize, usize)> = self
            .out_of_range_nodes(positions)
            .into_iter()
            .filter_map(|v| place[v as usize].map(|(c, k, _)| (c, k)))
            .collect();
        bad.sort_unstable();
        let runs = bad
            .chunk_by(|a, b| a.0 == b.0 && a.1 + 1 == b.1)
            .filter(|r| r.len() > 1);
        for run in runs {
            let c = run[0].0;
            let (Some(curve), Some(ring)) = (input.curves.get(c), input.rings.get(c)) else {
                continue;
            };
            // The run and TAPER columns either side, those sliding less the further out they are.
            let n = ring.int.len();
            let (first, last) = (run[0].1, run[run.len() - 1].1);
            let columns: Vec<(usize, f64)> = (0..TAPER)
                .rev()
                .map(|t| {
                    (
                        (first + n * TAPER - t - 1) % n,
                        1.0 - (t + 1) as f64 / (TAPER + 1) as f64,
                    )
                })
                .chain(run.iter().map(|&(_, k)| (k, 1.0)))
                .chain((0..TAPER).map(|t| ((last + t + 1) % n, 1.0 - (t + 1) as f64 / (TAPER + 1) as f64)))
                .collect();
            if columns.len() > n {
                continue;
            }
            let nodes: Vec<(u32, u32)> = columns.iter().map(|&(k, _)| (ring.int[k], ring.ext[k])).collect();
            let members: HashSet<u32> = nodes.iter().flat_map(|&(i, e)| [i, e]).collect();
            // Every strut of the run's nodes once, with the run at `at`.
            let cost = |at: &dyn Fn(u32) -> Point3<f64>| -> f64 {
                let mut sum = 0.0;
                for &v in &members {
                    for &o in &incident[v as usize] {
                        if !members.contains(&o) || v < o {
                            sum += excess((at(o) - at(v)).norm());
                        }
                    }
                }
                sum
            };
            let current = cost(&|v| positions[v as usize]);
            let total = perimeter(curve);
            let spacing = total / ring.int.len() as f64;
            let shifts_for = |f: f64| -> Vec<Vector3<f64>> {
                columns
                    .iter()
                    .zip(&nodes)
                    .map(|(&(k, w), &(i, _))| {
                        (point_at(curve, total * k as f64 / n as f64 + f * spacing) - positions[i as usize]) * w
                    })
                    .collect()
            };
            let mut best = (current, None);
            for f in RUN_SLIDES {
                let shifts = shifts_for(f);
                let shift_of = |v: u32| {
                    nodes
                        .iter()
                        .position(|&(i, e)| v == i || v == e)
                        .map_or(Vector3::zeros(), |j| shifts[j])
                };
                let c = cost(&|v| positions[v as usize] + shift_of(v));
                if c < best.0 - 1e-9 {
                    best = (c, Some(shifts));
                }
            }
            // Only a slide cheaper than staying replaces `None`.
            if let (_, Some(shifts)) = best {
                for (&(i, e), shift) in nodes.iter().zip(shifts) {
                    positions[i as usize] += shift;
                    positions[e as usize] += shift;
                    moved[i as usize] = true;
                    moved[e as usize] = true;
                }
                changed = true;
            }
        }
        changed
    }

    /// The internal nodes (those with a `place`) of the struts out of range now, in index order.
    fn out_of_range_nodes(&self, positions: &[Point3<f64>]) -> Vec<u32> {
        let (lo, hi) = (self.input.strut_min, self.input.strut_max);
        let mut bad: Vec<u32> = self
            .input
            .struts
            .iter()
            .filter(|s| !(lo..=hi).contains(&(positions[s.b as usize] - positions[s.a as usize]).norm()))
            .flat_map(|s| [s.a, s.b])
            .filter(|&v| self.place[v as usize].is_some())
            .collect();
        bad.sort_unstable();
        bad.dedup();
        bad
    }

    /// One pass of [`slide_internal_nodes`] over the struts out of range now; whether a node moved.
    fn pass(&self, positions: &mut [Point3<f64>], moved: &mut [bool]) -> bool {
        let Sliding {
            input,
            incident,
            excess,
            place,
        } = self;
        let mut changed = false;
        for i in self.out_of_range_nodes(positions) {
            let Some((c, k, e)) = place[i as usize] else {
                continue;
            };
            let (Some(curve), Some(ring)) = (input.curves.get(c), input.rings.get(c)) else {
                continue;
            };
            let total = perimeter(curve);
            let spacing = total / ring.int.len() as f64;
            let at = |v: u32, p: Point3<f64>| -> f64 {
                incident[v as usize]
                    .iter()
                    .filter(|&&o| o != i && o != e)
                    .map(|&o| excess((positions[o as usize] - p).norm()))
                    .sum()
            };
            let normal = input.normals.get(c).copied().unwrap_or_else(Vector3::z);
            // The cost of a slide by `shift`, with where the external node goes.
            let cost = |shift: Vector3<f64>| -> (f64, Point3<f64>) {
                let (int, ext) = (positions[i as usize] + shift, positions[e as usize] + shift);
                let along = (at(e, ext), ext);
                let turned = best_turn(int, ext, normal, input.offset, |p| at(e, p));
                let ext = turned.filter(|t| t.0 < along.0 - 1e-9).unwrap_or(along);
                (at(i, int) + ext.0, ext.1)
            };
            let here = positions[i as usize];
            let current = cost(Vector3::zeros()).0;
            let arc = total * k as f64 / ring.int.len() as f64;
            let best = SLIDES
                .iter()
                .map(|f| point_at(curve, arc + f * spacing) - here)
                .map(|shift| (cost(shift), shift))
                .fold(((current, positions[e as usize]), Vector3::zeros()), |best, t| {
                    if t.0 .0 < best.0 .0 - 1e-9 {
                        t
                    } else {
                        best
                    }
                });
            if best.0 .0 < current - 1e-9 {
                positions[i as usize] += best.1;
                positions[e as usize] = best.0 .1;
                moved[i as usize] = true;
                moved[e as usize] = true;
                changed = true;
            }
        }
        changed
    }
}

fn perimeter(curve: &Curve) -> f64 {
    let m = curve.points.len();
    (0..m)
        .map(|j| (curve.points[(j + 1) % m] - curve.points[j]).norm())
        .sum()
}

/// The point at arc length `s` (wrapping) from the seam, in the curve's orientation.
fn point_at(curve: &Curve, s: f64) -> Point3<f64> {
    let pts = &curve.points;
    let m = pts.len();
    let mut s = s.rem_euclid(perimeter(curve));
    for j in 0..m {
        let (a, b) = (pts[j], pts[(j + 1) % m]);
        let len = (b - a).norm();
        if s <= len && len > 0.0 {
            return a + (b - a) * (s / len);
        }
        s -= len;
    }
    pts[0]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::StrutKind;

    #[test]
    fn a_converging_external_pair_is_turned_apart_keeping_the_offset() {
        // Two layers 12 mm apart, external nodes offset 30 mm but tilted towards each other so
        // their vertical strut is 4 mm long.
        let a = (8.0f64 / 60.0).asin();
        let lift = 30.0 * a.sin();
        let reach = 30.0 * a.cos();
        let positions_before = vec![
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(reach, 0.0, lift),
            Point3::new(0.0, 0.0, 12.0),
            Point3::new(reach, 0.0, 12.0 - lift),
        ];
        let rings = vec![
            CurveRing {
                int: vec![0],
                ext: vec![1],
            },
            CurveRing {
                int: vec![2],
                ext: vec![3],
            },
        ];
        let strut = |a, b| Strut {
            a,
            b,
            kind: StrutKind::VerticalZigzag,
            curve: 1,
        };
        let struts = [strut(0, 2), strut(1, 3), strut(2, 3), strut(0, 1)];
        let normals = [Vector3::z(), Vector3::z()];
        let input = RepairInput {
            struts: &struts,
            rings: &rings,
            curves: &[],
            normals: &normals,
            offset: 30.0,
            strut_min: 10.0,
            strut_max: 80.0,
        };
        let mut positions = positions_before.clone();
        let moved = repair(&mut positions, &input);
        assert!(moved >= 1);
        for s in &struts {
            let len = (positions[s.b as usize] - positions[s.a as usize]).norm();
            assert!((10.0..=80.0).contains(&len), "{}-{}: {len}", s.a, s.b);
        }
        for (e, i) in [(1, 0), (3, 2)] {
            assert!(
                ((positions[e] - positions[i]).norm() - 30.0).abs() < 1e-9,
                "offset kept"
            );
        }
        assert_eq!(positions[0], positions_before[0], "internal nodes stay");
    }

    #[test]
    fn crowded_internal_nodes_slide_along_their_curves_with_their_external_nodes() {
        use crate::lattice::node_division::divide;
        use crate::lattice::synthetic::circle;
        // Two rings 9 mm apart: the internal strut between their seams is too short, and no turn
        // of an external node can change it.
        let curves = [
            circle(Point3::origin(), 50.0, 64, 0, 0.0),
            circle(Point3::new(0.0, 0.0, 9.0), 50.0, 64, 1, 9.0),
        ];
        let mut positions = vec![];
        let mut rings = vec![];
        for curve in &curves {
            let int: Vec<Point3<f64>> = divide(curve, 20).into_iter().map(|d| d.0).collect();
            let ext: Vec<Point3<f64>> = int.iter().map(|p| curve.centre + (p - curve.centre) * 1.6).collect();
            let base = positions.len() as u32;
            rings.push(CurveRing {
                int: (base..base + 20).collect(),
                ext: (base + 20..base + 40).collect(),
            });
            positions.extend(int);
            positions.extend(ext);
        }
        let strut = |a, b, kind| Strut { a, b, kind, curve: 1 };
        let struts = [
            strut(0, 20, StrutKind::HorizontalZigzag),
            strut(0, 40, StrutKind::VerticalZigzag),
            strut(40, 60, StrutKind::HorizontalZigzag),
        ];
        let before = positions.clone();
        let input = RepairInput {
            struts: &struts,
            rings: &rings,
            curves: &curves,
            normals: &[Vector3::z(), Vector3::z()],
            offset: 30.0,
            strut_min: 10.0,
            strut_max: 80.0,
        };
        assert!(repair(&mut positions, &input) >= 2);
        assert!((positions[40] - positions[0]).norm() >= 10.0);
        for (i, e) in [(0, 20), (40, 60)] {
            let r = (positions[i] - curves[0].centre).xy().norm();
            assert!((49.0..=50.0 + 1e-9).contains(&r), "node {i} stays on its curve: r {r}");
            assert!(((positions[e] - positions[i]) - (before[e] - before[i])).norm() < 1e-9);
        }
    }

    #[test]
    fn a_run_of_long_struts_slides_together_past_what_one_node_may() {
        use crate::lattice::node_division::divide;
        use crate::lattice::synthetic::circle;
        // Five struts from fixed nodes 60 mm below up to a 20-node ring, each 61 mm off along the
        // ring (85.6 mm long). One node alone may slide 0.4 of its 15.6 mm spacing, which leaves
        // 81.2 mm and its ring struts at 9.4 mm; the five sliding together, tapering off either
        // side, bring every strut into range.
        let curve = circle(Point3::new(0.0, 0.0, 60.0), 50.0, 720, 0, 60.0);
        let int: Vec<Point3<f64>> = divide(&curve, 20).into_iter().map(|d| d.0).collect();
        let mut positions = int.clone();
        positions.extend(int.iter().map(|p| curve.centre + (p - curve.centre) * 1.6));
        let rings = vec![CurveRing {
            int: (0..20).collect(),
            ext: (20..40).collect(),
        }];
        let mut struts: Vec<Strut> = (0..20u32)
            .map(|k| Strut {
                a: k,
                b: (k + 1) % 20,
                kind: StrutKind::Horizontal,
                curve: 0,
            })
            .collect();
        for k in 8..13u32 {
            // Below node k, 61 mm back along the ring's tangent and 60 mm down.
            let p = positions[k as usize];
            let tangent = Vector3::new(-p.y, p.x, 0.0).normalize();
            positions.push(p - tangent * 61.0 - Vector3::z() * 60.0);
            struts.push(Strut {
                a: positions.len() as u32 - 1,
                b: k,
                kind: StrutKind::VerticalZigzag,
                curve: 0,
            });
        }
        let length = |p: &[Point3<f64>], s: &Strut| (p[s.b as usize] - p[s.a as usize]).norm();
        assert!(struts[20..].iter().all(|s| length(&positions, s) > 85.0));
        let input = RepairInput {
            struts: &struts,
            rings: &rings,
            curves: std::slice::from_ref(&curve),
            normals: &[Vector3::z()],
            offset: 30.0,
            strut_min: 10.0,
            strut_max: 80.0,
        };
        assert!(repair(&mut positions, &input) >= 5);
        for s in &struts {
            let l = length(&positions, s);
            assert!((10.0..=80.0).contains(&l), "{s:?}: {l}");
        }
        for (k, p) in positions[..20].iter().enumerate() {
            let r = (p - curve.centre).xy().norm();
            assert!((49.0..=50.0 + 1e-9).contains(&r), "node {k} stays on its curve: r {r}");
        }
    }
}
