//! A wake case of a session — its final wake (`wake-N.json`), its series
//! (`wake-series-N.json`) or its field planes (`field-N.json`) — rendered in
//! the format asked for.

use super::document::{WakeDocument, WakeSeriesDocument, EXPORT_SCHEMA_VERSION};
use super::request::{default_name, Content, Format, InfoOf, Rendered, Request, What};
use super::{wake as wk, wake_vtk, ExportError};
use crate::session::{names, Session};
use crate::wake::field::FieldGrid;
use crate::wake::{Wake, WakeSeries};

/// The case number of `request.solution` (default `0`).
fn case_number(request: &Request) -> Result<usize, ExportError> {
    let case = request.solution.unwrap_or("0");
    case.parse()
        .map_err(|_| ExportError::WakeCaseNumber(case.to_string()))
}

/// Wake markers, the wake series or field planes of wake case
/// `request.solution` (default `0`); a collection's pieces stop at
/// `cancelled` ([`ExportError::Cancelled`]).
pub fn render(
    session: &Session,
    request: &Request,
    info: InfoOf,
    cancelled: &dyn Fn() -> bool,
) -> Result<Rendered, ExportError> {
    let index = case_number(request)?;
    let info = info(Some(index.to_string()));
    let missing = || ExportError::NoWakeCase {
        session: session.id().to_string(),
        index,
    };
    let title = format!("wingbeat {} case {index}", session.id());
    let format = request.format;
    let name = default_name(request.what, &index.to_string());
    let unstructured = format == Format::Vtu;
    let content = match request.what {
        What::WakeSeries => {
            // A session without the series may still hold the wake: say which.
            session
                .read_result::<serde_json::Value>(&names::wake_case(index))
                .map_err(|_| missing())?;
            let series: WakeSeries =
                session
                    .read_result(&names::wake_series(index))
                    .map_err(|_| ExportError::NoWakeSeries {
                        session: session.id().to_string(),
                        index,
                    })?;
            match format {
                Format::Csv => Content::File(wk::series_csv(&series).into_bytes()),
                Format::Json => Content::File(serde_json::to_vec(&WakeSeriesDocument {
                    schema_version: EXPORT_SCHEMA_VERSION,
                    info: info.clone(),
                    series,
                })?),
                _ => Content::Collection(wake_vtk::series_collection(
                    &series,
                    unstructured,
                    cancelled,
                )?),
            }
        }
        What::Wake => {
            let wake: Wake = session
                .read_result(&names::wake_case(index))
                .map_err(|_| missing())?;
            Content::File(match format {
                Format::Csv => wk::markers_csv(&wake.markers).into_bytes(),
                Format::Json => serde_json::to_vec(&WakeDocument {
                    schema_version: EXPORT_SCHEMA_VERSION,
                    info: info.clone(),
                    wake,
                })?,
                Format::Vtk => wk::wake_vtk(&wake.markers, &title).into_bytes(),
                _ => wake_vtk::wake_xml(&wake.markers, wake.time_s, unstructured),
            })
        }
        _ => {
            let fields: Vec<FieldGrid> = session
                .read_result(&names::field_case(index))
                .map_err(|_| missing())?;
            if fields.is_empty() {
                return Err(missing());
            }
            match format {
                Format::Csv => Content::File(wk::fields_csv(&fields).into_bytes()),
                Format::Json => Content::File(serde_json::to_vec_pretty(&fields)?),
                Format::Vtk => Content::File(wk::fields_vtk(&fields, &title).into_bytes()),
                Format::Vtu => Content::File(wake_vtk::fields_mesh(&fields).vtu().into_bytes()),
                _ => Content::Collection(wake_vtk::fields_collection(&fields, cancelled)?),
            }
        }
    };
    Ok(Rendered::new(name, request, content, info))
}
