//! `wingbeat export`: the flags of an export, and writing its file. The
//! bytes come from [`crate::export::render`] (the workbench's export dialog
//! uses the same), time histories from the session
//! ([`crate::job::histories::stored_or_replayed`]).

use clap::Args;
use std::path::{Path, PathBuf};

use super::error::{CliError, CliResult};
use super::output::{check_user_output, report_written, write_user_output};
use crate::export::document::{sidecar_bytes, sidecar_path, ExportInfo};
use crate::export::{self, tables, ExportError, Format, FrameChoice, PictureOptions, What};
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
    /// File format.
    #[arg(long, value_enum, default_value = "csv")]
    pub format: Format,
    /// Output file, `-` for standard output (default: `exports/WHAT[-ID].EXT`
    /// in the session directory; for `--what tables --format csv`, a
    /// directory for one file per table). An existing file needs --force.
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

/// Writes the study's tables: one CSV file each with its sidecar (into a
/// directory; one table to standard output with `--out -`), or one JSON
/// file.
fn export_tables(s: &Session, results: &StudyResults, args: &ExportArgs) -> CliResult {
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
        Format::Csv => match &args.out {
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
        Format::Vtk => {
            Err(ExportError::Unsupported("--format vtk applies to --what wake and field").into())
        }
    }
}

/// Run `wingbeat export`: write the file and print its path on stdout.
pub fn run(args: &ExportArgs) -> CliResult {
    let root = session::sessions_root()?;
    let s = Session::open(&root, &args.session).map_err(CliError::NamedSession)?;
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
    let to = match &args.out {
        Some(p) => Destination::Given(p.clone()),
        None => Destination::Default(s.path().join(names::EXPORTS_DIR).join(format!(
            "{}.{}",
            rendered.name,
            args.format.extension()
        ))),
    };
    let sidecar = rendered.sidecar.then_some(&rendered.info);
    to.write(&rendered.bytes, sidecar, args.force)
}
