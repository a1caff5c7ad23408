//! The tables view: every table of the results document (`global-minima`,
//! `envelopes`, a scan's or a wake study's own tables) and the summary's
//! checked statements, as `wingbeat export --what tables` writes them and
//! `wingbeat show` prints them (cells and statements from
//! [`crate::export::tables`]).
//! Scans and other studies without sweep points open on it.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Paragraph, Row, Table, Wrap};
use ratatui::Frame;

use super::ResultsScreen;
use crate::export::tables::{cell_text as cell, statements};
use crate::study::results::{StudyResults, Table as TableData};
use crate::tui::fmt::truncate;
use crate::tui::theme::Theme;

/// Widest column (characters).
const MAX_COLUMN: usize = 14;

/// Draws the view: the checked statements, then the selected table.
pub fn render(s: &ResultsScreen, frame: &mut Frame, area: Rect, theme: &Theme) {
    let Some(r) = s.results() else {
        return;
    };
    let block = Block::default()
        .borders(Borders::ALL)
        .title(" Tables ")
        .border_style(theme.accent());
    if r.tables.is_empty() {
        frame.render_widget(
            Paragraph::new(Line::styled("this study wrote no tables", theme.dim())).block(block),
            area,
        );
        return;
    }
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let claim_lines = claim_lines(r, theme);
    let claim_height = if claim_lines.is_empty() {
        0
    } else {
        (2 * claim_lines.len() as u16).min(inner.height / 3)
    };
    let [claims_area, title, body] = Layout::vertical([
        Constraint::Length(claim_height),
        Constraint::Length(1),
        Constraint::Fill(1),
    ])
    .areas(inner);
    frame.render_widget(
        Paragraph::new(claim_lines).wrap(Wrap { trim: true }),
        claims_area,
    );
    let index = s.table.min(r.tables.len() - 1);
    let t = &r.tables[index];
    frame.render_widget(
        Paragraph::new(Line::from(vec![
            Span::styled(
                format!("{}/{} {} ", index + 1, r.tables.len(), t.name),
                theme.header(),
            ),
            Span::styled(
                truncate(
                    &format!("{} rows · {}", t.rows.len(), t.description),
                    inner.width as usize,
                ),
                theme.dim(),
            ),
        ])),
        title,
    );
    render_table(t, s.table_row, frame, body, theme);
}

/// The statements as lines: `✓` or `✗`, the claim, what the run shows.
fn claim_lines(r: &StudyResults, theme: &Theme) -> Vec<Line<'static>> {
    statements(r)
        .into_iter()
        .map(|s| {
            let style = if s.holds { theme.ok() } else { theme.error() };
            Line::from(vec![
                Span::styled(format!("{} ", s.mark()), style),
                Span::raw(s.claim),
                Span::styled(format!(" — {}", s.result), theme.dim()),
            ])
        })
        .collect()
}

/// The table `t` from row `first_row` (as far as the rows reach), each
/// column as wide as its widest cell up to [`MAX_COLUMN`].
fn render_table(t: &TableData, first_row: usize, frame: &mut Frame, area: Rect, theme: &Theme) {
    let cells: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|row| row.iter().map(cell).collect())
        .collect();
    let widths: Vec<usize> = t
        .columns
        .iter()
        .enumerate()
        .map(|(c, name)| {
            let longest = cells
                .iter()
                .map(|row| row.get(c).map_or(0, |x| x.chars().count()))
                .max()
                .unwrap_or(0);
            longest.max(name.chars().count()).clamp(3, MAX_COLUMN)
        })
        .collect();
    let visible_rows = area.height.saturating_sub(1) as usize;
    let first = first_row.min(cells.len().saturating_sub(visible_rows.max(1)));
    let row_of = |texts: &[String]| {
        Row::new(
            texts
                .iter()
                .zip(&widths)
                .map(|(c, w)| truncate(c, *w))
                .collect::<Vec<_>>(),
        )
    };
    let header = row_of(&t.columns).style(theme.header());
    let rows = cells
        .iter()
        .skip(first)
        .take(visible_rows)
        .map(|r| row_of(r));
    let constraints: Vec<Constraint> = widths
        .iter()
        .map(|w| Constraint::Length(*w as u16))
        .collect();
    frame.render_widget(Table::new(rows, constraints).header(header), area);
}
