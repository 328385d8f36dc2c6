//! Argument parsing (clap derive), dispatch and the error policy: every failure is one line
//! `appg: ...` on stderr and a non-zero exit (2 for usage, 1 for everything else), never a
//! panic message. A run that finishes with a check failed (path violations, robot cell errors,
//! structure over tolerance) writes everything and exits 3.

mod distance;
mod option_flags;
mod outputs;
mod progress;
mod prototype;
mod run;
mod summary;
mod topology;

use appg::export::json::BulkPlacement;
use appg::export::settings::ExportSettings;
use appg::mesh::SourceSelection;
use appg::pipeline::PipelineOptions;
use appg::{Error, Result};
use clap::{ArgMatches, Args, CommandFactory, FromArgMatches, Parser, Subcommand};
use option_flags::Group;
use serde_json::Value;
use std::path::PathBuf;
use std::process::ExitCode;

/// The exit codes, for `--help` and the README.
const EXIT_CODES: &str = "Exit codes: 0 done and printable; 1 failed (bad input, I/O; one line on stderr); \
2 usage error; 3 done, every output written, but a check failed: the path has violations, the \
robot cell found errors or the structure check failed (the summary and stderr say which); 141 \
stdout closed by its reader (`| head`), as the shell reports a tool a closed pipe stopped.";

/// The exit code once stdout's reader has gone: 128 + SIGPIPE, what a shell reports for a tool the
/// closed pipe stopped, so a script with `pipefail` sees the output was cut.
const STDOUT_CLOSED: i32 = 141;

/// The exit code of a finished run whose checks failed.
const NOT_PRINTABLE: u8 = 3;

#[derive(Parser)]
#[command(
    name = "appg",
    version,
    about = "Robotic spatial printing paths for branching tube meshes (Shi et al. 2022)",
    after_help = EXIT_CODES
)]
struct Cli {
    /// No progress on stderr.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the two-branch prototype (700 mm), run every stage with the paper's defaults and write
    /// every export and picture.
    Demo {
        /// Output directory.
        #[arg(short, long, default_value = "appg-out")]
        out: PathBuf,
    },
    /// Write one of the paper's prototype meshes (.obj, .ply or .stl by the extension).
    #[command(allow_negative_numbers = true)]
    Prototype(prototype::PrototypeArgs),
    /// Run the whole pipeline on a mesh and write every export and picture.
    #[command(allow_negative_numbers = true)]
    Run(RunArgs),
    /// Geodesic distance by the heat method: one value per vertex per line, timings as JSON.
    #[command(allow_negative_numbers = true)]
    Distance(distance::DistanceArgs),
    /// The topology report: branches, joints, leaves, cycles, class.
    #[command(allow_negative_numbers = true)]
    Topology(TopologyArgs),
}

/// Which option flags each command takes (added to the parser by [`option_flags::add`]).
const COMMAND_FLAGS: [(&str, &[Group]); 3] = [
    ("run", &[Group::Heat, Group::Layers, Group::Print, Group::Checks]),
    ("topology", &[Group::Heat, Group::Layers]),
    ("distance", &[Group::Heat]),
];

/// The parameters `run` and `topology` share besides the option flags: the mesh, the source and
/// sinks, an options file.
#[derive(Args)]
struct StageArgs {
    /// Mesh file (.obj, .ply, .stl).
    mesh: PathBuf,
    /// Pipeline options as a JSON file (docs/options.md); the flags below override its fields.
    #[arg(long)]
    options: Option<PathBuf>,
    /// The source (printing base): auto (lowest boundary loop), loop:N, or vertices:FILE (JSON
    /// list) [default: auto].
    #[arg(long, value_parser = parse_source)]
    source: Option<SourceArg>,
    /// Sink vertices as a JSON list file [default: every other boundary loop].
    #[arg(long)]
    sinks: Option<PathBuf>,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    stages: StageArgs,
    /// Robot and printer settings of the exports: a JSON file `{"krl": {...}, "rapid": {...},
    /// "gcode": {...}}` (KRL tool, base, extruder_output; RAPID tool, wobj, extruder_signal; ...).
    #[arg(long)]
    export_settings: Option<PathBuf>,
    /// Output directory.
    #[arg(short, long, default_value = "appg-out")]
    out: PathBuf,
    /// A JSON summary on stdout instead of the table.
    #[arg(long)]
    json: bool,
    /// The per-vertex layer field and the layer curves' points inline in result.json instead of
    /// in field.npy and layer_points.npy next to it.
    #[arg(long, alias = "inline-field")]
    inline: bool,
}

#[derive(Args)]
struct TopologyArgs {
    #[command(flatten)]
    stages: StageArgs,
    /// The report as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Clone)]
enum SourceArg {
    Auto,
    Loop(usize),
    Vertices(PathBuf),
}

fn parse_source(s: &str) -> std::result::Result<SourceArg, String> {
    if s == "auto" {
        Ok(SourceArg::Auto)
    } else if let Some(n) = s.strip_prefix("loop:") {
        n.parse()
            .map(SourceArg::Loop)
            .map_err(|_| format!("loop:N needs a loop index, got {n:?}"))
    } else if let Some(f) = s.strip_prefix("vertices:") {
        Ok(SourceArg::Vertices(PathBuf::from(f)))
    } else {
        Err(format!("expected auto, loop:N or vertices:FILE, got {s:?}"))
    }
}

/// A JSON file's document, for `--options`.
fn read_json(path: &std::path::Path) -> Result<Value> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: format!("cannot read the options: {e}"),
    })?;
    serde_json::from_str(&text).map_err(|e| Error::InvalidArgument(format!("{}: {e}", path.display())))
}

impl StageArgs {
    /// The pipeline options: the options file (or the defaults), its source and sinks replaced
    /// by `--source` / `--sinks`, then the option flags of `groups` in `matches`.
    fn options(&self, matches: &ArgMatches, groups: &[Group]) -> Result<PipelineOptions> {
        let mut value = match &self.options {
            Some(file) => read_json(file)?,
            None => Value::Object(Default::default()),
        };
        if let Some(source) = &self.source {
            let selection = match source {
                SourceArg::Auto => SourceSelection::Auto,
                SourceArg::Loop(i) => SourceSelection::Loop(*i),
                SourceArg::Vertices(f) => SourceSelection::Vertices(appg::mesh::io::read_vertex_set_json(f)?),
            };
            if let Some(e) = ends(&mut value) {
                e.insert("source".into(), serde_json::to_value(selection).unwrap_or_default());
            }
        }
        if let Some(file) = &self.sinks {
            let sinks = appg::mesh::io::read_vertex_set_json(file)?;
            if let Some(e) = ends(&mut value) {
                e.insert("sinks".into(), Value::from(sinks));
            }
        }
        option_flags::apply(value, matches, groups)
    }
}

/// The `ends` object of an options document, made if missing.
fn ends(value: &mut Value) -> Option<&mut serde_json::Map<String, Value>> {
    let map = value.as_object_mut()?;
    map.entry("ends")
        .or_insert_with(|| Value::Object(Default::default()))
        .as_object_mut()
}

/// The command line parser: the derived commands with the option flags added.
fn command() -> clap::Command {
    COMMAND_FLAGS.iter().fold(Cli::command(), |c, (name, groups)| {
        c.mut_subcommand(*name, |sub| option_flags::add(sub, groups))
    })
}

/// The option flag groups of the command `name`.
fn groups(name: &str) -> &'static [Group] {
    COMMAND_FLAGS.iter().find(|(n, _)| *n == name).map_or(&[], |(_, g)| g)
}

/// Parses the arguments, runs the command and turns any failure into one line and an exit code.
pub fn main() -> ExitCode {
    // This process is appg's own: freed memory is kept for the stages that follow.
    appg::keep_freed_memory();
    // A bug must still end in one line, not a backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".into());
        // stdout closed by its reader (`appg run --help | head`): nothing to say to anyone.
        if msg.starts_with("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(STDOUT_CLOSED);
        }
        eprintln!("appg: internal error: {msg} (please report this)");
    }));
    let parsed = command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m).map(|cli| (cli, m)));
    let (cli, matches) = match parsed {
        Ok(parsed) => parsed,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            print!("{e}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            let text = e.to_string();
            let line = text
                .lines()
                .find_map(|l| l.strip_prefix("error: "))
                .unwrap_or("missing command: demo, prototype, run, distance or topology");
            eprintln!("appg: {line} (see appg --help)");
            return ExitCode::from(2);
        }
    };
    let progress = progress::Progress::new(cli.quiet);
    let (name, sub) = matches.subcommand().unwrap_or(("", &matches));
    let groups = groups(name);
    let result = match cli.command {
        Command::Demo { out } => run::demo(&out, &progress),
        Command::Prototype(args) => prototype::run(&args).map(|()| run::Verdict::printable()),
        Command::Run(args) => args.stages.options(sub, groups).and_then(|o| {
            let settings = match &args.export_settings {
                Some(file) => ExportSettings::load(file)?,
                None => ExportSettings::default(),
            };
            let bulk = if args.inline {
                BulkPlacement::Inline
            } else {
                BulkPlacement::Companion
            };
            let report = run::Report {
                out: &args.out,
                bulk,
                json: args.json,
                compare: &[],
            };
            run::run(&args.stages.mesh, &o, &settings, &report, &progress)
        }),
        Command::Distance(args) => option_flags::apply(Value::Object(Default::default()), sub, groups)
            .and_then(|o| distance::run(&args, &o.heat))
            .map(|()| run::Verdict::printable()),
        Command::Topology(args) => args
            .stages
            .options(sub, groups)
            .and_then(|o| topology::run(&args.stages.mesh, &o, args.json))
            .map(|()| run::Verdict::printable()),
    };
    // Ends an open stage line, so an error message starts on its own line.
    drop(progress);
    match result {
        Ok(verdict) if verdict.failed.is_empty() => ExitCode::SUCCESS,
        Ok(verdict) => {
            eprintln!("appg: not printable: {}", verdict.failed.join("; "));
            ExitCode::from(NOT_PRINTABLE)
        }
        Err(e) => {
            eprintln!("appg: {e}");
            ExitCode::FAILURE
        }
    }
}
