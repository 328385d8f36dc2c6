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
    }
    s += "</svg>\n";
    out.write_all(s.as_bytes()).map_err(crate::export::write_error("SVG"))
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
}
