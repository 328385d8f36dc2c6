//! Every closed list the ABI numbers (statuses, strut kinds, export formats and the options'
//! enums) is the same in the C# and the Python binding as in include/appg.h (whose constants the
//! library checks against its own lists at compile time, and tests/header.rs against the code).

use std::collections::BTreeMap;

fn read(path: &str) -> String {
    std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path))
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Each list: the header's prefix, and the C# and Python enum names.
const LISTS: &[(&str, &str)] = &[
    ("APPG_STATUS_", "Status"),
    ("APPG_STRUT_", "StrutKind"),
    ("APPG_EXPORT_", "ExportFormat"),
    ("APPG_HEAT_BOUNDARY_", "HeatBoundary"),
    ("APPG_FIELD_", "FieldKind"),
    ("APPG_SPACING_", "SpacingKind"),
    ("APPG_OFFSET_", "OffsetMode"),
    ("APPG_WEAVE_", "WeavePattern"),
    ("APPG_DENSITY_", "WeaveDensity"),
    ("APPG_RESOLUTION_", "ResolutionKind"),
    ("APPG_PROTOTYPE_", "Prototype"),
    ("APPG_UNIT_", "LengthUnit"),
    ("APPG_ORDER_RULES_", "OrderRules"),
    ("APPG_ROBOT_ISSUE_", "RobotIssueKind"),
    ("APPG_LEVEL_", "IssueLevel"),
];

/// `NAME_SUFFIX -> value` of the header's constants (`#define` and enum members) with `prefix`.
fn header_list(header: &str, prefix: &str) -> BTreeMap<String, i64> {
    header
        .lines()
        .filter_map(|l| {
            let l = l.trim().trim_start_matches("#define ").trim_end_matches(',');
            let (name, value) = l.split_once([' ', '='])?;
            let name = name.trim().strip_prefix(prefix)?;
            // APPG_STATUS_ is also the prefix of APPG_STATUS_OK's mentions in comments.
            let value = value.trim().trim_start_matches('=').trim().parse().ok()?;
            Some((name.to_string(), value))
        })
        .collect()
}

/// `HORIZONTAL_ZIGZAG` -> `HorizontalZigzag`.
fn pascal(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_string() + &c.as_str().to_lowercase())
                .unwrap_or_default()
        })
        .collect()
}

/// The `Member = value` lines of the enum that `opening` starts in `source`: its indented lines
/// up to the first that closes it (C# `}`, Python: back to column 0), comments, braces and
/// docstrings skipped.
fn enum_members(source: &str, opening: &str) -> Option<BTreeMap<String, i64>> {
    let start = source.find(opening)?;
    let members = source[start + opening.len()..]
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .take_while(|l| l.starts_with(char::is_whitespace) && l.trim() != "}")
        .map(str::trim)
        .filter(|l| *l != "{" && !l.starts_with("//") && !l.starts_with('#') && !l.starts_with("\"\"\""))
        .filter_map(|l| {
            let (name, value) = l.trim_end_matches(',').split_once('=')?;
            Some((name.trim().to_string(), value.trim().parse().ok()?))
        })
        .collect();
    Some(members)
}

#[test]
fn the_bindings_list_what_the_header_lists() {
    let header = read("include/appg.h");
    let mut csharp_files: Vec<_> =
        std::fs::read_dir(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("bindings/csharp/src"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
    csharp_files.sort();
    let csharp: String = csharp_files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect();
    let python = read("bindings/python/appg.py");
    for (prefix, name) in LISTS {
        let expected = header_list(&header, prefix);
        assert!(!expected.is_empty(), "the header has no {prefix}* constants");
        let cs: BTreeMap<String, i64> = expected.keys().map(|k| (pascal(k), expected[k])).collect();
        let cs_found = enum_members(&csharp, &format!("public enum {name} "))
            .or_else(|| enum_members(&csharp, &format!("public enum {name}\n")))
            .unwrap_or_else(|| panic!("the C# binding has no enum {name}"));
        assert_eq!(cs_found, cs, "C# enum {name} against the header's {prefix}*");
        let py_found = enum_members(&python, &format!("class {name}(enum.IntEnum):"))
            .unwrap_or_else(|| panic!("the Python binding has no class {name}(enum.IntEnum)"));
        assert_eq!(py_found, expected, "Python {name} against the header's {prefix}*");
    }
}

#[test]
fn a_missing_member_is_seen() {
    let source = "class StrutKind(enum.IntEnum):\n    HORIZONTAL = 1\n\n\nX = 2\n";
    let found = enum_members(source, "class StrutKind(enum.IntEnum):").unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(pascal("HORIZONTAL_ZIGZAG"), "HorizontalZigzag");
}
