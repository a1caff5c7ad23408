//! Colours and emphasis. Only the 16 ANSI colours are used, so the screens
//! read on any terminal; with `NO_COLOR` set (to anything non-empty) every
//! colour is dropped and bold / reverse video carry the emphasis instead.

use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Line;

use crate::session::Status;

/// The styles the screens use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Theme {
    /// Whether colours are used at all.
    pub color: bool,
}

impl Theme {
    /// Colours on, unless `NO_COLOR` is set and non-empty.
    pub fn from_env() -> Theme {
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        Theme { color: !no_color }
    }

    /// A theme with colours.
    pub fn colored() -> Theme {
        Theme { color: true }
    }

    /// A theme without colours (`NO_COLOR`).
    pub fn plain() -> Theme {
        Theme { color: false }
    }

    fn fg(&self, c: Color) -> Style {
        if self.color {
            Style::default().fg(c)
        } else {
            Style::default()
        }
    }

    /// Ordinary text.
    pub fn text(&self) -> Style {
        Style::default()
    }

    /// Secondary text (units, hints).
    pub fn dim(&self) -> Style {
        if self.color {
            Style::default().fg(Color::DarkGray)
        } else {
            Style::default()
        }
    }

    /// Titles and table headers.
    pub fn header(&self) -> Style {
        self.fg(Color::Cyan).add_modifier(Modifier::BOLD)
    }

    /// The selected row of a list.
    pub fn selected(&self) -> Style {
        if self.color {
            Style::default()
                .fg(Color::Black)
                .bg(Color::Cyan)
                .add_modifier(Modifier::BOLD)
        } else {
            Style::default().add_modifier(Modifier::REVERSED | Modifier::BOLD)
        }
    }

    /// The active tab.
    pub fn tab_active(&self) -> Style {
        if self.color {
            Style::default()
                .fg(Color::Yellow)
                .add_modifier(Modifier::BOLD | Modifier::UNDERLINED)
        } else {
            Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED)
        }
    }

    /// Key labels in the status bar and help.
    pub fn key(&self) -> Style {
        self.fg(Color::Yellow).add_modifier(Modifier::BOLD)
    }

    /// Good news (finished, valid).
    pub fn ok(&self) -> Style {
        self.fg(Color::Green)
    }

    /// Attention (running, pending).
    pub fn warn(&self) -> Style {
        self.fg(Color::Yellow)
    }

    /// Errors.
    pub fn error(&self) -> Style {
        self.fg(Color::Red).add_modifier(Modifier::BOLD)
    }

    /// Accent for chart series and gauges.
    pub fn accent(&self) -> Style {
        self.fg(Color::Cyan)
    }

    /// A second chart series.
    pub fn accent2(&self) -> Style {
        self.fg(Color::Magenta)
    }

    /// A refusal or failure as the dialogs show it: `✗ message`, in the
    /// error style.
    pub fn error_line(&self, message: impl std::fmt::Display) -> Line<'static> {
        Line::styled(format!("✗ {message}"), self.error())
    }

    /// A dialog's last line: its error if it has one, else its key hint.
    pub fn error_or_hint(&self, error: Option<&str>, hint: &'static str) -> Line<'static> {
        match error {
            Some(e) => self.error_line(e),
            None => Line::styled(hint, self.dim()),
        }
    }

    /// Style of a job status.
    pub fn status(&self, s: Status) -> Style {
        match s {
            Status::Finished => self.ok(),
            Status::Running | Status::Pending => self.warn().add_modifier(Modifier::BOLD),
            Status::Failed | Status::Interrupted => self.error(),
            Status::Cancelled => self.dim(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A dialog shows its error in place of its key hint, never both.
    #[test]
    fn error_or_hint_shows_the_error_in_place_of_the_hint() {
        let theme = Theme::colored();
        let hint = "Enter saves · Esc cancels";
        let shown = theme.error_or_hint(Some("name is empty"), hint);
        assert_eq!(shown.to_string(), "✗ name is empty");
        assert_eq!(shown.style, theme.error());
        let shown = theme.error_or_hint(None, hint);
        assert_eq!(shown.to_string(), hint);
        assert_eq!(shown.style, theme.dim());
    }
}
