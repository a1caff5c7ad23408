//! What can be exported, in which format, and the one dispatch from a
//! [`Request`] to the renderer that makes its bytes ([`render`]).

use std::path::{Path, PathBuf};

use super::document::{
    sidecar_bytes, sidecar_path, ExportInfo, HistoriesDocument, PointSolutions, SolutionsDocument,
    EXPORT_SCHEMA_VERSION,
};
use super::history::{HistoryColumns, HistoryTable};
use super::vtk_xml::Collection;
use super::{pretty, solutions, wake_render, wingbeat as wx, ExportError};
use crate::session::Session;
use crate::study::replay;
use crate::study::results::StudyResults;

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
    /// Wake markers at the end of the run (needs a wake in the session).
    Wake,
    /// The wake at every stored step: a time series (needs a wake).
    WakeSeries,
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
            What::WakeSeries => "wake-series",
            What::Field => "field",
            What::Postures => "postures",
            What::Paths => "paths",
        }
    }

    /// The formats this export is written in, the default first
    /// (docs/formats.md#exports).
    pub fn formats(self) -> &'static [Format] {
        use Format::*;
        match self {
            What::Solutions | What::Kinematics | What::Forces | What::Tables => &[Csv, Json],
            What::Wake | What::Postures | What::Paths => &[Csv, Json, Vtk, Vtp, Vtu],
            What::WakeSeries => &[Csv, Json, Vtp, Vtu],
            What::Field => &[Csv, Json, Vtk, Vtu, Vts],
        }
    }

    /// Whether the export is of a wake case (`--solution` is a case number).
    pub fn of_wake(self) -> bool {
        matches!(self, What::Wake | What::WakeSeries | What::Field)
    }
}

/// The exports the session of `results` gives, in [`What`] order: its
/// solutions (an optimisation), a solution's histories, postures and paths
/// (when it has one), its tables, a wake study's wake, wake series and
/// field planes.
pub fn exports_of(results: &StudyResults) -> Vec<What> {
    let solved = replay::default_solution(results).is_some();
    let wake = results.wake.is_some();
    [
        (What::Solutions, !results.points.is_empty()),
        (What::Kinematics, solved),
        (What::Forces, solved),
        (What::Tables, !results.tables.is_empty()),
        (What::Wake, wake),
        (What::WakeSeries, wake),
        (What::Field, wake),
        (What::Postures, solved),
        (What::Paths, solved),
    ]
    .into_iter()
    .filter_map(|(what, given)| given.then_some(what))
    .collect()
}

/// File format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Comma-separated values with a header row carrying units.
    Csv,
    /// JSON.
    Json,
    /// Legacy VTK (ASCII), for wakes, fields, postures and paths.
    Vtk,
    /// VTK XML PolyData, for wakes, wake series (`.pvd`), postures and paths.
    Vtp,
    /// VTK XML UnstructuredGrid (meshio reads it), for every VTK export.
    Vtu,
    /// VTK XML StructuredGrid, for field planes (a `.vtm` of one per plane).
    Vts,
}

impl Format {
    /// The file extension of one file in this format.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Vtk => "vtk",
            Format::Vtp => "vtp",
            Format::Vtu => "vtu",
            Format::Vts => "vts",
        }
    }

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        self.extension()
    }

    /// The extension of the file `what` is written to in this format: a
    /// collection's index (`.pvd` for a wake series in VTK XML, `.vtm` for
    /// field planes as StructuredGrids), else [`Format::extension`].
    pub fn file_extension(self, what: What) -> &'static str {
        match (what, self) {
            (What::WakeSeries, Format::Vtp | Format::Vtu) => "pvd",
            (What::Field, Format::Vts) => "vtm",
            _ => self.extension(),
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

/// What an export is: one file, or pieces tied together by an index file.
#[derive(Debug, Clone, PartialEq)]
pub enum Content {
    /// One file's bytes.
    File(Vec<u8>),
    /// A `.pvd` or `.vtm` and its pieces.
    Collection(Collection),
}

/// The content of an export, its default file stem (`kinematics-0.1`), the
/// extension of its file and what it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// Default file name without extension.
    pub name: String,
    /// The file's extension (`pvd` and `vtm` for collections).
    pub extension: &'static str,
    /// The file, or the collection.
    pub content: Content,
    /// What it is and what produced it: in a JSON export's `info`, else in
    /// its sidecar.
    pub info: ExportInfo,
    /// The content does not carry the info (CSV, VTK, a collection, the
    /// field JSON array): the export is written with a sidecar
    /// ([`Rendered::files`]).
    pub sidecar: bool,
}

impl Rendered {
    /// An export of `request` with `content` and `info`; the sidecar is
    /// decided here, for every export alike.
    pub fn new(name: String, request: &Request, content: Content, info: ExportInfo) -> Rendered {
        // A JSON document carries its info, but the field planes are a bare array.
        let sidecar = request.format != Format::Json || request.what == What::Field;
        Rendered {
            name,
            extension: request.format.file_extension(request.what),
            content,
            info,
            sidecar,
        }
    }

    /// The default file name, `NAME.EXT`.
    pub fn file_name(&self) -> String {
        format!("{}.{}", self.name, self.extension)
    }

    /// The bytes of a one-file export (`None` for a collection).
    pub fn bytes(&self) -> Option<&[u8]> {
        match &self.content {
            Content::File(b) => Some(b),
            Content::Collection(_) => None,
        }
    }

    /// Every file to write for an export to `path`, in writing order: a
    /// collection's pieces go into the directory `path` without its
    /// extension (`exports/wake-series-0/frame-0000.vtp` beside
    /// `exports/wake-series-0.pvd`), then its index, which names them
    /// relative to itself; last the sidecar `PATH.meta.json` when the
    /// export needs one (one per collection, beside its index).
    /// A collection's `path` must end in its extension (the pieces'
    /// directory is the path without it).
    pub fn files(&self, path: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>, ExportError> {
        let mut files = match &self.content {
            Content::File(bytes) => vec![(path.to_path_buf(), bytes.clone())],
            Content::Collection(c) => {
                if path.extension().and_then(|e| e.to_str()) != Some(self.extension) {
                    return Err(ExportError::CollectionPath {
                        path: path.display().to_string(),
                        extension: self.extension,
                    });
                }
                let dir = path.with_extension("");
                let stem = dir
                    .file_name()
                    .map_or_else(|| "pieces".into(), |s| s.to_string_lossy().into_owned());
                let mut files: Vec<(PathBuf, Vec<u8>)> = c
                    .pieces
                    .iter()
                    .map(|p| (dir.join(&p.file), p.bytes.clone()))
                    .collect();
                files.push((path.to_path_buf(), c.index(&stem)));
                files
            }
        };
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

/// Refuses a format `what` is not written in, naming those it is.
pub fn check_format(what: What, format: Format) -> Result<(), ExportError> {
    let allowed = what.formats();
    if allowed.contains(&format) {
        return Ok(());
    }
    Err(ExportError::Format {
        what: what.name(),
        format: format.name(),
        allowed: allowed
            .iter()
            .map(|f| f.name())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

/// Renders one export (every `what` but [`What::Tables`], which is one
/// file per table: see [`super::tables`]).
pub fn render(source: &Source, request: &Request) -> Result<Rendered, ExportError> {
    render_until(source, request, &|| false)
}

/// [`render`], stopped with [`ExportError::Cancelled`] once `cancelled`
/// says so: it is asked before each piece of a collection (a wake series'
/// frames, the field planes), the exports that take long.
pub fn render_until(
    source: &Source,
    request: &Request,
    cancelled: &dyn Fn() -> bool,
) -> Result<Rendered, ExportError> {
    check_format(request.what, request.format)?;
    let info = |solution: Option<String>| {
        ExportInfo::new(
            source.session,
            source.results,
            request.what,
            request.format,
            solution,
        )
    };
    let file = |name: String, bytes: Vec<u8>, info: ExportInfo| {
        Rendered::new(name, request, Content::File(bytes), info)
    };
    match request.what {
        What::Tables => Err(ExportError::Unsupported(
            "--what tables writes one file per table; use `wingbeat export`",
        )),
        What::Wake | What::WakeSeries | What::Field => {
            wake_render::render(source.session, request, &info, cancelled)
        }
        What::Postures | What::Paths => {
            let id = solution_or_default(source.results, request.solution)?;
            let wing = wx::solution_wing(source.results, &id)?;
            let info = info(Some(id.clone()));
            let bytes = wx::picture_bytes(&wing, request, &info)?;
            Ok(file(default_name(request.what, &id), bytes, info))
        }
        What::Solutions => {
            let info = info(None);
            let bytes = solutions_bytes(source.results, request.format, &info)?;
            Ok(file(default_name(What::Solutions, ""), bytes, info))
        }
        What::Kinematics | What::Forces => {
            let (bytes, name, info) = render_histories(source, request, &info)?;
            Ok(file(name, bytes, info))
        }
    }
}

/// What a renderer returns: the bytes, the default file stem, the info.
type Parts = (Vec<u8>, String, ExportInfo);

/// The [`ExportInfo`] of a renderer's export of a solution (or none).
pub type InfoOf<'a> = &'a dyn Fn(Option<String>) -> ExportInfo;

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

/// `solution`, or the best solution of the first point.
pub fn solution_or_default(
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
