//! The option flags: each writes one field of the pipeline options, named by its place in the
//! options JSON (docs/options.md), so a flag and its JSON field are one parameter with one
//! default, the library's, which `--help` shows. Flags are applied on top of `--options FILE`
//! through the same JSON vocabulary, and validated by the same checks, as a host's options.

use appg::dfs::OrderKind;
use appg::heat_method::{FieldKind, HeatBoundary};
use appg::lattice::{OffsetMode, WeaveDensity, WeavePattern};
use appg::options::Vocabulary;
use appg::pipeline::PipelineOptions;
use appg::{Error, Result};
use clap::builder::PossibleValuesParser;
use clap::{Arg, ArgAction, ArgMatches, Command};
use serde_json::Value;

/// How a flag's text becomes its field's JSON value.
#[derive(Clone, Copy)]
enum Form {
    Number,
    Whole,
    /// One of a vocabulary's names.
    Word(fn() -> Vec<String>),
    /// Present: `true`.
    Switch,
    /// Present: the field's section runs, with its defaults where `--options FILE` set nothing.
    Enable,
    /// `X,Y,Z,A,B,C` (mm, deg): a KUKA frame, written as `{"base": {"x": .., ..}}`.
    Frame,
}

/// One flag: `--name` writes `field` (dotted path); `wrap` puts the value under that key (the
/// layer spacing is `{"interval": x}` or `{"count": n}`).
struct Flag {
    name: &'static str,
    field: &'static str,
    wrap: Option<&'static str>,
    form: Form,
    help: &'static str,
}

const fn flag(name: &'static str, field: &'static str, form: Form, help: &'static str) -> Flag {
    Flag {
        name,
        field,
        wrap: None,
        form,
        help,
    }
}

fn names<T: Vocabulary>() -> Vec<String> {
    T::ALL.iter().map(|v| v.name()).collect()
}

/// Which commands take a group of flags.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// The heat method's: `run`, `topology`, `distance`.
    Heat,
    /// The layer field's and slicing's: `run`, `topology`.
    Layers,
    /// The lattice's, order's and path's: `run`.
    Print,
    /// The checks after the path (robot cell, structure): `run`.
    Checks,
}

const HEAT: &[Flag] = &[
    flag(
        "time-step-factor",
        "heat.time_step_factor",
        Form::Number,
        "m in the heat time step t = m h^2 (h: mean edge length)",
    ),
    flag(
        "heat-boundary",
        "heat.boundary",
        Form::Word(names::<HeatBoundary>),
        "Boundary condition of the heat step",
    ),
    flag(
        "intrinsic-delaunay",
        "heat.intrinsic_delaunay",
        Form::Switch,
        "Solve on the intrinsic Delaunay triangulation (for meshes with obtuse or sliver triangles)",
    ),
];

const LAYERS: &[Flag] = &[
    flag(
        "field",
        "field.kind",
        Form::Word(names::<FieldKind>),
        "Layer field: geodesic (even spacing) or equalised (every sink an isoline)",
    ),
    Flag {
        wrap: Some("interval"),
        ..flag(
            "layer-interval",
            "field.spacing",
            Form::Number,
            "Distance between layers (mm)",
        )
    },
    Flag {
        wrap: Some("count"),
        ..flag(
            "layers",
            "field.spacing",
            Form::Whole,
            "Number of levels from the source to the farthest sink, instead of an interval",
        )
    },
    flag(
        "saddle-clearance",
        "slice.saddle_clearance",
        Form::Number,
        "Levels keep this fraction of the interval away from saddle values",
    ),
];

const PRINT: &[Flag] = &[
    flag(
        "node-interval",
        "lattice.node_interval",
        Form::Number,
        "Target distance between nodes along a layer (mm)",
    ),
    flag(
        "offset",
        "lattice.offset",
        Form::Number,
        "Printable distance of the external nodes (mm)",
    ),
    flag(
        "offset-mode",
        "lattice.offset_mode",
        Form::Word(names::<OffsetMode>),
        "Direction of the external nodes' offset",
    ),
    flag(
        "weave-pattern",
        "lattice.weave_pattern",
        Form::Word(names::<WeavePattern>),
        "The weave's pattern: the paper's {0;1} or {1;0}",
    ),
    flag(
        "density",
        "lattice.density",
        Form::Word(names::<WeaveDensity>),
        "Struts per layer step: full (4.4 per node), braced (2.9, stiff) or sparse (1.5, the paper's path length, not stiff)",
    ),
    flag(
        "strut-min",
        "lattice.strut_min",
        Form::Number,
        "Shortest printable strut (mm)",
    ),
    flag(
        "strut-max",
        "lattice.strut_max",
        Form::Number,
        "Longest printable strut (mm)",
    ),
    flag(
        "strut-diameter",
        "lattice.strut_diameter",
        Form::Number,
        "Diameter of an extruded strut (mm)",
    ),
    flag(
        "order",
        "order",
        Form::Word(names::<OrderKind>),
        "Layer order: depth-first (the paper's) or layer-first",
    ),
    flag(
        "max-tilt",
        "path.max_tilt_deg",
        Form::Number,
        "Largest nozzle tilt from gravity (deg)",
    ),
    flag("speed", "path.speed", Form::Number, "Printing speed (m/s)"),
    flag(
        "travel-speed",
        "path.travel_speed",
        Form::Number,
        "Speed of travels (m/s; default: the printing speed)",
    ),
    flag(
        "dwell",
        "path.dwell",
        Form::Number,
        "Dwell at each node after a strut (s)",
    ),
];

const CHECKS: &[Flag] = &[
    flag(
        "robot",
        "robot",
        Form::Enable,
        "Simulate the path on the robot cell (KR6 R900 sixx, automatic placement; set the arm, tool, cell and base frame under \"robot\" in --options FILE)",
    ),
    flag(
        "structure",
        "structure",
        Form::Enable,
        "Check the stiffness of every partially printed state (PLA, 1.5 mm tolerance; set the material and loads under \"structure\" in --options FILE)",
    ),
    flag(
        "tool-length",
        "robot.tool.length",
        Form::Number,
        "Flange to nozzle tip along the nozzle (mm; runs the robot check)",
    ),
    flag(
        "tool-tilt",
        "robot.tool.tilt_deg",
        Form::Number,
        "Nozzle axis from the flange axis, about flange Y (deg; runs the robot check)",
    ),
    flag(
        "base",
        "robot.placement",
        Form::Frame,
        "The part's base frame X,Y,Z,A,B,C (mm, deg; the lab's BASE_DATA) instead of the automatic placement (runs the robot check)",
    ),
    flag(
        "place",
        "robot.placement",
        Form::Word(placements),
        "Where the part goes: auto searches position and yaw for the largest worst margin (runs the robot check)",
    ),
];

/// The `--place` words: the placements without a frame (a frame is `--base`).
fn placements() -> Vec<String> {
    vec!["auto".into()]
}

fn flags(group: Group) -> &'static [Flag] {
    match group {
        Group::Heat => HEAT,
        Group::Layers => LAYERS,
        Group::Print => PRINT,
        Group::Checks => CHECKS,
    }
}

/// The value at a dotted path of `value`.
fn at<'v>(value: &'v Value, field: &str) -> Option<&'v Value> {
    field.split('.').try_fold(value, |v, key| v.get(key))
}

/// The default a flag's help shows: the library's value of its field.
fn default_text(flag: &Flag, defaults: &Value) -> String {
    let value = at(defaults, flag.field);
    let value = match flag.wrap {
        Some(key) => value.and_then(|v| v.get(key)),
        None => value,
    };
    match value {
        Some(Value::String(s)) => s.clone(),
        Some(Value::Null) => "none".into(),
        Some(v) => v.to_string(),
        None => "none".into(),
    }
}

/// The defaults with every check on: the values a check's flags start from.
fn checked_defaults() -> PipelineOptions {
    PipelineOptions {
        robot: Some(Default::default()),
        structure: Some(Default::default()),
        ..PipelineOptions::default()
    }
}

/// Adds the flags of `groups` to `command`, each help ending with its default.
pub fn add(command: Command, groups: &[Group]) -> Command {
    let defaults = serde_json::to_value(checked_defaults()).unwrap_or_default();
    let mut command = command;
    for &group in groups {
        for flag in flags(group) {
            let mut arg = Arg::new(flag.name).long(flag.name);
            arg = match flag.form {
                Form::Switch | Form::Enable => arg.action(ArgAction::SetTrue).help(flag.help.to_string()),
                Form::Frame => arg.value_name("X,Y,Z,A,B,C").help(flag.help.to_string()),
                form => {
                    let arg = arg.help(format!("{} [default: {}]", flag.help, default_text(flag, &defaults)));
                    match form {
                        Form::Word(values) => arg.value_parser(PossibleValuesParser::new(values())),
                        Form::Number => arg
                            .value_name("NUMBER")
                            .value_parser(clap::value_parser!(f64))
                            .allow_negative_numbers(true),
                        _ => arg.value_name("N").value_parser(clap::value_parser!(u64)),
                    }
                }
            };
            match flag.name {
                "layers" => arg = arg.conflicts_with("layer-interval"),
                "place" => arg = arg.conflicts_with("base"),
                _ => {}
            }
            command = command.arg(arg);
        }
    }
    command
}

/// `options` with the flags of `groups` that `matches` holds written into their fields.
pub fn apply(options: Value, matches: &ArgMatches, groups: &[Group]) -> Result<PipelineOptions> {
    let mut value = options;
    let mut given = Vec::new();
    for &group in groups {
        for flag in flags(group) {
            let Some(v) = flag_value(flag, matches)? else {
                continue;
            };
            let v = match (flag.wrap, flag.form) {
                (Some(key), _) => Value::Object([(key.to_string(), v)].into_iter().collect()),
                // An options file's section stays as it is; the flag only turns it on.
                (None, Form::Enable) => match at(&value, flag.field) {
                    Some(section @ Value::Object(_)) => section.clone(),
                    _ => Value::Object(Default::default()),
                },
                (None, _) => v,
            };
            set(&mut value, flag.field, v);
            given.push(flag);
        }
    }
    let options: PipelineOptions = appg::options::from_value("options", value)?;
    options.validate().map_err(|e| match e {
        // Name the flag the user typed next to the field the library names.
        Error::InvalidArgument(m) => {
            let by: Vec<String> = given
                .iter()
                .filter(|f| m.contains(f.field))
                .map(|f| format!("--{}", f.name))
                .collect();
            match by.is_empty() {
                true => Error::InvalidArgument(m),
                false => Error::InvalidArgument(format!("{m} (set by {})", by.join(", "))),
            }
        }
        other => other,
    })?;
    Ok(options)
}

fn flag_value(flag: &Flag, matches: &ArgMatches) -> Result<Option<Value>> {
    if let Form::Switch | Form::Enable = flag.form {
        return Ok(matches.get_flag(flag.name).then_some(Value::Bool(true)));
    }
    let value = match flag.form {
        Form::Number => {
            let Some(&x) = matches.get_one::<f64>(flag.name) else {
                return Ok(None);
            };
            // JSON has no NaN or infinity: refuse them here, naming the flag.
            serde_json::Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| Error::InvalidArgument(format!("--{} must be a finite number, got {x}", flag.name)))?
        }
        Form::Whole => match matches.get_one::<u64>(flag.name) {
            Some(&n) => Value::from(n),
            None => return Ok(None),
        },
        Form::Frame => match matches.get_one::<String>(flag.name) {
            Some(text) => frame(flag.name, text)?,
            None => return Ok(None),
        },
        Form::Word(_) | Form::Switch | Form::Enable => match matches.get_one::<String>(flag.name) {
            Some(text) => Value::String(text.clone()),
            None => return Ok(None),
        },
    };
    Ok(Some(value))
}

/// `X,Y,Z,A,B,C` as the base frame's JSON.
fn frame(name: &str, text: &str) -> Result<Value> {
    let numbers: Vec<f64> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| Error::InvalidArgument(format!("--{name} needs six numbers X,Y,Z,A,B,C, got {text:?}")))?;
    let [x, y, z, a, b, c] = numbers[..] else {
        return Err(Error::InvalidArgument(format!(
            "--{name} needs six numbers X,Y,Z,A,B,C (mm, deg), got {}",
            numbers.len()
        )));
    };
    if ![x, y, z, a, b, c].iter().all(|v| v.is_finite()) {
        return Err(Error::InvalidArgument(format!(
            "--{name} must be finite numbers, got {text:?}"
        )));
    }
    Ok(serde_json::json!({"base": {"x": x, "y": y, "z": z, "a": a, "b": b, "c": c}}))
}

/// Writes `v` at the dotted path `field` of `value`, creating objects on the way.
fn set(value: &mut Value, field: &str, v: Value) {
    let mut slot = value;
    for key in field.split('.') {
        if !slot.is_object() {
            *slot = Value::Object(Default::default());
        }
        let Value::Object(map) = slot else { return };
        slot = map.entry(key.to_string()).or_insert(Value::Null);
    }
    *slot = v;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_flag_names_a_field_of_the_options() {
        let defaults = serde_json::to_value(checked_defaults()).unwrap();
        for group in [Group::Heat, Group::Layers, Group::Print, Group::Checks] {
            for flag in flags(group) {
                let v = at(&defaults, flag.field);
                assert!(
                    v.is_some(),
                    "--{} writes {}, which the options lack",
                    flag.name,
                    flag.field
                );
            }
        }
    }

    #[test]
    fn a_check_flag_turns_its_section_on_and_keeps_what_an_options_file_set() {
        let command = add(Command::new("run"), &[Group::Checks]);
        let on = command.clone().get_matches_from(["run", "--structure"]);
        let options = apply(serde_json::json!({}), &on, &[Group::Checks]).unwrap();
        assert_eq!(options.structure, Some(Default::default()));
        assert_eq!(options.robot, None);
        let file = serde_json::json!({"structure": {"tolerance": 0.5}, "robot": {"free_tilt": false}});
        let both = command.clone().get_matches_from(["run", "--structure", "--robot"]);
        let options = apply(file.clone(), &both, &[Group::Checks]).unwrap();
        assert_eq!(options.structure.map(|s| s.tolerance), Some(0.5));
        assert_eq!(options.robot.map(|r| r.free_tilt), Some(false));
        let none = command.clone().get_matches_from(["run"]);
        let options = apply(file, &none, &[Group::Checks]).unwrap();
        assert!(
            options.robot.is_some(),
            "an options file turns a check on without the flag"
        );
    }

    #[test]
    fn the_cell_flags_set_the_tool_and_the_base_frame_and_run_the_robot_check() {
        let command = add(Command::new("run"), &[Group::Checks]);
        let m = command
            .clone()
            .get_matches_from(["run", "--tool-length", "150", "--base", "500, -20, 0, 90, 0, 0"]);
        let robot = apply(serde_json::json!({}), &m, &[Group::Checks])
            .unwrap()
            .robot
            .unwrap();
        assert_eq!(robot.tool.length, 150.0);
        let expected = appg::robot::BaseFrame {
            x: 500.0,
            y: -20.0,
            a: 90.0,
            ..Default::default()
        };
        assert_eq!(robot.placement, appg::robot::Placement::Base(expected));
        let file =
            serde_json::json!({"robot": {"placement": {"base": {"x": 1, "y": 2, "z": 3, "a": 0, "b": 0, "c": 0}}}});
        let auto = command.clone().get_matches_from(["run", "--place", "auto"]);
        let robot = apply(file, &auto, &[Group::Checks]).unwrap().robot.unwrap();
        assert_eq!(
            robot.placement,
            appg::robot::Placement::Auto,
            "--place auto overrides the file"
        );
        for (args, says) in [
            (
                &["run", "--base", "1,2,3"][..],
                "six numbers X,Y,Z,A,B,C (mm, deg), got 3",
            ),
            (&["run", "--base", "1,2,3,a,0,0"][..], "needs six numbers"),
            (
                &["run", "--tool-length", "-5"][..],
                "tool.length must be in (0, 5000] mm, got -5 (set by --tool-length)",
            ),
        ] {
            let m = command.clone().get_matches_from(args);
            let e = apply(serde_json::json!({}), &m, &[Group::Checks])
                .unwrap_err()
                .to_string();
            assert!(e.contains(says), "{args:?}: {e}");
        }
        let both = command.try_get_matches_from(["run", "--place", "auto", "--base", "0,0,0,0,0,0"]);
        assert!(both.is_err(), "--place and --base conflict");
    }
}
