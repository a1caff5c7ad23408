//! Running an optimisation study: the multi-start search at every sweep
//! point, refinement at full resolution, families, envelopes and summary.
//!
//! Work is split into units that are checkpointed as they finish — chunks of
//! [`CHUNK`] mesh starts (`pPPP-cCCCC`), each point's
//! refinement (`pPPP-refine`) and warm starts ([`super::units`]) — so an
//! interrupted run resumes without redoing them. The study knows nothing of
//! files: the caller supplies the [`Checkpoints`].

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

pub use super::error::{BirdError, StudyError};
use super::flight::FlightProblem;
use super::multistart::{
    distinct_candidates, run_starts, start_mesh, Progress, RunOutcome, SearchSettings,
};
use super::refine::refine_run;
use super::results::{PointResult, StudyResults, RESULTS_SCHEMA_VERSION};
use super::spec::{apply_bird_overrides, PointSpec, StudySpec};
use super::summary::summarise;
use super::units::{chunk_len, refine_key, units_of, CHUNK};
pub use super::units::{search_units, Scope, SearchUnit};
use crate::model::{Bird, WingModel};

/// Feasibility of a reported solution: `|residual| ≤ 1e-5 m g` (thesis Table 3).
pub const FEASIBILITY: f64 = 1e-5;

/// The finished runs of one unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct UnitRecord {
    /// The SQP outcomes, in start order.
    pub outcomes: Vec<RunOutcome>,
}

/// Why a checkpoint could not be kept (the store's own error).
pub type CheckpointError = Box<dyn std::error::Error + Send + Sync>;

/// Where finished units are kept (a session directory, or nothing).
pub trait Checkpoints: Sync {
    /// The record of a finished unit, if any.
    fn load(&self, key: &str) -> Option<UnitRecord>;
    /// Keep the record of a finished unit.
    fn save(&self, key: &str, record: &UnitRecord) -> Result<(), CheckpointError>;
}

/// No checkpoints: everything is computed.
pub struct NoCheckpoints;

impl Checkpoints for NoCheckpoints {
    fn load(&self, _key: &str) -> Option<UnitRecord> {
        None
    }
    fn save(&self, _key: &str, _record: &UnitRecord) -> Result<(), CheckpointError> {
        Ok(())
    }
}

pub use super::progress::{ProgressUpdate, RefineProgress};

/// What the runner needs from its caller.
pub struct RunControl<'a> {
    /// Raised to stop (the run returns [`StudyError::Cancelled`]).
    pub cancel: &'a AtomicBool,
    /// Called after every start and at stage changes (from worker threads).
    pub progress: &'a (dyn Fn(ProgressUpdate) + Sync),
    /// Finished units.
    pub checkpoints: &'a dyn Checkpoints,
}

/// A sweep point ready to run: its spec and its models.
pub(super) struct PointPlan {
    pub(super) point: PointSpec,
    pub(super) search_model: WingModel,
    pub(super) final_model: WingModel,
    mesh: Vec<Vec<f64>>,
}

impl PointPlan {
    pub(super) fn problem<'a>(&'a self, model: &'a WingModel) -> FlightProblem<'a> {
        let spec = &self.point.spec;
        FlightProblem::new(
            model,
            &self.point.variables,
            spec.acceleration_ms2,
            spec.descent_deg,
            spec.cost,
            spec.model,
        )
        .with_derivatives(spec.search.derivatives)
        .with_fd_warm_start(spec.search.fd_warm_start)
    }

    /// The problem of the final refinement, at the final resolution; its
    /// derivatives are the refinement method's ([`super::refine`]), not
    /// the search's.
    fn refinement_problem(&self) -> FlightProblem<'_> {
        self.problem(&self.final_model)
    }
}

/// Resolves a bird name (`pigeon`, `mass:0.4`, a file) to its parameters:
/// how a caller injects birds into a study.
pub type BirdResolver<'a> = &'a (dyn Fn(&str) -> Result<Bird, BirdError> + Sync);

fn plan_points(
    spec: &StudySpec,
    resolve_bird: BirdResolver,
    points_per_variable: usize,
) -> Result<Vec<PointPlan>, StudyError> {
    spec.points()
        .into_iter()
        .map(|point| {
            let mut bird = resolve_bird(&point.spec.bird)?;
            apply_bird_overrides(&mut bird, &point.spec.bird_overrides);
            bird.validate().map_err(|source| BirdError::OutOfRange {
                name: point.spec.bird.clone(),
                source,
            })?;
            let model = |r| {
                WingModel::new(&bird, r)
                    .map(|m| m.with_kernel(point.spec.search.kernel))
                    .map_err(StudyError::model)
            };
            let free = point.variables.free_variables().len();
            Ok(PointPlan {
                search_model: model(point.spec.search_resolution)?,
                final_model: model(point.spec.resolution)?,
                mesh: start_mesh(free, points_per_variable),
                point,
            })
        })
        .collect()
}

/// The settings of `spec`'s multi-start search and refinement (its mesh,
/// SQP tolerances and limits, and its search methods).
pub fn search_settings(spec: &StudySpec) -> SearchSettings {
    SearchSettings::default().with_method(spec.points_per_variable, &spec.search)
}

/// Run `spec`; `resolve_bird` turns the study's bird names into parameters.
pub fn run_study(
    spec: &StudySpec,
    resolve_bird: BirdResolver,
    control: &RunControl,
) -> Result<StudyResults, StudyError> {
    run_study_in(spec, resolve_bird, control, Scope::Whole)
}

/// Run only the multi-start search of the units in `keys` (a shard): every
/// finished unit is saved through `control.checkpoints`; nothing is refined.
/// Returns the number of mesh starts these units hold.
pub fn run_search(
    spec: &StudySpec,
    resolve_bird: BirdResolver,
    control: &RunControl,
    keys: &BTreeSet<String>,
) -> Result<usize, StudyError> {
    let settings = search_settings(spec);
    let plans = plan_points(spec, resolve_bird, settings.points_per_variable)?;
    let units = plan_units(&plans, Scope::Only(keys));
    let per_point = search(&plans, &units, &settings, control)?;
    Ok(per_point.iter().map(Vec::len).sum())
}

fn plan_units(plans: &[PointPlan], scope: Scope) -> Vec<SearchUnit> {
    units_of(plans.iter().map(|p| (p.point.index, p.mesh.len())))
        .into_iter()
        .filter(|u| scope.covers(u))
        .collect()
}

/// The multi-start search of `units` (loaded from checkpoints where
/// present): every unit in parallel, each chunk's starts in parallel too.
/// Returns each point's outcomes in unit order.
fn search(
    plans: &[PointPlan],
    units: &[SearchUnit],
    settings: &SearchSettings,
    control: &RunControl,
) -> Result<Vec<Vec<RunOutcome>>, StudyError> {
    let len = |u: &SearchUnit| chunk_len(u.chunk, plans[u.point].mesh.len());
    let total: usize = units.iter().map(len).sum();
    let already: usize = units
        .iter()
        .filter(|u| control.checkpoints.load(&u.key()).is_some())
        .map(len)
        .sum();
    let report = |done: usize, best: Option<f64>| {
        (control.progress)(ProgressUpdate {
            done,
            total,
            best_cost: best,
            stage: "search",
            refine: None,
        })
    };
    let progress = Progress::new(already, &report);
    let cancelled = || control.cancel.load(Ordering::Relaxed);
    let records: Vec<Result<UnitRecord, StudyError>> = units
        .par_iter()
        .map(|unit| {
            let key = unit.key();
            let plan = &plans[unit.point];
            let weight = plan.final_model.bird().weight_n();
            if let Some(record) = control.checkpoints.load(&key) {
                for o in record.outcomes.iter().filter(|o| o.converged) {
                    progress.offer_best(o.objective * weight);
                }
                return Ok(record);
            }
            if cancelled() {
                return Err(StudyError::Cancelled);
            }
            let problem = plan.problem(&plan.search_model);
            let c = unit.chunk;
            let range = c * CHUNK..((c + 1) * CHUNK).min(plan.mesh.len());
            let starts: Vec<(usize, Vec<f64>)> = range.map(|i| (i, plan.mesh[i].clone())).collect();
            let scale_back = move |objective: f64| objective * weight;
            let early_stop = plan.point.spec.search.early_stop;
            let outcomes = run_starts(
                &problem,
                &starts,
                &settings.search_sqp,
                control.cancel,
                &progress,
                &scale_back,
                early_stop.then_some(settings.dedupe_tolerance),
            );
            if cancelled() {
                return Err(StudyError::Cancelled);
            }
            let record = UnitRecord { outcomes };
            control
                .checkpoints
                .save(&key, &record)
                .map_err(StudyError::Checkpoint)?;
            Ok(record)
        })
        .collect();
    let mut per_point: Vec<Vec<RunOutcome>> = vec![Vec::new(); plans.len()];
    for (unit, record) in units.iter().zip(records) {
        per_point[unit.point].extend(record?.outcomes);
    }
    Ok(per_point)
}

/// Run the search units of `spec` within `scope`, then refine, warm-start
/// and assemble every point from the outcomes found:
///
/// 1. the multi-start search at the search resolution (`search`);
/// 2. refinement of each point's distinct end points at the final resolution;
/// 3. warm starts: each point's minima seed its neighbours (continuation);
/// 4. families, envelopes and the global minimum of every point, the summary.
pub fn run_study_in(
    spec: &StudySpec,
    resolve_bird: BirdResolver,
    control: &RunControl,
    scope: Scope,
) -> Result<StudyResults, StudyError> {
    let settings = search_settings(spec);
    let plans = plan_points(spec, resolve_bird, settings.points_per_variable)?;
    let units = plan_units(&plans, scope);
    let per_point = search(&plans, &units, &settings, control)?;
    let total: usize = per_point.iter().map(Vec::len).sum();
    let refiner = Refiner {
        settings: &settings,
        control,
        starts: total,
        progress: Mutex::new(RefineProgress {
            refined: 0,
            warm_started: 0,
            points: plans.len(),
        }),
    };
    refiner.report(|_| {});
    let refined = refine_distinct(&plans, &per_point, &refiner)?;
    let warm = super::warm::warm_starts(&plans, &refined, &refiner)?;
    let points: Vec<PointResult> = plans
        .iter()
        .map(|plan| {
            let i = plan.point.index;
            let all: Vec<RunOutcome> = refined[i].iter().chain(&warm[i]).cloned().collect();
            super::assemble::assemble_point(plan, &per_point[i], &all, settings.dedupe_tolerance)
        })
        .collect();
    let best = points
        .iter()
        .filter_map(|p| p.global.as_ref().map(|g| g.cost))
        .reduce(f64::min);
    report_stage(control, total, best, "done");
    Ok(study_results(spec, &plans, points))
}

/// A progress report at a stage change (every start done).
fn report_stage(control: &RunControl, total: usize, best_cost: Option<f64>, stage: &'static str) {
    (control.progress)(ProgressUpdate {
        done: total,
        total,
        best_cost,
        stage,
        refine: None,
    });
}

/// SQP runs from given starts, checkpointed as one unit: at the final
/// resolution ([`Refiner::refine`]) or at the search's ([`Refiner::screen`]).
pub(super) struct Refiner<'a> {
    settings: &'a SearchSettings,
    control: &'a RunControl<'a>,
    /// The study's mesh starts (the progress reports' `total`).
    starts: usize,
    /// The stage's progress; locked while it is reported, so the reports
    /// come in order.
    progress: Mutex<RefineProgress>,
}

impl Refiner<'_> {
    /// Reports the `refine` stage's progress after `step`.
    fn report(&self, step: impl FnOnce(&mut RefineProgress)) {
        let mut progress = self.progress.lock().unwrap_or_else(|p| p.into_inner());
        step(&mut progress);
        (self.control.progress)(ProgressUpdate {
            done: self.starts,
            total: self.starts,
            best_cost: None,
            stage: "refine",
            refine: Some(*progress),
        });
    }

    /// Counts one more point refined, and reports.
    fn point_refined(&self) {
        self.report(|p| p.refined += 1);
    }

    /// Counts one more point's warm starts finished, and reports.
    pub(super) fn point_warm_started(&self) {
        self.report(|p| p.warm_started += 1);
    }

    /// Distinct end points are farther apart than this (scaled, every variable).
    pub(super) fn dedupe_tolerance(&self) -> f64 {
        self.settings.dedupe_tolerance
    }

    /// The outcomes of the unit `key`, from its checkpoint, or computed by
    /// `run` and saved.
    fn unit(
        &self,
        key: String,
        run: impl FnOnce() -> Vec<RunOutcome>,
    ) -> Result<Vec<RunOutcome>, StudyError> {
        let control = self.control;
        if let Some(record) = control.checkpoints.load(&key) {
            return Ok(record.outcomes);
        }
        let cancelled = || control.cancel.load(Ordering::Relaxed);
        if cancelled() {
            return Err(StudyError::Cancelled);
        }
        let outcomes = run();
        if cancelled() {
            return Err(StudyError::Cancelled);
        }
        let record = UnitRecord { outcomes };
        control
            .checkpoints
            .save(&key, &record)
            .map_err(StudyError::Checkpoint)?;
        Ok(record.outcomes)
    }

    /// The unit `key`: SQP at the final resolution from each of `starts`,
    /// by the point's refinement method.
    pub(super) fn refine(
        &self,
        plan: &PointPlan,
        key: String,
        starts: Vec<(usize, Vec<f64>)>,
    ) -> Result<Vec<RunOutcome>, StudyError> {
        self.unit(key, || self.runs(&plan.refinement_problem(), plan, &starts))
    }

    /// The unit `key`: the runs of [`Refiner::refine`] (its method and SQP
    /// settings) at the search resolution.
    pub(super) fn screen(
        &self,
        plan: &PointPlan,
        key: String,
        starts: Vec<(usize, Vec<f64>)>,
    ) -> Result<Vec<RunOutcome>, StudyError> {
        self.unit(key, || {
            self.runs(&plan.problem(&plan.search_model), plan, &starts)
        })
    }

    /// Refinement runs from each of `starts` on `problem`, in parallel.
    fn runs(
        &self,
        problem: &FlightProblem,
        plan: &PointPlan,
        starts: &[(usize, Vec<f64>)],
    ) -> Vec<RunOutcome> {
        let method = plan.point.spec.search.refinement;
        let sqp = &self.settings.final_sqp;
        starts
            .par_iter()
            .map(|(index, x0)| {
                let r = refine_run(problem, method, x0, sqp, self.control.cancel);
                RunOutcome::from_sqp(*index, x0.clone(), r)
            })
            .collect()
    }
}

/// Step 2: each point's distinct converged search end points, re-optimised
/// at the final resolution (all points in parallel).
fn refine_distinct(
    plans: &[PointPlan],
    per_point: &[Vec<RunOutcome>],
    refiner: &Refiner,
) -> Result<Vec<Vec<RunOutcome>>, StudyError> {
    plans
        .par_iter()
        .map(|plan| {
            let candidates = distinct_candidates(
                &per_point[plan.point.index],
                refiner.settings.dedupe_tolerance,
            );
            let starts = candidates.iter().map(|o| (o.start, o.x.clone())).collect();
            refiner
                .refine(plan, refine_key(plan.point.index), starts)
                .inspect(|_| refiner.point_refined())
        })
        .collect()
}

/// Step 4's results: the points, their tables and the study's summary.
fn study_results(spec: &StudySpec, plans: &[PointPlan], points: Vec<PointResult>) -> StudyResults {
    let summary = summarise(spec, &points);
    let bird_name = plans
        .first()
        .map(|p| p.final_model.bird().name.clone())
        .unwrap_or_default();
    let mut tables = super::tables::point_tables(&points);
    if let Some(data) = &spec.validation {
        tables.insert(
            0,
            super::validation::assess(&spec.variables, data, &points).table(),
        );
    }
    StudyResults {
        schema_version: RESULTS_SCHEMA_VERSION,
        study: spec.name.clone(),
        bird: bird_name,
        session: String::new(),
        settings: spec.clone(),
        tables,
        points,
        summary,
        wake: None,
        provenance: None,
    }
}

pub use super::assemble::variable_values;
