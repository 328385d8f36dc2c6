//! The host bindings' tests: the C# binding (compiled with `mcs`, run with `mono`) and the Python
//! ctypes binding (plain `python3`, and again under valgrind memcheck), each run against the cdylib
//! cargo just built. The Rust library writes a reference file first (`key v1 v2 ...` lines) with
//! the input and what each stage computes on it, and the host tests compare their results with it.
//!
//! A missing `mcs`/`mono`/`python3`/`valgrind` skips that test with a message, unless
//! `APPG_REQUIRE_HOSTS=1` (set by `.ci/run`), where it fails.

use appg::lattice::StrutKind;
use appg::mesh::Mesh;
use appg::options::Vocabulary;
use appg::pipeline::{self, PipelineOptions};
use appg::prototype::{self, PrototypeOptions, Resolution};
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

    /// Doubles as their IEEE bits, for the hosts to compare bit for bit.
    fn put_bits(&mut self, key: &str, values: impl IntoIterator<Item = impl std::borrow::Borrow<f64>>) {
        self.put(key, values.into_iter().map(|v| v.borrow().to_bits()));
    }
}

/// `APPG_ABI_VERSION` as the checked-in header defines it: the bindings must declare the same.
fn header_abi_version() -> u32 {
    let header = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("include/appg.h")).expect("header");
    header
        .lines()
        .find_map(|l| l.strip_prefix("#define APPG_ABI_VERSION "))
        .and_then(|v| v.trim().parse().ok())
        .expect("APPG_ABI_VERSION in include/appg.h")
}

/// Writes the reference file once per test binary and returns its path.
fn reference() -> &'static Path {
    static PATH: OnceLock<PathBuf> = OnceLock::new();
    PATH.get_or_init(|| {
        let mut r = Reference(String::new());
        r.put("abi_version", [header_abi_version()]);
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
        chain_reference(&mut r);
        cyclic_reference(&mut r);
        let path = scratch().join("reference.txt");
        std::fs::write(&path, r.0).expect("write reference");
        path
    })
}

/// Edges around the root of the chain's two-branch prototype: coarse, so that the whole chain
/// stays quick under valgrind.
const CHAIN_SEGMENTS: u32 = 16;

/// What every stage computes on the two-branch prototype with default options, via the pipeline.
fn chain_reference(r: &mut Reference) {
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(CHAIN_SEGMENTS),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::two_branch(&options).expect("two-branch prototype");
    let result = pipeline::run(&mesh, &PipelineOptions::default()).expect("pipeline on the prototype");
    r.put("chain.segments", [CHAIN_SEGMENTS]);
    r.put("chain.n_vertices", [mesh.n_vertices()]);
    r.put("chain.n_triangles", [mesh.n_triangles()]);
    r.put("chain.source", &result.source_sinks.source);
    r.put("chain.n_sinks", [result.source_sinks.sinks.len()]);
    r.put("chain.n_levels", [result.raw_layers.levels.len()]);
    r.put("chain.n_curves", [result.raw_layers.curves.len()]);
    r.put("chain.n_edges", [result.graph.edges.len()]);
    r.put("chain.n_branches", [result.graph.branches.len()]);
    r.put("chain.joints", &result.graph.joints);
    r.put("chain.order", &result.order.curves);
    r.put("chain.jumps", &result.order.jumps);
    r.put("chain.n_nodes", [result.lattice.nodes.len()]);
    r.put("chain.n_struts", [result.lattice.struts.len()]);
    r.put("chain.n_visits", [result.path.visits.len()]);
    // Each joint's parent curve, then its children's first curves, all joints one after another.
    let joint_curves = result
        .lattice
        .joints
        .iter()
        .flat_map(|j| std::iter::once(j.parent_curve).chain(j.children.iter().map(|c| c.0)));
    r.put("chain.lattice_joints", joint_curves);
    r.put("chain.n_lattice_joints", [result.lattice.joints.len()]);
    r.put("chain.n_merges", [result.lattice.merges.len()]);
    r.put("chain.n_lattice_warnings", [result.lattice.warnings.len()]);
    r.put_bits("chain.sink_values", &result.field.sink_values);
    r.put("chain.sink_layers", &result.field.sink_layers);
    r.put_bits("chain.levels", &result.raw_layers.levels);
    r.put("chain.branch_parents", result.graph.branches.iter().map(branch_parent));
    r.put("chain.n_cycles", [result.topology.cycles.len()]);
    r.put_bits("chain.jump_travel", [result.order.jump_travel]);
    r.put(
        "chain.strut_kinds",
        result.lattice.struts.iter().map(|s| StrutKind::code(s.kind)),
    );
    r.put(
        "chain.visit_kinds",
        result.path.visits.iter().map(|v| StrutKind::code(v.kind)),
    );
    r.put_bits("chain.visit_xyz", result.path.visit_xyz());
    r.put_bits("chain.visit_axes", result.path.visit_axes());
    let mut csv = Vec::new();
    appg::export::csv::write(&result.path.visits, &mut csv).expect("CSV export");
    r.put("chain.csv_bytes", [csv.len()]);
    // Issue 11's two regressions, for the hosts to see through the ABI: a count resolved by the
    // field, and the lattice's strut range reaching the path's report.
    let mut counted = PipelineOptions::default();
    counted.field.spacing = appg::heat_method::LayerSpacing::Count(COUNT_LEVELS);
    let counted = pipeline::run(&mesh, &counted).expect("pipeline with a layer count");
    r.put("count.levels", [COUNT_LEVELS]);
    r.put_bits("count.interval", [counted.field.layer_interval]);
    let mut narrow = PipelineOptions::default();
    narrow.lattice.strut_min = STRUT_MIN;
    let narrow = pipeline::run(&mesh, &narrow).expect("pipeline with a narrow strut range");
    r.put("strut14.min", [STRUT_MIN]);
    r.put("strut14.violations", [narrow.path.report.violations.len()]);
    let mut sparse = PipelineOptions::default();
    sparse.lattice.density = appg::lattice::WeaveDensity::Sparse;
    let sparse = pipeline::run(&mesh, &sparse).expect("pipeline at the sparse density");
    r.put("sparse.n_struts", [sparse.lattice.struts.len()]);
    r.put("sparse.violations", [sparse.path.report.violations.len()]);
}

/// Two branches rejoining into one (a diamond, genus 1), as the skeleton arrays of
/// `appg_prototype_from_cyclic_skeleton`: per node its position, tube radius and parent (the
/// root's `u32::MAX`), and one link from arm 3's top to node 4 above the split.
const DIAMOND_XYZ: [f64; 18] = [
    0.0, 0.0, 0.0, 0.0, 0.0, 250.0, 150.0, 0.0, 450.0, -150.0, 0.0, 450.0, 0.0, 0.0, 650.0, 0.0, 0.0, 900.0,
];
const DIAMOND_RADII: [f64; 6] = [70.0, 65.0, 45.0, 45.0, 60.0, 55.0];
const DIAMOND_PARENTS: [u32; 6] = [u32::MAX, 0, 1, 1, 2, 4];
const DIAMOND_LINKS: [u32; 2] = [3, 4];

/// What the pipeline computes on the diamond: its merge, for the hosts to see one through the ABI.
fn cyclic_reference(r: &mut Reference) {
    let point = |i: usize| nalgebra::Point3::new(DIAMOND_XYZ[3 * i], DIAMOND_XYZ[3 * i + 1], DIAMOND_XYZ[3 * i + 2]);
    let mut skeleton = prototype::Skeleton::new(point(0), DIAMOND_RADII[0]);
    for i in 1..DIAMOND_RADII.len() {
        skeleton
            .add_node(DIAMOND_PARENTS[i] as usize, point(i), DIAMOND_RADII[i])
            .expect("diamond node");
    }
    skeleton
        .add_link(DIAMOND_LINKS[0] as usize, DIAMOND_LINKS[1] as usize)
        .expect("diamond link");
    let options = PrototypeOptions {
        resolution: Resolution::SegmentsAroundRoot(CHAIN_SEGMENTS),
        ..PrototypeOptions::default()
    };
    let mesh = prototype::from_skeleton(&skeleton, &options).expect("diamond mesh");
    let result = pipeline::run(&mesh, &PipelineOptions::default()).expect("pipeline on the diamond");
    r.put("cyclic.xyz", DIAMOND_XYZ);
    r.put("cyclic.radii", DIAMOND_RADII);
    r.put("cyclic.parents", DIAMOND_PARENTS);
    r.put("cyclic.links", DIAMOND_LINKS);
    r.put("cyclic.n_vertices", [mesh.n_vertices()]);
    r.put("cyclic.genus", [mesh.topology().genus()]);
    r.put("cyclic.n_cycles", [result.topology.cycles.len()]);
    // Each merge's merged curve, then the top curves merging into it.
    let merges = result
        .lattice
        .merges
        .iter()
        .flat_map(|m| std::iter::once(m.child_curve).chain(m.parents.iter().map(|p| p.0)));
    r.put("cyclic.merges", merges);
    r.put("cyclic.n_merges", [result.lattice.merges.len()]);
    r.put("cyclic.violations", [result.path.report.violations.len()]);
}

/// The layer count and strut minimum of issue 11's regressions.
const COUNT_LEVELS: u32 = 30;
const STRUT_MIN: f64 = 14.0;

/// The ABI's `APPG_NO_PARENT` for a root branch.
fn branch_parent(b: &appg::graph_gen::Branch) -> u32 {
    b.parent.unwrap_or(u32::MAX)
}

/// Compiles the C# binding and its tests into `<scratch>/<name>/AppgTests.exe`.
fn csharp_program(name: &str) -> PathBuf {
    csharp_compile(name, &["src", "tests"], "AppgTests.exe")
}

/// Compiles the binding with the C# files of `dirs` (under bindings/csharp) into `<scratch>/<name>/<exe>`.
fn csharp_compile(name: &str, dirs: &[&str], exe: &str) -> PathBuf {
    let root = manifest_dir().join("bindings/csharp");
    let sources = dirs.iter().flat_map(|d| {
        let mut files: Vec<PathBuf> = std::fs::read_dir(root.join(d))
            .expect("read bindings/csharp")
            .map(|e| e.expect("dir entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "cs"))
            .collect();
        files.sort();
        files
    });
    let dir = scratch().join(name);
    std::fs::create_dir_all(&dir).expect("create C# output dir");
    let exe = dir.join(exe);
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
/// Without RUST_BACKTRACE: the panic test would fill std's symbolisation cache, a global that
/// valgrind counts as lost once mono has unloaded the library.
fn isolated(mut cmd: Command) -> Output {
    cmd.env_remove("LD_LIBRARY_PATH")
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("run host test")
}

#[test]
fn grasshopper_shaped_example_runs_under_mono() {
    if !have("mcs", "--version") || !have("mono", "--version") {
        return;
    }
    let exe = csharp_compile("example", &["src", "examples"], "GrasshopperChain.exe");
    let mut cmd = Command::new("mono");
    cmd.arg("--debug").arg(&exe).arg(lib_dir());
    let out = isolated(cmd);
    assert_ok(&out, "bindings/csharp/examples/GrasshopperChain.cs under mono");
    let stdout = String::from_utf8_lossy(&out.stdout);
    print!("{stdout}");
    for line in [
        "Slice: ",
        "{0;0}",
        "Order: after the trunk",
        "Lattice: ",
        "KRL: appg_print.src",
        "GrasshopperChain: ok",
    ] {
        assert!(stdout.contains(line), "the example printed no {line:?}:\n{stdout}");
    }
}

#[test]
fn csharp_binding_under_mono() {
    if !have("mcs", "--version") || !have("mono", "--version") {
        return;
    }
    let exe = csharp_program("plain");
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

/// The C# tests under memcheck. Mono itself reports leaks (its runtime is never torn down) and,
/// at times, reads of its own uninitialised memory; so only the records whose stack passes through
/// appg count: there must be none (no leak of a handle or error object, no bad access by appg).
#[test]
fn csharp_binding_under_mono_is_valgrind_clean_in_appg() {
    if !have("mcs", "--version") || !have("mono", "--version") || !have("valgrind", "--version") {
        return;
    }
    let exe = csharp_program("valgrind");
    let mut cmd = Command::new("valgrind");
    // --keep-debuginfo: mono unloads libappg before the leak check; its frames must stay named.
    cmd.args([
        "--tool=memcheck",
        "--smc-check=all-non-file",
        "--num-callers=64",
        "--keep-debuginfo=yes",
    ])
    .args(["--leak-check=full", "--show-leak-kinds=definite,indirect,possible"])
    .arg("mono")
    .arg(&exe)
    .arg(reference())
    .arg(lib_dir());
    let out = isolated(cmd);
    assert_ok(&out, "valgrind mono bindings/csharp tests");
    let log = String::from_utf8_lossy(&out.stderr);
    let records = valgrind_records(&log);
    let in_appg: Vec<&str> = records
        .iter()
        .map(String::as_str)
        .filter(|r| r.contains("appg::") || r.contains("appg_") || r.contains("libappg"))
        .filter(|r| !is_std_current_thread(r))
        .collect();
    for line in log
        .lines()
        .filter(|l| l.contains("ERROR SUMMARY") || l.contains("definitely lost:"))
    {
        println!(
            "valgrind mono (all of mono): {}",
            line.split("== ").nth(1).unwrap_or(line)
        );
    }
    println!(
        "valgrind mono: {} records, {} with appg on the stack",
        records.len(),
        in_appg.len()
    );
    assert!(
        in_appg.is_empty(),
        "valgrind records through appg:\n{}",
        in_appg.join("\n")
    );
}

/// std's handle of the current thread, made the first time appg (the heat solver's scoped threads)
/// asks for it on mono's main thread and freed only when that thread exits, after valgrind's leak
/// check: "possibly lost" by design of std, not a leak of appg's.
fn is_std_current_thread(record: &str) -> bool {
    record.contains("possibly lost") && record.contains("std::thread::current::init_current")
}

/// The error and leak records of a valgrind log: the blocks between empty `==pid==` lines that
/// carry a stack, except the heap and leak summaries.
fn valgrind_records(log: &str) -> Vec<String> {
    let mut records = Vec::new();
    let mut current = String::new();
    for line in log.lines().filter(|l| l.starts_with("==")) {
        let body = line.split_once("== ").map_or("", |(_, b)| b);
        if body.trim().is_empty() {
            records.push(std::mem::take(&mut current));
        } else {
            current.push_str(body);
            current.push('\n');
        }
    }
    records.push(current);
    records.retain(|r| r.contains("\n   ") && !r.starts_with("HEAP SUMMARY") && !r.starts_with("LEAK SUMMARY"));
    records
}
