//! A depth-buffered raster of a triangle mesh at the picture's resolution: every pixel centre
//! shows the nearest triangle over it, coloured by its interpolated value. The cost is one small
//! loop per triangle and the result has a fixed size, however fine the mesh: a 1M-vertex mesh
//! gives the same picture as a 10k one, where one SVG element per triangle gave 500 MB.

use super::{Colour, Item};

/// Pixels of one panel: colour (straight RGBA, transparent where nothing was drawn) and depth
/// (larger is nearer the viewer).
#[derive(Debug, Clone)]
pub struct DepthRaster {
    /// Canvas position of the top-left pixel.
    origin: [f32; 2],
    width: usize,
    height: usize,
    depth: Vec<f32>,
    rgba: Vec<u8>,
}

impl DepthRaster {
    /// An empty raster covering `frame` (x, y, width, height in canvas pixels).
    pub fn new(frame: [f32; 4]) -> Self {
        let (width, height) = (frame[2].max(1.0).ceil() as usize, frame[3].max(1.0).ceil() as usize);
        DepthRaster {
            origin: [frame[0].floor(), frame[1].floor()],
            width,
            height,
            depth: vec![f32::NEG_INFINITY; width * height],
            rgba: vec![0; 4 * width * height],
        }
    }

    /// Draws the triangle with canvas corners `px`, depths `depth` and vertex values `value`: each
    /// covered pixel centre nearer than what it shows takes `colour(value there)`.
    pub fn triangle(&mut self, px: [[f32; 2]; 3], depth: [f64; 3], value: [f64; 3], colour: impl Fn(f64) -> Colour) {
        let p = px.map(|q| [(q[0] - self.origin[0]) as f64, (q[1] - self.origin[1]) as f64]);
        let area = edge(p[0], p[1], p[2]);
        if area == 0.0 || !area.is_finite() {
            return;
        }
        let lo = |k: usize| p.iter().map(|q| q[k]).fold(f64::INFINITY, f64::min);
        let hi = |k: usize| p.iter().map(|q| q[k]).fold(f64::NEG_INFINITY, f64::max);
        let range = |k: usize, n: usize| {
            let first = (lo(k) - 0.5).ceil().max(0.0) as usize;
            let last = ((hi(k) - 0.5).floor() + 1.0).clamp(0.0, n as f64) as usize;
            first..last
        };
        let rows = range(1, self.height);
        for y in rows {
            for x in range(0, self.width) {
                let c = [x as f64 + 0.5, y as f64 + 0.5];
                // Barycentric weights; >= 0 on both sides of a shared edge, so no pixel is missed.
                let w = [
                    edge(p[1], p[2], c) / area,
                    edge(p[2], p[0], c) / area,
                    edge(p[0], p[1], c) / area,
                ];
                if w.iter().any(|&wi| wi < 0.0) {
                    continue;
                }
                let z = (w[0] * depth[0] + w[1] * depth[1] + w[2] * depth[2]) as f32;
                let i = y * self.width + x;
                if z > self.depth[i] {
                    self.depth[i] = z;
                    let c = colour(w[0] * value[0] + w[1] * value[1] + w[2] * value[2]);
                    self.rgba[4 * i..4 * i + 4].copy_from_slice(&[c.r, c.g, c.b, 255]);
                }
            }
        }
    }

    /// The depth shown at a canvas point, None where nothing was drawn or outside the raster.
    pub fn depth_at(&self, at: [f32; 2]) -> Option<f32> {
        let (x, y) = (at[0] - self.origin[0], at[1] - self.origin[1]);
        if x < 0.0 || y < 0.0 || x >= self.width as f32 || y >= self.height as f32 {
            return None;
        }
        let d = self.depth[y as usize * self.width + x as usize];
        d.is_finite().then_some(d)
    }

    /// The raster as a picture item.
    pub fn into_item(self) -> Item {
        Item::Image {
            min: self.origin,
            width: self.width as u32,
            height: self.height as u32,
            rgba: self.rgba,
        }
    }
}

/// Twice the signed area of the triangle (a, b, c).
fn edge(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grey(v: f64) -> Colour {
        let g = (v * 255.0).round() as u8;
        Colour::rgb(g, g, g)
    }

    #[test]
    fn a_split_square_covers_every_pixel_once_and_the_nearer_triangle_wins() {
        let mut r = DepthRaster::new([10.0, 20.0, 8.0, 8.0]);
        let [a, b, c, d] = [[10.0, 20.0], [18.0, 20.0], [18.0, 28.0], [10.0, 28.0]];
        r.triangle([a, b, c], [0.0; 3], [1.0; 3], grey);
        r.triangle([a, c, d], [0.0; 3], [1.0; 3], grey);
        assert!(
            r.rgba.chunks(4).all(|p| p == [255, 255, 255, 255]),
            "no hole along the diagonal"
        );
        // A nearer black triangle over the left half; a farther one is hidden.
        r.triangle([a, [14.0, 20.0], [14.0, 28.0]], [-1.0; 3], [0.5; 3], grey);
        r.triangle([a, [14.0, 28.0], d], [1.0; 3], [0.0; 3], grey);
        let at = |x: usize, y: usize| r.rgba[4 * (y * 8 + x)];
        assert_eq!((at(0, 6), at(1, 7), at(7, 1)), (0, 0, 255));
        assert_eq!(r.depth_at([10.5, 27.5]), Some(1.0));
        assert_eq!(r.depth_at([9.0, 27.5]), None);
    }

    #[test]
    fn values_are_interpolated_across_the_triangle() {
        let mut r = DepthRaster::new([0.0, 0.0, 100.0, 1.0]);
        r.triangle(
            [[0.0, -10.0], [100.0, -10.0], [0.0, 10.0]],
            [0.0; 3],
            [0.0, 1.0, 0.0],
            grey,
        );
        // The weight of the corner at x = 100 is x / 100; the hypotenuse crosses the row at x = 47.5.
        let v = |x: usize| r.rgba[4 * x] as f64 / 255.0;
        assert!((v(20) - 0.205).abs() < 0.003, "{}", v(20));
        assert_eq!(r.rgba[4 * 47 + 3], 255);
        assert_eq!(r.rgba[4 * 48 + 3], 0, "past the hypotenuse nothing is drawn");
    }
}
