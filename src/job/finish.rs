//! The end of a job, recorded in its session: `finished` with the results
//! written first, `cancelled` (a signal; finished units kept for
//! `--resume`) or `failed` with the reason.

use super::control::cancelled;
use super::error::{JobError, Result};
use crate::preset::provenance::Provenance;
use crate::session::{names, Session, Status};
use crate::study::results::StudyResults;
use crate::study::run::StudyError;
use crate::study::spec::StudySpec;

/// Ends the run's provenance `record` now, writes the results document
/// with it, then marks the session finished.
pub fn finished(
    session: &Session,
    results: &mut StudyResults,
    record: &Provenance,
    message: Option<String>,
) -> Result<()> {
    let record = super::record::ended(session, record)?;
    results.provenance = Some(record.to_value());
    session.write_result(names::RESULTS, results)?;
    session.mark_ended(Status::Finished, message)?;
    Ok(())
}

/// Records why an optimisation stopped early (cancelled or failed) and
/// says how to go on.
pub fn study_stopped(session: &Session, study: &str, e: StudyError) -> JobError {
    match e {
        StudyError::Cancelled => {
            if let Err(e) =
                session.mark_ended(Status::Cancelled, Some("cancelled by signal".into()))
            {
                return e.into();
            }
            JobError::Cancelled {
                study: study.to_string(),
                session: session.path().to_path_buf(),
            }
        }
        e => {
            let _ = session.mark_ended(Status::Failed, Some(e.to_string()));
            JobError::Study(e)
        }
    }
}

/// Records that a scan or wake stopped with `e`: `cancelled` when a signal
/// asked for it, else `failed`; returns `e`.
pub fn stopped(session: &Session, e: JobError) -> JobError {
    let status = if cancelled() {
        Status::Cancelled
    } else {
        Status::Failed
    };
    let _ = session.mark_ended(status, Some(e.to_string()));
    e
}

/// The settings a results document of a scan or a wake study without an
/// optimisation carries for readers that need one: the defaults of
/// `min-power-cruise` under the study's own name, description, thesis
/// section and bird. (The study's real settings are in the document's
/// `summary.scan` or `wake`.)
pub fn placeholder_settings(
    name: &str,
    description: &str,
    thesis: &str,
    bird: &str,
) -> Result<StudySpec> {
    let mut settings = crate::preset::study::load("min-power-cruise")?;
    settings.name = name.to_string();
    settings.description = description.to_string();
    settings.thesis = thesis.to_string();
    settings.bird = bird.to_string();
    Ok(settings)
}
