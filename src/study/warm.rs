//! Step 3 of a study, continuation along the sweep: a point's converged
//! minima seed its speed neighbours in the same group and the points at the
//! same speed in the other groups, when they optimise the same variables
//! ([`is_donor`]); minima a point already has are not run again.
//!
//! How the warm starts run is `search.warm_starts` (docs/performance-evidence.md,
//! "The warm starts"):
//!
//! * [`WarmStarts::Final`], the method before: every warm start is an SQP
//!   run at the final resolution (unit `pPPP-warm`).
//! * [`WarmStarts::Screened`], the default: every warm start first runs at
//!   the search resolution, as the refinement runs (its method and SQP
//!   settings; unit
//!   `pPPP-warm-search`), and only those that do not end `QpFailed` there
//!   run again at the final resolution, from the same start (unit
//!   `pPPP-warm`). Hand-written because it is the acceleration study's
//!   cost: there many warm starts are minima of another acceleration at
//!   the same speed, whose runs at the final resolution take 60–100
//!   iterations to end `QpFailed` (80 % of the warm starts' evaluations at
//!   defaults). Measured (docs/performance-evidence.md, "The warm starts"): a warm
//!   start ends `QpFailed` at the search resolution exactly when it does at
//!   the final one, after about as many iterations, and the search
//!   resolution's evaluations are about 25× cheaper. Screening by
//!   convergence instead loses minima: runs that fail at the search
//!   resolution converge at the final one, and runs that go to a minimum
//!   the point has reach it lower in its flat valley (1e-5 of the power).
//!
//! Either way a point's final-resolution warm starts are a subset of the
//! previous method's, each with the same outcome, and every unit's runs are
//! deterministic, so results are the same for any `--threads`, sharding or
//! resume.

use rayon::prelude::*;

use super::method::WarmStarts;
use super::multistart::{max_distance, RunOutcome};
use super::run::{PointPlan, Refiner, StudyError};
use super::spec::PointSpec;
use super::units::{warm_key, warm_search_key, WARM_START_BASE};

/// The warm starts' final-resolution outcomes, point by point (`refined`:
/// every point's refinement outcomes, whose converged minima seed).
pub(super) fn warm_starts(
    plans: &[PointPlan],
    refined: &[Vec<RunOutcome>],
    refiner: &Refiner,
) -> Result<Vec<Vec<RunOutcome>>, StudyError> {
    plans
        .par_iter()
        .map(|plan| {
            point_warm_starts(plans, refined, plan, refiner)
                .inspect(|_| refiner.point_warm_started())
        })
        .collect()
}

/// The warm starts of one point, screened or not (`search.warm_starts`).
fn point_warm_starts(
    plans: &[PointPlan],
    refined: &[Vec<RunOutcome>],
    plan: &PointPlan,
    refiner: &Refiner,
) -> Result<Vec<RunOutcome>, StudyError> {
    let me = plan.point.index;
    let starts = seeds(plans, refined, plan, refiner.dedupe_tolerance());
    if starts.is_empty() {
        return Ok(Vec::new());
    }
    let starts = match plan.point.spec.search.warm_starts {
        WarmStarts::Final => starts,
        WarmStarts::Screened => {
            let screen = refiner.screen(plan, warm_search_key(me), starts.clone())?;
            starts
                .into_iter()
                .zip(&screen)
                .filter(|(_, s)| !ended_qp_failed(s))
                .map(|(start, _)| start)
                .collect()
        }
    };
    if starts.is_empty() {
        return Ok(Vec::new());
    }
    refiner.refine(plan, warm_key(me), starts)
}

/// The warm starts of `plan`'s point: its donors' converged minima, in
/// donor order, without those within `tol` of an outcome the point's
/// refinement already has or of an earlier warm start.
fn seeds(
    plans: &[PointPlan],
    refined: &[Vec<RunOutcome>],
    plan: &PointPlan,
    tol: f64,
) -> Vec<(usize, Vec<f64>)> {
    let me = plan.point.index;
    let mut starts: Vec<(usize, Vec<f64>)> = Vec::new();
    for other in plans
        .iter()
        .filter(|other| is_donor(&other.point, &plan.point))
    {
        let n = other.point.index;
        for o in refined[n].iter().filter(|o| o.converged) {
            let known = refined[me].iter().any(|k| max_distance(&k.x, &o.x) <= tol)
                || starts.iter().any(|(_, x)| max_distance(x, &o.x) <= tol);
            if !known {
                starts.push((WARM_START_BASE + n * 1000 + o.start % 1000, o.x.clone()));
            }
        }
    }
    starts
}

/// Whether the run ended because a QP subproblem failed (its `stop` is the
/// `Debug` form of [`crate::optimise::StopReason`]).
fn ended_qp_failed(run: &RunOutcome) -> bool {
    run.stop.starts_with("QpFailed")
}

/// Whether point `q`'s minima seed point `p` (see the module docs).
fn is_donor(q: &PointSpec, p: &PointSpec) -> bool {
    let same_group_neighbour = q.group == p.group
        && q.speed.is_some()
        && (q.index + 1 == p.index || p.index + 1 == q.index);
    let same_speed_elsewhere = q.group != p.group && q.speed == p.speed;
    (same_group_neighbour || same_speed_elsewhere)
        && q.variables.free_variables() == p.variables.free_variables()
}
