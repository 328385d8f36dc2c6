//! HeatMethod (paper 3.1): geodesic distance from the source loop by Crane's heat method, and the
//! layer fields the slicer cuts into printing layers.
//!
//! [`HeatSolver::new`] factorises once; [`HeatSolver::distance`] and [`HeatSolver::layer_field`]
//! then cost two triangular solves per source set. See `solver.rs` for the steps, `time_step.rs`
//! for the choice of `t`, `layer_field.rs` for the equalised field's construction.

pub mod analytic;
mod cholesky;
mod gradient;
mod intrinsic_delaunay;
mod layer_field;
mod operators;
mod ordering;
mod solver;
mod time_step;

pub use cholesky::SUPERNODE_RELAX;
pub use gradient::scaled_unit;
pub use layer_field::{FieldKind, FieldOptions, LayerField, LayerSpacing};
pub use ordering::nested_dissection;
pub use solver::HeatSolver;
pub use time_step::MAX_DECAY;

use crate::error::Result;
use crate::mesh::Mesh;
use crate::options::Vocabulary;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Boundary condition of the heat step (the Poisson step is always natural, pinned at one vertex).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum HeatBoundary {
    /// No heat flux through the boundary: isolines meet every boundary loop at right angles.
    /// Exact distances on straight tube ends; bends isolines near oblique ends. The default: the
    /// most accurate on the prototypes (ends cut square to the branch) and the cheapest (one heat
    /// factorisation).
    #[default]
    Neumann,
    /// Every boundary loop held at 0 (boundary sources at 1): each sink loop is an isoline of the
    /// heat, so the distance's isolines run parallel to the sinks near them.
    Dirichlet,
    /// The mean of the two (Crane et al. 2013, section 3.2): their boundary errors largely cancel.
    /// Use it for tube ends cut obliquely (at m = 2 on an obliquely cut cylinder: 0.51% mean error
    /// against 2.3% for Neumann and 2.9% for Dirichlet). Costs a second heat factorisation.
    Average,
}

/// Options of [`HeatSolver::new`] (in JSON, fields missing take their defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeatOptions {
    /// `m` in `t = m h^2` (h: mean edge length). The solver raises `t` further when the heat would
    /// underflow across the mesh (see [`MAX_DECAY`]). Default 2, measured against exact polyhedral
    /// geodesics (MMP) on the two-branch prototype: mean error 0.74 / 0.37 / 0.33 / 0.39 / 0.48% for
    /// m = 0.5 / 1 / 2 / 4 / 8 at 4.6k vertices, 0.71 / 0.34 / 0.27 / 0.31 / 0.39% at 8.8k; the best
    /// m grows slowly under refinement (larger t smooths the direction noise of the triangulation).
    pub time_step_factor: f64,
    pub boundary: HeatBoundary,
    /// Solve on the intrinsic Delaunay triangulation of the mesh (edge flips on edge lengths; the
    /// surface and its vertices stay as they are) instead of the mesh's own triangles. For meshes
    /// with obtuse or sliver triangles (CAD tessellations, sheared grids), where the cotan weights
    /// turn negative; see `intrinsic_delaunay.rs` for the measured effect. Off by default: on the
    /// remeshed prototypes it flips few edges and changes little.
    pub intrinsic_delaunay: bool,
}

impl HeatOptions {
    /// Refuses values no solver could use, naming the field.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_positive("time_step_factor", self.time_step_factor)
    }
}

impl Vocabulary for HeatBoundary {
    const ALL: &'static [Self] = &[HeatBoundary::Neumann, HeatBoundary::Dirichlet, HeatBoundary::Average];
    const WHAT: &'static str = "heat boundary condition";
}

impl Default for HeatOptions {
    fn default() -> Self {
        HeatOptions {
            time_step_factor: 2.0,
            boundary: HeatBoundary::default(),
            intrinsic_delaunay: false,
        }
    }
}

/// A distance solve with its precompute and solve wall times (for `appg distance`).
#[derive(Debug, Clone, Serialize)]
pub struct TimedDistance {
    pub distance: Vec<f64>,
    pub precompute_s: f64,
    pub solve_s: f64,
    /// The heat-step time used.
    pub time_step: f64,
    /// Edge flips of the intrinsic Delaunay triangulation (0 without it).
    pub intrinsic_flips: usize,
}

/// Builds a solver and solves once, timing both phases.
pub fn timed_distance(mesh: &Mesh, sources: &[u32], options: &HeatOptions) -> Result<TimedDistance> {
    let start = Instant::now();
    let solver = HeatSolver::new(mesh, options)?;
    let precompute_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let distance = solver.distance(sources)?;
    let solve_s = start.elapsed().as_secs_f64();
    Ok(TimedDistance {
        distance,
        precompute_s,
        solve_s,
        time_step: solver.time_step(),
        intrinsic_flips: solver.intrinsic_flips(),
    })
}
