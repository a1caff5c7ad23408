//! The SQP quadratic subproblem, solved with Clarabel.
//!
//! At an iterate x_k with gradient g = ∇f(x_k), Jacobian J = ∂c/∂x(x_k),
//! residual c = c(x_k) and Hessian approximation B ≻ 0, the step d solves
//! (Nocedal & Wright eq. 18.11, with bounds kept as inequalities)
//!
//! ```text
//! minimise   ½ dᵀ B d + gᵀ d
//! subject to J d = −c,
//!            max(lb − x_k, −Δ) ≤ d ≤ min(ub − x_k, Δ),
//! ```
//!
//! where the trust box Δ is normally +∞ and only used as a fallback.
//!
//! **Clarabel form.** Clarabel solves min ½vᵀPv + qᵀv s.t. Av + s = b,
//! s ∈ K, with dual KKT condition Pv + q + Aᵀz = 0, z ∈ K*. The equality
//! rows are (A, b) = (J, −c) in a `ZeroConeT`; the bounds are rows
//! (+eᵢ, min(ub − x, Δ)) and (−eᵢ, −max(lb − x, −Δ)) in a
//! `NonnegativeConeT` (rows with infinite right-hand side are omitted;
//! a variable with lb = ub gets a single zero-cone row). Hence
//!
//! ```text
//! B d + g + Jᵀ z_eq + z_up − z_lo = 0,
//! ```
//!
//! so with the Lagrangian convention L = f + λᵀc + νᵀ(bound terms) the
//! equality multipliers are **λ = z_eq** and the bound multipliers would be
//! ν = z_up − z_lo (ν_i > 0 at an active upper bound, < 0 at an active
//! lower bound): at a KKT point ∇f + Jᵀλ + ν = 0. Only λ is returned: the
//! interior-point ν is inaccurate (≈ 1e-4) at degenerate active bounds, and
//! the solver derives ν from λ instead (see `sqp`).
//!
//! **Elastic mode.** When the linearised equalities are inconsistent with
//! the bounds, the ℓ1-elastic subproblem (the "Sℓ1QP" step of N&W §18.5)
//!
//! ```text
//! minimise   ½ dᵀ B d + gᵀ d + ρ Σⱼ (pⱼ + qⱼ)
//! subject to J d + p − q = −c,  p, q ≥ 0,  bounds on d as above,
//! ```
//!
//! is always feasible (d = 0, p − q = −c). Its step is a descent direction
//! for the ℓ1 merit function with penalty ρ; its equality multipliers are
//! bounded by ρ in magnitude.

mod active_set;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Clarabel's gap and feasibility tolerances (default 1e-8). Its dual
/// residual is relative to the size of the multipliers, so with bound
/// multipliers of order 10² the default left absolute errors ≈ 1e-6 in λ,
/// enough to keep the SQP KKT residual above 1e-6 at a solution; 1e-11 is
/// still reached in a few more interior-point iterations on these tiny
/// problems. If not, Clarabel reports `AlmostSolved` (accepted) or a
/// failure, after which the QP is solved once more at the default 1e-8.
const QP_TOL: f64 = 1e-11;

/// Data of one QP subproblem (see the module docs for the maths).
pub(crate) struct QpInput<'a> {
    /// B, n × n symmetric positive definite.
    pub(crate) hessian: &'a DMatrix<f64>,
    /// g = ∇f(x_k).
    pub(crate) gradient: &'a DVector<f64>,
    /// J, m × n.
    pub(crate) jacobian: &'a DMatrix<f64>,
    /// c(x_k), length m.
    pub(crate) constraints: &'a DVector<f64>,
    /// lb − x_k (entries may be −∞).
    pub(crate) lower: &'a DVector<f64>,
    /// ub − x_k (entries may be +∞).
    pub(crate) upper: &'a DVector<f64>,
    /// Optional trust box |d|∞ ≤ Δ.
    pub(crate) trust: Option<f64>,
    /// How the plain subproblem is solved.
    pub(crate) method: QpMethod,
}

/// How the plain QP subproblem is solved (the elastic one always by Clarabel).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum QpMethod {
    /// The dense dual active-set method (`qp/active_set.rs`), falling back
    /// to Clarabel if it fails: exact, and ≈ 100× cheaper on these sizes.
    /// Opt-in for the flight problem (`search.qp=active-set`,
    /// docs/performance.md).
    ActiveSet,
    /// Clarabel's interior-point method: the default of the general solver
    /// (the active set changes how two of `tests/robustness.rs`'s
    /// pathological problems end, a noisy objective and an equality scaled
    /// by 1e100) and of the flight problem (with the active set one
    /// species-validation family is lost).
    #[default]
    Clarabel,
}

impl QpMethod {
    /// Every method.
    pub const ALL: [QpMethod; 2] = [QpMethod::ActiveSet, QpMethod::Clarabel];

    /// Its name (`active-set`, `clarabel`), as serialised.
    pub fn name(&self) -> &'static str {
        match self {
            QpMethod::ActiveSet => "active-set",
            QpMethod::Clarabel => "clarabel",
        }
    }
}

/// A usable QP solution.
#[derive(Debug, Clone)]
pub(crate) struct QpStep {
    /// The step d.
    pub(crate) d: DVector<f64>,
    /// Equality multipliers λ (convention ∇f + Jᵀλ + ν = 0).
    pub(crate) lambda: DVector<f64>,
    /// Clarabel reported `AlmostSolved` (reduced accuracy).
    pub(crate) almost: bool,
}

/// Result of one QP solve.
#[derive(Debug, Clone)]
pub(crate) enum QpOutcome {
    /// `Solved` or `AlmostSolved`.
    Step(QpStep),
    /// `PrimalInfeasible` or `AlmostPrimalInfeasible`: the linearised
    /// constraints are inconsistent.
    Infeasible,
    /// Any other status, a setup error or a non-finite solution.
    Failed(String),
}

/// Dense → CSC, keeping only non-zeros (and, if `upper_only`, only r ≤ c).
fn csc(
    rows: usize,
    cols: usize,
    upper_only: bool,
    at: impl Fn(usize, usize) -> f64,
) -> CscMatrix<f64> {
    let mut colptr = Vec::with_capacity(cols + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    for c in 0..cols {
        let last = if upper_only { (c + 1).min(rows) } else { rows };
        for r in 0..last {
            let v = at(r, c);
            if v != 0.0 {
                rowval.push(r);
                nzval.push(v);
            }
        }
        colptr.push(nzval.len());
    }
    CscMatrix::new(rows, cols, colptr, rowval, nzval)
}

/// Where a constraint row of the assembled problem came from.
#[derive(Clone, Copy)]
enum Row {
    /// Linearised equality j.
    Equality(usize),
    /// Fixed variable i (lb = ub): d_i = ub_i − x_i.
    Fixed(usize),
    /// d_i ≤ bound.
    Upper(usize),
    /// −d_i ≤ −bound.
    Lower(usize),
    /// Elastic slack ≥ 0.
    Slack,
}

/// Solve the plain subproblem: by the active-set method (Clarabel if that
/// fails for any reason but inconsistent constraints), or by Clarabel.
pub(crate) fn solve(input: &QpInput<'_>) -> QpOutcome {
    if input.method == QpMethod::ActiveSet {
        match active_set::solve(input) {
            QpOutcome::Failed(_) => {}
            outcome => return outcome,
        }
    }
    assemble_and_solve(input, None)
}

/// Solve the ℓ1-elastic subproblem with penalty `rho` > 0.
pub(crate) fn solve_elastic(input: &QpInput<'_>, rho: f64) -> QpOutcome {
    assemble_and_solve(input, Some(rho))
}

/// Assemble the QP in Clarabel's form (rows, constraint matrix A, scaled
/// objective P, q, cones), solve it (retrying once at Clarabel's default
/// tolerance after a numerical failure) and read off the step and the
/// equality multipliers.
fn assemble_and_solve(input: &QpInput<'_>, elastic: Option<f64>) -> QpOutcome {
    let n = input.gradient.len();
    let m = input.constraints.len();
    let nv = if elastic.is_some() { n + 2 * m } else { n };
    let (rows, zero_rows) = constraint_rows(input, elastic.is_some());
    let a = constraint_matrix(input, &rows, nv, elastic.is_some());
    let (q, sigma) = scaled_linear_term(input, elastic);
    let p = csc(nv, nv, true, |r, c| {
        if r < n && c < n {
            input.hessian[(r, c)] / sigma
        } else {
            0.0
        }
    });
    let b: Vec<f64> = rows.iter().map(|&(_, v)| v).collect();
    let nrows = rows.len();
    let mut cones = Vec::new();
    if zero_rows > 0 {
        cones.push(SupportedConeT::ZeroConeT(zero_rows));
    }
    if nrows > zero_rows {
        cones.push(SupportedConeT::NonnegativeConeT(nrows - zero_rows));
    }

    let problem = Assembled {
        p: &p,
        q: &q,
        a: &a,
        b: &b,
        cones: &cones,
    };
    let first = run_clarabel(&problem, QP_TOL);
    let (x, z, almost) = match first {
        Ok(sol) => sol,
        Err(QpOutcome::Infeasible) => return QpOutcome::Infeasible,
        // a numerical failure at the tight tolerance: retry at Clarabel's
        // defaults before the caller's heavier fallbacks
        Err(_) => match run_clarabel(&problem, 1e-8) {
            Ok(sol) => sol,
            Err(e) => return e,
        },
    };
    let d = DVector::from_iterator(n, x.iter().take(n).copied());
    let mut lambda = DVector::zeros(m);
    for (r, (kind, _)) in rows.iter().enumerate() {
        if let Row::Equality(j) = *kind {
            lambda[j] = sigma * z[r];
        }
    }
    QpOutcome::Step(QpStep { d, lambda, almost })
}

/// The constraint rows and their right-hand sides b: the zero cone first
/// (linearised equalities, fixed variables), then the nonnegative cone
/// (upper and lower bounds within the trust box, the elastic slacks ≥ 0);
/// and how many rows the zero cone has.
fn constraint_rows(input: &QpInput<'_>, elastic: bool) -> (Vec<(Row, f64)>, usize) {
    let n = input.gradient.len();
    let m = input.constraints.len();
    let delta = input.trust.unwrap_or(f64::INFINITY);
    let mut rows: Vec<(Row, f64)> = (0..m)
        .map(|j| (Row::Equality(j), -input.constraints[j]))
        .collect();
    for i in 0..n {
        if input.lower[i] >= input.upper[i] {
            rows.push((Row::Fixed(i), input.upper[i]));
        }
    }
    let zero_rows = rows.len();
    for i in 0..n {
        if input.lower[i] >= input.upper[i] {
            continue;
        }
        let up = input.upper[i].min(delta);
        if up.is_finite() {
            rows.push((Row::Upper(i), up));
        }
        let lo = input.lower[i].max(-delta);
        if lo.is_finite() {
            rows.push((Row::Lower(i), -lo));
        }
    }
    if elastic {
        rows.extend((0..2 * m).map(|_| (Row::Slack, 0.0)));
    }
    (rows, zero_rows)
}

/// A of `rows` over the `nv` variables: J (and, elastic, `+v − w`) on the
/// equality rows, ±1 on the bound rows, −1 on each slack's own row.
fn constraint_matrix(
    input: &QpInput<'_>,
    rows: &[(Row, f64)],
    nv: usize,
    elastic: bool,
) -> CscMatrix<f64> {
    let n = input.gradient.len();
    let m = input.constraints.len();
    let mut slack = 0;
    let mut dense = DMatrix::<f64>::zeros(rows.len(), nv);
    for (r, (kind, _)) in rows.iter().enumerate() {
        match *kind {
            Row::Equality(j) => {
                for i in 0..n {
                    dense[(r, i)] = input.jacobian[(j, i)];
                }
                if elastic {
                    dense[(r, n + j)] = 1.0;
                    dense[(r, n + m + j)] = -1.0;
                }
            }
            Row::Fixed(i) | Row::Upper(i) => dense[(r, i)] = 1.0,
            Row::Lower(i) => dense[(r, i)] = -1.0,
            Row::Slack => {
                dense[(r, n + slack)] = -1.0;
                slack += 1;
            }
        }
    }
    csc(rows.len(), nv, false, |r, c| dense[(r, c)])
}

/// q = (g, ρ…ρ) and the objective scale σ it and B are divided by.
///
/// For extreme objective scales (entries of g, ρ or B above 1e6) the
/// objective is divided by σ = its largest entry (same minimiser,
/// multipliers scaled by 1/σ): Clarabel's equilibration is bounded, and such
/// scales otherwise end in numerical failure. Moderate scales are left
/// alone (σ = 1): normalising them too degraded the multiplier accuracy in
/// testing.
fn scaled_linear_term(input: &QpInput<'_>, elastic: Option<f64>) -> (Vec<f64>, f64) {
    let m = input.constraints.len();
    let mut q: Vec<f64> = input.gradient.iter().copied().collect();
    if let Some(rho) = elastic {
        q.extend(std::iter::repeat_n(rho, 2 * m));
    }
    let size = q
        .iter()
        .chain(input.hessian.iter())
        .fold(0.0_f64, |a, v| a.max(v.abs()));
    let sigma = if size.is_finite() && size > 1e6 {
        size
    } else {
        1.0
    };
    q.iter_mut().for_each(|v| *v /= sigma);
    (q, sigma)
}

/// Clarabel's data for one QP.
struct Assembled<'a> {
    p: &'a CscMatrix<f64>,
    q: &'a [f64],
    a: &'a CscMatrix<f64>,
    b: &'a [f64],
    cones: &'a [SupportedConeT<f64>],
}

/// Solve with gap/feasibility tolerance `tol`: `Ok((x, z, almost))`, or the
/// outcome to report (`Infeasible` or `Failed`).
fn run_clarabel(
    problem: &Assembled<'_>,
    tol: f64,
) -> Result<(Vec<f64>, Vec<f64>, bool), QpOutcome> {
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .build()
        .map_err(|e| QpOutcome::Failed(format!("clarabel settings: {e}")))?;
    let mut solver = DefaultSolver::new(
        problem.p,
        problem.q,
        problem.a,
        problem.b,
        problem.cones,
        settings,
    )
    .map_err(|e| QpOutcome::Failed(format!("clarabel setup: {e}")))?;
    solver.solve();
    let sol = &solver.solution;
    let almost = match sol.status {
        SolverStatus::Solved => false,
        SolverStatus::AlmostSolved => true,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            return Err(QpOutcome::Infeasible)
        }
        other => return Err(QpOutcome::Failed(format!("clarabel status {other:?}"))),
    };
    if sol.x.iter().chain(&sol.z).any(|v| !v.is_finite()) {
        return Err(QpOutcome::Failed(
            "clarabel returned a non-finite solution".into(),
        ));
    }
    Ok((sol.x.clone(), sol.z.clone(), almost))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// min ½|d|² + gᵀd s.t. d₀ + d₁ = 1, d₁ ≤ 0.2: checks λ = z_eq against
    /// the hand-derived KKT point.
    #[test]
    fn multiplier_sign_convention() {
        let b = DMatrix::identity(2, 2);
        let g = DVector::from_vec(vec![0.0, -1.0]);
        let j = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let c = DVector::from_vec(vec![-1.0]); // J d = −c = 1
        let lower = DVector::from_vec(vec![f64::NEG_INFINITY, -5.0]);
        let upper = DVector::from_vec(vec![f64::INFINITY, 0.2]);
        let input = QpInput {
            hessian: &b,
            gradient: &g,
            jacobian: &j,
            constraints: &c,
            lower: &lower,
            upper: &upper,
            trust: None,
            method: QpMethod::Clarabel,
        };
        let QpOutcome::Step(step) = solve(&input) else {
            panic!("QP should solve");
        };
        // d = (0.8, 0.2); stationarity d + g + Jᵀλ + ν = 0:
        // 0.8 + λ = 0 → λ = −0.8 (and 0.2 − 1 + λ + ν₁ = 0 → ν₁ = 1.6 > 0).
        assert!((step.d[0] - 0.8).abs() < 1e-7 && (step.d[1] - 0.2).abs() < 1e-7);
        assert!(
            (step.lambda[0] + 0.8).abs() < 1e-6,
            "λ = {}",
            step.lambda[0]
        );
    }

    #[test]
    fn inconsistent_linearisation_is_reported_and_elastic_solves() {
        let b = DMatrix::identity(2, 2);
        let g = DVector::zeros(2);
        let j = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let c = DVector::from_vec(vec![-3.0]); // needs d₀ + d₁ = 3
        let lower = DVector::from_vec(vec![0.0, 0.0]);
        let upper = DVector::from_vec(vec![1.0, 1.0]);
        let input = QpInput {
            hessian: &b,
            gradient: &g,
            jacobian: &j,
            constraints: &c,
            lower: &lower,
            upper: &upper,
            trust: None,
            method: QpMethod::Clarabel,
        };
        assert!(matches!(solve(&input), QpOutcome::Infeasible));
        let QpOutcome::Step(step) = solve_elastic(&input, 10.0) else {
            panic!("elastic QP is always feasible");
        };
        assert!((step.d[0] - 1.0).abs() < 1e-6 && (step.d[1] - 1.0).abs() < 1e-6);
    }

    /// The active-set method and Clarabel agree on step and multipliers of
    /// random strictly convex QPs with up to two equalities and a box (and
    /// both call the same ones infeasible).
    #[test]
    fn active_set_agrees_with_clarabel() {
        use proptest::prelude::*;
        use proptest::test_runner::{Config, TestRunner};
        let mut runner = TestRunner::new(Config::with_cases(300));
        let case = (2usize..=7, 0usize..=2).prop_flat_map(|(n, m)| {
            (
                prop::collection::vec(-1.0..1.0f64, n * n),
                prop::collection::vec(-2.0..2.0f64, n),
                prop::collection::vec(-1.0..1.0f64, m * n),
                prop::collection::vec(-0.3..0.3f64, m),
                prop::collection::vec(0.0..0.3f64, 2 * n),
            )
                .prop_map(move |v| (n, m, v))
        });
        runner
            .run(&case, |(n, m, (a, g, jac, c, widths))| {
                let a = DMatrix::from_vec(n, n, a);
                let b = &a * a.transpose() + DMatrix::identity(n, n) * 0.1;
                let g = DVector::from_vec(g);
                let j = DMatrix::from_row_slice(m, n, &jac);
                let c = DVector::from_vec(c);
                let lower = DVector::from_fn(n, |i, _| -widths[i]);
                let upper = DVector::from_fn(n, |i, _| widths[n + i]);
                let input = |method| QpInput {
                    hessian: &b,
                    gradient: &g,
                    jacobian: &j,
                    constraints: &c,
                    lower: &lower,
                    upper: &upper,
                    trust: None,
                    method,
                };
                let dense = active_set::solve(&input(QpMethod::ActiveSet));
                let clarabel = solve(&input(QpMethod::Clarabel));
                match (dense, clarabel) {
                    (QpOutcome::Step(x), QpOutcome::Step(y)) => {
                        prop_assert!((&x.d - &y.d).amax() < 1e-6, "d {} vs {}", x.d, y.d);
                        let scale = 1.0 + y.lambda.amax();
                        prop_assert!(
                            (&x.lambda - &y.lambda).amax() < 1e-5 * scale,
                            "λ {} vs {}",
                            x.lambda,
                            y.lambda
                        );
                    }
                    (QpOutcome::Infeasible, QpOutcome::Infeasible) => {}
                    (x, y) => prop_assert!(false, "active set {x:?}, Clarabel {y:?}"),
                }
                Ok(())
            })
            .unwrap();
    }
}
