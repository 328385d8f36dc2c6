//! The `appg` command line: `appg demo` runs the whole method on the built-in prototype; `run`,
//! `prototype`, `distance` and `topology` expose the stages to designers and scripts.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
