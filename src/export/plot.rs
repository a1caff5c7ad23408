//! `wingbeat plot` and the workbench's figure exports: one [`Plot`] of a
//! session, built as a [`super::figure::Figure`] and drawn as SVG
//! ([`super::figure_svg`]), with its sidecar `FILE.svg.meta.json` like every
//! export that does not carry its info (docs/formats.md#figures).

use super::document::ExportInfo;
use super::figure::{self, Plot};
use super::request::{solution_or_default, Content, Rendered, Source};
use super::{figure_svg, wingbeat as wx, ExportError};
use crate::preset::provenance::Provenance;
use crate::session::names;
use crate::wake::Wake;

/// The one file extension figures are written with.
pub const EXTENSION: &str = "svg";

/// Postures drawn in the `wingbeat` figure, and samples of its paths.
const WINGBEAT_POSTURES: usize = 8;
const WINGBEAT_PATH_SAMPLES: usize = 200;

/// The figure `plot` of `solution` (a solution id for `histories` and
/// `wingbeat`, default the best of the first point; a wake case number for
/// `wake`, default 0; unused otherwise) as SVG, with its default file stem
/// `plot-NAME[-ID]` and info.
pub fn render(
    source: &Source,
    plot: Plot,
    solution: Option<&str>,
) -> Result<Rendered, ExportError> {
    let results = source.results;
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
    let name = match &id {
        Some(id) => format!("plot-{}-{id}", plot.name()),
        None => format!("plot-{}", plot.name()),
    };
    let info = ExportInfo {
        what: format!("plot {}", plot.name()),
        format: EXTENSION.to_string(),
        session: source.session.id().to_string(),
        solution: id,
        table: None,
        provenance: Provenance::of_results(results),
    };
    Ok(Rendered {
        name,
        extension: EXTENSION,
        content: Content::File(figure_svg::svg(&fig)?),
        info,
        sidecar: true,
    })
}
