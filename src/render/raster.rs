//! PNG output: tiny-skia draws the shapes anti-aliased; text is blended from the pre-rasterised
//! Noto Sans Mono glyphs of `noto-sans-mono-bitmap`, so it renders identically with no font
//! installed.

use super::{Colour, Item, Picture, TextSize};
use crate::error::{Error, Result};
use noto_sans_mono_bitmap::{get_raster, get_raster_width, FontWeight, RasterHeight};
use std::io::Write;
use tiny_skia::{
    ColorU8, FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, PixmapPaint, PremultipliedColorU8, Rect, Stroke,
    Transform,
};

fn height(size: TextSize) -> RasterHeight {
    match size {
        TextSize::Small => RasterHeight::Size16,
        TextSize::Title => RasterHeight::Size24,
    }
}

/// Advance width of one glyph (px).
pub fn glyph_width(size: TextSize) -> usize {
    get_raster_width(FontWeight::Regular, height(size))
}

fn paint(c: Colour) -> Paint<'static> {
    let mut p = Paint::default();
    p.set_color_rgba8(c.r, c.g, c.b, c.a);
    p.anti_alias = true;
    p
}

fn polyline(points: &[[f32; 2]], closed: bool) -> Option<tiny_skia::Path> {
    let (first, rest) = points.split_first()?;
    let mut pb = PathBuilder::new();
    pb.move_to(first[0], first[1]);
    for p in rest {
        pb.line_to(p[0], p[1]);
    }
    if closed {
        pb.close();
    }
    pb.finish()
}

/// Draws the picture into a pixmap.
pub fn rasterise(picture: &Picture) -> Result<Pixmap> {
    let mut pm = new_pixmap(picture.width, picture.height)?;
    pm.fill(tiny_skia::Color::WHITE);
    draw(&mut pm, &picture.items, [0.0, 0.0])?;
    Ok(pm)
}

fn new_pixmap(width: u32, height: u32) -> Result<Pixmap> {
    Pixmap::new(width, height).ok_or_else(|| Error::InvalidArgument(format!("cannot make a {width}x{height} picture")))
}

/// `items` drawn into one transparent image covering `frame` (x, y, width, height).
pub fn image_of(items: &[Item], frame: [f32; 4]) -> Result<Item> {
    let min = [frame[0].floor(), frame[1].floor()];
    let (width, height) = (frame[2].max(1.0).ceil() as u32, frame[3].max(1.0).ceil() as u32);
    let mut pm = new_pixmap(width, height)?;
    draw(&mut pm, items, min)?;
    let rgba = pm
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    Ok(Item::Image {
        min,
        width,
        height,
        rgba,
    })
}

/// A pixmap of straight RGBA rows.
fn pixmap_of(width: u32, height: u32, rgba: &[u8]) -> Result<Pixmap> {
    let mut pm = new_pixmap(width, height)?;
    if rgba.len() != pm.pixels().len() * 4 {
        return Err(Error::InvalidArgument(format!(
            "a {width}x{height} image needs {} bytes, got {}",
            pm.pixels().len() * 4,
            rgba.len()
        )));
    }
    for (px, c) in pm.pixels_mut().iter_mut().zip(rgba.chunks_exact(4)) {
        *px = ColorU8::from_rgba(c[0], c[1], c[2], c[3]).premultiply();
    }
    Ok(pm)
}

/// PNG bytes of straight RGBA rows.
pub fn png_of(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>> {
    pixmap_of(width, height, rgba)?.encode_png().map_err(|e| Error::Io {
        path: "PNG".into(),
        message: format!("encoding failed: {e}"),
    })
}

/// Draws `items` into `pm`, whose top-left pixel is the canvas point `origin`.
fn draw(pm: &mut Pixmap, items: &[Item], origin: [f32; 2]) -> Result<()> {
    let id = Transform::from_translate(-origin[0], -origin[1]);
    for item in items {
        match item {
            Item::Line {
                points,
                colour,
                width,
                closed,
            } => {
                if let Some(path) = polyline(points, *closed) {
                    let stroke = Stroke {
                        width: *width,
                        line_cap: LineCap::Round,
                        line_join: LineJoin::Round,
                        ..Stroke::default()
                    };
                    pm.stroke_path(&path, &paint(*colour), &stroke, id, None);
                }
            }
            Item::Polygon { points, fill } => {
                if let Some(path) = polyline(points, true) {
                    // Without anti-aliasing adjacent polygons (mesh triangles) leave no seams.
                    let mut p = paint(*fill);
                    p.anti_alias = false;
                    pm.fill_path(&path, &p, FillRule::Winding, id, None);
                }
            }
            Item::Disc {
                centre,
                radius,
                fill,
                outline,
            } => {
                if let Some(path) = PathBuilder::from_circle(centre[0], centre[1], *radius) {
                    pm.fill_path(&path, &paint(*fill), FillRule::Winding, id, None);
                    if let Some(o) = outline {
                        let stroke = Stroke {
                            width: 1.5,
                            ..Stroke::default()
                        };
                        pm.stroke_path(&path, &paint(*o), &stroke, id, None);
                    }
                }
            }
            Item::Rect { min, size, fill } => {
                if let Some(r) = Rect::from_xywh(min[0], min[1], size[0], size[1]) {
                    pm.fill_rect(r, &paint(*fill), id, None);
                }
            }
            Item::Image {
                min,
                width,
                height,
                rgba,
            } => {
                let image = pixmap_of(*width, *height, rgba)?;
                let (x, y) = ((min[0] - origin[0]).round() as i32, (min[1] - origin[1]).round() as i32);
                pm.draw_pixmap(
                    x,
                    y,
                    image.as_ref(),
                    &PixmapPaint::default(),
                    Transform::identity(),
                    None,
                );
            }
            Item::Text { at, text, size, colour } => {
                draw_text(pm, [at[0] - origin[0], at[1] - origin[1]], text, *size, *colour)
            }
        }
    }
    Ok(())
}

/// Blends glyph coverage over the pixmap ("source over", premultiplied).
fn draw_text(pm: &mut Pixmap, at: [f32; 2], text: &str, size: TextSize, colour: Colour) {
    let (w, h) = (pm.width() as i64, pm.height() as i64);
    let advance = glyph_width(size) as i64;
    let (x0, y0) = (at[0].round() as i64, at[1].round() as i64);
    let pixels = pm.pixels_mut();
    for (i, ch) in text.chars().enumerate() {
        let glyph = get_raster(ch, FontWeight::Regular, height(size))
            .or_else(|| get_raster('?', FontWeight::Regular, height(size)));
        let Some(glyph) = glyph else { continue };
        for (gy, row) in glyph.rows().enumerate() {
            for (gx, &coverage) in row.iter().enumerate() {
                let (x, y) = (x0 + i as i64 * advance + gx as i64, y0 + gy as i64);
                if coverage == 0 || x < 0 || y < 0 || x >= w || y >= h {
                    continue;
                }
                let a = coverage as u32 * colour.a as u32 / 255;
                let idx = (y * w + x) as usize;
                let dst = pixels[idx];
                let over = |src: u8, d: u8| ((src as u32 * a + d as u32 * (255 - a)) / 255) as u8;
                let alpha = (a + dst.alpha() as u32 * (255 - a) / 255) as u8;
                let blended = PremultipliedColorU8::from_rgba(
                    over(colour.r, dst.red()).min(alpha),
                    over(colour.g, dst.green()).min(alpha),
                    over(colour.b, dst.blue()).min(alpha),
                    alpha,
                );
                if let Some(c) = blended {
                    pixels[idx] = c;
                }
            }
        }
    }
}

pub fn write_png(picture: &Picture, out: &mut dyn Write) -> Result<()> {
    let png = rasterise(picture)?.encode_png().map_err(|e| Error::Io {
        path: "PNG".into(),
        message: format!("encoding failed: {e}"),
    })?;
    out.write_all(&png).map_err(crate::export::write_error("PNG"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_shapes_change_pixels() {
        let mut p = Picture::new(120, 40);
        p.text([4.0, 4.0], "Ag 30°", TextSize::Small);
        p.push(Item::Line {
            points: vec![[10.0, 30.0], [110.0, 30.0]],
            colour: Colour::FLAT,
            width: 3.0,
            closed: false,
        });
        let pm = rasterise(&p).unwrap();
        let dark = pm.pixels().iter().filter(|c| c.red() < 100 && c.green() < 100).count();
        assert!(dark > 30, "glyphs drawn: {dark} dark pixels");
        let red = pm.pixel(60, 30).unwrap();
        assert!(red.red() > 180 && red.blue() < 90, "{red:?}");
        assert!(rasterise(&Picture::new(0, 10)).is_err());
    }
}
