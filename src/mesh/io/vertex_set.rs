//! compas_slicer's `boundaryLOW.json` / `boundaryHIGH.json`: a JSON list of vertex indices, as
//! its `utils.save_to_json` writes a Python list.

use super::{parse_error, read_file, Location};
use crate::error::Result;
use std::path::Path;

/// Reads a JSON list of vertex indices (integers >= 0; integral floats such as `12.0` pass).
pub fn read_vertex_set_json(path: impl AsRef<Path>) -> Result<Vec<u32>> {
    let path = path.as_ref();
    parse_vertex_set_json(&read_file(path)?, &path.display().to_string())
}

/// Parses a JSON list of vertex indices; `path` names the source in errors.
pub fn parse_vertex_set_json(data: &[u8], path: &str) -> Result<Vec<u32>> {
    let value: serde_json::Value = serde_json::from_slice(data).map_err(|e| {
        // serde_json appends the position to its message; the location carries the line.
        let message = e.to_string();
        let suffix = format!(" at line {} column {}", e.line(), e.column());
        let message = message.strip_suffix(&suffix).unwrap_or(&message);
        parse_error(
            path,
            Location::Line(e.line()),
            format!("{message} (column {})", e.column()),
        )
    })?;
    let at = Location::Line(1);
    let list = value
        .as_array()
        .ok_or_else(|| parse_error(path, at, "expected a JSON list of vertex indices, e.g. [0, 1, 2]"))?;
    list.iter()
        .enumerate()
        .map(|(k, item)| {
            item.as_u64()
                .or_else(|| {
                    item.as_f64()
                        .filter(|f| f.fract() == 0.0 && *f >= 0.0)
                        .map(|f| f as u64)
                })
                .and_then(|v| u32::try_from(v).ok())
                .ok_or_else(|| {
                    parse_error(
                        path,
                        at,
                        format!("list item {k} is {item}, not a vertex index (an integer >= 0)"),
                    )
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn reads_compas_slicer_lists() {
        assert_eq!(
            parse_vertex_set_json(b"[3, 1, 2.0]\n", "b.json").unwrap(),
            vec![3, 1, 2]
        );
        let e = parse_vertex_set_json(b"[3, -1]", "b.json").unwrap_err();
        assert_eq!(
            e,
            Error::Parse {
                path: "b.json".into(),
                location: "line 1".into(),
                message: "list item 1 is -1, not a vertex index (an integer >= 0)".into()
            }
        );
        let e = parse_vertex_set_json(b"[1,\n2,\n", "b.json").unwrap_err();
        assert!(
            matches!(e, Error::Parse { ref location, .. } if location == "line 3"),
            "{e:?}"
        );
    }
}
