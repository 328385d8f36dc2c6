//! Structure: a linear frame analysis of every partially printed state of the lattice (issue 16),
//! so a lab knows the lattice stands while it is being printed.
//!
//! The struts printed so far are 3D Euler-Bernoulli beams (6 dofs per node, `frame.rs`), fixed
//! where they touch the build plate, under self-weight and an optional nozzle force at the newest
//! node (`material.rs` holds the options). A state ends after every layer, optionally after every
//! strut (`states.rs`); each is first checked for pieces without support (`connectivity.rs`). The
//! whole print is assembled once (`assembly.rs`); all states are solved by one growing block
//! Cholesky that eliminates each node once its last strut is printed (`sweep.rs`), single states
//! and the states after a failed block by faer's sparse Cholesky (`solve.rs`). The report
//! (`report.rs`) holds per layer the largest deflection against the tolerance (pb-construction's
//! 1.5 mm), the worst states and whether the print passes; `compare.rs` compares orders (DFS
//! against LFS) and searches sibling orders for a lower worst deflection. Units: mm, N, MPa.

pub mod assembly;
pub mod compare;
pub mod connectivity;
pub mod frame;
pub mod material;
pub mod report;
pub mod solve;
pub mod states;
pub mod sweep;

pub use compare::{compare_orders, suggest_sibling_order, OrderOutcome, SiblingSearch, Suggestion};
pub use material::{Material, Properties, StructureOptions};
pub use report::{LayerReport, StructureReport};
pub use states::{Analysis, Peak, State, Verdict};
