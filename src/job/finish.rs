//! The end of a job, recorded in its session: `finished` with the results
//! written first, `cancelled` (a signal; finished units kept for
//! `--resume`) or `failed` with the reason.

use super::control::cancelled;
use super::error::{JobError, Result};
use crate::preset::provenance::Provenance;
use crate::session::{names, Session, Status};
use crate::study::results::StudyResults;
use crate::study::run::{BirdResolver, StudyError};
use crate::study::spec::StudySpec;

/// Ends the run's provenance `record` now, writes the results document
/// with it, then — for a study with solutions, whose birds `histories`
/// resolves — the time histories of every solution, and only then marks
/// the session finished. The results go first so that a full disk loses
/// none of them; any failure marks the session `failed` with the reason
/// (`--resume` finishes it from the checkpoints once there is room).
pub fn finished(
    session: &Session,
    results: &mut StudyResults,
    record: &Provenance,
    message: Option<String>,
    histories: Option<BirdResolver>,
) -> Result<()> {
    let finish = || -> Result<()> {
        let record = super::record::ended(session, record)?;
        results.provenance = Some(record.to_value());
        session.write_result(names::RESULTS, results)?;
        if let Some(resolve) = histories {
            super::histories::write_all(session, results, resolve)?;
        }
        session.mark_ended(Status::Finished, message)?;
        Ok(())
    };
    finish().map_err(|e| stopped(session, e))
}

/// Records why an optimisation stopped early (cancelled or failed) and
/// says how to go on.
pub fn study_stopped(session: &Session, study: &str, e: StudyError) -> JobError {
    match e {
        StudyError::Cancelled => {
            if let Err(e) = session.mark_ended(Status::Cancelled, Some(CANCELLED_BY_SIGNAL.into()))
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
    let (status, message) = if cancelled() || matches!(e, JobError::Cancelled { .. }) {
        (Status::Cancelled, CANCELLED_BY_SIGNAL.to_string())
    } else {
        (Status::Failed, e.to_string())
    };
    let _ = session.mark_ended(status, Some(message));
    e
}

/// The manifest's message of a run a signal stopped.
pub const CANCELLED_BY_SIGNAL: &str = "cancelled by signal";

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
