//! The provenance record of a job in its session
//! (docs/formats.md#provenance): written into the manifest when the
//! session is created (the inputs), completed when the run starts (threads,
//! host, start) and when it finishes (end; the same record goes into the
//! results document).

use super::error::{JobError, Result};
use crate::preset::provenance::{Inputs, Provenance, RunInfo};
use crate::session::{now_rfc3339, Session};

/// How a session came to be, beyond its inputs.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Origin {
    /// `wingbeat rerun`: the session repeated (its id).
    pub rerun_of: Option<String>,
    /// `wingbeat merge`: the shard sessions (paths).
    pub merged_from: Vec<String>,
}

/// The worker threads a run with `threads` gets (rayon's default: every core).
pub fn effective_threads(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(rayon::current_num_threads)
}

/// Records `inputs` in the new `session`'s manifest, before its run starts.
pub fn created(
    session: &Session,
    inputs: &Inputs,
    threads: Option<usize>,
    origin: Origin,
) -> Result<()> {
    let record = Provenance::new(
        inputs.clone(),
        RunInfo {
            session: Some(session.id().to_string()),
            threads: effective_threads(threads),
            host: None,
            started: None,
            finished: None,
            rerun_of: origin.rerun_of,
            merged_from: origin.merged_from,
        },
    );
    write(session, &record)
}

/// Marks `session` started by this process and returns its record: the
/// inputs run by this program now, on `threads`, here; how the session came
/// to be as its manifest recorded it.
pub fn started(session: &Session, inputs: &Inputs, threads: Option<usize>) -> Result<Provenance> {
    let manifest = session.mark_started()?;
    let origin = Provenance::of_manifest(&manifest).map(|p| p.run);
    let record = Provenance::new(
        inputs.clone(),
        RunInfo {
            session: Some(session.id().to_string()),
            threads: effective_threads(threads),
            host: manifest.host.clone(),
            started: manifest.started.clone(),
            finished: None,
            rerun_of: origin.as_ref().and_then(|r| r.rerun_of.clone()),
            merged_from: origin.map(|r| r.merged_from).unwrap_or_default(),
        },
    );
    write(session, &record)?;
    Ok(record)
}

/// `record` with the run ended now, written into the manifest.
pub fn ended(session: &Session, record: &Provenance) -> Result<Provenance> {
    let mut record = record.clone();
    record.run.finished = Some(now_rfc3339());
    write(session, &record)?;
    Ok(record)
}

fn write(session: &Session, record: &Provenance) -> Result<()> {
    let value = record.to_value();
    session
        .update_manifest(|m| m.provenance = Some(value))
        .map(|_| ())
        .map_err(JobError::from)
}
