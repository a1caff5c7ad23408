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
//! * [`WarmStarts::NewMinima`], opt-in: as screened, and a warm start
//!   whose screen converged onto a search-resolution minimum the point's
//!   own refinement started from and converged does not run again at the
//!   final resolution (docs/performance-evidence.md, "Warm starts that
//!   only find a minimum the point has": acceleration with the fast search
//!   1.57× faster, global powers up to 8.1e-5 higher).
//!
//! Each way a point's final-resolution warm starts are a subset of the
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
    let method = plan.point.spec.search.warm_starts;
    let starts = match method {
        WarmStarts::Final => starts,
        WarmStarts::Screened | WarmStarts::NewMinima => {
            let screen = refiner.screen(plan, warm_search_key(me), starts.clone())?;
            let known = |s: &RunOutcome| {
                method == WarmStarts::NewMinima
                    && joins_a_refined_minimum(s, &refined[me], refiner.dedupe_tolerance())
            };
            starts
                .into_iter()
                .zip(&screen)
                .filter(|(_, s)| !ended_qp_failed(s) && !known(s))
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

/// Whether a screen converged within `tol` (every scaled variable) of a
/// search-resolution minimum the point's refinement started from and
/// converged, so that its run at the final resolution would refine a
/// minimum the point has ([`WarmStarts::NewMinima`]).
fn joins_a_refined_minimum(screen: &RunOutcome, refined: &[RunOutcome], tol: f64) -> bool {
    screen.converged
        && refined
            .iter()
            .any(|r| r.converged && max_distance(&r.x0, &screen.x) <= tol)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn outcome(x0: &[f64], x: &[f64], converged: bool) -> RunOutcome {
        RunOutcome {
            start: 0,
            x0: x0.to_vec(),
            x: x.to_vec(),
            objective: 1.0,
            constraints: vec![0.0],
            converged,
            iterations: 10,
            evaluations: 100,
            stop: if converged {
                "Converged"
            } else {
                "StepTooSmall"
            }
            .into(),
            kkt_residual: 1e-3,
            gradients: 0,
            joined: None,
        }
    }

    /// A screen joins a refined minimum when it converged within the
    /// tolerance of where a converged refinement *started* (the search
    /// resolution's minimum), not of where that refinement ended.
    #[test]
    fn a_screen_joins_a_minimum_only_at_a_converged_refinements_start() {
        let tol = 2e-3;
        let search_minimum = [0.40, 0.60];
        let refined_minimum = [0.45, 0.58];
        let refined = [outcome(&search_minimum, &refined_minimum, true)];
        let at = |x: &[f64], converged| outcome(&[0.1, 0.1], x, converged);

        assert!(joins_a_refined_minimum(
            &at(&[0.401, 0.599], true),
            &refined,
            tol
        ));
        // Where the refinement ended is the final resolution's minimum, not
        // the one a screen at the search resolution reaches.
        assert!(!joins_a_refined_minimum(
            &at(&refined_minimum, true),
            &refined,
            tol
        ));
        // Unconverged screens and unconverged refinements join nothing.
        assert!(!joins_a_refined_minimum(
            &at(&search_minimum, false),
            &refined,
            tol
        ));
        let failed = [outcome(&search_minimum, &refined_minimum, false)];
        assert!(!joins_a_refined_minimum(
            &at(&search_minimum, true),
            &failed,
            tol
        ));
        // Farther than the tolerance in one variable is another minimum.
        assert!(!joins_a_refined_minimum(
            &at(&[0.40, 0.603], true),
            &refined,
            tol
        ));
    }
}
