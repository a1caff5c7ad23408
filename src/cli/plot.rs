//! `wingbeat plot`: a figure of a session as an SVG file
//! (docs/formats.md#figures). The figure comes from
//! [`crate::export::plot::render`] (the workbench's export dialog uses the
//! same), time histories from the session or a replay
//! ([`crate::job::histories::stored_or_replayed`]).

use clap::Args;
use clap_complete::ArgValueCompleter;
use std::path::PathBuf;

use super::error::{CliError, CliResult};
use super::export::{open, write};
use super::output::check_user_output;
use crate::export::figure::Plot;
use crate::export::{self, plot};
use crate::job::histories::stored_or_replayed;

/// Arguments of `wingbeat plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Session: path, id or unique id prefix.
    #[arg(add = ArgValueCompleter::new(super::complete::sessions))]
    pub session: String,
    /// Which figure.
    #[arg(long, value_enum)]
    pub what: Plot,
    /// `histories`, `wingbeat`: the solution id (`POINT.RANK`; default the
    /// best of the first point); `wake`: the wake case (default 0).
    #[arg(long)]
    pub solution: Option<String>,
    /// Output file, ending in `.svg`, or `-` for standard output (default:
    /// `exports/plot-WHAT[-ID].svg` in the session directory). An existing
    /// file needs --force.
    #[arg(long, value_name = "FILE.svg", value_hint = clap::ValueHint::FilePath)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing file given by --out.
    #[arg(long)]
    pub force: bool,
}

/// Run `wingbeat plot`: write the figure and its sidecar, print its path.
pub fn run(args: &PlotArgs) -> CliResult {
    if let Some(out) = &args.out {
        let svg = out.extension().and_then(|e| e.to_str()) == Some(plot::EXTENSION);
        if !svg && out.as_os_str() != "-" {
            return Err(CliError::BadInput(format!(
                "--out {}: figures are SVG files; give a path ending in .svg (PNG is not \
                 written: see docs/formats.md#figures)",
                out.display()
            )));
        }
        check_user_output(out, args.force)?;
    }
    let (s, results) = open(&args.session)?;
    let histories = |id: &str| stored_or_replayed(&s, &results, id);
    let source = export::Source {
        session: &s,
        results: &results,
        histories: &histories,
    };
    let rendered = plot::render(&source, args.what, args.solution.as_deref())?;
    write(&s, &rendered, args.out.as_deref(), args.force)
}
