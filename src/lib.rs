//! appg: automated printing path generation for robotic spatial printing of branching tube
//! meshes, after Shi et al. 2022. One module per stage of the paper's workflow:
//! mesh -> heat_method -> slicing -> graph_gen -> dfs -> curve_adjust -> lattice -> path.
#![deny(unsafe_code)]

pub mod curve_adjust;
pub mod dfs;
pub mod error;
pub mod export;
// The C ABI: the only module allowed to use unsafe code.
#[allow(unsafe_code)]
mod ffi;
pub mod graph_gen;
pub mod heat_method;
pub mod lattice;
pub mod mesh;
pub mod monitor;
pub mod options;
pub mod path;
pub mod pipeline;
pub mod prototype;
pub mod render;
pub mod robot;
pub mod slicing;
pub mod structure;

pub use error::{Error, Result};
pub use ffi::allocator::keep_freed_memory;
pub use mesh::Mesh;
