//! Failure handling, limits, cancellation and determinism of the SQP
//! solver, through the public API (accuracy tests are in `tests/sqp.rs`).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use rayon::prelude::*;

use wingbeat::optimise::*;

type Model = fn(&[f64]) -> Result<(f64, Vec<f64>), EvalFailure>;

/// A problem from a plain function, counting evaluations and any call
/// outside the bounds.
struct Counted {
    lower: Vec<f64>,
    upper: Vec<f64>,
    m: usize,
    model: Model,
    analytic: Option<fn(&[f64]) -> Gradients>,
    calls: AtomicUsize,
    outside: AtomicUsize,
}

impl Counted {
    fn new(lower: Vec<f64>, upper: Vec<f64>, m: usize, model: Model) -> Self {
        Self {
            lower,
            upper,
            m,
            model,
            analytic: None,
            calls: AtomicUsize::new(0),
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
        self.calls.fetch_add(1, Ordering::Relaxed);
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
    fn gradients(&self, x: &[f64]) -> Option<Gradients> {
        self.analytic.map(|g| g(x))
    }
}

/// HS71 with its inequality as an equality (see tests/sqp.rs), on [1, 5]⁴.
fn hs71() -> Counted {
    Counted::new(vec![1.0; 4], vec![5.0; 4], 2, |x| {
        Ok((
            x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
            vec![
                x[0] * x[1] * x[2] * x[3] - 25.0,
                x.iter().map(|v| v * v).sum::<f64>() - 40.0,
            ],
        ))
    })
}

fn hs71_gradients(x: &[f64]) -> Gradients {
    let s = x[0] + x[1] + x[2];
    Gradients {
        objective: vec![x[3] * (s + x[0]), x[0] * x[3], x[0] * x[3] + 1.0, x[0] * s],
        jacobian: vec![
            vec![
                x[1] * x[2] * x[3],
                x[0] * x[2] * x[3],
                x[0] * x[1] * x[3],
                x[0] * x[1] * x[2],
            ],
            x.iter().map(|v| 2.0 * v).collect(),
        ],
    }
}

fn assert_fails_cleanly(r: &SqpResult) {
    assert!(!r.converged(), "{r:?}");
    assert!(
        matches!(
            r.stop,
            StopReason::LocallyInfeasible | StopReason::StepTooSmall
        ),
        "{:?}",
        r.stop
    );
    assert!(r.iterations < 50 && r.evaluations < 1000, "{r:?}");
}

/// x₀ + x₁ = 3 (linear) and x₀² + x₁² = 4 (nonlinear) cannot hold in
/// [0, 1]²: the run must end, unconverged, at the corner (1, 1) that
/// minimises the violation.
#[test]
fn constraints_inconsistent_with_bounds() {
    let linear = Counted::new(vec![0.0; 2], vec![1.0; 2], 1, |x| {
        Ok((x[0] - x[1], vec![x[0] + x[1] - 3.0]))
    });
    let quadratic = Counted::new(vec![0.0; 2], vec![1.0; 2], 1, |x| {
        Ok(((x[0] - 0.2).powi(2), vec![x[0] * x[0] + x[1] * x[1] - 4.0]))
    });
    for p in [&linear, &quadratic] {
        let r = minimise(p, &[0.3, 0.6], &SqpSettings::default());
        assert_fails_cleanly(&r);
        assert!(r.diagnostics.elastic_steps >= 1);
        assert!(
            (r.x[0] - 1.0).abs() < 1e-6 && (r.x[1] - 1.0).abs() < 1e-6,
            "{:?}",
            r.x
        );
        assert_eq!(p.outside.load(Ordering::Relaxed), 0);
    }
}

/// min (x₀−3)² + (x₁−3)² on x₀ = x₁, box [−10, 10]²; the model errs for
/// x₀ > 4 and returns NaN for x₀ + x₁ < −12. From (−5, −5) the first QP
/// step lands at (10, 10), inside the failing region, so the line search
/// must shorten it; the solution (3, 3) must still be found to 1e-6.
#[test]
fn failing_region_shortens_steps() {
    let p = Counted::new(vec![-10.0; 2], vec![10.0; 2], 1, |x| {
        if x[0] > 4.0 {
            return Err(EvalFailure::new("no convergence"));
        }
        let f = if x[0] + x[1] < -12.0 {
            f64::NAN
        } else {
            (x[0] - 3.0).powi(2) + (x[1] - 3.0).powi(2)
        };
        Ok((f, vec![x[0] - x[1]]))
    });
    let r = minimise(&p, &[-5.0, -5.0], &SqpSettings::default());
    assert!(r.converged(), "{r:?}");
    assert!(r.diagnostics.failed_evaluations >= 1);
    assert!((r.x[0] - 3.0).abs() < 1e-6 && (r.x[1] - 3.0).abs() < 1e-6);
}

#[test]
fn failure_at_start_is_reported() {
    let p = Counted::new(vec![0.0], vec![1.0], 0, |_| Err(EvalFailure::new("never")));
    let r = minimise(&p, &[0.5], &SqpSettings::default());
    assert_eq!(r.stop, StopReason::EvaluationFailed);
    assert!(r.objective.is_nan() && !r.converged());
    assert_eq!(r.evaluations, 1);
}

#[test]
fn cancellation() {
    let p = hs71();
    let flag = AtomicBool::new(true);
    let r = minimise_with_cancel(&p, &[1.0, 5.0, 5.0, 1.0], &SqpSettings::default(), &flag);
    assert_eq!(r.stop, StopReason::Cancelled);
    assert_eq!((r.iterations, r.evaluations), (0, 1));
    // cancel from "another thread" once 30 evaluations have been made
    let q = hs71();
    let r = minimise_with_stop(&q, &[1.0, 5.0, 5.0, 1.0], &SqpSettings::default(), || {
        q.calls.load(Ordering::Relaxed) >= 30
    });
    assert_eq!(r.stop, StopReason::Cancelled);
    assert!(r.iterations >= 1 && r.evaluations < 60, "{r:?}");
    assert!(r.objective.is_finite() && !r.converged());
}

/// Results are bit-identical across repeated sequential runs and across
/// runs on a rayon pool.
#[test]
fn deterministic_bit_for_bit() {
    let p = hs71();
    let starts = mesh_points(&[1.0; 4], &[5.0; 4], 2);
    let fingerprint = |r: &SqpResult| {
        let mut v: Vec<u64> = r.x.iter().map(|x| x.to_bits()).collect();
        v.push(r.objective.to_bits());
        v.extend(r.multipliers.iter().map(|x| x.to_bits()));
        v.extend([
            r.iterations as u64,
            r.evaluations as u64,
            r.kkt_residual.to_bits(),
        ]);
        v
    };
    let s = SqpSettings::default();
    let first: Vec<_> = starts
        .iter()
        .map(|x0| fingerprint(&minimise(&p, x0, &s)))
        .collect();
    let second: Vec<_> = starts
        .iter()
        .map(|x0| fingerprint(&minimise(&p, x0, &s)))
        .collect();
    let parallel: Vec<_> = starts
        .par_iter()
        .map(|x0| fingerprint(&minimise(&p, x0, &s)))
        .collect();
    assert_eq!(first, second);
    assert_eq!(first, parallel);
}

#[test]
fn analytic_gradients_are_used() {
    let fd = hs71();
    let mut exact = hs71();
    exact.analytic = Some(hs71_gradients);
    let s = SqpSettings::default();
    let a = minimise(&fd, &[1.0, 5.0, 5.0, 1.0], &s);
    let b = minimise(&exact, &[1.0, 5.0, 5.0, 1.0], &s);
    assert!(a.converged() && b.converged());
    assert!((a.objective - b.objective).abs() < 1e-8);
    assert!(b.evaluations <= b.iterations * 3 + 2, "{b:?}");
    assert!(b.evaluations < a.evaluations);
}

/// HS71 from every mesh start and Rosenbrock with an active box never call
/// the model outside its bounds.
#[test]
fn never_evaluates_outside_bounds() {
    let p = hs71();
    for x0 in mesh_points(&[1.0; 4], &[5.0; 4], 2) {
        minimise(&p, &x0, &SqpSettings::default());
    }
    let rosen = Counted::new(vec![-2.0, -2.0], vec![0.5, 2.0], 0, |x| {
        Ok((
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2),
            vec![],
        ))
    });
    // start outside the box: it is projected first
    let r = minimise(&rosen, &[3.0, 1.0], &SqpSettings::default());
    assert!(r.converged());
    assert_eq!(
        p.outside.load(Ordering::Relaxed) + rosen.outside.load(Ordering::Relaxed),
        0
    );
}

#[test]
fn limits_inputs_and_edge_cases() {
    let s = SqpSettings::builder().max_iterations(2).build().unwrap();
    let r = minimise(&hs71(), &[1.0, 5.0, 5.0, 1.0], &s);
    assert_eq!(
        (r.stop.clone(), r.iterations),
        (StopReason::MaxIterations, 2)
    );
    let s = SqpSettings::builder().max_evaluations(20).build().unwrap();
    assert_eq!(
        minimise(&hs71(), &[1.0, 5.0, 5.0, 1.0], &s).stop,
        StopReason::MaxEvaluations
    );
    assert!(matches!(
        minimise(&hs71(), &[1.0], &SqpSettings::default()).stop,
        StopReason::InvalidInput(_)
    ));
    assert!(SqpSettings::builder().fd_step(0.0).build().is_err());
    assert!(SqpSettings::builder()
        .tol_optimality(f64::NAN)
        .build()
        .is_err());
    // unconstrained, unbounded: the QP has no constraint rows at all
    let free = Counted::new(vec![f64::NEG_INFINITY; 2], vec![f64::INFINITY; 2], 0, |x| {
        Ok(((x[0] - 1.0).powi(2) + 10.0 * (x[1] + 2.0).powi(2), vec![]))
    });
    let r = minimise(&free, &[0.0, 0.0], &SqpSettings::default());
    assert!(r.converged() && (r.x[1] + 2.0).abs() < 1e-6, "{r:?}");
    // a fixed variable (lb = ub) with an equality through it
    let fixed = Counted::new(vec![0.0, 0.25], vec![1.0, 0.25], 1, |x| {
        Ok((x[0] * x[0] + x[1], vec![x[0] + x[1] - 0.75]))
    });
    let r = minimise(&fixed, &[0.9, 0.25], &SqpSettings::default());
    assert!(
        r.converged() && (r.x[0] - 0.5).abs() < 1e-6 && r.x[1] == 0.25,
        "{r:?}"
    );
}

/// Sign convention of the reported multipliers: at x* = (1, 0) of
/// min (x₀−2)² + (x₁−1)² s.t. x₀ + x₁ = 1 on [0, 1]², both bounds and the
/// equality are active (degenerate: the split between λ and ν is not
/// unique), so check the stationarity identity ∇f + Jᵀλ + ν = 0 with
/// ∇f = (−2, −2), and the signs ν₀ ≥ 0 (upper), ν₁ ≤ 0 (lower).
#[test]
fn multipliers_satisfy_stationarity() {
    let p = Counted::new(vec![0.0; 2], vec![1.0; 2], 1, |x| {
        Ok((
            (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
            vec![x[0] + x[1] - 1.0],
        ))
    });
    let r = minimise(&p, &[0.5, 0.5], &SqpSettings::default());
    assert!(r.converged(), "{r:?}");
    let (lam, nu) = (r.multipliers[0], &r.bound_multipliers);
    assert!(
        (-2.0 + lam + nu[0]).abs() < 1e-5 && (-2.0 + lam + nu[1]).abs() < 1e-5,
        "{r:?}"
    );
    assert!(nu[0] >= -1e-8 && nu[1] <= 1e-8, "{nu:?}");
}

/// HS71 with deterministic pseudo-random relative noise of 1e-12 on f (the
/// level the brief quotes for the real model). With the default
/// fd_step = 1e-6 the gradient error is ≈ 1e-12·|f|/h ≈ 2e-5, above
/// tol_optimality = 1e-6: runs must then stop early and cleanly
/// (converged, or StepTooSmall within 20 iterations with a KKT residual
/// below 1e-4), never burn the iteration limit. With fd_step = 1e-4 (the
/// optimal step for this noise, see `SqpSettings::fd_step`) all 16 mesh
/// starts must converge.
#[test]
fn noisy_objective_stops_cleanly() {
    fn noisy(x: &[f64]) -> Result<(f64, Vec<f64>), EvalFailure> {
        let f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
        let h = x
            .iter()
            .enumerate()
            .fold(0.0, |a, (i, v)| a + v * (1.0e7 + i as f64 * 3.1e6));
        let noise = (h.sin() * 43758.5453).fract() * 2.0 - 1.0;
        Ok((
            f * (1.0 + 1e-12 * noise),
            vec![
                x[0] * x[1] * x[2] * x[3] - 25.0,
                x.iter().map(|v| v * v).sum::<f64>() - 40.0,
            ],
        ))
    }
    let p = Counted::new(vec![1.0; 4], vec![5.0; 4], 2, noisy);
    let starts = mesh_points(&[1.0; 4], &[5.0; 4], 2);
    for x0 in &starts {
        let r = minimise(&p, x0, &SqpSettings::default());
        assert!(
            r.converged()
                || (r.stop == StopReason::StepTooSmall
                    && r.iterations <= 20
                    && r.kkt_residual < 1e-4),
            "{r:?}"
        );
    }
    let s = SqpSettings::builder().fd_step(1e-4).build().unwrap();
    for x0 in &starts {
        let r = minimise(&p, x0, &s);
        assert!(r.converged(), "{r:?}");
    }
}

/// Redundant equalities (rank-deficient Jacobian, consistent right-hand
/// side) and an equality whose gradient vanishes at the start.
#[test]
fn rank_deficient_jacobian() {
    let dup = Counted::new(vec![0.0; 2], vec![1.0; 2], 2, |x| {
        let c = x[0] + x[1] - 1.0;
        Ok((
            (x[0] - 0.8).powi(2) + (x[1] - 0.6).powi(2),
            vec![c, 2.0 * c],
        ))
    });
    let r = minimise(&dup, &[0.5, 0.5], &SqpSettings::default());
    assert!(r.converged(), "{r:?}");
    assert!(
        (r.x[0] - 0.6).abs() < 1e-6 && (r.x[1] - 0.4).abs() < 1e-6,
        "{r:?}"
    );
    // c = x₀² − 0.25 has zero gradient at x₀ = 0: the QP is infeasible there
    let flat = Counted::new(vec![-1.0; 2], vec![1.0; 2], 1, |x| {
        Ok(((x[0] - 1.0).powi(2) + x[1] * x[1], vec![x[0] * x[0] - 0.25]))
    });
    let r = minimise(&flat, &[0.0, 0.3], &SqpSettings::default());
    assert!(r.converged(), "{r:?}");
    assert!((r.x[0] - 0.5).abs() < 1e-6 && r.x[1].abs() < 1e-6, "{r:?}");
}

/// Hopeless scaling: an equality scaled by 1e100 (whose tolerance 1e-8 is
/// below its rounding error) and an objective scaled by 1e150. Both must
/// end quickly with a non-converged reason (the first exercises the QP
/// fallbacks through to `QpFailed`), never panic or loop.
#[test]
fn hopeless_scaling_stops_cleanly() {
    let con = Counted::new(vec![0.0; 3], vec![1.0; 3], 1, |u| {
        Ok((
            (u[0] - 0.3).powi(2) + u[1] * u[2],
            vec![1e100 * (u[0] + u[1] + u[2] - 1.0)],
        ))
    });
    let r = minimise(&con, &[0.5, 0.2, 0.2], &SqpSettings::default());
    assert!(!r.converged() && r.evaluations < 200, "{r:?}");
    if let StopReason::QpFailed(msg) = &r.stop {
        assert!(r.diagnostics.qp_retries >= 8 && !msg.is_empty(), "{r:?}");
    }
    let obj = Counted::new(vec![0.0; 3], vec![1.0; 3], 1, |u| {
        Ok((
            1e150 * (u[0] - 0.3).powi(2) + u[1] * u[2],
            vec![u[0] + u[1] + u[2] - 1.0],
        ))
    });
    let r = minimise(&obj, &[0.5, 0.2, 0.2], &SqpSettings::default());
    assert!(
        r.stop != StopReason::MaxIterations && r.evaluations < 500,
        "{r:?}"
    );
}
