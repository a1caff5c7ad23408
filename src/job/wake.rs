//! A wake study into its session: the wingbeat to simulate (from another
//! session's solution, from an optimisation run here first and checkpointed
//! like any study, or given directly), the free wake and field planes of
//! every case (`wake-N`, `field-N`, `wake-series-N`), then the tables and
//! results document.

use std::sync::Arc;

use super::control::{install_cancel_handlers, thread_pool, Observer, CANCEL, HEARTBEAT};
use super::error::{JobError, Result};
use super::finish::{finished, placeholder_settings, stopped};
use super::histories;
use super::optimise::optimise;
use super::record;
use crate::model::{Bird, FlightCondition, Kinematics};
use crate::preset::provenance::Inputs;
use crate::session::{self, names, Session};
use crate::study::replay;
use crate::study::results::{StudyResults, RESULTS_SCHEMA_VERSION};
use crate::study::run::StudyError;
use crate::study::wake_study::{wake_tables, WakeCase, WakeControl, WakeStudySpec};
use crate::wake::WakeError;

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
        let wingbeats = wingbeats(spec, source.as_ref())?;
        let cases = wake_stage(session, spec, &pool, observer, |control| {
            simulate_cases(spec, &bird, wingbeats.as_deref(), control)
        })?;
        store_cases(session, &cases)?;
        assemble(session, spec, &bird, source, &cases)
    };
    match run() {
        Ok(mut results) => {
            finished(session, &mut results, &record, None, None)?;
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
        Ok(r) => {
            // The wake's results come much later: the histories of the
            // optimisation it flies are stored now.
            let resolve = |bird: &str| inputs.bird(bird);
            histories::write_all(session, &r, &resolve)?;
            Ok(Some(r))
        }
        Err(StudyError::Cancelled) => Err(JobError::Cancelled {
            study: spec.name.clone(),
            session: session.path().to_path_buf(),
        }),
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

/// Runs the wake stage `work` in `pool` with its progress (the
/// steps of the case being simulated, stage `wake`) going to the session
/// and to `observer`, a heartbeat every [`HEARTBEAT`] meanwhile (so a long
/// wake is not taken for an interrupted one), and the cancel flag raised
/// by signals. A cancelled wake is [`JobError::Cancelled`].
fn wake_stage<R: Send>(
    session: &Session,
    spec: &WakeStudySpec,
    pool: &rayon::ThreadPool,
    observer: &dyn Observer,
    work: impl FnOnce(WakeControl) -> std::result::Result<R, WakeError> + Send,
) -> Result<R> {
    let writer = Arc::new(session.progress_writer(0, "wake"));
    let _ = writer.flush();
    let heartbeat = writer.start_heartbeat(HEARTBEAT);
    let progress = |step: usize, total: usize| {
        let _ = writer.set_total(total as u64);
        let _ = writer.set_done(step as u64);
        observer.wake_step(&spec.name, step, total);
    };
    let control = WakeControl {
        progress: &progress,
        cancel: &CANCEL,
    };
    let outcome = pool.install(|| work(control));
    heartbeat.stop();
    let _ = writer.flush();
    outcome.map_err(|e| match e {
        WakeError::Cancelled => JobError::Cancelled {
            study: spec.name.clone(),
            session: session.path().to_path_buf(),
        },
        e => JobError::Wake(e),
    })
}

/// The wingbeats of the solutions to simulate (`None`: the study's own
/// glide or kinematics), checked before the wake stage starts.
fn wingbeats(
    spec: &WakeStudySpec,
    source: Option<&StudyResults>,
) -> Result<Option<Vec<(String, Kinematics, FlightCondition)>>> {
    let Some(results) = source else {
        return Ok(None);
    };
    let ids = solution_ids(spec, results);
    if ids.is_empty() {
        return Err(JobError::NoWakeSolution);
    }
    ids.into_iter()
        .map(|id| {
            let s = results
                .solution(&id)
                .ok_or_else(|| JobError::UnknownSolution { id: id.clone() })?;
            let (k, c) = replay::kinematics_of(s, results);
            Ok((id, k, c))
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// The free wake and field planes of every case.
fn simulate_cases(
    spec: &WakeStudySpec,
    bird: &Bird,
    wingbeats: Option<&[(String, Kinematics, FlightCondition)]>,
    control: WakeControl,
) -> std::result::Result<Vec<WakeCase>, WakeError> {
    let Some(wingbeats) = wingbeats else {
        return spec.direct_cases(bird, control);
    };
    wingbeats
        .iter()
        .map(|(id, k, c)| spec.case(id.clone(), bird, k, c, &spec.settings, control))
        .collect()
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
