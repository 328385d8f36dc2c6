//! The robot and printer settings of the exports as one JSON document,
//! `{"krl": {...}, "rapid": {...}, "gcode": {...}}`: tool, base and extruder output of the KUKA
//! program, tool, work object and signal of the ABB one, filament and strut of the G-code. Fields
//! missing take their defaults; an unknown field is an error naming it, so a misspelt setting never
//! silently falls back to a default on the robot.

use super::gcode::GcodeOptions;
use super::krl::KrlOptions;
use super::rapid::RapidOptions;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ExportSettings {
    pub krl: KrlOptions,
    pub rapid: RapidOptions,
    pub gcode: GcodeOptions,
}

impl ExportSettings {
    /// Parses the settings document (see the module documentation).
    pub fn from_json(text: &str) -> Result<Self> {
        let settings: Self = crate::options::from_json("export settings", text)?;
        settings.validate()?;
        Ok(settings)
    }

    /// Refuses values no controller would take (a tool index beyond 32, a zero flow, ...), naming
    /// the setting, before any program is written.
    pub fn validate(&self) -> Result<()> {
        self.krl.check()?;
        self.rapid.check()?;
        self.gcode.check()
    }

    /// Reads the settings document from a file.
    pub fn load(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: format!("cannot read the export settings: {e}"),
        })?;
        Self::from_json(&text).map_err(|e| match e {
            Error::InvalidArgument(m) => Error::InvalidArgument(format!("{}: {m}", path.display())),
            other => other,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn partial_settings_keep_the_defaults() {
        let s = ExportSettings::from_json(r#"{"krl": {"tool": 3, "extruder_output": 17}, "gcode": {"flow": 0.9}}"#)
            .unwrap();
        assert_eq!((s.krl.tool, s.krl.extruder_output), (3, 17));
        assert_eq!(s.krl.base, KrlOptions::default().base);
        assert_eq!(s.gcode.flow, 0.9);
        assert_eq!(s.rapid, RapidOptions::default());
        assert_eq!(ExportSettings::from_json("{}").unwrap(), ExportSettings::default());
    }

    #[test]
    fn misspelt_or_mistyped_settings_are_refused_by_name() {
        for (json, needle) in [
            (r#"{"krl": {"tool_number": 3}}"#, "unknown field `tool_number`"),
            (r#"{"kuka": {}}"#, "unknown field `kuka`"),
            (r#"{"krl": {"tool": -1}}"#, "invalid value"),
            (r#"{"rapid": {"zone": 5}}"#, "invalid type"),
            ("not json", "expected"),
        ] {
            let e = ExportSettings::from_json(json).unwrap_err().to_string();
            assert!(e.contains("export settings") && e.contains(needle), "{json}: {e}");
        }
    }

    #[test]
    fn values_no_controller_takes_are_refused_before_writing() {
        for (json, needle) in [
            (r#"{"krl": {"tool": 33}}"#, "KRL tool index must be 1..32, got 33"),
            (r#"{"krl": {"name": "1bad"}}"#, "KRL program name"),
            (r#"{"gcode": {"flow": 0}}"#, "G-code flow"),
        ] {
            let e = ExportSettings::from_json(json).unwrap_err().to_string();
            assert!(e.contains(needle), "{json}: {e}");
        }
    }
}
