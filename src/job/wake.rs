//! A wake study into its session: the wingbeat to simulate (from another
//! session's solution, from an optimisation run here first and checkpointed
//! like any study, or given directly), the free wake and field planes of
//! every case (`wake-N`, `field-N`, `wake-series-N`), then the tables and
//! results document.

use super::control::{install_cancel_handlers, thread_pool, Observer};
use super::error::{JobError, Result};
use super::finish::{finished, placeholder_settings, stopped};
use super::optimise::optimise;
use super::record;
use crate::model::Bird;
use crate::preset::provenance::Inputs;
use crate::session::{self, names, Session};
use crate::study::replay;
use crate::study::results::{StudyResults, RESULTS_SCHEMA_VERSION};
use crate::study::run::StudyError;
use crate::study::wake_study::{wake_tables, WakeCase, WakeStudySpec};

/// Runs the wake study `spec` of `inputs` in `session` to its end, on
/// `threads` workers.
pub fn execute(
    session: &Session,
    spec: &WakeStudySpec,
    inputs: &Inputs,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<StudyResults> {
    install_cancel_handlers();
    let bird: Bird = inputs
        .bird(&spec.bird)
        .map_err(|e| JobError::Study(e.into()))?;
    let pool = thread_pool(threads)?;
    let record = record::started(session, inputs, threads)?;
    let run = || -> Result<StudyResults> {
        let source = source_results(session, spec, inputs, threads, observer)?;
        let cases = pool.install(|| simulate_cases(spec, &bird, source.as_ref(), observer))?;
        store_cases(session, &cases)?;
        assemble(session, spec, &bird, source, &cases)
    };
    match run() {
        Ok(mut results) => {
            finished(session, &mut results, &record, None)?;
            Ok(results)
        }
        Err(e) => Err(stopped(session, e)),
    }
}

/// The optimisation results the wake needs: another session's (`--from`),
/// or those of the optimisation run here (the recorded source study);
/// `None` for a wingbeat given directly (glide, kinematics).
fn source_results(
    session: &Session,
    spec: &WakeStudySpec,
    inputs: &Inputs,
    threads: Option<usize>,
    observer: &dyn Observer,
) -> Result<Option<StudyResults>> {
    if let Some(from) = &spec.from_session {
        let root = session::sessions_root()?;
        let other = Session::open(&root, from).map_err(JobError::Named)?;
        let results: StudyResults = other
            .read_result(names::RESULTS)
            .map_err(|_| JobError::FromWithoutResults { from: from.clone() })?;
        return Ok(Some(results));
    }
    let Some(opt) = inputs.wake_source() else {
        return Ok(None);
    };
    match optimise(session, opt, inputs, threads, observer)? {
        Ok(r) => Ok(Some(r)),
        Err(StudyError::Cancelled) => Err(JobError::WakeSourceCancelled),
        Err(e) => Err(JobError::Study(e)),
    }
}

/// The solutions whose wakes are simulated: `--solution`, else the best of
/// `--from`'s first point, else the best of every point optimised here.
fn solution_ids(spec: &WakeStudySpec, results: &StudyResults) -> Vec<String> {
    match &spec.from_solution {
        Some(id) => vec![id.clone()],
        None if spec.from_session.is_some() => {
            replay::default_solution(results).into_iter().collect()
        }
        None => results
            .points
            .iter()
            .filter_map(|p| p.global.as_ref().map(|g| g.id.clone()))
            .collect(),
    }
}

/// The free wake and field planes of every case.
fn simulate_cases(
    spec: &WakeStudySpec,
    bird: &Bird,
    source: Option<&StudyResults>,
    observer: &dyn Observer,
) -> Result<Vec<WakeCase>> {
    let progress = |step: usize, total: usize| observer.wake_step(&spec.name, step, total);
    let Some(results) = source else {
        return spec.direct_cases(bird, &progress).map_err(JobError::Wake);
    };
    let ids = solution_ids(spec, results);
    if ids.is_empty() {
        return Err(JobError::NoWakeSolution);
    }
    let mut cases = Vec::new();
    for id in ids {
        let s = results
            .solution(&id)
            .ok_or_else(|| JobError::UnknownSolution { id: id.clone() })?;
        let (k, c) = replay::kinematics_of(s, results);
        let case = spec.case(id.clone(), bird, &k, &c, &spec.settings, &progress);
        cases.push(case.map_err(JobError::Wake)?);
    }
    Ok(cases)
}

/// Stores every case's markers, field planes and wake series.
fn store_cases(session: &Session, cases: &[WakeCase]) -> Result<()> {
    for (i, c) in cases.iter().enumerate() {
        session.write_result(&names::wake_case(i), &c.wake)?;
        session.write_result(&names::field_case(i), &c.fields)?;
        session.write_result_compact(&names::wake_series(i), &c.series)?;
    }
    Ok(())
}

/// The results document: the optimisation's (its tables first, its summary
/// under `optimisation`) when it ran here, else a document of the wake alone.
fn assemble(
    session: &Session,
    spec: &WakeStudySpec,
    bird: &Bird,
    source: Option<StudyResults>,
    cases: &[WakeCase],
) -> Result<StudyResults> {
    let (mut tables, mut summary) = wake_tables(cases);
    let mut results = match source {
        Some(mut r) if spec.from_session.is_none() => {
            tables.splice(0..0, r.tables.drain(..));
            summary["optimisation"] = r.summary.clone();
            r
        }
        other => StudyResults {
            schema_version: RESULTS_SCHEMA_VERSION,
            study: spec.name.clone(),
            bird: bird.name.clone(),
            session: String::new(),
            // No optimisation here: the study's real settings are in `wake`;
            // `settings` carries the bird and defaults for readers that need one.
            settings: match other {
                Some(r) => r.settings,
                None => {
                    placeholder_settings(&spec.name, &spec.description, &spec.thesis, &spec.bird)?
                }
            },
            points: Vec::new(),
            tables: Vec::new(),
            wake: None,
            summary: serde_json::Value::Null,
            provenance: None,
        },
    };
    results.wake = Some(spec.clone());
    results.study = spec.name.clone();
    results.session = session.id().to_string();
    results.tables = tables;
    results.summary = summary;
    Ok(results)
}
