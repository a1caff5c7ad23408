//! Multi-start search (thesis §4.3.4): SQP from every point of a mesh of
//! `k` evenly spaced interior values per free variable, `lb + (i + ½)(ub − lb)/k`,
//! run in parallel with rayon, then refined at full resolution.
//!
//! Coarse to fine: every start runs at the *search* resolution (default
//! 8 elements × 64 time points, ~25× cheaper than 32 × 400); the distinct
//! converged end points (closer than `dedupe_tolerance` in every scaled
//! variable count as one) are then re-optimised at the *final* resolution, and
//! only those full-resolution results are ever reported as solutions.
//!
//! Results are identical for any thread count: every start is an independent
//! deterministic solve, `par_iter().map().collect()` keeps the input order, and
//! every reduction afterwards runs sequentially in that order.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use super::basin::FoundMinima;
use super::flight::FlightProblem;
use super::method::{Derivatives, SearchMethod};
use crate::optimise::{
    mesh_points, minimise, minimise_watched, minimise_with_cancel, Polish, SqpResult, SqpSettings,
    StopReason, Watch,
};

/// Mesh points per free variable `k` a study may ask for (`k^n` starts:
/// 10⁷ at k = 10 with all seven variables free).
pub const POINTS_PER_VARIABLE: (usize, usize) = (1, 10);

/// Settings of the multi-start search and refinement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SearchSettings {
    /// Mesh points per free variable `k` (thesis: 4).
    pub points_per_variable: usize,
    /// SQP settings of the coarse search.
    pub search_sqp: SqpSettings,
    /// SQP settings of the full-resolution refinement.
    pub final_sqp: SqpSettings,
    /// Coarse end points closer than this in every scaled variable are one
    /// candidate for refinement.
    pub dedupe_tolerance: f64,
}

impl Default for SearchSettings {
    fn default() -> Self {
        SearchSettings {
            points_per_variable: 4,
            search_sqp: search_sqp_settings(),
            final_sqp: sqp_settings(1e-5, 100),
            dedupe_tolerance: 2e-3,
        }
    }
}

impl SearchSettings {
    /// These settings at `points_per_variable` with the QP solver of `method`.
    pub fn with_method(mut self, points_per_variable: usize, method: &SearchMethod) -> Self {
        self.points_per_variable = points_per_variable;
        self.search_sqp.qp_method = method.qp;
        self.final_sqp.qp_method = method.qp;
        self.final_sqp.polish = method.polish.then_some(REFINEMENT_POLISH);
        self
    }
}

/// How far a converged refinement is polished (`search.polish`,
/// [`crate::optimise::Polish`]): to a projected KKT residual of 1e-3 (a
/// tenth of [`KKT_TOLERANCE`]) and the balance to 1e-8 m g (a thousandth
/// of the refinement's), for at most 30 more iterations. The refinement
/// stops at the first iterate within its tolerances, which in a flat valley
/// of the power is wherever its start lands, and with the balance anywhere
/// within 1e-5 m g, which moves the power by up to ~3e-5 relative
/// (docs/performance-evidence.md "Polishing").
pub const REFINEMENT_POLISH: Polish = Polish {
    tol_optimality: 1e-3,
    tol_feasibility: 1e-8,
    max_iterations: 30,
};

/// SQP settings for the flight problem: feasibility `tol × m g` (constraints
/// are scaled by `m g`); stationarity [`KKT_TOLERANCE`] in scaled cost per
/// scaled variable; and a central-difference step of 1e-5 (the momentum iteration
/// is solved to 1e-12 m/s, so the model's noise is ~1e-13 relative and the
/// optimal step (3δ)^{1/3} ≈ 7e-5; 1e-5 keeps the truncation error, about
/// h² |f‴|/6 ≈ 1e-10 |f|, well below the tolerance). Steps are capped at a
/// quarter of the box so the first quasi-Newton steps (B = I) cannot jump to
/// a corner such as f = 0, Φ = 0 where the momentum model degenerates.
pub fn sqp_settings(tol: f64, max_iterations: usize) -> SqpSettings {
    SqpSettings::builder()
        .tol_feasibility(tol)
        .tol_optimality(KKT_TOLERANCE)
        .fd_step(1e-5)
        .max_step(0.25)
        .max_iterations(max_iterations)
        .build()
        .expect("valid SQP settings")
}

/// Projected-KKT tolerance of the flight problem, in cost / (m g) per scaled
/// variable. The scaled cost of a bird is of order 10 (power / weight in
/// m/s), so this is about 1e-3 of the cost per unit of a variable's range.
/// The model's power is only piecewise smooth (|P| without energy recovery,
/// the wing folding to zero length at E = 0, elevation and extension bounds
/// active at the low-speed optima), and at such kinks finite-difference
/// gradients resolve stationarity no better than this; a tighter tolerance
/// rejects genuine constrained minima as unconverged.
pub const KKT_TOLERANCE: f64 = 1e-2;

/// SQP settings of the coarse search: as [`sqp_settings`] but with
/// first-order forward differences (n + 1 evaluations per gradient; step
/// 1e-6, near the optimum √δ for the ~1e-13 model noise, error h f″/2 ≈ 1e-6
/// of the curvature) and at most 60 iterations — a search end point only has
/// to land in the right basin, the full-resolution refinement converges it.
pub fn search_sqp_settings() -> SqpSettings {
    SqpSettings {
        forward_differences: true,
        fd_step: 1e-6,
        ..sqp_settings(1e-5, 60)
    }
}

/// A looser stationarity bound for runs whose line search can no longer
/// decrease the merit function at a feasible point (`StepTooSmall`,
/// `Stalled`): the minimum is then resolved as far as the finite-difference
/// gradients of the piecewise-smooth model allow. Repeated runs from
/// different starts land on the same point to 1e-3 in every scaled variable
/// with residuals of 0.02–0.04 (c_l45 = 2.4 at 12 m/s, for example).
pub const STALLED_KKT_TOLERANCE: f64 = 5e-2;

/// A stalled run at a feasible, numerically stationary point.
fn stationary(r: &SqpResult) -> bool {
    matches!(r.stop, StopReason::StepTooSmall | StopReason::Stalled)
        && r.feasibility <= r.tol_feasibility
        && r.kkt_residual <= STALLED_KKT_TOLERANCE
}

/// The central-difference step of [`certified`], the refinement's
/// ([`sqp_settings`]).
const CERTIFY_FD_STEP: f64 = 1e-5;

/// Iterations [`certified`] may take from an end point.
pub(super) const CERTIFY_ITERATIONS: usize = 10;

/// With exact derivatives, a search run that stops short of the KKT
/// tolerance at a feasible point (`StepTooSmall`, `Stalled`,
/// `MaxIterations`) gets a second opinion from central differences: SQP
/// from its end point with central differences (step [`CERTIFY_FD_STEP`],
/// at most [`CERTIFY_ITERATIONS`] iterations), whose result replaces the
/// run's if it converges or is [`stationary`]. The exact gradient is one
/// side's at a kink of the piecewise-smooth power, so at a minimum on a
/// kink its projected KKT residual stays at half the jump of the slope,
/// while central differences straddle the kink: the downstroke-ratio
/// study's "T_d free" minimum at 12 m/s lies on the kink at T_d = 0.5
/// (every start of the exact search ends there with residuals 0.35–0.44;
/// central differences give 0.015, docs/performance-evidence.md, "Kinks").
/// Runs with finite
/// differences are returned unchanged.
fn certified(problem: &FlightProblem, settings: &SqpSettings, r: SqpResult) -> SqpResult {
    let stopped_short = matches!(
        r.stop,
        StopReason::StepTooSmall | StopReason::Stalled | StopReason::MaxIterations
    ) && r.feasibility <= r.tol_feasibility
        && !r.converged()
        && !stationary(&r);
    if problem.derivatives() != Derivatives::Exact || !stopped_short {
        return r;
    }
    let central = problem
        .clone()
        .with_derivatives(Derivatives::FiniteDifference);
    let polish = SqpSettings {
        forward_differences: false,
        fd_step: CERTIFY_FD_STEP,
        max_iterations: CERTIFY_ITERATIONS,
        ..settings.clone()
    };
    let p = minimise(&central, &r.x, &polish);
    if !(p.converged() || stationary(&p)) {
        return r;
    }
    r.continued_by(p)
}

/// The end of one SQP run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RunOutcome {
    /// Index of the start in the mesh (or of the candidate, for refinements).
    pub start: usize,
    /// Scaled starting point.
    pub x0: Vec<f64>,
    /// Scaled end point.
    pub x: Vec<f64>,
    /// Scaled objective at `x` (NaN if the model failed at the start).
    #[serde(deserialize_with = "null_as_nan")]
    pub objective: f64,
    /// Scaled constraint residuals at `x`.
    #[serde(deserialize_with = "nulls_as_nan")]
    pub constraints: Vec<f64>,
    /// Met the KKT and feasibility tolerances.
    pub converged: bool,
    /// SQP iterations.
    pub iterations: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// Why it stopped.
    pub stop: String,
    /// Projected KKT residual at `x` (scaled units; ∞ if unknown).
    #[serde(default, deserialize_with = "null_as_infinity")]
    pub kkt_residual: f64,
    /// Exact gradients taken (none with finite differences).
    #[serde(default)]
    pub gradients: usize,
    /// Stopped early in the basin of the minimum that start found
    /// ([`super::basin`]); `x`, `objective`, `constraints` and
    /// `kkt_residual` are then that minimum's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joined: Option<usize>,
}

// JSON has no NaN or ∞, so serde_json writes them as `null`; a checkpoint
// must still read back (else a resume or merge would redo the unit), so
// `null` is read as the value the field documents for "unknown".

fn null_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn null_as_infinity<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

fn nulls_as_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let values = Vec::<Option<f64>>::deserialize(d)?;
    Ok(values.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

impl RunOutcome {
    pub(super) fn from_sqp(start: usize, x0: Vec<f64>, r: SqpResult) -> RunOutcome {
        RunOutcome {
            start,
            x0,
            converged: r.converged() || stationary(&r),
            x: r.x,
            objective: r.objective,
            constraints: r.constraints,
            iterations: r.iterations,
            evaluations: r.evaluations,
            stop: format!("{:?}", r.stop),
            kkt_residual: r.kkt_residual,
            gradients: r.gradient_evaluations,
            joined: None,
        }
    }

    /// A start whose run was halted in the basin of `minimum`: it reached it.
    fn joined(start: usize, x0: Vec<f64>, r: SqpResult, minimum: &RunOutcome) -> RunOutcome {
        RunOutcome {
            start,
            x0,
            x: minimum.x.clone(),
            objective: minimum.objective,
            constraints: minimum.constraints.clone(),
            converged: true,
            iterations: r.iterations,
            evaluations: r.evaluations,
            stop: "Joined".into(),
            kkt_residual: minimum.kkt_residual,
            gradients: r.gradient_evaluations,
            joined: Some(minimum.start),
        }
    }
}

/// The mesh of starting points for `free_count` variables.
pub fn start_mesh(free_count: usize, points_per_variable: usize) -> Vec<Vec<f64>> {
    mesh_points(
        &vec![0.0; free_count],
        &vec![1.0; free_count],
        points_per_variable,
    )
}

/// Progress reports of a search: calls `report(done, best)` after each run.
pub struct Progress<'a> {
    done: AtomicUsize,
    best: Mutex<f64>,
    report: &'a (dyn Fn(usize, Option<f64>) + Sync),
}

impl<'a> Progress<'a> {
    /// Start counting at `already_done`.
    pub fn new(already_done: usize, report: &'a (dyn Fn(usize, Option<f64>) + Sync)) -> Self {
        Progress {
            done: AtomicUsize::new(already_done),
            best: Mutex::new(f64::INFINITY),
            report,
        }
    }

    /// Record a finished run with (physical) cost `cost` if it converged.
    pub fn finished(&self, cost: Option<f64>) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        let best = {
            let mut best = self.best.lock().expect("progress lock");
            if let Some(c) = cost.filter(|c| c.is_finite()) {
                *best = best.min(c);
            }
            *best
        };
        (self.report)(done, best.is_finite().then_some(best));
    }

    /// Offer a previously known best cost (e.g. from checkpoints).
    pub fn offer_best(&self, cost: f64) {
        if cost.is_finite() {
            let mut best = self.best.lock().expect("progress lock");
            *best = best.min(cost);
        }
    }
}

/// Run SQP from each of `starts` (scaled) on `problem`: in parallel, or,
/// with `early_stop: Some(dedupe)`, one after another with early stopping
/// ([`run_starts_joining`]). `physical_cost` converts a scaled objective
/// back for progress reports.
pub fn run_starts(
    problem: &FlightProblem,
    starts: &[(usize, Vec<f64>)],
    settings: &SqpSettings,
    cancel: &AtomicBool,
    progress: &Progress,
    physical_cost: &(dyn Fn(f64) -> f64 + Sync),
    early_stop: Option<f64>,
) -> Vec<RunOutcome> {
    if let Some(dedupe) = early_stop {
        return run_starts_joining(
            problem,
            starts,
            settings,
            cancel,
            progress,
            physical_cost,
            dedupe,
        );
    }
    starts
        .par_iter()
        .map(|(index, x0)| {
            let r = minimise_with_cancel(problem, x0, settings, cancel);
            let r = certified(problem, settings, r);
            let outcome = RunOutcome::from_sqp(*index, x0.clone(), r);
            progress.finished(outcome.converged.then(|| physical_cost(outcome.objective)));
            outcome
        })
        .collect()
}

/// [`run_starts`] with early stopping: one start after another, each stopping early
/// once it is in the basin of a minimum an earlier one converged to
/// ([`super::basin`]; minima closer than `dedupe` count as one).
fn run_starts_joining(
    problem: &FlightProblem,
    starts: &[(usize, Vec<f64>)],
    settings: &SqpSettings,
    cancel: &AtomicBool,
    progress: &Progress,
    physical_cost: &(dyn Fn(f64) -> f64 + Sync),
    dedupe: f64,
) -> Vec<RunOutcome> {
    let mut found = FoundMinima::default();
    let mut outcomes = Vec::with_capacity(starts.len());
    for (index, x0) in starts {
        let mut basin: Option<RunOutcome> = None;
        let r = minimise_watched(problem, x0, settings, |x, _| {
            if cancel.load(Ordering::Relaxed) {
                return Watch::Cancel;
            }
            basin = found.basin_of(x).cloned();
            if basin.is_some() {
                Watch::Halt
            } else {
                Watch::Continue
            }
        });
        let outcome = match (&r.stop, &basin) {
            (StopReason::Halted, Some(minimum)) => {
                RunOutcome::joined(*index, x0.clone(), r, minimum)
            }
            _ => RunOutcome::from_sqp(*index, x0.clone(), certified(problem, settings, r)),
        };
        progress.finished(outcome.converged.then(|| physical_cost(outcome.objective)));
        found.learn(&outcome, dedupe);
        outcomes.push(outcome);
    }
    outcomes
}

/// Distinct converged end points, lowest objective first: a point within
/// `tolerance` (max-norm, scaled) of one already kept is dropped. Ties in the
/// objective are broken by start index, so the order is deterministic.
pub fn distinct_candidates(outcomes: &[RunOutcome], tolerance: f64) -> Vec<&RunOutcome> {
    let mut converged: Vec<&RunOutcome> = outcomes.iter().filter(|o| o.converged).collect();
    converged.sort_by(|a, b| {
        a.objective
            .total_cmp(&b.objective)
            .then(a.start.cmp(&b.start))
    });
    let mut kept: Vec<&RunOutcome> = Vec::new();
    for o in converged {
        if !kept.iter().any(|k| max_distance(&k.x, &o.x) <= tolerance) {
            kept.push(o);
        }
    }
    kept
}

/// `max_i |a_i − b_i|`.
pub fn max_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
