//! ABB RAPID: one module with a `main` procedure that calls numbered part procedures.
//!
//! Every visit is a `MoveL` (or `TriggL` where the extruder switches) to an inline robtarget
//! `[[x,y,z],[q1,q2,q3,q4],[0,0,0,0],[9E9,...]]`: mm, the tool frame of
//! [`rotation::tool_frame`] as a w-first quaternion, configuration monitoring off (`ConfL \Off`)
//! after a `MoveAbsJ` to a home joint position that fixes the configuration. Speeds are
//! `speeddata` constants, one per distinct visit speed. The extruder digital output is switched
//! on the fly by `TriggL` + `TriggIO` at the start of the move (or by `SetDO` before it, which
//! needs a fine point, when `on_the_fly` is off); `WaitTime` dwells.

use super::{check_identifier, check_visits, fixed, parts, rotation, write_error};
use crate::error::{Error, Result};
use crate::path::Visit;
use serde::{Deserialize, Serialize};
use std::io::Write;

/// RAPID export settings. Tool, work object and signal must exist in the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RapidOptions {
    pub module: String,
    /// `tooldata` of the extruder (TCP at the nozzle tip, tool Z along the nozzle).
    pub tool: String,
    /// `wobjdata` the path coordinates are in.
    pub wobj: String,
    /// Digital output that runs the extruder.
    pub extruder_signal: String,
    /// `zonedata` of every move (`fine` stops at every node).
    pub zone: String,
    /// Home joint values (deg) of the `MoveAbsJ` start and end.
    pub home: [f64; 6],
    /// Orientation speed of the speeddata (deg/s).
    pub v_ori: f64,
    /// Switch the extruder with `TriggL`/`TriggIO` (no stop); otherwise `SetDO` before the move.
    pub on_the_fly: bool,
    /// Emit `WaitTime` for visits with a dwell.
    pub dwell: bool,
    /// At most this many moves per procedure.
    pub max_moves_per_proc: usize,
}

impl Default for RapidOptions {
    fn default() -> Self {
        RapidOptions {
            module: "appg_print".into(),
            tool: "tool0".into(),
            wobj: "wobj0".into(),
            extruder_signal: "doExtruder".into(),
            zone: "fine".into(),
            home: [0.0, 0.0, 0.0, 0.0, 30.0, 0.0],
            v_ori: 500.0,
            on_the_fly: true,
            dwell: true,
            max_moves_per_proc: 5000,
        }
    }
}

impl RapidOptions {
    pub(crate) fn check(&self) -> Result<()> {
        check_identifier("RAPID module name", &self.module, 28)?;
        check_identifier("RAPID tool", &self.tool, 32)?;
        check_identifier("RAPID work object", &self.wobj, 32)?;
        check_identifier("RAPID extruder signal", &self.extruder_signal, 32)?;
        check_identifier("RAPID zone", &self.zone, 32)?;
        if !self.home.iter().all(|a| a.is_finite()) {
            return Err(Error::InvalidArgument("RAPID home joint values must be finite".into()));
        }
        crate::error::require_positive("RAPID v_ori", self.v_ori)?;
        if self.max_moves_per_proc == 0 {
            return Err(Error::InvalidArgument("RAPID max_moves_per_proc must be >= 1".into()));
        }
        Ok(())
    }
}

/// Writes the RAPID module for `visits`.
pub fn write(visits: &[Visit], options: &RapidOptions, out: &mut dyn Write) -> Result<()> {
    check_visits(visits)?;
    options.check()?;
    let o = options;
    let mut speeds: Vec<f64> = Vec::new();
    for v in visits {
        if !speeds.contains(&v.speed) {
            speeds.push(v.speed);
        }
    }
    let speed_name = |s: f64| format!("appg_v{}", speeds.iter().position(|&x| x == s).unwrap_or(0) + 1);
    let tool = format!("{} \\WObj:={}", o.tool, o.wobj);

    let mut s = format!("MODULE {}\n", o.module);
    s += &format!(
        "  ! appg {}: {} visits; {}, {} and {} must exist in the controller\n",
        env!("CARGO_PKG_VERSION"),
        visits.len(),
        o.tool,
        o.wobj,
        o.extruder_signal
    );
    let h = o.home.map(|a| fixed(a, 3));
    s += &format!(
        "  CONST jointtarget appg_home := [[{},{},{},{},{},{}],[9E9,9E9,9E9,9E9,9E9,9E9]];\n",
        h[0], h[1], h[2], h[3], h[4], h[5]
    );
    for (i, &v) in speeds.iter().enumerate() {
        s += &format!(
            "  CONST speeddata appg_v{} := [{},{},5000,1000];\n",
            i + 1,
            fixed(v * 1000.0, 3),
            fixed(o.v_ori, 1)
        );
    }
    if o.on_the_fly {
        s += "  VAR triggdata appg_on;\n  VAR triggdata appg_off;\n";
    }
    let procs = parts(visits.len(), o.max_moves_per_proc);
    s += "\n  PROC main()\n    ConfL \\Off;\n";
    s += &format!("    SetDO {}, 0;\n", o.extruder_signal);
    s += &format!("    MoveAbsJ appg_home, v100, fine, {tool};\n");
    if o.on_the_fly {
        s += &format!(
            "    TriggIO appg_on, 0 \\Start \\DOp:={}, 1;\n    TriggIO appg_off, 0 \\Start \\DOp:={}, 0;\n",
            o.extruder_signal, o.extruder_signal
        );
    }
    for p in 0..procs.len() {
        s += &format!("    appg_part_{:03};\n", p + 1);
    }
    s += &format!(
        "    SetDO {}, 0;\n    MoveAbsJ appg_home, v100, fine, {tool};\n  ENDPROC\n",
        o.extruder_signal
    );

    let mut extruding = false;
    for (p, range) in procs.into_iter().enumerate() {
        s += &format!("\n  PROC appg_part_{:03}()\n", p + 1);
        for v in &visits[range] {
            let target = robtarget(v)?;
            let speed = speed_name(v.speed);
            if v.extrude != extruding {
                extruding = v.extrude;
                if o.on_the_fly {
                    let trigg = if v.extrude { "appg_on" } else { "appg_off" };
                    s += &format!("    TriggL {target}, {speed}, {trigg}, {}, {tool};\n", o.zone);
                } else {
                    s += &format!("    SetDO {}, {};\n", o.extruder_signal, u8::from(v.extrude));
                    s += &format!("    MoveL {target}, {speed}, {}, {tool};\n", o.zone);
                }
            } else {
                s += &format!("    MoveL {target}, {speed}, {}, {tool};\n", o.zone);
            }
            if o.dwell && v.dwell > 0.0 {
                s += &format!("    WaitTime {};\n", fixed(v.dwell, 3));
            }
        }
        s += "  ENDPROC\n";
    }
    s += "ENDMODULE\n";
    out.write_all(s.as_bytes()).map_err(write_error("RAPID module"))
}

fn robtarget(v: &Visit) -> Result<String> {
    let q = rotation::quaternion_wxyz(&rotation::tool_frame(&v.tool_axis)?).map(|x| fixed(x, 8));
    let p = v.position;
    Ok(format!(
        "[[{},{},{}],[{},{},{},{}],[0,0,0,0],[9E9,9E9,9E9,9E9,9E9,9E9]]",
        fixed(p.x, 3),
        fixed(p.y, 3),
        fixed(p.z, 3),
        q[0],
        q[1],
        q[2],
        q[3]
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    fn module(o: &RapidOptions) -> String {
        let mut buf = Vec::new();
        write(&visits(), o, &mut buf).unwrap();
        String::from_utf8(buf).unwrap()
    }

    #[test]
    fn trigg_on_the_fly() {
        let s = module(&RapidOptions::default());
        assert!(s.starts_with("MODULE appg_print\n") && s.ends_with("ENDMODULE\n"));
        assert_eq!(s.matches("    TriggL ").count(), 3);
        assert_eq!(s.matches("    MoveL ").count(), visits().len() - 3);
        assert!(s.contains("CONST speeddata appg_v1 := [30.000,500.0,5000,1000];"));
        assert!(s.contains("CONST speeddata appg_v2 := [50.000,"));
        assert!(s.contains("WaitTime 0.500;"));
        assert!(s.find("MoveAbsJ").unwrap() < s.find("MoveL").unwrap());
    }

    #[test]
    fn setdo_variant_and_split() {
        let s = module(&RapidOptions {
            on_the_fly: false,
            max_moves_per_proc: 4,
            ..RapidOptions::default()
        });
        assert!(!s.contains("TriggL"));
        // The initial SetDO in main, the closing one, and one per switch.
        assert_eq!(s.matches("SetDO doExtruder").count(), 2 + 3);
        assert!(s.contains("    appg_part_001;\n    appg_part_002;\n"));
    }

    #[test]
    fn bad_names_are_refused() {
        let o = RapidOptions {
            tool: "tool 0".into(),
            ..RapidOptions::default()
        };
        assert!(write(&visits(), &o, &mut Vec::new()).is_err());
    }
}
