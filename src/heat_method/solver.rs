//! The heat method solver: factorise once (constructor), then solve cheaply for any source set.
//!
//! Crane, Weischedel, Wardetzky 2013 / 2017: (1) one backward-Euler heat step `(M + t L) u = u0`
//! from the sources, (2) `X = -grad u / |grad u|` per face, (3) `L phi = div X`, shifted to 0 at
//! the sources. All systems share one sparsity pattern, so one symbolic Cholesky analysis serves the
//! heat matrices and the Poisson matrix; the numeric factorisations run in parallel.

use super::cholesky::{Factor, Symbolic};
use super::gradient::FaceFrames;
use super::intrinsic_delaunay::IntrinsicTriangulation;
use super::operators::{edge_lengths, Operators, Pattern};
use super::ordering::nested_dissection;
use super::time_step::time_step;
use super::{HeatBoundary, HeatOptions};
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::monitor::{CancelToken, Monitor};
use nalgebra::Point3;

/// From this many vertices on the systems are ordered by geometric nested dissection instead of
/// AMD, and factorised supernodally (see `cholesky.rs`). `examples/ordering_fill.rs`: order and
/// symbolic analysis 3.5 ms against 6.0 ms, a factorisation 4.4 ms against 6.8 ms on the 5.4k-vertex
/// two-branch prototype; 0.093 s against 0.101 s at 50k vertices, 0.72 s against 0.91 s at 300k
/// (order, analysis and one factorisation). Below it (not measured) AMD's order costs little.
const NESTED_DISSECTION_MIN: usize = 2_000;
/// Heat below this on a vertex that is not held at 0 means the step underflowed there.
const UNDERFLOW: f64 = 1e-280;

/// A factorised heat-method solver for one mesh. Immutable after construction, so one solver
/// may serve any number of threads at once (`Send + Sync`).
#[derive(Debug)]
pub struct HeatSolver {
    positions: Vec<Point3<f64>>,
    /// The mesh's face frames: gradients of the results, for the later stages.
    frames: FaceFrames,
    /// The intrinsic Delaunay triangulation's frames, when the solve runs on it.
    intrinsic_frames: Option<FaceFrames>,
    intrinsic_flips: usize,
    /// The mesh's edges.
    edges: Vec<[u32; 2]>,
    /// The vertex pairs of the Laplacian (the mesh's edges, or the intrinsic triangulation's) and
    /// their cotan weights.
    laplacian_edges: Vec<[u32; 2]>,
    cotan_weights: Vec<f64>,
    referenced: Vec<bool>,
    /// Boundary vertices: held at 0 (or 1 when a source) by the Dirichlet heat step.
    on_boundary: Vec<bool>,
    time_step: f64,
    mean_edge_length: f64,
    options: HeatOptions,
    heat_neumann: Option<HeatSystem>,
    heat_dirichlet: Option<HeatSystem>,
    poisson: Factor,
    pinned: usize,
}

/// A factorised heat matrix.
#[derive(Debug)]
struct HeatSystem {
    llt: Factor,
}

/// The symbolic analysis of the systems' pattern, and the intrinsic triangulation with its
/// operators when the solve runs on it (its flips decide the pattern).
struct Analysis {
    intrinsic: Option<(IntrinsicTriangulation, Operators)>,
    pattern: Pattern,
    symbolic: Symbolic,
}

impl Analysis {
    fn new(mesh: &Mesh, options: &HeatOptions, monitor: &Monitor) -> Result<Analysis> {
        let n = mesh.n_vertices();
        let intrinsic = match options.intrinsic_delaunay {
            true => {
                let tri = IntrinsicTriangulation::delaunay(mesh)?;
                let ops = tri.operators(n)?;
                Some((tri, ops))
            }
            false => None,
        };
        let edges = intrinsic
            .as_ref()
            .map_or(mesh.topology().edges(), |(_, ops)| &ops.edges);
        monitor.checkpoint(1, 3)?;
        let pattern = Pattern::new(n, edges);
        let order = (n >= NESTED_DISSECTION_MIN).then(|| nested_dissection(mesh.positions(), edges));
        let symbolic = Symbolic::new(pattern.symbolic.as_ref(), order.as_deref())
            .map_err(|e| Error::SolverFailed(format!("symbolic Cholesky analysis failed: {e:?}")))?;
        monitor.checkpoint(2, 3)?;
        Ok(Analysis {
            intrinsic,
            pattern,
            symbolic,
        })
    }
}

impl HeatSolver {
    /// Builds the operators, chooses the time step and factorises the heat and Poisson systems.
    pub fn new(mesh: &Mesh, options: &HeatOptions) -> Result<HeatSolver> {
        Self::new_monitored(mesh, options, &Monitor::none())
    }

    /// [`HeatSolver::new`] reporting to and cancelled through `monitor` between its steps (the
    /// factorisations themselves cannot be interrupted).
    pub fn new_monitored(mesh: &Mesh, options: &HeatOptions, monitor: &Monitor) -> Result<HeatSolver> {
        options.validate()?;
        let n = mesh.n_vertices();
        let edges = mesh.topology().edges().to_vec();
        // The time step (shortest-path sweeps over the edges) and, on the mesh's own edges, the
        // cotan operators need neither the ordering nor each other: a second thread computes them
        // meanwhile (on the two-branch prototype the operators took 0.6 ms of the ordering's path).
        let (helper, analysis) = std::thread::scope(|s| {
            let helper = s.spawn(|| {
                let t = time_step(mesh, options.time_step_factor, &edge_lengths(mesh));
                (t, (!options.intrinsic_delaunay).then(|| Operators::new(mesh)))
            });
            let analysis = Analysis::new(mesh, options, monitor);
            (helper.join(), analysis)
        });
        let (t, mesh_ops) =
            helper.map_err(|_| Error::SolverFailed("the time-step and operators thread panicked".into()))?;
        // A degenerate triangle is the input's fault: said before anything the analysis found.
        let mesh_ops = mesh_ops.transpose()?;
        let Analysis {
            intrinsic,
            pattern,
            symbolic,
        } = analysis?;
        let (intrinsic, ops) = match intrinsic {
            Some((tri, ops)) => (Some(tri), ops),
            // The helper assembled them: it does whenever there is no intrinsic triangulation.
            None => (None, mesh_ops.map_or_else(|| Operators::new(mesh), Ok)?),
        };
        let mut referenced = vec![false; n];
        for &v in mesh.triangles().iter().flatten() {
            referenced[v as usize] = true;
        }
        let mut on_boundary = vec![false; n];
        for l in mesh.boundary_loops() {
            for &v in &l.vertices {
                on_boundary[v as usize] = true;
            }
        }
        let unreferenced: Vec<bool> = referenced.iter().map(|r| !r).collect();

        let heat_values = |dirichlet: bool| {
            let mut values = pattern.assemble(&ops.mass, &ops.cotan_weights, &ops.edges, t);
            let fixed: Vec<bool> = if dirichlet {
                (0..n).map(|v| unreferenced[v] || on_boundary[v]).collect()
            } else {
                unreferenced.clone()
            };
            pattern.fix_vertices(&mut values, &fixed, &ops.edges);
            values
        };
        let pinned = referenced.iter().position(|&r| r).unwrap_or(0);
        let mut poisson_fixed = unreferenced.clone();
        poisson_fixed[pinned] = true;
        let mut poisson_values = pattern.assemble(&vec![0.0; n], &ops.cotan_weights, &ops.edges, 1.0);
        pattern.fix_vertices(&mut poisson_values, &poisson_fixed, &ops.edges);

        let factorise = |values: &[f64], what: &str| {
            Factor::new(&symbolic, pattern.matrix(values))
                .map_err(|e| Error::SolverFailed(format!("Cholesky factorisation of the {what} failed: {e:?}")))
        };
        let heat_system = |dirichlet: bool| -> Result<HeatSystem> {
            let what = if dirichlet {
                "Dirichlet heat matrix"
            } else {
                "Neumann heat matrix"
            };
            Ok(HeatSystem {
                llt: factorise(&heat_values(dirichlet), what)?,
            })
        };
        let want_neumann = options.boundary != HeatBoundary::Dirichlet;
        let want_dirichlet = options.boundary != HeatBoundary::Neumann;
        // The (up to three) numeric factorisations are independent: run them side by side.
        let (heat_neumann, heat_dirichlet, poisson) = std::thread::scope(|s| {
            let neumann = s.spawn(|| want_neumann.then(|| heat_system(false)).transpose());
            let dirichlet = s.spawn(|| want_dirichlet.then(|| heat_system(true)).transpose());
            let poisson = factorise(&poisson_values, "Poisson matrix (cotan Laplacian)");
            let join = |h: std::thread::ScopedJoinHandle<'_, Result<Option<HeatSystem>>>| {
                h.join()
                    .unwrap_or_else(|_| Err(Error::SolverFailed("a factorisation thread panicked".into())))
            };
            (join(neumann), join(dirichlet), poisson)
        });
        Ok(HeatSolver {
            positions: mesh.positions().to_vec(),
            // After the factorisations, whose scratch is freed by now: the frames are as large
            // (216 MB at 1.17M vertices) and would add to the peak.
            frames: FaceFrames::new(mesh.positions(), mesh.triangles()),
            intrinsic_frames: intrinsic
                .as_ref()
                .map(|tri| FaceFrames::from_layouts(tri.triangles(), tri.layouts(), n)),
            intrinsic_flips: intrinsic.as_ref().map_or(0, IntrinsicTriangulation::flips),
            edges,
            laplacian_edges: ops.edges,
            cotan_weights: ops.cotan_weights,
            referenced,
            on_boundary,
            time_step: t,
            mean_edge_length: mesh.mean_edge_length(),
            options: options.clone(),
            heat_neumann: heat_neumann?,
            heat_dirichlet: heat_dirichlet?,
            poisson: poisson?,
            pinned,
        })
    }

    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// The heat-step time actually used (see [`super::time_step`]).
    pub fn time_step(&self) -> f64 {
        self.time_step
    }

    pub fn options(&self) -> &HeatOptions {
        &self.options
    }

    /// Edge flips of the intrinsic Delaunay triangulation (0 without it).
    pub fn intrinsic_flips(&self) -> usize {
        self.intrinsic_flips
    }

    /// Unique edges `[a, b]`, `a < b` (the mesh's).
    pub(super) fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// Whether each vertex lies on a boundary loop.
    pub(super) fn on_boundary(&self) -> &[bool] {
        &self.on_boundary
    }

    pub(super) fn positions(&self) -> &[Point3<f64>] {
        &self.positions
    }

    pub(super) fn frames(&self) -> &FaceFrames {
        &self.frames
    }

    /// Geodesic distance (mm) from the vertex set `sources` to every vertex; exactly 0 on the
    /// sources (and on vertices no face uses).
    pub fn distance(&self, sources: &[u32]) -> Result<Vec<f64>> {
        let is_source = self.source_mask(sources)?;
        let u = self.heat(&is_source)?;
        let frames = self.intrinsic_frames.as_ref().unwrap_or(&self.frames);
        let mut b = frames.integrated_divergence(|t| frames.unit_descent(t, &u));
        b[self.pinned] = 0.0;
        for (v, bv) in b.iter_mut().enumerate() {
            if !self.referenced[v] {
                *bv = 0.0;
            }
        }
        self.poisson.solve_in_place(&mut b);
        let phi = b;
        let (sum, count) = sources
            .iter()
            .fold((0.0, 0usize), |(s, c), &v| (s + phi[v as usize], c + 1));
        let shift = sum / count as f64;
        let mut d: Vec<f64> = phi.iter().map(|&p| (p - shift).max(0.0)).collect();
        for (v, dv) in d.iter_mut().enumerate() {
            if is_source[v] || !self.referenced[v] {
                *dv = 0.0;
            }
        }
        if let Some(v) = d.iter().position(|x| !x.is_finite()) {
            return Err(Error::SolverFailed(format!(
                "the Poisson step gave a non-finite distance at vertex {v}"
            )));
        }
        Ok(d)
    }

    /// [`HeatSolver::distance`] for several source sets, solved on parallel threads.
    pub fn distances(&self, source_sets: &[&[u32]]) -> Result<Vec<Vec<f64>>> {
        self.distances_cancellable(source_sets, None)
    }

    /// [`HeatSolver::distances`] that checks `cancel` before each solve.
    pub fn distances_cancellable(&self, source_sets: &[&[u32]], cancel: Option<&CancelToken>) -> Result<Vec<Vec<f64>>> {
        let threads = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .clamp(1, source_sets.len().max(1));
        let mut results: Vec<Option<Result<Vec<f64>>>> = (0..source_sets.len()).map(|_| None).collect();
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..threads)
                .map(|k| {
                    s.spawn(move || {
                        (k..source_sets.len())
                            .step_by(threads)
                            .map(|i| match cancel.is_some_and(CancelToken::is_cancelled) {
                                true => (i, Err(Error::Cancelled)),
                                false => (i, self.distance(source_sets[i])),
                            })
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            for h in handles {
                let solved = h
                    .join()
                    .unwrap_or_else(|_| vec![(usize::MAX, Err(Error::SolverFailed("a solve thread panicked".into())))]);
                for (i, r) in solved {
                    match results.get_mut(i) {
                        Some(slot) => *slot = Some(r),
                        None => results.push(Some(r)),
                    }
                }
            }
        });
        results
            .into_iter()
            .map(|r| r.unwrap_or_else(|| Err(Error::SolverFailed("a source set was not solved".into()))))
            .collect()
    }

    fn source_mask(&self, sources: &[u32]) -> Result<Vec<bool>> {
        if sources.is_empty() {
            return Err(Error::InvalidArgument("the source vertex set is empty".into()));
        }
        let mut mask = vec![false; self.n_vertices()];
        for &v in sources {
            match self.referenced.get(v as usize) {
                None => {
                    return Err(Error::InvalidArgument(format!(
                        "source vertex {v} does not exist: the mesh has {} vertices",
                        self.n_vertices()
                    )))
                }
                Some(false) => {
                    return Err(Error::InvalidArgument(format!(
                        "source vertex {v} is used by no face, so no distance can flow from it"
                    )))
                }
                Some(true) => mask[v as usize] = true,
            }
        }
        if mask.iter().zip(&self.referenced).all(|(s, r)| *s || !r) {
            return Err(Error::InvalidArgument(
                "every vertex is a source: there is no distance to compute".into(),
            ));
        }
        Ok(mask)
    }

    /// The initial heat `u0`: a delta on the source curve (half the length of the source edges at
    /// each vertex; `h` for an isolated source vertex), so a source loop heats up evenly however
    /// irregular the triangles next to it. Scaled by `sqrt t` (by `2 sqrt t` inside the surface, where
    /// heat flows both ways) so a source reaches `u ~ 1`, like a held boundary source.
    fn initial_heat(&self, is_source: &[bool]) -> Vec<f64> {
        let p = &self.positions;
        let mut u0 = vec![0.0; self.n_vertices()];
        for &[a, b] in &self.edges {
            let (a, b) = (a as usize, b as usize);
            if is_source[a] && is_source[b] {
                let len = (p[a] - p[b]).norm();
                u0[a] += 0.5 * len;
                u0[b] += 0.5 * len;
            }
        }
        let h = self.mean_edge_length;
        let root_t = self.time_step.sqrt();
        for (v, x) in u0.iter_mut().enumerate() {
            if is_source[v] {
                let isolated = if *x > 0.0 { *x } else { h };
                *x = isolated * root_t * if self.on_boundary[v] { 1.0 } else { 2.0 };
            }
        }
        u0
    }

    /// The heat step with the configured boundary condition, each part scaled to peak 1.
    fn heat(&self, is_source: &[bool]) -> Result<Vec<f64>> {
        let u0 = self.initial_heat(is_source);
        let neumann = self.heat_neumann.as_ref().map(|h| self.heat_neumann_step(h, &u0));
        let dirichlet = self
            .heat_dirichlet
            .as_ref()
            .map(|h| self.heat_dirichlet_step(h, is_source, &u0));
        let u = match (neumann, dirichlet) {
            (Some(a), None) | (None, Some(a)) => a,
            (Some(a), Some(b)) => {
                let (ma, mb) = (peak(&a), peak(&b));
                a.iter().zip(&b).map(|(x, y)| x / ma + y / mb).collect()
            }
            (None, None) => return Err(Error::SolverFailed("no heat system was factorised".into())),
        };
        let held = |v: usize| !self.referenced[v] || (self.heat_neumann.is_none() && self.on_boundary[v]);
        if let Some(v) = (0..u.len()).find(|&v| !held(v) && (!u[v].is_finite() || u[v].abs() < UNDERFLOW)) {
            return Err(Error::SolverFailed(format!(
                "the heat step underflowed at vertex {v} (heat {:e}; time step {:e}): raise time_step_factor",
                u[v], self.time_step
            )));
        }
        Ok(u)
    }

    /// Neumann (natural) boundary: heat leaves through no boundary, isolines meet it at right angles.
    fn heat_neumann_step(&self, h: &HeatSystem, u0: &[f64]) -> Vec<f64> {
        let mut u = u0.to_vec();
        h.llt.solve_in_place(&mut u);
        u
    }

    /// Dirichlet boundary: every boundary vertex is held at 0, except boundary sources, held at 1;
    /// interior sources get a unit pulse. The boundary loops become isolines of the heat.
    fn heat_dirichlet_step(&self, h: &HeatSystem, is_source: &[bool], u0: &[f64]) -> Vec<f64> {
        let n = self.n_vertices();
        let mut rhs: Vec<f64> = (0..n)
            .map(|v| match (is_source[v], self.on_boundary[v]) {
                (true, true) => 1.0,
                (false, true) => 0.0,
                _ => u0[v],
            })
            .collect();
        // Move the held value 1 of boundary sources to the right-hand side of their free neighbours.
        for (e, &[a, b]) in self.laplacian_edges.iter().enumerate() {
            let coupling = self.time_step * self.cotan_weights[e];
            for (held, free) in [(a, b), (b, a)] {
                let (held, free) = (held as usize, free as usize);
                if is_source[held] && self.on_boundary[held] && !self.on_boundary[free] && self.referenced[free] {
                    rhs[free] += coupling;
                }
            }
        }
        h.llt.solve_in_place(&mut rhs);
        rhs
    }
}

fn peak(u: &[f64]) -> f64 {
    u.iter().fold(f64::MIN_POSITIVE, |m, x| m.max(*x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heat_method::analytic::{self, mean_relative_error, Analytic};

    fn error_of(a: &Analytic, options: &HeatOptions) -> f64 {
        let solver = HeatSolver::new(&a.mesh, options).unwrap();
        let d = solver.distance(&a.source).unwrap();
        mean_relative_error(&d, &a.exact)
    }

    /// h / R = 0.05 is the middle resolution.
    fn surfaces(h: f64) -> Vec<(&'static str, Analytic)> {
        vec![
            ("cylinder", analytic::cylinder(1.0, 2.0, h).unwrap()),
            ("cone frustum", analytic::cone_frustum(1.0, 0.5, 1.5, h).unwrap()),
            ("spherical cap", analytic::spherical_cap(1.0, 1.4, h).unwrap()),
            ("flat annulus", analytic::annulus(1.0, 0.3, h).unwrap()),
        ]
    }

    #[test]
    fn analytic_distances_within_half_a_percent_and_converging() {
        let options = HeatOptions::default();
        let resolutions = [0.1, 0.05, 0.025];
        let errors: Vec<Vec<f64>> = resolutions
            .iter()
            .map(|&h| surfaces(h).iter().map(|(_, a)| error_of(a, &options)).collect())
            .collect();
        for (k, (name, _)) in surfaces(0.2).iter().enumerate() {
            let e: Vec<f64> = errors.iter().map(|row| row[k]).collect();
            println!(
                "{name}: mean relative error {:.4}% / {:.4}% / {:.4}%",
                100.0 * e[0],
                100.0 * e[1],
                100.0 * e[2]
            );
            assert!(e[1] <= 0.005, "{name} at h/R = 0.05: {:.4}%", 100.0 * e[1]);
            assert!(e[2] < e[1] && e[1] < e[0], "{name} does not converge: {e:?}");
        }
    }

    #[test]
    fn distance_scales_with_the_mesh_without_regularisation_bias() {
        // A Poisson system regularised with `+ eps I` would bias the result by an amount that does
        // not scale with the mesh; the pinned system is exactly scale invariant.
        let a = analytic::cone_frustum(1.0, 0.6, 1.2, 0.1).unwrap();
        let d = HeatSolver::new(&a.mesh, &HeatOptions::default())
            .unwrap()
            .distance(&a.source)
            .unwrap();
        for scale in [1e-3, 1e3] {
            let scaled: Vec<_> = a.mesh.positions().iter().map(|p| p * scale).collect();
            let mesh = Mesh::from_triangles(scaled, a.mesh.triangles()).unwrap();
            let ds = HeatSolver::new(&mesh, &HeatOptions::default())
                .unwrap()
                .distance(&a.source)
                .unwrap();
            for (x, y) in d.iter().zip(&ds) {
                assert!((x * scale - y).abs() <= 1e-9 * scale, "scale {scale}: {x} vs {y}");
            }
        }
    }

    #[test]
    fn long_tube_raises_the_time_step_instead_of_underflowing() {
        // 1800 edges from end to end: with t = m h^2 the heat would fall below exp(-900) = 0.
        let a = analytic::cylinder(0.1, 40.0, 0.025).unwrap();
        let options = HeatOptions::default();
        let solver = HeatSolver::new(&a.mesh, &options).unwrap();
        let h = a.mesh.mean_edge_length();
        assert!(solver.time_step() > 1.5 * options.time_step_factor * h * h);
        let d = solver.distance(&a.source).unwrap();
        let top: Vec<usize> = (0..d.len()).filter(|&v| a.exact[v] > 39.0).collect();
        let worst = top
            .iter()
            .map(|&v| (d[v] - a.exact[v]).abs() / a.exact[v])
            .fold(0.0, f64::max);
        assert!(worst < 0.005, "far end off by {:.3}%", 100.0 * worst);
    }

    #[test]
    fn every_boundary_condition_is_accurate_on_a_straight_tube() {
        let a = analytic::cylinder(1.0, 2.0, 0.05).unwrap();
        for boundary in [HeatBoundary::Neumann, HeatBoundary::Dirichlet, HeatBoundary::Average] {
            let e = error_of(
                &a,
                &HeatOptions {
                    boundary,
                    ..HeatOptions::default()
                },
            );
            assert!(e < 0.001, "{boundary:?}: {:.4}%", 100.0 * e);
        }
    }

    #[test]
    fn average_boundary_condition_beats_both_on_an_oblique_end() {
        let a = analytic::oblique_cylinder(1.0, 2.0, 0.8, 0.05).unwrap();
        let err = |boundary| {
            error_of(
                &a,
                &HeatOptions {
                    boundary,
                    ..HeatOptions::default()
                },
            )
        };
        let (n, d, avg) = (
            err(HeatBoundary::Neumann),
            err(HeatBoundary::Dirichlet),
            err(HeatBoundary::Average),
        );
        assert!(avg < 0.5 * n.min(d), "average {avg}, neumann {n}, dirichlet {d}");
        assert!(avg < 0.006, "average {avg}");
    }

    #[test]
    fn intrinsic_delaunay_repairs_a_sliver_triangulation() {
        let intrinsic = HeatOptions {
            intrinsic_delaunay: true,
            ..HeatOptions::default()
        };
        // Obtuse slivers (shear 2.5): the mesh's Laplacian fails outright and does not converge; the
        // intrinsic Delaunay one is accurate and converges like a good mesh.
        let mut errors = Vec::new();
        for h in [0.04, 0.02, 0.01] {
            let a = analytic::sheared_sheet(1.0, 1.0, h, 2.5).unwrap();
            let (own, flipped) = (error_of(&a, &HeatOptions::default()), error_of(&a, &intrinsic));
            println!("h {h}: mesh {:.2}%, intrinsic {:.2}%", 100.0 * own, 100.0 * flipped);
            assert!(own > 0.3, "the sliver mesh was expected to fail: {:.2}%", 100.0 * own);
            assert!(flipped < 0.03, "intrinsic Delaunay at h = {h}: {:.2}%", 100.0 * flipped);
            errors.push(flipped);
        }
        assert!(errors[2] < errors[1] && errors[1] < errors[0], "{errors:?}");
        // On good meshes it changes little.
        for (name, a) in surfaces(0.05) {
            let (own, flipped) = (error_of(&a, &HeatOptions::default()), error_of(&a, &intrinsic));
            assert!(
                flipped < 0.005 && (flipped - own).abs() < 0.0005,
                "{name}: {own} vs {flipped}"
            );
        }
    }

    #[test]
    fn solver_is_shared_across_threads_with_identical_results() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<HeatSolver>();
        let a = analytic::spherical_cap(1.0, 1.2, 0.08).unwrap();
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        let sets: Vec<Vec<u32>> = vec![a.source.clone(), vec![0], vec![5, 17, 40]];
        let serial: Vec<Vec<f64>> = sets.iter().map(|s| solver.distance(s).unwrap()).collect();
        std::thread::scope(|scope| {
            let handles: Vec<_> = (0..6)
                .map(|k| {
                    let (solver, sets) = (&solver, &sets);
                    scope.spawn(move || (k % 3, solver.distance(&sets[k % 3]).unwrap()))
                })
                .collect();
            for h in handles {
                let (k, d) = h.join().unwrap();
                assert_eq!(d, serial[k], "thread result differs for source set {k}");
            }
        });
        let refs: Vec<&[u32]> = sets.iter().map(|s| s.as_slice()).collect();
        assert_eq!(solver.distances(&refs).unwrap(), serial);
    }

    #[test]
    fn point_source_on_a_flat_disk_gives_euclidean_distance() {
        let a = analytic::annulus(1.0, 0.0, 0.04).unwrap();
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        let p = a.mesh.positions();
        let src = (0..p.len())
            .min_by(|&i, &j| (p[i].x - 0.3).hypot(p[i].y).total_cmp(&(p[j].x - 0.3).hypot(p[j].y)))
            .unwrap();
        let d = solver.distance(&[src as u32]).unwrap();
        let exact: Vec<f64> = p.iter().map(|q| (q - p[src]).norm()).collect();
        let e = mean_relative_error(&d, &exact);
        assert!(e < 0.03, "{:.3}%", 100.0 * e);
    }

    #[test]
    fn bad_sources_and_options_are_errors() {
        let a = analytic::cylinder(1.0, 1.0, 0.2).unwrap();
        let solver = HeatSolver::new(&a.mesh, &HeatOptions::default()).unwrap();
        let n = a.mesh.n_vertices() as u32;
        assert!(matches!(solver.distance(&[]), Err(Error::InvalidArgument(_))));
        let err = solver.distance(&[0, n]).unwrap_err().to_string();
        assert!(err.contains(&format!("source vertex {n} does not exist")), "{err}");
        let all: Vec<u32> = (0..n).collect();
        assert!(matches!(solver.distance(&all), Err(Error::InvalidArgument(_))));
        for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let options = HeatOptions {
                time_step_factor: m,
                ..HeatOptions::default()
            };
            assert!(matches!(
                HeatSolver::new(&a.mesh, &options),
                Err(Error::InvalidArgument(_))
            ));
        }
    }
}
