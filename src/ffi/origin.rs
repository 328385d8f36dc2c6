//! What a handle was built from, so that a stage refuses inputs that do not belong together
//! (a graph of one mesh with the layers of another, unadjusted layers fed to the lattice): each
//! handle gets an id, and records the ids of the handles it came from.

use super::error::{Failure, FfiResult};
use super::status::appg_status;
use nalgebra::Point3;
use std::sync::atomic::{AtomicU64, Ordering};

static NEXT: AtomicU64 = AtomicU64::new(1);

/// A handle's id and its ancestry; 0 where it has none of that kind.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Origin {
    pub id: u64,
    /// The mesh everything it holds lies on.
    pub mesh: u64,
    /// Millimetres per unit of that mesh's caller: coordinates go back to the host divided by it.
    pub mm_per_unit: f64,
    /// The layers it was built from (graph, order, lattice, path) or adjusted from (layers).
    pub layers: u64,
    /// The graph and order it was built on or adjusted along.
    pub graph: u64,
    pub order: u64,
    /// The lattice a path was sequenced from.
    pub lattice: u64,
}

fn next_id() -> u64 {
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Origin {
    /// A new mesh's origin; its coordinates came in a unit of `mm_per_unit` mm.
    pub fn mesh(mm_per_unit: f64) -> Origin {
        let id = next_id();
        Origin {
            id,
            mesh: id,
            mm_per_unit,
            ..Origin::default()
        }
    }

    /// A new handle's origin on the mesh of `parent`.
    pub fn on(parent: &Origin) -> Origin {
        Origin {
            id: next_id(),
            mesh: parent.mesh,
            mm_per_unit: parent.mm_per_unit,
            ..Origin::default()
        }
    }

    /// Coordinates (mm) in the unit of the mesh's caller.
    pub fn in_unit(&self, mut xyz: Vec<f64>) -> Vec<f64> {
        if self.mm_per_unit != 1.0 {
            xyz.iter_mut().for_each(|c| *c /= self.mm_per_unit);
        }
        xyz
    }

    /// A point (mm) in the unit of the mesh's caller.
    pub fn point_in_unit(&self, p: &Point3<f64>) -> [f64; 3] {
        (p.coords / self.mm_per_unit).into()
    }

    pub fn layers(self, layers: u64) -> Origin {
        Origin { layers, ..self }
    }

    pub fn graph(self, graph: u64) -> Origin {
        Origin { graph, ..self }
    }

    pub fn order(self, order: u64) -> Origin {
        Origin { order, ..self }
    }

    pub fn lattice(self, lattice: u64) -> Origin {
        Origin { lattice, ..self }
    }
}

/// INVALID_ARGUMENT with `message` unless `recorded == expected`.
pub(crate) fn belongs(recorded: u64, expected: u64, message: &str) -> FfiResult {
    if recorded == expected {
        Ok(())
    } else {
        Err(Failure::new(appg_status::InvalidArgument, message))
    }
}
