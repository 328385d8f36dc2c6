//! appg: automated printing path generation for robotic spatial printing of branching tube
//! meshes, after Shi et al. 2022. One module per stage of the paper's workflow.
#![deny(unsafe_code)]

pub mod error;
pub mod mesh;

pub use error::{Error, Result};
pub use mesh::Mesh;
