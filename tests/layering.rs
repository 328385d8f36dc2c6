//! The module layering: a stage uses only the stages before it and the shared modules below all
//! of them; the orchestrator uses the stages; the exports and pictures use the orchestrator; the
//! ABI and the CLI sit on top. Read from the source: every `crate::<module>` a file names outside
//! its comments and its tests.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Each module's floor; a module may name only modules on lower floors (or its own).
const FLOORS: &[(&str, u32)] = &[
    ("error", 0),
    ("options", 1),
    ("monitor", 1),
    ("mesh", 2),
    ("prototype", 3),
    ("heat_method", 3),
    ("slicing", 4),
    ("graph_gen", 5),
    ("dfs", 6),
    ("curve_adjust", 7),
    ("lattice", 8),
    ("path", 9),
    // The checks of what the path generation made.
    ("robot", 10),
    ("structure", 10),
    ("pipeline", 20),
    ("export", 21),
    ("render", 22),
    ("ffi", 30),
];

fn floor(module: &str) -> Option<u32> {
    FLOORS.iter().find(|(m, _)| *m == module).map(|(_, f)| *f)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The modules `crate::<name>` a source names in its code (comments and the test module left out).
fn named_modules(source: &str) -> BTreeSet<String> {
    let code = source.split("#[cfg(test)]").next().unwrap_or_default();
    let mut names = BTreeSet::new();
    for line in code.lines().map(|l| l.split("//").next().unwrap_or_default()) {
        for (i, _) in line.match_indices("crate::") {
            let name: String = line[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            names.insert(name);
        }
    }
    names
}

#[test]
fn no_module_names_a_module_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut checked = 0;
    let mut wrong = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&src).unwrap();
        let module = relative
            .components()
            .next()
            .and_then(|c| c.as_os_str().to_str())
            .unwrap_or_default()
            .trim_end_matches(".rs");
        if matches!(module, "lib" | "main" | "cli") {
            continue;
        }
        let own = floor(module).unwrap_or_else(|| panic!("src/{module} has no floor in tests/layering.rs"));
        for name in named_modules(&std::fs::read_to_string(file).unwrap()) {
            let Some(theirs) = floor(&name) else { continue };
            checked += 1;
            if name != module && theirs >= own {
                wrong.push(format!("{} names crate::{name}", relative.display()));
            }
        }
    }
    assert!(checked > 100, "only {checked} references read: the scan is broken");
    assert!(wrong.is_empty(), "arrows running up or sideways:\n{}", wrong.join("\n"));
}

#[test]
fn the_scan_sees_code_and_skips_comments_and_tests() {
    let source = "use crate::path::Path;\n// crate::ffi in a comment\nfn f() {}\n#[cfg(test)]\nmod tests { use crate::pipeline; }\n";
    assert_eq!(named_modules(source), BTreeSet::from(["path".to_string()]));
}
