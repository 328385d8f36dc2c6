//! The heat method's flags, shared by `run`, `topology` and `distance`.

use appg::heat_method::{HeatBoundary, HeatOptions};
use clap::{Args, ValueEnum};

/// The heat method's options, for every command that runs it.
#[derive(Args)]
pub struct HeatArgs {
    /// `m` in the heat time step `t = m h^2` (h: mean edge length).
    #[arg(long, default_value_t = HeatOptions::default().time_step_factor)]
    time_step_factor: f64,
    /// Boundary condition of the heat step (default: the library's, neumann).
    #[arg(long, value_enum)]
    heat_boundary: Option<BoundaryArg>,
    /// Solve on the intrinsic Delaunay triangulation (for meshes with obtuse or sliver triangles).
    #[arg(long)]
    intrinsic_delaunay: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum BoundaryArg {
    Neumann,
    Dirichlet,
    Average,
}

impl HeatArgs {
    pub fn options(&self) -> HeatOptions {
        HeatOptions {
            time_step_factor: self.time_step_factor,
            boundary: match self.heat_boundary {
                None => HeatOptions::default().boundary,
                Some(BoundaryArg::Neumann) => HeatBoundary::Neumann,
                Some(BoundaryArg::Dirichlet) => HeatBoundary::Dirichlet,
                Some(BoundaryArg::Average) => HeatBoundary::Average,
            },
            intrinsic_delaunay: self.intrinsic_delaunay,
        }
    }
}
