//! The results of `wingbeat run` and `wingbeat show` as text: what the
//! workbench's tables view shows. A scan or a wake study prints every one
//! of its tables (aligned, units in the column names, wrapped to the
//! terminal's width, or [`PIPE_WIDTH`] columns when standard output is no
//! terminal); every study prints the summary's ✓/✗ statements. The cells,
//! the wrapping and the statements are [`crate::export::tables`]'s, the
//! ones the workbench draws.

use std::io::IsTerminal;

use crate::export::tables::{statements, table_text};
use crate::study::results::StudyResults;

/// Width of the text when standard output is not a terminal.
pub const PIPE_WIDTH: usize = 100;

/// The terminal's width when standard output is one, else [`PIPE_WIDTH`].
pub fn output_width() -> usize {
    if std::io::stdout().is_terminal() {
        if let Ok((columns, _)) = crossterm::terminal::size() {
            if columns >= 20 {
                return columns as usize;
            }
        }
    }
    PIPE_WIDTH
}

/// The summary's checked statements, one per line: `✓ claim — result`.
pub fn statements_text(r: &StudyResults) -> String {
    let list = statements(r);
    if list.is_empty() {
        return String::new();
    }
    let mut out = String::from("\nchecked statements\n");
    for s in list {
        out.push_str(&format!("  {} {} — {}\n", s.mark(), s.claim, s.result));
    }
    out
}

/// Every table of the results, each after a blank line, `width` wide.
pub fn tables_text(r: &StudyResults, width: usize) -> String {
    r.tables
        .iter()
        .map(|t| format!("\n{}", table_text(t, width)))
        .collect()
}
