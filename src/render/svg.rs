//! SVG output of a [`Picture`]: the same items as the PNG, as SVG elements (text in a monospace
//! family, so widths match the PNG's).

use super::{Colour, Item, Picture};
use crate::error::Result;
use std::fmt::Write as _;
use std::io::Write;

fn points(p: &[[f32; 2]]) -> String {
    let mut s = String::with_capacity(p.len() * 14);
    for q in p {
        let _ = write!(s, "{:.1},{:.1} ", q[0], q[1]);
    }
    s.trim_end().to_string()
}

fn opacity(attr: &str, c: Colour) -> String {
    if c.a == 255 {
        String::new()
    } else {
        format!(" {attr}-opacity=\"{:.3}\"", c.a as f32 / 255.0)
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

pub fn write_svg(picture: &Picture, out: &mut dyn Write) -> Result<()> {
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n",
        w = picture.width,
        h = picture.height
    );
    for item in &picture.items {
        element(item, &mut s)?;
    }
    s += "</svg>\n";
    out.write_all(s.as_bytes()).map_err(crate::export::write_error("SVG"))
}

/// Bytes of the SVG element of one item.
pub fn element_len(item: &Item) -> usize {
    let mut s = String::new();
    // Only images can fail (their PNG encoding); they count as what they wrote.
    let _ = element(item, &mut s);
    s.len()
}

/// Appends the SVG element of one item (one line).
fn element(item: &Item, s: &mut String) -> Result<()> {
    let _ = match item {
        Item::Line {
            points: p,
            colour,
            width,
            closed,
        } => writeln!(
            s,
            "<{} points=\"{}\" fill=\"none\" stroke=\"{}\"{} stroke-width=\"{width:.2}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"/>",
            if *closed { "polygon" } else { "polyline" },
            points(p),
            colour.hex(),
            opacity("stroke", *colour)
        ),
        Item::Polygon { points: p, fill } => writeln!(
            s,
            "<polygon points=\"{}\" fill=\"{}\"{} shape-rendering=\"crispEdges\"/>",
            points(p),
            fill.hex(),
            opacity("fill", *fill)
        ),
        Item::Disc {
            centre,
            radius,
            fill,
            outline,
        } => writeln!(
            s,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{radius:.1}\" fill=\"{}\"{}{}/>",
            centre[0],
            centre[1],
            fill.hex(),
            opacity("fill", *fill),
            outline.map_or(String::new(), |o| format!(" stroke=\"{}\" stroke-width=\"1.5\"", o.hex()))
        ),
        Item::Rect { min, size, fill } => writeln!(
            s,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{}\"{}/>",
            min[0],
            min[1],
            size[0],
            size[1],
            fill.hex(),
            opacity("fill", *fill)
        ),
        Item::Image {
            min,
            width,
            height,
            rgba,
        } => {
            let png = super::raster::png_of(*width, *height, rgba)?;
            writeln!(
                s,
                "<image x=\"{:.1}\" y=\"{:.1}\" width=\"{width}\" height=\"{height}\" href=\"data:image/png;base64,{}\"/>",
                min[0],
                min[1],
                base64(&png)
            )
        }
        Item::Text {
            at,
            text,
            size,
            colour,
        } => writeln!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-family=\"Noto Sans Mono, DejaVu Sans Mono, monospace\" font-size=\"{:.0}\" fill=\"{}\">{}</text>",
            at[0],
            // SVG places text by its baseline; the PNG by the glyph box's top.
            at[1] + size.px() * 0.8,
            size.px() * 0.85,
            colour.hex(),
            escape(text)
        ),
    };
    Ok(())
}

/// Standard base64 (RFC 4648, with padding), for the images embedded as data URLs.
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for k in 0..4 {
            out.push(if k <= chunk.len() {
                ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::TextSize;

    #[test]
    fn items_become_elements() {
        let mut p = Picture::new(50, 20);
        p.text([1.0, 1.0], "a<b", TextSize::Small);
        p.push(Item::Line {
            points: vec![[0.0, 0.0], [5.0, 5.0]],
            colour: Colour::GREY.with_alpha(128),
            width: 1.0,
            closed: false,
        });
        let mut buf = Vec::new();
        write_svg(&p, &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        assert!(s.contains(">a&lt;b</text>"));
        assert!(s.contains("<polyline points=\"0.0,0.0 5.0,5.0\""));
        assert!(s.contains("stroke-opacity=\"0.502\""));
        assert!(s.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn base64_of_the_rfc_examples() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
    }
}
