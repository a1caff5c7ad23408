//! `wingbeat export`: the flags of an export, and writing its file. The
//! bytes come from [`crate::export::render`] (the workbench's export dialog
//! uses the same), time histories from the session
//! ([`crate::job::histories::stored_or_replayed`]).

use clap::Args;
use clap_complete::ArgValueCompleter;
use std::path::{Path, PathBuf};

use super::error::{CliError, CliResult};
use super::output::{check_user_output, report_written, write_user_output};
use crate::export::document::{sidecar_bytes, sidecar_path, ExportInfo};
use crate::export::{
    self, tables, Content, ExportError, Format, FrameChoice, PictureOptions, What,
};
use crate::job::control::{cancelled, install_cancel_handlers};
use crate::job::histories::stored_or_replayed;
use crate::session::{self, names, Session};
use crate::study::results::StudyResults;

/// Arguments of `wingbeat export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// Session: path, id or unique id prefix.
    #[arg(add = ArgValueCompleter::new(super::complete::sessions))]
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
    /// Output file, `-` for standard output (default: `exports/WHAT[-ID].EXT`
    /// in the session directory; for `--what tables --format csv`, a
    /// directory for one file per table; a `.pvd` or `.vtm` collection puts
    /// its pieces in the directory of its name beside it). An existing file
    /// needs --force.
    #[arg(long, value_hint = clap::ValueHint::AnyPath)]
    pub out: Option<PathBuf>,
    /// Overwrite existing regular files given by --out.
    #[arg(long)]
    pub force: bool,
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

/// Where an export goes: the path the user gave (`-` for standard output,
/// an existing file only with `--force`), or wingbeat's own default in the
/// session's `exports/` (replaced atomically, like every session file).
enum Destination {
    /// `--out PATH`.
    Given(PathBuf),
    /// `SESSION/exports/NAME`.
    Default(PathBuf),
}

impl Destination {
    /// Writes the export, then (unless it went to standard output) its
    /// sidecar `PATH.meta.json` carrying `sidecar`'s info
    /// (docs/formats.md), then reports the export's path.
    fn write(&self, bytes: &[u8], sidecar: Option<&ExportInfo>, force: bool) -> CliResult {
        match self {
            Destination::Given(path) => {
                write_user_output(path, bytes, force)?;
                if let Some(info) = sidecar.filter(|_| path.as_os_str() != "-") {
                    let meta = sidecar_bytes(info, path)?;
                    write_user_output(&sidecar_path(path), &meta, force)?;
                }
                report_written(path)
            }
            Destination::Default(path) => {
                if let Some(dir) = path.parent() {
                    create_dir(dir)?;
                }
                session::write_atomic(path, bytes)?;
                if let Some(info) = sidecar {
                    session::write_atomic(&sidecar_path(path), &sidecar_bytes(info, path)?)?;
                }
                outln!("{}", path.display())
            }
        }
    }
}

impl Destination {
    /// Writes every file of `rendered` ([`export::Rendered::files`]: a
    /// collection's pieces, its index, the sidecar), then reports the
    /// export's path. Standard output takes a one-file export only, without
    /// its sidecar. A signal before the last piece is written leaves every
    /// file as it was ([`write_pieces`]); the index and sidecar follow the
    /// pieces without a pause.
    fn write_rendered(&self, rendered: &export::Rendered, force: bool) -> CliResult {
        let pieces = match &rendered.content {
            Content::Collection(c) => c.pieces.len(),
            Content::File(_) => 0,
        };
        match self {
            Destination::Given(path) if path.as_os_str() == "-" => match rendered.bytes() {
                Some(bytes) => write_user_output(path, bytes, force),
                None => Err(CliError::BadInput(format!(
                    "--out -: a .{} collection is several files; give --out PATH.{}",
                    rendered.extension, rendered.extension
                ))),
            },
            Destination::Given(path) => {
                let files = rendered.files(path)?;
                // What a write would refuse is refused before any is written.
                for (file, _) in &files {
                    if file.symlink_metadata().is_ok() {
                        check_user_output(file, force)?;
                    }
                }
                write_pieces(&files[..pieces])?;
                for (file, bytes) in &files[pieces..] {
                    write_user_output(file, bytes, force)?;
                }
                report_written(path)
            }
            Destination::Default(path) => {
                let files = rendered.files(path)?;
                if let Some(dir) = path.parent() {
                    create_dir(dir)?;
                }
                write_pieces(&files[..pieces])?;
                for (file, bytes) in &files[pieces..] {
                    session::write_atomic(file, bytes)?;
                }
                outln!("{}", path.display())
            }
        }
    }
}

/// Writes a collection's `pieces` (all in one directory) so that a signal
/// or a failure leaves none of them: into the hidden directory
/// `.DIR.tmp.PID` beside theirs, asking [`cancelled`] before each piece,
/// then renamed into their directory together. The hidden directory is
/// removed in every case; on a signal nothing was written.
fn write_pieces(pieces: &[(PathBuf, Vec<u8>)]) -> CliResult {
    let Some(dir) = pieces.first().and_then(|(file, _)| file.parent()) else {
        return Ok(());
    };
    let name = dir.file_name().unwrap_or_default().to_string_lossy();
    let staging = dir.with_file_name(format!(".{name}.tmp.{}", std::process::id()));
    let staged = |file: &Path| staging.join(file.file_name().unwrap_or_default());
    create_dir(&staging)?;
    let written = (|| {
        for (file, bytes) in pieces {
            if cancelled() {
                return Err(ExportError::Cancelled.into());
            }
            std::fs::write(staged(file), bytes).map_err(|e| {
                CliError::Failure(format!("cannot write {}: {e}", staged(file).display()))
            })?;
        }
        if cancelled() {
            return Err(ExportError::Cancelled.into());
        }
        create_dir(dir)?;
        for (file, _) in pieces {
            std::fs::rename(staged(file), file)
                .map_err(|e| CliError::Failure(format!("cannot write {}: {e}", file.display())))?;
        }
        Ok(())
    })();
    let _ = std::fs::remove_dir_all(&staging);
    written
}

/// Writes the study's tables: one CSV file each with its sidecar (into a
/// directory; one table to standard output with `--out -`), or one JSON
/// file.
fn export_tables(s: &Session, results: &StudyResults, args: &ExportArgs) -> CliResult {
    export::request::check_format(What::Tables, args.format)?;
    let tables = tables::select(results, args.table.as_deref())?;
    let default_dir = s.path().join(names::EXPORTS_DIR);
    let info = ExportInfo::new(s, results, What::Tables, args.format, None);
    match args.format {
        Format::Json => {
            let to = match &args.out {
                Some(p) => Destination::Given(p.clone()),
                None => Destination::Default(default_dir.join("tables.json")),
            };
            to.write(&tables::tables_json(&tables, &info)?, None, args.force)
        }
        // check_format let only JSON and CSV through.
        _ => match &args.out {
            Some(out) if out.as_os_str() == "-" => match tables.as_slice() {
                [one] => Destination::Given(out.clone()).write(
                    &tables::table_csv(one)?,
                    None,
                    args.force,
                ),
                _ => Err(CliError::BadInput(format!(
                    "--out - writes one CSV table: give --table NAME (this session's tables: {}) or --format json",
                    tables.iter().map(|t| t.name.as_str()).collect::<Vec<_>>().join(", ")
                ))),
            },
            given => {
                let dir = given.clone().unwrap_or(default_dir);
                create_dir(&dir)?;
                for t in &tables {
                    let path = dir.join(format!("{}.csv", t.name));
                    let to = match given {
                        Some(_) => Destination::Given(path),
                        None => Destination::Default(path),
                    };
                    let info = ExportInfo {
                        table: Some(t.name.clone()),
                        ..info.clone()
                    };
                    to.write(&tables::table_csv(t)?, Some(&info), args.force)?;
                }
                Ok(())
            }
        },
    }
}

/// Run `wingbeat export`: write the file and print its path on stdout.
/// A signal (SIGTERM, SIGINT, SIGHUP) stops a long export with exit 1
/// and leaves every target as it was (docs/reliability.md).
pub fn run(args: &ExportArgs) -> CliResult {
    install_cancel_handlers();
    let (s, results) = open(&args.session)?;
    let single_file = !(args.what == What::Tables && args.format == Format::Csv);
    if let (Some(out), true) = (&args.out, single_file) {
        check_user_output(out, args.force)?;
    }
    if args.what == What::Tables {
        return export_tables(&s, &results, args);
    }
    let histories = |id: &str| stored_or_replayed(&s, &results, id);
    let source = export::Source {
        session: &s,
        results: &results,
        histories: &histories,
    };
    let rendered = export::render_until(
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
        &cancelled,
    )?;
    if cancelled() {
        return Err(ExportError::Cancelled.into());
    }
    write(&s, &rendered, args.out.as_deref(), args.force)
}

/// The session `name` (path, id or unique prefix) and its results.
pub(super) fn open(name: &str) -> Result<(Session, StudyResults), CliError> {
    let root = session::sessions_root()?;
    let s = Session::open(&root, name).map_err(CliError::NamedSession)?;
    let results: StudyResults = s
        .read_result_opt(names::RESULTS)
        .map_err(|e| CliError::Failure(e.to_string()))?
        .ok_or_else(|| {
            CliError::BadInput(format!(
                "session {} has no results yet (status: see `wingbeat show {}`)",
                s.id(),
                s.id()
            ))
        })?;
    Ok((s, results))
}

/// Writes an export to `out` (default `exports/NAME.EXT` in the session),
/// every piece and the sidecar, and reports its path.
pub(super) fn write(
    s: &Session,
    rendered: &export::Rendered,
    out: Option<&Path>,
    force: bool,
) -> CliResult {
    let to = match out {
        Some(p) => Destination::Given(p.to_path_buf()),
        None => Destination::Default(s.path().join(names::EXPORTS_DIR).join(rendered.file_name())),
    };
    to.write_rendered(rendered, force)
}
