//! What a solve reports.

use serde::{Deserialize, Serialize};

/// Why the SQP iteration stopped.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub enum StopReason {
    /// KKT residual ≤ `tol_optimality` and ‖c‖∞ ≤ `tol_feasibility`.
    Converged,
    /// No further progress: the accepted step fell below `tol_step`, the
    /// QP step itself was that small, or the line search (also after a
    /// Hessian reset) found no sufficient decrease — all without meeting
    /// the tolerances (typically because they are tighter than the
    /// gradient noise allows).
    StepTooSmall,
    /// `stall_iterations` consecutive steps without significant progress
    /// in the KKT residual, the feasibility or the merit function (see
    /// [`SqpSettings::stall_iterations`](super::SqpSettings::stall_iterations)).
    Stalled,
    /// The linearised constraints stayed inconsistent with the bounds and
    /// the elastic (minimum-violation) step could not reduce the violation:
    /// a stationary point of the infeasibility, most likely no feasible
    /// point nearby.
    LocallyInfeasible,
    /// `max_iterations` reached.
    MaxIterations,
    /// `max_evaluations` reached.
    MaxEvaluations,
    /// Every QP fallback (Hessian reset, shrinking trust box) failed; the
    /// string carries the last Clarabel status.
    QpFailed(String),
    /// The model failed at the starting point, or at every admissible
    /// finite-difference stencil for some variable.
    EvaluationFailed,
    /// The cancellation flag or callback requested a stop.
    Cancelled,
    /// The caller's watch ended the run at an iterate it judged (see
    /// [`minimise_watched`](super::minimise_watched)), e.g. one already in
    /// the basin of a known minimum.
    Halted,
    /// Inconsistent dimensions, NaN in the start, or lb > ub.
    InvalidInput(String),
}

/// Counters describing how hard a solve was.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SqpDiagnostics {
    /// QP solves accepted with Clarabel status `AlmostSolved`.
    pub qp_almost_solved: usize,
    /// Iterations that used the elastic (feasibility-restoration) QP.
    pub elastic_steps: usize,
    /// QPs that failed and were retried (reset Hessian or trust box).
    pub qp_retries: usize,
    /// Resets of the BFGS matrix (QP failure, non-descent direction, line
    /// search failure, or numerical breakdown of the update).
    pub hessian_resets: usize,
    /// Powell-damped BFGS updates.
    pub damped_updates: usize,
    /// Iterations that accepted the full step α = 1 (including second-order
    /// corrections); close to `iterations` when convergence is superlinear.
    pub full_steps: usize,
    /// Accepted second-order corrections.
    pub second_order_corrections: usize,
    /// Line-search trial points at which the model failed.
    pub failed_evaluations: usize,
}

/// The outcome of [`minimise`](super::minimise).
///
/// `x`, `objective` and `constraints` always describe the last accepted
/// iterate (the clamped starting point if no step was accepted). If the
/// model failed at the start, `objective` and `constraints` are NaN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SqpResult {
    /// Final iterate.
    pub x: Vec<f64>,
    /// f(x).
    pub objective: f64,
    /// c(x).
    pub constraints: Vec<f64>,
    /// Equality multipliers λ at `x` from the last QP, in the convention
    /// ∇f + Jᵀλ + ν = 0 (Lagrangian L = f + λᵀc).
    pub multipliers: Vec<f64>,
    /// Bound multipliers ν implied by λ (ν_i ≥ 0 on an upper bound, ≤ 0 on
    /// a lower bound, 0 off the bounds), chosen so that
    /// ∇f + Jᵀλ + ν is exactly the projected KKT residual vector.
    pub bound_multipliers: Vec<f64>,
    /// Accepted SQP steps.
    pub iterations: usize,
    /// Calls to [`Problem::evaluate`](super::Problem::evaluate), including
    /// finite differences and rejected trial points.
    pub evaluations: usize,
    /// Calls to [`Problem::gradients`](super::Problem::gradients) (0 when
    /// the problem has none).
    #[serde(default)]
    pub gradient_evaluations: usize,
    /// Why the run stopped.
    pub stop: StopReason,
    /// Projected KKT residual ‖x − Π_\[lb,ub\](x − ∇ₓL)‖∞ at `x` (∞ if it
    /// could not be computed there, e.g. after cancellation).
    pub kkt_residual: f64,
    /// ‖c(x)‖∞ (NaN if the model failed at the start).
    pub feasibility: f64,
    /// The optimality tolerance the run used.
    pub tol_optimality: f64,
    /// The feasibility tolerance the run used.
    pub tol_feasibility: f64,
    /// How the run went.
    pub diagnostics: SqpDiagnostics,
}

impl SqpResult {
    /// Whether `x` meets both the KKT and the feasibility tolerances.
    pub fn converged(&self) -> bool {
        self.kkt_residual <= self.tol_optimality && self.feasibility <= self.tol_feasibility
    }

    /// `then`, a run started from this one's end point, with the iterations
    /// and evaluations of both runs: the result of the two as one run.
    pub fn continued_by(self, then: SqpResult) -> SqpResult {
        SqpResult {
            iterations: self.iterations + then.iterations,
            evaluations: self.evaluations + then.evaluations,
            gradient_evaluations: self.gradient_evaluations + then.gradient_evaluations,
            ..then
        }
    }
}
