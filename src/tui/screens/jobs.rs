//! The Jobs tab: running and recent jobs from any terminal, found through
//! the session directories (manifest pid, progress heartbeat), with a
//! progress gauge, starts done/total, best cost so far, elapsed time and ETA.

use std::time::{Duration, SystemTime};

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph};
use ratatui::Frame;

use crate::session::Status;
use crate::tui::fmt;
use crate::tui::gauge::progress_gauge;
use crate::tui::store::SessionRow;
use crate::tui::table::{render_table, Column, ListState, SortKey};
use crate::tui::theme::Theme;

/// Finished, failed and cancelled jobs stay in the list this long.
pub const RECENT: Duration = Duration::from_secs(72 * 3600);

/// One job: a session a worker ran or runs, with times as of the refresh.
#[derive(Debug, Clone, PartialEq)]
pub struct JobRow {
    /// The session.
    pub row: SessionRow,
    /// Running time (to now while running, to the end otherwise).
    pub elapsed: Option<Duration>,
    /// Estimated time left while running.
    pub eta: Option<Duration>,
}

impl JobRow {
    fn fraction(&self) -> Option<f64> {
        self.row
            .summary
            .progress
            .as_ref()
            .and_then(|p| p.shown_fraction())
    }
}

/// When this workbench first saw a running job, and its units done then.
pub type Baseline = (SystemTime, u64);

/// Whether a session belongs in the Jobs tab at `now`, and its row. The
/// ETA uses the rate observed since `baseline` once units were done in
/// that window (a resumed job restores many units at once), else the
/// average since the run started.
pub fn job_row(row: &SessionRow, now: SystemTime, baseline: Option<Baseline>) -> Option<JobRow> {
    let m = row.manifest.as_ref()?;
    let status = row.status();
    let ran = m.started.is_some() || m.pid.is_some() || status.is_active();
    if !ran {
        return None;
    }
    let last = m.finished.as_deref().unwrap_or(&m.updated);
    let recent = fmt::since(Some(last), now).is_some_and(|d| d <= RECENT);
    if !(status.is_active() || status == Status::Interrupted || recent) {
        return None;
    }
    let start = m.started.as_deref();
    let elapsed = if status.is_active() {
        fmt::since(start, now)
    } else {
        let end = m
            .finished
            .as_deref()
            .or(row.summary.progress.as_ref().map(|p| p.updated.as_str()))
            .and_then(|t| crate::session::parse_rfc3339(t).ok());
        end.and_then(|e| fmt::since(start, e))
    };
    let eta = match (&row.summary.progress, elapsed) {
        // No estimate in a stage with its own steps (refine): its steps
        // differ in cost by an order of magnitude.
        (Some(p), Some(el))
            if status == Status::Running && p.units_done > 0 && p.stage_progress.is_none() =>
        {
            let left = p.units_total.saturating_sub(p.units_done) as f64;
            let observed = baseline.and_then(|(t0, d0)| {
                let dt = now.duration_since(t0).ok()?.as_secs_f64();
                (p.units_done > d0 && dt > 0.0).then(|| (p.units_done - d0) as f64 / dt)
            });
            let rate = observed.unwrap_or(p.units_done as f64 / el.as_secs_f64().max(1e-3));
            Some(Duration::from_secs_f64(left / rate))
        }
        _ => None,
    };
    Some(JobRow {
        row: row.clone(),
        elapsed,
        eta,
    })
}

fn rank(s: Status) -> u8 {
    match s {
        Status::Running => 0,
        Status::Pending => 1,
        Status::Interrupted => 2,
        _ => 3,
    }
}

/// Label of a status in the job list (`starting` for a pending job with a worker).
pub fn status_label(j: &SessionRow) -> String {
    match j.status() {
        Status::Pending if j.pid().is_some() => "starting".into(),
        s => s.as_str().into(),
    }
}

/// The job's name; a shard of a SLURM array is labelled `shard I/N` (the
/// shards of one array sort together by their common session name).
pub fn job_name(row: &SessionRow) -> String {
    match row.summary.shard {
        Some(s) => format!("shard {}/{} · {}", s.index, s.count, row.display_name()),
        None => row.display_name(),
    }
}

fn columns() -> Vec<Column<JobRow>> {
    vec![
        Column {
            title: "status",
            width: Constraint::Length(11),
            cell: |j| status_label(&j.row),
            sort: |j| SortKey::Num(Some(rank(j.row.status()) as f64)),
        },
        Column {
            title: "name",
            width: Constraint::Fill(1),
            cell: |j| job_name(&j.row),
            sort: |j| SortKey::Text(j.row.display_name()),
        },
        Column {
            title: "progress",
            width: Constraint::Length(13),
            cell: |j| match j.fraction() {
                Some(f) => format!("{} {:>3.0}%", fmt::bar(f, 8), f * 100.0),
                None => "–".into(),
            },
            sort: |j| SortKey::Num(j.fraction()),
        },
        Column {
            title: "starts",
            width: Constraint::Length(9),
            cell: |j| match &j.row.summary.progress {
                Some(p) => format!("{}/{}", p.units_done, p.units_total),
                None => "–".into(),
            },
            sort: |j| SortKey::Num(j.row.summary.progress.as_ref().map(|p| p.units_done as f64)),
        },
        Column {
            title: "best",
            width: Constraint::Length(9),
            cell: |j| match j
                .row
                .summary
                .progress
                .as_ref()
                .and_then(|p| p.best_objective)
            {
                Some(b) => format!("{b:.2} {}", j.row.cost_unit),
                None => "–".into(),
            },
            sort: |j| {
                SortKey::Num(
                    j.row
                        .summary
                        .progress
                        .as_ref()
                        .and_then(|p| p.best_objective),
                )
            },
        },
        Column {
            title: "elapsed",
            width: Constraint::Length(7),
            cell: |j| j.elapsed.map_or("–".into(), fmt::duration),
            sort: |j| SortKey::Num(j.elapsed.map(|d| d.as_secs_f64())),
        },
        Column {
            title: "ETA",
            width: Constraint::Length(7),
            cell: |j| j.eta.map_or("–".into(), fmt::duration),
            sort: |j| SortKey::Num(j.eta.map(|d| d.as_secs_f64())),
        },
    ]
}

/// Identity of a job: its session id.
pub fn key(j: &JobRow) -> String {
    j.row.summary.id.clone()
}

/// State of the Jobs tab.
#[derive(Debug, Clone, Default)]
pub struct JobsScreen {
    /// The jobs, running first.
    pub items: Vec<JobRow>,
    /// Selection and filter.
    pub list: ListState,
    /// First sight of each running job, for the ETA.
    pub seen: std::collections::HashMap<String, Baseline>,
}

impl JobsScreen {
    /// Replaces the jobs from a fresh listing.
    pub fn update(&mut self, rows: &[SessionRow], now: SystemTime) {
        for r in rows {
            let done = r.summary.progress.as_ref().map_or(0, |p| p.units_done);
            if r.status() == Status::Running {
                self.seen.entry(r.id().to_string()).or_insert((now, done));
            } else {
                self.seen.remove(r.id());
            }
        }
        let seen = &self.seen;
        let mut items: Vec<JobRow> = rows
            .iter()
            .filter_map(|r| job_row(r, now, seen.get(r.id()).copied()))
            .collect();
        items.sort_by_key(|j| rank(j.row.status()));
        self.items = items;
        self.rebuild();
    }

    /// Re-applies the filter.
    pub fn rebuild(&mut self) {
        self.list.rebuild(&self.items, &columns(), key);
    }

    /// The selected job.
    pub fn selected(&self) -> Option<&JobRow> {
        self.list.selected_index().map(|i| &self.items[i])
    }

    /// Draws the tab.
    pub fn render(&self, frame: &mut Frame, area: Rect, theme: &Theme) {
        let [table, detail] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(7)]).areas(area);
        let running = self
            .items
            .iter()
            .filter(|j| j.row.status().is_active())
            .count();
        let title = Line::from(format!(
            " Jobs · {running} running · {} in all ",
            self.items.len()
        ));
        render_table(
            frame,
            table,
            theme,
            title,
            &columns(),
            &self.items,
            &self.list,
            "no jobs: pick a study in Presets and press r to launch one (jobs from other terminals show up here too)",
            |j| Some(theme.status(j.row.status())),
            true,
        );
        render_detail(self.selected(), frame, detail, theme);
    }
}

fn render_detail(job: Option<&JobRow>, frame: &mut Frame, area: Rect, theme: &Theme) {
    let block = Block::default()
        .borders(Borders::ALL)
        .title(" Job ")
        .border_style(theme.dim());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let Some(j) = job else {
        frame.render_widget(
            Paragraph::new(Line::styled("no job selected", theme.dim())),
            inner,
        );
        return;
    };
    let [l1, gauge, l3, l4, l5] = Layout::vertical([Constraint::Length(1); 5]).areas(inner);
    let s = &j.row.summary;
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(status_label(&j.row), theme.status(s.status)),
            Span::raw(format!("  {} · {} · {}", s.study, s.bird, s.id)),
        ])),
        l1,
    );
    frame.render_widget(
        progress_gauge(s.progress.as_ref(), "no progress yet", theme),
        gauge,
    );
    let m = j.row.manifest.as_ref();
    let pid = m
        .and_then(|m| m.pid)
        .map_or("no pid     ".into(), |p| format!("pid {p:<7}"));
    let host = m.and_then(|m| m.host.clone()).unwrap_or_default();
    let started = m
        .and_then(|m| m.started.as_deref())
        .map_or("–".into(), fmt::short_datetime);
    frame.render_widget(
        Paragraph::new(Line::styled(
            format!(
                "{pid}{}{host} · started {started} · elapsed {} · ETA {}",
                if host.is_empty() { "" } else { " on " },
                j.elapsed.map_or("–".into(), fmt::duration),
                j.eta.map_or("–".into(), fmt::duration)
            ),
            theme.dim(),
        )),
        l3,
    );
    let best = s
        .progress
        .as_ref()
        .and_then(|p| p.best_objective)
        .map_or("–".into(), |b| format!("{b:.3} {}", j.row.cost_unit));
    // A running job's message is stale (e.g. "detached worker starting").
    let message = m
        .filter(|_| !s.status.is_active())
        .and_then(|m| m.message.clone())
        .unwrap_or_default();
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled("best so far ", theme.dim()),
            Span::raw(best),
            Span::styled(
                if message.is_empty() {
                    String::new()
                } else {
                    format!(" · {message}")
                },
                theme.dim(),
            ),
        ])),
        l4,
    );
    frame.render_widget(Paragraph::new(actions(&j.row, theme)), l5);
}

/// The actions that apply to a job, as a hint line.
fn actions(row: &SessionRow, theme: &Theme) -> Line<'static> {
    let mut spans = Vec::new();
    let mut add = |k: &'static str, what: &'static str| {
        spans.push(Span::styled(k, theme.key()));
        spans.push(Span::styled(format!(" {what}  "), theme.dim()));
    };
    match row.status() {
        Status::Running | Status::Pending => add("x", "cancel"),
        Status::Interrupted | Status::Cancelled | Status::Failed => add("r", "resume"),
        Status::Finished => {}
    }
    add("Enter", "open results");
    if row.has_results {
        add("e", "export");
    }
    Line::from(spans)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{parse_rfc3339, Manifest, Progress, SessionSummary};

    fn row(done: u64) -> SessionRow {
        let manifest: Manifest = serde_json::from_value(serde_json::json!({
            "schema_version": 1, "id": "x", "name": "x", "study": "s", "bird": "b",
            "program_version": "0", "status": "running", "created": "2026-01-01T00:00:00Z",
            "updated": "2026-01-01T00:00:00Z", "started": "2026-01-01T00:00:00Z", "pid": 1
        }))
        .unwrap();
        SessionRow {
            summary: SessionSummary {
                id: "x".into(),
                name: "x".into(),
                study: "s".into(),
                bird: "b".into(),
                created: manifest.created.clone(),
                status: Status::Running,
                recorded_status: Status::Running,
                progress: Some(Progress {
                    schema_version: 1,
                    units_done: done,
                    units_total: 1000,
                    best_objective: None,
                    stage: "search".into(),
                    updated: "2026-01-01T00:01:40Z".into(),
                    heartbeat_unix_ms: 0,
                    pid: 1,
                    stage_progress: None,
                }),
                progress_error: None,
                path: "/nonexistent".into(),
                shard: None,
            },
            manifest: Some(manifest),
            points: None,
            solutions: None,
            has_results: false,
            cost_unit: "W",
        }
    }

    #[test]
    fn eta_from_the_start_then_from_the_observed_rate() {
        let t = |s: &str| parse_rfc3339(s).unwrap();
        // 500 of 1000 in 100 s: 100 s left.
        let j = job_row(&row(500), t("2026-01-01T00:01:40Z"), None).unwrap();
        assert_eq!(j.elapsed, Some(Duration::from_secs(100)));
        assert_eq!(j.eta, Some(Duration::from_secs(100)));
        // Resumed with 500 restored at once, then 100 more in 10 s: 40 s left.
        let base = (t("2026-01-01T00:01:30Z"), 500);
        let j = job_row(&row(600), t("2026-01-01T00:01:40Z"), Some(base)).unwrap();
        assert_eq!(j.eta, Some(Duration::from_secs(40)));
    }
}
