//! Solving partial states one at a time with faer's sparse Cholesky (LLT): a single state (the
//! displacement field of one state for a picture), and the states after a sweep stopped (see
//! `sweep.rs`, which solves a whole print from one growing factorisation).
//!
//! What is computed once for the whole print and reused by every state:
//! - the element matrices, loads and the whole structure's pattern ([`Assembly`]);
//! - one fill-reducing ordering: faer's AMD on the node graph of the whole structure, each node's
//!   six dofs kept together. A state's ordering is that order restricted to the nodes it has
//!   (no ordering per state; its fill is within 2-5% of a state's own AMD on the prototypes);
//! - the stiffness values, accumulated strut by strut as the print advances (a state copies the
//!   leading block of the running sums instead of assembling its struts again);
//! - the symbolic analysis, for as long as the leading block keeps its size: a state's pattern
//!   depends only on how many nodes it has, so consecutive strut states that add no node share one.
//!
//! Each state's numeric factorisation and solve are its own. Nodes a state holds but must not move
//! (a piece with no support) are decoupled: identity rows, no load, so the rest still solves and
//! the pattern stays the same.

use super::assembly::{Assembly, DOF_NAMES};
use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltError;
use faer::perm::Perm;
use faer::sparse::linalg::amd;
use faer::sparse::linalg::cholesky::supernodal::SupernodalLltRef;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymbolicCholeskyRaw, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use serde::Serialize;
use std::time::Instant;

/// A fill-reducing order of all ranks of an assembly: faer's AMD on the node graph.
pub fn node_order(asm: &Assembly) -> Result<Vec<u32>> {
    let n = asm.n_ranks();
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    for r in 0..n {
        row_idx.extend(asm.neighbours(r).iter().map(|&q| q as usize));
        col_ptr.push(row_idx.len());
    }
    let graph = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
    let (mut fwd, mut inv) = (vec![0usize; n], vec![0usize; n]);
    let scratch = amd::order_scratch::<usize>(n, row_idx.len());
    let mut buffer = MemBuffer::try_new(scratch).map_err(|_| out_of_memory("the ordering"))?;
    amd::order(
        &mut fwd,
        &mut inv,
        graph,
        Default::default(),
        MemStack::new(&mut buffer),
    )
    .map_err(|e| Error::SolverFailed(format!("AMD ordering of the structure failed: {e:?}")))?;
    Ok(fwd.into_iter().map(|r| r as u32).collect())
}

fn out_of_memory(what: &str) -> Error {
    Error::SolverFailed(format!("out of memory for {what} of the structure"))
}

/// Where the time of the states went, and what was reused.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SolveStats {
    /// States solved by the frontal sweep ([`super::sweep::Sweep`]).
    pub sweep_states: usize,
    /// States solved one by one with the sparse factorisation ([`StateSolver`]).
    pub sparse_states: usize,
    /// Symbolic analyses of the sparse solver; its other states reused the previous one.
    pub symbolic_analyses: usize,
    pub symbolic_s: f64,
    /// Adding struts to the running sums and copying a state's matrix out of them.
    pub values_s: f64,
    /// Factorisations: the sparse solver's per state; the sweep's block eliminations and fronts.
    pub numeric_s: f64,
    /// Triangular solves (the sweep's: the front and the substitution through every block).
    pub solve_s: f64,
    /// Sum over the sparse solver's states of its factor's stored values.
    pub factor_values: usize,
    /// The largest front of the sweep (nodes kept as a dense Schur complement).
    pub largest_front: usize,
    /// Values the sweep stored in its eliminated blocks (its memory, 8 bytes each).
    pub stored_values: usize,
    /// The smallest pivot as a share of its dof's stiffness over all states (1 before any):
    /// how far the print is from [`PIVOT_RATIO`].
    pub min_pivot_ratio: f64,
}

impl Default for SolveStats {
    fn default() -> Self {
        SolveStats {
            sweep_states: 0,
            sparse_states: 0,
            symbolic_analyses: 0,
            symbolic_s: 0.0,
            values_s: 0.0,
            numeric_s: 0.0,
            solve_s: 0.0,
            factor_values: 0,
            largest_front: 0,
            stored_values: 0,
            min_pivot_ratio: 1.0,
        }
    }
}

impl SolveStats {
    /// The figures of two solvers of one print together.
    pub fn merged(&self, other: &SolveStats) -> SolveStats {
        SolveStats {
            sweep_states: self.sweep_states + other.sweep_states,
            sparse_states: self.sparse_states + other.sparse_states,
            symbolic_analyses: self.symbolic_analyses + other.symbolic_analyses,
            symbolic_s: self.symbolic_s + other.symbolic_s,
            values_s: self.values_s + other.values_s,
            numeric_s: self.numeric_s + other.numeric_s,
            solve_s: self.solve_s + other.solve_s,
            factor_values: self.factor_values + other.factor_values,
            largest_front: self.largest_front.max(other.largest_front),
            stored_values: self.stored_values.max(other.stored_values),
            min_pivot_ratio: self.min_pivot_ratio.min(other.min_pivot_ratio),
        }
    }
}

/// One state's displacements.
#[derive(Debug, Clone)]
pub struct Solved {
    /// Six dofs per rank below the state's rank count (zero for decoupled ranks).
    pub u: Vec<f64>,
    /// `f . u` (N mm): twice the strain energy.
    pub compliance: f64,
}

/// A solved state, or the rank and dof where the factorisation met a non-positive pivot.
#[derive(Debug, Clone)]
pub enum Outcome {
    Solved(Solved),
    Singular { rank: u32, dof: usize },
}

/// A state to solve: the first `members` members printed, over the leading `ranks` ranks.
#[derive(Debug, Clone, Copy)]
pub struct StateQuery<'a> {
    pub members: usize,
    /// At least `asm.ranks_touched(members)`; more only to share a symbolic analysis.
    pub ranks: usize,
    /// Per rank below `ranks`: held in place (identity rows, no load).
    pub decoupled: &'a [bool],
    /// Point loads on ranks: force (N) and moment (N mm) in lattice coordinates.
    pub loads: &'a [(u32, [f64; 6])],
}

/// The symbolic analysis of one leading block, with its pattern.
struct Analysis {
    ranks: usize,
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    symbolic: SymbolicCholesky<usize>,
    scratch: MemBuffer,
}

/// Solves states in print order over one assembly.
pub struct StateSolver<'a> {
    asm: &'a Assembly,
    order: &'a [u32],
    values: Vec<f64>,
    rhs: Vec<f64>,
    added: usize,
    analysis: Option<Analysis>,
    leading: Vec<f64>,
    factor: Vec<f64>,
    pub stats: SolveStats,
}

impl<'a> StateSolver<'a> {
    /// `order`: every rank once, e.g. [`node_order`].
    pub fn new(asm: &'a Assembly, order: &'a [u32]) -> Result<StateSolver<'a>> {
        let mut seen = vec![false; asm.n_ranks()];
        for &r in order {
            match seen.get_mut(r as usize) {
                Some(s) if !*s => *s = true,
                _ => {
                    return Err(Error::InvalidArgument(format!(
                        "node order repeats or exceeds rank {r}"
                    )))
                }
            }
        }
        if order.len() != asm.n_ranks() {
            return Err(Error::InvalidArgument(format!(
                "node order has {} of {} ranks",
                order.len(),
                asm.n_ranks()
            )));
        }
        Ok(StateSolver {
            asm,
            order,
            values: vec![0.0; asm.nnz()],
            rhs: vec![0.0; 6 * asm.n_ranks()],
            added: 0,
            analysis: None,
            leading: Vec::new(),
            factor: Vec::new(),
            stats: SolveStats::default(),
        })
    }

    /// Solves one state. States are cheapest in print order (the running sums only advance).
    pub fn solve(&mut self, q: &StateQuery) -> Result<Outcome> {
        let asm = self.asm;
        if q.members > asm.n_members() || q.ranks < asm.ranks_touched(q.members) || q.ranks > asm.n_ranks() {
            return Err(Error::InvalidArgument(format!(
                "state of {} members over {} ranks is outside the frame ({} members, {} ranks)",
                q.members,
                q.ranks,
                asm.n_members(),
                asm.n_ranks()
            )));
        }
        if q.decoupled.len() < q.ranks {
            return Err(Error::InvalidArgument("decoupled flags do not cover the state".into()));
        }
        self.stats.sparse_states += 1;
        if q.members < self.added {
            self.values.iter_mut().for_each(|v| *v = 0.0);
            self.rhs.iter_mut().for_each(|v| *v = 0.0);
            self.added = 0;
        }
        let start = Instant::now();
        for m in self.added..q.members {
            asm.add_member(m, &mut self.values, &mut self.rhs);
        }
        self.added = q.members;
        let n = 6 * q.ranks;
        let mut b = self.rhs[..n].to_vec();
        for &(r, load) in q.loads {
            let r = r as usize;
            if r >= q.ranks || !load.iter().all(|v| v.is_finite()) {
                return Err(Error::InvalidArgument(format!(
                    "load {load:?} on rank {r}, outside the state"
                )));
            }
            b[6 * r..6 * r + 6].iter_mut().zip(load).for_each(|(x, l)| *x += l);
        }
        self.stats.values_s += start.elapsed().as_secs_f64();
        if n == 0 {
            return Ok(Outcome::Solved(Solved {
                u: Vec::new(),
                compliance: 0.0,
            }));
        }

        let start = Instant::now();
        if self.analysis.as_ref().is_none_or(|a| a.ranks != q.ranks) {
            self.analysis = Some(self.analyse(q.ranks)?);
            self.stats.symbolic_analyses += 1;
        }
        self.stats.symbolic_s += start.elapsed().as_secs_f64();
        let Some(analysis) = self.analysis.as_mut() else {
            unreachable!("analysed above")
        };

        let start = Instant::now();
        asm.leading_values(q.ranks, &self.values, &mut self.leading);
        for r in (0..q.ranks).filter(|&r| q.decoupled[r]) {
            for (c, bc) in b.iter_mut().enumerate().skip(6 * r).take(6) {
                let col = &mut self.leading[analysis.col_ptr[c]..analysis.col_ptr[c + 1]];
                col.iter_mut().for_each(|v| *v = 0.0);
                col[0] = 1.0;
                *bc = 0.0;
            }
        }
        self.stats.values_s += start.elapsed().as_secs_f64();

        let start = Instant::now();
        let symbolic = &analysis.symbolic;
        self.factor.clear();
        self.factor
            .try_reserve_exact(symbolic.len_val())
            .map_err(|_| out_of_memory("the factor"))?;
        self.factor.resize(symbolic.len_val(), 0.0);
        self.stats.factor_values += symbolic.len_val();
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &analysis.col_ptr, None, &analysis.row_idx);
        let matrix = SparseColMatRef::new(pattern, &self.leading);
        let factored = symbolic.factorize_numeric_llt(
            &mut self.factor,
            matrix,
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut analysis.scratch),
            Default::default(),
        );
        self.stats.numeric_s += start.elapsed().as_secs_f64();
        if let Err(LltError::NonPositivePivot { index }) = factored {
            // faer 0.24 counts the failed pivot from 1 in simplicial factors, from 0 in supernodal.
            let pivot = match symbolic.raw() {
                SymbolicCholeskyRaw::Simplicial(_) => index.saturating_sub(1),
                SymbolicCholeskyRaw::Supernodal(_) => index,
            };
            let dof = symbolic.perm().map_or(pivot, |p| p.arrays().0[pivot]);
            return Ok(Outcome::Singular {
                rank: (dof / 6) as u32,
                dof: dof % 6,
            });
        }

        let (weakest, ratio) = weakest_pivot(symbolic, &self.factor, |dof| self.leading[analysis.col_ptr[dof]]);
        self.stats.min_pivot_ratio = self.stats.min_pivot_ratio.min(ratio);
        if ratio < PIVOT_RATIO {
            return Ok(Outcome::Singular {
                rank: (weakest / 6) as u32,
                dof: weakest % 6,
            });
        }

        let start = Instant::now();
        let mut u = b.clone();
        solve_in_place(
            &LltRef::new(symbolic, &self.factor),
            symbolic,
            &mut u,
            &mut analysis.scratch,
        );
        self.stats.solve_s += start.elapsed().as_secs_f64();
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(Error::SolverFailed(format!(
                "the structure's solve gave a non-finite value at dof {i}"
            )));
        }
        let compliance = b.iter().zip(&u).map(|(f, x)| f * x).sum();
        Ok(Outcome::Solved(Solved { u, compliance }))
    }

    /// Symbolic analysis of the leading block of `ranks` ranks, ordered by the fixed node order.
    fn analyse(&self, ranks: usize) -> Result<Analysis> {
        let n = 6 * ranks;
        let (col_ptr, row_idx) = self.asm.leading_pattern(ranks);
        let mut fwd = Vec::with_capacity(n);
        for &r in self.order.iter().filter(|&&r| (r as usize) < ranks) {
            fwd.extend(6 * r as usize..6 * r as usize + 6);
        }
        let mut inv = vec![0usize; n];
        for (i, &d) in fwd.iter().enumerate() {
            inv[d] = i;
        }
        let perm = Perm::new_checked(fwd.into_boxed_slice(), inv.into_boxed_slice(), n);
        let pattern = SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let symbolic = factorize_symbolic_cholesky(
            pattern,
            Side::Lower,
            SymmetricOrdering::Custom(perm.as_ref()),
            Default::default(),
        )
        .map_err(|e| Error::SolverFailed(format!("symbolic analysis of the structure: {e:?}")))?;
        let need = symbolic
            .factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default())
            .or(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        let scratch = MemBuffer::try_new(need).map_err(|_| out_of_memory("the factorisation"))?;
        Ok(Analysis {
            ranks,
            col_ptr,
            row_idx,
            symbolic,
            scratch,
        })
    }
}

/// Below this share of its diagonal entry, a pivot has lost 12 of its 16 digits to cancellation:
/// the stiffness has a zero-energy mode up to rounding (a mechanism), not a weak but real support.
/// The prototypes' smallest share is far above it (`SolveStats::min_pivot_ratio`, printed by
/// `examples/bench_structure.rs`).
pub const PIVOT_RATIO: f64 = 1e-12;

/// The dof (in the matrix's own numbering) whose pivot `L_jj^2` is the smallest share of its
/// diagonal entry `diagonal(dof)`, and that share.
fn weakest_pivot(symbolic: &SymbolicCholesky<usize>, l: &[f64], diagonal: impl Fn(usize) -> f64) -> (usize, f64) {
    let fwd = symbolic.perm().map(|p| p.arrays().0);
    let dof = |j: usize| fwd.map_or(j, |f| f[j]);
    let mut weakest = (0, f64::INFINITY);
    let mut check = |j: usize, l_jj: f64| {
        let ratio = l_jj * l_jj / diagonal(dof(j));
        if ratio < weakest.1 {
            weakest = (dof(j), ratio);
        }
    };
    match symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => {
            let llt = SupernodalLltRef::new(s, l);
            for k in 0..s.n_supernodes() {
                let node = llt.supernode(k);
                let val = node.val();
                for j in 0..val.ncols() {
                    check(node.start() + j, val[(j, j)]);
                }
            }
        }
        // Simplicial columns store their diagonal first.
        SymbolicCholeskyRaw::Simplicial(s) => {
            let col_ptr = s.col_ptr();
            for j in 0..s.nrows() {
                check(j, l[col_ptr[j]]);
            }
        }
    }
    weakest
}

fn solve_in_place(
    llt: &LltRef<'_, usize, f64>,
    symbolic: &SymbolicCholesky<usize>,
    x: &mut [f64],
    scratch: &mut MemBuffer,
) {
    let n = symbolic.nrows();
    llt.solve_in_place_with_conj(
        Conj::No,
        MatMut::from_column_major_slice_mut(x, n, 1),
        Par::Seq,
        MemStack::new(scratch),
    );
}

/// "node 12 uz" for a singular pivot.
pub fn dof_name(node: u32, dof: usize) -> String {
    format!("node {node} {}", DOF_NAMES[dof])
}

#[cfg(test)]
mod tests {
    use super::super::assembly::FrameInput;
    use super::super::frame::{Beam, Section};
    use super::*;
    use nalgebra::{Point3, Vector3};

    const E: f64 = 3457.0;
    const G: f64 = 1294.0;

    fn beam(section: Section) -> Beam {
        Beam {
            young_modulus: E,
            shear_modulus: G,
            section,
        }
    }

    /// Solves the whole frame; per node its six displacements (zero when fixed).
    fn solve(
        positions: &[Point3<f64>],
        fixed: &[bool],
        members: &[[u32; 2]],
        beam: Beam,
        weight: Vector3<f64>,
        loads: &[(u32, [f64; 6])],
    ) -> Vec<[f64; 6]> {
        let input = FrameInput {
            positions,
            fixed,
            members,
            beam,
            weight,
        };
        let asm = Assembly::new(&input).unwrap();
        let order = node_order(&asm).unwrap();
        let mut solver = StateSolver::new(&asm, &order).unwrap();
        let loads: Vec<(u32, [f64; 6])> = loads.iter().map(|&(n, l)| (asm.rank(n).unwrap(), l)).collect();
        let ranks = asm.n_ranks();
        let decoupled = vec![false; ranks];
        let query = StateQuery {
            members: members.len(),
            ranks,
            decoupled: &decoupled,
            loads: &loads,
        };
        let Outcome::Solved(s) = solver.solve(&query).unwrap() else {
            panic!("singular")
        };
        (0..positions.len() as u32)
            .map(|n| {
                asm.rank(n).map_or([0.0; 6], |r| {
                    let mut u = [0.0; 6];
                    u.copy_from_slice(&s.u[6 * r as usize..6 * r as usize + 6]);
                    u
                })
            })
            .collect()
    }

    /// A straight member from `a` to `a + d` in `n` elements, fixed at `a`.
    fn chain(a: Point3<f64>, d: Vector3<f64>, n: usize) -> (Vec<Point3<f64>>, Vec<bool>, Vec<[u32; 2]>) {
        let positions = (0..=n).map(|i| a + d * (i as f64 / n as f64)).collect();
        let fixed = (0..=n).map(|i| i == 0).collect();
        let members = (0..n as u32).map(|i| [i, i + 1]).collect();
        (positions, fixed, members)
    }

    fn close(got: f64, want: f64, what: &str) {
        assert!((got - want).abs() <= 1e-6 * want.abs(), "{what}: {got} vs {want}");
    }

    fn small(v: f64, scale: f64, what: &str) {
        assert!(
            v.abs() <= 1e-9 * scale.abs(),
            "{what}: {v} should vanish next to {scale}"
        );
    }

    #[test]
    fn cantilever_under_an_end_load_deflects_p_l3_over_3ei_at_any_subdivision() {
        let (l, p) = (100.0, 0.02);
        let s = Section::circular(2.0);
        let ei = E * s.iy;
        for n in [1, 3, 8] {
            // Along x, load down: w(x) = P x^2 (3L - x) / 6EI, theta_y = -w' = P x (2L - x) / 2EI.
            let (pos, fixed, members) = chain(Point3::origin(), Vector3::x() * l, n);
            let u = solve(
                &pos,
                &fixed,
                &members,
                beam(s),
                Vector3::zeros(),
                &[(n as u32, [0.0, 0.0, -p, 0.0, 0.0, 0.0])],
            );
            for (i, ui) in u.iter().enumerate().skip(1) {
                let x = pos[i].x;
                close(-ui[2], p * x * x * (3.0 * l - x) / (6.0 * ei), "w(x)");
                close(ui[4], p * x * (2.0 * l - x) / (2.0 * ei), "theta(x)");
                for d in [0, 1, 3, 5] {
                    small(ui[d], ui[2], "off-plane dofs");
                }
            }
            close(-u[n][2], p * l.powi(3) / (3.0 * ei), "tip P L^3 / 3EI");
            close(u[n][4], p * l * l / (2.0 * ei), "tip P L^2 / 2EI");
        }
        // Vertical, pushed sideways in y: the frame of a vertical strut.
        let (pos, fixed, members) = chain(Point3::new(5.0, 5.0, 0.0), Vector3::z() * l, 4);
        let u = solve(
            &pos,
            &fixed,
            &members,
            beam(s),
            Vector3::zeros(),
            &[(4, [0.0, p, 0.0, 0.0, 0.0, 0.0])],
        );
        close(u[4][1], p * l.powi(3) / (3.0 * ei), "vertical cantilever tip");
        close(-u[4][3], p * l * l / (2.0 * ei), "vertical cantilever rotation about x");
    }

    #[test]
    fn oblique_cantilever_under_self_weight_bends_w_l4_over_8ei_and_stretches_w_l2_over_2ea() {
        let s = Section::circular(2.0);
        let (ei, ea) = (E * s.iy, E * s.area);
        let w = 3.7e-5 * 1000.0; // N/mm: PLA's self-weight scaled up, which the solve does not care about
        let d = Vector3::new(60.0, -30.0, 45.0);
        let l = d.norm();
        let axis = d / l;
        let gravity = Vector3::new(0.0, 0.0, -w);
        let (w_axial, w_transverse) = (gravity.dot(&axis), gravity - axis * gravity.dot(&axis));
        for n in [1, 2, 5] {
            let (pos, fixed, members) = chain(Point3::new(1.0, 2.0, 3.0), d, n);
            let u = solve(&pos, &fixed, &members, beam(s), gravity, &[]);
            for (i, ui) in u.iter().enumerate().skip(1) {
                // x along the member: v(x) = w x^2 (6L^2 - 4Lx + x^2) / 24EI, u(x) = w x (2L - x) / 2EA.
                let x = l * i as f64 / n as f64;
                let bend = x * x * (6.0 * l * l - 4.0 * l * x + x * x) / (24.0 * ei);
                let stretch = x * (2.0 * l - x) / (2.0 * ea);
                let want = w_transverse * bend + axis * (w_axial * stretch);
                let got = Vector3::new(ui[0], ui[1], ui[2]);
                assert!(
                    (got - want).norm() <= 1e-6 * want.norm(),
                    "node {i} of {n}: {got:?} vs {want:?}"
                );
                // Rotation: w x (3L^2 - 3Lx + x^2) / 6EI about axis x w_transverse.
                let slope = x * (3.0 * l * l - 3.0 * l * x + x * x) / (6.0 * ei);
                let want_r = axis.cross(&w_transverse) * slope;
                let got_r = Vector3::new(ui[3], ui[4], ui[5]);
                assert!(
                    (got_r - want_r).norm() <= 1e-6 * want_r.norm(),
                    "rotation at node {i} of {n}"
                );
            }
            let tip = Vector3::new(u[n][0], u[n][1], u[n][2]);
            close(
                tip.dot(&w_transverse.normalize()),
                w_transverse.norm() * l.powi(4) / (8.0 * ei),
                "w L^4 / 8EI",
            );
        }
    }

    #[test]
    fn shaft_under_a_torque_twists_t_l_over_gj() {
        let s = Section::circular(2.0);
        let gj = G * s.torsion;
        let d = Vector3::new(-20.0, 35.0, 70.0);
        let (l, axis) = (d.norm(), d.normalize());
        let t = 0.8; // N mm
        for n in [1, 4] {
            let (pos, fixed, members) = chain(Point3::origin(), d, n);
            let torque = axis * t;
            let load = [0.0, 0.0, 0.0, torque.x, torque.y, torque.z];
            let u = solve(&pos, &fixed, &members, beam(s), Vector3::zeros(), &[(n as u32, load)]);
            for (i, ui) in u.iter().enumerate().skip(1) {
                let r = Vector3::new(ui[3], ui[4], ui[5]);
                close(r.dot(&axis), t * l * i as f64 / (n as f64 * gj), "T x / GJ");
                assert!(
                    (r - axis * r.dot(&axis)).norm() <= 1e-9 * r.norm(),
                    "twist only about the axis"
                );
                small(Vector3::new(ui[0], ui[1], ui[2]).norm(), r.norm() * l, "no translation");
            }
        }
    }

    /// Fixed-base portal frame, columns of height h, beam of span L, one section E I throughout, a
    /// horizontal load H at the top of a column. Slope-deflection (e.g. Hibbeler, *Structural
    /// Analysis*, frames with sidesway) with inextensible members, theta_B = theta_C = theta by
    /// antisymmetry, a = E I / h, b = E I / L, k = b / a = h / L:
    ///   joint B: 2a (2 theta - 3 D / h) + 6 b theta = 0  =>  theta = 3 D / (h (2 + 3k));
    ///   shear:   H = (4a / h) (6 D / h - 3 theta)        =>  D = H h^3 (2 + 3k) / (12 E I (1 + 6k)),
    /// Kleinlogel's sway of the fixed portal. Limits: k -> inf gives H h^3 / 24EI (two fixed-fixed
    /// columns), k -> 0 gives H h^3 / 6EI (two cantilevers).
    #[test]
    fn portal_frame_sways_as_the_slope_deflection_closed_form() {
        let load = 0.05;
        // Inextensible as the hand solution: axial stiffness 1e5 times the strut's (1e-9 of the sway).
        let s = Section::circular(2.0);
        let section = Section {
            area: s.area * 1e5,
            ..s
        };
        let ei = E * section.iy;
        for (h, span, n) in [(120.0, 90.0, 1), (80.0, 200.0, 3)] {
            // Base A, top B, top C, base D in the x-z plane; n elements per member.
            let mut positions = vec![
                Point3::origin(),
                Point3::new(0.0, 0.0, h),
                Point3::new(span, 0.0, h),
                Point3::new(span, 0.0, 0.0),
            ];
            let mut members = Vec::new();
            for (from, to) in [(0u32, 1u32), (1, 2), (3, 2)] {
                let (pa, pb) = (positions[from as usize], positions[to as usize]);
                let mut prev = from;
                for i in 1..n {
                    positions.push(pa + (pb - pa) * (i as f64 / n as f64));
                    let next = positions.len() as u32 - 1;
                    members.push([prev, next]);
                    prev = next;
                }
                members.push([prev, to]);
            }
            let fixed: Vec<bool> = positions.iter().map(|p| p.z == 0.0).collect();
            let u = solve(
                &positions,
                &fixed,
                &members,
                beam(section),
                Vector3::zeros(),
                &[(1, [load, 0.0, 0.0, 0.0, 0.0, 0.0])],
            );
            let k = h / span;
            let sway = load * h.powi(3) * (2.0 + 3.0 * k) / (12.0 * ei * (1.0 + 6.0 * k));
            close(u[1][0], sway, "sway at B");
            close(u[2][0], sway, "sway at C");
            // The joints turn with the columns' chords: positive about y (z towards x).
            let theta = 3.0 * sway / (h * (2.0 + 3.0 * k));
            close(u[1][4], theta, "rotation of B");
            close(u[2][4], theta, "rotation of C");
            for d in [1, 3, 5] {
                small(u[1][d], sway, "out of plane");
            }
        }
    }

    /// A tripod: three legs of length L from the plate to an apex, each at phi from the vertical,
    /// 120 degrees apart, a vertical load P at the apex. By symmetry the apex only moves down, by
    /// D, without turning, so each leg (fixed at both ends) sees an end displacement D along the
    /// vertical: D cos(phi) along its axis (stiffness EA/L) and D sin(phi) across it (fixed-fixed
    /// sway, 12EI/L^3). Vertical equilibrium: P = 3 D (EA/L cos^2 phi + 12EI/L^3 sin^2 phi). The
    /// axial term is the pin-jointed truss (P = 3 (EA/L) D cos^2 phi); here it carries 99.98% of P.
    #[test]
    fn tripod_carries_its_load_axially_as_the_hand_solution() {
        let s = Section::circular(2.0);
        let (l, phi, p) = (60.0f64, 0.5f64, 1.0);
        let apex = Point3::new(3.0, -2.0, l * phi.cos());
        let mut positions = vec![apex];
        for i in 0..3 {
            let a = std::f64::consts::TAU * i as f64 / 3.0 + 0.3;
            positions.push(apex + Vector3::new(a.cos() * phi.sin(), a.sin() * phi.sin(), -phi.cos()) * l);
        }
        let fixed = [false, true, true, true];
        let members = [[1, 0], [2, 0], [3, 0]];
        let u = solve(
            &positions,
            &fixed,
            &members,
            beam(s),
            Vector3::zeros(),
            &[(0, [0.0, 0.0, -p, 0.0, 0.0, 0.0])],
        );
        let axial = E * s.area / l * phi.cos().powi(2);
        let bending = 12.0 * E * s.iy / l.powi(3) * phi.sin().powi(2);
        close(-u[0][2], p / (3.0 * (axial + bending)), "apex drop");
        assert!(axial / (axial + bending) > 0.9997);
        for d in [0, 1, 3, 4, 5] {
            small(u[0][d], u[0][2], "symmetry");
        }
    }

    #[test]
    fn a_chain_without_torsional_stiffness_is_named_singular_never_nan() {
        // Collinear members with J = 0 turn freely about their common axis: a mechanism that the
        // connectivity check cannot see.
        let section = Section {
            torsion: 0.0,
            ..Section::circular(2.0)
        };
        let (pos, fixed, members) = chain(Point3::origin(), Vector3::new(10.0, 20.0, 30.0), 3);
        let input = FrameInput {
            positions: &pos,
            fixed: &fixed,
            members: &members,
            beam: beam(section),
            weight: Vector3::new(0.0, 0.0, -1e-3),
        };
        let asm = Assembly::new(&input).unwrap();
        let order = node_order(&asm).unwrap();
        let mut solver = StateSolver::new(&asm, &order).unwrap();
        let decoupled = vec![false; asm.n_ranks()];
        let query = StateQuery {
            members: 3,
            ranks: asm.n_ranks(),
            decoupled: &decoupled,
            loads: &[],
        };
        match solver.solve(&query).unwrap() {
            Outcome::Singular { rank, dof } => {
                // A zero or, through rounding, tiny pivot: either way a rotation is named.
                assert!(rank < 3 && (3..6).contains(&dof), "a rotation: rank {rank} dof {dof}");
            }
            Outcome::Solved(s) => panic!("solved a mechanism: {:?}", s.u),
        }
        // With torsional stiffness the same chain stands, far from the threshold.
        let input = FrameInput {
            beam: beam(Section::circular(2.0)),
            ..input
        };
        let asm = Assembly::new(&input).unwrap();
        let mut solver = StateSolver::new(&asm, &order).unwrap();
        assert!(matches!(solver.solve(&query).unwrap(), Outcome::Solved(_)));
        assert!(solver.stats.min_pivot_ratio > 1e-6);
    }
}
