//! Builds every `ffi_tests/*.c` program against the cdylib cargo just built, runs it (exit 0 =
//! pass), and runs it again under valgrind memcheck, which must report 0 errors and 0 leaks.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

const CFLAGS: &[&str] = &["-std=c11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-g", "-O1"];

fn manifest_dir() -> PathBuf {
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
fn built_library() -> PathBuf {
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
fn target_profile_dir() -> PathBuf {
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

fn out_dir() -> PathBuf {
    target_profile_dir().join("ffi_tests")
}

struct Program {
    name: String,
    exe: PathBuf,
    scratch: PathBuf,
}

/// Compiles every ffi_tests/*.c once per test binary.
fn programs() -> &'static [Program] {
    static PROGRAMS: OnceLock<Vec<Program>> = OnceLock::new();
    PROGRAMS.get_or_init(|| {
        let out_dir = out_dir();
        std::fs::create_dir_all(&out_dir).expect("create output dir");
        // A private copy, taken now, so that a concurrent build elsewhere cannot swap it.
        let lib = out_dir.clone();
        std::fs::copy(built_library(), lib.join("libappg.so")).expect("copy libappg.so");
        let mut sources: Vec<PathBuf> = std::fs::read_dir(manifest_dir().join("ffi_tests"))
            .expect("read ffi_tests/")
            .map(|e| e.expect("dir entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "c"))
            .collect();
        sources.sort();
        assert!(!sources.is_empty(), "ffi_tests/ holds no C program");
        sources
            .into_iter()
            .map(|src| {
                let name = src.file_stem().unwrap().to_string_lossy().into_owned();
                let exe = out_dir.join(&name);
                let out = Command::new("cc")
                    .args(CFLAGS)
                    .arg(format!("-DAPPG_EXPECTED_VERSION=\"{}\"", env!("CARGO_PKG_VERSION")))
                    .arg("-I")
                    .arg(manifest_dir().join("include"))
                    .arg(&src)
                    .arg("-o")
                    .arg(&exe)
                    .arg("-L")
                    .arg(&lib)
                    .arg(format!("-Wl,-rpath,{}", lib.display()))
                    .args(["-lappg", "-lm"])
                    .output()
                    .expect("run cc");
                assert_ok(&out, &format!("compiling {}", src.display()));
                let scratch = out_dir.join(format!("{name}.scratch"));
                std::fs::create_dir_all(&scratch).expect("create scratch dir");
                Program { name, exe, scratch }
            })
            .collect()
    })
}

fn assert_ok(out: &Output, what: &str) {
    assert!(
        out.status.success(),
        "{what} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn c_programs_pass() {
    for p in programs() {
        let out = Command::new(&p.exe).arg(&p.scratch).output().expect("run C program");
        assert_ok(&out, &format!("ffi_tests/{}.c", p.name));
        print!("{}", String::from_utf8_lossy(&out.stdout));
    }
}

/// valgrind's exit code for an error it found (distinct from the programs' own failures).
const VALGRIND_ERROR: i32 = 97;

#[test]
fn c_programs_are_valgrind_clean() {
    for p in programs() {
        let out = Command::new("valgrind")
            .arg("--tool=memcheck")
            .arg(format!("--error-exitcode={VALGRIND_ERROR}"))
            .args(["--leak-check=full", "--show-leak-kinds=definite,indirect,possible"])
            .args([
                "--errors-for-leak-kinds=definite,indirect,possible",
                "--track-origins=yes",
            ])
            .arg(&p.exe)
            .arg(&p.scratch)
            .output()
            .expect("valgrind is installed (.ci/run installs it)");
        let log = String::from_utf8_lossy(&out.stderr);
        for line in log
            .lines()
            .filter(|l| l.contains("ERROR SUMMARY") || l.contains("definitely lost") || l.contains("All heap blocks"))
        {
            println!("valgrind {}: {}", p.name, line.split("== ").nth(1).unwrap_or(line));
        }
        assert_ok(&out, &format!("valgrind ffi_tests/{}.c", p.name));
        assert!(log.contains("ERROR SUMMARY: 0 errors"), "valgrind {}:\n{log}", p.name);
    }
}
