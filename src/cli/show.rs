//! `wingbeat sessions` and `wingbeat show`: what is on disk.

use schemars::JsonSchema;
use serde::Serialize;
use std::path::PathBuf;
use std::time::SystemTime;

use super::error::CliResult;
use super::output::{fixed, print_document, terminal_safe};
use crate::preset::provenance::Provenance;
use crate::session::{
    self, names, Manifest, Progress, Session, SessionSummary, SkippedSession, Status,
};
use crate::study::results::{Solution, StudyResults};

/// Version of the `sessions --json` and `show --json` documents.
pub const SHOW_SCHEMA_VERSION: u32 = 1;

/// The document of `wingbeat sessions --json` (docs/formats.md#sessions-json).
#[derive(Debug, Serialize, JsonSchema)]
pub struct SessionsDocument {
    /// [`SHOW_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The sessions directory.
    pub root: PathBuf,
    /// The sessions, newest first.
    pub sessions: Vec<SessionSummary>,
    /// Directories that are not listed, and why.
    pub skipped: Vec<SkippedSession>,
}

/// The document of `wingbeat show SESSION --json` (docs/formats.md#show-json).
#[derive(Debug, Serialize, JsonSchema)]
pub struct ShowDocument {
    /// [`SHOW_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The session id.
    pub session: String,
    /// Its directory.
    pub path: PathBuf,
    /// Its effective status (`interrupted` included).
    pub status: String,
    /// `manifest.json`.
    pub manifest: Manifest,
    /// `progress.json`, if any.
    pub progress: Option<Progress>,
    /// Number of checkpoint files.
    pub checkpoints: usize,
    /// The results document, once it exists.
    pub results: Option<StudyResults>,
    /// The provenance record: the results' once they exist, else the
    /// manifest's (`null` for sessions written before it existed).
    pub provenance: Option<Provenance>,
}

/// Run `wingbeat sessions`.
pub fn sessions(json_output: bool) -> CliResult {
    let root = session::sessions_root_to_read()?;
    let listing = session::list_sessions(&root)?;
    if json_output {
        return print_document(&SessionsDocument {
            schema_version: SHOW_SCHEMA_VERSION,
            root,
            sessions: listing.sessions,
            skipped: listing.skipped,
        });
    }
    if listing.sessions.is_empty() {
        outln!(
            "no sessions under {} (start one with `wingbeat run STUDY`)",
            root.display()
        )?;
    } else {
        outln!(
            "{:<40} {:<20} {:<14} {:<12} {:>10}  created",
            "session",
            "study",
            "bird",
            "status",
            "progress"
        )?;
        for s in &listing.sessions {
            let progress = s
                .progress
                .as_ref()
                .map(|p| format!("{}/{}", p.units_done, p.units_total))
                .unwrap_or_default();
            let row = format!(
                "{:<40} {:<20} {:<14} {:<12} {:>10}  {}",
                s.id,
                s.study,
                s.bird,
                s.status.as_str(),
                progress,
                s.created
            );
            outln!("{}", terminal_safe(&row))?;
        }
    }
    for s in &listing.skipped {
        let line = format!("skipped {}: {}", s.path.display(), s.reason);
        note!("{}", terminal_safe(&line));
    }
    Ok(())
}

/// What `show` says of a session before its results: study, overrides,
/// status, progress, how to resume, and its shard or merge.
fn about(
    session: &Session,
    manifest: &Manifest,
    status: Status,
    progress: Option<&Progress>,
) -> Vec<String> {
    let mut lines = vec![
        format!("session  {}", session.id()),
        format!("path     {}", session.path().display()),
        format!("study    {}  bird {}", manifest.study, manifest.bird),
    ];
    match crate::preset::bird::summary(&manifest.bird) {
        Ok(bird) => lines.extend(super::presets::bird_lines(&bird)),
        Err(e) => lines.push(format!(
            "bird     {} (cannot be resolved now: {e})",
            manifest.bird
        )),
    }
    if !manifest.overrides.is_empty() {
        lines.push(format!("set      {}", manifest.set_args().join(" ")));
    }
    let message = manifest.message.as_deref().map(|m| format!(" ({m})"));
    lines.push(format!(
        "status   {}{}",
        status.as_str(),
        message.unwrap_or_default()
    ));
    if let Some(p) = progress {
        let best = p.best_objective.map(|b| format!("{b:.3}"));
        let stage_detail = p
            .stage_progress
            .as_ref()
            .map(|s| format!(" ({})", s.detail));
        lines.push(format!(
            "progress {}/{} starts, stage {}{}, best {}",
            p.units_done,
            p.units_total,
            p.stage,
            stage_detail.unwrap_or_default(),
            best.unwrap_or_else(|| "—".into())
        ));
    }
    if status == Status::Interrupted {
        lines.push(format!(
            "resume   wingbeat run {} --resume --session {}",
            manifest.study,
            session.id()
        ));
    }
    if let Some(s) = manifest.shard {
        lines.push(format!(
            "shard    {}/{}: {} search units ({}); combine the shards with `wingbeat merge OUT SHARD...`",
            s.index,
            s.count,
            manifest.units.len(),
            manifest.units.join(" ")
        ));
    }
    if !manifest.merged_from.is_empty() {
        lines.push(format!(
            "merged   from {} shard sessions",
            manifest.merged_from.len()
        ));
    }
    if manifest.partial {
        lines.push(format!(
            "PARTIAL  {} search units missing, not computed: {}",
            manifest.missing_units.len(),
            manifest.missing_units.join(" ")
        ));
    }
    lines
}

/// A session file that may be absent; one that cannot be read is named
/// on stderr and shown as absent, so `show` says what it can.
fn readable<T>(file: Result<Option<T>, session::SessionError>) -> Option<T> {
    file.unwrap_or_else(|e| {
        eprintln!("warning: {}", terminal_safe(&e.to_string()));
        None
    })
}

/// Run `wingbeat show SESSION`.
pub fn show(which: &str, json_output: bool) -> CliResult {
    let root = session::sessions_root_to_read()?;
    let session = Session::open(&root, which)?;
    let manifest = session.manifest()?;
    let progress = readable(session.progress());
    let status = session.effective_status(SystemTime::now())?;
    let results: Option<StudyResults> = readable(session.read_result_opt(names::RESULTS));
    let record = results
        .as_ref()
        .and_then(Provenance::of_results)
        .or_else(|| Provenance::of_manifest(&manifest));
    if json_output {
        return print_document(&ShowDocument {
            schema_version: SHOW_SCHEMA_VERSION,
            session: session.id().to_string(),
            path: session.path().to_path_buf(),
            status: status.as_str().to_string(),
            checkpoints: session.list_checkpoints().map(|c| c.len()).unwrap_or(0),
            manifest,
            progress,
            results,
            provenance: record,
        });
    }
    for line in about(&session, &manifest, status, progress.as_ref()) {
        outln!("{}", terminal_safe(&line))?;
    }
    if let Some(record) = &record {
        for line in super::record::inputs_block(record) {
            outln!("{}", terminal_safe(&line))?;
        }
    }
    if let Some(r) = &results {
        outln!()?;
        super::output::print_text(&terminal_safe(&results_text(
            r,
            super::tables::output_width(),
        )))?;
    }
    Ok(())
}

fn solution_row(s: &Solution) -> String {
    format!(
        "  {:<7} {:>3} {:>9} {:>9} {:>6} {:>6} {:>6} {:>6} {:>7} {:>5} {:>5} {:>6}",
        s.id,
        s.family,
        fixed(s.power_w, 2),
        fixed(s.power_per_wing_w, 2),
        fixed(s.speed_ms, 2),
        fixed(s.frequency_hz, 2),
        fixed(s.elevation_deg, 1),
        fixed(s.pronation_deg, 1),
        fixed(s.stroke_plane_deg, 1),
        fixed(s.extension, 2),
        fixed(s.downstroke_ratio, 2),
        s.advance_ratio
            .map(|a| fixed(a, 3))
            .unwrap_or_else(|| "—".into()),
    )
}

/// The results as text, `width` characters wide where the columns allow:
/// the header, an optimisation's best solution of every family at each
/// point (and a sweep's minimum-power speed), a scan's or a wake study's
/// tables, and the summary's checked statements.
pub fn results_text(r: &StudyResults, width: usize) -> String {
    let mut out = results_table(r);
    if r.points.is_empty() || r.wake.is_some() {
        out.push_str(&super::tables::tables_text(r, width));
    }
    out.push_str(&super::tables::statements_text(r));
    out
}

/// The header and the points of a study's results.
fn results_table(r: &StudyResults) -> String {
    let mut out = String::new();
    out.push_str(&format!(
        "{} · {} · session {}\n",
        r.study, r.bird, r.session
    ));
    for p in &r.points {
        let speed = p
            .condition
            .speed_ms
            .map(|v| format!("V = {v} m/s"))
            .unwrap_or_else(|| "V free".into());
        out.push_str(&format!(
            "\npoint {} ({speed}): {} solutions in {} families from {} starts ({} converged, {} refined); {} rejected end points\n",
            p.index,
            p.solutions.len(),
            p.families.len(),
            p.starts.total,
            p.starts.converged,
            p.starts.refined,
            p.rejected.len()
        ));
        out.push_str(&format!(
            "  {:<7} {:>3} {:>9} {:>9} {:>6} {:>6} {:>6} {:>6} {:>7} {:>5} {:>5} {:>6}\n",
            "id", "fam", "P (W)", "P/wing", "V", "f", "Φ", "Θ", "γ", "E", "T_d", "AR"
        ));
        for f in &p.families {
            if let Some(s) = p.solutions.iter().find(|s| s.id == f.best) {
                out.push_str(&solution_row(s));
                out.push('\n');
            }
        }
    }
    if let Some(kind) = r.summary.get("kind").and_then(|k| k.as_str()) {
        if kind == "speed-sweep" {
            let f = |k: &str| {
                r.summary
                    .get(k)
                    .and_then(|v| v.as_f64())
                    .map(|v| format!("{v:.2}"))
                    .unwrap_or_else(|| "—".into())
            };
            out.push_str(&format!(
                "\nminimum-power speed V_mp = {} m/s (P = {} W); minimum cost of transport at V_mc = {} m/s\n",
                f("v_mp_ms"),
                f("min_power_w"),
                f("v_mc_ms")
            ));
        }
    }
    if let Some(text) = r.summary.get("headline").and_then(super::validation::text) {
        out.push_str(&text);
    }
    out
}
