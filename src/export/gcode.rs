//! G-code for 5-axis spatial printers (there is no standard; this follows the common dialect):
//! `G21 G90 M83`, one `G1 X Y Z [A B] E F` per strut, `G0` for travels, `G4 P<ms>` dwells.
//!
//! X Y Z are nozzle-tip coordinates: the output assumes the firmware does tool-tip compensation
//! (RTCP / TCPM) for the rotary axes; it is stated in the file header. The tool axis is written
//! as head angles A (about X) and B (about Y) with axis = Rx(A) Ry(B) (0, 0, -1) (see
//! [`rotation::head_ab`]), or as a comment for printers with other kinematics. E (mm of
//! filament, relative) is the strut length times the strut cross-section over the filament's.

use super::{check_visits, fixed, rotation, write_error};
use crate::error::{require_positive, Result};
use crate::path::Visit;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// How the tool axis is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ToolAxisOutput {
    /// `A.. B..` words (degrees).
    AbAngles,
    /// A trailing `; axis i j k` comment, for a post-processor or a 3-axis preview.
    Comment,
}

/// G-code export settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GcodeOptions {
    pub tool_axis: ToolAxisOutput,
    /// Filament diameter (mm).
    pub filament_diameter: f64,
    /// Extrusion multiplier.
    pub flow: f64,
    /// Emit `G4` for visits with a dwell.
    pub dwell: bool,
}

impl Default for GcodeOptions {
    fn default() -> Self {
        GcodeOptions {
            tool_axis: ToolAxisOutput::AbAngles,
            filament_diameter: 1.75,
            flow: 1.0,
            dwell: true,
        }
    }
}

impl GcodeOptions {
    /// Filament length per mm of a strut of `strut_diameter` mm.
    pub fn e_per_mm(&self, strut_diameter: f64) -> f64 {
        self.flow * (strut_diameter / self.filament_diameter).powi(2)
    }

    pub(crate) fn check(&self) -> Result<()> {
        require_positive("G-code filament_diameter", self.filament_diameter)?;
        require_positive("G-code flow", self.flow)
    }
}

/// Writes the G-code program for `visits`, struts of `strut_diameter` mm (the lattice's).
pub fn write(visits: &[Visit], strut_diameter: f64, options: &GcodeOptions, out: &mut dyn Write) -> Result<()> {
    check_visits(visits)?;
    options.check()?;
    require_positive("strut_diameter", strut_diameter)?;
    let e_per_mm = options.e_per_mm(strut_diameter);
    let mut s = format!(
        "; appg {} G-code for a 5-axis spatial printer\n",
        env!("CARGO_PKG_VERSION")
    );
    s += "; X Y Z: nozzle tip (mm). Assumes tool-tip compensation (RTCP/TCPM) in the firmware.\n";
    match options.tool_axis {
        ToolAxisOutput::AbAngles => {
            s += "; A about X, B about Y (deg): tool axis = Rx(A) Ry(B) (0,0,-1); A0 B0 points the nozzle down.\n"
        }
        ToolAxisOutput::Comment => s += "; tool axis (unit vector, nozzle direction) in a comment on each move.\n",
    }
    s += &format!(
        "; E: {} mm filament per mm of strut ({} mm strut, {} mm filament, flow {})\n",
        fixed(e_per_mm, 5),
        strut_diameter,
        options.filament_diameter,
        options.flow
    );
    s += "G21 ; millimetres\nG90 ; absolute positions\nM83 ; relative extrusion\n";
    let mut previous: Option<&Visit> = None;
    for v in visits {
        let p = v.position;
        let mut line = format!(
            "{} X{} Y{} Z{}",
            if v.extrude { "G1" } else { "G0" },
            fixed(p.x, 3),
            fixed(p.y, 3),
            fixed(p.z, 3)
        );
        if options.tool_axis == ToolAxisOutput::AbAngles {
            let [a, b] = rotation::head_ab(&v.tool_axis);
            line += &format!(" A{} B{}", fixed(a, 3), fixed(b, 3));
        }
        if let (true, Some(prev)) = (v.extrude, previous) {
            line += &format!(" E{}", fixed((p - prev.position).norm() * e_per_mm, 5));
        }
        line += &format!(" F{}", fixed(v.speed * 60_000.0, 1));
        line += &format!(" ; {}", v.kind.name());
        if options.tool_axis == ToolAxisOutput::Comment {
            let t = v.tool_axis;
            line += &format!(" axis {} {} {}", fixed(t.x, 6), fixed(t.y, 6), fixed(t.z, 6));
        }
        s += &line;
        s.push('\n');
        if options.dwell && v.dwell > 0.0 {
            s += &format!("G4 P{}\n", fixed(v.dwell * 1000.0, 0));
        }
        previous = Some(v);
    }
    out.write_all(s.as_bytes()).map_err(write_error("G-code"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    #[test]
    fn header_and_moves() {
        let v = visits();
        let mut buf = Vec::new();
        write(&v, 2.0, &GcodeOptions::default(), &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        assert!(s.contains("G21") && s.contains("G90") && s.contains("M83") && s.contains("RTCP"));
        assert_eq!(s.lines().filter(|l| l.starts_with("G1 ")).count(), 5);
        assert_eq!(s.lines().filter(|l| l.starts_with("G0 ")).count(), 2);
        assert!(s.contains("G4 P500"));
        assert!(s.contains("F1800.0"), "0.03 m/s is 1800 mm/min");
        // E per mm: (2 / 1.75)^2 = 1.30612.
        assert!(
            s.contains("; E: 1.30612 mm filament per mm of strut (2 mm strut"),
            "{s}"
        );
    }

    #[test]
    fn comment_mode_has_no_rotary_words() {
        let o = GcodeOptions {
            tool_axis: ToolAxisOutput::Comment,
            ..GcodeOptions::default()
        };
        let mut buf = Vec::new();
        write(&visits(), 2.0, &o, &mut buf).unwrap();
        let s = String::from_utf8(buf).unwrap();
        assert!(!s.lines().any(|l| l.starts_with("G1") && l.contains(" A")));
        assert!(s.contains(" axis "));
        assert!(write(&visits(), 2.0, &GcodeOptions { flow: 0.0, ..o }, &mut Vec::new()).is_err());
        assert!(write(&visits(), f64::NAN, &o, &mut Vec::new()).is_err());
    }
}
