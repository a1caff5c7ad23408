//! An optimisation study into its session: the multi-start search at
//! every point (checkpointed), refinement, families, envelopes; then the
//! results document and the time histories of every solution.

use super::control::{install_cancel_handlers, with_run_control, Observer};
use super::error::Result;
use super::finish::{finished, stopped, study_stopped};
use super::record;
use crate::preset::provenance::Inputs;
use crate::session::Session;
use crate::study::results::StudyResults;
use crate::study::run::{run_study, StudyError};
use crate::study::spec::StudySpec;

/// Runs `spec` in `session` on `threads` workers with the birds of
/// `inputs`: the results (with the session's id) or why the study
/// stopped, as the study reports it.
pub fn optimise(
    session: &Session,
    spec: &StudySpec,
    inputs: &Inputs,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<std::result::Result<StudyResults, StudyError>> {
    let resolve = |bird: &str| inputs.bird(bird);
    let outcome = with_run_control(session, inputs, &spec.name, threads, observer, |control| {
        run_study(spec, &resolve, control)
    })?;
    let Ok(mut results) = outcome else {
        return Ok(outcome);
    };
    results.session = session.id().to_string();
    Ok(Ok(results))
}

/// Runs the optimisation study `spec` of `inputs` in `session` to its end.
pub fn execute(
    session: &Session,
    spec: &StudySpec,
    inputs: &Inputs,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<StudyResults> {
    install_cancel_handlers();
    let record = record::started(session, inputs, threads)?;
    let outcome = optimise(session, spec, inputs, threads, observer);
    match outcome.map_err(|e| stopped(session, e))? {
        Ok(mut results) => {
            let resolve = |bird: &str| inputs.bird(bird);
            finished(session, &mut results, &record, None, Some(&resolve))?;
            Ok(results)
        }
        Err(e) => Err(study_stopped(session, &spec.name, e)),
    }
}
