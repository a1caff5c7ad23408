//! Drawing the whole workbench: tab bar, the current tab, overlays and the
//! two-line status bar (message, then the keys that work here — rendered
//! from the same key table as the `?` help).

use ratatui::layout::{Alignment, Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};
use ratatui::Frame;

use super::app::{App, Confirm, MessageKind, Overlay, Tab};
use super::fmt::truncate;
use super::keys::{self, Action, Context};
use super::screens::{launch_view, results};
use super::theme::Theme;

/// Smallest usable terminal width.
pub const MIN_WIDTH: u16 = 60;
/// Smallest usable terminal height.
pub const MIN_HEIGHT: u16 = 16;

/// Draws one frame.
pub fn draw(app: &App, frame: &mut Frame) {
    let area = frame.area();
    let theme = app.theme;
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        too_small(frame, area, &theme);
        return;
    }
    let [tabs, body, message, keys_row] = Layout::vertical([
        Constraint::Length(1),
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(1),
    ])
    .areas(area);
    tab_bar(app, frame, tabs, &theme);
    match app.tab {
        Tab::Presets => app.presets.render(frame, body, &theme),
        Tab::Jobs => app.jobs.render(frame, body, &theme),
        Tab::Sessions => app.sessions.render(frame, body, &theme),
        Tab::Results(i) => {
            if let Some(r) = app.results.get(i) {
                results::render(r, frame, body, &theme);
            }
        }
    }
    let mut overlays = Vec::new();
    if let Some(o) = &app.stash {
        overlays.push(o);
    }
    if let Some(o) = &app.overlay {
        overlays.push(o);
    }
    for o in overlays {
        match o {
            Overlay::Launch(f) => launch_view::render(f, frame, body, &theme),
            Overlay::Export(d) => d.render(frame, body, &theme),
            Overlay::Help { scroll, under } => help(under, *scroll, frame, body, &theme),
            Overlay::Confirm(c) => confirm(c, frame, body, &theme),
            Overlay::Rename { input, error, .. } => rename(input, error, frame, body, &theme),
        }
    }
    message_row(app, frame, message, &theme);
    key_row(&app.contexts(), frame, keys_row, &theme);
}

fn too_small(frame: &mut Frame, area: Rect, theme: &Theme) {
    let text = vec![
        Line::styled("terminal too small", theme.error()),
        Line::raw(format!(
            "{}×{}; the workbench needs {MIN_WIDTH}×{MIN_HEIGHT} (80×24 is comfortable)",
            area.width, area.height
        )),
        Line::styled("enlarge the window, or press q to quit", theme.dim()),
    ];
    let y = area.height.saturating_sub(3) / 2;
    let r = Rect {
        y: area.y + y,
        height: area.height - y,
        ..area
    };
    frame.render_widget(
        Paragraph::new(text)
            .alignment(Alignment::Center)
            .wrap(Wrap { trim: true }),
        r,
    );
}

fn tab_bar(app: &App, frame: &mut Frame, area: Rect, theme: &Theme) {
    let running = app.jobs.items.iter().filter(|j| j.row.is_active()).count();
    let mut spans = vec![Span::styled(" wingbeat ", theme.header())];
    for t in app.tabs() {
        let name = match t {
            Tab::Presets => "Presets".to_string(),
            Tab::Jobs if running > 0 => format!("Jobs ({running} running)"),
            Tab::Jobs => "Jobs".to_string(),
            Tab::Sessions => format!("Sessions ({})", app.sessions.items.len()),
            Tab::Results(i) => truncate(&app.results[i].name(), 16),
        };
        spans.push(Span::styled("│", theme.dim()));
        let style = if t == app.tab {
            theme.tab_active()
        } else {
            theme.text()
        };
        spans.push(Span::styled(format!(" {name} "), style));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

fn message_row(app: &App, frame: &mut Frame, area: Rect, theme: &Theme) {
    let w = area.width as usize;
    let line = match &app.message {
        Some((text, kind)) => {
            let style = match kind {
                MessageKind::Info => theme.text(),
                MessageKind::Ok => theme.ok(),
                MessageKind::Error => theme.error(),
            };
            let shown = match text.strip_prefix("wrote ") {
                Some(path) if text.chars().count() > w => {
                    let keep = w.saturating_sub(7);
                    let n = path.chars().count();
                    let tail: String = path.chars().skip(n.saturating_sub(keep)).collect();
                    format!("wrote …{tail}")
                }
                _ => truncate(text, w),
            };
            Line::styled(shown, style)
        }
        None => Line::styled(
            truncate(&format!("sessions in {}", app.root().display()), w),
            theme.dim(),
        ),
    };
    frame.render_widget(Paragraph::new(line), area);
}

fn key_row(ctx: &[Context], frame: &mut Frame, area: Rect, theme: &Theme) {
    let bindings = keys::bar(ctx);
    let (tail, head): (Vec<_>, Vec<_>) = bindings.into_iter().partition(|b| {
        matches!(b.action, Action::Help | Action::Quit) && b.contexts.contains(&Context::Global)
    });
    let piece = |b: &keys::Binding| {
        vec![
            Span::styled(b.label.to_string(), theme.key()),
            Span::styled(format!(" {}  ", b.short), theme.dim()),
        ]
    };
    let width = |b: &keys::Binding| b.label.chars().count() + b.short.chars().count() + 3;
    let tail_w: usize = tail.iter().map(&width).sum();
    let mut used = 0;
    let mut spans = vec![Span::raw(" ")];
    for b in &head {
        if used + width(b) + tail_w + 1 > area.width as usize {
            break;
        }
        used += width(b);
        spans.extend(piece(b));
    }
    let pad = (area.width as usize).saturating_sub(used + tail_w + 1);
    spans.push(Span::raw(" ".repeat(pad)));
    for b in &tail {
        spans.extend(piece(b));
    }
    frame.render_widget(Paragraph::new(Line::from(spans)), area);
}

/// A centred rectangle of at most `w` × `h` inside `area`.
pub fn centred(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

fn help(under: &[Context], scroll: usize, frame: &mut Frame, area: Rect, theme: &Theme) {
    let r = centred(area, 76, area.height);
    frame.render_widget(Clear, r);
    let mut lines = Vec::new();
    for (ctx, rows) in keys::help_sections(under) {
        let here = under.contains(&ctx);
        let mark = if here { " (here)" } else { "" };
        lines.push(Line::styled(
            format!("{}{mark}", ctx.title()),
            theme.header(),
        ));
        for b in rows {
            lines.push(Line::from(vec![
                Span::styled(format!("  {:<10}", b.label), theme.key()),
                Span::raw(b.help),
            ]));
        }
    }
    let inner_h = r.height.saturating_sub(2) as usize;
    let max_scroll = lines.len().saturating_sub(inner_h);
    let scroll = scroll.min(max_scroll);
    let block = Block::default()
        .borders(Borders::ALL)
        .title(" Keys · ↑↓ scroll · ? or Esc closes ")
        .border_style(theme.accent());
    frame.render_widget(
        Paragraph::new(lines)
            .block(block)
            .scroll((scroll as u16, 0)),
        r,
    );
}

fn confirm(c: &Confirm, frame: &mut Frame, area: Rect, theme: &Theme) {
    let (title, body) = match c {
        Confirm::Cancel { name, pid, .. } => (
            " Cancel job? ",
            vec![
                Line::raw(format!("Cancel “{}”?", truncate(name, 50))),
                Line::styled(format!("worker: pid {pid}"), theme.dim()),
                Line::styled(
                    "The worker gets SIGTERM, records `cancelled` and keeps its checkpoints; r resumes it later.".to_string(),
                    theme.dim(),
                ),
            ],
        ),
        Confirm::Delete { name, session, .. } => (
            " Delete session? ",
            vec![
                Line::raw(format!("Delete “{name}”?")),
                Line::styled(
                    format!("The directory {session} and everything in it (results, checkpoints, exports) is removed for good."),
                    theme.dim(),
                ),
            ],
        ),
    };
    let r = centred(area, 64, 8);
    frame.render_widget(Clear, r);
    let mut lines = body;
    lines.push(Line::raw(""));
    lines.push(Line::from(vec![
        Span::styled("y", theme.key()),
        Span::raw(" yes   "),
        Span::styled("n", theme.key()),
        Span::raw(" no"),
    ]));
    frame.render_widget(
        Paragraph::new(lines)
            .block(
                Block::default()
                    .borders(Borders::ALL)
                    .title(title)
                    .border_style(theme.error()),
            )
            .wrap(Wrap { trim: true }),
        r,
    );
}

fn rename(input: &str, error: &Option<String>, frame: &mut Frame, area: Rect, theme: &Theme) {
    let r = centred(area, 60, 6);
    frame.render_widget(Clear, r);
    let mut lines = vec![
        Line::from(vec![
            Span::styled("name ", theme.dim()),
            Span::raw(format!("{input}▏")),
        ]),
        Line::raw(""),
    ];
    lines.push(theme.error_or_hint(
        error.as_deref(),
        "Enter saves · Esc cancels (the id and directory stay the same)",
    ));
    frame.render_widget(
        Paragraph::new(lines)
            .block(
                Block::default()
                    .borders(Borders::ALL)
                    .title(" Rename session ")
                    .border_style(theme.accent()),
            )
            .wrap(Wrap { trim: true }),
        r,
    );
}
