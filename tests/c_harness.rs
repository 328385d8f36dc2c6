//! Builds every `ffi_tests/*.c` program against the cdylib cargo just built, runs it (exit 0 =
//! pass), and runs it again under valgrind memcheck, which must report 0 errors and 0 leaks.

#[path = "support/native.rs"]
mod native;

use native::{assert_ok, manifest_dir, private_library, target_profile_dir};
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

const CFLAGS: &[&str] = &["-std=c11", "-Wall", "-Wextra", "-Wpedantic", "-Werror", "-g", "-O1"];

fn out_dir() -> PathBuf {
    target_profile_dir().join("ffi_tests")
}

/// A command for a C program (or valgrind running one). Cargo puts its target directories on
/// LD_LIBRARY_PATH, which outranks the programs' rpath and could load a stale libappg.so from there.
fn c_program(exe: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut cmd = Command::new(exe);
    cmd.env_remove("LD_LIBRARY_PATH");
    cmd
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
        let lib = private_library(&out_dir);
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

#[test]
fn c_programs_pass() {
    for p in programs() {
        let out = c_program(&p.exe).arg(&p.scratch).output().expect("run C program");
        assert_ok(&out, &format!("ffi_tests/{}.c", p.name));
        print!("{}", String::from_utf8_lossy(&out.stdout));
    }
}

/// valgrind's exit code for an error it found (distinct from the programs' own failures).
const VALGRIND_ERROR: i32 = 97;

#[test]
fn c_programs_are_valgrind_clean() {
    for p in programs() {
        let out = c_program("valgrind")
            .arg("--tool=memcheck")
            .arg(format!(
                "--suppressions={}",
                manifest_dir().join("ffi_tests/valgrind.supp").display()
            ))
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

/// ffi_tests/catalog.c writes the bad-input catalog as it checks it; docs/bad-input-catalog.md must
/// be that output (`APPG_UPDATE_CATALOG=1` rewrites it).
#[test]
fn bad_input_catalog_is_current() {
    let p = programs()
        .iter()
        .find(|p| p.name == "catalog")
        .expect("ffi_tests/catalog.c");
    let out = c_program(&p.exe).arg(&p.scratch).output().expect("run the catalog");
    assert_ok(&out, "ffi_tests/catalog.c");
    let fresh = std::fs::read_to_string(p.scratch.join("bad-input-catalog.md")).expect("the catalog it wrote");
    let rows = fresh
        .lines()
        .filter(|l| l.starts_with("| ") && l.contains("`APPG_STATUS_"))
        .count();
    assert!(rows >= 30, "the catalog has {rows} cases, fewer than 30");
    let readme = std::fs::read_to_string(manifest_dir().join("README.md")).expect("README.md");
    assert!(
        readme.contains(&format!("the C harness feeds the ABI ({rows} cases)")),
        "README.md must give the catalog's {rows} cases"
    );
    let doc = manifest_dir().join("docs/bad-input-catalog.md");
    if std::env::var_os("APPG_UPDATE_CATALOG").is_some_and(|v| v == "1") {
        std::fs::write(&doc, &fresh).expect("write docs/bad-input-catalog.md");
        return;
    }
    let current = std::fs::read_to_string(&doc).unwrap_or_default();
    assert!(
        current == fresh,
        "docs/bad-input-catalog.md is stale: regenerate it with `APPG_UPDATE_CATALOG=1 cargo test --release --test c_harness`"
    );
    println!("bad-input catalog: {rows} cases");
}

/// Every function of the header with an output (a handle, a value, a buffer's length) has its
/// failing call in ffi_tests/outputs.c, which checks the failure clears it.
#[test]
fn every_output_of_the_header_is_checked_for_clearing() {
    let header = std::fs::read_to_string(manifest_dir().join("include/appg.h")).expect("include/appg.h");
    let outputs = std::fs::read_to_string(manifest_dir().join("ffi_tests/outputs.c")).expect("ffi_tests/outputs.c");
    let mut missing = Vec::new();
    let mut seen = 0;
    for declaration in header.split(';') {
        let Some(start) = declaration.find("appg_status appg_") else {
            continue;
        };
        let declaration = &declaration[start + "appg_status ".len()..];
        let Some((name, params)) = declaration.split_once('(') else {
            continue;
        };
        // Outputs: a pointer to a handle pointer other than the error, or a pointer to a count,
        // a value or a struct that is not `const`.
        let has_output = params.split(',').map(str::trim).any(|p| {
            let written = !p.starts_with("const") && p.contains('*');
            written && !p.contains("appg_error") && !p.starts_with("char *") && !p.starts_with("void *")
        });
        if has_output {
            seen += 1;
            if !outputs.contains(&format!("{name}(")) {
                missing.push(name.to_string());
            }
        }
    }
    assert!(
        seen > 60,
        "only {seen} functions with outputs read from the header: the scan is broken"
    );
    assert!(missing.is_empty(), "ffi_tests/outputs.c does not check: {missing:?}");
}
