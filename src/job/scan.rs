//! A scan into its session: evaluations at fixed kinematics, its tables and
//! summary in a results document (a scan has no points).

use super::control::{install_cancel_handlers, thread_pool, CANCEL, HEARTBEAT};
use super::error::{JobError, Result};
use super::finish::{finished, placeholder_settings, stopped};
use super::record;
use crate::preset::provenance::Inputs;
use crate::session::Session;
use crate::study::results::{StudyResults, RESULTS_SCHEMA_VERSION};
use crate::study::scan::{run_scan, ScanSpec};

/// Runs the scan `spec` of `inputs` in `session` on `threads` workers to its end.
pub fn execute(
    session: &Session,
    spec: &ScanSpec,
    inputs: &Inputs,
    threads: Option<usize>,
) -> Result<StudyResults> {
    install_cancel_handlers();
    let bird = inputs
        .bird(&spec.bird)
        .map_err(|e| JobError::Scan(e.into()))?;
    let pool = thread_pool(threads)?;
    let record = record::started(session, inputs, threads)?;
    let writer = std::sync::Arc::new(session.progress_writer(0, "scan"));
    let heartbeat = writer.start_heartbeat(HEARTBEAT);
    let progress = |done: usize, total: usize| {
        let _ = writer.set_total(total as u64);
        let _ = writer.set_done(done as u64);
    };
    let out = pool.install(|| run_scan(spec, &bird, &CANCEL, &progress));
    heartbeat.stop();
    let out = match out {
        Ok(out) => out,
        Err(e) => return Err(stopped(session, JobError::Scan(e))),
    };
    let _ = writer.flush();
    let mut results = StudyResults {
        schema_version: RESULTS_SCHEMA_VERSION,
        study: spec.name.clone(),
        bird: bird.name.clone(),
        session: session.id().to_string(),
        // A scan optimises nothing: `settings` only carries the bird for
        // readers, the scan's own settings are in `summary.scan`.
        settings: placeholder_settings(&spec.name, &spec.description, &spec.thesis, &spec.bird)?,
        points: Vec::new(),
        tables: out.tables,
        summary: serde_json::json!({ "kind": "scan", "scan": spec, "result": out.summary }),
        wake: None,
        provenance: None,
    };
    finished(session, &mut results, &record, None, None)?;
    Ok(results)
}
