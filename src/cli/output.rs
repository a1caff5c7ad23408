//! What the commands print and write: text and JSON documents on standard
//! output, messages on standard error, and the files the user names, all
//! through the one output writer ([`crate::session::output`]: `-` is
//! standard output, existing files need `--force`, links are followed,
//! devices and FIFOs written through). A closed pipe on standard output
//! (`wingbeat … | head`) ends the command quietly with success
//! ([`CliError::exit_code`](super::CliError::exit_code)).

use std::io::Write;
use std::path::Path;

use super::error::{CliError, CliResult};
use crate::session::output::{self as writer, Output};

/// Print `text` on standard output (no newline added).
pub fn print_text(text: &str) -> CliResult {
    Ok(writer::write_stdout(text.as_bytes())?)
}

/// Print one line on standard output; `outln!` formats into it.
pub fn print_line(text: &str) -> CliResult {
    print_text(&format!("{text}\n"))
}

/// A message on standard error. A closed or full standard error loses the
/// message, never the command.
pub fn note(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// Print one JSON document on stdout.
pub fn print_json(value: &serde_json::Value) -> CliResult {
    let mut bytes = serde_json::to_vec_pretty(value)
        .map_err(|e| CliError::Failure(format!("cannot serialise JSON: {e}")))?;
    bytes.push(b'\n');
    Ok(writer::write_stdout(&bytes)?)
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

/// Write `bytes` to the output the user named (`-` is standard output);
/// an existing regular file is overwritten only with `force`.
pub fn write_user_output(path: &Path, bytes: &[u8], force: bool) -> CliResult {
    Ok(writer::write_output(&Output::from_arg(path), bytes, force)?)
}

/// Refuse, before any work, an output [`write_user_output`] would refuse.
pub fn check_user_output(path: &Path, force: bool) -> CliResult {
    Ok(writer::check_output(&Output::from_arg(path), force)?)
}

/// Tell where an output went: its path on standard output (what scripts
/// read), or nothing when the output itself went to standard output.
pub fn report_written(path: &Path) -> CliResult {
    match Output::from_arg(path) {
        Output::Stdout => Ok(()),
        Output::Path(p) => print_line(&p.display().to_string()),
    }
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
