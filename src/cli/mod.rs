//! The `wingbeat` command line (docs/formats.md#command-documents). Every command that prints results
//! accepts `--json`; errors go to stderr with exit code 2 for bad input.
//!
//! Floor 8 of `docs/architecture.md`: flags in, one call into `job` or
//! `export`, output out; [`error`] is where every error becomes an exit code.

/// Print a formatted line on standard output: `outln!("{x}")?` (a
/// [`CliResult`]; a closed pipe is [`CliError::is_closed_pipe`]).
macro_rules! outln {
    () => { $crate::cli::output::print_line("") };
    ($($arg:tt)*) => { $crate::cli::output::print_line(&format!($($arg)*)) };
}

/// A formatted message on standard error (lost, not fatal, if stderr is closed).
macro_rules! note {
    ($($arg:tt)*) => { $crate::cli::output::note(&format!($($arg)*)) };
}

pub mod bench;
pub mod complete;
pub mod error;
pub mod eval;
pub mod export;
pub mod keys;
pub mod manage;
pub mod manual;
pub mod merge;
pub mod output;
pub mod plot;
pub mod presets;
pub mod progress;
pub mod record;
pub mod rerun;
pub mod run;
pub mod schema;
pub mod show;
pub mod slurm;
pub mod tables;
pub mod validation;

use clap::{Parser, Subcommand};
use clap_complete::ArgValueCompleter;

pub use error::{CliError, CliResult};

/// wingbeat — predictive simulation of avian wingbeats and wakes (after Parslew 2012).
#[derive(Debug, Parser)]
#[command(
    name = "wingbeat",
    version,
    long_version = record::long_version(),
    about,
    long_about = None
)]
pub struct Cli {
    /// What to do (default: open the workbench).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the built-in studies (optimisation, scan, wake) and birds.
    Presets {
        /// Only this kind of preset.
        #[arg(long, value_enum)]
        kind: Option<presets::PresetKind>,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// One inverse dynamic evaluation of a wingbeat.
    Eval(eval::EvalArgs),
    /// Run a study preset headless into a session.
    Run(run::RunArgs),
    /// Combine the shard sessions of one study (`run --shard I/N`) into one session.
    Merge(merge::MergeArgs),
    /// Write (and with --submit, submit) SLURM job-array scripts for a sharded study.
    Slurm(slurm::SlurmArgs),
    /// List the saved sessions.
    Sessions {
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// Show one session: status, progress and results.
    Show {
        /// Session: path, id or unique id prefix.
        #[arg(add = ArgValueCompleter::new(complete::sessions))]
        session: String,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// Run a session's study again from its provenance record and say whether the numbers agree.
    Rerun(rerun::RerunArgs),
    /// Print the JSON Schema of a document wingbeat writes (without a name: list them).
    Schema(schema::SchemaArgs),
    /// Export solutions or a solution's time histories from a session.
    Export(export::ExportArgs),
    /// Draw a figure of a session (power curve, kinematics, envelopes,
    /// histories, wingbeat, wake) as SVG.
    Plot(plot::PlotArgs),
    /// Stop the worker of running sessions (SIGTERM; waits for `cancelled`; checkpoints are kept).
    Cancel(manage::CancelArgs),
    /// Delete sessions (asks first unless --yes; refuses a running one unless --force).
    Rm(manage::RmArgs),
    /// Print the script that registers wingbeat's completions in a shell:
    /// `source <(wingbeat completions bash)` (README: Shell completion).
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the manual page, or write one page per command with --out DIR.
    Man(manual::ManArgs),
    /// Measure the speed of the model on this machine.
    Bench(bench::BenchArgs),
    /// Open the terminal workbench (the default without a subcommand).
    Tui,
}

/// What the command line asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Start {
    /// The terminal workbench (`wingbeat` or `wingbeat tui`), which the
    /// binary opens: the command line and the workbench share a floor and
    /// do not call each other (`docs/architecture.md`).
    Workbench,
    /// A command ran; the process exits with this code.
    Exit(i32),
}

/// Parses the command line and runs any command but the workbench.
pub fn main() -> Start {
    complete::answer_if_asked();
    let cli = Cli::parse();
    let result = match &cli.command {
        None | Some(Command::Tui) => return Start::Workbench,
        Some(Command::Presets { kind, json }) => presets::run(*kind, *json),
        Some(Command::Eval(args)) => eval::run(args),
        Some(Command::Run(args)) => run::run(args),
        Some(Command::Merge(args)) => merge::run(args),
        Some(Command::Slurm(args)) => slurm::run(args),
        Some(Command::Sessions { json }) => show::sessions(*json),
        Some(Command::Show { session, json }) => show::show(session, *json),
        Some(Command::Rerun(args)) => rerun::run(args),
        Some(Command::Schema(args)) => schema::run(args),
        Some(Command::Export(args)) => export::run(args),
        Some(Command::Plot(args)) => plot::run(args),
        Some(Command::Cancel(args)) => manage::cancel(args),
        Some(Command::Rm(args)) => manage::rm(args),
        Some(Command::Completions { shell }) => manual::completions(*shell),
        Some(Command::Man(args)) => manual::man(args),
        Some(Command::Bench(args)) => bench::run(args),
    };
    Start::Exit(exit_code(result))
}

/// The exit code of a command's result, its error reported on stderr.
pub fn exit_code(result: CliResult) -> i32 {
    match result {
        Ok(()) => error::SUCCESS,
        Err(e) if e.is_closed_pipe() => error::SUCCESS,
        Err(e) => {
            output::note(&format!("wingbeat: error: {e}"));
            e.exit_code()
        }
    }
}
