//! Unit tests of the solver's parts: finite differences and the damped
//! BFGS update. Whole-solver tests are in `tests/sqp.rs` (accuracy on
//! Hock–Schittkowski problems) and `tests/robustness.rs` (failures, limits,
//! cancellation, determinism).

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::DVector;
use proptest::prelude::*;

use super::bfgs::{BfgsUpdate, DampedBfgs};
use super::gradient::derivatives;
use super::problem::Evaluator;
use super::*;

type Model = fn(&[f64]) -> Result<(f64, Vec<f64>), EvalFailure>;

/// A problem from a plain function, counting any call outside the bounds.
struct Counted {
    lower: Vec<f64>,
    upper: Vec<f64>,
    m: usize,
    model: Model,
    outside: AtomicUsize,
}

impl Counted {
    fn new(lower: Vec<f64>, upper: Vec<f64>, m: usize, model: Model) -> Self {
        Self {
            lower,
            upper,
            m,
            model,
            outside: AtomicUsize::new(0),
        }
    }
}

impl Problem for Counted {
    fn dimension(&self) -> usize {
        self.lower.len()
    }
    fn equality_count(&self) -> usize {
        self.m
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lower.clone(), self.upper.clone())
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvalFailure> {
        if x.iter()
            .zip(&self.lower)
            .zip(&self.upper)
            .any(|((v, l), u)| v < l || v > u)
        {
            self.outside.fetch_add(1, Ordering::Relaxed);
            return Err(EvalFailure::new("outside bounds"));
        }
        let (objective, constraints) = (self.model)(x)?;
        Ok(Evaluation {
            objective,
            constraints,
            warm_start: None,
        })
    }
}

/// Finite differences against analytic derivatives of a smooth function at
/// interior points, on and next to both bounds, and in a box narrower than
/// 2h. Tolerance 1e-7 absolute: the second-order stencils' error is
/// ≈ h²|f‴|/3 + 4ε|f|/h ≈ 1e-9 here (|f‴| ≲ 30, |f| ≲ 10), the
/// first-order one used in the narrow box ≈ h|f″|/2 ≤ 2e-9 with h = 1e-9.
#[test]
fn finite_differences_accurate_and_inside_bounds() {
    let p = Counted::new(vec![0.0, 0.0], vec![1.0, 1.0], 1, |x| {
        Ok((
            (2.0 * x[0]).exp() + x[0] * x[1].powi(3),
            vec![(x[0] * x[1]).sin()],
        ))
    });
    let exact = |x: &[f64]| {
        (
            [
                2.0 * (2.0 * x[0]).exp() + x[1].powi(3),
                3.0 * x[0] * x[1] * x[1],
            ],
            [x[1] * (x[0] * x[1]).cos(), x[0] * (x[0] * x[1]).cos()],
        )
    };
    let ev = Evaluator::new(&p);
    for x in [
        [0.3, 0.7],
        [0.0, 0.5],
        [1.0, 1.0],
        [1.0 - 5e-7, 3e-7],
        [0.0, 0.0],
    ] {
        let base = ev.evaluate(&x).unwrap();
        let d = derivatives(&ev, &x, &base, &p.lower, &p.upper, 1e-6, false).unwrap();
        let (g, j) = exact(&x);
        for i in 0..2 {
            assert!(
                (d.gradient[i] - g[i]).abs() < 1e-7,
                "x {x:?} i {i}: {} vs {}",
                d.gradient[i],
                g[i]
            );
            assert!((d.jacobian[(0, i)] - j[i]).abs() < 1e-7, "x {x:?} i {i}");
        }
    }
    // a box of width 2e-9 < 2h: h shrinks to the half-width
    let narrow = Counted::new(vec![0.5, 0.2], vec![0.5 + 2e-9, 0.2 + 2e-9], 1, p.model);
    let evn = Evaluator::new(&narrow);
    let x = [0.5 + 1e-9, 0.2];
    let base = evn.evaluate(&x).unwrap();
    let d = derivatives(&evn, &x, &base, &narrow.lower, &narrow.upper, 1e-6, false).unwrap();
    let (g, _) = exact(&x);
    assert!((d.gradient[0] - g[0]).abs() < 1e-6 && (d.gradient[1] - g[1]).abs() < 1e-6);
    assert_eq!(
        p.outside.load(Ordering::Relaxed) + narrow.outside.load(Ordering::Relaxed),
        0
    );
}

/// A model that fails for x₀ > 0.5 + 1e-7: at x₀ = 0.5 the central stencil
/// is impossible and the backward one must be used.
#[test]
fn finite_differences_avoid_failed_side() {
    let p = Counted::new(vec![0.0], vec![1.0], 0, |x| {
        if x[0] > 0.5 + 1e-7 {
            Err(EvalFailure::new("diverged"))
        } else {
            Ok((x[0] * x[0], vec![]))
        }
    });
    let ev = Evaluator::new(&p);
    let base = ev.evaluate(&[0.5]).unwrap();
    let d = derivatives(&ev, &[0.5], &base, &p.lower, &p.upper, 1e-6, false).unwrap();
    assert!((d.gradient[0] - 1.0).abs() < 1e-8);
}

proptest! {
    /// Damped BFGS keeps B exactly symmetric and positive definite (Cholesky
    /// succeeds) for arbitrary sequences of (s, y), including sᵀy < 0 and
    /// magnitudes over 12 decades; plain updates satisfy the secant
    /// condition B⁺s = y to 1e-6 relative.
    #[test]
    fn damped_bfgs_stays_spd(
        n in 1usize..=8,
        pairs in prop::collection::vec(
            (prop::collection::vec(-1.0f64..1.0, 8), prop::collection::vec(-1.0f64..1.0, 8), -6i32..6, -6i32..6),
            1..12,
        ),
    ) {
        let mut bfgs = DampedBfgs::new(n);
        for (s, y, es, ey) in pairs {
            let s = DVector::from_iterator(n, s.into_iter().take(n).map(|v| v * 10f64.powi(es)));
            let y = DVector::from_iterator(n, y.into_iter().take(n).map(|v| v * 10f64.powi(ey)));
            let outcome = bfgs.update(&s, &y);
            let b = bfgs.matrix();
            prop_assert!(b.iter().all(|v| v.is_finite()));
            prop_assert_eq!(b.clone(), b.transpose());
            prop_assert!(b.clone().cholesky().is_some(), "not SPD after {:?}: {}", outcome, b);
            if outcome == BfgsUpdate::Updated {
                let err = (b * &s - &y).amax();
                prop_assert!(err <= 1e-6 * y.amax().max((b * &s).amax()), "secant error {}", err);
            }
        }
    }
}

#[test]
fn bfgs_damps_negative_curvature_and_skips_zero_steps() {
    let mut b = DampedBfgs::new(2);
    let s = DVector::from_vec(vec![1.0, 0.0]);
    assert_eq!(
        b.update(&s, &DVector::from_vec(vec![-1.0, 0.0])),
        BfgsUpdate::Damped
    );
    assert!(b.matrix().clone().cholesky().is_some());
    assert_eq!(b.update(&DVector::zeros(2), &s), BfgsUpdate::Skipped);
}

/// Records where [`Problem::evaluate_near`] is called and from which base.
struct Near {
    calls: std::sync::Mutex<Vec<(Vec<f64>, WarmStart)>>,
}

impl Problem for Near {
    fn dimension(&self) -> usize {
        2
    }
    fn equality_count(&self) -> usize {
        1
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; 2], vec![1.0; 2])
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvalFailure> {
        Ok(Evaluation {
            objective: x[0] * x[0] + 3.0 * x[1],
            constraints: vec![x[0] - x[1]],
            warm_start: Some(WarmStart(x.to_vec())),
        })
    }
    fn evaluate_near(&self, x: &[f64], near: &WarmStart) -> Result<Evaluation, EvalFailure> {
        self.calls.lock().unwrap().push((x.to_vec(), near.clone()));
        self.evaluate(x)
    }
}

/// Every perturbed point of a stencil, forward or central, is evaluated
/// near the base point, with the base evaluation's warm start; the
/// derivatives are those of plain evaluations.
#[test]
fn finite_difference_stencils_evaluate_near_their_base_point() {
    let p = Near {
        calls: Default::default(),
    };
    let ev = Evaluator::new(&p);
    let (lower, upper) = p.bounds();
    for (x, forward, points) in [
        ([0.3, 0.6], true, 2),
        ([0.3, 0.6], false, 4),
        ([1.0, 0.6], false, 4),
    ] {
        p.calls.lock().unwrap().clear();
        let base = ev.evaluate(&x).unwrap();
        let d = derivatives(&ev, &x, &base, &lower, &upper, 1e-6, forward).unwrap();
        let calls = p.calls.lock().unwrap();
        assert_eq!(calls.len(), points, "{x:?} forward {forward}");
        for (xp, near) in calls.iter() {
            assert_eq!(near, base.warm_start.as_ref().unwrap());
            let moved = xp.iter().zip(&x).filter(|(a, b)| a != b).count();
            assert_eq!(moved, 1, "{xp:?}");
        }
        assert!((d.gradient[0] - 2.0 * x[0]).abs() < 1e-5 && (d.gradient[1] - 3.0).abs() < 1e-6);
        assert!((d.jacobian[(0, 0)] - 1.0).abs() < 1e-6);
    }
}
