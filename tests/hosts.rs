//! The host bindings' tests: the C# binding (compiled with `mcs`, run with `mono`) and the Python
//! ctypes binding (plain `python3`, and again under valgrind memcheck), each run against the cdylib
//! cargo just built. The Rust library writes a reference file first (`key v1 v2 ...` lines) with
//! the input and what each stage computes on it, and the host tests compare their results with it.
//!
//! A missing `mcs`/`mono`/`python3`/`valgrind` skips that test with a message, unless
//! `APPG_REQUIRE_HOSTS=1` (set by `.ci/run`), where it fails.

use appg::mesh::Mesh;
use std::fmt::Write as _;
#[path = "support/native.rs"]
mod native;

use native::{assert_ok, manifest_dir, private_library, target_profile_dir};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// This run's cdylib, copied privately once.
fn lib_dir() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| private_library(&target_profile_dir().join("hosts_lib")))
        .clone()
}

fn scratch() -> PathBuf {
    let dir = lib_dir().join("hosts_tests");
    std::fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

/// Whether `tool` runs; when it does not, the test is skipped (or fails under APPG_REQUIRE_HOSTS=1).
fn have(tool: &str, version_arg: &str) -> bool {
    let found = Command::new(tool)
        .arg(version_arg)
        .output()
        .is_ok_and(|o| o.status.success());
    if !found {
        let required = std::env::var("APPG_REQUIRE_HOSTS").is_ok_and(|v| v == "1");
        assert!(
            !required,
            "`{tool}` is not installed but APPG_REQUIRE_HOSTS=1 (.ci/run installs it)"
        );
        eprintln!("SKIPPED: `{tool}` is not installed (apt-get install mono-mcs mono-runtime python3 valgrind)");
    }
    found
}

/// An open cylinder of `nu` x `nv` quads, radius 1, height 1, axis z (ffi_tests/check.h's).
fn cylinder(nu: u32, nv: u32) -> (Vec<f64>, Vec<u32>, Vec<u32>) {
    let mut xyz = Vec::new();
    for j in 0..=nv {
        for i in 0..nu {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(nu);
            xyz.extend([a.cos(), a.sin(), f64::from(j) / f64::from(nv)]);
        }
    }
    let mut indices = Vec::new();
    for j in 0..nv {
        for i in 0..nu {
            let (a, b) = (j * nu + i, j * nu + (i + 1) % nu);
            indices.extend([a, b, b + nu, a + nu]);
        }
    }
    let sizes = vec![4; (nu * nv) as usize];
    (xyz, indices, sizes)
}

struct Reference(String);

impl Reference {
    fn put<T: std::fmt::Debug>(&mut self, key: &str, values: impl IntoIterator<Item = T>) {
        self.0.push_str(key);
        for v in values {
            write!(self.0, " {v:?}").unwrap();
        }
        self.0.push('\n');
    }
}

/// Writes the reference file once per test binary and returns its path.
fn reference() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let mut r = Reference(String::new());
        r.put("abi_version", [1u32]);
        let (xyz, indices, sizes) = cylinder(16, 4);
        let mesh = Mesh::from_flat(&xyz, &indices, &sizes).expect("reference mesh");
        r.put("mesh.xyz", &xyz);
        r.put("mesh.indices", &indices);
        r.put("mesh.face_sizes", &sizes);
        r.put("mesh.n_vertices", [mesh.n_vertices()]);
        r.put("mesh.n_triangles", [mesh.n_triangles()]);
        r.put("mesh.n_faces", [mesh.n_faces()]);
        r.put("mesh.n_boundary_loops", [mesh.boundary_loops().len()]);
        r.put("mesh.triangles", mesh.triangles().iter().flatten());
        r.put("mesh.triangle_faces", mesh.triangle_face());
        let loops = mesh.boundary_loops();
        r.put("mesh.loop_vertices", loops.iter().flat_map(|l| &l.vertices));
        r.put(
            "mesh.loop_offsets",
            std::iter::once(0).chain(loops.iter().scan(0, |n, l| {
                *n += l.vertices.len();
                Some(*n)
            })),
        );
        r.put("mesh.loop_perimeters", loops.iter().map(|l| l.perimeter));
        let path = scratch().join("reference.txt");
        std::fs::write(&path, r.0).expect("write reference");
        path
    })
}

fn csharp_program() -> PathBuf {
    let root = manifest_dir().join("bindings/csharp");
    let sources = ["src", "tests"].into_iter().flat_map(|d| {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(d))
            .expect("read bindings/csharp")
            .map(|e| e.expect("dir entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "cs"))
            .collect();
        files.sort();
        files
    });
    let exe = scratch().join("AppgTests.exe");
    let out = Command::new("mcs")
        .args(["-warnaserror", "-debug", "-r:System.Core.dll"])
        .arg(format!("-out:{}", exe.display()))
        .args(sources)
        .output()
        .expect("run mcs");
    assert_ok(&out, "mcs (compiling bindings/csharp)");
    exe
}

/// Runs `cmd` with the library reachable only through the binding's own locating code.
fn isolated(mut cmd: Command) -> Output {
    cmd.env_remove("LD_LIBRARY_PATH").output().expect("run host test")
}

#[test]
fn csharp_binding_under_mono() {
    if !have("mcs", "--version") || !have("mono", "--version") {
        return;
    }
    let exe = csharp_program();
    let mut cmd = Command::new("mono");
    cmd.arg("--debug").arg(&exe).arg(reference()).arg(lib_dir());
    let out = isolated(cmd);
    assert_ok(&out, "bindings/csharp tests under mono");
    print!("{}", String::from_utf8_lossy(&out.stdout));
}

/// The interpreter for the Python tests: `$APPG_PYTHON`, else `python3`.
fn python() -> String {
    std::env::var("APPG_PYTHON").unwrap_or_else(|_| "python3".into())
}

/// Runs the Python tests with `runner` (an interpreter, or valgrind + interpreter).
fn python_test(mut runner: Command) -> Output {
    runner
        .arg(manifest_dir().join("bindings/python/test_appg.py"))
        .env("APPG_REFERENCE", reference())
        .env("APPG_LIBRARY", lib_dir().join("libappg.so"));
    isolated(runner)
}

#[test]
fn python_binding() {
    if !have(&python(), "--version") {
        return;
    }
    let out = python_test(Command::new(python()));
    assert_ok(&out, "bindings/python/test_appg.py");
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(log.contains("\nOK"), "the Python tests did not all run:\n{log}");
    assert!(!log.contains("skipped"), "the Python tests were skipped:\n{log}");
}

/// valgrind's exit code for an error it found (distinct from the tests' own failures).
const VALGRIND_ERROR: i32 = 97;

/// The Python tests under memcheck with the CPython suppressions valgrind ships. The interpreter
/// is Debian's (`/usr/bin/python3`, which the suppressions are written for; $APPG_VALGRIND_PYTHON
/// overrides it): a pyenv-built CPython reports uninitialised reads inside its own int code.
#[test]
fn python_binding_is_valgrind_clean() {
    let python = std::env::var("APPG_VALGRIND_PYTHON").unwrap_or_else(|_| "/usr/bin/python3".into());
    if !have("valgrind", "--version") || !have(&python, "--version") {
        return;
    }
    let mut cmd = Command::new("valgrind");
    cmd.arg("--tool=memcheck")
        .arg(format!("--error-exitcode={VALGRIND_ERROR}"))
        .args(["--leak-check=full", "--show-leak-kinds=definite,indirect"])
        .args(["--errors-for-leak-kinds=definite,indirect"])
        .arg("--suppressions=/usr/lib/valgrind/python3.supp")
        .env("PYTHONMALLOC", "malloc")
        .arg(&python);
    let out = python_test(cmd);
    let log = String::from_utf8_lossy(&out.stderr);
    for line in log
        .lines()
        .filter(|l| l.contains("ERROR SUMMARY") || l.contains("definitely lost") || l.contains("indirectly lost"))
    {
        println!("valgrind python: {}", line.split("== ").nth(1).unwrap_or(line));
    }
    assert_ok(&out, "valgrind bindings/python/test_appg.py");
    assert!(log.contains("ERROR SUMMARY: 0 errors"), "valgrind python:\n{log}");
    assert!(log.contains("\nOK"), "the Python tests did not all run:\n{log}");
}
