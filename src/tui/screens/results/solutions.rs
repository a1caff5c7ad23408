//! The solutions table: every local minimum of every point, sortable by any
//! column, with family and feasibility; rejected end points on request.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::Paragraph;
use ratatui::Frame;

use super::ResultsScreen;
use crate::study::results::{Solution, StudyResults};
use crate::tui::fmt::{self, truncate};
use crate::tui::table::{render_table, Column, SortKey};
use crate::tui::theme::Theme;

/// One row: a solution, or a rejected end point.
#[derive(Debug, Clone, PartialEq)]
pub struct SolRow {
    /// The solution.
    pub solution: Solution,
    /// True for an end point that did not converge or is infeasible.
    pub rejected: bool,
}

/// Rows of every point, solutions first within a point.
pub fn rows(r: &StudyResults, with_rejected: bool) -> Vec<SolRow> {
    let mut out = Vec::new();
    for p in &r.points {
        out.extend(p.solutions.iter().map(|s| SolRow {
            solution: s.clone(),
            rejected: false,
        }));
        if with_rejected {
            out.extend(p.rejected.iter().map(|s| SolRow {
                solution: s.clone(),
                rejected: true,
            }));
        }
    }
    out
}

/// Identity of a row: the solution id.
pub fn key(r: &SolRow) -> String {
    r.solution.id.clone()
}

/// `P.R` as a number that sorts points, then ranks (rejected after).
fn id_order(id: &str) -> Option<f64> {
    let (p, r) = id.split_once('.')?;
    let p: f64 = p.parse().ok()?;
    let r: f64 = match r.strip_prefix('r') {
        Some(n) => 1e5 + n.parse::<f64>().ok()?,
        None => r.parse().ok()?,
    };
    Some(p * 1e6 + r)
}

fn yes(b: bool) -> String {
    if b { "✓" } else { "✗" }.into()
}

macro_rules! num_col {
    ($title:expr, $w:expr, $field:ident, $d:expr) => {
        Column {
            title: $title,
            width: Constraint::Length($w),
            cell: |r: &SolRow| fmt::num(Some(r.solution.$field), $d),
            sort: |r: &SolRow| SortKey::Num(Some(r.solution.$field)),
        }
    };
}

/// The columns (every one sortable with `s` / `S`).
pub fn columns() -> Vec<Column<SolRow>> {
    vec![
        Column {
            title: "id",
            width: Constraint::Length(6),
            cell: |r| r.solution.id.clone(),
            sort: |r| SortKey::Num(id_order(&r.solution.id)),
        },
        Column {
            title: "fam",
            width: Constraint::Length(4),
            cell: |r| {
                if r.rejected {
                    "–".into()
                } else {
                    r.solution.family.to_string()
                }
            },
            sort: |r| SortKey::Num(Some(r.solution.family as f64)),
        },
        num_col!("P(W)", 7, power_w, 2),
        num_col!("V", 5, speed_ms, 1),
        num_col!("f", 5, frequency_hz, 2),
        num_col!("Φ", 5, elevation_deg, 1),
        num_col!("Θ", 5, pronation_deg, 1),
        num_col!("γ", 6, stroke_plane_deg, 1),
        num_col!("E", 4, extension, 2),
        num_col!("T_d", 4, downstroke_ratio, 2),
        Column {
            title: "AR",
            width: Constraint::Length(4),
            cell: |r| fmt::num(r.solution.advance_ratio, 2),
            sort: |r| SortKey::Num(r.solution.advance_ratio),
        },
        Column {
            title: "cv",
            width: Constraint::Length(3),
            cell: |r| yes(r.solution.converged),
            sort: |r| SortKey::Num(Some(r.solution.converged as u8 as f64)),
        },
        Column {
            title: "fs",
            width: Constraint::Length(3),
            cell: |r| yes(r.solution.feasible),
            sort: |r| SortKey::Num(Some(r.solution.feasible as u8 as f64)),
        },
    ]
}

/// Draws the solutions table and a detail line for the selected one.
pub fn render(s: &ResultsScreen, frame: &mut Frame, area: Rect, theme: &Theme) {
    let [table, detail] =
        Layout::vertical([Constraint::Fill(1), Constraint::Length(2)]).areas(area);
    let r = s.results();
    let (n_sol, n_rej) = r.map_or((0, 0), |r| {
        (
            r.points.iter().map(|p| p.solutions.len()).sum::<usize>(),
            r.points.iter().map(|p| p.rejected.len()).sum::<usize>(),
        )
    });
    let title = Line::from(format!(
        " Solutions · {n_sol} local minima · {n_rej} rejected {} ",
        if s.show_rejected {
            "(shown)"
        } else {
            "(a shows)"
        }
    ));
    render_table(
        frame,
        table,
        theme,
        title,
        &columns(),
        &s.rows,
        &s.list,
        if s.results()
            .is_some_and(|r| r.points.is_empty() && r.wake.is_some())
        {
            "no optimisation in this wake study (its wingbeat is given): see 6 Wake"
        } else {
            "no converged, feasible minimum was found at any point"
        },
        |row| {
            if row.rejected {
                Some(theme.dim())
            } else if row.solution.family == 1 {
                Some(theme.ok())
            } else {
                None
            }
        },
        true,
    );
    let Some(sel) = s.list.selected_index().map(|i| &s.rows[i]) else {
        return;
    };
    let x = &sel.solution;
    let w = area.width as usize;
    let line1 = format!(
        "{} · {} · P {:.3} W ({:.3} W/wing) · cost {:.4} · {} start{} · {} it, {} evals",
        x.id,
        if sel.rejected {
            "rejected".to_string()
        } else {
            format!("family {}", x.family)
        },
        x.power_w,
        x.power_per_wing_w,
        x.cost,
        x.starts,
        if x.starts == 1 { "" } else { "s" },
        x.iterations,
        x.evaluations
    );
    let line2 = format!(
        "residuals Fx {:+.2e} N, Fz {:+.2e} N · {} · stop: {} · Enter: time histories",
        x.fx_residual_n, x.fz_residual_n, x.stage, x.stop
    );
    frame.render_widget(
        Paragraph::new(vec![
            Line::from(Span::raw(truncate(&line1, w))),
            Line::from(Span::styled(truncate(&line2, w), theme.dim())),
        ]),
        detail,
    );
}
