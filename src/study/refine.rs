//! The final refinement at full resolution (`search.refinement`,
//! docs/performance-evidence.md "The refinement").
//!
//! The refinement re-converges each distinct search end point (and each warm
//! start) at the final resolution. With central differences every gradient
//! costs 2n + 1 evaluations of the 32 × 400 model; the exact gradient
//! (`WingModel::evaluate_with_gradient`) costs one pass. But the minima
//! often lie on kinks of the `|·|` terms of the power (eqs 22–25), where the
//! exact gradient is one side's and cannot show stationarity, while central
//! differences straddle the kink (docs/performance-evidence.md "Kinks"). So
//! [`Refinement::ExactThenCentral`] takes the SQP with exact gradients as
//! far as it goes and then hands its end point to the SQP with central
//! differences, whose verdict (converged, stationary or neither) is the
//! result's: at a point the exact run converged to, that costs one central
//! gradient; on a kink, the few iterations the exact run could not take.
//!
//! It is not the default ([`Refinement::Central`] is): the exact SQP lands
//! on a kink where the central stencil does not certify the minimum,
//! although it would from where central differences alone arrive
//! (extension-constrained's "E = 1" point at 20 m/s ends `StepTooSmall` at
//! KKT 0.164 instead of converged at 0.009, and acceleration at 4 m/s,
//! −0.5 g loses its global family; docs/performance-evidence.md "The refinement").
//!
//! With `search.polish` the refinement's settings carry a
//! [`crate::optimise::Polish`] (`multistart::REFINEMENT_POLISH`): the
//! central run polishes a converged point; the exact run of
//! `ExactThenCentral` does not, its end point is only the central run's start.

use std::sync::atomic::AtomicBool;

use super::flight::FlightProblem;
use super::method::{Derivatives, Refinement};
use super::multistart::CERTIFY_ITERATIONS;
use crate::optimise::{minimise_with_cancel, SqpResult, SqpSettings, StopReason};

/// One refinement run from `x0` on `problem` (any derivatives; the method
/// sets them) by `method`.
pub fn refine_run(
    problem: &FlightProblem,
    method: Refinement,
    x0: &[f64],
    settings: &SqpSettings,
    cancel: &AtomicBool,
) -> SqpResult {
    let central = problem
        .clone()
        .with_derivatives(Derivatives::FiniteDifference);
    if method == Refinement::Central {
        return minimise_with_cancel(&central, x0, settings, cancel);
    }
    let exact = problem.clone().with_derivatives(Derivatives::Exact);
    let unpolished = SqpSettings {
        polish: None,
        ..settings.clone()
    };
    let first = minimise_with_cancel(&exact, x0, &unpolished, cancel);
    let unusable_start = first.iterations == 0
        && matches!(
            first.stop,
            StopReason::EvaluationFailed | StopReason::InvalidInput(_)
        );
    if first.stop == StopReason::Cancelled || unusable_start {
        return first;
    }
    // The two runs share the refinement's iteration limit, so a run that
    // never converges takes at most CERTIFY_ITERATIONS more iterations
    // than central differences alone would (the central run gets at least
    // as many as the search's second opinion).
    let budget = SqpSettings {
        max_iterations: (settings.max_iterations.saturating_sub(first.iterations))
            .max(CERTIFY_ITERATIONS),
        ..settings.clone()
    };
    let last = minimise_with_cancel(&central, &first.x, &budget, cancel);
    first.continued_by(last)
}
