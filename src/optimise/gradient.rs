//! Finite-difference first derivatives that never leave the bounds.
//!
//! For each variable i the step is `h_i = fd_step · max(1, |x_i|)` (so it is
//! absolute, `fd_step`, for variables scaled into [0, 1]), shrunk to half the
//! box width for very narrow boxes. The stencils, in order of preference,
//! are (e_k denotes the evaluation at x + k·h·e_i, e_0 the base point):
//!
//! | stencil              | formula                          | needs  | error    |
//! |----------------------|----------------------------------|--------|----------|
//! | central              | (e₁ − e₋₁) / 2h                  | ±h     | h²f‴/6   |
//! | forward, 2nd order   | (−3e₀ + 4e₁ − e₂) / 2h           | +h,+2h | h²f‴/3   |
//! | backward, 2nd order  | (3e₀ − 4e₋₁ + e₋₂) / 2h          | −h,−2h | h²f‴/3   |
//! | forward, 1st order   | (e₁ − e₀) / h                    | +h     | h f″/2   |
//! | backward, 1st order  | (e₀ − e₋₁) / h                   | −h     | h f″/2   |
//!
//! With [`SqpSettings::forward_differences`](super::SqpSettings::forward_differences)
//! the first-order one-sided stencils are tried first: half the evaluations,
//! error h f″/2 instead of h² f‴/6 (for a coarse search stage).
//!
//! A stencil is used only if all its points lie inside [lb, ub] (the model
//! may be undefined outside) and all its evaluations succeed; otherwise the
//! next one is tried, reusing evaluations already made. The one-sided
//! second-order stencils cost the same two evaluations as the central one
//! (e₀ is already known), so a point on a bound costs nothing extra.
//! Objective and Jacobian come from the same evaluations. The perturbed
//! points are evaluated near the base point ([`Problem::evaluate_near`]
//! with the base evaluation's warm start), so a problem with an inner
//! iteration starts it from where the base point's ended.

use nalgebra::{DMatrix, DVector};

use super::problem::{Evaluation, Evaluator, Problem};

/// Derivatives at one point in the solver's internal (nalgebra) form.
#[derive(Debug, Clone)]
pub(crate) struct Derivatives {
    /// ∇f(x), length n.
    pub(crate) gradient: DVector<f64>,
    /// ∂c/∂x, m × n.
    pub(crate) jacobian: DMatrix<f64>,
}

/// Offsets k (in units of h) a stencil needs, and its weights on e_k.
struct Stencil {
    offsets: &'static [i32],
    /// weights for e_0 then for each offset, all divided by `denominator`·h
    w0: f64,
    weights: &'static [f64],
    denominator: f64,
}

const STENCILS: [Stencil; 5] = [
    Stencil {
        offsets: &[1, -1],
        w0: 0.0,
        weights: &[1.0, -1.0],
        denominator: 2.0,
    },
    Stencil {
        offsets: &[1, 2],
        w0: -3.0,
        weights: &[4.0, -1.0],
        denominator: 2.0,
    },
    Stencil {
        offsets: &[-1, -2],
        w0: 3.0,
        weights: &[-4.0, 1.0],
        denominator: 2.0,
    },
    Stencil {
        offsets: &[1],
        w0: -1.0,
        weights: &[1.0],
        denominator: 1.0,
    },
    Stencil {
        offsets: &[-1],
        w0: 1.0,
        weights: &[-1.0],
        denominator: 1.0,
    },
];

/// Index of offset k ∈ {−2, −1, 1, 2} in the per-variable cache.
fn slot(k: i32) -> usize {
    match k {
        -2 => 0,
        -1 => 1,
        1 => 2,
        _ => 3,
    }
}

/// Derivatives at `x` (inside the bounds) whose evaluation is `base`:
/// analytic if the problem provides valid ones, otherwise by finite
/// differences, one variable at a time. `None` if some component could not
/// be differenced because every admissible stencil hit a failed evaluation.
pub(crate) fn derivatives<P: Problem + ?Sized>(
    ev: &Evaluator<'_, P>,
    x: &[f64],
    base: &Evaluation,
    lower: &[f64],
    upper: &[f64],
    fd_step: f64,
    forward: bool,
) -> Option<Derivatives> {
    let n = x.len();
    let m = base.constraints.len();
    if let Some(g) = ev.analytic_gradients(x, n) {
        return Some(Derivatives {
            gradient: DVector::from_vec(g.objective),
            jacobian: DMatrix::from_fn(m, n, |j, i| g.jacobian[j][i]),
        });
    }
    let mut gradient = DVector::zeros(n);
    let mut jacobian = DMatrix::zeros(m, n);
    for i in 0..n {
        let width = upper[i] - lower[i];
        if width <= 0.0 {
            continue; // fixed variable: its derivative never matters
        }
        let h = step(x[i], width, fd_step)?;
        let column = Column {
            ev,
            x,
            i,
            h,
            bounds: (lower[i], upper[i]),
        };
        let (gi, ji) = column.difference(base, forward)?;
        gradient[i] = gi;
        for (j, v) in ji.into_iter().enumerate() {
            jacobian[(j, i)] = v;
        }
    }
    Some(Derivatives { gradient, jacobian })
}

/// The difference step of a variable at `x` whose box is `width` wide:
/// `fd_step · max(|x|, 1)`, at most half the box, rounded so that `x + h`
/// and `x` differ by exactly `h` (`None` if that leaves no step).
fn step(x: f64, width: f64, fd_step: f64) -> Option<f64> {
    let mut h = fd_step * x.abs().max(1.0);
    h = h.min(0.5 * width);
    // make h exactly representable as a difference of x_i + h and x_i
    h = (x + h) - x;
    if h <= 0.0 {
        None
    } else {
        Some(h)
    }
}

/// Differencing along variable `i` with step `h`, inside `bounds`.
struct Column<'a, 'p, P: Problem + ?Sized> {
    ev: &'a Evaluator<'p, P>,
    x: &'a [f64],
    i: usize,
    h: f64,
    bounds: (f64, f64),
}

impl<P: Problem + ?Sized> Column<'_, '_, P> {
    /// ∂f/∂x_i and ∂c/∂x_i by the first stencil that fits in the bounds and
    /// whose evaluations all succeed: central (second order) first, or with
    /// `forward` the one-sided first-order ones first (n + 1 evaluations per
    /// gradient). Every evaluation is made at most once.
    fn difference(&self, base: &Evaluation, forward: bool) -> Option<(f64, Vec<f64>)> {
        let mut cache: [Option<Option<Evaluation>>; 4] = [None, None, None, None];
        let order: [usize; 5] = if forward {
            [3, 4, 0, 1, 2]
        } else {
            [0, 1, 2, 3, 4]
        };
        for st in order.iter().map(|&k| &STENCILS[k]) {
            if self.fits(st) && self.evaluate(st, base, &mut cache) {
                return Some(self.apply(st, base, &cache));
            }
        }
        None
    }

    /// x_i + k h stays inside the bounds for every offset k of `st`.
    fn fits(&self, st: &Stencil) -> bool {
        st.offsets.iter().all(|&k| {
            let xi = self.x[self.i] + f64::from(k) * self.h;
            xi >= self.bounds.0 && xi <= self.bounds.1
        })
    }

    /// Evaluate the points of `st` not yet in `cache`, near `base`
    /// ([`Evaluator::evaluate_near`]); false if one failed.
    fn evaluate(
        &self,
        st: &Stencil,
        base: &Evaluation,
        cache: &mut [Option<Option<Evaluation>>; 4],
    ) -> bool {
        for &k in st.offsets {
            let s = slot(k);
            if cache[s].is_none() {
                let mut xp = self.x.to_vec();
                xp[self.i] = self.x[self.i] + f64::from(k) * self.h;
                cache[s] = Some(self.ev.evaluate_near(&xp, base));
            }
            if matches!(cache[s], Some(None)) {
                return false;
            }
        }
        true
    }

    /// `(w0 f(x) + Σ w_k f(x + k h)) / (denominator h)`, for f and every c_j.
    fn apply(
        &self,
        st: &Stencil,
        base: &Evaluation,
        cache: &[Option<Option<Evaluation>>; 4],
    ) -> (f64, Vec<f64>) {
        let scale = 1.0 / (st.denominator * self.h);
        let at = |k: i32| -> &Evaluation {
            cache[slot(k)]
                .as_ref()
                .and_then(|e| e.as_ref())
                .expect("stencil evaluations present")
        };
        let mut gi = st.w0 * base.objective;
        for (&k, &w) in st.offsets.iter().zip(st.weights) {
            gi += w * at(k).objective;
        }
        let column = (0..base.constraints.len())
            .map(|j| {
                let mut v = st.w0 * base.constraints[j];
                for (&k, &w) in st.offsets.iter().zip(st.weights) {
                    v += w * at(k).constraints[j];
                }
                v * scale
            })
            .collect();
        (gi * scale, column)
    }
}
