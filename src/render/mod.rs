//! Pictures of the stages, as PNG and SVG from one drawing: the lattice coloured by strut angle
//! (paper Fig. 12), the skeleton graph with its joints (Fig. 5), the layers over the field
//! (Fig. 4), and for the checks the robot's joint trajectories and the worst printed state
//! coloured by displacement with the per-layer deflection plot. A figure is a [`Picture`]: a list of 2-D items in pixel coordinates laid out in
//! orthographic views; [`Picture::write_png`] rasterises it with tiny-skia (legend text from the
//! embedded Noto Sans Mono glyphs, so no system font is needed), [`Picture::write_svg`] writes
//! the same items as SVG.
//!
//! Every picture is bounded by what a person can see, whatever the mesh or lattice size: meshes
//! are drawn as a depth-buffered raster at the picture's resolution ([`depth_raster`]), curves are
//! thinned to about a pixel between points, and the vector elements of the panels are kept under
//! [`VECTOR_BUDGET`] bytes of SVG, beyond which the panels are drawn into one image
//! ([`Picture::bound_vectors`]). A picture's SVG is therefore at most the budget (4 MB) plus its
//! images (at most the panel area, 1460 x 690 RGBA pixels = 4.0 MB before PNG compression,
//! 5.4 MB in base64) plus the legend (a few kB): under 10 MB. Its PNG is at most the canvas,
//! 1500 x 900 RGBA (5.4 MB uncompressed).

mod cell;
mod colour;
mod depth_raster;
mod field;
mod lattice;
mod legend;
mod raster;
mod robot;
mod skeleton;
mod structure;
mod svg;
mod view;

pub use cell::cell_picture;
pub use colour::Colour;
pub use depth_raster::DepthRaster;
pub use field::field_picture;
pub use lattice::lattice_picture;
pub use robot::robot_picture;
pub use skeleton::skeleton_picture;
pub use structure::structure_picture;

use crate::error::Result;
use std::io::Write;
use std::ops::Range;

/// Most SVG bytes the vector elements of a picture's panels may take; past it they are drawn
/// into one image instead. 4 MB is about 28k struts (the two-branch prototype's lattice, 3 views
/// of 8k moves, takes 1.4 MB) or 300k curve points: more than a person can tell apart on a
/// 1500 x 900 canvas, and a file any SVG viewer opens at once.
pub const VECTOR_BUDGET: usize = 4_000_000;
/// Least distance (px) between the kept points of a drawn curve.
pub const CURVE_SPACING: f32 = 1.0;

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
    /// Pixels with their top-left corner at `min`: straight (not premultiplied) RGBA rows,
    /// transparent where alpha is 0.
    Image {
        min: [f32; 2],
        width: u32,
        height: u32,
        rgba: Vec<u8>,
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

    /// Keeps the SVG of `items[range]` (the panels) within [`VECTOR_BUDGET`]: when their vector
    /// elements (images not counted) take more, they are replaced by one image of `frame`
    /// (x, y, width, height) drawn exactly as the PNG draws them.
    pub fn bound_vectors(&mut self, range: Range<usize>, frame: [f32; 4]) -> Result<()> {
        let vector_bytes: usize = self.items[range.clone()]
            .iter()
            .filter(|i| !matches!(i, Item::Image { .. }))
            .map(svg::element_len)
            .sum();
        if vector_bytes > VECTOR_BUDGET {
            let image = raster::image_of(&self.items[range.clone()], frame)?;
            self.items.splice(range, std::iter::once(image));
        }
        Ok(())
    }
}

/// The points of a curve (in pixels) with each kept point at least [`CURVE_SPACING`] from the
/// last kept one; the last point is always kept, so the curve keeps its ends.
pub fn thinned(points: impl IntoIterator<Item = [f32; 2]>) -> Vec<[f32; 2]> {
    let mut out: Vec<[f32; 2]> = Vec::new();
    let mut last = None;
    for p in points {
        match out.last() {
            Some(q) if (p[0] - q[0]).hypot(p[1] - q[1]) < CURVE_SPACING => last = Some(p),
            _ => {
                out.push(p);
                last = None;
            }
        }
    }
    out.extend(last);
    out
}

/// Width in pixels of `text` in the embedded monospace font.
pub fn text_width(text: &str, size: TextSize) -> f32 {
    raster::glyph_width(size) as f32 * text.chars().count() as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinned_curves_keep_their_ends_and_a_pixel_between_points() {
        let dense: Vec<[f32; 2]> = (0..=1000).map(|i| [i as f32 * 0.01, 0.0]).collect();
        let t = thinned(dense.iter().copied());
        assert_eq!((t[0], *t.last().unwrap()), ([0.0, 0.0], [10.0, 0.0]));
        assert!(t.len() == 11 || t.len() == 12, "{}", t.len());
        assert!(t.windows(2).rev().skip(1).all(|w| w[1][0] - w[0][0] >= CURVE_SPACING));
        assert_eq!(thinned([[1.0, 1.0]]), vec![[1.0, 1.0]]);
    }

    #[test]
    fn too_many_vectors_become_one_image() {
        let mut p = Picture::new(200, 100);
        p.text([0.0, 0.0], "title", TextSize::Small);
        let line = |i: usize| Item::Line {
            points: vec![[10.0, i as f32 % 80.0], [190.0, 80.0 - i as f32 % 80.0]],
            colour: Colour::FLAT,
            width: 1.0,
            closed: false,
        };
        p.items.extend((0..100).map(line));
        p.bound_vectors(1..101, [0.0, 10.0, 200.0, 90.0]).unwrap();
        assert_eq!(p.items.len(), 101, "a hundred lines are well within the budget");
        p.items.extend((0..40_000).map(line));
        let n = p.items.len();
        p.bound_vectors(1..n, [0.0, 10.0, 200.0, 90.0]).unwrap();
        assert_eq!(p.items.len(), 2);
        let Item::Image {
            width, height, rgba, ..
        } = &p.items[1]
        else {
            panic!("expected an image, got {:?}", p.items[1]);
        };
        assert_eq!((*width, *height, rgba.len()), (200, 90, 200 * 90 * 4));
        assert!(
            rgba.chunks(4).any(|c| c[0] > 150 && c[3] > 0),
            "the red lines are in it"
        );
        let (mut png, mut svg) = (Vec::new(), Vec::new());
        p.write_png(&mut png).unwrap();
        p.write_svg(&mut svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        assert!(
            svg.contains("<image x=\"0.0\" y=\"10.0\" width=\"200\" height=\"90\" href=\"data:image/png;base64,iVBOR")
        );
    }
}
