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

/// Write `bytes` to `path` through a temporary file in the same directory and
/// a rename, so the file is either the old one or the whole new one.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> CliResult {
    crate::session::write_atomic(path, bytes)
        .map_err(|e| CliError::Failure(format!("cannot write {}: {e}", path.display())))
}

/// Format a float for tables: fixed decimals, `—` for non-finite values.
pub fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".to_string()
    }
}
