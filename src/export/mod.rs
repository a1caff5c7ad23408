//! Every renderer of wingbeat's results, in every format (floor 6 of
//! `docs/architecture.md`): solutions, time histories, study tables, wakes,
//! field planes, wingbeat postures and paths, as CSV, JSON, legacy VTK and
//! VTK XML.
//!
//! Renderers are functions from results to bytes; they write nothing. The
//! one entry point both front ends use is [`render`]: `wingbeat export`
//! (`cli::export`) parses its flags into a [`Request`] and writes the bytes,
//! and the workbench's export dialog does the same, so a file the dialog
//! writes is the file `wingbeat export` writes.
//!
//! Time histories are read from what the run stored in the session
//! ([`history::HistoryTable`], one `histories-ID.json` per solution); the
//! caller of [`render`] says where they come from ([`Source::histories`]),
//! so the workbench renders only stored histories and never evaluates the
//! model. Postures and paths are geometry only: the stored kinematics laid
//! on the bird's planform ([`crate::model::geometry`]), no aerodynamics.
//!
//! | module | what |
//! |---|---|
//! | [`request`] | what, format, request; the dispatch to the renderers below |
//! | [`document`] | what an export says about itself (`info`, sidecars) and the JSON export documents |
//! | [`solutions`] | the solutions table (CSV) |
//! | [`history`] | time histories: columns, stored tables, CSV and JSON |
//! | [`tables`] | the study's tables (CSV, JSON) |
//! | [`wake`] | wake markers, the wake series and field planes (CSV, JSON, legacy VTK) |
//! | [`wake_vtk`] | the same as VTK XML (`.vtp`, `.vtu`, `.vts`; `.pvd`, `.vtm`) |
//! | [`wake_render`] | reading a wake case from the session and rendering it |
//! | [`wingbeat`] | postures and tip/wrist paths (CSV, JSON, VTK) |
//! | [`vtk`] | legacy VTK building blocks |
//! | [`vtk_xml`] | VTK XML files and collections |
//! | [`number`] | numbers in CSV cells |
//! | [`plot`] | `wingbeat plot`: a figure of a session as an SVG or PNG file |
//! | [`figure`] | the figures as data (panels, series, axis labels) |
//! | [`figure_svg`] | a figure drawn as SVG (`plotters`) |
//! | [`figure_png`] | that SVG rasterised as PNG (`resvg`, a bundled font) |

pub mod document;
pub mod figure;
pub mod figure_png;
pub mod figure_svg;
pub mod history;
pub mod number;
pub mod plot;
pub mod request;
pub mod solutions;
pub mod tables;
pub mod vtk;
pub mod vtk_xml;
pub mod wake;
pub mod wake_render;
pub mod wake_vtk;
pub mod wingbeat;

pub use request::{
    render, render_until, Content, Format, FrameChoice, PictureOptions, Rendered, Request, Source,
    What, PATH_INSTANTS, POSTURE_INSTANTS,
};

/// An export that could not be produced: the request does not fit the
/// session (every variant but `Csv`, `Json` and `StoredHistories`), or
/// formatting failed. `cli::error` maps them to exit codes.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// CSV formatting failed.
    #[error("cannot format CSV: {0}")]
    Csv(String),
    /// JSON serialisation failed.
    #[error("cannot serialise: {0}")]
    Json(String),
    /// The format does not apply to what is exported.
    #[error("{0}")]
    Unsupported(&'static str),
    /// A figure cannot be drawn from this session.
    #[error("wingbeat plot --what {figure}: {reason}")]
    Figure {
        /// The figure.
        figure: &'static str,
        /// Why not.
        reason: String,
    },
    /// Drawing a figure failed.
    #[error("cannot draw the figure: {0}")]
    Draw(String),
    /// `--dpi` outside its range.
    #[error("--dpi {value} is out of range (allowed: {lower}–{upper} dots per inch)")]
    Dpi {
        /// The resolution asked for.
        value: u32,
        /// Smallest allowed.
        lower: u32,
        /// Largest allowed.
        upper: u32,
    },
    /// `--format` is not one `--what` is written in.
    #[error("--format {format} does not apply to --what {what} (allowed: {allowed})")]
    Format {
        /// The export.
        what: &'static str,
        /// The format asked for.
        format: &'static str,
        /// The formats it is written in.
        allowed: String,
    },
    /// A collection's path without its extension.
    #[error(
        "{path}: this export is a .{extension} file and its pieces in the directory of its \
         name beside it; give a path ending in .{extension}"
    )]
    CollectionPath {
        /// The path given.
        path: String,
        /// The collection's extension.
        extension: &'static str,
    },
    /// The session stores no wake series for this case (run before
    /// wingbeat stored one).
    #[error(
        "session {session} stores no wake series for case {index} (it was run before wingbeat \
         stored the wake at every release period; run the study again for a series, or export \
         --what wake for the final wake)"
    )]
    NoWakeSeries {
        /// Session id.
        session: String,
        /// The case asked for.
        index: usize,
    },
    /// `--instants` outside its range for postures or paths.
    #[error("--instants {value} is out of range for --what {what} (allowed: {lower}–{upper})")]
    Instants {
        /// `postures` or `paths`.
        what: &'static str,
        /// The number asked for.
        value: usize,
        /// Smallest allowed.
        lower: usize,
        /// Largest allowed.
        upper: usize,
    },
    /// The session's results have no solution to default to.
    #[error("this session has no solution yet")]
    NoSolution,
    /// The solution cannot be replayed (unknown id, its bird, its model).
    #[error(transparent)]
    Solution(crate::study::error::StudyError),
    /// No time histories are stored for this solution.
    #[error("no stored time histories for solution {id} ({file})")]
    NoStoredHistories {
        /// Solution id.
        id: String,
        /// The file that is missing.
        file: String,
    },
    /// The stored time histories cannot be read.
    #[error("{0}")]
    StoredHistories(String),
    /// A wake case number that is not a number.
    #[error("--solution {0}: for wakes give the case number (0, 1, …; see `wingbeat show`)")]
    WakeCaseNumber(String),
    /// The session holds no such wake case.
    #[error(
        "session {session} has no wake case {index} (run a wake study: `wingbeat presets` lists them)"
    )]
    NoWakeCase {
        /// Session id.
        session: String,
        /// The case asked for.
        index: usize,
    },
    /// A signal stopped the export before anything was written.
    #[error("export cancelled by signal; nothing was written")]
    Cancelled,
    /// `--table` names no table of the session.
    #[error("no such table (this session's tables: {})", known.join(", "))]
    NoSuchTable {
        /// The tables there are.
        known: Vec<String>,
    },
}

impl From<csv::Error> for ExportError {
    fn from(e: csv::Error) -> Self {
        ExportError::Csv(e.to_string())
    }
}

impl From<serde_json::Error> for ExportError {
    fn from(e: serde_json::Error) -> Self {
        ExportError::Json(e.to_string())
    }
}

/// `value` as pretty JSON with a final newline (the export JSON files).
pub(crate) fn pretty(value: &serde_json::Value) -> Result<Vec<u8>, ExportError> {
    let mut bytes = serde_json::to_vec_pretty(value)?;
    bytes.push(b'\n');
    Ok(bytes)
}
