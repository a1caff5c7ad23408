//! A scan into its session: evaluations at fixed kinematics, its tables and
//! summary in a results document (a scan has no points).

use super::control::{install_cancel_handlers, CANCEL, HEARTBEAT};
use super::error::{JobError, Result};
use super::finish::{finished, placeholder_settings, stopped};
use crate::session::Session;
use crate::study::results::{StudyResults, RESULTS_SCHEMA_VERSION};
use crate::study::scan::{run_scan, ScanSpec};

/// Runs the scan `spec` in `session` to its end.
pub fn execute(session: &Session, spec: &ScanSpec) -> Result<StudyResults> {
    install_cancel_handlers();
    let bird = crate::preset::bird::load(&spec.bird)?;
    session.mark_started()?;
    let writer = std::sync::Arc::new(session.progress_writer(0, "scan"));
    let heartbeat = writer.start_heartbeat(HEARTBEAT);
    let progress = |done: usize, total: usize| {
        let _ = writer.set_total(total as u64);
        let _ = writer.set_done(done as u64);
    };
    let out = run_scan(spec, &bird, &CANCEL, &progress);
    heartbeat.stop();
    let out = match out {
        Ok(out) => out,
        Err(e) => return Err(stopped(session, JobError::Scan(e))),
    };
    let _ = writer.flush();
    let results = StudyResults {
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
    };
    finished(session, &results, None)?;
    Ok(results)
}
