//! ABB RAPID: one module with a `main` procedure that calls numbered part procedures.
//!
//! Every visit is a `MoveL` (or `TriggL` where the extruder switches) to an inline robtarget
//! `[[x,y,z],[q1,q2,q3,q4],[0,0,0,0],[9E9,...]]`: mm, the tool frame of
//! [`rotation::tool_frame`] as a w-first quaternion, configuration monitoring off (`ConfL \Off`)
//! after a `MoveAbsJ` to a home joint position that fixes the configuration. Speeds are
//! `speeddata` constants, one per distinct visit speed. The extruder digital output is switched
//! on the fly by `TriggL` + `TriggIO` at the start of the move (or by `SetDO` before it, which
//! needs a fine point, when `on_the_fly` is off); `WaitTime` dwells. A standard zone larger than
//! half the shortest move is lowered to one that is not.
//!
//! From a robot cell simulation ([`write_simulated`]) the program is the simulated one, as the
//! KRL's: a `MoveAbsJ` to the simulated first pose, the chosen orientations with the simulated
//! configuration of every pose (`ConfL \On`), the lifts, `MoveAbsJ` transfers and descents.

use super::program::{bounded_approximation, Arrival, Move, Moves};
use super::{check_identifier, fixed, parts, rotation, write_error};
use crate::error::{Error, Result};
use crate::path::Visit;
use crate::robot::Simulation;
use nalgebra::Isometry3;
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

/// Writes the RAPID module for `visits`: one linear move per visit, configuration monitoring off
/// after the `MoveAbsJ` home.
pub fn write(visits: &[Visit], options: &RapidOptions, out: &mut dyn Write) -> Result<()> {
    write_moves(&Moves::of_visits(visits)?, options, out)
}

/// Writes the program `simulation` ran for `visits` (the path it simulated): a `MoveAbsJ` to the
/// simulated first pose, every pose with the configuration the simulation found
/// (`[cf1, cf4, cf6, cfx]`, monitored with `ConfL \On`), the lifts, joint transfers and descents.
/// The confdata assume the simulated arm is the one the program runs on (`robot.arm`).
pub fn write_simulated(
    visits: &[Visit],
    simulation: &Simulation,
    options: &RapidOptions,
    out: &mut dyn Write,
) -> Result<()> {
    write_moves(&Moves::simulated(visits, simulation)?, options, out)
}

/// Standard `zonedata` and their TCP zone radii (mm), as the controller defines them.
const ZONES: [(&str, f64); 14] = [
    ("z0", 0.3),
    ("z1", 1.0),
    ("z5", 5.0),
    ("z10", 10.0),
    ("z15", 15.0),
    ("z20", 20.0),
    ("z30", 30.0),
    ("z40", 40.0),
    ("z50", 50.0),
    ("z60", 60.0),
    ("z80", 80.0),
    ("z100", 100.0),
    ("z150", 150.0),
    ("z200", 200.0),
];

/// The zone the moves use: a standard zone larger than `limit` becomes the largest that is not
/// (or `fine`), with the note for the header; `fine` and the controller's own zones stay.
fn bounded_zone(zone: &str, limit: Option<f64>) -> (String, Option<String>) {
    let Some(&(_, radius)) = ZONES.iter().find(|(name, _)| *name == zone) else {
        return (zone.into(), None);
    };
    match bounded_approximation(radius, limit) {
        (_, None) => (zone.into(), None),
        (used, Some(note)) => {
            let name = ZONES.iter().rev().find(|z| z.1 <= used).map_or("fine", |z| z.0);
            (name.into(), Some(format!("zone {zone} lowered to {name}: {note}")))
        }
    }
}

fn write_moves(program: &Moves, options: &RapidOptions, out: &mut dyn Write) -> Result<()> {
    options.check()?;
    let o = options;
    let mut speeds: Vec<f64> = Vec::new();
    for m in &program.moves {
        if let Move::Lin { speed, .. } = *m {
            if !speeds.contains(&speed) {
                speeds.push(speed);
            }
        }
    }
    let speed_name = |s: f64| format!("appg_v{}", speeds.iter().position(|&x| x == s).unwrap_or(0) + 1);
    let tool = format!("{} \\WObj:={}", o.tool, o.wobj);
    let (zone, zone_note) = bounded_zone(&o.zone, program.approximation_limit());
    let simulated = program.start.is_some();

    let mut s = format!("MODULE {}\n", o.module);
    s += &format!(
        "  ! appg {}: {} moves; {}, {} and {} must exist in the controller\n",
        env!("CARGO_PKG_VERSION"),
        program.moves.len(),
        o.tool,
        o.wobj,
        o.extruder_signal
    );
    if let Some((b, automatic)) = program.placement {
        let q = rotation::quaternion_wxyz(&rotation::from_krl_abc([b[3], b[4], b[5]])).map(|x| fixed(x, 8));
        let p = [b[0], b[1], b[2]].map(|x| fixed(x, 3));
        s += &format!(
            "  ! simulated with {}.uframe = [[{},{},{}],[{},{},{},{}]]{}\n",
            o.wobj,
            p[0],
            p[1],
            p[2],
            q[0],
            q[1],
            q[2],
            q[3],
            if automatic {
                " (automatic placement: set it there)"
            } else {
                ""
            }
        );
    }
    if let Some(note) = zone_note {
        s += &format!("  ! {note}\n");
    }
    s += &format!("  CONST jointtarget appg_home := {};\n", jointtarget(&o.home));
    if let Some(start) = &program.start {
        s += &format!("  CONST jointtarget appg_start := {};\n", jointtarget(start));
    }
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
    let procs = parts(program.moves.len(), o.max_moves_per_proc);
    s += "\n  PROC main()\n";
    // A simulated program knows every pose's configuration: the controller keeps to it or stops.
    s += if simulated {
        "    ConfJ \\On;\n    ConfL \\On;\n"
    } else {
        "    ConfL \\Off;\n"
    };
    s += &format!("    SetDO {}, 0;\n", o.extruder_signal);
    let first = if simulated { "appg_start" } else { "appg_home" };
    s += &format!("    MoveAbsJ {first}, v100, fine, {tool};\n");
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
        for m in &program.moves[range] {
            let (pose, speed, extrude, dwell, arrival) = match *m {
                Move::Joint(q) => {
                    s += &format!("    MoveAbsJ {}, v100, {zone}, {tool};\n", jointtarget(&q));
                    continue;
                }
                Move::Lin {
                    pose,
                    speed,
                    extrude,
                    dwell,
                    arrival,
                } => (pose, speed, extrude, dwell, arrival),
            };
            let target = robtarget(&pose, arrival.as_ref());
            let speed = speed_name(speed);
            if extrude != extruding {
                extruding = extrude;
                if o.on_the_fly {
                    let trigg = if extrude { "appg_on" } else { "appg_off" };
                    s += &format!("    TriggL {target}, {speed}, {trigg}, {zone}, {tool};\n");
                } else {
                    s += &format!("    SetDO {}, {};\n", o.extruder_signal, u8::from(extrude));
                    s += &format!("    MoveL {target}, {speed}, {zone}, {tool};\n");
                }
            } else {
                s += &format!("    MoveL {target}, {speed}, {zone}, {tool};\n");
            }
            if o.dwell && dwell > 0.0 {
                s += &format!("    WaitTime {};\n", fixed(dwell, 3));
            }
        }
        s += "  ENDPROC\n";
    }
    s += "ENDMODULE\n";
    out.write_all(s.as_bytes()).map_err(write_error("RAPID module"))
}

fn jointtarget(q: &[f64; 6]) -> String {
    let q = q.map(|a| fixed(a, 3));
    format!(
        "[[{},{},{},{},{},{}],[9E9,9E9,9E9,9E9,9E9,9E9]]",
        q[0], q[1], q[2], q[3], q[4], q[5]
    )
}

/// ABB confdata `[cf1, cf4, cf6, cfx]` of a simulated pose: the quadrants of A1, A4 and A6, and
/// cfx = 4 (wrist centre behind axis 1) + 2 (behind the lower arm: elbow down) + 1 (A5 < 0), the
/// order of the controller's cfx table.
fn confdata(arrival: &Arrival) -> [i32; 4] {
    let c = arrival.config;
    let cfx = 4 * i32::from(c.back()) + 2 * i32::from(c.elbow_down()) + i32::from(arrival.a5_negative);
    let [cf1, cf4, cf6] = arrival.quadrants;
    [cf1, cf4, cf6, cfx]
}

fn robtarget(pose: &Isometry3<f64>, arrival: Option<&Arrival>) -> String {
    let q = rotation::quaternion_wxyz(&pose.rotation.to_rotation_matrix()).map(|x| fixed(x, 8));
    let p = pose.translation.vector;
    let c = arrival.map_or([0; 4], confdata);
    format!(
        "[[{},{},{}],[{},{},{},{}],[{},{},{},{}],[9E9,9E9,9E9,9E9,9E9,9E9]]",
        fixed(p.x, 3),
        fixed(p.y, 3),
        fixed(p.z, 3),
        q[0],
        q[1],
        q[2],
        q[3],
        c[0],
        c[1],
        c[2],
        c[3]
    )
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
