//! The strut kinds the weave makes (paper Fig. 8), plus the travel move the path adds between
//! separate parts. One list, [`Vocabulary::ALL`]: its order gives every kind its number in the
//! ABI (`APPG_STRUT_*`), the PLY `kind` property and the bindings' enums, and its names the CSV,
//! OBJ and G-code labels. A new kind is one variant here; tests check every host against this list.

use crate::options::Vocabulary;
use serde::{Deserialize, Serialize};

/// What a move of the printing path lays down.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StrutKind {
    /// Fig. 8a: zigzag between internal and external nodes of one layer.
    HorizontalZigzag,
    /// Fig. 8b: along the layer.
    Horizontal,
    /// Fig. 8c: zigzag between consecutive layers (internal-internal or external-external).
    VerticalZigzag,
    /// Fig. 8d: internal lower node to external upper node.
    InclinedZigzag,
    /// Extruder off: a move between separate parts of the path (never a lattice strut).
    Travel,
}

impl Vocabulary for StrutKind {
    const ALL: &'static [Self] = &[
        StrutKind::HorizontalZigzag,
        StrutKind::Horizontal,
        StrutKind::VerticalZigzag,
        StrutKind::InclinedZigzag,
        StrutKind::Travel,
    ];
    const WHAT: &'static str = "strut kind";
}

impl StrutKind {
    /// The snake-case name (as in JSON, CSV columns, OBJ groups and PLY comments), without the
    /// allocation of [`Vocabulary::name`].
    pub const fn name(self) -> &'static str {
        match self {
            StrutKind::HorizontalZigzag => "horizontal_zigzag",
            StrutKind::Horizontal => "horizontal",
            StrutKind::VerticalZigzag => "vertical_zigzag",
            StrutKind::InclinedZigzag => "inclined_zigzag",
            StrutKind::Travel => "travel",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_positions_and_names_are_the_json_spelling() {
        for (i, k) in StrutKind::ALL.iter().enumerate() {
            assert_eq!(k.code() as usize, i);
            assert_eq!(Vocabulary::name(*k), k.name());
        }
    }
}
