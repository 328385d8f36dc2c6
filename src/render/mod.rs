//! Pictures of the stages, as PNG and SVG from one drawing: the lattice coloured by strut angle
//! (paper Fig. 12), the skeleton graph with its joints (Fig. 5) and the layers over the field
//! (Fig. 4). A figure is a [`Picture`]: a list of 2-D items in pixel coordinates laid out in
//! orthographic views; [`Picture::write_png`] rasterises it with tiny-skia (legend text from the
//! embedded Noto Sans Mono glyphs, so no system font is needed), [`Picture::write_svg`] writes
//! the same items as SVG.

mod colour;
mod field;
mod lattice;
mod legend;
mod raster;
mod skeleton;
mod svg;
mod view;

pub use colour::Colour;
pub use field::field_picture;
pub use lattice::lattice_picture;
pub use skeleton::skeleton_picture;

use crate::error::Result;
use std::io::Write;

/// Text sizes: the two heights of the embedded bitmap font (px).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextSize {
    Small,
    Title,
}

impl TextSize {
    pub fn px(self) -> f32 {
        match self {
            TextSize::Small => 16.0,
            TextSize::Title => 24.0,
        }
    }
}

/// One drawn element, in pixels (x right, y down).
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    Line {
        points: Vec<[f32; 2]>,
        colour: Colour,
        width: f32,
        closed: bool,
    },
    Polygon {
        points: Vec<[f32; 2]>,
        fill: Colour,
    },
    Disc {
        centre: [f32; 2],
        radius: f32,
        fill: Colour,
        outline: Option<Colour>,
    },
    Rect {
        min: [f32; 2],
        size: [f32; 2],
        fill: Colour,
    },
    /// Text with its top-left corner at `at`.
    Text {
        at: [f32; 2],
        text: String,
        size: TextSize,
        colour: Colour,
    },
}

/// A figure: a white canvas and the items drawn on it in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub items: Vec<Item>,
}

impl Picture {
    pub fn new(width: u32, height: u32) -> Self {
        Picture {
            width,
            height,
            items: Vec::new(),
        }
    }

    pub fn push(&mut self, item: Item) {
        self.items.push(item);
    }

    pub fn text(&mut self, at: [f32; 2], text: impl Into<String>, size: TextSize) {
        self.push(Item::Text {
            at,
            text: text.into(),
            size,
            colour: Colour::TEXT,
        });
    }

    /// Rasterises the picture and writes it as PNG.
    pub fn write_png(&self, out: &mut dyn Write) -> Result<()> {
        raster::write_png(self, out)
    }

    /// Writes the picture as SVG.
    pub fn write_svg(&self, out: &mut dyn Write) -> Result<()> {
        svg::write_svg(self, out)
    }
}

/// Width in pixels of `text` in the embedded monospace font.
pub fn text_width(text: &str, size: TextSize) -> f32 {
    raster::glyph_width(size) as f32 * text.chars().count() as f32
}
