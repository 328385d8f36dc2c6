//! What the tests that drive native hosts (C harness, C#, Python) share: finding the cdylib this
//! test run built, and checking a child process's exit.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn manifest_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The functions the checked-in header declares.
fn header_functions() -> Vec<String> {
    let header = std::fs::read_to_string(manifest_dir().join("include/appg.h")).expect("read include/appg.h");
    header
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '('))
        .filter_map(|w| w.strip_suffix('('))
        .filter(|w| w.starts_with("appg_"))
        .map(str::to_string)
        .collect()
}

/// Whether the shared library at `path` defines every function of the header.
fn exports_header(path: &Path) -> bool {
    let Ok(out) = Command::new("nm").args(["-D", "--defined-only"]).arg(path).output() else {
        return false;
    };
    let symbols = String::from_utf8_lossy(&out.stdout);
    let defined: std::collections::HashSet<&str> =
        symbols.lines().filter_map(|l| l.split_whitespace().nth(2)).collect();
    header_functions().iter().all(|f| defined.contains(f.as_str()))
}

/// The cdylib cargo built for this test run: next to the test executable (in `deps/`) or in its
/// profile directory; the first that exports the whole header. (A build directory shared with
/// another checkout of appg can hold that checkout's library.)
pub fn built_library() -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    let deps = exe.parent().expect("the test executable has a directory");
    let candidates = [deps, deps.parent().unwrap_or(deps), &target_profile_dir()];
    candidates
        .iter()
        .map(|d| d.join("libappg.so"))
        .find(|p| p.is_file() && exports_header(p))
        .unwrap_or_else(|| {
            panic!(
                "no libappg.so next to {deps:?} exports every function of include/appg.h: another checkout \
                 sharing the build directory may have replaced it; `touch src/lib.rs` and rerun"
            )
        })
}

/// This checkout's `target/<profile>`: a build directory may be shared between checkouts.
pub fn target_profile_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest_dir().join("target"));
    let exe = std::env::current_exe().expect("current_exe");
    let profile = exe
        .parent()
        .and_then(Path::parent)
        .and_then(Path::file_name)
        .expect("profile");
    target.join(profile)
}

/// A private copy of the cdylib in `dir`, taken now, so that a concurrent build cannot swap it.
pub fn private_library(dir: &Path) -> PathBuf {
    std::fs::create_dir_all(dir).expect("create output dir");
    std::fs::copy(built_library(), dir.join("libappg.so")).expect("copy libappg.so");
    dir.to_path_buf()
}

pub fn assert_ok(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
