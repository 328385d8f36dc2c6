//! KUKA KRL: a `NAME.src` + `NAME.dat` pair, split into numbered sub-programs `NAME_001` ...
//! called from the main one when the path is long (controllers refuse very large files).
//!
//! Every visit is a `LIN {X, Y, Z, A, B, C}` (mm, Z-Y'-X'' Euler degrees of the tool frame, see
//! [`rotation::tool_frame`]) in `$BASE = BASE_DATA[base]`, `$TOOL = TOOL_DATA[tool]`. The extruder
//! output is switched by `TRIGGER WHEN DISTANCE=0 ... DO $OUT[n]=...` on the move that starts
//! (or stops) extruding, so the advance run is never stopped; `$VEL.CP` (m/s) is set whenever the
//! speed changes; `WAIT SEC` dwells. An axis-specific PTP to a home position fixes the robot's
//! configuration (S/T) before the first LIN, since LIN keeps whatever configuration it starts in.
//!
//! From a robot cell simulation ([`KrlProgram::simulated`]) the program is the simulated one: an
//! axis-specific PTP to the simulated first pose (never a home with A5 = 0), every strut a LIN in
//! the orientation the simulation chose (free rotation, tilt), every travel the simulated lift, a
//! PTP to the simulated axis values and the descent; the placement it assumed is in the header.

use super::program::{bounded_approximation, Move, Moves};
use super::{check_identifier, fixed, parts, rotation, ExportFile};
use crate::error::{Error, Result};
use crate::path::Visit;
use crate::robot::Simulation;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// KRL export settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KrlOptions {
    /// Program name (file stem of the main `.src`/`.dat`); a KRL identifier of at most 20 characters.
    pub name: String,
    /// `$BASE = BASE_DATA[base]`: the work object the path coordinates are in.
    pub base: u32,
    /// `$TOOL = TOOL_DATA[tool]`: the extruder's TCP at the nozzle tip, tool Z along the nozzle.
    pub tool: u32,
    /// The digital output `$OUT[n]` that runs the extruder.
    pub extruder_output: u32,
    /// Axis values A1..A6 (deg) of the PTP start and end position.
    pub home: [f64; 6],
    /// Orientation speed `$VEL.ORI1`/`$VEL.ORI2` (deg/s).
    pub vel_ori: f64,
    /// Approximate positioning distance (mm) for `C_DIS`, lowered to half the shortest move (so no
    /// corner is rounded by more than half a strut; the header says so); `None` stops exactly at
    /// every node.
    pub cdis: Option<f64>,
    /// Emit `WAIT SEC` for visits with a dwell.
    pub dwell: bool,
    /// At most this many LIN moves per file; longer paths go into numbered sub-programs.
    pub max_moves_per_file: usize,
}

impl Default for KrlOptions {
    fn default() -> Self {
        KrlOptions {
            name: "appg_print".into(),
            base: 1,
            tool: 1,
            extruder_output: 1,
            home: [0.0, -90.0, 90.0, 0.0, 0.0, 0.0],
            vel_ori: 200.0,
            cdis: None,
            dwell: true,
            max_moves_per_file: 5000,
        }
    }
}

impl KrlOptions {
    pub(crate) fn check(&self) -> Result<()> {
        check_identifier("KRL program name", &self.name, 20)?;
        for (what, n) in [("base", self.base), ("tool", self.tool)] {
            if !(1..=32).contains(&n) {
                return Err(Error::InvalidArgument(format!(
                    "KRL {what} index must be 1..32, got {n}"
                )));
            }
        }
        if !(1..=4096).contains(&self.extruder_output) {
            return Err(Error::InvalidArgument(format!(
                "KRL extruder output must be $OUT[1..4096], got {}",
                self.extruder_output
            )));
        }
        if !self.home.iter().all(|a| a.is_finite()) {
            return Err(Error::InvalidArgument("KRL home axis values must be finite".into()));
        }
        crate::error::require_positive("KRL vel_ori", self.vel_ori)?;
        if let Some(d) = self.cdis {
            crate::error::require_positive("KRL cdis", d)?;
        }
        if self.max_moves_per_file == 0 {
            return Err(Error::InvalidArgument("KRL max_moves_per_file must be >= 1".into()));
        }
        Ok(())
    }
}

/// One file of a KRL program.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KrlFile {
    /// The main program's `.src` (file 0) and `.dat`.
    MainSrc,
    MainDat,
    /// Sub-program `p` (0-based; named `NAME_{p+1:03}`).
    PartSrc(usize),
    PartDat(usize),
}

/// A planned KRL program: its moves and which go in which file; [`KrlProgram::files`] generates them.
pub struct KrlProgram {
    program: Moves,
    options: KrlOptions,
    /// `$APO.CDIS` (mm) and, when it was lowered to half the shortest move, why.
    cdis: Option<(f64, Option<String>)>,
    /// Move ranges of the sub-programs; empty when everything fits in the main program.
    parts: Vec<std::ops::Range<usize>>,
}

impl KrlProgram {
    /// Checks the path and options and plans the split: one LIN per visit, the nozzle in the
    /// exports' reference frame about its axis.
    pub fn new(visits: &[Visit], options: &KrlOptions) -> Result<Self> {
        KrlProgram::planned(Moves::of_visits(visits)?, options)
    }

    /// The program `simulation` ran for `visits` (the path it simulated): its start pose, its
    /// motions with their orientations, and its placement in the header.
    pub fn simulated(visits: &[Visit], simulation: &Simulation, options: &KrlOptions) -> Result<Self> {
        KrlProgram::planned(Moves::simulated(visits, simulation)?, options)
    }

    fn planned(program: Moves, options: &KrlOptions) -> Result<Self> {
        options.check()?;
        let n = program.moves.len();
        let parts = if n > options.max_moves_per_file {
            parts(n, options.max_moves_per_file)
        } else {
            Vec::new()
        };
        if parts.len() > 999 {
            return Err(Error::InvalidArgument(format!(
                "KRL program would need {} sub-programs (at most 999): raise max_moves_per_file",
                parts.len()
            )));
        }
        let cdis = options
            .cdis
            .map(|d| bounded_approximation(d, program.approximation_limit()));
        Ok(KrlProgram {
            program,
            options: options.clone(),
            cdis,
            parts,
        })
    }

    /// Every file of the program, main program first, each generated once.
    pub fn files(&self) -> Result<Vec<ExportFile>> {
        let mut files = vec![KrlFile::MainSrc, KrlFile::MainDat];
        for p in 0..self.parts.len() {
            files.extend([KrlFile::PartSrc(p), KrlFile::PartDat(p)]);
        }
        files
            .into_iter()
            .map(|f| {
                Ok(ExportFile {
                    name: self.file_name(f),
                    text: self.text(f)?,
                })
            })
            .collect()
    }

    /// The file name of `file` (the controller requires it to match the DEF/DEFDAT name).
    fn file_name(&self, file: KrlFile) -> String {
        match file {
            KrlFile::MainSrc => format!("{}.src", self.options.name),
            KrlFile::MainDat => format!("{}.dat", self.options.name),
            KrlFile::PartSrc(p) => format!("{}.src", self.part_name(p)),
            KrlFile::PartDat(p) => format!("{}.dat", self.part_name(p)),
        }
    }

    fn part_name(&self, p: usize) -> String {
        format!("{}_{:03}", self.options.name, p + 1)
    }

    fn text(&self, file: KrlFile) -> Result<String> {
        match file {
            KrlFile::MainSrc => self.main_src(),
            KrlFile::MainDat => self.main_dat(),
            KrlFile::PartSrc(p) => self.part_src(p),
            KrlFile::PartDat(p) => self.part_dat(p),
        }
    }

    fn main_src(&self) -> Result<String> {
        let o = &self.options;
        let mut s = format!("DEF {}()\n", o.name);
        s += &format!(
            "  ; appg {}: {} moves{}\n",
            env!("CARGO_PKG_VERSION"),
            self.program.moves.len(),
            if self.parts.is_empty() {
                String::new()
            } else {
                format!(" in {} sub-programs", self.parts.len())
            }
        );
        if let Some((b, automatic)) = self.program.placement {
            let b = b.map(|v| fixed(v, 3));
            s += &format!(
                "  ; simulated with the part at BASE_DATA[{}] = {{X {}, Y {}, Z {}, A {}, B {}, C {}}}{}\n",
                o.base,
                b[0],
                b[1],
                b[2],
                b[3],
                b[4],
                b[5],
                if automatic {
                    " (automatic placement: set it there)"
                } else {
                    ""
                }
            );
        }
        s += "  BAS(#INITMOV, 0) ; default PTP speeds and accelerations\n";
        s += &format!("  $BASE = BASE_DATA[{}]\n  $TOOL = TOOL_DATA[{}]\n", o.base, o.tool);
        s += &format!(
            "  $VEL.ORI1 = {}\n  $VEL.ORI2 = {}\n",
            fixed(o.vel_ori, 1),
            fixed(o.vel_ori, 1)
        );
        if let Some((d, note)) = &self.cdis {
            if let Some(note) = note {
                s += &format!("  ; {note}\n");
            }
            s += &format!("  $APO.CDIS = {}\n", fixed(*d, 3));
        }
        s += &format!("  $OUT[{}] = FALSE\n", o.extruder_output);
        s += match self.program.start {
            Some(_) => "  PTP APPG_START ; the simulated first pose: fixes the configuration the LIN moves keep\n",
            None => "  PTP APPG_HOME ; axis-specific start: fixes the configuration the LIN moves keep\n",
        };
        if self.parts.is_empty() {
            self.write_moves(0..self.program.moves.len(), &mut s)?;
        } else {
            for p in 0..self.parts.len() {
                s += &format!("  {}()\n", self.part_name(p));
            }
        }
        s += &format!("  $OUT[{}] = FALSE\n", o.extruder_output);
        s += "  PTP APPG_HOME\nEND\n";
        Ok(s)
    }

    fn main_dat(&self) -> Result<String> {
        let mut s = format!("DEFDAT {} PUBLIC\n", self.options.name);
        s += &format!("  DECL AXIS APPG_HOME={}\n", axes(&self.options.home));
        if let Some(start) = &self.program.start {
            s += &format!("  DECL AXIS APPG_START={}\n", axes(start));
        }
        s += "ENDDAT\n";
        Ok(s)
    }

    fn part_src(&self, p: usize) -> Result<String> {
        let range = self.part_range(p)?;
        let mut s = format!(
            "DEF {}()\n  ; moves {}..{} of {}\n",
            self.part_name(p),
            range.start,
            range.end - 1,
            self.program.moves.len()
        );
        self.write_moves(range, &mut s)?;
        s += "END\n";
        Ok(s)
    }

    fn part_dat(&self, p: usize) -> Result<String> {
        self.part_range(p)?;
        Ok(format!("DEFDAT {}\nENDDAT\n", self.part_name(p)))
    }

    fn part_range(&self, p: usize) -> Result<std::ops::Range<usize>> {
        self.parts.get(p).cloned().ok_or_else(|| {
            Error::InvalidArgument(format!(
                "KRL program has {} sub-programs, no part {p}",
                self.parts.len()
            ))
        })
    }

    /// The moves `range`. Speed and extruder state are carried from the move before the range,
    /// so each part sets what it needs and nothing more.
    fn write_moves(&self, range: std::ops::Range<usize>, s: &mut String) -> Result<()> {
        let o = &self.options;
        let moves = &self.program.moves;
        let before = range.start.checked_sub(1).and_then(|i| moves.get(i));
        let mut extruding = before.is_some_and(Move::extrudes);
        let mut speed = None;
        for m in &moves[range] {
            if let Move::Lin { speed: v, .. } = *m {
                if speed != Some(v) {
                    *s += &format!("  $VEL.CP = {}\n", fixed(v, 5));
                    speed = Some(v);
                }
            }
            // The switch goes right before the move it belongs to.
            if m.extrudes() != extruding {
                extruding = m.extrudes();
                *s += &format!(
                    "  TRIGGER WHEN DISTANCE=0 DELAY=0 DO $OUT[{}]={}\n",
                    o.extruder_output,
                    if extruding { "TRUE" } else { "FALSE" }
                );
            }
            match *m {
                Move::Joint(q) => *s += &format!("  PTP {}\n", axes(&q)),
                Move::Lin { pose, dwell, .. } => {
                    let [a, b, c] = rotation::krl_abc(&pose.rotation.to_rotation_matrix());
                    let p = pose.translation.vector;
                    *s += &format!(
                        "  LIN {{X {}, Y {}, Z {}, A {}, B {}, C {}}}{}\n",
                        fixed(p.x, 3),
                        fixed(p.y, 3),
                        fixed(p.z, 3),
                        fixed(a, 4),
                        fixed(b, 4),
                        fixed(c, 4),
                        if self.cdis.is_some() { " C_DIS" } else { "" }
                    );
                    if o.dwell && dwell > 0.0 {
                        *s += &format!("  WAIT SEC {}\n", fixed(dwell, 3));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Axis values as a KRL AXIS aggregate.
fn axes(q: &[f64; 6]) -> String {
    let q = q.map(|a| fixed(a, 3));
    format!(
        "{{A1 {},A2 {},A3 {},A4 {},A5 {},A6 {}}}",
        q[0], q[1], q[2], q[3], q[4], q[5]
    )
}

/// Removes `NAME_NNN.src` / `.dat` files in `dir` that `files` does not hold: an earlier, longer
/// export's parts, which the new main program no longer calls.
pub(crate) fn remove_stale_parts(dir: &Path, name: &str, files: &[ExportFile]) -> Result<()> {
    let listing = std::fs::read_dir(dir).map_err(|e| Error::Io {
        path: dir.display().to_string(),
        message: format!("cannot list the directory: {e}"),
    })?;
    for entry in listing.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let part = file
            .strip_prefix(name)
            .and_then(|r| r.strip_prefix('_'))
            .and_then(|r| r.strip_suffix(".src").or_else(|| r.strip_suffix(".dat")))
            .is_some_and(|n| n.len() == 3 && n.bytes().all(|b| b.is_ascii_digit()));
        if part && !files.iter().any(|f| f.name == file) {
            std::fs::remove_file(entry.path()).map_err(|e| Error::Io {
                path: entry.path().display().to_string(),
                message: format!("cannot remove a stale part file: {e}"),
            })?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::test_data::visits;

    fn text(p: &KrlProgram, f: KrlFile) -> String {
        p.text(f).unwrap()
    }

    fn names(p: &KrlProgram) -> Vec<String> {
        p.files().unwrap().into_iter().map(|f| f.name).collect()
    }

    #[test]
    fn small_path_stays_in_one_program() {
        let v = visits();
        let p = KrlProgram::new(&v, &KrlOptions::default()).unwrap();
        assert_eq!(names(&p), ["appg_print.src", "appg_print.dat"]);
        let src = text(&p, KrlFile::MainSrc);
        assert!(src.starts_with("DEF appg_print()\n"));
        assert_eq!(src.matches("\n  LIN ").count(), v.len());
        // Off -> on at visit 1, on -> off at visit 5, off -> on at visit 6.
        assert_eq!(src.matches("TRIGGER WHEN DISTANCE=0").count(), 3);
        assert!(src.contains("WAIT SEC 0.500"));
        // The PTP comes before the first LIN.
        assert!(src.find("PTP APPG_HOME").unwrap() < src.find("LIN").unwrap());
        assert!(text(&p, KrlFile::MainDat).starts_with("DEFDAT appg_print PUBLIC"));
    }

    #[test]
    fn long_path_is_split_into_called_parts() {
        let v = visits();
        let o = KrlOptions {
            max_moves_per_file: 3,
            ..KrlOptions::default()
        };
        let p = KrlProgram::new(&v, &o).unwrap();
        assert_eq!(names(&p).len(), 2 + 2 * 3);
        let main = text(&p, KrlFile::MainSrc);
        assert!(main.contains("  appg_print_001()\n  appg_print_002()\n  appg_print_003()\n"));
        assert!(!main.contains("\n  LIN "));
        let lins: usize = (0..3)
            .map(|i| text(&p, KrlFile::PartSrc(i)).matches("\n  LIN ").count())
            .sum();
        assert_eq!(lins, v.len());
        // Part 2 starts at visit 3, whose move extrudes like the one before: no trigger there.
        assert!(text(&p, KrlFile::PartSrc(1))
            .lines()
            .nth(2)
            .unwrap()
            .contains("$VEL.CP"));
        assert_eq!(p.file_name(KrlFile::PartDat(2)), "appg_print_003.dat");
        assert!(p.text(KrlFile::PartSrc(3)).is_err());
    }

    #[test]
    fn a_shorter_re_export_leaves_no_stale_parts() {
        let dir = std::env::temp_dir().join(format!("appg_krl_stale_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let v = visits();
        let split = |n| KrlOptions {
            max_moves_per_file: n,
            ..KrlOptions::default()
        };
        let write = |o: &KrlOptions| {
            let files = KrlProgram::new(&v, o).unwrap().files().unwrap();
            remove_stale_parts(&dir, &o.name, &files).unwrap();
            crate::export::write_files(&dir, &files).unwrap()
        };
        let long = write(&split(1));
        assert_eq!(long.len(), 2 + 2 * v.len());
        std::fs::write(dir.join("other_001.src"), "DEF other_001()\nEND\n").unwrap();
        let short = write(&split(3));
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        let mut expected: Vec<String> = short
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .chain(["other_001.src".to_string()])
            .collect();
        expected.sort();
        assert_eq!(
            left, expected,
            "parts 004.. of the longer program are gone, other programs stay"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn c_dis_is_at_most_half_the_shortest_move() {
        let v = visits();
        let limit = Moves::of_visits(&v).unwrap().approximation_limit().unwrap();
        let with = |d: f64| {
            let o = KrlOptions {
                cdis: Some(d),
                ..KrlOptions::default()
            };
            text(&KrlProgram::new(&v, &o).unwrap(), KrlFile::MainSrc)
        };
        let lowered = with(limit * 4.0);
        assert!(
            lowered.contains(&format!("$APO.CDIS = {}\n", fixed(limit, 3))),
            "{lowered}"
        );
        assert!(lowered.contains("half the shortest move"));
        let kept = with(limit / 2.0);
        assert!(kept.contains(&format!("$APO.CDIS = {}\n", fixed(limit / 2.0, 3))));
        assert!(!kept.contains("half the shortest move"));
        assert_eq!(kept.matches(" C_DIS\n").count(), v.len());
    }

    #[test]
    fn bad_options_are_refused() {
        let v = visits();
        for o in [
            KrlOptions {
                name: "9lives".into(),
                ..KrlOptions::default()
            },
            KrlOptions {
                extruder_output: 0,
                ..KrlOptions::default()
            },
            KrlOptions {
                cdis: Some(-1.0),
                ..KrlOptions::default()
            },
        ] {
            assert!(matches!(KrlProgram::new(&v, &o), Err(Error::InvalidArgument(_))));
        }
    }
}
