//! The outer SQP iteration (Nocedal & Wright, *Numerical Optimization*,
//! 2nd ed., Algorithm 18.3, line-search SQP with an ℓ1 merit function).
//!
//! At each iterate x_k (always inside [lb, ub]):
//!
//! 1. derivatives g_k = ∇f(x_k), J_k = ∂c/∂x(x_k) (analytic or finite
//!    differences, [`super::gradient`]);
//! 2. damped BFGS update of B with s = x_k − x_{k−1},
//!    y = g_k − g_{k−1} + (J_k − J_{k−1})ᵀλ_k ([`super::bfgs`]);
//! 3. QP subproblem for (d_k, λ_{k+1}) ([`super::qp`]), with the
//!    fallbacks of [`super::fallback`]: infeasible linearisation →
//!    ℓ1-elastic QP; any other failure → reset B to δI and retry, then
//!    shrinking trust boxes, then stop with [`StopReason::QpFailed`].
//!    Step end points within 1e-9 of a bound are snapped onto it;
//! 4. convergence test at x_k with the fresh multipliers: with
//!    r = g_k + J_kᵀλ_{k+1} and p = x_k − Π_\[lb,ub\](x_k − r), the KKT
//!    residual is ‖p‖∞ ≤ tol_opt and feasibility ‖c(x_k)‖∞ ≤ tol_feas.
//!    This is the projected-gradient form of ∇f + Jᵀλ + ν = 0 with
//!    sign-correct, complementary ν: the reported bound multipliers are
//!    ν = p − r, which is 0 for a variable off its bounds, ≤ 0 on a lower
//!    and ≥ 0 on an upper bound, and makes ∇f + Jᵀλ + ν = p exactly. If
//!    the QP's λ fails the test, least-squares multipliers over the free
//!    variables are tried too (any λ passing certifies a KKT point), so an
//!    inaccurate or trust-box-limited QP cannot hide convergence;
//! 5. penalty update, per constraint (Powell 1978):
//!    μⱼ ← max(|λⱼ|, ½(μⱼ + |λⱼ|)). This keeps μⱼ ≥ |λⱼ|, so
//!    D(φ; d) ≤ −dᵀBd < 0 (N&W eq. 18.32), yet lets a penalty inflated by
//!    poor early multiplier estimates decay again instead of throttling
//!    every later step (a monotone μ stalled HS27 in testing). After an
//!    elastic step all μⱼ ← ρ, which makes the elastic step a descent
//!    direction;
//! 6. Armijo backtracking on φ(x; μ) = f + Σⱼ μⱼ|cⱼ| with a second-order
//!    correction ([`super::line_search`]); if D(φ; d) ≥ 0 or the search
//!    fails, B is reset and steps 3–6 repeated once before stopping.
//!
//! The run stops as [`StopReason::StepTooSmall`] (or
//! [`StopReason::LocallyInfeasible`] after an elastic step) when an
//! accepted step moves x by at most `tol_step` without at least halving
//! ‖c‖∞, or when the QP step itself is that short while x is already
//! feasible (or the step is elastic). Tiny steps that still reduce the
//! infeasibility are taken: at a vertex, the last Newton corrections of
//! c are often ≈ 1e-11 in x.
//!
//! It stops as [`StopReason::Stalled`] after `stall_iterations`
//! consecutive accepted steps none of which made significant progress:
//! progress means the KKT residual or ‖c‖∞ at the iterate fell below half
//! its best value so far, or the step decreased the merit function by
//! more than 1e-8·|φ|. This ends the slow creeping that degenerate
//! problems (non-isolated minima, weakly active bounds) can otherwise
//! sustain up to the iteration limit.
//!
//! With [`SqpSettings::polish`](super::SqpSettings::polish) a run that
//! meets its tolerances goes on towards tighter ones and reports the last
//! iterate that met its own if it cannot reach them ([`super::Polish`]);
//! the iterates up to the first converged one are those of the run
//! without it (the least-squares multipliers of step 4 are then also tried
//! at feasible iterates up to the tighter tolerance, which changes the
//! residual only where the run's own tolerances are met anyway).
//!
//! Everything is sequential and free of randomness, so a run is
//! bit-for-bit reproducible whatever the thread pool around it.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::DVector;

mod iterate;

use iterate::Iterate;

use super::problem::{Evaluation, Evaluator, Problem};
use super::result::{SqpDiagnostics, SqpResult, StopReason};
use super::settings::SqpSettings;

/// Minimise `problem` from `x0` (projected onto the bounds first).
pub fn minimise<P: Problem + ?Sized>(problem: &P, x0: &[f64], settings: &SqpSettings) -> SqpResult {
    minimise_with_stop(problem, x0, settings, || false)
}

/// As [`minimise`], stopping with [`StopReason::Cancelled`] at the start of
/// the first iteration at which `cancel` is set.
pub fn minimise_with_cancel<P: Problem + ?Sized>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
    cancel: &AtomicBool,
) -> SqpResult {
    minimise_with_stop(problem, x0, settings, || cancel.load(Ordering::Relaxed))
}

/// As [`minimise`], calling `should_stop` at the start of every iteration and
/// stopping with [`StopReason::Cancelled`] when it returns `true`.
pub fn minimise_with_stop<P: Problem + ?Sized, F: Fn() -> bool>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
    should_stop: F,
) -> SqpResult {
    minimise_watched(problem, x0, settings, |_, _| {
        if should_stop() {
            Watch::Cancel
        } else {
            Watch::Continue
        }
    })
}

/// What a caller's watch says of the iterate at the start of an iteration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Watch {
    /// Go on.
    Continue,
    /// Stop with [`StopReason::Cancelled`].
    Cancel,
    /// Stop with [`StopReason::Halted`]: the caller has what it needs of
    /// this run (the iterate and its evaluation are reported as they are).
    Halt,
}

/// As [`minimise`], showing `watch` the iterate x_k and its evaluation at
/// the start of every iteration (before its derivatives are taken).
///
/// The iteration of the module docs, one named step each: derivatives
/// (step 1), the BFGS update (2), then `Iterate::step` for the QP, the
/// convergence test, the penalty and the line search (3–6), and
/// `Iterate::accept` for the move and the stall bookkeeping.
pub fn minimise_watched<P: Problem + ?Sized, F: FnMut(&[f64], &Evaluation) -> Watch>(
    problem: &P,
    x0: &[f64],
    settings: &SqpSettings,
    mut watch: F,
) -> SqpResult {
    let n = problem.dimension();
    let (lower, upper) = problem.bounds();
    let mut out = unstarted(x0, n, problem.equality_count(), settings);
    if let Some(msg) = check_input(n, x0, &lower, &upper, settings) {
        out.stop = StopReason::InvalidInput(msg);
        return out;
    }
    let ev = Evaluator::new(problem);
    let x: Vec<f64> = (0..n).map(|i| x0[i].clamp(lower[i], upper[i])).collect();
    out.x.clone_from(&x);
    let Some(eval) = ev.evaluate(&x) else {
        out.stop = StopReason::EvaluationFailed;
        out.evaluations = ev.count();
        return out;
    };
    let mut it = Iterate::new(settings, lower, upper, x, eval, problem.equality_count());

    let stop = loop {
        match watch(&it.x, &it.eval) {
            Watch::Continue => {}
            Watch::Cancel => {
                it.kkt = f64::INFINITY;
                break StopReason::Cancelled;
            }
            Watch::Halt => break StopReason::Halted,
        }
        let Some(deriv) = it.derivatives(&ev) else {
            it.kkt = f64::INFINITY;
            break StopReason::EvaluationFailed;
        };
        it.update_hessian(&deriv);
        let feas = max_abs(&it.eval.constraints);
        match it.step(&ev, &deriv, feas) {
            Ok((accepted, elastic)) => it.accept(accepted, elastic, deriv, feas),
            Err(stop) => break stop,
        }
    };
    let stop = it.settle(stop);

    finish(
        out,
        it.x,
        &it.eval,
        &it.reported,
        &it.nu,
        it.kkt,
        it.iterations,
        (ev.count(), ev.gradient_count()),
        stop,
        it.diag,
    )
}

/// The result before any iteration: `x0`, nothing evaluated (`n`
/// variables, `m` constraints).
fn unstarted(x0: &[f64], n: usize, m: usize, settings: &SqpSettings) -> SqpResult {
    SqpResult {
        x: x0.to_vec(),
        objective: f64::NAN,
        constraints: vec![f64::NAN; m],
        multipliers: vec![0.0; m],
        bound_multipliers: vec![0.0; n],
        iterations: 0,
        evaluations: 0,
        gradient_evaluations: 0,
        stop: StopReason::Converged,
        kkt_residual: f64::INFINITY,
        feasibility: f64::NAN,
        tol_optimality: settings.tol_optimality,
        tol_feasibility: settings.tol_feasibility,
        diagnostics: SqpDiagnostics::default(),
    }
}

/// `‖v‖∞`.
fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0_f64, |a, x| a.max(x.abs()))
}

/// Validate dimensions, bounds and the start; `Some(message)` if unusable.
fn check_input(
    n: usize,
    x0: &[f64],
    lower: &[f64],
    upper: &[f64],
    settings: &SqpSettings,
) -> Option<String> {
    if x0.len() != n || lower.len() != n || upper.len() != n {
        return Some(format!(
            "dimension {n} but x0 has {}, bounds have {} and {} entries",
            x0.len(),
            lower.len(),
            upper.len()
        ));
    }
    if x0.iter().any(|v| v.is_nan()) {
        return Some("x0 contains NaN".into());
    }
    if (0..n).any(|i| lower[i].is_nan() || upper[i].is_nan() || lower[i] > upper[i]) {
        return Some("bounds must satisfy lb ≤ ub and not be NaN".into());
    }
    settings.validate().err().map(|e| e.to_string())
}

/// Fill the result from the final state.
#[allow(clippy::too_many_arguments)]
fn finish(
    mut out: SqpResult,
    x: Vec<f64>,
    eval: &Evaluation,
    lambda: &DVector<f64>,
    nu: &DVector<f64>,
    kkt: f64,
    iterations: usize,
    (evaluations, gradient_evaluations): (usize, usize),
    stop: StopReason,
    diagnostics: SqpDiagnostics,
) -> SqpResult {
    out.x = x;
    out.objective = eval.objective;
    out.constraints.clone_from(&eval.constraints);
    out.feasibility = max_abs(&eval.constraints);
    out.multipliers = lambda.iter().copied().collect();
    out.bound_multipliers = nu.iter().copied().collect();
    out.kkt_residual = kkt;
    out.iterations = iterations;
    out.evaluations = evaluations;
    out.gradient_evaluations = gradient_evaluations;
    out.stop = stop;
    out.diagnostics = diagnostics;
    out
}
