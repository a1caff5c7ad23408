//! The Sessions tab: every session in a sortable, filterable table (name,
//! study, bird, created, status, points, solutions); open, rename, delete.

use ratatui::layout::{Constraint, Rect};
use ratatui::text::Line;
use ratatui::Frame;

use super::jobs::status_label;
use crate::tui::fmt;
use crate::tui::store::SessionRow;
use crate::tui::table::{render_table, Column, ListState, SortKey};
use crate::tui::theme::Theme;

/// Index of the `created` column (the default sort, newest first).
pub const CREATED_COLUMN: usize = 3;

fn count(n: Option<usize>) -> String {
    n.map_or("–".into(), |n| n.to_string())
}

fn columns() -> Vec<Column<SessionRow>> {
    vec![
        Column {
            title: "name",
            // Never squeezed out (at 60 columns the fixed ones would take
            // it all and the rows would look alike): the last columns give.
            width: Constraint::Min(12),
            cell: |r| r.display_name(),
            sort: |r| SortKey::Text(r.display_name().to_lowercase()),
        },
        Column {
            title: "study",
            width: Constraint::Length(18),
            cell: |r| r.summary.study.clone(),
            sort: |r| SortKey::Text(r.summary.study.clone()),
        },
        Column {
            title: "bird",
            width: Constraint::Length(8),
            cell: |r| r.summary.bird.clone(),
            sort: |r| SortKey::Text(r.summary.bird.clone()),
        },
        Column {
            title: "created",
            width: Constraint::Length(11),
            cell: |r| fmt::short_datetime(&r.summary.created),
            sort: |r| SortKey::Text(format!("{} {}", r.summary.created, r.summary.id)),
        },
        Column {
            title: "status",
            width: Constraint::Length(11),
            cell: |r| status_label(r),
            sort: |r| SortKey::Text(r.summary.status.as_str().into()),
        },
        Column {
            title: "pts",
            width: Constraint::Length(4),
            cell: |r| count(r.points),
            sort: |r| SortKey::Num(r.points.map(|n| n as f64)),
        },
        Column {
            title: "sols",
            width: Constraint::Length(5),
            cell: |r| count(r.solutions),
            sort: |r| SortKey::Num(r.solutions.map(|n| n as f64)),
        },
    ]
}

/// Number of columns (for `s`).
pub fn column_count() -> usize {
    columns().len()
}

/// Identity of a session: its id.
pub fn key(r: &SessionRow) -> String {
    r.summary.id.clone()
}

/// State of the Sessions tab.
#[derive(Debug, Clone)]
pub struct SessionsScreen {
    /// Every session.
    pub items: Vec<SessionRow>,
    /// Directories that are not sessions (or are broken), with the reason.
    pub skipped: Vec<(std::path::PathBuf, String)>,
    /// Selection, filter and sort.
    pub list: ListState,
}

impl Default for SessionsScreen {
    fn default() -> Self {
        SessionsScreen {
            items: Vec::new(),
            skipped: Vec::new(),
            list: ListState::sorted(CREATED_COLUMN, true),
        }
    }
}

impl SessionsScreen {
    /// Replaces the rows from a fresh listing.
    pub fn update(&mut self, rows: &[SessionRow], skipped: &[(std::path::PathBuf, String)]) {
        self.items = rows.to_vec();
        self.skipped = skipped.to_vec();
        self.rebuild();
    }

    /// Re-applies filter and sort.
    pub fn rebuild(&mut self) {
        self.list
            .rebuild_with(&self.items, &columns(), key, |r| r.summary.id.clone());
    }

    /// The selected session.
    pub fn selected(&self) -> Option<&SessionRow> {
        self.list.selected_index().map(|i| &self.items[i])
    }

    /// Draws the tab.
    pub fn render(&self, frame: &mut Frame, area: Rect, theme: &Theme) {
        let mut title = format!(" Sessions · {} ", self.items.len());
        if !self.skipped.is_empty() {
            title.push_str(&format!("· {} unreadable ", self.skipped.len()));
        }
        render_table(
            frame,
            area,
            theme,
            Line::from(title),
            &columns(),
            &self.items,
            &self.list,
            "no sessions yet: launch a study from the Presets tab (r), or run `wingbeat run STUDY --detach`",
            |r| match r.status() {
                crate::session::Status::Finished => None,
                s => Some(theme.status(s)),
            },
            true,
        );
    }
}
