//! The checked-in C header is what the pinned cbindgen makes of src/ffi, and it compiles alone
//! as C11 and as C++.

use std::path::{Path, PathBuf};
use std::process::Command;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn header_path() -> PathBuf {
    crate_dir().join("include/appg.h")
}

fn generated() -> String {
    let mut out = Vec::new();
    // Only src/ffi is the ABI: parsing the whole crate would export the core's public constants.
    let config = cbindgen::Config::from_file(crate_dir().join("cbindgen.toml")).expect("read cbindgen.toml");
    cbindgen::Builder::new()
        .with_config(config)
        .with_src(crate_dir().join("src/ffi/mod.rs"))
        .generate()
        .expect("cbindgen parses src/ffi")
        .write(&mut out);
    String::from_utf8(out).expect("cbindgen writes UTF-8")
}

#[test]
fn checked_in_header_is_current() {
    let fresh = generated();
    let path = header_path();
    if std::env::var_os("APPG_UPDATE_HEADER").is_some_and(|v| v == "1") {
        std::fs::write(&path, &fresh).expect("write include/appg.h");
        return;
    }
    let current = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        current == fresh,
        "include/appg.h is stale: regenerate it with `APPG_UPDATE_HEADER=1 cargo test --test header`"
    );
}

/// Compiles a translation unit that only includes the header.
fn compile_alone(compiler: &str, args: &[&str], header: &Path) {
    let out = Command::new(compiler)
        .args(args)
        .args(["-Wall", "-Wextra", "-Wpedantic", "-Werror", "-fsyntax-only", "-I"])
        .arg(header.parent().unwrap())
        .arg("-")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .and_then(|mut child| {
            use std::io::Write;
            child
                .stdin
                .take()
                .unwrap()
                .write_all(b"#include \"appg.h\"\nint appg_header_ok;\n")?;
            child.wait_with_output()
        })
        .unwrap_or_else(|e| panic!("cannot run {compiler}: {e}"));
    assert!(
        out.status.success(),
        "{compiler} {args:?} rejects include/appg.h:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn header_compiles_as_c11() {
    compile_alone("cc", &["-std=c11", "-x", "c"], &header_path());
}

#[test]
fn header_compiles_as_cpp() {
    compile_alone("c++", &["-std=c++11", "-x", "c++"], &header_path());
}
