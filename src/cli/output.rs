//! Writing results: JSON documents on stdout, files written atomically.

use std::io::Write;
use std::path::Path;

use super::error::{CliError, CliResult};

/// Print one JSON document on stdout.
pub fn print_json(value: &serde_json::Value) -> CliResult {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, value)
        .map_err(|e| CliError::Failure(format!("cannot write JSON to stdout: {e}")))?;
    writeln!(out).map_err(|e| CliError::Failure(format!("cannot write to stdout: {e}")))
}

/// Print one document (any serialisable value) as JSON on stdout.
pub fn print_document(document: &impl serde::Serialize) -> CliResult {
    let value = serde_json::to_value(document)
        .map_err(|e| CliError::Failure(format!("cannot serialise the document: {e}")))?;
    print_json(&value)
}

/// `text` made safe for a terminal: every control character but newline
/// and tab (escape sequences a tampered session file could carry, that
/// would move the cursor, recolour or retitle the terminal) shown as `�`.
/// Everything read from disk passes through it before it is printed.
pub fn terminal_safe(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() && c != '\n' && c != '\t' {
                '\u{fffd}'
            } else {
                c
            }
        })
        .collect()
}

/// Write `bytes` to `path` through a temporary file in the same directory and
/// a rename, so the file is either the old one or the whole new one.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    crate::session::write_atomic(path, bytes)
        .map_err(|e| CliError::Failure(format!("cannot write {}: {e}", path.display())))
}

/// Format a float for tables: fixed decimals, `—` for non-finite values.
///
/// Magnitudes of 10⁹ and more are written in scientific notation, so an
/// absurd input (`--frequency 1e-300`) cannot print hundreds of digits.
pub fn fixed(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        "—".to_string()
    } else if x.abs() >= 1e9 {
        format!("{x:.decimals$e}")
    } else {
        format!("{x:.decimals$}")
    }
}

/// `x` as typed back to the user: its shortest form, or scientific
/// notation where that is shorter than 13 characters would allow
/// (`1e-300`, not three hundred zeros).
pub fn compact(x: f64) -> String {
    let plain = x.to_string();
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}
