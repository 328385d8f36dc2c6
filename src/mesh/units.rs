//! The caller's length unit and the options of mesh construction.
//!
//! appg works in millimetres: every length option (layer interval, node interval, offset, strut
//! range, ...) and every measurement it reports is in mm, since those are the printer's and the
//! robot's numbers. A mesh drawn in another unit (a Rhino document in metres) is converted once,
//! as it is built; hosts convert the coordinates they get back with [`LengthUnit::mm_per_unit`].

use crate::error::{Error, Result};
use crate::options::Vocabulary;
use serde::{Deserialize, Serialize};

/// The unit of a mesh's coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LengthUnit {
    #[default]
    Millimetre,
    Centimetre,
    Metre,
    Inch,
    Foot,
}

impl Vocabulary for LengthUnit {
    const ALL: &'static [Self] = &[
        LengthUnit::Millimetre,
        LengthUnit::Centimetre,
        LengthUnit::Metre,
        LengthUnit::Inch,
        LengthUnit::Foot,
    ];
    const WHAT: &'static str = "length unit";
}

impl LengthUnit {
    /// Millimetres in one unit (the inch and the foot are the international ones, exact).
    pub const fn mm_per_unit(self) -> f64 {
        match self {
            LengthUnit::Millimetre => 1.0,
            LengthUnit::Centimetre => 10.0,
            LengthUnit::Metre => 1000.0,
            LengthUnit::Inch => 25.4,
            LengthUnit::Foot => 304.8,
        }
    }
}

/// Options of mesh construction (in JSON, fields missing take their defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct MeshOptions {
    /// The unit of the given coordinates; the mesh is converted to mm once.
    pub unit: LengthUnit,
    /// Merge vertices closer than this (in `unit`) before building: Rhino meshes often carry
    /// unwelded seams (coincident vertices), which would split the tube. 0: no weld (coincident
    /// boundary vertices are then reported in the mesh's warnings).
    pub weld_tolerance: f64,
}

impl MeshOptions {
    /// Refuses values no mesh could be built with, naming the field.
    pub fn validate(&self) -> Result<()> {
        if !(self.weld_tolerance.is_finite() && self.weld_tolerance >= 0.0) {
            return Err(Error::InvalidArgument(format!(
                "weld_tolerance must be a finite number >= 0, got {}",
                self.weld_tolerance
            )));
        }
        Ok(())
    }
}
