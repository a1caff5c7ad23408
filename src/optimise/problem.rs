//! The [`Problem`] trait the SQP solver minimises, and the bookkeeping
//! wrapper ([`Evaluator`]) that counts and validates every evaluation.

use std::sync::atomic::{AtomicUsize, Ordering};

/// The value of the model at one point: objective and equality residuals.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Objective value f(x).
    pub objective: f64,
    /// Equality-constraint residuals c(x) (length m); the solver drives
    /// them to zero.
    pub constraints: Vec<f64>,
    /// Where the problem's inner solve ended at this point, if it has one
    /// and wants its finite-difference neighbours started from there
    /// ([`Problem::evaluate_near`]); `None` otherwise.
    pub warm_start: Option<WarmStart>,
}

/// The state of a problem's inner iteration at an evaluated point (the
/// flight problem's: the converged induced velocity and Broyden's
/// Jacobian), opaque to the solver, which only hands it back to
/// [`Problem::evaluate_near`] for the points of a finite-difference stencil
/// around that point. A value, not a cache: an evaluation near a point
/// depends on that point's evaluation only, so results do not depend on
/// the order or the thread evaluations run in.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart(pub Vec<f64>);

/// The model could not be evaluated at a point (e.g. an inner solve did
/// not converge, or the point is outside the model's domain).
///
/// The solver never panics on this: the trial point is treated as
/// unacceptable and the step is shortened.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("evaluation failed: {reason}")]
pub struct EvalFailure {
    /// Human-readable cause, for diagnostics only.
    pub reason: String,
}

impl EvalFailure {
    /// An evaluation failure with the given reason.
    pub fn new(reason: impl Into<String>) -> Self {
        Self {
            reason: reason.into(),
        }
    }
}

/// First derivatives at one point.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradients {
    /// ∇f(x), length n.
    pub objective: Vec<f64>,
    /// Jacobian of the equalities, m rows of length n: `jacobian[j][i]` =
    /// ∂c_j/∂x_i.
    pub jacobian: Vec<Vec<f64>>,
}

/// A smooth, small, dense nonlinear programme
///
/// ```text
/// minimise f(x)  subject to  c(x) = 0 (m equalities),  lb ≤ x ≤ ub (n variables).
/// ```
///
/// The variables should be scaled by the implementor so that the box is of
/// order one (typically [0, 1]ⁿ); the finite-difference step and the step
/// tolerances of [`SqpSettings`](super::SqpSettings) are absolute in these
/// scaled units.
///
/// `Sync` is required so that many independent starts can share one problem
/// across threads; a single solve never evaluates concurrently.
pub trait Problem: Sync {
    /// Number of variables n.
    fn dimension(&self) -> usize;

    /// Number of equality constraints m (may be 0).
    fn equality_count(&self) -> usize;

    /// Lower and upper bounds (each of length n). Infinite values are
    /// allowed and mean "unbounded on that side".
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);

    /// Objective and equality residuals at `x`.
    ///
    /// The solver only calls this at points inside the bounds. Return
    /// `Err` (or a NaN/infinite value, which is treated identically) where
    /// the model fails; the solver then rejects the trial point and
    /// shortens the step, and never panics.
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvalFailure>;

    /// [`evaluate`](Self::evaluate) at `x` near a point whose evaluation
    /// carried `near` ([`Evaluation::warm_start`]): the finite-difference
    /// stencils call this for their perturbed points, so a problem with an
    /// inner iteration can start it from where the base point's ended. It
    /// must return what `evaluate(x)` returns up to that iteration's
    /// tolerance. The default is `evaluate(x)`.
    fn evaluate_near(&self, x: &[f64], _near: &WarmStart) -> Result<Evaluation, EvalFailure> {
        self.evaluate(x)
    }

    /// Optional analytic first derivatives at `x`.
    ///
    /// The default returns `None`, in which case the solver uses finite
    /// differences (central, one-sided near bounds). A returned value with wrong
    /// dimensions or non-finite entries is also ignored in favour of finite
    /// differences.
    fn gradients(&self, _x: &[f64]) -> Option<Gradients> {
        None
    }
}

/// Counts and validates the evaluations of one solve.
///
/// An evaluation is accepted only if it succeeded, the constraint vector has
/// length m and every value is finite; anything else is reported as `None`.
pub(crate) struct Evaluator<'a, P: Problem + ?Sized> {
    problem: &'a P,
    m: usize,
    count: AtomicUsize,
    gradients: AtomicUsize,
}

impl<'a, P: Problem + ?Sized> Evaluator<'a, P> {
    /// Wrap `problem`.
    pub(crate) fn new(problem: &'a P) -> Self {
        Self {
            problem,
            m: problem.equality_count(),
            count: AtomicUsize::new(0),
            gradients: AtomicUsize::new(0),
        }
    }

    /// Evaluate at `x`, counting the call; `None` if the evaluation failed
    /// or is unusable.
    pub(crate) fn evaluate(&self, x: &[f64]) -> Option<Evaluation> {
        self.count.fetch_add(1, Ordering::Relaxed);
        self.usable(self.problem.evaluate(x))
    }

    /// [`evaluate`](Self::evaluate) at `x`, a point of a finite-difference
    /// stencil around the point evaluated as `base`
    /// ([`Problem::evaluate_near`] when `base` carries a warm start).
    pub(crate) fn evaluate_near(&self, x: &[f64], base: &Evaluation) -> Option<Evaluation> {
        self.count.fetch_add(1, Ordering::Relaxed);
        match &base.warm_start {
            Some(near) => self.usable(self.problem.evaluate_near(x, near)),
            None => self.usable(self.problem.evaluate(x)),
        }
    }

    /// The evaluation if it succeeded with m constraints and finite values.
    fn usable(&self, result: Result<Evaluation, EvalFailure>) -> Option<Evaluation> {
        match result {
            Ok(e)
                if e.constraints.len() == self.m
                    && e.objective.is_finite()
                    && e.constraints.iter().all(|v| v.is_finite()) =>
            {
                Some(e)
            }
            _ => None,
        }
    }

    /// Analytic gradients if the problem provides valid ones.
    pub(crate) fn analytic_gradients(&self, x: &[f64], n: usize) -> Option<Gradients> {
        let g = self.problem.gradients(x)?;
        self.gradients.fetch_add(1, Ordering::Relaxed);
        let ok = g.objective.len() == n
            && g.objective.iter().all(|v| v.is_finite())
            && g.jacobian.len() == self.m
            && g.jacobian
                .iter()
                .all(|row| row.len() == n && row.iter().all(|v| v.is_finite()));
        ok.then_some(g)
    }

    /// Number of calls to [`Problem::evaluate`] so far.
    pub(crate) fn count(&self) -> usize {
        self.count.load(Ordering::Relaxed)
    }

    /// Number of gradients [`Problem::gradients`] returned so far.
    pub(crate) fn gradient_count(&self) -> usize {
        self.gradients.load(Ordering::Relaxed)
    }
}
