//! Text formatting shared by the screens: durations, numbers, times, bars.

use std::time::{Duration, SystemTime};

use crate::session::parse_rfc3339;

/// `1h02m`, `3m05s`, `12s`.
pub fn duration(d: Duration) -> String {
    let s = d.as_secs();
    if s >= 86_400 {
        format!("{}d{:02}h", s / 86_400, (s % 86_400) / 3600)
    } else if s >= 3600 {
        format!("{}h{:02}m", s / 3600, (s % 3600) / 60)
    } else if s >= 60 {
        format!("{}m{:02}s", s / 60, s % 60)
    } else {
        format!("{s}s")
    }
}

/// `YYYY-MM-DD HH:MM` (UTC) of an RFC 3339 time, or the text as given.
pub fn datetime(rfc3339: &str) -> String {
    if rfc3339.len() >= 16 && rfc3339.as_bytes().get(10) == Some(&b'T') {
        format!("{} {}", &rfc3339[..10], &rfc3339[11..16])
    } else {
        rfc3339.to_string()
    }
}

/// `MM-DD HH:MM` (UTC), for narrow columns.
pub fn short_datetime(rfc3339: &str) -> String {
    let long = datetime(rfc3339);
    if long.len() == 16 {
        long[5..].to_string()
    } else {
        long
    }
}

/// Time from `from` (RFC 3339) to `to`, if `from` parses.
pub fn since(from: Option<&str>, to: SystemTime) -> Option<Duration> {
    let t = parse_rfc3339(from?).ok()?;
    Some(to.duration_since(t).unwrap_or(Duration::ZERO))
}

/// A number with `digits` decimals, or `–` when absent or not finite.
pub fn num(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(v) if v.is_finite() => format!("{v:.digits$}"),
        _ => "–".to_string(),
    }
}

/// A compact number for chart axes: up to 4 significant figures
/// ([`crate::export::tables::compact_number`], the tables' cells).
pub fn axis(x: f64) -> String {
    crate::export::tables::compact_number(x)
}

/// A text progress bar `█████░░░░░` of `width` cells.
pub fn bar(fraction: f64, width: usize) -> String {
    let f = fraction.clamp(0.0, 1.0);
    let full = (f * width as f64).round() as usize;
    let mut s = "█".repeat(full.min(width));
    s.push_str(&"░".repeat(width - full.min(width)));
    s
}

/// `text` cut to `width` characters with an ellipsis.
pub fn truncate(text: &str, width: usize) -> String {
    let n = text.chars().count();
    if n <= width {
        return text.to_string();
    }
    if width == 0 {
        return String::new();
    }
    let mut s: String = text.chars().take(width - 1).collect();
    s.push('…');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats() {
        assert_eq!(duration(Duration::from_secs(3725)), "1h02m");
        assert_eq!(duration(Duration::from_secs(185)), "3m05s");
        assert_eq!(datetime("2026-01-02T03:04:05Z"), "2026-01-02 03:04");
        assert_eq!(short_datetime("2026-01-02T03:04:05Z"), "01-02 03:04");
        assert_eq!(num(None, 2), "–");
        assert_eq!(num(Some(1.234), 1), "1.2");
        assert_eq!(bar(0.5, 4), "██░░");
        assert_eq!(truncate("abcdef", 4), "abc…");
        assert_eq!(axis(12.345), "12.3");
    }
}
