//! Command-line errors and their exit codes (docs/formats.md#exit-codes: 2 for bad input and
//! a missing session, 1 otherwise). This is the one place the typed errors
//! of the floors below — `session`, `study`, `preset`, `export`, `job` — are
//! mapped to exit codes: `study` and `preset` errors by whose fault they
//! say they are ([`ErrorKind`]), the others variant by variant (every match
//! names each variant, so a new variant needs a decision here).

use std::fmt;

use crate::export::ExportError;
use crate::job::merge::MergeError;
use crate::job::JobError;
use crate::preset::BuildError;
use crate::preset::PresetError;
use crate::session::output::OutputError;
use crate::session::SessionError;
use crate::study::error::ErrorKind;

/// Exit code of success (also of a command whose reader closed its output).
pub const SUCCESS: i32 = 0;
/// Exit code of bad input (and a session that is not there).
pub const BAD_INPUT: i32 = 2;
/// Exit code of every other failure.
pub const FAILURE: i32 = 1;

/// An error that ends a command.
#[derive(Debug)]
pub enum CliError {
    /// A flag of the command line itself is wrong: exit code 2.
    BadInput(String),
    /// Anything else went wrong in the command line itself: exit code 1.
    Failure(String),
    /// A session could not be found, created, read or written.
    Session(SessionError),
    /// A session the user named could not be opened: exit code 2.
    NamedSession(SessionError),
    /// A preset does not load.
    Preset(PresetError),
    /// An export does not fit the session, or could not be formatted.
    Export(ExportError),
    /// A job could not be planned or did not finish.
    Job(JobError),
    /// An output could not be written (the path refused: exit code 2; the
    /// write failed: 1; standard output closed by its reader: 0, quietly).
    Output(OutputError),
}

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::BadInput(_) | CliError::NamedSession(_) => BAD_INPUT,
            CliError::Failure(_) => FAILURE,
            CliError::Session(e) => session_code(e),
            CliError::Preset(e) => preset_code(e),
            CliError::Export(e) => export_code(e),
            CliError::Job(e) => job_code(e),
            CliError::Output(e) if e.is_closed_pipe() => SUCCESS,
            CliError::Output(e) if e.is_bad_input() => BAD_INPUT,
            CliError::Output(_) => FAILURE,
        }
    }

    /// True when standard output was closed by its reader (`… | head`):
    /// the command ends with success and says nothing.
    pub fn is_closed_pipe(&self) -> bool {
        matches!(self, CliError::Output(e) if e.is_closed_pipe())
    }
}

fn session_code(e: &SessionError) -> i32 {
    match e {
        SessionError::NotFound { .. }
        | SessionError::Ambiguous { .. }
        | SessionError::AlreadyExists { .. }
        | SessionError::InvalidName { .. }
        | SessionError::NotASession { .. }
        | SessionError::Busy { .. } => BAD_INPUT,
        _ => FAILURE,
    }
}

/// The exit code of whose fault an error of `study` or `preset` is.
fn kind_code(kind: ErrorKind) -> i32 {
    match kind {
        ErrorKind::BadInput => BAD_INPUT,
        ErrorKind::Cancelled | ErrorKind::Failure => FAILURE,
    }
}

fn preset_code(e: &PresetError) -> i32 {
    kind_code(e.kind())
}

fn build_code(e: &BuildError) -> i32 {
    kind_code(e.kind())
}

fn export_code(e: &ExportError) -> i32 {
    match e {
        ExportError::Csv(_)
        | ExportError::Json(_)
        | ExportError::StoredHistories(_)
        | ExportError::Draw(_)
        | ExportError::Cancelled => FAILURE,
        ExportError::Unsupported(_)
        | ExportError::Instants { .. }
        | ExportError::Dpi { .. }
        | ExportError::NoSolution
        | ExportError::Solution(_)
        | ExportError::NoStoredHistories { .. }
        | ExportError::WakeCaseNumber(_)
        | ExportError::NoWakeCase { .. }
        | ExportError::Format { .. }
        | ExportError::Figure { .. }
        | ExportError::NoWakeSeries { .. }
        | ExportError::CollectionPath { .. }
        | ExportError::NoSuchTable { .. } => BAD_INPUT,
    }
}

fn merge_code(e: &MergeError) -> i32 {
    match e {
        MergeError::Unreadable { .. } => FAILURE,
        MergeError::NotAShard { .. }
        | MergeError::Running { .. }
        | MergeError::DifferentRuns { .. }
        | MergeError::Version { .. }
        | MergeError::StudyChanged { .. }
        | MergeError::ForeignUnit { .. }
        | MergeError::UnitsDiffer { .. }
        | MergeError::Missing { .. } => BAD_INPUT,
    }
}

fn job_code(e: &JobError) -> i32 {
    match e {
        JobError::Build(e) => build_code(e),
        JobError::Preset(e) => preset_code(e),
        JobError::Session(e) => session_code(e),
        JobError::Merge(e) => merge_code(e),
        JobError::Study(e) | JobError::Scan(e) => kind_code(e.kind()),
        JobError::Named(_)
        | JobError::OutOfRange { .. }
        | JobError::ResumeNeedsSession
        | JobError::ResumeTakesSettings
        | JobError::ResumeOtherStudy { .. }
        | JobError::ResumePartialMerge { .. }
        | JobError::StillRunning { .. }
        | JobError::Shard(_)
        | JobError::NotShardable { .. }
        | JobError::ShardOfNonOptimisation { .. }
        | JobError::ShardUnitsChanged { .. }
        | JobError::FromWithoutResults { .. }
        | JobError::UnknownSolution { .. }
        | JobError::NothingToRerun
        | JobError::NoRecord { .. }
        | JobError::TooBig { .. }
        | JobError::Slurm(_) => BAD_INPUT,
        JobError::WorkerWithoutSession
        | JobError::Wake(_)
        | JobError::Cancelled { .. }
        | JobError::Histories(_)
        | JobError::NoWakeSolution
        | JobError::WorkerGone { .. }
        | JobError::System(_) => FAILURE,
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::BadInput(m) | CliError::Failure(m) => f.write_str(m),
            CliError::Session(e) | CliError::NamedSession(e) => e.fmt(f),
            CliError::Preset(e) => e.fmt(f),
            CliError::Export(e) => e.fmt(f),
            CliError::Job(e) => e.fmt(f),
            CliError::Output(e) => e.fmt(f),
        }
    }
}

impl From<PresetError> for CliError {
    fn from(e: PresetError) -> Self {
        CliError::Preset(e)
    }
}

impl From<SessionError> for CliError {
    fn from(e: SessionError) -> Self {
        CliError::Session(e)
    }
}

impl From<ExportError> for CliError {
    fn from(e: ExportError) -> Self {
        CliError::Export(e)
    }
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        CliError::Output(e)
    }
}

impl From<JobError> for CliError {
    fn from(e: JobError) -> Self {
        CliError::Job(e)
    }
}

/// Result of a command.
pub type CliResult<T = ()> = Result<T, CliError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_session_is_bad_input_and_a_cancelled_run_a_failure() {
        let missing = SessionError::NotFound {
            query: "x".into(),
            root: "/s".into(),
            candidates: Vec::new(),
        };
        assert_eq!(CliError::from(missing).exit_code(), BAD_INPUT);
        let cancelled = JobError::Cancelled {
            study: "s".into(),
            session: "/s/x".into(),
        };
        assert_eq!(CliError::from(cancelled).exit_code(), FAILURE);
        let threads = JobError::OutOfRange {
            flag: "--threads",
            value: 0,
            lower: 1,
            upper: 1024,
        };
        let e = CliError::from(threads);
        assert_eq!(e.exit_code(), BAD_INPUT);
        assert_eq!(
            e.to_string(),
            "--threads 0 is out of range (allowed: 1 ≤ --threads ≤ 1024)"
        );
    }
}
