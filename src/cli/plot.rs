//! `wingbeat plot`: a figure of a session as an SVG or PNG file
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
use crate::export::figure_png::{DEFAULT_DPI, DPI_RANGE};
use crate::export::plot::{FigureFormat, PlotRequest};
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
    /// SVG or PNG (default: the extension of --out, else SVG).
    #[arg(long, value_enum)]
    pub format: Option<FigureFormat>,
    /// PNG resolution in dots per inch (default 300; 72–1200). The figure
    /// keeps its printed size: 3.5 in per column.
    #[arg(long, value_name = "DPI")]
    pub dpi: Option<u32>,
    /// Output file, ending in `.svg` or `.png`, or `-` for standard output
    /// (default: `exports/plot-WHAT[-ID].svg` in the session directory,
    /// `.png` with --format png). An existing file needs --force.
    #[arg(long, value_name = "FILE.svg|FILE.png", value_hint = clap::ValueHint::FilePath)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing file given by --out.
    #[arg(long)]
    pub force: bool,
}

/// The figure's format: `--format`, else the extension of `--out`, else
/// SVG; a path of another extension, or one contradicting `--format`, is
/// refused, and so is `--dpi` for an SVG.
fn format_of(args: &PlotArgs) -> Result<FigureFormat, CliError> {
    let of_out = match &args.out {
        Some(out) if out.as_os_str() != "-" => {
            Some(FigureFormat::of_path(out).ok_or_else(|| {
                CliError::BadInput(format!(
                    "--out {}: figures are SVG or PNG files; give a path ending in .svg or .png",
                    out.display()
                ))
            })?)
        }
        _ => None,
    };
    let format = match (args.format, of_out) {
        (Some(f), Some(o)) if f != o => {
            return Err(CliError::BadInput(format!(
                "--format {} contradicts --out {} (a .{} file)",
                f.extension(),
                args.out
                    .as_deref()
                    .unwrap_or_else(|| "-".as_ref())
                    .display(),
                o.extension()
            )))
        }
        (f, o) => f.or(o).unwrap_or_default(),
    };
    if format == FigureFormat::Svg && args.dpi.is_some() {
        return Err(CliError::BadInput(
            "--dpi applies to PNG figures (an SVG has no resolution); give --format png or \
             --out FILE.png"
                .into(),
        ));
    }
    Ok(format)
}

/// Run `wingbeat plot`: write the figure and its sidecar, print its path.
pub fn run(args: &PlotArgs) -> CliResult {
    let format = format_of(args)?;
    let dpi = args.dpi.unwrap_or(DEFAULT_DPI);
    debug_assert!((DPI_RANGE.0..=DPI_RANGE.1).contains(&DEFAULT_DPI));
    if let Some(out) = &args.out {
        check_user_output(out, args.force)?;
    }
    let (s, results) = open(&args.session)?;
    let histories = |id: &str| stored_or_replayed(&s, &results, id);
    let source = export::Source {
        session: &s,
        results: &results,
        histories: &histories,
    };
    let request = PlotRequest {
        plot: args.what,
        solution: args.solution.as_deref(),
        format,
        dpi,
    };
    let rendered = plot::render(&source, &request)?;
    write(&s, &rendered, args.out.as_deref(), args.force)
}
