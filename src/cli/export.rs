//! `wingbeat export`: the flags of an export, and writing its file. The
//! bytes come from [`crate::export::render`] (the workbench's export dialog
//! uses the same), time histories from the session
//! ([`crate::job::histories::stored_or_replayed`]).

use clap::Args;
use std::path::{Path, PathBuf};

use super::error::{CliError, CliResult};
use super::output::write_file_atomic;
use crate::export::document::{sidecar_bytes, sidecar_path, ExportInfo};
use crate::export::{self, tables, Format, FrameChoice, PictureOptions, What};
use crate::job::histories::stored_or_replayed;
use crate::session::{self, names, Session};
use crate::study::results::StudyResults;

/// Arguments of `wingbeat export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Session: path, id or unique id prefix.
    pub session: String,
    /// What to export.
    #[arg(long, value_enum)]
    pub what: What,
    /// Solution id (`POINT.RANK`, e.g. `0.1`); default: the best of the first point.
    #[arg(long)]
    pub solution: Option<String>,
    /// File format: csv, json; for wakes, fields, postures and paths also
    /// vtk (legacy), vtp, vtu, vts (VTK XML; see docs/formats.md#exports).
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    /// Output file (default: `exports/WHAT[-ID].EXT` in the session directory;
    /// for `--what tables --format csv`, a directory for one file per table;
    /// a `.pvd` or `.vtm` collection puts its pieces in the directory of its
    /// name beside it).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// With `--what tables`: only this table (see `wingbeat show SESSION --json`).
    #[arg(long)]
    pub table: Option<String>,
    /// With `--what postures|paths`: body axes, or still-air axes in which
    /// the bird advances at V along x0.
    #[arg(long, value_enum, default_value = "body")]
    pub frame: FrameChoice,
    /// With `--what postures|paths`: number of instants `p = i/N` of the beat
    /// (postures 1–1000, default 8; paths 2–100000, default 100).
    #[arg(long)]
    pub instants: Option<usize>,
}

fn create_dir(dir: &Path) -> CliResult {
    std::fs::create_dir_all(dir)
        .map_err(|e| CliError::Failure(format!("cannot create {}: {e}", dir.display())))
}

/// Writes the study's tables: one CSV file each (into a directory, each
/// with its sidecar), or one JSON file.
fn export_tables(s: &Session, results: &StudyResults, args: &ExportArgs) -> CliResult {
    export::request::check_format(What::Tables, args.format)?;
    let tables = tables::select(results, args.table.as_deref())?;
    let default_dir = s.path().join(names::EXPORTS_DIR);
    let info = ExportInfo::new(s, results, What::Tables, args.format, None);
    match args.format {
        Format::Json => {
            let path = args
                .out
                .clone()
                .unwrap_or_else(|| default_dir.join("tables.json"));
            if let Some(dir) = path.parent() {
                create_dir(dir)?;
            }
            write_file_atomic(&path, &tables::tables_json(&tables, &info)?)?;
            println!("{}", path.display());
        }
        _ => {
            let dir = args.out.clone().unwrap_or(default_dir);
            create_dir(&dir)?;
            for t in tables {
                let path = dir.join(format!("{}.csv", t.name));
                let info = ExportInfo {
                    table: Some(t.name.clone()),
                    ..info.clone()
                };
                write_file_atomic(&path, &tables::table_csv(t)?)?;
                write_file_atomic(&sidecar_path(&path), &sidecar_bytes(&info, &path)?)?;
                println!("{}", path.display());
            }
        }
    }
    Ok(())
}

/// Run `wingbeat export`: write the file and print its path on stdout.
pub fn run(args: &ExportArgs) -> CliResult {
    let (s, results) = open(&args.session)?;
    if args.what == What::Tables {
        return export_tables(&s, &results, args);
    }
    let histories = |id: &str| stored_or_replayed(&s, &results, id);
    let source = export::Source {
        session: &s,
        results: &results,
        histories: &histories,
    };
    let rendered = export::render(
        &source,
        &export::Request {
            what: args.what,
            format: args.format,
            solution: args.solution.as_deref(),
            pictures: PictureOptions {
                frame: args.frame,
                instants: args.instants,
            },
        },
    )?;
    write(&s, &rendered, args.out.as_deref())
}

/// The session `name` (path, id or unique prefix) and its results.
pub(super) fn open(name: &str) -> Result<(Session, StudyResults), CliError> {
    let root = session::sessions_root()?;
    let s = Session::open(&root, name).map_err(CliError::NamedSession)?;
    let results: StudyResults = s.read_result(names::RESULTS).map_err(|_| {
        CliError::BadInput(format!(
            "session {} has no results yet (status: see `wingbeat show {}`)",
            s.id(),
            s.id()
        ))
    })?;
    Ok((s, results))
}

/// Writes an export to `out` (default `exports/NAME.EXT` in the session),
/// every piece and the sidecar, and prints its path on stdout.
pub(super) fn write(s: &Session, rendered: &export::Rendered, out: Option<&Path>) -> CliResult {
    let path = match out {
        Some(p) => p.to_path_buf(),
        None => s.path().join(names::EXPORTS_DIR).join(rendered.file_name()),
    };
    for (file, bytes) in rendered.files(&path)? {
        if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
            create_dir(dir)?;
        }
        write_file_atomic(&file, &bytes)?;
    }
    println!("{}", path.display());
    Ok(())
}
