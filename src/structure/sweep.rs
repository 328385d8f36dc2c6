//! All states of a print from one growing factorisation: the frontal sweep.
//!
//! A state's stiffness differs from the previous state's only where the new struts are: on the
//! newest nodes and on the printed nodes they attach to. A node whose last strut is printed is
//! settled: its row of the stiffness and its load never change again. The sweep eliminates settled
//! nodes once, block by block in printing order (a block Cholesky step with faer's dense kernels),
//! and keeps the rest, the front (the last layer and whatever later struts still attach to), as the
//! dense Schur complement of everything eliminated. A state then costs the front's factorisation
//! and one substitution through the stored blocks, instead of a factorisation of the whole
//! printed frame: on the prototypes the front is one or two rings (a few hundred dofs) whatever
//! the height, so the work per state stays flat while a per-state sparse factorisation grows with
//! the print (see `examples/bench_structure.rs`).
//!
//! Pieces without support are never eliminated: a state holds them still (identity rows), exact
//! because nothing connects them to the rest. A settled block that is not positive definite, or
//! blocks outgrowing [`MAX_STORED_VALUES`], stop the sweep ([`Sweep::is_broken`]): the caller
//! solves the remaining states one by one.

use super::assembly::Assembly;
use super::solve::{Outcome, SolveStats, Solved, StateQuery, PIVOT_RATIO};
use crate::error::{Error, Result};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch, LltError};
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{matmul as triangular_matmul, BlockStructure};
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, SymbolicSparseColMat};
use faer::{Accum, Mat, MatMut, MatRef, Par};
use std::time::Instant;

const NONE: u32 = u32::MAX;

/// The sweep stops storing blocks beyond this many values (1 GB) and leaves the remaining states to
/// the sparse solver, whose memory is one state's factor. The prototypes store a few million.
pub const MAX_STORED_VALUES: usize = 1 << 27;

/// Settled nodes eliminated together: the Cholesky factor `L` of their condensed block, their
/// coupling `M_ER` to the front they left behind (sparse: a ring couples to the next one through its
/// struts only) and their condensed loads, so that `u_E = L^-T L^-1 (g_E - M_ER u_R)`.
struct Block {
    ranks: Vec<u32>,
    rest: Vec<u32>,
    l: Mat<f64>,
    coupling: SparseColMat<usize, f64>,
    g: Vec<f64>,
}

/// The sweep over the states of one assembly, in printing order.
pub struct Sweep<'a> {
    asm: &'a Assembly,
    /// Per rank, the last member that touches it.
    last_touch: Vec<usize>,
    front: Vec<u32>,
    /// Per rank, its place in `front` (or NONE).
    place: Vec<u32>,
    /// The front's condensed stiffness (both triangles) and loads, 6 rows per front node.
    m: Mat<f64>,
    g: Vec<f64>,
    /// Per dof, the running diagonal of the stiffness (the scale of its pivot) and loads.
    diagonal: Vec<f64>,
    loads: Vec<f64>,
    blocks: Vec<Block>,
    added: usize,
    broken: bool,
    /// Per dof, the last state's displacements.
    u: Vec<f64>,
    pub stats: SolveStats,
}

impl<'a> Sweep<'a> {
    pub fn new(asm: &'a Assembly) -> Sweep<'a> {
        let n = asm.n_ranks();
        let mut last_touch = vec![0; n];
        for m in 0..asm.n_members() {
            for r in asm.member(m).0.into_iter().flatten() {
                last_touch[r as usize] = m;
            }
        }
        Sweep {
            asm,
            last_touch,
            front: Vec::new(),
            place: vec![NONE; n],
            m: Mat::zeros(0, 0),
            g: Vec::new(),
            diagonal: vec![0.0; 6 * n],
            loads: vec![0.0; 6 * n],
            blocks: Vec::new(),
            added: 0,
            broken: false,
            u: vec![0.0; 6 * n],
            stats: SolveStats::default(),
        }
    }

    /// Whether a settled block failed to factorise or the blocks outgrew [`MAX_STORED_VALUES`]:
    /// later states need another solver.
    pub fn is_broken(&self) -> bool {
        self.broken
    }

    /// Solves the state `q` (`q.ranks` must be the ranks its members touch), later than the last.
    pub fn solve(&mut self, q: &StateQuery) -> Result<Outcome> {
        let asm = self.asm;
        if self.broken
            || q.members < self.added
            || q.members > asm.n_members()
            || q.ranks != asm.ranks_touched(q.members)
        {
            return Err(Error::InvalidArgument(format!(
                "the sweep cannot solve the state of {} members over {} ranks after {} members",
                q.members, q.ranks, self.added
            )));
        }
        if q.decoupled.len() < q.ranks {
            return Err(Error::InvalidArgument("decoupled flags do not cover the state".into()));
        }
        self.stats.sweep_states += 1;
        let start = Instant::now();
        self.add_members(q.members);
        self.stats.values_s += start.elapsed().as_secs_f64();

        let start = Instant::now();
        let newest = q.members.checked_sub(1).and_then(|m| asm.member(m).0[1]);
        let settled: Vec<u32> = self
            .front
            .iter()
            .copied()
            .filter(|&r| self.last_touch[r as usize] < q.members && Some(r) != newest && !q.decoupled[r as usize])
            .collect();
        let eliminated = if settled.is_empty() {
            Ok(())
        } else {
            self.eliminate(&settled)
        };
        self.stats.numeric_s += start.elapsed().as_secs_f64();
        if let Err((rank, dof)) = eliminated {
            self.broken = true;
            return Ok(Outcome::Singular { rank, dof });
        }
        self.stats.largest_front = self.stats.largest_front.max(self.front.len());
        self.solve_front(q)
    }

    /// Adds members up to `members` to the front: new ranks join it, stiffness and loads add in.
    fn add_members(&mut self, members: usize) {
        let asm = self.asm;
        let mut joining = Vec::new();
        for m in self.added..members {
            for r in asm.member(m).0.into_iter().flatten() {
                if self.place[r as usize] == NONE && !joining.contains(&r) {
                    joining.push(r);
                }
            }
        }
        if !joining.is_empty() {
            let (old, new) = (6 * self.front.len(), 6 * (self.front.len() + joining.len()));
            let mut m = Mat::zeros(new, new);
            m.as_mut().submatrix_mut(0, 0, old, old).copy_from(self.m.as_ref());
            self.m = m;
            self.g.resize(new, 0.0);
            for r in joining {
                self.place[r as usize] = self.front.len() as u32;
                self.front.push(r);
            }
        }
        for m in self.added..members {
            let (ranks, k, f) = asm.member(m);
            asm.add_load(m, &mut self.loads);
            for (i, ri) in ranks.iter().enumerate() {
                let Some(ri) = *ri else { continue };
                let pi = 6 * self.place[ri as usize] as usize;
                for d in 0..6 {
                    self.g[pi + d] += f[6 * i + d];
                    self.diagonal[6 * ri as usize + d] += k[(6 * i + d, 6 * i + d)];
                }
                for (j, rj) in ranks.iter().enumerate() {
                    let Some(rj) = *rj else { continue };
                    let pj = 6 * self.place[rj as usize] as usize;
                    for a in 0..6 {
                        for b in 0..6 {
                            self.m[(pi + a, pj + b)] += k[(6 * i + a, 6 * j + b)];
                        }
                    }
                }
            }
        }
        self.added = members;
    }

    /// Eliminates the `settled` front ranks: one block Cholesky step. Errs with the rank and dof
    /// of a pivot that is not clearly positive.
    fn eliminate(&mut self, settled: &[u32]) -> std::result::Result<(), (u32, usize)> {
        let is_settled = |r: u32| settled.contains(&r);
        let rest: Vec<u32> = self.front.iter().copied().filter(|&r| !is_settled(r)).collect();
        let dofs = |ranks: &[u32], place: &[u32]| -> Vec<usize> {
            ranks
                .iter()
                .flat_map(|&r| (0..6).map(move |d| 6 * place[r as usize] as usize + d))
                .collect()
        };
        let (e, f) = (dofs(settled, &self.place), dofs(&rest, &self.place));
        let m = &self.m;
        let mut l = Mat::from_fn(e.len(), e.len(), |i, j| m[(e[i], e[j])]);
        let mut x = Mat::from_fn(e.len(), f.len(), |i, j| m[(e[i], f[j])]);
        let mut rest_m = Mat::from_fn(f.len(), f.len(), |i, j| m[(f[i], f[j])]);
        let ratio = factor(&mut l, |i| self.diagonal[6 * settled[i / 6] as usize + i % 6])
            .map_err(|i| (settled[i / 6], i % 6))?;
        self.stats.min_pivot_ratio = self.stats.min_pivot_ratio.min(ratio);
        solve_lower_triangular_in_place(l.as_ref(), x.as_mut(), Par::Seq);
        // M_RR - X^T X on the lower triangle, then mirrored.
        triangular_matmul(
            rest_m.as_mut(),
            BlockStructure::TriangularLower,
            Accum::Add,
            x.transpose(),
            BlockStructure::Rectangular,
            x.as_ref(),
            BlockStructure::Rectangular,
            -1.0,
            Par::Seq,
        );
        for j in 0..f.len() {
            for i in j + 1..f.len() {
                rest_m[(j, i)] = rest_m[(i, j)];
            }
        }
        let g_e: Vec<f64> = e.iter().map(|&i| self.g[i]).collect();
        let mut y = g_e.clone();
        solve_lower_triangular_in_place(l.as_ref(), column(&mut y), Par::Seq);
        let mut g: Vec<f64> = f.iter().map(|&i| self.g[i]).collect();
        let yv = MatRef::from_column_major_slice(&y, y.len(), 1);
        matmul(column(&mut g), Accum::Add, x.transpose(), yv, -1.0, Par::Seq);
        for &r in settled {
            self.place[r as usize] = NONE;
        }
        for (i, &r) in rest.iter().enumerate() {
            self.place[r as usize] = i as u32;
        }
        let coupling = sparse(&e, &f, &self.m);
        self.stats.stored_values += l.nrows() * l.ncols() + coupling.compute_nnz();
        self.broken |= self.stats.stored_values > MAX_STORED_VALUES;
        self.blocks.push(Block {
            ranks: settled.to_vec(),
            rest: rest.clone(),
            l,
            coupling,
            g: g_e,
        });
        self.front = rest;
        self.m = rest_m;
        self.g = g;
        Ok(())
    }

    /// Factorises the front (pieces without support held still) and substitutes back through every
    /// block.
    fn solve_front(&mut self, q: &StateQuery) -> Result<Outcome> {
        let start = Instant::now();
        let n = 6 * self.front.len();
        let mut s = self.m.clone();
        let mut b = self.g.clone();
        for &(r, load) in q.loads {
            let p = self.place.get(r as usize).copied().unwrap_or(NONE);
            if p == NONE || !load.iter().all(|v| v.is_finite()) {
                return Err(Error::InvalidArgument(format!(
                    "load {load:?} on rank {r}, outside the front"
                )));
            }
            b[6 * p as usize..6 * p as usize + 6]
                .iter_mut()
                .zip(load)
                .for_each(|(x, l)| *x += l);
        }
        let held: Vec<usize> = (0..self.front.len())
            .filter(|&i| q.decoupled[self.front[i] as usize])
            .collect();
        for &i in &held {
            for d in 6 * i..6 * i + 6 {
                for k in 0..n {
                    s[(d, k)] = 0.0;
                    s[(k, d)] = 0.0;
                }
                s[(d, d)] = 1.0;
                b[d] = 0.0;
            }
        }
        let front = &self.front;
        let diagonal = &self.diagonal;
        let factored = factor(&mut s, |i| {
            let r = front[i / 6] as usize;
            if q.decoupled[r] {
                1.0
            } else {
                diagonal[6 * r + i % 6]
            }
        });
        self.stats.numeric_s += start.elapsed().as_secs_f64();
        match factored {
            Ok(ratio) => self.stats.min_pivot_ratio = self.stats.min_pivot_ratio.min(ratio),
            Err(i) => {
                return Ok(Outcome::Singular {
                    rank: self.front[i / 6],
                    dof: i % 6,
                })
            }
        }

        let start = Instant::now();
        solve_lower_triangular_in_place(s.as_ref(), column(&mut b), Par::Seq);
        solve_upper_triangular_in_place(s.as_ref().transpose(), column(&mut b), Par::Seq);
        for (i, &r) in self.front.iter().enumerate() {
            self.u[6 * r as usize..6 * r as usize + 6].copy_from_slice(&b[6 * i..6 * i + 6]);
        }
        for block in self.blocks.iter().rev() {
            let rest: Vec<f64> = block
                .rest
                .iter()
                .flat_map(|&r| self.u[6 * r as usize..6 * r as usize + 6].iter().copied())
                .collect();
            let mut z = block.g.clone();
            let rv = MatRef::from_column_major_slice(&rest, rest.len(), 1);
            sparse_dense_matmul(column(&mut z), Accum::Add, block.coupling.as_ref(), rv, -1.0, Par::Seq);
            solve_lower_triangular_in_place(block.l.as_ref(), column(&mut z), Par::Seq);
            solve_upper_triangular_in_place(block.l.as_ref().transpose(), column(&mut z), Par::Seq);
            for (i, &r) in block.ranks.iter().enumerate() {
                self.u[6 * r as usize..6 * r as usize + 6].copy_from_slice(&z[6 * i..6 * i + 6]);
            }
        }
        let dofs = 6 * q.ranks;
        let u = self.u[..dofs].to_vec();
        // f . u: the running loads of every printed rank plus the point loads (none on held ranks).
        let mut compliance: f64 = (0..dofs)
            .filter(|&d| !q.decoupled[d / 6])
            .map(|d| self.loads[d] * u[d])
            .sum();
        for &(r, load) in q.loads {
            compliance += (0..6).map(|d| load[d] * u[6 * r as usize + d]).sum::<f64>();
        }
        self.stats.solve_s += start.elapsed().as_secs_f64();
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(Error::SolverFailed(format!(
                "the sweep's solve gave a non-finite value at dof {i}"
            )));
        }
        Ok(Outcome::Solved(Solved { u, compliance }))
    }
}

/// The entries of `m` in rows `rows` and columns `cols` that are not zero, compressed by column.
fn sparse(rows: &[usize], cols: &[usize], m: &Mat<f64>) -> SparseColMat<usize, f64> {
    let (mut col_ptr, mut row_idx, mut values) = (vec![0], Vec::new(), Vec::new());
    for &j in cols {
        for (i, &r) in rows.iter().enumerate() {
            let v = m[(r, j)];
            if v != 0.0 {
                row_idx.push(i);
                values.push(v);
            }
        }
        col_ptr.push(row_idx.len());
    }
    let pattern = SymbolicSparseColMat::new_checked(rows.len(), cols.len(), col_ptr, None, row_idx);
    SparseColMat::new(pattern, values)
}

fn column(v: &mut [f64]) -> MatMut<'_, f64> {
    let n = v.len();
    MatMut::from_column_major_slice_mut(v, n, 1)
}

/// Dense Cholesky in place (lower triangle). Returns the smallest pivot `L_ii^2` as a share of its
/// dof's stiffness `scale(i)`, or the first pivot that is not positive or below [`PIVOT_RATIO`].
fn factor(a: &mut Mat<f64>, scale: impl Fn(usize) -> f64) -> std::result::Result<f64, usize> {
    let n = a.nrows();
    let mut buffer = MemBuffer::new(cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()));
    if let Err(LltError::NonPositivePivot { index }) = cholesky_in_place(
        a.as_mut(),
        Default::default(),
        Par::Seq,
        MemStack::new(&mut buffer),
        Default::default(),
    ) {
        return Err(index);
    }
    let mut smallest = 1.0f64;
    for i in 0..n {
        let ratio = a[(i, i)] * a[(i, i)] / scale(i);
        if ratio < PIVOT_RATIO {
            return Err(i);
        }
        smallest = smallest.min(ratio);
    }
    Ok(smallest)
}

#[cfg(test)]
mod tests {
    use super::super::assembly::FrameInput;
    use super::super::frame::{Beam, Section};
    use super::super::solve::{node_order, StateSolver};
    use super::*;
    use crate::lattice::{synthetic, Lattice, LatticeOptions};
    use nalgebra::{Point3, Vector3};

    fn beam(section: Section) -> Beam {
        Beam {
            young_modulus: 3457.0,
            shear_modulus: 1294.0,
            section,
        }
    }

    fn frame(l: &Lattice) -> (Vec<Point3<f64>>, Vec<bool>, Vec<[u32; 2]>) {
        (
            l.nodes.iter().map(|n| n.position).collect(),
            (0..l.nodes.len() as u32).map(|n| l.on_plate(n)).collect(),
            l.struts.iter().map(|s| [s.a, s.b]).collect(),
        )
    }

    /// Every state at `ends` by the sweep and by the sparse solver: the same displacements.
    fn agree(asm: &Assembly, ends: &[usize], push: [f64; 6]) {
        let order = node_order(asm).unwrap();
        let mut sparse = StateSolver::new(asm, &order).unwrap();
        let mut sweep = Sweep::new(asm);
        for &members in ends {
            let ranks = asm.ranks_touched(members);
            let decoupled = vec![false; ranks];
            let newest = asm.member(members - 1).0[1];
            let loads: Vec<(u32, [f64; 6])> = newest.map(|r| (r, push)).into_iter().collect();
            let q = StateQuery {
                members,
                ranks,
                decoupled: &decoupled,
                loads: &loads,
            };
            let (Outcome::Solved(a), Outcome::Solved(b)) = (sweep.solve(&q).unwrap(), sparse.solve(&q).unwrap()) else {
                panic!("singular state of {members} members")
            };
            let scale = b.u.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let gap = a.u.iter().zip(&b.u).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(gap <= 1e-9 * scale, "{members} members: gap {gap} of {scale}");
            assert!((a.compliance - b.compliance).abs() <= 1e-9 * b.compliance.abs());
        }
        assert!(sweep.stats.largest_front > 0 && sweep.stats.stored_values > 0);
    }

    fn y_lattice(order_kind: &str) -> Lattice {
        let (layers, graph, order) = synthetic::y_tree(3, 4, 40.0, 20.0);
        let order = match order_kind {
            "lfs" => crate::dfs::lfs(&graph, &layers).unwrap(),
            _ => order,
        };
        let options = LatticeOptions {
            node_interval: 12.0,
            ..Default::default()
        };
        Lattice::build(&layers, &graph, &order, &options).unwrap()
    }

    #[test]
    fn sweep_matches_the_sparse_solver_after_every_layer_and_every_strut() {
        for kind in ["dfs", "lfs"] {
            let l = y_lattice(kind);
            let (positions, fixed, members) = frame(&l);
            let input = FrameInput {
                positions: &positions,
                fixed: &fixed,
                members: &members,
                beam: beam(Section::circular(2.0)),
                weight: Vector3::new(0.0, 0.0, -3.7e-5),
            };
            let asm = Assembly::new(&input).unwrap();
            let layer_ends: Vec<usize> = (1..=members.len())
                .filter(|&m| l.struts.get(m).is_none_or(|s| s.curve != l.struts[m - 1].curve))
                .collect();
            agree(&asm, &layer_ends[1..], [0.0, 0.0, -0.2, 0.0, 0.0, 0.0]);
            // Strut by strut over the first layers above the plate (and the first joint, for DFS).
            let first = layer_ends[0] + 1;
            agree(
                &asm,
                &(first..layer_ends[4]).collect::<Vec<_>>(),
                [0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
            );
        }
    }

    #[test]
    fn a_settled_mechanism_breaks_the_sweep_with_its_node_named() {
        // Collinear members without torsional stiffness: the first settled node turns freely.
        let section = Section {
            torsion: 0.0,
            ..Section::circular(2.0)
        };
        let positions: Vec<Point3<f64>> = (0..5).map(|i| Point3::new(0.0, 0.0, 10.0 * i as f64)).collect();
        let fixed = [true, false, false, false, false];
        let members = [[0, 1], [1, 2], [2, 3], [3, 4]];
        let input = FrameInput {
            positions: &positions,
            fixed: &fixed,
            members: &members,
            beam: beam(section),
            weight: Vector3::new(0.0, 0.0, -1e-3),
        };
        let asm = Assembly::new(&input).unwrap();
        let mut sweep = Sweep::new(&asm);
        let decoupled = [false; 4];
        let mut outcomes = Vec::new();
        for members in 1..=4 {
            let ranks = asm.ranks_touched(members);
            let q = StateQuery {
                members,
                ranks,
                decoupled: &decoupled[..ranks],
                loads: &[],
            };
            outcomes.push(sweep.solve(&q).unwrap());
            if sweep.is_broken() {
                break;
            }
        }
        // Node 1 settles after the second member; its rotation about z is the zero pivot.
        let last = outcomes.last().unwrap();
        assert!(matches!(last, Outcome::Singular { rank: 0, dof: 5 }), "{last:?}");
        assert!(sweep.is_broken());
    }
}
