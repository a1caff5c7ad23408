//! The progress gauge of a job, as the Jobs tab and a running session's
//! results view both draw it.

use ratatui::widgets::Gauge;

use crate::session::Progress;
use crate::tui::theme::Theme;

/// A gauge of `progress` (`stage · done/total starts · percent`, or in a
/// stage with its own progress, such as `refine`, `stage · its detail ·
/// its percent`), or an empty gauge labelled `none` before the first
/// progress record.
pub fn progress_gauge(progress: Option<&Progress>, none: &str, theme: &Theme) -> Gauge<'static> {
    let (ratio, label) = match progress {
        Some(p) => {
            let fraction = p.shown_fraction().unwrap_or(0.0);
            let counts = match &p.stage_progress {
                Some(s) => s.detail.clone(),
                None => format!("{}/{} starts", p.units_done, p.units_total),
            };
            (
                fraction,
                format!("{} · {counts} · {:.0}%", p.stage, fraction * 100.0),
            )
        }
        None => (0.0, none.to_string()),
    };
    Gauge::default()
        .ratio(ratio)
        .label(label)
        .gauge_style(theme.accent())
        .use_unicode(true)
}
