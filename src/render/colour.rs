//! Colours and the two ramps: strut angle red (flat) to blue (steep) as in the paper's Fig. 12,
//! and a perceptually ordered ramp (viridis stops) for scalar fields.

/// An 8-bit sRGB colour with alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour {
    pub r: u8,
    pub g: u8,
    pub b: u8,
    pub a: u8,
}

impl Colour {
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Colour { r, g, b, a: 255 }
    }
    pub const fn with_alpha(self, a: u8) -> Self {
        Colour { a, ..self }
    }
    pub const TEXT: Colour = Colour::rgb(30, 30, 30);
    pub const GREY: Colour = Colour::rgb(150, 150, 150);
    pub const LIGHT: Colour = Colour::rgb(215, 215, 215);
    pub const FLAT: Colour = Colour::rgb(215, 38, 38);
    pub const STEEP: Colour = Colour::rgb(38, 84, 215);

    /// `#rrggbb` for SVG.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }

    /// This colour scaled towards black by `shade` in [0, 1] (1 keeps it).
    pub fn shaded(self, shade: f64) -> Self {
        let s = shade.clamp(0.0, 1.0);
        let f = |c: u8| (c as f64 * s).round() as u8;
        Colour::rgb(f(self.r), f(self.g), f(self.b)).with_alpha(self.a)
    }
}

fn mix(a: Colour, b: Colour, t: f64) -> Colour {
    let t = t.clamp(0.0, 1.0);
    let f = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * t).round() as u8;
    Colour::rgb(f(a.r, b.r), f(a.g, b.g), f(a.b, b.b))
}

/// Strut angle to the horizontal (degrees) from red (flat) to blue (`top_deg` and steeper),
/// through orange, gold and green: a straight red-blue mix reads as one purple over most angles.
pub fn angle_colour(angle_deg: f64, top_deg: f64) -> Colour {
    const STOPS: [Colour; 5] = [
        Colour::FLAT,
        Colour::rgb(235, 130, 30),
        Colour::rgb(196, 186, 40),
        Colour::rgb(40, 160, 120),
        Colour::STEEP,
    ];
    ramp(&STOPS, angle_deg / top_deg)
}

/// A value in [0, 1] on the viridis ramp.
pub fn field_colour(t: f64) -> Colour {
    const STOPS: [Colour; 5] = [
        Colour::rgb(68, 1, 84),
        Colour::rgb(59, 82, 139),
        Colour::rgb(33, 145, 140),
        Colour::rgb(94, 201, 98),
        Colour::rgb(253, 231, 37),
    ];
    ramp(&STOPS, t)
}

/// `t` in [0, 1] (clamped; NaN is 0) mixed between evenly spaced `stops`.
fn ramp(stops: &[Colour], t: f64) -> Colour {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (stops.len() - 1) as f64;
    let i = (x.floor() as usize).min(stops.len() - 2);
    mix(stops[i], stops[i + 1], x - i as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramps_hit_their_ends() {
        assert_eq!(angle_colour(0.0, 60.0), Colour::FLAT);
        assert_eq!(angle_colour(60.0, 60.0), Colour::STEEP);
        assert_eq!(angle_colour(200.0, 90.0), Colour::STEEP);
        assert_eq!(angle_colour(f64::NAN, 90.0), Colour::FLAT);
        assert_eq!(field_colour(0.0), Colour::rgb(68, 1, 84));
        assert_eq!(field_colour(1.0), Colour::rgb(253, 231, 37));
        assert_eq!(field_colour(f64::NAN), field_colour(0.0));
        assert!(angle_colour(45.0, 90.0).r < Colour::FLAT.r && angle_colour(45.0, 90.0).g > Colour::FLAT.g);
    }
}
