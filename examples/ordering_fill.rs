//! Fill and cost of faer's AMD against appg's geometric nested dissection on the heat-matrix
//! pattern of a mesh (CPU seconds of this thread; the nested dissection's order in wall seconds, as
//! it runs on two threads), with the supernode relaxation the solver uses from 100k vertices. METIS as well:
//! bench/ordering_probe (with faer's default relaxation).
//!
//! `cargo run --release --example ordering_fill -- MESH.obj`
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, CholeskySymbolicParams, SymmetricOrdering};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Par, Side};
struct Instant(f64);
impl Instant {
    fn now() -> Self {
        Instant(cpu())
    }
    fn elapsed(&self) -> Elapsed {
        Elapsed(cpu() - self.0)
    }
}
struct Elapsed(f64);
impl Elapsed {
    fn as_secs_f64(&self) -> f64 {
        self.0
    }
}
fn cpu() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

fn main() {
    let path = std::env::args().nth(1).unwrap();
    let mesh = appg::Mesh::load(&path).unwrap();
    let n = mesh.n_vertices();
    let edges = mesh.topology().edges();
    let mut diag = vec![1.0; n];
    let mut entries = Vec::new();
    for &[a, b] in edges {
        entries.push(Triplet::new(b as usize, a as usize, -1.0));
        diag[a as usize] += 1.0;
        diag[b as usize] += 1.0;
    }
    entries.extend(diag.iter().enumerate().map(|(v, &d)| Triplet::new(v, v, d)));
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &entries).unwrap();
    let t = std::time::Instant::now();
    let nd = appg::heat_method::nested_dissection(mesh.positions(), edges);
    let nd_s = t.elapsed().as_secs_f64();
    let mut nd_inv = vec![0; n];
    for (k, &v) in nd.iter().enumerate() {
        nd_inv[v] = k;
    }
    for (name, ord) in [
        ("amd", SymmetricOrdering::Amd),
        ("nd", SymmetricOrdering::Custom(PermRef::new_checked(&nd, &nd_inv, n))),
    ] {
        let t = Instant::now();
        let mut params = CholeskySymbolicParams::default();
        params.supernodal_params.relax = Some(appg::heat_method::SUPERNODE_RELAX);
        let sym = factorize_symbolic_cholesky(a.symbolic(), Side::Lower, ord, params).unwrap();
        let sym_s = t.elapsed().as_secs_f64();
        let mut values = vec![0.0; sym.len_val()];
        let t = Instant::now();
        let scratch = sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default());
        sym.factorize_numeric_llt(
            &mut values,
            a.as_ref(),
            Side::Lower,
            Default::default(),
            Par::Seq,
            MemStack::new(&mut MemBuffer::new(scratch)),
            Default::default(),
        )
        .unwrap();
        let num_s = t.elapsed().as_secs_f64();
        let mut b = vec![1.0; n];
        let t = Instant::now();
        let llt = faer::sparse::linalg::cholesky::LltRef::new(&sym, &values);
        let mut buf = MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, Par::Seq));
        llt.solve_in_place_with_conj(
            faer::Conj::No,
            faer::MatMut::from_column_major_slice_mut(&mut b, n, 1),
            Par::Seq,
            MemStack::new(&mut buf),
        );
        let solve_s = t.elapsed().as_secs_f64();
        println!("{path} n={n} {name}: order {:.3} s, symbolic {sym_s:.3} s, nnz(L) {:.2}M ({:.0} MB), numeric {num_s:.3} s, solve {solve_s:.4} s",
            match name { "amd" => sym_s, _ => nd_s }, sym.len_val() as f64 / 1e6, sym.len_val() as f64 * 8.0 / 1e6);
    }
}
