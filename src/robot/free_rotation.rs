//! The nozzle's free rotation about its own axis (it is axisymmetric) and, where the path allows,
//! a tilt of that axis: chosen per visit by a dynamic programme (Viterbi) over a discretised
//! rotation x tilt candidates x the eight arm configurations. A state's cost is its margins'
//! penalty plus the joint motion from the previous visit (as a share of the speed limits at the
//! programmed speed); inside a print run the configuration is fixed, so a run never changes it;
//! at a travel (a PTP move) any state may follow, a configuration change at a cost.

use super::joints::{continued, nearest_turn};
use super::model::{Model, PoseMargins};
use super::opw::{wrap, Configuration, Joints};
use super::Margins;
use crate::error::Result;
use crate::monitor::Monitor;
use crate::path::Visit;
use nalgebra::{Point3, Unit, Vector3};
use std::f64::consts::TAU;

/// One nozzle axis a visit may use: the path's own (tilt 0) or one tilted from it.
#[derive(Debug, Clone, Copy)]
pub struct Candidate {
    pub axis: Unit<Vector3<f64>>,
    /// Signed tilt from the path's axis (deg), for the smoothness cost between visits.
    pub tilt_deg: f64,
    /// What using this axis at its visit costs besides the joints (the nozzle touching the
    /// struts it lays, see `lean.rs`).
    pub cost: f64,
}

impl Candidate {
    /// The path's own axis at `visit`, at no cost.
    pub fn own(visit: &Visit) -> Candidate {
        Candidate {
            axis: Unit::new_normalize(visit.tool_axis),
            tilt_deg: 0.0,
            cost: 0.0,
        }
    }
}

/// The state chosen at a visit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    /// Index into the visit's candidates.
    pub candidate: usize,
    /// Free rotation about the nozzle axis (rad), from the reference frame.
    pub phi: f64,
    /// `None` where no state of the visit is reachable.
    pub config: Option<Configuration>,
    /// The state's worst margin less its requirement ([`super::model::PoseMargins::score`]).
    pub score: f64,
    /// The state's joint values on the programme's path (turns kept).
    pub joints: Joints,
}

/// Parameters of the programme.
#[derive(Debug, Clone, Copy)]
pub struct Programme {
    /// Rotation steps per turn (1: the rotation stays at 0).
    pub bins: usize,
    /// Largest change of rotation between consecutive visits of a run, in steps.
    pub window: usize,
    /// Largest change of tilt between consecutive visits (deg).
    pub max_tilt_step_deg: f64,
}

/// Cost of a configuration change at a travel: a PTP with a retract, worth avoiding but never
/// worth a margin violation (one degree below a requirement costs more, see `model.rs`).
const CONFIG_CHANGE: f64 = 500.0;
/// Weight of the squared joint speed ratio (joint speed / its limit at the programmed speed).
const MOTION: f64 = 100.0;
/// Weight of the squared excess of the speed ratio over the allowed fraction.
const OVERSPEED: f64 = 1.0e4;
/// Weight of the squared tilt from the path's axis (per deg^2) and of its change between visits.
const TILT: f64 = 0.5;
const TILT_STEP: f64 = 2.0;
/// A state whose margin penalty reaches this (several degrees past a limit) is used only when a
/// visit has nothing better.
const HOPELESS: f64 = 5.0e3;

/// The states of the visit at hand and of the last visit with a usable state.
struct Layer {
    /// Per state (candidate, rotation, configuration): whether it is usable.
    usable: Vec<bool>,
    /// The least cost into each state: infinite where it is not usable or not reached.
    acc: Vec<f64>,
    abs: Vec<Joints>,
    pred: Vec<u32>,
    /// The layer of the previous visit that had a usable state.
    prev: Option<usize>,
}

/// What the backtrack needs of a visit: the best state before each state and how its joints
/// were put on their turns. The joints and scores of the states chosen are computed again from
/// these: 4 bytes a state where whole layers kept 69 (`appg run --robot` on the two-branch
/// prototype peaked at 509 MB with them, 143 MB with traces).
struct Trace {
    pred: Vec<u32>,
    prev: Option<usize>,
    /// A travel since `prev`: every state's joints start on their best turns.
    fresh: bool,
    /// Nothing continued `prev`'s states: the best of them, where the path before ends.
    restart_from: Option<usize>,
}

/// The forward pass's outcome: a trace per visit from its offset, and the last visit with a
/// usable state with its layer.
struct Forward {
    traces: Vec<Trace>,
    last: Option<(usize, Layer)>,
}

impl Layer {
    /// `n` states, none usable yet.
    fn new(n: usize) -> Layer {
        Layer {
            usable: vec![false; n],
            acc: vec![f64::INFINITY; n],
            abs: vec![[0.0; 6]; n],
            pred: vec![u32::MAX; n],
            prev: None,
        }
    }
}

/// Per state of the visit at hand: IK joints (each in (-pi, pi]) and wrist centre. Only the
/// current visit needs them, so one buffer serves every visit (the layers of a long path would
/// otherwise hold hundreds of MB).
#[derive(Default)]
struct Poses {
    base: Vec<Joints>,
    wrist: Vec<Point3<f64>>,
}

/// What the programme works on: the path, each visit's candidate axes (index 0 its own) and
/// which visits a travel reaches (`run_start`, the first too).
pub struct Problem<'a> {
    pub model: &'a Model,
    pub visits: &'a [Visit],
    pub candidates: &'a [Vec<Candidate>],
    pub run_start: &'a [bool],
    pub programme: &'a Programme,
    pub margins: &'a Margins,
}

impl<'a> Problem<'a> {
    /// The same problem on other candidates.
    pub fn on<'b>(&self, candidates: &'b [Vec<Candidate>]) -> Problem<'b>
    where
        'a: 'b,
    {
        Problem {
            candidates,
            model: self.model,
            visits: self.visits,
            run_start: self.run_start,
            programme: self.programme,
            margins: self.margins,
        }
    }
}

/// Chooses every visit's state.
pub fn choose(problem: &Problem, monitor: &Monitor) -> Result<Vec<Choice>> {
    let n = problem.visits.len();
    let pass = forward(problem, 0..n, None, monitor)?;
    let end = pass.last.as_ref().map(|(v, layer)| (*v, best_state(layer)));
    Ok(backtrack(problem, &pass.traces, 0, end, None))
}

/// Chooses again inside `windows` (inclusive visit ranges) only, keeping `first`'s states
/// elsewhere: each window runs from the state chosen just before it to one that continues into
/// the state just after it. The candidates outside the windows must be those `first` was chosen
/// from; where a window's end cannot be joined, it runs on to the end of its run.
pub fn rechoose(
    problem: &Problem,
    first: &[Choice],
    windows: &[(usize, usize)],
    monitor: &Monitor,
) -> Result<Vec<Choice>> {
    let k = problem.programme.bins.max(1);
    let mut out = first.to_vec();
    // Visits before this are settled (a window may extend over the next ones).
    let mut settled = 0;
    for &(lo, hi) in windows {
        if lo < settled {
            continue;
        }
        let before = lo
            .checked_sub(1)
            .and_then(|p| pinned(&out[p], k).map(|s| (p, s, out[p].joints)));
        let offset = before.map_or(lo, |b| b.0);
        let mut hi = hi;
        let (traces, end) = loop {
            let Forward { traces, last } = forward(problem, lo..hi + 1, before, monitor)?;
            let Some((last, layer)) = last else {
                break (traces, None);
            };
            let next = out.get(hi + 1).filter(|c| c.config.is_some());
            let joined = next.map(|next| join(problem, &layer, last, hi + 1, next, k));
            // No end state continues into the path after the window (A4 or A6 ends a turn away
            // from it): the window runs on to the end of its run, where a travel starts the
            // joints afresh (any state joins across a travel).
            let run_last = run_end(problem, hi) - 1;
            match joined {
                Some(Some(end)) => break (traces, Some((last, end))),
                Some(None) if run_last > hi => hi = run_last,
                _ => break (traces, Some((last, best_state(&layer)))),
            }
        };
        settled = hi + 1;
        let Some(end) = end else {
            continue;
        };
        let seed = before.map(|(p, _, joints)| (p, joints));
        let chosen = backtrack(problem, &traces, offset, Some(end), seed);
        out[lo..=hi].copy_from_slice(&chosen[lo - offset..=hi - offset]);
    }
    Ok(out)
}

/// The first visit after `v` that a travel reaches (or the path's end): where the joints stop
/// following each other.
fn run_end(problem: &Problem, v: usize) -> usize {
    (v + 1..problem.visits.len())
        .find(|&u| problem.run_start[u])
        .unwrap_or(problem.visits.len())
}

/// The state index of a choice (None where it has no configuration).
fn pinned(choice: &Choice, k: usize) -> Option<usize> {
    let c = choice.config?.index();
    let r = ((choice.phi / TAU * k as f64).round() as usize) % k;
    Some((choice.candidate * k + r) * 8 + c)
}

fn best_state(layer: &Layer) -> usize {
    (0..layer.acc.len())
        .filter(|&s| layer.usable[s])
        .min_by(|&a, &b| layer.acc[a].total_cmp(&layer.acc[b]))
        .unwrap_or(0)
}

/// The state of `layer` (visit p) with the least cost into `next` (the state chosen at visit
/// q) whose motion reaches `next`'s joints on their turns; None when no state does.
fn join(problem: &Problem, layer: &Layer, p: usize, q: usize, next: &Choice, k: usize) -> Option<usize> {
    let (model, programme) = (problem.model, problem.programme);
    let c_next = next.config?.index();
    let r_next = pinned(next, k)? / 8 % k;
    let base = next.joints.map(wrap);
    let fresh = problem.run_start[p + 1..=q].iter().any(|&s| s);
    let dt = step_time(&problem.visits[p], &problem.visits[q]);
    let w = programme.window.min(k / 2);
    let mut best: Option<(f64, usize)> = None;
    for s in (0..layer.usable.len()).filter(|&s| layer.usable[s] && layer.acc[s].is_finite()) {
        let (j, r, c) = split_state(s, k);
        let tilt = problem.candidates[p][j].tilt_deg;
        let cost = if fresh {
            let change = if c == c_next { 0.0 } else { CONFIG_CHANGE };
            change + 1e-3 * motion_cost(model, &layer.abs[s], &next.joints, dt, 1.0)
        } else {
            let turn = (r as isize - r_next as isize).rem_euclid(k as isize) as usize;
            let near = turn.min(k - turn) <= w && c == c_next && tilt.abs() <= programme.max_tilt_step_deg + 1e-9;
            let abs = continued(&base, &layer.abs[s]);
            if !near || (0..6).any(|i| (abs[i] - next.joints[i]).abs() > 1e-9) {
                continue;
            }
            motion_cost(model, &layer.abs[s], &abs, dt, problem.margins.speed_fraction)
        };
        let total = layer.acc[s] + cost + TILT_STEP * tilt * tilt;
        if best.is_none_or(|b| total < b.0) {
            best = Some((total, s));
        }
    }
    best.map(|b| b.1)
}

/// The forward pass over `range`, from `offset` (the range's start, or the visit of `before`, a
/// state fixed with its joints).
fn forward(
    problem: &Problem,
    range: std::ops::Range<usize>,
    before: Option<(usize, usize, Joints)>,
    monitor: &Monitor,
) -> Result<Forward> {
    let Problem {
        model,
        visits,
        candidates,
        run_start,
        programme,
        margins,
    } = *problem;
    let k = programme.bins.max(1);
    let offset = before.map_or(range.start, |b| b.0);
    let mut traces: Vec<Trace> = Vec::with_capacity(range.end - offset);
    let mut poses = Poses::default();
    let mut last: Option<(usize, Layer)> = None;
    if let Some((p, s, joints)) = before {
        let n = candidates[p].len() * k * 8;
        let mut layer = Layer::new(n);
        (layer.usable[s], layer.acc[s], layer.abs[s]) = (true, 0.0, joints);
        traces.push(Trace::of(&layer, false, None));
        last = Some((p, layer));
    }
    for v in range {
        let visit = &visits[v];
        if v % 256 == 0 {
            monitor.checkpoint(v, visits.len())?;
        }
        let mut layer = states(model, visit, &candidates[v], k, margins, &mut poses);
        let Some((p, prev)) = &last else {
            for s in 0..layer.usable.len() {
                if layer.usable[s] {
                    layer.abs[s] = model.limits.best_turns(&poses.base[s]);
                    layer.acc[s] = node_cost(model, &layer, &poses, s, &candidates[v], k, margins);
                }
            }
            traces.push(Trace::of(&layer, false, None));
            if layer.usable.iter().any(|&u| u) {
                last = Some((v, layer));
            }
            continue;
        };
        let p = *p;
        layer.prev = Some(p);
        let dt = step_time(&visits[p], visit);
        let fresh = run_start[p + 1..=v].iter().any(|&s| s);
        let mut heads = Heads::default();
        // State s's (candidate, rotation, configuration), counted along instead of divided out.
        let mut at = (0, 0, 0);
        for s in 0..layer.usable.len() {
            let (j, r, c) = at;
            at = match at {
                (j, r, c) if c < 7 => (j, r, c + 1),
                (j, r, _) if r + 1 < k => (j, r + 1, 0),
                (j, _, _) => (j + 1, 0, 0),
            };
            if !layer.usable[s] {
                continue;
            }
            let base = &poses.base[s];
            // After a travel the state starts on its best turns, whichever state came before.
            let fresh_abs = fresh.then(|| model.limits.best_turns(base));
            let mut best = (f64::INFINITY, u32::MAX, [0.0; 6]);
            // The tilt's change from candidate `jp` of the previous visit costs this.
            let tilt_cost = |jp: usize| {
                let tilt_step = candidates[v][j].tilt_deg - candidates[p][jp].tilt_deg;
                TILT_STEP * tilt_step * tilt_step
            };
            let mut consider = |sp: usize, tilt_cost: f64| {
                // The motion only adds (a cost >= 0, and rounding keeps the order): a state
                // already no better than the best so far stays out without it, the same choice.
                // An unusable state's cost is infinite, so this leaves it out too (and NaN).
                let floor = prev.acc[sp] + tilt_cost;
                if floor >= best.0 || floor.is_nan() {
                    return;
                }
                let (cost, abs) = if let Some(abs) = fresh_abs {
                    let change = if sp % 8 == c { 0.0 } else { CONFIG_CHANGE };
                    (change + 1e-3 * motion_cost(model, &prev.abs[sp], &abs, dt, 1.0), abs)
                } else {
                    let from = &prev.abs[sp];
                    let (head, mut abs) = heads.continued(model, c, base, from, dt, margins.speed_fraction);
                    abs[5] = nearest_turn(base[5], from[5]);
                    (
                        joint_costs(model, from, &abs, dt, margins.speed_fraction, 5..6, head),
                        abs,
                    )
                };
                let total = prev.acc[sp] + cost + tilt_cost;
                if total < best.0 {
                    best = (total, sp as u32, abs);
                }
            };
            // The loops give each previous state's candidate: an integer division per pair cost
            // 2% of a simulation.
            if fresh {
                for jp in 0..candidates[p].len() {
                    let t = tilt_cost(jp);
                    (jp * 8 * k..(jp + 1) * 8 * k).for_each(|sp| consider(sp, t));
                }
            } else {
                for (jp, cp) in candidates[p].iter().enumerate() {
                    if (cp.tilt_deg - candidates[v][j].tilt_deg).abs() > programme.max_tilt_step_deg + 1e-9 {
                        continue;
                    }
                    let t = tilt_cost(jp);
                    let w = programme.window.min(k / 2);
                    for dr in 0..=2 * w {
                        // r + dr - w turned into 0..k, without a division.
                        let rp = match r + k + dr - w {
                            x if x >= 2 * k => x - 2 * k,
                            x if x >= k => x - k,
                            x => x,
                        };
                        consider((jp * k + rp) * 8 + c, t);
                    }
                }
            }
            if best.1 != u32::MAX {
                layer.pred[s] = best.1;
                layer.abs[s] = best.2;
                layer.acc[s] = best.0 + node_cost(model, &layer, &poses, s, &candidates[v], k, margins);
            }
        }
        let mut restart_from = None;
        if !layer.usable.iter().zip(&layer.acc).any(|(&u, a)| u && a.is_finite()) {
            // Nothing reachable continues the previous visit's states: start afresh here.
            for s in 0..layer.usable.len() {
                if layer.usable[s] {
                    layer.abs[s] = model.limits.best_turns(&poses.base[s]);
                    layer.acc[s] = prev_best(prev)
                        + CONFIG_CHANGE
                        + node_cost(model, &layer, &poses, s, &candidates[v], k, margins);
                    layer.pred[s] = u32::MAX;
                }
            }
            restart_from = Some(best_state(prev));
        }
        traces.push(Trace::of(&layer, fresh, restart_from));
        if layer.usable.iter().any(|&u| u) {
            last = Some((v, layer));
        }
    }
    Ok(Forward { traces, last })
}

impl Trace {
    fn of(layer: &Layer, fresh: bool, restart_from: Option<usize>) -> Trace {
        Trace {
            pred: layer.pred.clone(),
            prev: layer.prev,
            fresh,
            restart_from,
        }
    }
}

fn prev_best(layer: &Layer) -> f64 {
    layer
        .acc
        .iter()
        .zip(&layer.usable)
        .filter(|(_, &u)| u)
        .map(|(a, _)| *a)
        .fold(f64::INFINITY, f64::min)
}

fn split_state(s: usize, k: usize) -> (usize, usize, usize) {
    (s / (8 * k), (s / 8) % k, s % 8)
}

/// Time between two visits at the programmed speed of the move (s).
pub fn step_time(from: &Visit, to: &Visit) -> f64 {
    ((to.position - from.position).norm() / (to.speed * 1000.0)).max(1e-3)
}

fn motion_cost(model: &Model, from: &Joints, to: &Joints, dt: f64, fraction: f64) -> f64 {
    joint_costs(model, from, to, dt, fraction, 0..6, 0.0)
}

/// `cost` plus the motion cost of `joints`, in order: the parts of a split sum add up to
/// [`motion_cost`] to the last bit.
fn joint_costs(
    model: &Model,
    from: &Joints,
    to: &Joints,
    dt: f64,
    fraction: f64,
    joints: std::ops::Range<usize>,
    mut cost: f64,
) -> f64 {
    for j in joints {
        let ratio = (to[j] - from[j]).abs() * model.inv_speed[j] / dt;
        let over = (ratio - fraction).max(0.0);
        cost += MOTION * ratio * ratio + OVERSPEED * over * over;
    }
    cost
}

/// Per configuration, the last continuation of A1 to A5 within a print run. A nozzle on the
/// flange axis turns A6 alone, so a visit's rotations share A1 to A5 and so do the previous
/// visit's: most of a layer's transitions repeat one (2% of a simulation of the two-branch
/// prototype). Reused on equal joints only, so the same to the bit.
#[derive(Default)]
struct Heads {
    last: [Option<Head>; 8],
}

/// A state's A1 to A5 and the previous state's, the state's joints continued from those and
/// their share of the motion cost.
#[derive(Clone, Copy)]
struct Head {
    base: [f64; 5],
    from: [f64; 5],
    abs: Joints,
    cost: f64,
}

impl Heads {
    /// `base` continued from `from` (A6 left to the caller) and the motion cost of A1 to A5.
    fn continued(
        &mut self,
        model: &Model,
        c: usize,
        base: &Joints,
        from: &Joints,
        dt: f64,
        fraction: f64,
    ) -> (f64, Joints) {
        if let Some(h) = self.last[c].filter(|h| h.base[..] == base[..5] && h.from[..] == from[..5]) {
            return (h.cost, h.abs);
        }
        let abs = continued(base, from);
        let cost = joint_costs(model, from, &abs, dt, fraction, 0..5, 0.0);
        let key = |q: &Joints| -> [f64; 5] { std::array::from_fn(|i| q[i]) };
        self.last[c] = Some(Head {
            base: key(base),
            from: key(from),
            abs,
            cost,
        });
        (cost, abs)
    }
}

fn node_cost(
    model: &Model,
    layer: &Layer,
    poses: &Poses,
    s: usize,
    candidates: &[Candidate],
    k: usize,
    margins: &Margins,
) -> f64 {
    let candidate = &candidates[s / (8 * k)];
    let tilt = candidate.tilt_deg;
    model.margins(&layer.abs[s], &poses.wrist[s]).penalty(margins) + TILT * tilt * tilt + candidate.cost
}

/// A pose's joints, wrist centre, margins, the share of its margin penalty from A1 to A5 and
/// what its penalty is at least whatever A6's margin.
type Known = (Joints, Point3<f64>, PoseMargins, f64, f64);

/// Every state of a visit: IK per candidate axis and rotation, all eight configurations (the
/// joints and wrist centres into `poses`).
fn states(
    model: &Model,
    visit: &Visit,
    candidates: &[Candidate],
    k: usize,
    margins: &Margins,
    poses: &mut Poses,
) -> Layer {
    let n = candidates.len() * k * 8;
    poses.base.clear();
    poses.base.resize(n, [0.0; 6]);
    poses.wrist.clear();
    poses.wrist.resize(n, Point3::origin());
    let mut layer = Layer::new(n);
    let mut hopeful = vec![false; n];
    for (j, cand) in candidates.iter().enumerate() {
        // Per configuration, the last rotation's [`Known`]: a nozzle on the flange axis turns A6
        // alone (see `Model::rotations`), and the rest stays, as it does wherever A1 to A5 and
        // the wrist centre come out the same.
        let mut known: [Option<Known>; 8] = [None; 8];
        let axial = model.turns_a6_alone();
        model.rotations(&visit.position, &cand.axis, k, |r, sol, wrist| {
            for (c, q) in sol.iter() {
                let s = (j * k + r) * 8 + c.index();
                layer.usable[s] = true;
                poses.base[s] = *q;
                poses.wrist[s] = *wrist;
                let (m, head, floor) = match known[c.index()] {
                    Some((kq, kw, mut m, head, floor)) if axial || (kq[..5] == q[..5] && kw == *wrist) => {
                        // Hopeless whatever A6 does (most states are): nothing more to learn.
                        if floor >= HOPELESS {
                            continue;
                        }
                        m.limit[5] = model.limit_margin_deg(5, model.limits.best_turn(5, q[5]));
                        (m, head, floor)
                    }
                    _ => {
                        let m = model.margins(&model.limits.best_turns(q), wrist);
                        let head = m.head_penalty(margins);
                        (m, head, m.floor_from(head, margins))
                    }
                };
                known[c.index()] = Some((*q, *wrist, m, head, floor));
                hopeful[s] = m.penalty_from(head, margins) < HOPELESS;
            }
        });
    }
    // Hopeless states stay only where nothing else is left.
    if hopeful.iter().any(|&h| h) {
        layer.usable = hopeful;
    }
    layer
}

/// The states on the best path into state `end.1` of visit `end.0`, per visit from `offset`, their
/// joints and scores computed again as the forward pass did: on their best turns where a run
/// starts, else continued from the state before; `seed` is the visit and joints `forward` was
/// given as `before`.
fn backtrack(
    problem: &Problem,
    traces: &[Trace],
    offset: usize,
    end: Option<(usize, usize)>,
    seed: Option<(usize, Joints)>,
) -> Vec<Choice> {
    let k = problem.programme.bins.max(1);
    let none = Choice {
        candidate: 0,
        phi: 0.0,
        config: None,
        score: f64::NEG_INFINITY,
        joints: [0.0; 6],
    };
    let mut out = vec![none; traces.len()];
    let Some((mut v, mut s)) = end else {
        return out;
    };
    // The chosen states, last first, each with whether it continues the one before it.
    let mut chain = Vec::new();
    loop {
        let trace = &traces[v - offset];
        let (Some(p), pred) = (trace.prev, trace.pred[s]) else {
            chain.push((v, s, false));
            break;
        };
        chain.push((v, s, pred != u32::MAX && !trace.fresh));
        // A fresh start after an unreachable stretch: the previous part ends at its best.
        s = if pred == u32::MAX {
            trace.restart_from.unwrap_or(0)
        } else {
            pred as usize
        };
        v = p;
    }
    let mut joints = [0.0; 6];
    for &(v, s, continues) in chain.iter().rev() {
        let (j, r, c) = split_state(s, k);
        let mut choice = Choice {
            candidate: j,
            phi: TAU * r as f64 / k as f64,
            config: Some(Configuration(c as u8)),
            score: f64::NEG_INFINITY,
            joints,
        };
        match seed {
            Some((at, fixed)) if at == v => choice.joints = fixed,
            _ => {
                let (model, visit) = (problem.model, &problem.visits[v]);
                let axis = &problem.candidates[v][j].axis;
                if let Some((sol, wrist)) = model.rotation(&visit.position, axis, k, r) {
                    let base = &sol.joints[c];
                    choice.joints = match continues {
                        true => continued(base, &joints),
                        false => model.limits.best_turns(base),
                    };
                    choice.score = model
                        .margins(&model.limits.best_turns(base), &wrist)
                        .score(problem.margins);
                }
            }
        }
        joints = choice.joints;
        out[v - offset] = choice;
    }
    // Visits without a usable state keep the rotation of the visit before them.
    for v in 1..out.len() {
        if out[v].config.is_none() {
            out[v].phi = out[v - 1].phi;
            out[v].joints = out[v - 1].joints;
        }
    }
    out
}
