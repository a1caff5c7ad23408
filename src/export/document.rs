//! What an export says about itself (docs/formats.md#export-info): which
//! export it is, of which session and solution, and the provenance record
//! of the run that produced it ([`ExportInfo`]). A JSON export carries it
//! in its `info`, with a `schema_version`; a CSV or VTK file, and the
//! field JSON (a bare array), get it beside them in a sidecar
//! `FILE.meta.json` ([`Sidecar`], [`sidecar_path`]), so CSV readers still
//! read plain CSV. Also the typed JSON export documents, whose schemas
//! `wingbeat schema` prints.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use schemars::JsonSchema;
use serde::Serialize;

use super::request::{Format, What};
use super::{pretty, ExportError};
use crate::model::geometry::{PathFrame, PathSample, Posture};
use crate::preset::provenance::Provenance;
use crate::session::Session;
use crate::study::results::StudyResults;
use crate::study::results::{Condition, Solution, Table};
use crate::wake::{Wake, WakeSeries};

/// Version of the export documents and sidecars; bump on incompatible changes.
pub const EXPORT_SCHEMA_VERSION: u32 = 1;

/// What a sidecar's name adds to its file's name.
pub const SIDECAR_SUFFIX: &str = ".meta.json";

/// Which export a file is and what produced it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct ExportInfo {
    /// What was exported (`--what`).
    pub what: String,
    /// Its format (`--format`).
    pub format: String,
    /// The session exported from (its id).
    pub session: String,
    /// The solution id, or the wake case number; `null` when the export
    /// covers every solution or table.
    pub solution: Option<String>,
    /// `--what tables --format csv`: the table this file holds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
    /// The provenance record of the run that produced the session's
    /// results (docs/formats.md#provenance); `null` for a session written
    /// before records existed.
    pub provenance: Option<Provenance>,
}

impl ExportInfo {
    /// The info of exporting `what` of `solution` from `session`, whose
    /// results are `results`, as `format`.
    pub fn new(
        session: &Session,
        results: &StudyResults,
        what: What,
        format: Format,
        solution: Option<String>,
    ) -> ExportInfo {
        ExportInfo {
            what: what.name().to_string(),
            format: format.extension().to_string(),
            session: session.id().to_string(),
            solution,
            table: None,
            provenance: Provenance::of_results(results),
        }
    }
}

/// `FILE.meta.json`: the info of the export `FILE` beside it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Sidecar {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The file it describes (its name, in the same directory).
    pub file: String,
    /// What it is and what produced it.
    pub info: ExportInfo,
}

/// The sidecar of the export file `file`: `FILE.meta.json` beside it.
pub fn sidecar_path(file: &Path) -> PathBuf {
    let mut name = file.file_name().unwrap_or_default().to_os_string();
    name.push(SIDECAR_SUFFIX);
    file.with_file_name(name)
}

/// The bytes of the sidecar of `file` with `info`.
pub fn sidecar_bytes(info: &ExportInfo, file: &Path) -> Result<Vec<u8>, ExportError> {
    let sidecar = Sidecar {
        schema_version: EXPORT_SCHEMA_VERSION,
        file: file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        info: info.clone(),
    };
    pretty(&serde_json::to_value(sidecar)?)
}

/// One point of `--what solutions --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PointSolutions {
    /// Sweep-point index.
    pub index: usize,
    /// Its flight condition.
    pub condition: Condition,
    /// Its solutions, lowest cost first.
    pub solutions: Vec<Solution>,
    /// Its rejected end points.
    pub rejected: Vec<Solution>,
}

/// `--what solutions --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct SolutionsDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it is and what produced it.
    pub info: ExportInfo,
    /// Every point.
    pub points: Vec<PointSolutions>,
}

/// Time histories as named columns over the time points of one wing, as
/// in `histories-ID.json` and the kinematics and forces JSON exports.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HistoryColumnsDocument {
    /// The speed the coefficients are made dimensionless with: V_ref, or V
    /// for a non-flapping wing (m/s).
    pub reference_speed_ms: Option<f64>,
    /// The columns (docs/formats.md#export-histories), each one value per
    /// time point.
    #[serde(flatten)]
    pub columns: BTreeMap<String, Vec<f64>>,
}

/// `--what kinematics|forces --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct HistoriesDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it is and what produced it.
    pub info: ExportInfo,
    /// The solution id.
    pub solution: String,
    /// Its time histories.
    pub histories: HistoryColumnsDocument,
}

/// `--what tables --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct TablesDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it is and what produced it.
    pub info: ExportInfo,
    /// The tables.
    pub tables: Vec<Table>,
}

/// The `info` of the postures and paths JSON exports: the picture and the export.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PictureDocumentInfo {
    /// Where the kinematics come from (the solution id).
    pub source: String,
    /// The axes of the positions.
    pub frame: PathFrame,
    /// The axes in words.
    pub axes: String,
    /// Outstretched wing length `l*` (m).
    pub wing_length_m: f64,
    /// Wrist span `w` (m).
    pub wrist_m: f64,
    /// What it is and what produced it.
    #[serde(flatten)]
    pub export: ExportInfo,
}

/// `--what postures --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PosturesDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The picture and the export.
    pub info: PictureDocumentInfo,
    /// The wing at each instant.
    pub postures: Vec<Posture>,
}

/// `--what paths --format json`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct PathsDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The picture and the export.
    pub info: PictureDocumentInfo,
    /// Tip, wrist and shoulder at each instant.
    pub samples: Vec<PathSample>,
}

/// `--what wake --format json`: the stored wake (`wake-N.json`) with the
/// export's `schema_version` and `info`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct WakeDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it is and what produced it.
    pub info: ExportInfo,
    /// The wake.
    #[serde(flatten)]
    pub wake: Wake,
}

/// `--what wake-series --format json`: the stored series
/// (`wake-series-N.json`) with the export's `schema_version` and `info`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct WakeSeriesDocument {
    /// [`EXPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// What it is and what produced it.
    pub info: ExportInfo,
    /// The series.
    #[serde(flatten)]
    pub series: WakeSeries,
}
