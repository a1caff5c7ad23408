//! `wingbeat plot` and the workbench's figure exports: one [`Plot`] of a
//! session, built as a [`super::figure::Figure`], drawn as SVG
//! ([`super::figure_svg`]) and, for PNG, that SVG rasterised
//! ([`super::figure_png`]), with its sidecar `FILE.svg.meta.json` like every
//! export that does not carry its info (docs/formats.md#figures).
//!
//! Which figures a session gives ([`figures_of`]): a speed sweep the three
//! sweep figures, a session with a solution the histories and the wingbeat
//! of one solution, a wake study its wake; a figure the session cannot give
//! is refused naming those it can.

use std::path::Path;

use super::document::ExportInfo;
use super::figure::{self, Plot};
use super::request::{solution_or_default, Content, Rendered, Source};
use super::{figure_png, figure_svg, wingbeat as wx, ExportError};
use crate::preset::provenance::Provenance;
use crate::session::names;
use crate::study::replay;
use crate::study::results::StudyResults;
use crate::wake::Wake;

/// The file format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum FigureFormat {
    /// Scalable vector graphics: sharp at any size, text editable.
    #[default]
    Svg,
    /// A bitmap at `--dpi` (default 300) of the same drawing.
    Png,
}

impl FigureFormat {
    /// Every figure format, the default first.
    pub const ALL: [FigureFormat; 2] = [FigureFormat::Svg, FigureFormat::Png];

    /// The file extension (and the name on the command line).
    pub fn extension(self) -> &'static str {
        match self {
            FigureFormat::Svg => "svg",
            FigureFormat::Png => "png",
        }
    }

    /// The format a path's extension names (`None` for another extension).
    pub fn of_path(path: &Path) -> Option<FigureFormat> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Self::ALL.into_iter().find(|f| f.extension() == ext)
    }
}

/// One figure asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlotRequest<'a> {
    /// Which figure.
    pub plot: Plot,
    /// A solution id for `histories` and `wingbeat` (default the best of
    /// the first point); a wake case number for `wake` (default 0); unused
    /// otherwise.
    pub solution: Option<&'a str>,
    /// SVG or PNG.
    pub format: FigureFormat,
    /// Resolution of a PNG (dots per inch; [`figure_png::DPI_RANGE`]).
    pub dpi: u32,
}

impl<'a> PlotRequest<'a> {
    /// `plot` of `solution` as SVG.
    pub fn svg(plot: Plot, solution: Option<&'a str>) -> PlotRequest<'a> {
        PlotRequest {
            plot,
            solution,
            format: FigureFormat::Svg,
            dpi: figure_png::DEFAULT_DPI,
        }
    }
}

/// The figures the session of `results` gives, in [`Plot::ALL`] order.
pub fn figures_of(results: &StudyResults) -> Vec<Plot> {
    Plot::ALL
        .into_iter()
        .filter(|&p| why_not(results, p).is_none())
        .collect()
}

/// Why the session of `results` cannot give `plot` (`None` if it can).
fn why_not(results: &StudyResults, plot: Plot) -> Option<String> {
    let study = &results.study;
    match plot {
        Plot::PowerCurve | Plot::SpeedKinematics | Plot::Envelopes => {
            let sweep = results
                .points
                .iter()
                .any(|p| p.condition.speed_ms.is_some());
            (!sweep).then(|| {
                format!("study {study} has no fixed-speed points (it needs a speed sweep)")
            })
        }
        Plot::Histories | Plot::Wingbeat => replay::default_solution(results)
            .is_none()
            .then(|| format!("study {study} has no solution (it needs an optimisation)")),
        Plot::Wake => results
            .wake
            .is_none()
            .then(|| format!("study {study} is not a wake study")),
    }
}

/// Refuses a figure the session cannot give, naming the `--solution`
/// asked for and the figures it can give.
fn check_plot(
    results: &StudyResults,
    plot: Plot,
    solution: Option<&str>,
) -> Result<(), ExportError> {
    let Some(mut why) = why_not(results, plot) else {
        return Ok(());
    };
    if let Some(id) = solution {
        why = format!("--solution {id}: {why}");
    }
    let can = figures_of(results);
    let reason = if can.is_empty() {
        format!("{why}; this session gives no figure (`wingbeat export --what tables` writes its tables)")
    } else {
        let names: Vec<&str> = can.iter().map(|p| p.name()).collect();
        format!("{why}; this session's figures: {}", names.join(", "))
    };
    Err(ExportError::Figure {
        figure: plot.name(),
        reason,
    })
}

/// The default file stem of a figure: `plot-NAME[-ID]`.
pub fn default_name(plot: Plot, id: Option<&str>) -> String {
    match id {
        Some(id) => format!("plot-{}-{id}", plot.name()),
        None => format!("plot-{}", plot.name()),
    }
}

/// Postures drawn in the `wingbeat` figure, and samples of its paths.
const WINGBEAT_POSTURES: usize = 8;
const WINGBEAT_PATH_SAMPLES: usize = 200;

/// The figure of `request` (see [`PlotRequest`]) in its format, with its
/// default file stem ([`default_name`]) and info.
pub fn render(source: &Source, request: &PlotRequest) -> Result<Rendered, ExportError> {
    let (plot, solution) = (request.plot, request.solution);
    if request.format == FigureFormat::Png {
        figure_png::check_dpi(request.dpi)?;
    }
    let results = source.results;
    check_plot(results, plot, solution)?;
    let (fig, id) = match plot {
        Plot::PowerCurve => (figure::power_curve(results)?, None),
        Plot::SpeedKinematics => (figure::speed_kinematics(results)?, None),
        Plot::Envelopes => (figure::envelopes(results)?, None),
        Plot::Histories => {
            let id = solution_or_default(results, solution)?;
            let table = (source.histories)(&id)?;
            (figure::histories(&table, &id)?, Some(id))
        }
        Plot::Wingbeat => {
            let id = solution_or_default(results, solution)?;
            let wing = wx::solution_wing(results, &id)?;
            let fig = figure::wingbeat(&wing, WINGBEAT_POSTURES, WINGBEAT_PATH_SAMPLES);
            (fig, Some(id))
        }
        Plot::Wake => {
            let case = solution.unwrap_or("0");
            let index: usize = case
                .parse()
                .map_err(|_| ExportError::WakeCaseNumber(case.to_string()))?;
            let wake: Wake = source
                .session
                .read_result(&names::wake_case(index))
                .map_err(|_| ExportError::NoWakeCase {
                    session: source.session.id().to_string(),
                    index,
                })?;
            let title = format!(
                "Wake of case {index} at t = {:.3} s ({} markers)",
                wake.time_s,
                wake.markers.len()
            );
            (figure::wake(&wake.markers, &title), Some(index.to_string()))
        }
    };
    let svg = figure_svg::svg(&fig)?;
    let bytes = match request.format {
        FigureFormat::Svg => svg,
        FigureFormat::Png => figure_png::png(&svg, request.dpi)?,
    };
    let extension = request.format.extension();
    let name = default_name(plot, id.as_deref());
    let info = ExportInfo {
        what: format!("plot {}", plot.name()),
        format: extension.to_string(),
        session: source.session.id().to_string(),
        solution: id,
        table: None,
        provenance: Provenance::of_results(results),
    };
    Ok(Rendered {
        name,
        extension,
        content: Content::File(bytes),
        info,
        sidecar: true,
    })
}
