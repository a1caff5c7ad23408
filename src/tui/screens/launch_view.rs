//! Drawing the launch form.

use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};
use ratatui::Frame;

use super::launch::{Field, LaunchForm};
use crate::tui::fmt::truncate;
use crate::tui::theme::Theme;

/// Draws the form over `area`: the description, the plan line, the fields
/// and the selected field's help and error.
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
    frame.render_widget(Paragraph::new(plan_line(form, theme)), plan);
    frame.render_widget(Paragraph::new(field_lines(form, fields, theme)), fields);
    frame.render_widget(
        Paragraph::new(foot_lines(form, theme)).wrap(Wrap { trim: true }),
        foot,
    );
}

/// What will run, that a launch is under way, or why nothing launches.
fn plan_line(form: &LaunchForm, theme: &Theme) -> Line<'static> {
    if form.launching {
        return Line::styled(
            "launching… (waiting for `wingbeat run --detach`)",
            theme.warn(),
        );
    }
    if let Some(plan) = &form.plan {
        let changed = form.sets().len();
        return Line::from(vec![
            Span::styled("✓ ", theme.ok()),
            Span::raw(format!(
                "{plan} · {changed} override{} · Enter launches",
                if changed == 1 { "" } else { "s" },
            )),
        ]);
    }
    let bad = form.fields.iter().filter(|f| f.error.is_some()).count();
    if bad > 0 {
        theme.error_line(format_args!(
            "{bad} field{} refused: nothing launches until fixed",
            if bad == 1 { "" } else { "s" }
        ))
    } else {
        theme.error_line("the overrides do not fit together (see below): nothing launches")
    }
}

/// Column widths of the field rows in a form `w` characters wide.
struct Columns {
    label: usize,
    value: usize,
    rest: usize,
}

/// The rows of the fields that fit in `area`, scrolled to the selected one.
fn field_lines(form: &LaunchForm, area: Rect, theme: &Theme) -> Vec<Line<'static>> {
    let (h, w) = (area.height as usize, area.width as usize);
    let offset = if form.selected >= h {
        form.selected + 1 - h
    } else {
        0
    };
    let widest = |f: fn(&Field) -> usize| form.fields.iter().map(f).max().unwrap_or(0);
    let label = widest(|f| f.label.chars().count() + 1).clamp(16, 34);
    let value = widest(|f| f.value.chars().count() + 2)
        .clamp(10, 28)
        .min(w.saturating_sub(label + 4));
    let cols = Columns {
        label,
        value,
        rest: w.saturating_sub(label + value + 3),
    };
    form.fields
        .iter()
        .enumerate()
        .skip(offset)
        .take(h)
        .map(|(i, f)| field_line(f, i == form.selected, &cols, theme))
        .collect()
}

/// One field: marker, label, value (with the cursor when selected), and its
/// error or the preset's value it overrides.
fn field_line(f: &Field, selected: bool, cols: &Columns, theme: &Theme) -> Line<'static> {
    let marker = if selected { "▸ " } else { "  " };
    let changed = f.set().is_some();
    let mut value = f.value.clone();
    if selected {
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
    let (label_w, value_w) = (cols.label, cols.value);
    let mut spans = vec![
        Span::styled(marker, theme.key()),
        Span::styled(format!("{:<label_w$}", f.label), theme.dim()),
        Span::styled(
            format!("{:<value_w$}", truncate(&value, value_w)),
            value_style,
        ),
    ];
    if let Some(e) = &f.error {
        spans.push(Span::styled(
            truncate(&format!(" ✗ {}", strip_set(e)), cols.rest),
            theme.error(),
        ));
    } else if changed {
        spans.push(Span::styled(
            truncate(&format!(" (preset {})", f.default), cols.rest),
            theme.dim(),
        ));
    }
    let line = Line::from(spans);
    if selected {
        line.style(theme.text().add_modifier(ratatui::style::Modifier::BOLD))
    } else {
        line
    }
}

/// The selected field's help, then the first error that applies.
fn foot_lines(form: &LaunchForm, theme: &Theme) -> Vec<Line<'static>> {
    let current = &form.fields[form.selected];
    let mut lines = vec![Line::styled(current.help.clone(), theme.dim())];
    if let Some(e) = &current.error {
        lines.push(theme.error_line(e));
    } else if let Some(e) = &form.launch_error {
        lines.push(theme.error_line(format_args!("launch failed: {e}")));
    } else if let Some(e) = &form.form_error {
        lines.push(theme.error_line(e));
    }
    lines
}

/// The message without its `--set KEY=VALUE:` prefix (the field names it).
fn strip_set(e: &str) -> &str {
    match e.strip_prefix("--set ") {
        Some(rest) => rest.split_once(' ').map_or(rest, |(_, m)| m),
        None => e,
    }
}
