//! `wingbeat run`'s request resolved once into a [`Plan`] — the session
//! (created, or the one to resume or work on), the study built from its
//! preset and overrides, and what to do with them — then one dispatch
//! ([`Plan::execute`]) to the kind of job the session holds.

use std::path::Path;

use super::control::{check_threads, Observer};
use super::cost::{self, MemoryLimit};
use super::error::{JobError, Result};
use super::launch::{detach, Detached};
use super::record::{self, Origin};
use super::shard::{self, ShardDone};
use super::{optimise, scan, wake};
use crate::preset::provenance::{Inputs, Provenance};
use crate::session::{self, Manifest, NewSession, Session, Status};
use crate::study::results::StudyResults;
use crate::study::AnyStudy;

/// What `wingbeat run` is asked for, before anything is resolved.
#[derive(Debug, Clone, Default)]
pub struct RunRequest {
    /// Study preset name or study file.
    pub study: String,
    /// `--bird`.
    pub bird: Option<String>,
    /// `--set KEY=VALUE`, in order.
    pub sets: Vec<String>,
    /// `--session`: the directory of a new session, or the session to
    /// resume or work on (path or id).
    pub session: Option<String>,
    /// Worker threads (default: all cores).
    pub threads: Option<usize>,
    /// Start a detached worker and return.
    pub detach: bool,
    /// Finish the interrupted session `session`.
    pub resume: bool,
    /// Wake studies: take the wingbeat from this session.
    pub from: Option<String>,
    /// Wake studies with `from`: the solution id.
    pub solution: Option<String>,
    /// `--shard I/N`.
    pub shard: Option<String>,
    /// This process is the detached worker of `session`.
    pub worker: bool,
}

/// A resolved run: what [`Plan::execute`] does.
#[derive(Debug)]
pub struct Plan {
    /// The session the job runs in.
    pub session: Session,
    /// The study, built from the preset and the overrides.
    pub study: AnyStudy,
    /// What the run records and runs from: the resolved study and every
    /// bird (docs/formats.md#provenance). A resumed session and a detached
    /// worker take them from the session's record, not the files again.
    pub inputs: Inputs,
    /// What to do.
    pub action: Action,
    /// A big run's estimated work and memory, announced when it starts.
    pub estimate: Option<String>,
    threads: Option<usize>,
    request_study: String,
}

/// What a plan does with its session.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Run the job here.
    Run,
    /// Start a detached worker on the session (resuming it if asked).
    Detach {
        /// The worker resumes the session.
        resume: bool,
    },
    /// Nothing: the session asked to resume has finished already.
    AlreadyFinished,
}

/// What a job ended with.
#[derive(Debug)]
pub enum Outcome {
    /// The study's results, written to the session.
    Results(Box<StudyResults>),
    /// A shard's units are computed (a shard has no results of its own).
    Shard(ShardDone),
    /// A worker runs the job.
    Detached(Detached),
    /// The session had finished already; a shard has no results to show.
    AlreadyFinished {
        /// The session.
        session: Session,
        /// Whether it is a shard.
        shard: bool,
    },
}

/// An existing session, its manifest, and the study and inputs it records.
fn reopen(root: &Path, which: &str) -> Result<(Session, Manifest, AnyStudy, Inputs)> {
    let session = Session::open(root, which)?;
    let manifest = session.manifest()?;
    let (study, inputs) = recorded_inputs(&manifest)?;
    Ok((session, manifest, study, inputs))
}

/// The study and inputs `manifest` records; for a session written before
/// the record existed, rebuilt from its presets and overrides now.
pub fn recorded_inputs(manifest: &Manifest) -> Result<(AnyStudy, Inputs)> {
    let recorded = Provenance::of_manifest(manifest).map(|p| p.inputs);
    if let Some((study, inputs)) = recorded.and_then(|i| Some((i.study()?, i))) {
        return Ok((study, inputs));
    }
    let (study, overrides) =
        crate::preset::any::build(&manifest.study, None, &manifest.set_args())?;
    let inputs = Inputs::resolve(&manifest.study, &overrides, &study)?;
    Ok((study, inputs))
}

impl RunRequest {
    /// Resolves the request: checks every argument and creates, opens or
    /// refuses the session. Nothing has run yet.
    pub fn plan(&self) -> Result<Plan> {
        check_threads(self.threads)?;
        let root = session::sessions_root()?;
        let mut estimate = None;
        let (session, (study, inputs), action) = if self.resume {
            self.plan_resume(&root)?
        } else if self.worker {
            let which = self
                .session
                .as_deref()
                .ok_or(JobError::WorkerWithoutSession)?;
            let (session, _, study, inputs) = reopen(&root, which)?;
            (session, (study, inputs), Action::Run)
        } else {
            let (session, study, big) = self.create(&root)?;
            estimate = big;
            (session, study, self.run_or_detach())
        };
        Ok(Plan {
            session,
            study,
            inputs,
            action,
            estimate,
            threads: self.threads,
            request_study: self.study.clone(),
        })
    }

    fn run_or_detach(&self) -> Action {
        if self.detach && !self.worker {
            Action::Detach {
                resume: self.resume,
            }
        } else {
            Action::Run
        }
    }

    /// `--resume`: the session to finish, refused when it cannot be.
    fn plan_resume(&self, root: &Path) -> Result<(Session, (AnyStudy, Inputs), Action)> {
        let which = self
            .session
            .as_deref()
            .ok_or(JobError::ResumeNeedsSession)?;
        let (session, manifest, study, inputs) = reopen(root, which)?;
        let study = (study, inputs);
        if !self.sets.is_empty() || self.bird.is_some() || self.shard.is_some() {
            return Err(JobError::ResumeTakesSettings);
        }
        if !self.worker && ![&manifest.study, &study.1.study].contains(&&self.study) {
            return Err(JobError::ResumeOtherStudy {
                session: session.id().to_string(),
                recorded: manifest.study.clone(),
                asked: self.study.clone(),
            });
        }
        if manifest.partial {
            return Err(JobError::ResumePartialMerge {
                session: session.id().to_string(),
                missing: manifest.missing_units.len(),
            });
        }
        if manifest.status == Status::Finished {
            return Ok((session, study, Action::AlreadyFinished));
        }
        if !self.worker && session.is_live()? {
            return Err(JobError::StillRunning {
                session: session.id().to_string(),
                pid: manifest.pid.unwrap_or(0),
            });
        }
        Ok((session, study, self.run_or_detach()))
    }

    /// A new session for the study built from the preset and overrides,
    /// its inputs recorded in the manifest.
    /// Also the estimate of a big run, to announce ([`cost::check`]).
    fn create(&self, root: &Path) -> Result<(Session, (AnyStudy, Inputs), Option<String>)> {
        let mut sets = self.sets.clone();
        if let Some(from) = &self.from {
            // A bad --from or --solution is refused before a session exists.
            check_from(root, from, self.solution.as_deref())?;
            sets.push(format!("from={from}"));
        }
        if let Some(id) = &self.solution {
            sets.push(format!("solution={id}"));
        }
        let (study, overrides) =
            crate::preset::any::build(&self.study, self.bird.as_deref(), &sets)?;
        // Every bird recorded now (a bad bird is a bad-input error before
        // any session exists); the run flies these records.
        let inputs = Inputs::resolve(&self.study, &overrides, &study)?;
        // Refused before a session exists when it cannot fit in memory.
        let estimate = cost::check(&study, &inputs, MemoryLimit::of_machine().as_ref())?;
        let (shard, units) = match &self.shard {
            Some(text) => {
                let (shard, units) = shard::plan(&study, text)?;
                (Some(shard), units)
            }
            None => (None, Vec::new()),
        };
        let new = NewSession {
            overrides,
            shard,
            units,
            ..NewSession::new(study.name().to_string(), study.bird().to_string())
        };
        let session = match &self.session {
            Some(dir) => Session::create_in(Path::new(dir), &new),
            None => Session::create(root, &new),
        }?;
        record::created(&session, &inputs, self.threads, Origin::default())?;
        Ok((session, (study, inputs), estimate))
    }
}

/// `--from` names a session with results, and `--solution` one of them.
fn check_from(root: &Path, from: &str, solution: Option<&str>) -> Result<()> {
    let other = Session::open(root, from).map_err(JobError::Named)?;
    let results: Option<StudyResults> = other
        .read_result_opt(session::names::RESULTS)
        .map_err(|_| JobError::FromWithoutResults { from: from.into() })?;
    let results = results.ok_or_else(|| JobError::FromWithoutResults { from: from.into() })?;
    match solution {
        Some(id) if results.solution(id).is_none() => {
            Err(JobError::UnknownSolution { id: id.to_string() })
        }
        _ => Ok(()),
    }
}

impl Plan {
    /// Runs the study of `inputs` in `session` (which records them), as
    /// `wingbeat rerun` does.
    pub fn run_in(session: Session, inputs: Inputs, threads: Option<usize>) -> Result<Plan> {
        check_threads(threads)?;
        let study = inputs.study().ok_or(JobError::NothingToRerun)?;
        Ok(Plan {
            session,
            request_study: inputs.study.clone(),
            study,
            inputs,
            action: Action::Run,
            estimate: None,
            threads,
        })
    }

    /// Carries out the plan: the one dispatch to the kind of job.
    pub fn execute(self, observer: &dyn Observer) -> Result<Outcome> {
        let (session, threads) = (&self.session, self.threads);
        if let Some(estimate) = &self.estimate {
            observer.note(estimate);
        }
        match self.action {
            Action::AlreadyFinished => {
                let shard = session.manifest()?.shard.is_some();
                return Ok(Outcome::AlreadyFinished {
                    session: self.session,
                    shard,
                });
            }
            Action::Detach { resume } => {
                return Ok(Outcome::Detached(detach(
                    session,
                    &self.request_study,
                    resume,
                    threads,
                )?));
            }
            Action::Run => {}
        }
        // The one worker of this session from here to the end of the job
        // (a second `--resume` started at the same time is refused), and
        // what dead writers left half-written is swept away.
        let _worker = session.lock_worker()?;
        session.sweep_temp_files()?;
        if session.manifest()?.status == Status::Finished {
            // Another worker finished it between our plan and our lock.
            let shard = session.manifest()?.shard.is_some();
            return Ok(Outcome::AlreadyFinished {
                session: self.session,
                shard,
            });
        }
        if let Some(s) = session.manifest()?.shard {
            return Ok(Outcome::Shard(shard::execute(
                session,
                &self.study,
                &self.inputs,
                s,
                threads,
                observer,
            )?));
        }
        let results = match &self.study {
            AnyStudy::Optimise(spec) => {
                optimise::execute(session, spec, &self.inputs, threads, observer)?
            }
            AnyStudy::Wake(spec) => wake::execute(session, spec, &self.inputs, threads, observer)?,
            AnyStudy::Scan(spec) => scan::execute(session, spec, &self.inputs, threads)?,
        };
        Ok(Outcome::Results(Box::new(results)))
    }
}

/// Runs `request` to its end: [`RunRequest::plan`], then [`Plan::execute`].
pub fn run(request: &RunRequest, observer: &dyn Observer) -> Result<Outcome> {
    request.plan()?.execute(observer)
}
