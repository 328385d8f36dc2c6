//! The `appg` binary: its commands on real input, and every kind of bad input giving one clear
//! line on stderr and a non-zero exit, never a panic message.

use appg::Mesh;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn appg(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_appg"))
        .args(args)
        .output()
        .expect("the appg binary runs")
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Asserts a failure with exit `code` and exactly one stderr line starting `appg:` that contains
/// `needle`.
fn assert_one_line_error(out: &Output, code: i32, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "exit code; stderr: {stderr}");
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr:?}");
    assert!(stderr.starts_with("appg: "), "{stderr:?}");
    assert!(!stderr.contains("panicked"), "{stderr:?}");
    assert!(stderr.contains(needle), "{stderr:?} should mention {needle:?}");
}

#[test]
fn a_closed_stdout_ends_quietly() {
    // `appg run --help | head -3`: the reader closes the pipe before appg writes to it.
    let mut child = Command::new(env!("CARGO_BIN_EXE_appg"))
        .args(["run", "--help"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the appg binary runs");
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.is_empty(), "{stderr:?}");
    assert_eq!(out.status.code(), Some(141), "128 + SIGPIPE");
}

/// An open cylinder (r 50, h 200) as an OBJ of quads.
fn cylinder_obj(dir: &Path) -> PathBuf {
    let (n, rings) = (24, 21);
    let mut s = String::new();
    for j in 0..rings {
        for k in 0..n {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            s += &format!("v {} {} {}\n", 50.0 * a.cos(), 50.0 * a.sin(), 10.0 * j as f64);
        }
    }
    for j in 0..rings - 1 {
        for k in 0..n {
            let id = |j: usize, k: usize| j * n + k % n + 1;
            s += &format!(
                "f {} {} {} {}\n",
                id(j, k),
                id(j, k + 1),
                id(j + 1, k + 1),
                id(j + 1, k)
            );
        }
    }
    let path = dir.join("cylinder.obj");
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn usage_errors_are_one_line_and_exit_2() {
    assert_one_line_error(&appg(&[]), 2, "missing command");
    assert_one_line_error(&appg(&["frobnicate"]), 2, "frobnicate");
    assert_one_line_error(&appg(&["run", "m.obj", "--bogus"]), 2, "--bogus");
    assert_one_line_error(&appg(&["run", "m.obj", "--speed", "fast"]), 2, "fast");
    assert_one_line_error(
        &appg(&["run", "m.obj", "--layers", "3", "--layer-interval", "5"]),
        2,
        "--layer",
    );
    assert_one_line_error(&appg(&["run", "m.obj", "--source", "top"]), 2, "loop:N");
    assert_one_line_error(&appg(&["prototype", "three-branch", "-o", "x.obj"]), 2, "three-branch");
    let help = appg(&["--help"]);
    assert!(help.status.success() && String::from_utf8_lossy(&help.stdout).contains("demo"));
}

#[test]
fn prototype_takes_a_resolution() {
    let dir = tmp("prototype-resolution");
    let count = |flags: &[&str]| {
        let out = dir.join("p.obj");
        let mut args = vec!["prototype", "two-branch", "-o", out.to_str().unwrap()];
        args.extend_from_slice(flags);
        let run = appg(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        Mesh::load(&out).unwrap().n_vertices()
    };
    let (coarse, finer) = (count(&["--segments", "16"]), count(&["--segments", "24"]));
    assert!(coarse < finer, "{coarse} vs {finer}");
    let by_edge = count(&["--edge-length", "30"]);
    assert!(by_edge < finer, "30 mm edges: {by_edge} vertices");
    let out = dir.join("q.obj");
    let o = out.to_str().unwrap();
    assert_one_line_error(
        &appg(&["prototype", "two-branch", "-o", o, "--edge-length", "-1"]),
        1,
        "edge length",
    );
    assert_one_line_error(
        &appg(&["prototype", "two-branch", "-o", o, "--segments", "0"]),
        1,
        "segments",
    );
    assert_one_line_error(
        &appg(&[
            "prototype",
            "two-branch",
            "-o",
            o,
            "--segments",
            "16",
            "--edge-length",
            "9",
        ]),
        2,
        "--edge-length",
    );
}

#[test]
fn missing_and_bad_files_are_one_line() {
    let dir = tmp("bad_files");
    let missing = dir.join("missing.obj");
    assert_one_line_error(&appg(&["run", missing.to_str().unwrap()]), 1, "missing.obj");
    let garbage = dir.join("garbage.obj");
    std::fs::write(&garbage, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").unwrap();
    assert_one_line_error(&appg(&["topology", garbage.to_str().unwrap()]), 1, "garbage.obj");
    let text = dir.join("mesh.txt");
    std::fs::write(&text, "hello").unwrap();
    assert_one_line_error(&appg(&["run", text.to_str().unwrap()]), 1, "mesh.txt");
    let mesh = cylinder_obj(&dir);
    let bad_sources = dir.join("sources.json");
    std::fs::write(&bad_sources, "[0, 1, \"two\"]").unwrap();
    let arg = format!("vertices:{}", bad_sources.display());
    assert_one_line_error(
        &appg(&["run", mesh.to_str().unwrap(), "--source", &arg]),
        1,
        "sources.json",
    );
}

#[test]
fn impossible_parameters_are_one_line() {
    let dir = tmp("parameters");
    let mesh = cylinder_obj(&dir);
    let m = mesh.to_str().unwrap();
    // Each names the field and the flag that set it.
    for (flag, value, needle) in [
        (
            "--offset",
            "-5",
            "lattice.offset must be a finite number > 0, got -5 (set by --offset)",
        ),
        (
            "--speed",
            "0",
            "path.speed must be a finite number > 0, got 0 (set by --speed)",
        ),
        (
            "--layer-interval",
            "nan",
            "--layer-interval must be a finite number, got NaN",
        ),
        ("--node-interval", "-1", "lattice.node_interval"),
        (
            "--max-tilt",
            "120",
            "path.max_tilt_deg must be in (0, 90] degrees, got 120 (set by --max-tilt)",
        ),
        ("--layers", "0", "field.spacing.count must be at least 2"),
        (
            "--strut-min",
            "90",
            "lattice.strut_min 90 mm must be below strut_max 80 mm (set by --strut-min)",
        ),
        ("--source", "loop:99", "loop 99"),
    ] {
        assert_one_line_error(&appg(&["run", m, flag, value, "-o", dir.to_str().unwrap()]), 1, needle);
    }
}

#[test]
fn distance_writes_one_value_per_vertex() {
    let dir = tmp("distance");
    let mesh = cylinder_obj(&dir);
    let out = dir.join("d.txt");
    let run = appg(&[
        "distance",
        mesh.to_str().unwrap(),
        "--sources",
        "auto",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let values: Vec<f64> = std::fs::read_to_string(&out)
        .unwrap()
        .lines()
        .map(|l| l.parse().unwrap())
        .collect();
    assert_eq!(values.len(), 24 * 21);
    // Distance from the bottom loop of a cylinder is the height.
    let top = values[20 * 24..].iter().sum::<f64>() / 24.0;
    assert!((top - 200.0).abs() < 5.0, "top ring at {top}");
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(json["precompute_s"].as_f64().unwrap() >= 0.0 && json["solve_s"].as_f64().unwrap() >= 0.0);
}

#[test]
fn distance_takes_the_heat_options() {
    let dir = tmp("distance-options");
    let mesh = cylinder_obj(&dir);
    let out = dir.join("d.txt");
    let (m, o) = (mesh.to_str().unwrap(), out.to_str().unwrap());
    let run = appg(&[
        "distance",
        m,
        "-o",
        o,
        "--intrinsic-delaunay",
        "--time-step-factor",
        "1",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert!(json["intrinsic_flips"].as_u64().is_some(), "{json}");
    let h = json["time_step"].as_f64().unwrap();
    let default = appg(&["distance", m, "-o", o]);
    let json: serde_json::Value = serde_json::from_slice(&default.stdout).unwrap();
    assert!(
        json["time_step"].as_f64().unwrap() > 1.5 * h,
        "m = 2 doubles the time step"
    );
    assert_eq!(json["intrinsic_flips"], 0);
    assert_one_line_error(
        &appg(&["distance", m, "-o", o, "--time-step-factor", "-1"]),
        1,
        "time_step_factor",
    );
    // The pipeline commands take the same flags.
    let topology = appg(&[
        "topology",
        m,
        "--intrinsic-delaunay",
        "--heat-boundary",
        "average",
        "--json",
    ]);
    assert!(
        topology.status.success(),
        "{}",
        String::from_utf8_lossy(&topology.stderr)
    );
    assert_one_line_error(
        &appg(&["topology", m, "--time-step-factor", "0"]),
        1,
        "heat.time_step_factor",
    );
}

#[test]
fn topology_json_has_the_counts() {
    let dir = tmp("topology");
    let mesh = cylinder_obj(&dir);
    let run = appg(&["topology", mesh.to_str().unwrap(), "--json"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(json["branches"], 1);
    assert_eq!(json["joints"], 0);
    assert_eq!(json["leaves"], 1);
    assert_eq!(json["cycles"], 0);
    assert_eq!(json["class"], "single_tube");
    assert_eq!(json["cups"], serde_json::json!([]));
}

#[test]
fn topology_names_the_cup_between_five_branches_that_run_refuses() {
    // Five branches from one point leave a cup between them at the default blend: topology names
    // the curve with nothing beneath it where run refuses it, so the two commands agree.
    let dir = tmp("topology-cup");
    let mesh = dir.join("five.obj");
    let made = appg(&[
        "prototype",
        "multi-branch",
        "--branches",
        "5",
        "-o",
        mesh.to_str().unwrap(),
        "-q",
    ]);
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let text = appg(&["topology", mesh.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&text.stdout);
    assert!(
        stdout.contains("has nothing beneath it: a cup in the surface"),
        "{stdout}"
    );
    let json = appg(&["topology", mesh.to_str().unwrap(), "--json"]);
    let json: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let cups = json["cups"].as_array().unwrap();
    assert_eq!(cups.len(), 1, "{json}");
    let cup = cups[0].as_u64().unwrap();
    let run = appg(&[
        "run",
        mesh.to_str().unwrap(),
        "-o",
        dir.join("out").to_str().unwrap(),
        "-q",
    ]);
    assert_one_line_error(&run, 1, &format!("curve {cup} has nothing beneath it"));
}

#[test]
fn run_takes_the_robot_settings() {
    let dir = tmp("run-settings");
    let mesh = cylinder_obj(&dir);
    let (out, settings) = (dir.join("out"), dir.join("robot.json"));
    std::fs::write(
        &settings,
        r#"{"krl": {"name": "tube", "tool": 3, "base": 2, "extruder_output": 17},
            "rapid": {"module": "tube_mod", "tool": "nozzle"}}"#,
    )
    .unwrap();
    let (m, o, s) = (
        mesh.to_str().unwrap(),
        out.to_str().unwrap(),
        settings.to_str().unwrap(),
    );
    let run = appg(&["run", m, "-o", o, "--layer-interval", "25", "--export-settings", s]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let src = std::fs::read_to_string(out.join("tube.src")).unwrap();
    assert!(src.contains("$BASE = BASE_DATA[2]") && src.contains("$TOOL = TOOL_DATA[3]"));
    assert!(src.contains("$OUT[17]") && !src.contains("$OUT[1]"));
    let rapid = std::fs::read_to_string(out.join("tube_mod.mod")).unwrap();
    assert!(rapid.contains("MODULE tube_mod") && rapid.contains("nozzle"));
    // A misspelt or impossible setting stops the run before any stage, naming it.
    for (text, needle) in [
        (r#"{"krl": {"tool_no": 3}}"#, "unknown field `tool_no`"),
        (r#"{"krl": {"tool": 40}}"#, "KRL tool index must be 1..32, got 40"),
    ] {
        std::fs::write(&settings, text).unwrap();
        let bad = appg(&["run", m, "-o", o, "--export-settings", s]);
        assert_one_line_error(&bad, 1, needle);
    }
    let missing = dir.join("missing.json");
    assert_one_line_error(
        &appg(&["run", m, "-o", o, "--export-settings", missing.to_str().unwrap()]),
        1,
        "missing.json",
    );
}

#[test]
fn run_json_summary_and_files() {
    let dir = tmp("run");
    let mesh = cylinder_obj(&dir);
    let out = dir.join("out");
    let run = appg(&[
        "run",
        mesh.to_str().unwrap(),
        "--json",
        "-o",
        out.to_str().unwrap(),
        "--layer-interval",
        "25",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    for key in [
        "n_layer",
        "n_node",
        "l_path_mm",
        "time_unit_s",
        "mean_strut_mm",
        "ct_s",
        "export_s",
    ] {
        assert!(json[key].as_f64().is_some_and(|v| v > 0.0), "{key}: {}", json[key]);
    }
    assert!(json["violations"].is_array());
    assert!(
        String::from_utf8_lossy(&run.stderr).is_empty(),
        "no progress when stderr is not a terminal"
    );
    for f in [
        "result.json",
        "appg_print.src",
        "appg_print.dat",
        "appg_print.mod",
        "appg_print.gcode",
        "path.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    let result: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("result.json")).unwrap()).unwrap();
    assert_eq!(result["schema"], "appg.result");
    assert_eq!(
        result["visits"].as_array().unwrap().len(),
        std::fs::read_to_string(out.join("path.csv")).unwrap().lines().count() - 1
    );
}

#[test]
fn demo_writes_everything_and_the_table() {
    let out = tmp("demo");
    let run = appg(&["demo", "-o", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(
        stdout.contains("N_node") && stdout.contains("2628"),
        "Table 1 with the paper's column: {stdout}"
    );
    // The row a reader compares: path per node at every density, the sparse one within 15% of
    // the paper's 40.6 mm, the full one some three times it, the braced one between.
    let row: Vec<f64> = stdout
        .lines()
        .find(|l| l.trim_start().starts_with("L_path / N_node"))
        .expect("path per node row")
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let [full, braced, sparse, paper] = row[..] else {
        panic!("four columns: {row:?}")
    };
    assert!((sparse / paper - 1.0).abs() < 0.15 && full > 2.5 * paper, "{row:?}");
    assert!(sparse < braced && braced < full, "{row:?}");
    assert!(stdout.contains("sparse: 3") && stdout.contains("printable"), "{stdout}");
    // The two-branch prototype splits once and never rejoins.
    assert!(
        stdout.contains("branch joints 1 (") && stdout.contains("merges 0 ("),
        "{stdout}"
    );
    for f in [
        "two_branch.obj",
        "result.json",
        "appg_print.src",
        "appg_print.mod",
        "appg_print.gcode",
        "path.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} written");
    }
    for picture in ["lattice", "skeleton", "field"] {
        let png = std::fs::read(out.join(format!("{picture}.png"))).unwrap();
        let pm = tiny_skia::Pixmap::decode_png(&png).unwrap();
        let inked = pm.pixels().iter().filter(|c| c.red() < 200 || c.blue() < 200).count();
        assert!(
            inked * 200 > pm.pixels().len(),
            "{picture}.png is not blank: {inked} pixels drawn"
        );
        assert!(out.join(format!("{picture}.svg")).is_file());
    }
}

#[test]
fn flags_and_the_options_file_write_the_same_nested_fields() {
    let dir = tmp("options-file");
    let mesh = cylinder_obj(&dir);
    let (out, file) = (dir.join("out"), dir.join("options.json"));
    std::fs::write(
        &file,
        r#"{"lattice": {"strut_min": 12, "node_interval": 20}, "field": {"spacing": {"count": 8}}, "order": "lfs"}"#,
    )
    .unwrap();
    let (m, o, f) = (mesh.to_str().unwrap(), out.to_str().unwrap(), file.to_str().unwrap());
    let run = appg(&[
        "run",
        m,
        "-o",
        o,
        "--options",
        f,
        "--strut-min",
        "14",
        "--weave-pattern",
        "one_zero",
        "--density",
        "sparse",
        "--json",
    ]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    let options = &doc["options"];
    assert_eq!(options["lattice"]["strut_min"], 14.0, "the flag overrides the file");
    assert_eq!(
        options["lattice"]["node_interval"], 20.0,
        "the file's other fields stay"
    );
    assert_eq!(options["lattice"]["weave_pattern"], "one_zero");
    assert_eq!(options["lattice"]["density"], "sparse");
    assert_eq!(
        doc["figures"]["struts_per_type"]["inclined_zigzag"], 0,
        "the density reached the weave"
    );
    assert_eq!(options["field"]["spacing"]["count"], 8);
    assert_eq!(options["order"], "lfs");
    assert_eq!(
        doc["layers"]["levels"].as_array().unwrap().len(),
        8,
        "the count reached the field and the slicer"
    );
    let lengths = doc["printability"]["strut_lengths_mm"].as_array().unwrap();
    assert!(
        lengths.iter().all(|l| l.as_f64().unwrap() >= 14.0),
        "the strut range reached the lattice"
    );
    // The old flat spelling is refused, naming the field.
    std::fs::write(&file, r#"{"strut_min": 14}"#).unwrap();
    assert_one_line_error(
        &appg(&["run", m, "-o", o, "--options", f]),
        1,
        "unknown field `strut_min`",
    );
    std::fs::write(&file, "[]").unwrap();
    assert_one_line_error(&appg(&["run", m, "-o", o, "--options", f]), 1, "must be a JSON object");
}

#[test]
fn run_help_shows_every_option_flag_with_the_librarys_default() {
    let help = appg(&["run", "--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    for (flag, default) in [
        ("--layer-interval", "[default: 20.0]"),
        ("--node-interval", "[default: 15.0]"),
        ("--offset ", "[default: 30.0]"),
        ("--max-tilt", "[default: 30.0]"),
        ("--speed", "[default: 0.03]"),
        ("--field", "[default: equalised]"),
        ("--strut-min", "[default: 10.0]"),
        ("--strut-max", "[default: 80.0]"),
        ("--dwell", "[default: 0.0]"),
        ("--order", "[default: dfs]"),
    ] {
        let line = text
            .lines()
            .position(|l| l.contains(flag))
            .unwrap_or_else(|| panic!("no {flag} in\n{text}"));
        let entry: String = text.lines().skip(line).take(3).collect();
        assert!(entry.contains(default), "{flag}: {entry}");
    }
}

#[test]
fn a_run_with_a_failed_check_writes_everything_and_exits_3() {
    let dir = tmp("not_printable");
    let mesh = cylinder_obj(&dir);
    let printable = appg(&[
        "run",
        mesh.to_str().unwrap(),
        "-q",
        "-o",
        dir.join("ok").to_str().unwrap(),
    ]);
    assert_eq!(
        printable.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&printable.stderr)
    );
    // Struts of at least 60 mm cannot be had at 20 mm node spacing: violations.
    let out = dir.join("short");
    let run = appg(&[
        "run",
        mesh.to_str().unwrap(),
        "-q",
        "--strut-min",
        "60",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_one_line_error(&run, 3, "not printable: the path has ");
    assert!(String::from_utf8_lossy(&run.stdout).contains("NOT printable"));
    assert!(
        out.join("result.json").is_file() && out.join("lattice.png").is_file(),
        "outputs written"
    );
    let result: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    assert!(result["figures"]["n_violations"].as_u64().unwrap() > 0);
    let help = appg(&["--help"]);
    assert!(String::from_utf8_lossy(&help.stdout).contains("3 done, every output written, but a check failed"));
}

#[test]
fn garbage_bytes_are_never_echoed_raw_to_the_terminal() {
    let dir = tmp("garbage");
    let file = dir.join("garbage.obj");
    std::fs::write(&file, b"v 0 0 0\x1b[31mRED\xff\nf 1 2 3\n").unwrap();
    let run = appg(&["run", file.to_str().unwrap(), "-q", "-o", dir.to_str().unwrap()]);
    assert_one_line_error(&run, 1, "is not a number");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("\\u{1b}[31mRED\\xff"), "{stderr}");
    assert!(!run.stderr.iter().any(|&b| b == 0x1b || b == 0xff), "{stderr:?}");
}

#[test]
fn the_field_and_layer_points_go_to_companion_files_holding_exactly_what_the_json_held() {
    let dir = tmp("companion");
    let mesh = cylinder_obj(&dir);
    let (apart, inline) = (dir.join("apart"), dir.join("inline"));
    for (out, extra) in [(&apart, None), (&inline, Some("--inline"))] {
        let mut args = vec!["run", mesh.to_str().unwrap(), "-q", "-o", out.to_str().unwrap()];
        args.extend(extra);
        let run = appg(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    let json = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("result.json")).unwrap()).unwrap()
    };
    let (a, i) = (json(&apart), json(&inline));
    assert!(a.get("field").is_none() && i.get("field_file").is_none());
    assert_eq!(a["field_file"]["file"], "field.npy");
    let values = appg::export::npy::read(&std::fs::read(apart.join("field.npy")).unwrap()).unwrap();
    let inline_values: Vec<f64> = serde_json::from_value(i["field"].clone()).unwrap();
    assert_eq!(a["field_file"]["count"].as_u64(), Some(values.len() as u64));
    assert_eq!(values, inline_values, "bit for bit");
    assert!(!inline.join("field.npy").exists() && !inline.join("layer_points.npy").exists());
    // The layer curves' points, edges and parameters: in layer_points.npy, row by row.
    assert_eq!(a["layer_points_file"]["file"], "layer_points.npy");
    let (rows, columns) =
        appg::export::npy::read_rows(&std::fs::read(apart.join("layer_points.npy")).unwrap()).unwrap();
    assert_eq!(columns, 5);
    let (inline_curves, apart_curves) = (
        i["layers"]["curves"].as_array().unwrap(),
        a["layers"]["curves"].as_array().unwrap(),
    );
    assert_eq!(inline_curves.len(), apart_curves.len());
    let mut held = vec![];
    for (c, ac) in inline_curves.iter().zip(apart_curves) {
        let points: Vec<[f64; 3]> = serde_json::from_value(c["points"].clone()).unwrap();
        let edges: Vec<u32> = serde_json::from_value(c["edges"].clone()).unwrap();
        let params: Vec<f64> = serde_json::from_value(c["params"].clone()).unwrap();
        assert_eq!(ac["n_points"].as_u64(), Some(points.len() as u64));
        for ((p, e), t) in points.iter().zip(&edges).zip(&params) {
            held.extend([p[0], p[1], p[2], *e as f64, *t]);
        }
        assert_eq!(c["length"], ac["length"]);
    }
    assert_eq!(rows, held, "bit for bit");
    assert_eq!(a["layer_points_file"]["count"].as_u64(), Some(held.len() as u64 / 5));
}
