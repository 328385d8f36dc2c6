//! docs/options.md against the library: every field of the pipeline options and the export
//! settings has a row, every row is a field, and every documented default is the library's.

use appg::export::settings::ExportSettings;
use appg::options::{field_paths, from_value};
use appg::pipeline::PipelineOptions;
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;

/// The rows of the table under `heading`: field -> (default text, meaning).
fn rows(heading: &str) -> BTreeMap<String, (String, String)> {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/options.md")).expect("docs/options.md");
    let section = doc
        .split("\n## ")
        .find(|s| s.starts_with(heading))
        .unwrap_or_else(|| panic!("docs/options.md has no section {heading:?}"));
    section
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.trim().strip_prefix('|')?.strip_suffix('|')?.split(" | ").collect();
            let field = cells.first()?.trim().strip_prefix('`')?.strip_suffix('`')?;
            let default = cells.get(1)?.trim().trim_matches('`').to_string();
            Some((field.to_string(), (default, cells.get(2)?.trim().to_string())))
        })
        .collect()
}

fn at<'v>(value: &'v Value, field: &str) -> Option<&'v Value> {
    field.split('.').try_fold(value, |v, key| v.get(key))
}

/// A document holding `value` at the dotted `field` alone.
fn alone(field: &str, value: Value) -> Value {
    field.rsplit('.').fold(value, |inner, key| {
        Value::Object([(key.to_string(), inner)].into_iter().collect())
    })
}

fn documented<T: Serialize + DeserializeOwned + Default>(heading: &str) {
    let rows = rows(heading);
    let defaults = serde_json::to_value(T::default()).unwrap();
    for field in field_paths(&defaults) {
        let (default, meaning) = rows
            .get(&field)
            .unwrap_or_else(|| panic!("`{field}` has no row in docs/options.md ({heading})"));
        assert!(meaning.len() > 10, "`{field}` has no meaning in docs/options.md");
        let documented: Value = serde_json::from_str(default)
            .unwrap_or_else(|_| panic!("`{field}`: the documented default {default} is not JSON"));
        assert_eq!(
            Some(&documented),
            at(&defaults, &field),
            "`{field}`: documented default"
        );
    }
    for (field, (default, _)) in &rows {
        // A row that is no default field documents an alternative form (`{"count": n}`): it must
        // still be a field the options take.
        let sample = serde_json::from_str(default).unwrap_or(Value::from(30));
        if let Err(e) = from_value::<T>("options", alone(field, sample)) {
            assert!(
                !e.to_string().contains("unknown"),
                "`{field}` is documented but not a field: {e}"
            );
        }
    }
}

#[test]
fn every_pipeline_option_is_documented_with_its_default() {
    documented::<PipelineOptions>("Pipeline options");
}

#[test]
fn every_export_setting_is_documented_with_its_default() {
    documented::<ExportSettings>("Export settings");
}

#[test]
fn every_robot_cell_option_is_documented_with_its_default() {
    documented::<appg::robot::RobotOptions>("Robot cell options");
}

#[test]
fn every_structure_option_is_documented_with_its_default() {
    documented::<appg::structure::StructureOptions>("Structure options");
}

#[test]
fn a_misspelt_row_would_be_caught() {
    let e = from_value::<PipelineOptions>("options", alone("lattice.strut_mn", Value::from(12.0))).unwrap_err();
    assert!(e.to_string().contains("unknown field `strut_mn`"), "{e}");
}
