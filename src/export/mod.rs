//! Exports of a printing path and its stages: robot programs (KUKA KRL, ABB RAPID), G-code for
//! 5-axis printers, a CSV of visits, OBJ/PLY polylines for Rhino and the schema-versioned
//! `result.json`. One format per file; every writer takes any `std::io::Write`, so a host can
//! target a file or a caller's buffer.

pub mod csv;
pub mod gcode;
pub mod json;
pub mod krl;
pub mod npy;
pub mod obj;
pub mod ply;
mod program;
pub mod rapid;
pub mod rotation;
pub mod settings;

use crate::error::{Error, Result};
use crate::graph_gen::CurveGraph;
use crate::lattice::StrutKind;
use crate::options::Vocabulary;
use crate::path::{Path, Visit};
use crate::slicing::Layers;
use serde::{Deserialize, Serialize};
use settings::ExportSettings;
use std::ops::Range;

/// The file formats a path is exported in. One list: its order gives each format its number in
/// the ABI (`APPG_EXPORT_*`, appended only) and the bindings' enums; the CLI writes every one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExportFormat {
    /// ABB RAPID module (MoveL, quaternions w-first, SetDO); the simulated program, with its
    /// configurations, when the path was simulated on the robot cell.
    Rapid,
    /// G-code for 5-axis printers (tool axis as A/B, RTCP assumed).
    Gcode,
    /// CSV of the path visits, one per line.
    Csv,
    /// OBJ polylines of the struts grouped by strut type (and the layer curves when given).
    Obj,
    /// ASCII PLY of the struts as edges with a kind property (and the layer curves when given).
    Ply,
    /// KUKA KRL: a main program `.src` + `.dat`, and numbered sub-programs when long; the
    /// simulated program when the path was simulated on the robot cell.
    Krl,
}

impl Vocabulary for ExportFormat {
    const ALL: &'static [Self] = &[
        ExportFormat::Rapid,
        ExportFormat::Gcode,
        ExportFormat::Csv,
        ExportFormat::Obj,
        ExportFormat::Ply,
        ExportFormat::Krl,
    ];
    const WHAT: &'static str = "export format";
}

/// One file of an export: its name and its text.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportFile {
    pub name: String,
    pub text: String,
}

/// What an export reads: the path, for the geometry formats the layers and graph to add, and for
/// the robot programs (KRL, RAPID) the robot cell simulation of the path (the program is then the
/// simulated one).
#[derive(Clone, Copy)]
pub struct ExportInput<'a> {
    pub path: &'a Path,
    pub layers: Option<&'a Layers>,
    pub graph: Option<&'a CurveGraph>,
    pub simulation: Option<&'a crate::robot::Simulation>,
}

impl ExportFormat {
    /// What the format is, for listings.
    pub fn title(self) -> &'static str {
        match self {
            ExportFormat::Rapid => "ABB RAPID",
            ExportFormat::Gcode => "G-code (5-axis, RTCP)",
            ExportFormat::Csv => "path visits (CSV)",
            ExportFormat::Obj => "struts and layers (OBJ)",
            ExportFormat::Ply => "struts and layers (PLY)",
            ExportFormat::Krl => "KUKA KRL",
        }
    }

    /// The files of `input` in this format, with `settings`; generated once, whatever a caller
    /// then does with them (write them, copy them to a host).
    pub fn files(self, input: ExportInput, settings: &ExportSettings) -> Result<Vec<ExportFile>> {
        settings.validate()?;
        let visits = &input.path.visits;
        let one = |name: String, write: &dyn Fn(&mut Vec<u8>) -> Result<()>| -> Result<Vec<ExportFile>> {
            let mut bytes = Vec::new();
            write(&mut bytes)?;
            let text = String::from_utf8(bytes)
                .map_err(|_| Error::InvalidArgument(format!("the {} export wrote non-UTF-8 text", self.name())))?;
            Ok(vec![ExportFile { name, text }])
        };
        match self {
            ExportFormat::Rapid => one(format!("{}.mod", settings.rapid.module), &|w| match input.simulation {
                Some(sim) => rapid::write_simulated(visits, sim, &settings.rapid, w),
                None => rapid::write(visits, &settings.rapid, w),
            }),
            ExportFormat::Gcode => one("appg_print.gcode".into(), &|w| {
                gcode::write(visits, input.path.lattice_options.strut_diameter, &settings.gcode, w)
            }),
            ExportFormat::Csv => one("path.csv".into(), &|w| csv::write(visits, w)),
            ExportFormat::Obj => one("lattice.obj".into(), &|w| {
                obj::write(visits, input.layers, input.graph, w)
            }),
            ExportFormat::Ply => one("lattice.ply".into(), &|w| ply::write(visits, input.layers, w)),
            ExportFormat::Krl => match input.simulation {
                Some(sim) => krl::KrlProgram::simulated(visits, sim, &settings.krl)?.files(),
                None => krl::KrlProgram::new(visits, &settings.krl)?.files(),
            },
        }
    }
}

impl ExportFormat {
    /// Writes `files` (this format's, made with `settings`) into the existing directory `dir`
    /// and returns their paths; a KRL export first removes the part files an earlier, longer
    /// one left.
    pub fn write_dir(
        self,
        files: &[ExportFile],
        settings: &ExportSettings,
        dir: &std::path::Path,
    ) -> Result<Vec<std::path::PathBuf>> {
        if self == ExportFormat::Krl {
            krl::remove_stale_parts(dir, &settings.krl.name, files)?;
        }
        write_files(dir, files)
    }
}

/// Writes `files` into the existing directory `dir`; returns their paths.
pub fn write_files(dir: &std::path::Path, files: &[ExportFile]) -> Result<Vec<std::path::PathBuf>> {
    files
        .iter()
        .map(|f| {
            let path = dir.join(&f.name);
            std::fs::write(&path, &f.text).map_err(|e| Error::Io {
                path: path.display().to_string(),
                message: format!("cannot write: {e}"),
            })?;
            Ok(path)
        })
        .collect()
}

/// The path as polylines: runs of consecutive moves of one kind (the move into visit `i` goes
/// from visit `i - 1` and has visit `i`'s kind).
pub fn kind_runs(visits: &[Visit]) -> Vec<(StrutKind, Vec<nalgebra::Point3<f64>>)> {
    let mut runs: Vec<(StrutKind, Vec<nalgebra::Point3<f64>>)> = Vec::new();
    for pair in visits.windows(2) {
        let [from, to] = [&pair[0], &pair[1]];
        match runs.last_mut() {
            Some((kind, points)) if *kind == to.kind => points.push(to.position),
            _ => runs.push((to.kind, vec![from.position, to.position])),
        }
    }
    runs
}

/// The name of layer curve `c` in geometry files: `layer_b{branch}_l{layer}` when the graph
/// gives its DataTree path, else `layer_{c}`.
pub fn layer_name(c: usize, graph: Option<&crate::graph_gen::CurveGraph>) -> String {
    match graph.and_then(|g| g.curve_path.get(c)) {
        Some([b, l]) => format!("layer_b{b}_l{l}"),
        None => format!("layer_{c}"),
    }
}

/// Turns a failed write into an `Error::Io` naming what was being written.
pub(crate) fn write_error(target: &str) -> impl Fn(std::io::Error) -> Error + '_ {
    move |e| Error::Io {
        path: target.to_string(),
        message: format!("write failed: {e}"),
    }
}

/// Refuses a path an export cannot write faithfully: empty, non-finite positions, speeds or
/// dwells, and tool axes that are not unit vectors. Names the first bad visit.
pub fn check_visits(visits: &[Visit]) -> Result<()> {
    if visits.is_empty() {
        return Err(Error::EmptyResult("the path has no visit to export".into()));
    }
    for (i, v) in visits.iter().enumerate() {
        if !v.position.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidArgument(format!("visit {i}: position is not finite")));
        }
        let n = v.tool_axis.norm();
        if !n.is_finite() || (n - 1.0).abs() > 1e-6 {
            return Err(Error::InvalidArgument(format!(
                "visit {i}: tool axis must be a unit vector, its length is {n}"
            )));
        }
        if !(v.speed.is_finite() && v.speed > 0.0) {
            return Err(Error::InvalidArgument(format!(
                "visit {i}: speed must be a finite number > 0 m/s, got {}",
                v.speed
            )));
        }
        if !(v.dwell.is_finite() && v.dwell >= 0.0) {
            return Err(Error::InvalidArgument(format!(
                "visit {i}: dwell must be a finite number >= 0 s, got {}",
                v.dwell
            )));
        }
    }
    Ok(())
}

/// `x` with `decimals` decimals, never printing "-0.000".
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// Splits `n` moves into consecutive parts of at most `max` moves (robot controllers refuse
/// very large programs).
pub(crate) fn parts(n: usize, max: usize) -> Vec<Range<usize>> {
    let max = max.max(1);
    (0..n.div_ceil(max)).map(|p| p * max..((p + 1) * max).min(n)).collect()
}

/// Checks a name that a robot language uses as an identifier (letters, digits, `_`, starting
/// with a letter, at most `max_len` characters).
pub(crate) fn check_identifier(what: &str, name: &str, max_len: usize) -> Result<()> {
    let mut chars = name.chars();
    let starts_with_letter = chars.next().is_some_and(|c| c.is_ascii_alphabetic());
    if starts_with_letter && name.len() <= max_len && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        Ok(())
    } else {
        Err(Error::InvalidArgument(format!(
            "{what} {name:?} must start with a letter, use only letters, digits and '_', and have at most {max_len} characters"
        )))
    }
}

#[cfg(test)]
pub(crate) mod test_data {
    //! A small hand-built path shared by the export tests: tilted and vertical tool axes,
    //! every strut kind, travels, two speeds and a dwell.
    use super::*;
    use nalgebra::{Point3, Vector3};

    pub fn visits() -> Vec<Visit> {
        let kinds = [
            StrutKind::Travel,
            StrutKind::HorizontalZigzag,
            StrutKind::Horizontal,
            StrutKind::VerticalZigzag,
            StrutKind::InclinedZigzag,
            StrutKind::Travel,
            StrutKind::Horizontal,
        ];
        kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| {
                let t = i as f64;
                let tilt = (t * 5.0).to_radians();
                Visit {
                    node: i as u32,
                    position: Point3::new(300.0 + 10.0 * t, -20.0 + 3.5 * t, 12.5 * t),
                    tool_axis: Vector3::new(-tilt.sin() * 0.6, tilt.sin() * 0.8, -tilt.cos()),
                    kind,
                    extrude: kind != StrutKind::Travel,
                    speed: if i < 4 { 0.03 } else { 0.05 },
                    dwell: if i == 3 { 0.5 } else { 0.0 },
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_has_no_negative_zero() {
        assert_eq!(fixed(-0.0001, 3), "0.000");
        assert_eq!(fixed(-1.26, 1), "-1.3");
        assert_eq!(fixed(2.0, 0), "2");
    }

    #[test]
    fn runs_group_consecutive_kinds() {
        let v = test_data::visits();
        let runs = kind_runs(&v);
        assert_eq!(runs.len(), 6);
        assert_eq!(runs.iter().map(|r| r.1.len() - 1).sum::<usize>(), v.len() - 1);
        assert_eq!(runs[0].0, StrutKind::HorizontalZigzag);
        assert_eq!(runs[0].1[0], v[0].position);
    }

    #[test]
    fn parts_cover_every_move_once() {
        assert_eq!(parts(5, 2), vec![0..2, 2..4, 4..5]);
        assert_eq!(parts(4, 4), vec![0..4]);
        assert!(parts(0, 3).is_empty());
    }

    #[test]
    fn bad_visits_are_named() {
        let mut v = test_data::visits();
        v[2].tool_axis *= 2.0;
        let e = check_visits(&v).unwrap_err().to_string();
        assert!(e.contains("visit 2"), "{e}");
        v[2].tool_axis /= 2.0;
        v[4].speed = f64::NAN;
        assert!(check_visits(&v).unwrap_err().to_string().contains("visit 4"));
        assert!(check_visits(&[]).is_err());
    }

    #[test]
    fn identifiers() {
        assert!(check_identifier("name", "appg_print", 24).is_ok());
        assert!(check_identifier("name", "1abc", 24).is_err());
        assert!(check_identifier("name", "a-b", 24).is_err());
        assert!(check_identifier("name", "abcdef", 5).is_err());
    }
}
