//! Each robot program is read back by a small parser written here and compared, visit by visit,
//! with the path it was made from: positions within 0.01 mm, tool axes within 0.01 deg, speeds,
//! extruder switches and dwells. Plus the JSON round trip and the pictures.

mod common;

use appg::export::gcode::{self, GcodeOptions};
use appg::export::json::{
    layer_point_rows, LayersApart, LayersSection, ResultDocument, LAYER_POINT_COLUMNS, SCHEMA_VERSION,
};
use appg::export::krl::{KrlOptions, KrlProgram};
use appg::export::rapid::{self, RapidOptions};
use appg::path::Visit;
use nalgebra::{Point3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use std::collections::HashMap;

/// What a program does on one move, as read back.
#[derive(Debug)]
struct Move {
    position: Point3<f64>,
    tool_axis: Vector3<f64>,
    speed: f64,
    extrude: bool,
    dwell: f64,
}

fn path() -> Vec<Visit> {
    let (layers, graph) = common::y_layers();
    common::woven_path(&layers, &graph, 8)
}

fn compare(moves: &[Move], visits: &[Visit]) {
    assert_eq!(moves.len(), visits.len(), "one move per visit");
    for (i, (m, v)) in moves.iter().zip(visits).enumerate() {
        let d = (m.position - v.position).norm();
        assert!(d <= 0.01, "visit {i}: position off by {d} mm");
        let angle = m
            .tool_axis
            .normalize()
            .dot(&v.tool_axis)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        assert!(angle <= 0.01, "visit {i}: tool axis off by {angle} deg");
        assert!(
            (m.speed - v.speed).abs() < 1e-9,
            "visit {i}: speed {} vs {}",
            m.speed,
            v.speed
        );
        assert_eq!(m.extrude, v.extrude, "visit {i}: extruder state");
        assert!(
            (m.dwell - v.dwell).abs() < 1e-9,
            "visit {i}: dwell {} vs {}",
            m.dwell,
            v.dwell
        );
    }
}

fn words(s: &str) -> HashMap<String, f64> {
    s.split([',', '{', '}'])
        .filter_map(|w| {
            let mut it = w.split_whitespace();
            Some((it.next()?.to_string(), it.next()?.parse().ok()?))
        })
        .collect()
}

/// Reads a KRL program: follows the calls of the main program into the sub-programs.
fn read_krl(files: &HashMap<String, String>, name: &str, out: u32) -> Vec<Move> {
    struct State {
        speed: f64,
        out_on: bool,
        pending: Option<bool>,
        saw_ptp: bool,
    }
    fn run(files: &HashMap<String, String>, name: &str, out: u32, st: &mut State, moves: &mut Vec<Move>) {
        let src = &files[&format!("{name}.src")];
        assert!(
            src.starts_with(&format!("DEF {name}()")),
            "{name}.src starts with its DEF"
        );
        assert!(files[&format!("{name}.dat")].starts_with(&format!("DEFDAT {name}")));
        for line in src.lines().map(str::trim) {
            if let Some(v) = line.strip_prefix("$VEL.CP = ") {
                st.speed = v.parse().unwrap();
            } else if let Some(rest) = line.strip_prefix("TRIGGER WHEN DISTANCE=0 DELAY=0 DO ") {
                let (signal, value) = rest.split_once('=').unwrap();
                assert_eq!(signal, format!("$OUT[{out}]"));
                st.pending = Some(value == "TRUE");
            } else if line.starts_with("PTP ") {
                st.saw_ptp = true;
            } else if let Some(pose) = line.strip_prefix("LIN ") {
                assert!(st.saw_ptp, "a PTP fixes the configuration before the first LIN");
                if let Some(on) = st.pending.take() {
                    st.out_on = on;
                }
                let w = words(pose);
                let r = Rotation3::from_axis_angle(&Vector3::z_axis(), w["A"].to_radians())
                    * Rotation3::from_axis_angle(&Vector3::y_axis(), w["B"].to_radians())
                    * Rotation3::from_axis_angle(&Vector3::x_axis(), w["C"].to_radians());
                moves.push(Move {
                    position: Point3::new(w["X"], w["Y"], w["Z"]),
                    tool_axis: r * Vector3::z(),
                    speed: st.speed,
                    extrude: st.out_on,
                    dwell: 0.0,
                });
            } else if let Some(t) = line.strip_prefix("WAIT SEC ") {
                moves.last_mut().unwrap().dwell = t.parse().unwrap();
            } else if let Some(callee) = line.strip_suffix("()").filter(|c| c.starts_with(&format!("{name}_"))) {
                run(files, callee, out, st, moves);
            } else if line.starts_with(&format!("$OUT[{out}]")) {
                st.out_on = line.ends_with("TRUE");
            }
        }
    }
    let mut st = State {
        speed: f64::NAN,
        out_on: false,
        pending: None,
        saw_ptp: false,
    };
    let mut moves = Vec::new();
    run(files, name, out, &mut st, &mut moves);
    assert!(!st.out_on, "the extruder is off at the end");
    moves
}

fn krl_files(visits: &[Visit], options: &KrlOptions) -> HashMap<String, String> {
    let program = KrlProgram::new(visits, options).unwrap();
    program.files().unwrap().into_iter().map(|f| (f.name, f.text)).collect()
}

#[test]
fn krl_reads_back_as_the_path() {
    let visits = path();
    let options = KrlOptions {
        extruder_output: 7,
        ..KrlOptions::default()
    };
    let files = krl_files(&visits, &options);
    assert_eq!(files.len(), 2, "a short path stays in one program");
    compare(&read_krl(&files, "appg_print", 7), &visits);
}

#[test]
fn split_krl_reads_back_as_the_path() {
    let visits = path();
    let options = KrlOptions {
        name: "rsp".into(),
        max_moves_per_file: 97,
        ..KrlOptions::default()
    };
    let files = krl_files(&visits, &options);
    assert_eq!(files.len(), 2 + 2 * visits.len().div_ceil(97));
    compare(&read_krl(&files, "rsp", 1), &visits);
}

#[test]
fn krl_writes_its_files_to_a_directory() {
    let visits = path();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("krl_dir");
    std::fs::create_dir_all(&dir).unwrap();
    let options = KrlOptions {
        max_moves_per_file: 300,
        ..KrlOptions::default()
    };
    let files = KrlProgram::new(&visits, &options).unwrap().files().unwrap();
    let written = appg::export::write_files(&dir, &files).unwrap();
    let files: HashMap<String, String> = written
        .iter()
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(p).unwrap(),
            )
        })
        .collect();
    compare(&read_krl(&files, "appg_print", 1), &visits);
}

fn read_rapid(module: &str) -> Vec<Move> {
    let numbers = |s: &str| -> Vec<f64> {
        s.split(['[', ']', ','])
            .filter(|w| !w.trim().is_empty())
            .map(|w| w.trim().parse().unwrap())
            .collect()
    };
    let mut speeds = HashMap::new();
    let mut procs: HashMap<String, Vec<&str>> = HashMap::new();
    let mut current: Option<String> = None;
    for line in module.lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("CONST speeddata ") {
            let (name, value) = rest.split_once(" := ").unwrap();
            speeds.insert(name.to_string(), numbers(value.trim_end_matches(';'))[0] / 1000.0);
        } else if let Some(p) = line.strip_prefix("PROC ") {
            current = Some(p.trim_end_matches("()").to_string());
        } else if line == "ENDPROC" {
            current = None;
        } else if let Some(p) = &current {
            procs.entry(p.clone()).or_default().push(line);
        }
    }
    let mut moves = Vec::new();
    let mut on = false;
    let mut saw_absj = false;
    let run_proc = |name: &str, moves: &mut Vec<Move>, on: &mut bool| {
        for line in &procs[name] {
            if let Some(v) = line.strip_prefix("SetDO doExtruder, ") {
                *on = v.trim_end_matches(';') == "1";
            } else if let Some(t) = line.strip_prefix("WaitTime ") {
                if let Some(m) = moves.last_mut() {
                    m.dwell = t.trim_end_matches(';').parse().unwrap();
                }
            } else if let Some(rest) = line.strip_prefix("MoveL ").or_else(|| line.strip_prefix("TriggL ")) {
                let target_end = rest.find("]], ").unwrap() + 2;
                let n = numbers(&rest[..target_end]);
                let args: Vec<&str> = rest[target_end + 2..].split(", ").collect();
                if line.starts_with("TriggL") {
                    *on = args[1] == "appg_on";
                }
                let q = UnitQuaternion::from_quaternion(Quaternion::new(n[3], n[4], n[5], n[6]));
                moves.push(Move {
                    position: Point3::new(n[0], n[1], n[2]),
                    tool_axis: q * Vector3::z(),
                    speed: speeds[args[0]],
                    extrude: *on,
                    dwell: 0.0,
                });
            }
        }
    };
    for line in procs["main"].clone() {
        if line.starts_with("MoveAbsJ") {
            saw_absj = true;
        } else if let Some(p) = line.strip_suffix(';').filter(|p| p.starts_with("appg_part_")) {
            assert!(saw_absj, "a MoveAbsJ fixes the configuration first");
            run_proc(p, &mut moves, &mut on);
        }
    }
    moves
}

#[test]
fn rapid_reads_back_as_the_path() {
    let visits = path();
    for (on_the_fly, max) in [(true, 5000), (false, 120)] {
        let options = RapidOptions {
            on_the_fly,
            max_moves_per_proc: max,
            ..RapidOptions::default()
        };
        let mut buf = Vec::new();
        rapid::write(&visits, &options, &mut buf).unwrap();
        compare(&read_rapid(&String::from_utf8(buf).unwrap()), &visits);
    }
}

#[test]
fn gcode_reads_back_as_the_path() {
    let visits = path();
    let options = GcodeOptions::default();
    let mut buf = Vec::new();
    gcode::write(&visits, 2.0, &options, &mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    let mut moves: Vec<Move> = Vec::new();
    let mut filament = Vec::new();
    for line in text.lines() {
        let code = line.split(';').next().unwrap().trim();
        let mut w = code.split_whitespace();
        let Some(cmd) = w.next() else { continue };
        let words: HashMap<char, f64> = w
            .map(|x| (x.chars().next().unwrap(), x[1..].parse().unwrap()))
            .collect();
        match cmd {
            "G0" | "G1" => {
                let (a, b) = (words[&'A'].to_radians(), words[&'B'].to_radians());
                let axis = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
                    * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
                    * -Vector3::z();
                let position = Point3::new(words[&'X'], words[&'Y'], words[&'Z']);
                filament.push(words.get(&'E').copied().unwrap_or(0.0));
                moves.push(Move {
                    position,
                    tool_axis: axis,
                    speed: words[&'F'] / 60_000.0,
                    extrude: cmd == "G1",
                    dwell: 0.0,
                });
            }
            "G4" => moves.last_mut().unwrap().dwell = words[&'P'] / 1000.0,
            _ => {}
        }
    }
    compare(&moves, &visits);
    for (i, pair) in visits.windows(2).enumerate() {
        let strut = (pair[1].position - pair[0].position).norm();
        let expected = if pair[1].extrude {
            strut * options.e_per_mm(2.0)
        } else {
            0.0
        };
        assert!(
            (filament[i + 1] - expected).abs() < 1e-5,
            "visit {}: E {} vs {expected}",
            i + 1,
            filament[i + 1]
        );
    }
}

#[test]
fn layer_points_apart_hold_exactly_what_the_curves_held() {
    let (layers, _) = common::y_layers();
    let apart = serde_json::to_value(LayersSection::Apart(LayersApart::of(&layers))).unwrap();
    let mut npy = Vec::new();
    appg::export::npy::write_rows(&layer_point_rows(&layers), LAYER_POINT_COLUMNS.len(), "test", &mut npy).unwrap();
    let (rows, columns) = appg::export::npy::read_rows(&npy).unwrap();
    assert_eq!(columns, 5);
    let curves = apart["curves"].as_array().unwrap();
    assert_eq!(curves.len(), layers.curves.len());
    let mut next = 0;
    for (j, c) in curves.iter().zip(&layers.curves) {
        assert!(j.get("points").is_none() && j.get("edges").is_none());
        let (first, n) = (
            j["first_point"].as_u64().unwrap() as usize,
            j["n_points"].as_u64().unwrap() as usize,
        );
        assert_eq!((first, n), (next, c.points.len()), "curves follow each other");
        next += n;
        for (k, row) in rows[5 * first..5 * (first + n)].chunks_exact(5).enumerate() {
            assert_eq!(Point3::new(row[0], row[1], row[2]), c.points[k], "bit for bit");
            assert_eq!((row[3] as u32, row[4]), (c.edges[k], c.params[k]));
        }
        for key in ["closed", "level_index", "level", "length", "centre"] {
            assert_eq!(j[key], serde_json::to_value(c).unwrap()[key], "{key}");
        }
    }
    assert_eq!(next * 5, rows.len(), "no row left over");
    assert_eq!(apart["levels"], serde_json::to_value(&layers.levels).unwrap());
}

#[test]
fn result_json_round_trips() {
    let (layers, graph) = common::y_layers();
    let visits = common::woven_path(&layers, &graph, 8);
    let doc = ResultDocument {
        layers: Some(LayersSection::Inline(&layers)),
        graph: Some(&graph),
        visits: Some(&visits),
        ..ResultDocument::new()
    };
    let mut buf = Vec::new();
    doc.write(&mut buf).unwrap();
    let back: serde_json::Value = serde_json::from_slice(&buf).unwrap();
    assert_eq!(back["schema_version"], SCHEMA_VERSION);
    let curves = back["layers"]["curves"].as_array().unwrap();
    assert_eq!(curves.len(), layers.curves.len());
    for (j, c) in curves.iter().zip(&layers.curves) {
        let points: Vec<Point3<f64>> = serde_json::from_value(j["points"].clone()).unwrap();
        assert_eq!(points, c.points);
        assert_eq!(j["level"].as_f64(), Some(c.level));
    }
    let edges: Vec<[u32; 2]> = serde_json::from_value(back["graph"]["edges"].clone()).unwrap();
    assert_eq!(edges, graph.edges);
    let paths: Vec<[u32; 2]> = serde_json::from_value(back["graph"]["curve_path"].clone()).unwrap();
    assert_eq!(paths, graph.curve_path);
    let axes: Vec<Vector3<f64>> = back["visits"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| serde_json::from_value(v["tool_axis"].clone()).unwrap())
        .collect();
    assert_eq!(axes, visits.iter().map(|v| v.tool_axis).collect::<Vec<_>>());
}

/// Decodes a PNG and returns (width, height, share of non-white pixels, pixels per colour class).
fn inspect_png(png: &[u8]) -> (u32, u32, f64, [usize; 2]) {
    let pm = tiny_skia::Pixmap::decode_png(png).expect("a decodable PNG");
    let px = pm.pixels();
    let inked = px
        .iter()
        .filter(|c| c.red() < 235 || c.green() < 235 || c.blue() < 235)
        .count();
    let reddish = px
        .iter()
        .filter(|c| c.red() > 150 && c.blue() < 110 && c.green() < 110)
        .count();
    let bluish = px.iter().filter(|c| c.blue() > 150 && c.red() < 110).count();
    (
        pm.width(),
        pm.height(),
        inked as f64 / px.len() as f64,
        [reddish, bluish],
    )
}

fn save(picture: &appg::render::Picture, name: &str) -> Vec<u8> {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("pictures");
    std::fs::create_dir_all(&dir).unwrap();
    let mut png = Vec::new();
    picture.write_png(&mut png).unwrap();
    let mut svg = Vec::new();
    picture.write_svg(&mut svg).unwrap();
    let svg = String::from_utf8(svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(
        svg.matches("<text").count(),
        picture
            .items
            .iter()
            .filter(|i| matches!(i, appg::render::Item::Text { .. }))
            .count()
    );
    std::fs::write(dir.join(format!("{name}.png")), &png).unwrap();
    std::fs::write(dir.join(format!("{name}.svg")), svg).unwrap();
    png
}

#[test]
fn lattice_picture_shows_flat_red_and_steep_blue() {
    let picture = appg::render::lattice_picture(&path()).unwrap();
    let (w, h, inked, [red, blue]) = inspect_png(&save(&picture, "lattice"));
    assert_eq!((w, h), (picture.width, picture.height));
    assert!(inked > 0.03, "drawn: {inked}");
    // Horizontal zigzags are flat (red); vertical zigzags steep (blue).
    assert!(red > 500 && blue > 500, "red {red}, blue {blue}");
}

#[test]
fn skeleton_picture_is_drawn() {
    let (layers, graph) = common::y_layers();
    let picture = appg::render::skeleton_picture(&layers, &graph).unwrap();
    let (_, _, inked, [red, _]) = inspect_png(&save(&picture, "skeleton"));
    assert!(inked > 0.01, "drawn: {inked}");
    assert!(red > 50, "the joint is drawn in red: {red}");
    let mut broken = graph.clone();
    broken.n_curves += 1;
    assert!(appg::render::skeleton_picture(&layers, &broken).is_err());
}

#[test]
fn field_picture_is_drawn() {
    let (mesh, field, layers) = common::tube();
    let picture = appg::render::field_picture(&mesh, &field, &layers).unwrap();
    let (_, _, inked, _) = inspect_png(&save(&picture, "field"));
    assert!(inked > 0.15, "drawn: {inked}");
    assert!(appg::render::field_picture(&mesh, &field[1..], &layers).is_err());
}
