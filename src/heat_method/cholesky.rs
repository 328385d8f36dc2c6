//! Sparse Cholesky factors of the heat-method systems (faer), solved two ways at once.
//!
//! faer's supernodal solve walks the supernodes one after another. A re-solve is bound by reading
//! the factor from memory, so on fine meshes it is worth splitting the elimination tree: two groups
//! of disjoint subtrees are solved on two threads, then the supernodes above them (the top
//! separators) on one. The split depends only on the tree, so results are bit-identical whatever
//! the machine; the dense kernels are faer's.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::supernodal::{SupernodalLltRef, SymbolicSupernodalCholesky};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky, SymbolicCholeskyRaw,
    SymmetricOrdering,
};
use faer::sparse::linalg::{LltError, SupernodalThreshold};
use faer::sparse::{FaerError, SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Accum, Conj, MatMut, Par, Side};
use std::sync::Arc;

/// Below this many factor values a plain sequential solve is faster than starting a thread.
const PARALLEL_MIN_VALUES: usize = 400_000;
/// The split stops refining once the larger half holds at most this share of the subtree work.
const BALANCE: f64 = 0.55;
/// Supernode amalgamation (faer's `relax`: two adjacent supernodes of at most `n` columns merge
/// while the explicit zeros the merge stores stay below the share): tighter than faer's default
/// `(4, 1), (16, 0.8), (48, 0.1), (any, 0.05)`, which stored 9% zeros on the 1.17M-vertex tube
/// (`examples/ordering_fill.rs`: 100.9M factor values against 92.5M, numeric factorisation
/// 2.60 s against 2.64 s; 22.2M against 20.0M at 300k, 0.475 s against 0.467 s).
pub const SUPERNODE_RELAX: &[(usize, f64)] = &[(4, 1.0), (16, 0.2), (usize::MAX, 0.02)];
/// Below this many unknowns faer's default amalgamation is used: its larger blocks are faster
/// where the factor is small (one numeric factorisation, `examples/ordering_fill.rs`-style, the
/// nested-dissection order: 2.7 against 3.2 ms at 5.4k vertices, 13.1 against 14.9 ms at 20k,
/// 41 against 45 ms at 50k; at 300k the tight one is as fast, 0.467 against 0.475 s) and the
/// zeros it stores cost a few MB.
const TIGHT_RELAX_MIN: usize = 100_000;
/// Bound on how deep the split descends into the tree.
const MAX_EXPANSIONS: usize = 64;

/// The symbolic analysis (fill-reducing ordering, supernodes) shared by every factor with one
/// pattern.
#[derive(Debug, Clone)]
pub struct Symbolic {
    inner: Arc<SymbolicCholesky<usize>>,
    split: Option<Arc<Split>>,
}

impl Symbolic {
    /// The analysis in the elimination order `order` (new to old, see [`super::ordering`]), or in
    /// faer's AMD order when `None`.
    pub fn new(pattern: SymbolicSparseColMatRef<'_, usize>, order: Option<&[usize]>) -> Result<Self, FaerError> {
        let inverse = order.map(|fwd| {
            let mut inv = vec![0usize; fwd.len()];
            for (k, &v) in fwd.iter().enumerate() {
                inv[v] = k;
            }
            inv
        });
        let ordering = match (order, &inverse) {
            (Some(fwd), Some(inv)) => SymmetricOrdering::Custom(PermRef::new_checked(fwd, inv, fwd.len())),
            _ => SymmetricOrdering::Amd,
        };
        let mut params = CholeskySymbolicParams::default();
        if pattern.nrows() >= TIGHT_RELAX_MIN {
            params.supernodal_params.relax = Some(SUPERNODE_RELAX);
        }
        // The nested-dissection order's dense separator blocks suit the supernodal kernels even on
        // small meshes, where faer would pick its scalar simplicial factorisation: 4.4 ms against
        // 6.8 ms per factor on the 5.4k-vertex two-branch prototype (`examples/ordering_fill.rs`;
        // a solve 0.4 ms against 0.3 ms).
        if order.is_some() {
            params.supernodal_flop_ratio_threshold = SupernodalThreshold::FORCE_SUPERNODAL;
        }
        let inner = factorize_symbolic_cholesky(pattern, Side::Lower, ordering, params)?;
        let split = match inner.raw() {
            SymbolicCholeskyRaw::Supernodal(s) if s.len_val() >= PARALLEL_MIN_VALUES => Split::new(s).map(Arc::new),
            _ => None,
        };
        Ok(Symbolic {
            inner: Arc::new(inner),
            split,
        })
    }

    #[cfg(test)]
    fn sequential(&self) -> Symbolic {
        Symbolic {
            inner: self.inner.clone(),
            split: None,
        }
    }
}

/// A numeric factor `A = L L^T` of one matrix with the shared pattern.
#[derive(Debug)]
pub struct Factor {
    symbolic: Symbolic,
    values: Vec<f64>,
}

impl Factor {
    pub fn new(symbolic: &Symbolic, matrix: SparseColMatRef<'_, usize, f64>) -> Result<Self, LltError> {
        let inner = &symbolic.inner;
        // The factor is the largest allocation of the heat method: running out of memory must be an
        // error for the host, not an abort.
        let mut values = Vec::new();
        values
            .try_reserve_exact(inner.len_val())
            .map_err(|_| LltError::Generic(FaerError::OutOfMemory))?;
        values.resize(inner.len_val(), 0.0);
        let scratch = inner.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        inner.factorize_numeric_llt(
            &mut values,
            matrix,
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut MemBuffer::try_new(scratch)?),
            Default::default(),
        )?;
        Ok(Factor {
            symbolic: symbolic.clone(),
            values,
        })
    }

    /// Solves `A x = b` in place (`b` in, `x` out).
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let inner = &self.symbolic.inner;
        match (&self.symbolic.split, inner.raw(), inner.perm()) {
            (Some(split), SymbolicCholeskyRaw::Supernodal(s), Some(perm)) => {
                let (fwd, inv) = perm.arrays();
                let mut y: Vec<f64> = fwd.iter().map(|&i| b[i]).collect();
                split.solve(SupernodalLltRef::new(s, &self.values), &mut y);
                for (bi, &i) in b.iter_mut().zip(inv) {
                    *bi = y[i];
                }
            }
            _ => {
                let n = b.len();
                let mut buffer = MemBuffer::new(inner.solve_in_place_scratch::<f64>(1, Par::Seq));
                LltRef::new(inner, &self.values).solve_in_place_with_conj(
                    Conj::No,
                    MatMut::from_column_major_slice_mut(b, n, 1),
                    Par::Seq,
                    MemStack::new(&mut buffer),
                );
            }
        }
    }
}

/// Two groups of disjoint subtrees of the supernodal elimination tree, each a list of contiguous
/// supernode ranges (the supernodes are in postorder), and the supernodes above them.
#[derive(Debug)]
struct Split {
    groups: [Vec<(usize, usize)>; 2],
    top: Vec<usize>,
    /// The rows `[begin, end)` of each supernode.
    rows: Vec<(usize, usize)>,
    n: usize,
}

impl Split {
    fn new(s: &SymbolicSupernodalCholesky<usize>) -> Option<Split> {
        let ns = s.n_supernodes();
        let (begin, cpr, cpv, rows) = (
            s.supernode_begin(),
            s.col_ptr_for_row_idx(),
            s.col_ptr_for_val(),
            s.row_idx(),
        );
        // The parent of a supernode holds the first row of its pattern.
        let mut parent = vec![None; ns];
        let mut children = vec![Vec::new(); ns];
        for k in 0..ns {
            if let Some(&r) = rows[cpr[k]..cpr[k + 1]].first() {
                let p = begin.partition_point(|&b| b <= r).checked_sub(1)?;
                if p <= k {
                    return None;
                }
                parent[k] = Some(p);
                children[p].push(k);
            }
        }
        let mut work: Vec<usize> = (0..ns).map(|k| cpv[k + 1] - cpv[k]).collect();
        let mut first: Vec<usize> = (0..ns).collect();
        let mut count = vec![1usize; ns];
        for k in 0..ns {
            if let Some(p) = parent[k] {
                work[p] += work[k];
                first[p] = first[p].min(first[k]);
                count[p] += count[k];
            }
        }
        // Subtrees must be contiguous ranges for the row segments to be disjoint slices.
        if (0..ns).any(|k| count[k] != k + 1 - first[k]) {
            return None;
        }
        let mut frontier: Vec<usize> = (0..ns).filter(|&k| parent[k].is_none()).collect();
        let mut groups = Self::balance(&frontier, &work);
        for _ in 0..MAX_EXPANSIONS {
            let sum: usize = frontier.iter().map(|&r| work[r]).sum();
            let larger = groups.iter().map(|g| g.iter().map(|&r| work[r]).sum::<usize>()).max()?;
            if (larger as f64) <= BALANCE * sum as f64 {
                break;
            }
            let Some((at, &largest)) = frontier.iter().enumerate().max_by_key(|&(_, &r)| work[r]) else {
                break;
            };
            if children[largest].is_empty() {
                break;
            }
            frontier.swap_remove(at);
            frontier.extend(&children[largest]);
            groups = Self::balance(&frontier, &work);
        }
        if groups.iter().any(|g| g.is_empty()) {
            return None;
        }
        let ranges = |g: &Vec<usize>| -> Vec<(usize, usize)> {
            let mut r: Vec<(usize, usize)> = g.iter().map(|&root| (first[root], root)).collect();
            r.sort_unstable();
            r
        };
        // Supernodes in no chosen subtree: the frontier's proper ancestors.
        let mut inside = vec![false; ns];
        for &root in &frontier {
            inside[first[root]..=root].iter_mut().for_each(|x| *x = true);
        }
        Some(Split {
            groups: [ranges(&groups[0]), ranges(&groups[1])],
            top: (0..ns).filter(|&k| !inside[k]).collect(),
            rows: begin.iter().copied().zip(s.supernode_end().iter().copied()).collect(),
            n: s.nrows(),
        })
    }

    /// Largest-first assignment of the frontier subtrees to two groups.
    fn balance(frontier: &[usize], work: &[usize]) -> [Vec<usize>; 2] {
        let mut sorted = frontier.to_vec();
        sorted.sort_unstable_by_key(|&r| (std::cmp::Reverse(work[r]), r));
        let mut groups = [Vec::new(), Vec::new()];
        let mut load = [0usize; 2];
        for r in sorted {
            let g = usize::from(load[1] < load[0]);
            load[g] += work[r];
            groups[g].push(r);
        }
        groups
    }

    /// `L L^T y = b` in place, in the factor's (permuted) order.
    fn solve(&self, llt: SupernodalLltRef<'_, usize, f64>, y: &mut [f64]) {
        // Forward: subtrees in parallel, each collecting its updates of rows above it; then the top.
        let updates = self.in_parallel(y, |segments| {
            let (mut above, mut scratch) = (vec![0.0; self.n], Vec::new());
            for seg in segments {
                for s in seg.first..=seg.last {
                    forward(llt, s, seg.row0, seg.rows, &mut above, &mut scratch);
                }
            }
            above
        });
        for above in updates {
            y.iter_mut().zip(above).for_each(|(x, u)| *x -= u);
        }
        let mut scratch = Vec::new();
        for &s in &self.top {
            forward(llt, s, 0, y, &mut [], &mut scratch);
        }
        // Backward: the top first, then the subtrees, which read the top's rows from a snapshot.
        for &s in self.top.iter().rev() {
            backward(llt, s, 0, y, &[], &mut scratch);
        }
        let snapshot = y.to_vec();
        self.in_parallel(y, |segments| {
            let mut scratch = Vec::new();
            for seg in segments {
                for s in (seg.first..=seg.last).rev() {
                    backward(llt, s, seg.row0, seg.rows, &snapshot, &mut scratch);
                }
            }
        });
    }

    /// Runs `job` on the row segments of each group, group 1 on a second thread.
    fn in_parallel<R: Send>(&self, y: &mut [f64], job: impl Fn(&mut [Segment<'_>]) -> R + Sync) -> [R; 2] {
        let mut segments: [Vec<Segment<'_>>; 2] = [Vec::new(), Vec::new()];
        let mut all: Vec<(usize, (usize, usize))> = (0..2)
            .flat_map(|g| self.groups[g].iter().map(move |&r| (g, r)))
            .collect();
        all.sort_unstable_by_key(|&(_, (first, _))| first);
        let mut rest = y;
        let mut offset = 0;
        for (g, (first, last)) in all {
            let (row0, row1) = (self.rows[first].0, self.rows[last].1);
            let (_, tail) = std::mem::take(&mut rest).split_at_mut(row0 - offset);
            let (rows, tail) = tail.split_at_mut(row1 - row0);
            segments[g].push(Segment {
                first,
                last,
                row0,
                rows,
            });
            rest = tail;
            offset = row1;
        }
        let [mut a, mut b] = segments;
        std::thread::scope(|scope| {
            let other = scope.spawn(|| job(&mut b));
            let mine = job(&mut a);
            // The job only panics on a bug; surface it on this thread then.
            let theirs = other.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
            [mine, theirs]
        })
    }
}

/// The rows of one subtree (supernodes `first..=last`), starting at row `row0`.
struct Segment<'a> {
    first: usize,
    last: usize,
    row0: usize,
    rows: &'a mut [f64],
}

/// Forward step of supernode `s` on the rows `x` (starting at `row0`): solve its diagonal block,
/// subtract its off-diagonal block from the rows below; rows outside `x` are added to `above`.
/// `scratch` is reused across supernodes, so the solve allocates once per thread.
fn forward(
    llt: SupernodalLltRef<'_, usize, f64>,
    s: usize,
    row0: usize,
    x: &mut [f64],
    above: &mut [f64],
    scratch: &mut Vec<f64>,
) {
    let node = llt.supernode(s);
    let l = node.val();
    let size = l.ncols();
    let (diag, below) = l.split_at_row(size);
    let start = node.start() - row0;
    // A zero right-hand side stays zero and updates nothing (the heat step's is zero away from the
    // sources): skip reading this block of the factor.
    if x[start..start + size].iter().all(|&v| v == 0.0) {
        return;
    }
    let mut xs = MatMut::from_column_major_slice_mut(&mut x[start..start + size], size, 1);
    solve_lower_triangular_in_place(diag, xs.as_mut(), Par::Seq);
    let pattern = node.pattern();
    scratch.clear();
    scratch.resize(pattern.len(), 0.0);
    matmul(
        MatMut::from_column_major_slice_mut(scratch, pattern.len(), 1),
        Accum::Replace,
        below,
        xs.as_ref(),
        1.0,
        Par::Seq,
    );
    for (&i, &t) in pattern.iter().zip(scratch.iter()) {
        match i.checked_sub(row0).filter(|&k| k < x.len()) {
            Some(k) => x[k] -= t,
            None => above[i] += t,
        }
    }
}

/// Backward step of supernode `s`: gather the solved rows below it (from `x` when they are its
/// own, else from `outside`), subtract, solve the transposed diagonal block.
fn backward(
    llt: SupernodalLltRef<'_, usize, f64>,
    s: usize,
    row0: usize,
    x: &mut [f64],
    outside: &[f64],
    scratch: &mut Vec<f64>,
) {
    let node = llt.supernode(s);
    let l = node.val();
    let size = l.ncols();
    let (diag, below) = l.split_at_row(size);
    let pattern = node.pattern();
    scratch.clear();
    scratch.extend(
        pattern
            .iter()
            .map(|&i| match i.checked_sub(row0).filter(|&k| k < x.len()) {
                Some(k) => x[k],
                None => outside[i],
            }),
    );
    let start = node.start() - row0;
    let mut xs = MatMut::from_column_major_slice_mut(&mut x[start..start + size], size, 1);
    matmul(
        xs.as_mut(),
        Accum::Add,
        below.transpose(),
        faer::MatRef::from_column_major_slice(scratch, pattern.len(), 1),
        -1.0,
        Par::Seq,
    );
    solve_upper_triangular_in_place(diag.transpose(), xs.as_mut(), Par::Seq);
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::sparse::{SparseColMat, Triplet};

    type Entries = Vec<Triplet<usize, usize, f64>>;

    /// `I + graph Laplacian` of a fine tube: the pattern of the heat systems, large enough to split.
    fn tube_matrix() -> (SparseColMat<usize, f64>, Entries) {
        let tube = crate::heat_method::analytic::cylinder(1.0, 3.0, 0.025).unwrap();
        let n = tube.mesh.n_vertices();
        let mut diagonal = vec![1.0; n];
        let mut entries = Vec::new();
        for &[a, b] in tube.mesh.topology().edges() {
            let w = 1.0 + 0.1 * ((a + b) % 7) as f64;
            entries.push(Triplet::new(b as usize, a as usize, -w));
            diagonal[a as usize] += w;
            diagonal[b as usize] += w;
        }
        entries.extend(diagonal.iter().enumerate().map(|(v, &d)| Triplet::new(v, v, d)));
        (SparseColMat::try_new_from_triplets(n, n, &entries).unwrap(), entries)
    }

    #[test]
    fn split_solve_matches_the_sequential_solve() {
        let (a, entries) = tube_matrix();
        let n = a.nrows();
        let symbolic = Symbolic::new(a.symbolic(), None).unwrap();
        let split = symbolic.split.as_ref().expect("a mesh this fine must split");
        let covered: usize = split.groups.iter().flatten().map(|&(f, l)| l + 1 - f).sum();
        assert_eq!(
            covered + split.top.len(),
            split.rows.len(),
            "every supernode in one part"
        );
        let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 101) as f64 - 50.0).collect();
        let solve = |symbolic: &Symbolic| {
            let mut x = b.clone();
            Factor::new(symbolic, a.as_ref()).unwrap().solve_in_place(&mut x);
            x
        };
        let (parallel, sequential) = (solve(&symbolic), solve(&symbolic.sequential()));
        let scale = sequential.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (p, q) in parallel.iter().zip(&sequential) {
            assert!((p - q).abs() <= 1e-12 * scale, "{p} vs {q}");
        }
        // And it solves the system: the residual is at rounding level.
        let mut ax = vec![0.0; n];
        for e in &entries {
            ax[e.row] += e.val * parallel[e.col];
            if e.row != e.col {
                ax[e.col] += e.val * parallel[e.row];
            }
        }
        let worst = ax.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-9 * 50.0, "residual {worst}");
        assert_eq!(parallel, solve(&symbolic), "the split solve is reproducible");
    }

    #[test]
    fn nested_dissection_order_solves_the_same_system_with_less_fill() {
        let tube = crate::heat_method::analytic::cylinder(1.0, 3.0, 0.025).unwrap();
        let (a, _) = tube_matrix();
        let n = a.nrows();
        let order = crate::heat_method::nested_dissection(tube.mesh.positions(), tube.mesh.topology().edges());
        let (amd, nd) = (
            Symbolic::new(a.symbolic(), None).unwrap(),
            Symbolic::new(a.symbolic(), Some(&order)).unwrap(),
        );
        assert!(
            nd.inner.len_val() < PARALLEL_MIN_VALUES || nd.split.is_some(),
            "the dissection tree splits for the parallel solve ({} values)",
            nd.inner.len_val()
        );
        assert!(
            nd.inner.len_val() < amd.inner.len_val(),
            "factor values: nested dissection {} vs AMD {}",
            nd.inner.len_val(),
            amd.inner.len_val()
        );
        let b: Vec<f64> = (0..n).map(|i| ((i * 37) % 101) as f64 - 50.0).collect();
        let solve = |symbolic: &Symbolic| {
            let mut x = b.clone();
            Factor::new(symbolic, a.as_ref()).unwrap().solve_in_place(&mut x);
            x
        };
        let (x, y) = (solve(&amd), solve(&nd));
        let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(x.iter().zip(&y).all(|(p, q)| (p - q).abs() <= 1e-10 * scale));
    }
}
