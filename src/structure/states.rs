//! The partially printed states of a lattice and their analysis.
//!
//! The lattice's struts are in printing order, each with the curve whose layer step prints it. A
//! layer state ends where the next strut's curve changes (and at the last strut); with
//! [`StructureOptions::strut_states`] every strut ends a state. Each state is the frame of the
//! struts printed so far, fixed at the build-plate nodes, under self-weight and the optional nozzle
//! force at the newest node (the end of the last strut).

use super::assembly::{Assembly, FrameInput, DOF_NAMES};
use super::connectivity::unsupported;
use super::frame::{Beam, Section};
use super::material::StructureOptions;
use super::solve::{node_order, Outcome, SolveStats, StateQuery, StateSolver};
use super::sweep::Sweep;
use crate::error::{Error, Result};
use crate::lattice::Lattice;
use crate::monitor::Monitor;
use nalgebra::Vector3;
use serde::Serialize;

/// Whether a state stands.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Verdict {
    /// Supported and solved.
    Stable,
    /// Pieces of printed struts with no support, each as its nodes; the rest was solved.
    Mechanism { pieces: Vec<Vec<u32>> },
    /// The stiffness is singular although every node is supported: the factorisation met a
    /// non-positive pivot at this node and dof. Nothing was solved.
    Singular { node: u32, dof: String },
}

/// The largest value of a nodal quantity and its node.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    pub value: f64,
    pub node: u32,
}

/// One partially printed state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct State {
    /// Struts printed: the first `struts` of the lattice's.
    pub struts: usize,
    /// The curve whose layer step the last strut belongs to.
    pub curve: u32,
    /// Position of that layer step in the printing order.
    pub layer: usize,
    /// Whether the state completes its layer.
    pub layer_end: bool,
    /// The end of the last strut.
    pub newest_node: u32,
    /// Largest translation (mm); `None` when nothing can move or nothing was solved.
    pub max_displacement: Option<Peak>,
    /// Largest rotation (rad).
    pub max_rotation: Option<Peak>,
    /// `f . u` (N mm) over the supported part.
    pub compliance: Option<f64>,
    pub verdict: Verdict,
}

/// Where a state ends: its strut count, the layer step (position) and whether it ends the layer.
fn state_ends(lattice: &Lattice, strut_states: bool) -> Vec<(usize, usize, bool)> {
    let struts = &lattice.struts;
    let mut ends = Vec::new();
    let mut layer = 0;
    for i in 0..struts.len() {
        let layer_end = struts.get(i + 1).is_none_or(|next| next.curve != struts[i].curve);
        if layer_end || strut_states {
            ends.push((i + 1, layer, layer_end));
        }
        layer += usize::from(layer_end);
    }
    ends
}

/// The lattice as a frame: struts as members, build-plate nodes fixed.
struct LatticeFrame {
    fixed: Vec<bool>,
    members: Vec<[u32; 2]>,
}

impl LatticeFrame {
    fn new(lattice: &Lattice) -> Self {
        LatticeFrame {
            fixed: (0..lattice.nodes.len() as u32).map(|n| lattice.on_plate(n)).collect(),
            members: lattice.struts.iter().map(|s| [s.a, s.b]).collect(),
        }
    }
}

/// The whole print assembled once, ready to solve its states in order.
pub struct Analysis<'a> {
    lattice: &'a Lattice,
    options: StructureOptions,
    frame: LatticeFrame,
    asm: Assembly,
    order: Vec<u32>,
}

impl<'a> Analysis<'a> {
    pub fn new(lattice: &'a Lattice, options: &StructureOptions) -> Result<Analysis<'a>> {
        options.validate()?;
        if lattice.struts.is_empty() {
            return Err(Error::EmptyResult("the lattice has no strut to analyse".into()));
        }
        let frame = LatticeFrame::new(lattice);
        let positions: Vec<_> = lattice.nodes.iter().map(|n| n.position).collect();
        let properties = options.material.properties();
        let input = FrameInput {
            positions: &positions,
            fixed: &frame.fixed,
            members: &frame.members,
            beam: Beam {
                young_modulus: properties.young_modulus,
                shear_modulus: properties.shear_modulus,
                section: Section::circular(lattice.options.strut_diameter),
            },
            weight: options.strut_weight(lattice.options.strut_diameter),
        };
        let asm = Assembly::new(&input)?;
        let order = node_order(&asm)?;
        Ok(Analysis {
            lattice,
            options: options.clone(),
            frame,
            asm,
            order,
        })
    }

    /// Every state of the print, checkpointing `monitor` after each: all from one frontal sweep,
    /// or, from a state where a settled block is not positive definite on, one by one.
    pub fn states(&self, monitor: &Monitor) -> Result<(Vec<State>, SolveStats)> {
        let ends = state_ends(self.lattice, self.options.strut_states);
        let mut sweep = Sweep::new(&self.asm);
        let mut sparse: Option<StateSolver> = None;
        let mut states = Vec::with_capacity(ends.len());
        for (i, &(struts, layer, layer_end)) in ends.iter().enumerate() {
            let ranks = self.asm.ranks_touched(struts);
            let state = if sweep.is_broken() {
                let solver = match &mut sparse {
                    Some(s) => s,
                    None => sparse.insert(StateSolver::new(&self.asm, &self.order)?),
                };
                self.solve_state(&mut |q| solver.solve(q), struts, layer, layer_end, ranks)?
                    .0
            } else {
                self.solve_state(&mut |q| sweep.solve(q), struts, layer, layer_end, ranks)?
                    .0
            };
            states.push(state);
            monitor.checkpoint(i + 1, ends.len())?;
        }
        let stats = sparse.map_or(sweep.stats, |s| sweep.stats.merged(&s.stats));
        Ok((states, stats))
    }

    /// Displacements of every node (six dofs; zero where fixed, unprinted or unsupported) after the
    /// first `struts` struts: the field a picture of one state colours the lattice by.
    pub fn displacements(&self, struts: usize) -> Result<(State, Vec<[f64; 6]>)> {
        if struts == 0 || struts > self.lattice.struts.len() {
            return Err(Error::InvalidArgument(format!(
                "state after {struts} struts: the lattice has 1 to {}",
                self.lattice.struts.len()
            )));
        }
        let layer = self.lattice.struts[..struts]
            .windows(2)
            .filter(|w| w[0].curve != w[1].curve)
            .count();
        let layer_end = self
            .lattice
            .struts
            .get(struts)
            .is_none_or(|next| next.curve != self.lattice.struts[struts - 1].curve);
        let mut solver = StateSolver::new(&self.asm, &self.order)?;
        let ranks = self.asm.ranks_touched(struts);
        let (state, u) = self.solve_state(&mut |q| solver.solve(q), struts, layer, layer_end, ranks)?;
        let mut out = vec![[0.0; 6]; self.lattice.nodes.len()];
        for (r, chunk) in u.chunks_exact(6).enumerate() {
            out[self.asm.node(r as u32) as usize].copy_from_slice(chunk);
        }
        Ok((state, out))
    }

    /// One state over the leading `ranks` ranks, solved by `solver`; also returns its rank
    /// displacements.
    fn solve_state(
        &self,
        solver: &mut dyn FnMut(&StateQuery) -> Result<Outcome>,
        struts: usize,
        layer: usize,
        layer_end: bool,
        ranks: usize,
    ) -> Result<(State, Vec<f64>)> {
        let asm = &self.asm;
        let last = self.lattice.struts[struts - 1];
        let pieces = unsupported(&self.frame.fixed, &self.frame.members[..struts]);
        // Held still: the ranks not printed yet and the pieces without support.
        let touched = asm.ranks_touched(struts);
        let mut decoupled: Vec<bool> = (0..ranks).map(|r| r >= touched).collect();
        for &node in pieces.iter().flatten() {
            if let Some(r) = asm.rank(node) {
                decoupled[r as usize] = true;
            }
        }
        let nozzle = match (self.options.nozzle_force, asm.rank(last.b)) {
            (Some(f), Some(r)) if !decoupled[r as usize] => vec![(r, [f[0], f[1], f[2], 0.0, 0.0, 0.0])],
            _ => Vec::new(),
        };
        let query = StateQuery {
            members: struts,
            ranks,
            decoupled: &decoupled,
            loads: &nozzle,
        };
        let mut state = State {
            struts,
            curve: last.curve,
            layer,
            layer_end,
            newest_node: last.b,
            max_displacement: None,
            max_rotation: None,
            compliance: None,
            verdict: if pieces.is_empty() {
                Verdict::Stable
            } else {
                Verdict::Mechanism { pieces }
            },
        };
        match solver(&query)? {
            Outcome::Solved(s) => {
                let peak = |offset: usize| {
                    (0..ranks)
                        .filter(|&r| !decoupled[r])
                        .map(|r| {
                            let v = Vector3::from_column_slice(&s.u[6 * r + offset..6 * r + offset + 3]).norm();
                            Peak {
                                value: v,
                                node: asm.node(r as u32),
                            }
                        })
                        .max_by(|a, b| a.value.total_cmp(&b.value))
                };
                state.max_displacement = peak(0);
                state.max_rotation = peak(3);
                state.compliance = Some(s.compliance);
                Ok((state, s.u))
            }
            Outcome::Singular { rank, dof } => {
                state.verdict = Verdict::Singular {
                    node: asm.node(rank),
                    dof: DOF_NAMES[dof].to_string(),
                };
                Ok((state, vec![0.0; 6 * ranks]))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lattice::{synthetic, LatticeOptions, Node, Strut, StrutKind};
    use nalgebra::Point3;

    fn tube(layers: usize) -> Lattice {
        let (layers, graph, order) = synthetic::tube(layers, 50.0, 20.0, 64);
        Lattice::build(&layers, &graph, &order, &LatticeOptions::default()).unwrap()
    }

    #[test]
    fn one_state_per_layer_each_ending_where_the_curve_changes() {
        let l = tube(5);
        let analysis = Analysis::new(&l, &StructureOptions::default()).unwrap();
        let (states, stats) = analysis.states(&Monitor::none()).unwrap();
        assert_eq!(states.len(), 5);
        assert_eq!((stats.sweep_states, stats.sparse_states), (5, 0));
        for (j, s) in states.iter().enumerate() {
            assert_eq!((s.layer, s.curve, s.layer_end), (j, j as u32, true));
            assert_eq!(l.struts[s.struts - 1].curve, j as u32);
            assert!(l.struts.get(s.struts).is_none_or(|n| n.curve != j as u32));
            assert_eq!(s.verdict, Verdict::Stable);
        }
        // The plate layer has no free node; every later state moves, and the taller the more.
        assert!(states[0].max_displacement.is_none());
        let moved: Vec<f64> = states[1..].iter().map(|s| s.max_displacement.unwrap().value).collect();
        assert!(moved.iter().all(|&d| d > 0.0 && d.is_finite()));
        assert!(moved.windows(2).all(|w| w[1] > w[0]), "{moved:?}");
        // The worst node of the tallest state is on its top layer.
        let top = states[4].max_displacement.unwrap().node;
        assert_eq!(l.nodes[top as usize].curve, 4);
    }

    #[test]
    fn strut_states_end_after_every_strut_and_agree_with_the_layer_states() {
        let l = tube(3);
        let layer = Analysis::new(&l, &StructureOptions::default()).unwrap();
        let (by_layer, _) = layer.states(&Monitor::none()).unwrap();
        let options = StructureOptions {
            strut_states: true,
            ..Default::default()
        };
        let strut = Analysis::new(&l, &options).unwrap();
        let (by_strut, stats) = strut.states(&Monitor::none()).unwrap();
        assert_eq!(by_strut.len(), l.struts.len());
        assert!(by_strut.iter().enumerate().all(|(i, s)| s.struts == i + 1));
        assert_eq!(stats.sweep_states, l.struts.len());
        for s in &by_layer {
            let same = &by_strut[s.struts - 1];
            assert!(same.layer_end);
            let (a, b) = (
                s.max_displacement.unwrap_or(Peak { value: 0.0, node: 0 }),
                same.max_displacement.unwrap_or(Peak { value: 0.0, node: 0 }),
            );
            assert_eq!(a.node, b.node);
            assert!((a.value - b.value).abs() <= 1e-9 * a.value.abs().max(1e-300));
        }
        // A strut state's newest node can hang on one strut: it moves, it is not a mechanism.
        assert!(by_strut.iter().all(|s| s.verdict == Verdict::Stable));
    }

    #[test]
    fn a_nozzle_push_moves_the_newest_node_and_adds_its_work() {
        let l = tube(4);
        let base = Analysis::new(&l, &StructureOptions::default()).unwrap();
        let (quiet, _) = base.states(&Monitor::none()).unwrap();
        let options = StructureOptions {
            nozzle_force: Some([0.5, 0.0, 0.0]),
            gravity: [0.0; 3],
            ..Default::default()
        };
        let pushed = Analysis::new(&l, &options).unwrap();
        let (states, _) = pushed.states(&Monitor::none()).unwrap();
        for (s, q) in states.iter().zip(&quiet).skip(1) {
            assert!(s.compliance.unwrap() > 0.0);
            // Self-weight alone does not bend the straight tube as much as half a newton.
            assert!(s.max_displacement.unwrap().value > q.max_displacement.unwrap().value);
        }
        // Linear: the field of the pushed state is the nozzle's alone, so double force, double field.
        let (_, u) = pushed.displacements(states[3].struts).unwrap();
        let double = StructureOptions {
            nozzle_force: Some([1.0, 0.0, 0.0]),
            ..options
        };
        let (_, u2) = Analysis::new(&l, &double)
            .unwrap()
            .displacements(states[3].struts)
            .unwrap();
        for (a, b) in u.iter().zip(&u2) {
            for d in 0..6 {
                assert!((2.0 * a[d] - b[d]).abs() <= 1e-9 * b[d].abs().max(1e-12));
            }
        }
    }

    #[test]
    fn a_strut_hanging_from_nothing_is_a_named_mechanism_and_the_rest_still_solves() {
        let mut l = tube(3);
        let reference = Analysis::new(&l, &StructureOptions::default()).unwrap();
        let (before, _) = reference.states(&Monitor::none()).unwrap();
        // Two nodes floating beside the tube, joined by one strut of the last layer's step.
        let curve = l.struts.last().unwrap().curve;
        for x in [200.0, 220.0] {
            l.nodes.push(Node {
                position: Point3::new(x, 0.0, 40.0),
                path: [0, 2, 999],
                external: true,
                curve,
            });
        }
        let n = l.nodes.len() as u32;
        l.struts.push(Strut {
            a: n - 2,
            b: n - 1,
            kind: StrutKind::Horizontal,
            curve,
        });
        let analysis = Analysis::new(&l, &StructureOptions::default()).unwrap();
        let (states, _) = analysis.states(&Monitor::none()).unwrap();
        let last = states.last().unwrap();
        assert_eq!(
            last.verdict,
            Verdict::Mechanism {
                pieces: vec![vec![n - 2, n - 1]]
            }
        );
        // The supported lattice is solved as without the floating strut; no NaN anywhere.
        let (a, b) = (
            last.max_displacement.unwrap(),
            before.last().unwrap().max_displacement.unwrap(),
        );
        assert_eq!(a.node, b.node);
        assert!((a.value - b.value).abs() <= 1e-12 * b.value);
        assert!(last.compliance.unwrap().is_finite());
        let json = serde_json::to_string(last).unwrap();
        assert!(json.contains(r#""verdict":{"kind":"mechanism","pieces":[["#), "{json}");
        assert!(!json.contains("NaN"), "{json}");
    }

    #[test]
    fn cancel_stops_between_states() {
        let l = tube(4);
        let token = crate::monitor::CancelToken::default();
        token.cancel();
        let mut sink = |_: f64| {};
        let monitor = Monitor::new(&mut sink, Some(&token));
        let analysis = Analysis::new(&l, &StructureOptions::default()).unwrap();
        assert!(matches!(analysis.states(&monitor), Err(Error::Cancelled)));
    }
}
