//! Argument parsing (clap derive), dispatch and the error policy: every failure is one line
//! `appg: ...` on stderr and a non-zero exit (2 for usage, 1 for everything else), never a
//! panic message.

mod distance;
mod heat_args;
mod outputs;
mod progress;
mod prototype;
mod run;
mod summary;
mod topology;

use appg::export::settings::ExportSettings;
use appg::heat_method::FieldKind;
use appg::mesh::SourceSelection;
use appg::pipeline::{OrderKind, PipelineOptions};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "appg",
    version,
    about = "Robotic spatial printing paths for branching tube meshes (Shi et al. 2022)"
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

#[derive(Clone, Copy, ValueEnum)]
enum FieldArg {
    Geodesic,
    Equalised,
}

#[derive(Clone, Copy, ValueEnum)]
enum OrderArg {
    Dfs,
    Lfs,
}

/// The parameters `run` and `topology` share: source, sinks, field and layers.
#[derive(Args)]
struct StageArgs {
    /// Mesh file (.obj, .ply, .stl).
    mesh: PathBuf,
    /// The source (printing base): auto (lowest boundary loop), loop:N, or vertices:FILE (JSON list).
    #[arg(long, default_value = "auto", value_parser = parse_source)]
    source: SourceArg,
    /// Sink vertices as a JSON list file (default: every other boundary loop).
    #[arg(long)]
    sinks: Option<PathBuf>,
    /// Layer field: geodesic (even spacing) or equalised (every sink an isoline).
    #[arg(long, value_enum)]
    field: Option<FieldArg>,
    /// Distance between layers (mm).
    #[arg(long, conflicts_with = "layers")]
    layer_interval: Option<f64>,
    /// Number of layers instead of an interval.
    #[arg(long)]
    layers: Option<u32>,
    #[command(flatten)]
    heat: heat_args::HeatArgs,
}

#[derive(Args)]
struct RunArgs {
    #[command(flatten)]
    stages: StageArgs,
    /// Target distance between nodes along a layer (mm).
    #[arg(long)]
    node_interval: Option<f64>,
    /// Printable distance of the external nodes (mm).
    #[arg(long)]
    offset: Option<f64>,
    /// Largest nozzle tilt from gravity (deg).
    #[arg(long)]
    max_tilt: Option<f64>,
    /// Printing speed (m/s).
    #[arg(long)]
    speed: Option<f64>,
    /// Layer order.
    #[arg(long, value_enum)]
    order: Option<OrderArg>,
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

fn parse_source(s: &str) -> Result<SourceArg, String> {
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

impl StageArgs {
    /// The pipeline options these flags set, on top of the defaults.
    fn options(&self) -> appg::Result<PipelineOptions> {
        let mut o = PipelineOptions {
            source: match &self.source {
                SourceArg::Auto => SourceSelection::Auto,
                SourceArg::Loop(i) => SourceSelection::Loop(*i),
                SourceArg::Vertices(f) => SourceSelection::Vertices(appg::mesh::io::read_vertex_set_json(f)?),
            },
            sinks: self
                .sinks
                .as_ref()
                .map(appg::mesh::io::read_vertex_set_json)
                .transpose()?,
            layer_count: self.layers,
            heat: self.heat.options(),
            ..PipelineOptions::default()
        };
        if let Some(f) = self.field {
            o.field = match f {
                FieldArg::Geodesic => FieldKind::Geodesic,
                FieldArg::Equalised => FieldKind::Equalised,
            };
        }
        if let Some(i) = self.layer_interval {
            o.layer_interval = i;
        }
        o.validate()?;
        Ok(o)
    }
}

impl RunArgs {
    fn options(&self) -> appg::Result<PipelineOptions> {
        let mut o = self.stages.options()?;
        let set = |slot: &mut f64, v: Option<f64>| {
            if let Some(v) = v {
                *slot = v;
            }
        };
        set(&mut o.node_interval, self.node_interval);
        set(&mut o.offset, self.offset);
        set(&mut o.max_tilt_deg, self.max_tilt);
        set(&mut o.speed, self.speed);
        if let Some(order) = self.order {
            o.order = match order {
                OrderArg::Dfs => OrderKind::Dfs,
                OrderArg::Lfs => OrderKind::Lfs,
            };
        }
        o.validate()?;
        Ok(o)
    }
}

/// Parses the arguments, runs the command and turns any failure into one line and an exit code.
pub fn main() -> ExitCode {
    // A bug must still end in one line, not a backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".into());
        eprintln!("appg: internal error: {msg} (please report this)");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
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
    let result = match cli.command {
        Command::Demo { out } => run::demo(&out, &progress),
        Command::Prototype(args) => prototype::run(&args),
        Command::Run(args) => args.options().and_then(|o| {
            let settings = match &args.export_settings {
                Some(file) => ExportSettings::load(file)?,
                None => ExportSettings::default(),
            };
            run::run(&args.stages.mesh, &o, &settings, &args.out, args.json, &progress)
        }),
        Command::Distance(args) => distance::run(&args),
        Command::Topology(args) => args
            .stages
            .options()
            .and_then(|o| topology::run(&args.stages.mesh, &o, args.json)),
    };
    // Ends an open stage line, so an error message starts on its own line.
    drop(progress);
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("appg: {e}");
            ExitCode::FAILURE
        }
    }
}
