//! Drawing the export dialog: a box centred on the screen, one line a
//! field (what, format, solution or case, path) with the selected field
//! marked, and under them the last error or the keys. A choice too long for
//! the line shows a window around the selected name ([`window`]), a path its
//! end ([`tail`]).

use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};
use ratatui::Frame;

use super::ExportDialog;
use crate::tui::fmt::truncate;
use crate::tui::theme::Theme;

impl ExportDialog {
    /// Draws the dialog centred in `area`.
    pub fn render(&self, frame: &mut Frame, area: Rect, theme: &Theme) {
        let w = area.width.saturating_sub(4).min(76);
        let h = 8.min(area.height);
        let r = Rect {
            x: area.x + (area.width - w) / 2,
            y: area.y + (area.height - h) / 2,
            width: w,
            height: h,
        };
        frame.render_widget(Clear, r);
        let block = Block::default()
            .borders(Borders::ALL)
            .title(format!(" Export · {} ", truncate(&self.session_id, 40)))
            .border_style(theme.accent());
        let fields = Fields {
            dialog: self,
            theme,
            value_width: w.saturating_sub(16) as usize,
        };
        let mut lines = fields.lines();
        lines.push(theme.error_or_hint(
            self.error.as_deref(),
            "←→ choose · type to edit · Enter writes · Esc closes",
        ));
        frame.render_widget(
            Paragraph::new(lines)
                .block(block)
                .wrap(Wrap { trim: false }),
            r,
        );
    }
}

/// The field lines of `dialog` as drawn, with `value_width` columns for a
/// field's value.
struct Fields<'a> {
    dialog: &'a ExportDialog,
    theme: &'a Theme,
    value_width: usize,
}

impl Fields<'_> {
    /// The four field lines and a blank one.
    fn lines(&self) -> Vec<Line<'static>> {
        let d = self.dialog;
        let item_labels: Vec<String> = d.items.iter().map(|i| i.label()).collect();
        let item_names: Vec<&str> = item_labels.iter().map(String::as_str).collect();
        let (names, selected) = window(&item_names, d.what, self.value_width);
        let format_names: Vec<String> = d.item().formats().iter().map(|f| f.label()).collect();
        let format_names: Vec<&str> = format_names.iter().map(String::as_str).collect();
        let format = self.choice(1, &format_names, d.format);
        let solution_label = if d.item().of_wake() {
            "case"
        } else {
            "solution"
        };
        vec![
            self.row(0, "what", self.choice(0, &names, selected)),
            self.row(1, "format", format),
            self.row(2, solution_label, self.solution_value()),
            self.row(3, "path", self.text_value(3, &d.path)),
            Line::raw(""),
        ]
    }

    /// The names of choice field `i`, the selected one `sel` highlighted
    /// (more brightly while field `i` is the selected field).
    fn choice(&self, i: usize, names: &[&str], sel: usize) -> Vec<Span<'static>> {
        let theme = self.theme;
        let mut spans = Vec::new();
        for (k, n) in names.iter().enumerate() {
            let style = if k == sel {
                if self.dialog.field == i {
                    theme.selected()
                } else {
                    theme.header()
                }
            } else {
                theme.dim()
            };
            spans.push(Span::styled(format!(" {n} "), style));
        }
        spans
    }

    /// Field `i`'s line: the marker of the selected field, the label, the value.
    fn row(&self, i: usize, label: &str, mut value: Vec<Span<'static>>) -> Line<'static> {
        let marker = if self.dialog.field == i { "▸ " } else { "  " };
        let mut spans = vec![
            Span::styled(marker.to_string(), self.theme.key()),
            Span::styled(format!("{label:<10}"), self.theme.dim()),
        ];
        spans.append(&mut value);
        Line::from(spans)
    }

    /// Text field `i`'s value `v`: the end that fits, and the cursor while
    /// the field is selected.
    fn text_value(&self, i: usize, v: &str) -> Vec<Span<'static>> {
        let cursor = if self.dialog.field == i { "▏" } else { "" };
        let shown = tail(v, self.value_width.saturating_sub(1));
        vec![Span::raw(format!("{shown}{cursor}"))]
    }

    /// The solution field's value: the id typed, `(case 0)` after an empty
    /// wake case, `(every solution)` for an item that takes none.
    fn solution_value(&self) -> Vec<Span<'static>> {
        let d = self.dialog;
        let needs_solution = d.needs_solution();
        if needs_solution && d.solution.trim().is_empty() && d.item().of_wake() {
            let mut value = self.text_value(2, "");
            value.push(Span::styled("(case 0)", self.theme.dim()));
            value
        } else if needs_solution {
            self.text_value(2, &d.solution)
        } else {
            vec![Span::styled("(every solution)", self.theme.dim())]
        }
    }
}

/// The choices that fit in `width` columns (each drawn ` NAME `), a
/// window around `selected` with `…` for those left out; and the selected
/// one's index in it.
fn window<'a>(names: &[&'a str], selected: usize, width: usize) -> (Vec<&'a str>, usize) {
    let cost = |n: &str| n.chars().count() + 2;
    let (mut start, mut end) = (selected, selected + 1);
    let mut used = cost(names[selected]) + 2 * cost("…");
    while start > 0 || end < names.len() {
        let grew = if end < names.len() && used + cost(names[end]) <= width {
            used += cost(names[end]);
            end += 1;
            true
        } else if start > 0 && used + cost(names[start - 1]) <= width {
            used += cost(names[start - 1]);
            start -= 1;
            true
        } else {
            false
        };
        if !grew {
            break;
        }
    }
    let mut shown = Vec::new();
    if start > 0 {
        shown.push("…");
    }
    shown.extend(&names[start..end]);
    if end < names.len() {
        shown.push("…");
    }
    (shown, selected - start + usize::from(start > 0))
}

/// The last `n` characters of `s` (paths are most telling at their end).
fn tail(s: &str, n: usize) -> String {
    let count = s.chars().count();
    if count <= n {
        s.to_string()
    } else {
        let mut out = String::from("…");
        out.extend(s.chars().skip(count - n + 1));
        out
    }
}
