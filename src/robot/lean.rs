//! The nozzle's lean away from the strut it lays. A strut leaving the tip closer to the nozzle's
//! axis than the tool's laying angle ([`super::collision::Collider::laying_angle_deg`]) runs
//! through the nozzle just above its free tip: on a downward move the nozzle drags through the
//! strut it is extruding. Each visit whose move in or out is such a move gets candidate axes
//! leaned away from that strut, inside the path's tilt cone; every candidate (the path's own, the
//! leans, the tilts) carries the cost of its touching, and the programme weighs it against the
//! joints' margins and motion. The programme sees visits only, so a lean that turns the wrist
//! quickly within a move (the axis sweeping past the forearm's) is found afterwards by
//! [`wrist_turns`] and taken back.

use super::free_rotation::{step_time, Candidate, Choice};
use super::joints::nearest_pose;
use super::model::{lin_pose, tcp_pose, Model};
use super::opw::Joints;
use super::tilt::SETTLE;
use super::Margins;
use crate::path::Path;
use nalgebra::{Isometry3, Rotation3, Unit, Vector3};

/// Lean kept past the laying angle (deg): the strut clears the nozzle by a little.
const SPARE_DEG: f64 = 1.0;
/// Cost per squared degree a laid strut lacks of the laying angle, and its cap per strut. The
/// cap is half the soft zone of one margin (`model.rs`: 100 at the requirement), so the
/// programme leans where the joints have room and never trades a joint requirement for it.
/// Trials on the two-branch prototype at 700 mm (`bench_robot`, 365k samples): weights 5 and 2
/// with a cap of 100 left 28.7k and 28.6k samples touching but brought A5 within 4 deg of its
/// limit; 1 with a cap of 50 left 29.2k and kept every joint goal (upright: 102.8k).
const TOUCH_PER_DEG2: f64 = 1.0;
const TOUCH_CAP: f64 = 50.0;
/// Cost per squared degree of lean: a lean that buys nothing is not taken.
const LEAN_PER_DEG2: f64 = 0.05;
/// Rounds of taking leans back: each choice again may lean elsewhere into a new turn. At
/// 700 mm (`bench_robot`, the placement chosen) the two-branch prototype takes back 102, 30,
/// then no visits; the multi-branch 274, 105, 21 and the multi-level 245, 36, 4, the last of
/// which stay (the simulation reports what their moves do).
pub const ROUNDS: usize = 3;
/// How far a move's joints may leave the straight line between its ends' joints at its
/// quarters (deg) before its leans are taken back.
const TURN_DEG: f64 = 10.0;

/// The struts each visit lays, seen from its tip.
pub struct Laying<'a> {
    path: &'a Path,
    /// The laying angle and the spare (deg).
    clear_deg: f64,
}

impl<'a> Laying<'a> {
    pub fn new(path: &'a Path, laying_angle_deg: f64) -> Laying<'a> {
        Laying {
            path,
            clear_deg: laying_angle_deg + SPARE_DEG,
        }
    }

    /// From visit `v`'s tip, the direction back along the strut of the move into it and of
    /// the move out of it (None where that move does not extrude).
    fn struts(&self, v: usize) -> [Option<Vector3<f64>>; 2] {
        let visits = &self.path.visits;
        let into = (v > 0 && visits[v].extrude).then(|| visits[v - 1].position - visits[v].position);
        let out = visits
            .get(v + 1)
            .filter(|next| next.extrude)
            .map(|next| visits[v].position - next.position);
        [into, out].map(|d| d.and_then(|d| d.try_normalize(1e-9)))
    }

    /// How far short of the laying angle strut `u` is from the nozzle body along `body` (deg).
    fn shortfall(&self, u: &Vector3<f64>, body: &Vector3<f64>) -> f64 {
        (self.clear_deg - u.angle(body).to_degrees()).max(0.0)
    }

    /// The cost of nozzle axis `axis` (tool Z) at visit `v` for the struts it lays there.
    pub fn cost(&self, v: usize, axis: &Vector3<f64>) -> f64 {
        let body = -axis;
        self.struts(v)
            .iter()
            .flatten()
            .map(|u| (TOUCH_PER_DEG2 * self.shortfall(u, &body).powi(2)).min(TOUCH_CAP))
            .sum()
    }

    /// Every visit's candidate axes: its own (index 0), then, per strut it lays short of the
    /// laying angle, the axis leaned away from that strut by the shortfall, or as far as the
    /// tilt cone allows.
    pub fn candidates(&self) -> Vec<Vec<Candidate>> {
        let max_tilt = self.path.options.max_tilt_deg;
        (0..self.path.visits.len())
            .map(|v| {
                let mut list = vec![Candidate::own(&self.path.visits[v])];
                let own = list[0].axis;
                list[0].cost = self.cost(v, &own);
                for u in self.struts(v).iter().flatten() {
                    if let Some((axis, lean)) = self.leaned(&own, u, max_tilt) {
                        list.push(Candidate {
                            axis,
                            tilt_deg: 0.0,
                            cost: self.cost(v, &axis) + LEAN_PER_DEG2 * lean * lean,
                        });
                    }
                }
                list
            })
            .collect()
    }

    /// `own` turned away from strut `u` by its shortfall, in their plane, or by the most that
    /// keeps it inside the tilt cone; with the lean (deg). None where `u` is not short.
    fn leaned(&self, own: &Unit<Vector3<f64>>, u: &Vector3<f64>, max_tilt: f64) -> Option<(Unit<Vector3<f64>>, f64)> {
        let body = -own.into_inner();
        let short = self.shortfall(u, &body);
        if short <= 0.0 {
            return None;
        }
        let about = Unit::try_new(u.cross(&body), 1e-9)?;
        let down = -Vector3::z();
        let turned = |lean: f64| Rotation3::from_axis_angle(&about, lean.to_radians()) * own;
        let inside = |lean: f64| turned(lean).angle(&down).to_degrees() <= max_tilt + 1e-9;
        if inside(short) {
            return Some((turned(short), short));
        }
        // The cone's edge along this plane, by bisection (the path's own axis is inside it).
        let (mut lo, mut hi) = (0.0, short);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if inside(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (lo > 0.1).then(|| (turned(lo), lo))
    }
}

/// Visits at either end of a move where either end leans and the wrist turns within the move,
/// as [`turns_within`] finds: their leans are to be taken back ([`take_back`]).
pub fn wrist_turns(
    model: &Model,
    path: &Path,
    candidates: &[Vec<Candidate>],
    choices: &[Choice],
    margins: &Margins,
) -> Vec<usize> {
    let visits = &path.visits;
    let pose = |v: usize| {
        let c = &choices[v];
        tcp_pose(&visits[v].position, &candidates[v][c.candidate].axis, c.phi)
    };
    let mut out = Vec::new();
    for v in 1..visits.len() {
        let (a, b) = (&choices[v - 1], &choices[v]);
        if !visits[v].extrude || !(leans(&candidates[v - 1], a.candidate) || leans(&candidates[v], b.candidate)) {
            continue;
        }
        let dt = step_time(&visits[v - 1], &visits[v]);
        if turns_within(model, (&pose(v - 1), a), (&pose(v), b), dt, margins) {
            if out.last() != Some(&(v - 1)) {
                out.push(v - 1);
            }
            out.push(v);
        }
    }
    out
}

/// Whether the joints of the straight move between two chosen states, sampled at its quarters
/// as the simulation will (IK nearest the previous quarter), lose the configuration, leave the
/// straight line between the ends' joints by more than [`TURN_DEG`], bring |A5| under its
/// requirement where both ends keep it, or move faster than the allowed share of their speed
/// limits over a quarter of the move's time `dt` (s).
fn turns_within(
    model: &Model,
    from: (&Isometry3<f64>, &Choice),
    to: (&Isometry3<f64>, &Choice),
    dt: f64,
    margins: &Margins,
) -> bool {
    let ((pa, a), (pb, b)) = (from, to);
    let Some(config) = a.config.filter(|_| b.config.is_some()) else {
        return false;
    };
    let wrist = margins.wrist_deg.to_radians();
    let keeps_wrist = a.joints[4].abs() >= wrist && b.joints[4].abs() >= wrist;
    let mut last = a.joints;
    for f in [0.25, 0.5, 0.75, 1.0] {
        let Some((c, q)) = nearest_pose(
            &model.opw,
            &model.flange(&lin_pose(pa, pb, f)),
            config,
            &last,
            &model.inv_speed,
        ) else {
            return true;
        };
        let straight: Joints = std::array::from_fn(|j| a.joints[j] + f * (b.joints[j] - a.joints[j]));
        let off = (0..6).any(|j| (q[j] - straight[j]).abs() > TURN_DEG.to_radians());
        let fast = (0..6).any(|j| (q[j] - last[j]).abs() * model.inv_speed[j] / (0.25 * dt) > margins.speed_fraction);
        if c != config || off || fast || (keeps_wrist && q[4].abs() < wrist) {
            return true;
        }
        last = q;
    }
    false
}

/// Whether candidate `i` of a visit's list is a lean: not the path's own axis (index 0), not a
/// tilt (`tilt.rs` gives those their signed tilt).
fn leans(list: &[Candidate], i: usize) -> bool {
    i > 0 && list[i].tilt_deg == 0.0
}

/// Takes a visit's leans out of its candidates (its own axis and its tilts stay).
pub fn take_back(list: &mut Vec<Candidate>) {
    *list = (0..list.len()).filter(|&i| !leans(list, i)).map(|i| list[i]).collect();
}

/// The visit ranges to choose again around `visits` (sorted): [`SETTLE`] visits either side,
/// merged where they meet.
pub fn windows(visits: &[usize], n: usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for &v in visits {
        let (a, b) = (v.saturating_sub(SETTLE), (v + SETTLE).min(n - 1));
        match out.last_mut() {
            Some(w) if a <= w.1 + 1 => w.1 = b,
            _ => out.push((a, b)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, Lattice, LatticeOptions};
    use crate::path::PathOptions;

    fn tube_path() -> Path {
        let (layers, graph, order) = synthetic::tube(5, 40.0, 15.0, 32);
        let lattice = Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap();
        Path::build(&lattice, &graph, &layers, &PathOptions::default()).unwrap()
    }

    #[test]
    fn a_strut_laid_too_close_to_the_axis_gets_a_lean_away_from_it_inside_the_cone() {
        let path = tube_path();
        let laying = Laying::new(&path, 55.66);
        let candidates = laying.candidates();
        let down = -Vector3::z();
        let (mut short, mut leaned) = (0, 0);
        for (v, list) in candidates.iter().enumerate() {
            let own = &list[0];
            assert_eq!(own.axis.into_inner(), path.visits[v].tool_axis.normalize());
            let struts: Vec<Vector3<f64>> = laying.struts(v).into_iter().flatten().collect();
            let shortfall =
                |axis: &Vector3<f64>| struts.iter().map(|u| laying.shortfall(u, &-axis)).fold(0.0, f64::max);
            if shortfall(&own.axis) == 0.0 {
                assert_eq!((list.len(), own.cost), (1, 0.0), "visit {v}: nothing to lean from");
                continue;
            }
            short += 1;
            assert!(own.cost > 0.0);
            for lean in &list[1..] {
                leaned += 1;
                assert!(lean.axis.angle(&down).to_degrees() <= path.options.max_tilt_deg + 1e-6);
                // Leaned away: some strut the visit lays is now further from the nozzle body.
                let further = struts
                    .iter()
                    .any(|u| u.angle(&-lean.axis.into_inner()) > u.angle(&-own.axis.into_inner()) + 1e-6);
                assert!(further, "visit {v}");
                assert!(lean.cost < own.cost, "visit {v}: {} vs {}", lean.cost, own.cost);
            }
        }
        // A tube's downward moves lay struts short of the angle, and most can lean.
        assert!(short > 50 && leaned >= short, "{short} short visits, {leaned} leans");
    }
}
