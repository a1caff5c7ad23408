//! The plain QP subproblem by the dual active-set method of Goldfarb and
//! Idnani (*Math. Programming* 27, 1983, 1–33), in dense arithmetic.
//!
//! Hand-written because the subproblem is tiny (n ≲ 8 variables, m ≤ 2
//! equalities, a box) and strictly convex (B ≻ 0), and a general conic
//! interior-point solver spends far more on its set-up, ordering, timers
//! and ≈ 15 iterations of a sparse factorisation than the model evaluations
//! of an SQP iteration cost (≈ 150 µs a QP, seven 8 × 64 evaluations); no
//! crate offers a dense strictly-convex QP with equalities and a box. The
//! method ends at the exact solution (to rounding), after at most a few
//! steps per bound that becomes active. Clarabel stays the solver of the
//! elastic subproblem (not strictly convex) and the fallback when this one
//! fails ([`super::solve`]).
//!
//! The QP is written as
//!
//! ```text
//! minimise ½ dᵀ B d + gᵀ d   s.t.   nᵢᵀ d = bᵢ (equalities: J d = −c, fixed variables),
//!                                   nᵢᵀ d ≥ bᵢ (d ≥ lb − x, −d ≥ −(ub − x)).
//! ```
//!
//! With B = L Lᵀ the method starts at the unconstrained minimum d = −B⁻¹g
//! and keeps a factorisation `Jᵀ N_A = [R; 0]` of the active normals N_A,
//! with `J = L⁻ᵀ Q` (Q orthogonal, so J Jᵀ = B⁻¹) and R upper triangular.
//! For a constraint p to add, with `w = Jᵀ n_p = (w₁, w₂)` split after the
//! q active constraints:
//!
//! * primal direction `z = J₂ w₂` (the change of d that keeps the active
//!   constraints and moves n_pᵀd), dual direction `r = R⁻¹ w₁`;
//! * full step `t₂ = −s_p / zᵀn_p` with `s_p = n_pᵀd − b_p` (makes p active;
//!   `zᵀn_p = |w₂|²`), partial step `t₁ = min { u_j / r_j : r_j > 0 }` over
//!   the active inequalities (keeps their multipliers u ≥ 0);
//! * `d ← d + t z`, `u ← u − t r`, `u_p ← u_p + t` with `t = min(t₁, t₂)`;
//!   at t₂ p joins the active set, at t₁ the blocking constraint leaves it
//!   and the step is recomputed; z = 0 and no blocking constraint means the
//!   constraints are inconsistent.
//!
//! Equalities are added first (any sign of t), then the most violated bound
//! at a time until none is violated. At the end `B d + g = Σ uᵢ nᵢ`, so the
//! equality multipliers in the SQP's convention `∇f + Jᵀλ + ν = 0` are
//! `λⱼ = −uⱼ`.

use nalgebra::{DMatrix, DVector};

use super::{QpInput, QpOutcome, QpStep};

/// A bound is violated when `nᵀd − b < −FEASIBLE (1 + |b|)`.
const FEASIBLE: f64 = 1e-13;

/// `|w₂|² ≤ DEPENDENT |w|²`: the normal lies in the span of the active ones.
const DEPENDENT: f64 = 1e-20;

/// One constraint `nᵀd = b` or `nᵀd ≥ b`.
struct Constraint {
    normal: DVector<f64>,
    bound: f64,
    /// Row j of the linearised equalities (its multiplier is λⱼ), if it is one.
    equality_row: Option<usize>,
    equality: bool,
}

impl Constraint {
    /// `s = nᵀd − b`.
    fn slack(&self, d: &DVector<f64>) -> f64 {
        self.normal.dot(d) - self.bound
    }
}

/// Solve `input`'s plain QP: a step, `Infeasible` when its constraints are
/// inconsistent, or `Failed` (B not positive definite, no convergence).
pub(super) fn solve(input: &QpInput<'_>) -> QpOutcome {
    let Some(cholesky) = input.hessian.clone().cholesky() else {
        return QpOutcome::Failed("active set: B is not positive definite".into());
    };
    let constraints = constraints(input);
    let mut state = State::new(&cholesky.l(), input.gradient);
    for (i, c) in constraints.iter().enumerate().filter(|(_, c)| c.equality) {
        match state.add_equality(i, c) {
            Added::Yes | Added::Redundant => {}
            Added::Inconsistent => return QpOutcome::Infeasible,
        }
    }
    let limit = 10 * (constraints.len() + 1);
    for _ in 0..limit {
        let Some(p) = most_violated(&constraints, &state) else {
            return state.outcome(&constraints, input.constraints.len());
        };
        if !state.add_inequality(p, &constraints) {
            return QpOutcome::Infeasible;
        }
    }
    QpOutcome::Failed("active set: no convergence".into())
}

/// The equalities (rows of J, fixed variables) and the finite bounds.
fn constraints(input: &QpInput<'_>) -> Vec<Constraint> {
    let n = input.gradient.len();
    let delta = input.trust.unwrap_or(f64::INFINITY);
    let axis = |i: usize, sign: f64| DVector::from_fn(n, |k, _| if k == i { sign } else { 0.0 });
    let mut out: Vec<Constraint> = (0..input.constraints.len())
        .map(|j| Constraint {
            normal: input.jacobian.row(j).transpose(),
            bound: -input.constraints[j],
            equality_row: Some(j),
            equality: true,
        })
        .collect();
    for i in 0..n {
        let (lo, up) = (input.lower[i], input.upper[i]);
        if lo >= up {
            out.push(Constraint {
                normal: axis(i, 1.0),
                bound: up,
                equality_row: None,
                equality: true,
            });
            continue;
        }
        let (lo, up) = (lo.max(-delta), up.min(delta));
        if lo.is_finite() {
            out.push(Constraint {
                normal: axis(i, 1.0),
                bound: lo,
                equality_row: None,
                equality: false,
            });
        }
        if up.is_finite() {
            out.push(Constraint {
                normal: axis(i, -1.0),
                bound: -up,
                equality_row: None,
                equality: false,
            });
        }
    }
    out
}

/// The inactive inequality violated most at the current d, if any.
fn most_violated(constraints: &[Constraint], state: &State) -> Option<usize> {
    constraints
        .iter()
        .enumerate()
        .filter(|(i, c)| !c.equality && !state.active.contains(i))
        .map(|(i, c)| (i, c.slack(&state.d), FEASIBLE * (1.0 + c.bound.abs())))
        .filter(|&(_, s, tol)| s < -tol)
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(i, _, _)| i)
}

enum Added {
    Yes,
    Redundant,
    Inconsistent,
}

/// The iterate d, the active set with its multipliers u and the
/// factorisation `Jᵀ N_A = [R; 0]` (module docs).
struct State {
    d: DVector<f64>,
    j: DMatrix<f64>,
    r: DMatrix<f64>,
    active: Vec<usize>,
    u: Vec<f64>,
}

/// The directions of a step towards constraint p (module docs).
struct Direction {
    w: DVector<f64>,
    z: DVector<f64>,
    r: Vec<f64>,
    /// `zᵀn_p = |w₂|²`.
    curvature: f64,
    dependent: bool,
}

impl State {
    /// The unconstrained minimum `d = −B⁻¹g` with `J = L⁻ᵀ`.
    fn new(l: &DMatrix<f64>, g: &DVector<f64>) -> State {
        let n = g.len();
        let l_inv = l
            .solve_lower_triangular(&DMatrix::identity(n, n))
            .expect("the Cholesky factor has a positive diagonal");
        let j = l_inv.transpose();
        let d = -(&j * (j.transpose() * g));
        State {
            d,
            j,
            r: DMatrix::zeros(n, n),
            active: Vec::new(),
            u: Vec::new(),
        }
    }

    fn q(&self) -> usize {
        self.active.len()
    }

    /// z, r and |w₂|² for the normal `normal`.
    fn direction(&self, normal: &DVector<f64>) -> Direction {
        let (n, q) = (self.d.len(), self.q());
        let w = self.j.transpose() * normal;
        let mut z = DVector::zeros(n);
        for k in q..n {
            z.axpy(w[k], &self.j.column(k), 1.0);
        }
        // back substitution R r = w₁
        let mut r = vec![0.0; q];
        for i in (0..q).rev() {
            let tail: f64 = (i + 1..q).map(|k| self.r[(i, k)] * r[k]).sum();
            r[i] = (w[i] - tail) / self.r[(i, i)];
        }
        let curvature: f64 = (q..n).map(|k| w[k] * w[k]).sum();
        let dependent = curvature <= DEPENDENT * w.norm_squared();
        Direction {
            w,
            z,
            r,
            curvature,
            dependent,
        }
    }

    /// Add equality `index` with a full step of either sign.
    fn add_equality(&mut self, index: usize, c: &Constraint) -> Added {
        let dir = self.direction(&c.normal);
        let s = c.slack(&self.d);
        if dir.dependent {
            return if s.abs() <= FEASIBLE * (1.0 + c.bound.abs()) {
                Added::Redundant
            } else {
                Added::Inconsistent
            };
        }
        let t = -s / dir.curvature;
        self.d.axpy(t, &dir.z, 1.0);
        for (u, r) in self.u.iter_mut().zip(&dir.r) {
            *u -= t * r;
        }
        self.push(index, t, dir.w);
        Added::Yes
    }

    /// Steps towards inequality `p` until it is active (dropping blocking
    /// constraints on the way); false if the constraints are inconsistent.
    fn add_inequality(&mut self, p: usize, constraints: &[Constraint]) -> bool {
        let c = &constraints[p];
        let mut u_p = 0.0;
        loop {
            let dir = self.direction(&c.normal);
            let s = c.slack(&self.d);
            // partial step: the first active inequality whose multiplier reaches 0
            let blocking = self
                .active
                .iter()
                .enumerate()
                .filter(|&(k, &i)| !constraints[i].equality && dir.r[k] > 0.0)
                .map(|(k, _)| (k, self.u[k] / dir.r[k]))
                .min_by(|a, b| a.1.total_cmp(&b.1));
            let full = (!dir.dependent).then(|| -s / dir.curvature);
            let t = match (full, blocking) {
                (None, None) => return false,
                (Some(t2), Some((_, t1))) => t2.min(t1),
                (Some(t2), None) => t2,
                (None, Some((_, t1))) => t1,
            };
            if full.is_some() {
                self.d.axpy(t, &dir.z, 1.0);
            }
            for (u, r) in self.u.iter_mut().zip(&dir.r) {
                *u -= t * r;
            }
            u_p += t;
            match (full, blocking) {
                (Some(t2), _) if t == t2 => {
                    self.push(p, u_p, dir.w);
                    return true;
                }
                (_, Some((k, _))) => self.drop(k),
                _ => unreachable!("t is the full or the partial step"),
            }
        }
    }

    /// Append constraint `index` (multiplier `u`) whose `Jᵀn` is `w`:
    /// Givens rotations of J's columns q…n−1 zero w below position q, and
    /// `w₀…w_q` becomes R's new column.
    fn push(&mut self, index: usize, u: f64, mut w: DVector<f64>) {
        let (n, q) = (self.d.len(), self.q());
        for k in (q + 1..n).rev() {
            if let Some((cos, sin)) = givens(w[k - 1], w[k]) {
                w[k - 1] = w[k - 1].hypot(w[k]);
                w[k] = 0.0;
                rotate_columns(&mut self.j, k - 1, k, cos, sin);
            }
        }
        for i in 0..=q {
            self.r[(i, q)] = w[i];
        }
        self.active.push(index);
        self.u.push(u);
    }

    /// Remove the active constraint at position `k`: R loses column k, and
    /// rotations of rows k…q−1 (with the same rotations of J's columns)
    /// make it triangular again.
    fn drop(&mut self, k: usize) {
        let q = self.q();
        for col in k..q - 1 {
            for row in 0..q {
                self.r[(row, col)] = self.r[(row, col + 1)];
            }
        }
        for row in 0..q {
            self.r[(row, q - 1)] = 0.0;
        }
        for i in k..q - 1 {
            let (a, b) = (self.r[(i, i)], self.r[(i + 1, i)]);
            if let Some((cos, sin)) = givens(a, b) {
                for col in i..q - 1 {
                    let (x, y) = (self.r[(i, col)], self.r[(i + 1, col)]);
                    self.r[(i, col)] = cos * x + sin * y;
                    self.r[(i + 1, col)] = -sin * x + cos * y;
                }
                rotate_columns(&mut self.j, i, i + 1, cos, sin);
            }
            self.r[(i + 1, i)] = 0.0;
        }
        self.active.remove(k);
        self.u.remove(k);
    }

    /// The step and the equality multipliers λⱼ = −uⱼ.
    fn outcome(&self, constraints: &[Constraint], m: usize) -> QpOutcome {
        let mut lambda = DVector::zeros(m);
        for (&i, &u) in self.active.iter().zip(&self.u) {
            if let Some(row) = constraints[i].equality_row {
                lambda[row] = -u;
            }
        }
        if self.d.iter().chain(lambda.iter()).any(|v| !v.is_finite()) {
            return QpOutcome::Failed("active set: non-finite solution".into());
        }
        QpOutcome::Step(QpStep {
            d: self.d.clone(),
            lambda,
            almost: false,
        })
    }
}

/// `(cos, sin)` of the rotation taking (a, b) to (hypot(a, b), 0); `None`
/// when b is already 0.
fn givens(a: f64, b: f64) -> Option<(f64, f64)> {
    if b == 0.0 {
        return None;
    }
    let h = a.hypot(b);
    Some((a / h, b / h))
}

/// Columns (a, b) of `m` ← (cos a + sin b, −sin a + cos b).
fn rotate_columns(m: &mut DMatrix<f64>, a: usize, b: usize, cos: f64, sin: f64) {
    for row in 0..m.nrows() {
        let (x, y) = (m[(row, a)], m[(row, b)]);
        m[(row, a)] = cos * x + sin * y;
        m[(row, b)] = -sin * x + cos * y;
    }
}
