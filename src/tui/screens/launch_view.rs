//! Drawing the launch form.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};
use ratatui::Frame;

use super::launch::LaunchForm;
use crate::tui::fmt::truncate;
use crate::tui::theme::Theme;

/// Draws the form over `area`.
pub fn render(form: &LaunchForm, frame: &mut Frame, area: Rect, theme: &Theme) {
    frame.render_widget(Clear, area);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(Line::from(vec![
            Span::raw(" Launch "),
            Span::styled(form.study.clone(), theme.header()),
            Span::raw(" "),
        ]))
        .border_style(theme.accent());
    let inner = block.inner(area);
    frame.render_widget(block, area);
    let [head, plan, fields, foot] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(3),
    ])
    .areas(inner);
    let w = inner.width as usize;
    frame.render_widget(
        Paragraph::new(Line::styled(truncate(&form.description, w), theme.dim())),
        head,
    );
    let plan_line = if form.launching {
        Line::styled(
            "launching… (waiting for `wingbeat run --detach`)",
            theme.warn(),
        )
    } else if let Some(plan) = &form.plan {
        let changed = form.sets().len();
        Line::from(vec![
            Span::styled("✓ ", theme.ok()),
            Span::raw(format!(
                "{plan} · {changed} override{} · Enter launches",
                if changed == 1 { "" } else { "s" },
            )),
        ])
    } else {
        let bad = form.fields.iter().filter(|f| f.error.is_some()).count();
        let msg = if bad > 0 {
            format!(
                "✗ {bad} field{} refused: nothing launches until fixed",
                if bad == 1 { "" } else { "s" }
            )
        } else {
            "✗ the overrides do not fit together (see below): nothing launches".into()
        };
        Line::styled(msg, theme.error())
    };
    frame.render_widget(Paragraph::new(plan_line), plan);

    let h = fields.height as usize;
    let offset = if form.selected >= h {
        form.selected + 1 - h
    } else {
        0
    };
    let label_w = form
        .fields
        .iter()
        .map(|f| f.label.chars().count() + 1)
        .max()
        .unwrap_or(0)
        .clamp(16, 34);
    let longest = form
        .fields
        .iter()
        .map(|f| f.value.chars().count() + 2)
        .max()
        .unwrap_or(0);
    let value_w = longest.clamp(10, 28).min(w.saturating_sub(label_w + 4));
    let lines: Vec<Line> = form
        .fields
        .iter()
        .enumerate()
        .skip(offset)
        .take(h)
        .map(|(i, f)| {
            let sel = i == form.selected;
            let marker = if sel { "▸ " } else { "  " };
            let changed = f.set().is_some();
            let mut value = f.value.clone();
            if sel {
                value.push('▏');
            }
            if value.is_empty() && f.optional {
                value = "(preset)".into();
            }
            let value_style = if f.error.is_some() {
                theme.error()
            } else if changed {
                theme.warn()
            } else {
                theme.text()
            };
            let mut spans = vec![
                Span::styled(marker, theme.key()),
                Span::styled(format!("{:<label_w$}", f.label), theme.dim()),
                Span::styled(
                    format!("{:<value_w$}", truncate(&value, value_w)),
                    value_style,
                ),
            ];
            let rest = w.saturating_sub(label_w + value_w + 3);
            if let Some(e) = &f.error {
                spans.push(Span::styled(
                    truncate(&format!(" ✗ {}", strip_set(e)), rest),
                    theme.error(),
                ));
            } else if changed {
                spans.push(Span::styled(
                    truncate(&format!(" (preset {})", f.default), rest),
                    theme.dim(),
                ));
            }
            let line = Line::from(spans);
            if sel {
                line.style(theme.text().add_modifier(ratatui::style::Modifier::BOLD))
            } else {
                line
            }
        })
        .collect();
    frame.render_widget(Paragraph::new(lines), fields);

    let current = &form.fields[form.selected];
    let mut foot_lines = vec![Line::styled(current.help.clone(), theme.dim())];
    if let Some(e) = &current.error {
        foot_lines.push(Line::styled(format!("✗ {e}"), theme.error()));
    } else if let Some(e) = &form.launch_error {
        foot_lines.push(Line::styled(format!("✗ launch failed: {e}"), theme.error()));
    } else if let Some(e) = &form.form_error {
        foot_lines.push(Line::styled(format!("✗ {e}"), theme.error()));
    }
    frame.render_widget(Paragraph::new(foot_lines).wrap(Wrap { trim: true }), foot);
}

/// The message without its `--set KEY=VALUE:` prefix (the field names it).
fn strip_set(e: &str) -> &str {
    match e.strip_prefix("--set ") {
        Some(rest) => rest.split_once(' ').map_or(rest, |(_, m)| m),
        None => e,
    }
}
