//! Export formats (CSV, JSON; VTK for wakes and wingbeat pictures): pure functions from results to
//! bytes, shared by `wingbeat export` and the TUI.

pub mod history;
pub mod solutions;
pub mod vtk;
pub mod wingbeat;

/// An export that could not be produced.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// CSV formatting failed.
    #[error("cannot format CSV: {0}")]
    Csv(String),
}

impl From<csv::Error> for ExportError {
    fn from(e: csv::Error) -> Self {
        ExportError::Csv(e.to_string())
    }
}
