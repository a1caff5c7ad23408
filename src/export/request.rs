//! What can be exported, in which format, and the one dispatch from a
//! [`Request`] to the renderer that makes its bytes ([`render`]).

use std::path::{Path, PathBuf};

use super::document::{
    sidecar_bytes, sidecar_path, ExportInfo, HistoriesDocument, PointSolutions, SolutionsDocument,
    WakeDocument, EXPORT_SCHEMA_VERSION,
};
use super::history::{HistoryColumns, HistoryTable};
use super::wingbeat::{self as wx, PictureInfo};
use super::{pretty, solutions, wake as wk, ExportError};
use crate::model::geometry::PathFrame;
use crate::session::{names, Session};
use crate::study::replay::{self, SolutionWing};
use crate::study::results::StudyResults;
use crate::wake::field::FieldGrid;
use crate::wake::Wake;

/// What to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum What {
    /// Every solution (and rejected end point) of every point.
    Solutions,
    /// Joint angle and extension histories of one solution.
    Kinematics,
    /// Force, torque and power histories of one solution.
    Forces,
    /// The study's tables (one CSV file per table, or one JSON file).
    Tables,
    /// Wake markers (needs a wake in the session).
    Wake,
    /// Velocity and vorticity field planes (needs a wake in the session).
    Field,
    /// The wing's outline at `--instants` instants of one solution's beat.
    Postures,
    /// The wingtip and wrist paths over one solution's beat.
    Paths,
}

impl What {
    /// The name on the command line (`--what NAME`) and in file names.
    pub fn name(self) -> &'static str {
        match self {
            What::Solutions => "solutions",
            What::Kinematics => "kinematics",
            What::Forces => "forces",
            What::Tables => "tables",
            What::Wake => "wake",
            What::Field => "field",
            What::Postures => "postures",
            What::Paths => "paths",
        }
    }
}

/// File format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row carrying units.
    Csv,
    /// JSON.
    Json,
    /// Legacy VTK (ParaView), for wakes, fields, postures and paths.
    Vtk,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Vtk => "vtk",
        }
    }
}

/// Axes of the postures and paths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum FrameChoice {
    /// Body axes: the shoulder stays at the origin.
    #[default]
    Body,
    /// Axes fixed in still air: the bird advances at `+V t` along x0.
    StillAir,
}

/// How postures and paths are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PictureOptions {
    /// Axes of the positions.
    pub frame: FrameChoice,
    /// Number of instants (default 8 postures, 100 path samples).
    pub instants: Option<usize>,
}

/// Allowed number of instants of postures.
pub const POSTURE_INSTANTS: (usize, usize) = (1, 1000);
/// Allowed number of instants of paths.
pub const PATH_INSTANTS: (usize, usize) = (2, 100_000);

/// One export asked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Request<'a> {
    /// What.
    pub what: What,
    /// In which format.
    pub format: Format,
    /// The solution id (`POINT.RANK`; default: the best of the first point),
    /// or for wakes and fields the case number (default `0`).
    pub solution: Option<&'a str>,
    /// Sampling of postures and paths.
    pub pictures: PictureOptions,
}

/// Where a solution's time histories come from: the stored ones
/// ([`HistoryTable::load`]), or those and, for sessions that lack them, a
/// replay by the run layer.
pub type HistorySource<'a> = &'a dyn Fn(&str) -> Result<HistoryTable, ExportError>;

/// What an export reads.
#[derive(Clone, Copy)]
pub struct Source<'a> {
    /// The session (wake cases, stored histories).
    pub session: &'a Session,
    /// Its results.
    pub results: &'a StudyResults,
    /// The time histories of a solution.
    pub histories: HistorySource<'a>,
}

/// The bytes of an export, its default file stem (`kinematics-0.1`) and
/// what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The file's contents.
    pub bytes: Vec<u8>,
    /// Default file name without extension.
    pub name: String,
    /// What it is and what produced it: in a JSON export's `info`, else in
    /// its sidecar.
    pub info: ExportInfo,
    /// The bytes do not carry the info (CSV, VTK, the field JSON array):
    /// the export is written with a sidecar ([`Rendered::files`]).
    pub sidecar: bool,
}

impl Rendered {
    /// The files that make the export at `path`: the export, then its
    /// sidecar `PATH.meta.json` when it needs one.
    pub fn files(&self, path: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>, ExportError> {
        let mut files = vec![(path.to_path_buf(), self.bytes.clone())];
        if self.sidecar {
            files.push((sidecar_path(path), sidecar_bytes(&self.info, path)?));
        }
        Ok(files)
    }
}

/// The default file stem of `what` of solution (or wake case) `id`:
/// `solutions`, else `WHAT-ID`.
pub fn default_name(what: What, id: &str) -> String {
    match what {
        What::Solutions => what.name().to_string(),
        w => format!("{}-{id}", w.name()),
    }
}

/// Renders one export (every `what` but [`What::Tables`], which is one
/// file per table: see [`super::tables`]).
pub fn render(source: &Source, request: &Request) -> Result<Rendered, ExportError> {
    let info = |solution: Option<String>| {
        ExportInfo::new(
            source.session,
            source.results,
            request.what,
            request.format,
            solution,
        )
    };
    let (bytes, name, info) =
        match request.what {
            What::Tables => {
                return Err(ExportError::Unsupported(
                    "--what tables writes one file per table; use `wingbeat export`",
                ))
            }
            What::Wake | What::Field => render_wake(source.session, request, &info)?,
            What::Postures | What::Paths => render_pictures(source.results, request, &info)?,
            _ if request.format == Format::Vtk => return Err(ExportError::Unsupported(
                "--format vtk applies to --what wake, field, postures and paths; use csv or json",
            )),
            What::Solutions => {
                let info = info(None);
                let bytes = solutions_bytes(source.results, request.format, &info)?;
                (bytes, default_name(What::Solutions, ""), info)
            }
            What::Kinematics | What::Forces => render_histories(source, request, &info)?,
        };
    // A JSON document carries its info, but the field planes are a bare array.
    let sidecar = request.format != Format::Json || request.what == What::Field;
    Ok(Rendered {
        bytes,
        name,
        info,
        sidecar,
    })
}

/// What a renderer returns: the bytes, the default file stem, the info.
type Parts = (Vec<u8>, String, ExportInfo);

/// The [`ExportInfo`] of a renderer's export of a solution (or none).
type InfoOf<'a> = &'a dyn Fn(Option<String>) -> ExportInfo;

fn solutions_bytes(
    results: &StudyResults,
    format: Format,
    info: &ExportInfo,
) -> Result<Vec<u8>, ExportError> {
    if format == Format::Csv {
        return solutions::to_csv(results);
    }
    let points = results
        .points
        .iter()
        .map(|p| PointSolutions {
            index: p.index,
            condition: p.condition.clone(),
            solutions: p.solutions.clone(),
            rejected: p.rejected.clone(),
        })
        .collect();
    pretty(&serde_json::to_value(SolutionsDocument {
        schema_version: EXPORT_SCHEMA_VERSION,
        info: info.clone(),
        points,
    })?)
}

fn solution_or_default(
    results: &StudyResults,
    solution: Option<&str>,
) -> Result<String, ExportError> {
    match solution {
        Some(id) => Ok(id.to_string()),
        None => replay::default_solution(results).ok_or(ExportError::NoSolution),
    }
}

fn render_histories(
    source: &Source,
    request: &Request,
    info: InfoOf,
) -> Result<Parts, ExportError> {
    let id = solution_or_default(source.results, request.solution)?;
    let table = (source.histories)(&id)?;
    let columns = if request.what == What::Kinematics {
        HistoryColumns::Kinematics
    } else {
        HistoryColumns::Forces
    };
    let info = info(Some(id.clone()));
    let bytes = match request.format {
        Format::Csv => table.to_csv(columns)?,
        _ => pretty(&serde_json::to_value(HistoriesDocument {
            schema_version: EXPORT_SCHEMA_VERSION,
            info: info.clone(),
            solution: id.clone(),
            histories: table.document(columns)?,
        })?)?,
    };
    Ok((bytes, default_name(request.what, &id), info))
}

/// Checks `--instants` for `what` (postures or paths) and returns it (or the default).
pub fn instants_for(what: What, instants: Option<usize>) -> Result<usize, ExportError> {
    let ((lower, upper), default, name) = if what == What::Postures {
        (POSTURE_INSTANTS, 8, "postures")
    } else {
        (PATH_INSTANTS, 100, "paths")
    };
    let value = instants.unwrap_or(default);
    if value < lower || value > upper {
        return Err(ExportError::Instants {
            what: name,
            value,
            lower,
            upper,
        });
    }
    Ok(value)
}

fn render_pictures(
    results: &StudyResults,
    request: &Request,
    info: InfoOf,
) -> Result<Parts, ExportError> {
    let id = solution_or_default(results, request.solution)?;
    let wing = wx::solution_wing(results, &id)?;
    let info = info(Some(id.clone()));
    let bytes = picture_bytes(&wing, request, &info)?;
    Ok((bytes, default_name(request.what, &id), info))
}

/// The bytes of a picture export (`What::Postures` or `What::Paths`) of one
/// wing: geometry of its stored kinematics, no aerodynamics; a JSON
/// document carries `export` in its `info`.
pub fn picture_bytes(
    wing: &SolutionWing,
    request: &Request,
    export: &ExportInfo,
) -> Result<Vec<u8>, ExportError> {
    let (what, format, options) = (request.what, request.format, request.pictures);
    let n = instants_for(what, options.instants)?;
    let frame = match options.frame {
        FrameChoice::Body => PathFrame::Body,
        FrameChoice::StillAir => PathFrame::still_air(wing.condition.speed_ms),
    };
    let g = &wing.geometry;
    let info = PictureInfo {
        source: wing.id.clone(),
        frame,
        wing_length_m: g.wing_length_m(),
        wrist_m: g.wrist_m(),
    };
    let k = &wing.kinematics;
    if what == What::Postures {
        let postures = g.postures(k, n, frame);
        return match format {
            Format::Csv => wx::postures_csv(&postures),
            Format::Json => pretty(&wx::postures_json(&info, &postures, export)),
            Format::Vtk => Ok(wx::postures_polylines(&postures)
                .polydata(&wx::vtk_title("postures", &info))
                .into_bytes()),
        };
    }
    let samples = g.paths(k, n, frame);
    match format {
        Format::Csv => wx::paths_csv(&samples),
        Format::Json => pretty(&wx::paths_json(&info, &samples, export)),
        Format::Vtk => {
            let closed = frame == PathFrame::Body && k.frequency_hz > 0.0;
            Ok(wx::paths_polylines(&samples, closed)
                .polydata(&wx::vtk_title("paths", &info))
                .into_bytes())
        }
    }
}

/// Wake markers or field planes of wake case `request.solution` (default `0`).
fn render_wake(session: &Session, request: &Request, info: InfoOf) -> Result<Parts, ExportError> {
    let case = request.solution.unwrap_or("0");
    let index: usize = case
        .parse()
        .map_err(|_| ExportError::WakeCaseNumber(request.solution.unwrap_or_default().into()))?;
    let missing = || ExportError::NoWakeCase {
        session: session.id().to_string(),
        index,
    };
    let title = format!("wingbeat {} case {index}", session.id());
    let info = info(Some(index.to_string()));
    let bytes = if request.what == What::Wake {
        let wake: Wake = session
            .read_result(&names::wake_case(index))
            .map_err(|_| missing())?;
        match request.format {
            Format::Csv => wk::markers_csv(&wake.markers).into_bytes(),
            Format::Json => serde_json::to_vec(&WakeDocument {
                schema_version: EXPORT_SCHEMA_VERSION,
                info: info.clone(),
                wake,
            })?,
            Format::Vtk => wk::wake_vtk(&wake.markers, &title).into_bytes(),
        }
    } else {
        let fields: Vec<FieldGrid> = session
            .read_result(&names::field_case(index))
            .map_err(|_| missing())?;
        let first = fields.first().ok_or_else(missing)?;
        match request.format {
            Format::Csv => wk::fields_csv(&fields).into_bytes(),
            Format::Json => serde_json::to_vec_pretty(&fields)?,
            // Legacy VTK holds one structured grid: the first plane.
            Format::Vtk => wk::field_vtk(first, &title).into_bytes(),
        }
    };
    Ok((bytes, default_name(request.what, &index.to_string()), info))
}
